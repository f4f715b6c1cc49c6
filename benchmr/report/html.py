"""``report/index.html``: one self-contained page of a report (figures embedded as PNG data, the summary's tables,
the sweep's command and experiment file, the machine and versions, the notes on figures left out).

The page carries a small self-check (``data-check`` on ``<html>``: ``ok <n> figures`` once every figure has
decoded and is visible, else what failed, with any script error), which the browser test reads.
"""

from __future__ import annotations

import base64
import html
import re
from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd
from omegaconf import OmegaConf

HTML_FILE = "index.html"

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1360px; padding: 0 1em; color: #222; }
table { border-collapse: collapse; font-size: 0.72em; margin: 0.5em 0 1em; }
span.interval { display: block; color: #555; }
th, td { border: 1px solid #ccc; padding: 0.15em 0.3em; }
td.number { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
div.wide { overflow-x: auto; }
th { background: #f2f2f2; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #444; }
pre { background: #f6f6f6; padding: 0.7em; overflow-x: auto; font-size: 0.85em; }
.note { color: #555; font-size: 0.9em; }
"""

#: the self-check: every figure decoded and laid out with a size, no script error
_CHECK = """
window.benchmrErrors = [];
window.addEventListener("error", function (event) { window.benchmrErrors.push(String(event.message)); });
window.addEventListener("load", function () {
  var images = Array.prototype.slice.call(document.querySelectorAll("figure img"));
  var failed = images.filter(function (img) {
    var box = img.getBoundingClientRect();
    return !img.complete || img.naturalWidth === 0 || box.width === 0 || box.height === 0;
  }).map(function (img) { return img.alt; });
  var problems = failed.map(function (name) { return "not visible: " + name; }).concat(window.benchmrErrors);
  document.documentElement.setAttribute(
    "data-check", problems.length ? "failed " + problems.join("; ") : "ok " + images.length + " figures");
});
"""


def sweep_command(sweep_dir: Path) -> tuple[str | None, Path | None]:
    """The command that ran the sweep (from Hydra's ``multirun.yaml``) and its experiment file, if one was used
    and can be found; ``(None, None)`` when the folder has no ``multirun.yaml``."""
    path = sweep_dir / "multirun.yaml"
    if not path.is_file():
        return None, None
    try:
        config = OmegaConf.load(path)
        overrides = [str(o) for o in OmegaConf.select(config, "hydra.overrides.task", default=[]) or []]
        sources = OmegaConf.select(config, "hydra.runtime.config_sources", default=[]) or []
    except Exception:  # a torn or foreign file only costs the command line
        return None, None
    command = "benchmr -m " + " ".join(overrides)
    experiment = None
    for override in overrides:
        match = re.fullmatch(r"\+?sweep=(\S+)", override)
        if match is None:
            continue
        for source in sources:
            folder = str(source.get("path", ""))
            candidate = Path(folder.removeprefix("file://")) / f"{match.group(1)}.yaml"
            if candidate.is_file():
                experiment = candidate
                break
        bundled = sweep_dir / "experiment" / f"{match.group(1)}.yaml"  # a result bundle's copy (report/bundle.py)
        if experiment is None and bundled.is_file():
            experiment = bundled
    return command, experiment


def _inline(text: str) -> str:
    """Markdown's inline code (backticks) and links to files of the report, escaped."""
    escaped = html.escape(text)
    escaped = re.sub(r"`([^`]+)`", r"<code>\1</code>", escaped)
    return re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", r'<a href="\2">\1</a>', escaped)


def _number_cell(text: str) -> str:
    """A number cell; a value with its interval (``52.71 [49.18, 56.33]``) on two lines, so the summary's table
    stays narrow (fits a 1,400 px window)."""
    interval = re.fullmatch(r"(\S+) (\[[^\]]*\])", text)
    if interval is None:
        return _inline(text)
    return f'{_inline(interval.group(1))}<span class="interval">{_inline(interval.group(2))}</span>'


def markdown_to_html(text: str) -> str:
    """The summary's Markdown (tables, lists, ``####`` headings, paragraphs; what :mod:`.tables` writes) as HTML."""
    out: list[str] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("|"):
            rows = []
            while i < len(lines) and lines[i].startswith("|"):
                rows.append([cell.strip() for cell in lines[i].strip().strip("|").split(" | ")])
                i += 1
            right = [cell.endswith(":") and not cell.startswith(":") for cell in rows[1]] if len(rows) > 1 else []
            out.append('<div class="wide"><table><thead><tr>')
            out.append("".join(f"<th>{_inline(c)}</th>" for c in rows[0]) + "</tr></thead>")
            out.append("<tbody>")
            for row in rows[2:]:
                cells = [
                    f'<td class="number">{_number_cell(c)}</td>' if k < len(right) and right[k] else
                    f"<td>{_inline(c)}</td>"
                    for k, c in enumerate(row)
                ]
                out.append("<tr>" + "".join(cells) + "</tr>")
            out.append("</tbody></table></div>")
            continue
        if line.startswith("- "):
            out.append("<ul>")
            while i < len(lines) and lines[i].startswith("- "):
                out.append(f"<li>{_inline(lines[i][2:])}</li>")
                i += 1
            out.append("</ul>")
            continue
        heading = re.match(r"(#{1,6}) (.*)", line)
        if heading:
            level = min(6, len(heading.group(1)) + 1)
            out.append(f"<h{level}>{_inline(heading.group(2))}</h{level}>")
        elif line.strip():
            out.append(f'<p class="note">{_inline(line)}</p>')
        i += 1
    return "\n".join(out)


def html_page(
    title: str,
    overview: Sequence[str],
    summary_markdown: str | None,
    figures: Mapping[str, tuple[Path, Sequence[str]]],
    left_out: Mapping[str, str],
    sweep_dir: Path,
    runs: pd.DataFrame,
    files: Sequence[Path],
    superseded: Sequence[str] = (),
) -> str:
    """The page: ``overview`` lines, the summary, the figures (``name -> (png, notes)``, embedded), what was left
    out, the records that reruns replaced (``superseded``: one line each), the command and experiment file of the
    sweep, the machine and versions, and links to the table files."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        f"<title>{html.escape(title)}</title>",
        f"<style>{_STYLE}</style>",
        f"<script>{_CHECK}</script>",
        "</head><body>",
        f"<h1>{html.escape(title)}</h1>",
        *(f"<p>{_inline(line)}</p>" for line in overview),
    ]
    command, experiment = sweep_command(sweep_dir)
    parts.append("<h2>Sweep</h2>")
    if command is not None:
        parts.append(f"<p>Command:</p><pre>{html.escape(command)}</pre>")
    else:
        parts.append(f'<p class="note">No multirun.yaml in {html.escape(str(sweep_dir))}: the command is unknown.</p>')
    if experiment is not None:
        parts.append(f"<p>Experiment file <code>{html.escape(str(experiment))}</code>:</p>")
        parts.append(f"<pre>{html.escape(experiment.read_text())}</pre>")
    parts += ["<h2>Machine and versions</h2>", "<table><tbody>"]
    raw = runs[runs["variant"] == "raw"]
    for column, label in (("host", "host"), ("cpu", "CPU"), ("benchmr_version", "benchmr"),
                          ("ompl_version", "OMPL"), ("git_revision", "git revision")):  # fmt: skip
        values = sorted(raw[column].dropna().astype(str).unique()) if column in raw.columns else []
        parts.append(f"<tr><th>{label}</th><td>{html.escape(', '.join(values) or 'unknown')}</td></tr>")
    parts.append("</tbody></table>")
    if summary_markdown is not None:
        parts += ["<h2>Summary</h2>", markdown_to_html(summary_markdown)]
    parts.append("<h2>Figures</h2>")
    for name, (png, notes) in figures.items():
        data = base64.b64encode(png.read_bytes()).decode("ascii")
        parts.append(
            f'<figure id="{html.escape(name)}"><img alt="{html.escape(name)}" src="data:image/png;base64,{data}">'
        )
        caption = f'<b>{html.escape(name)}</b> (<a href="{html.escape(name)}.pdf">PDF</a>)'
        if notes:
            caption += "<ul>" + "".join(f"<li>{_inline(note)}</li>" for note in notes) + "</ul>"
        parts.append(f"<figcaption>{caption}</figcaption></figure>")
    if not figures:
        parts.append('<p class="note">(none drawn)</p>')
    if left_out:
        parts += ["<h2>Left out</h2>", "<ul>"]
        parts += [f"<li><b>{html.escape(name)}</b>: {_inline(why)}</li>" for name, why in left_out.items()]
        parts.append("</ul>")
    if superseded:
        parts += ["<h2>Superseded records</h2>",
                  f"<p>{len(superseded)} earlier record{'s' if len(superseded) > 1 else ''} that reruns replaced "
                  "(their config or inputs changed), kept and not counted above:</p>", "<ul>"]
        parts += [f"<li><code>{html.escape(line)}</code></li>" for line in superseded]
        parts.append("</ul>")
    parts += ["<h2>Files</h2>", "<ul>"]
    parts += [f'<li><a href="{html.escape(p.name)}">{html.escape(p.name)}</a></li>' for p in files]
    parts += ["</ul>", "</body></html>"]
    return "\n".join(parts) + "\n"
