"""Summary tables like the paper's: per planner (and steer function / smoother where the sweep varies them).

Shares (found, exact, collision-free) are percentages of the runs that count (status not invalid_scenario or
error); exact and collision-free also require a path. The planning time is the mean ± std over those runs
(for a smoothed path, planning time plus smoothing time, as Bench-MR's smoother statistics); the path metrics
are the mean ± std over the paths found. A standard deviation needs two values; with one it is left out.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import pandas as pd

from benchmr.metrics.definitions import Metric, MetricMapping
from benchmr.report.table import counted, variant_view, varying

#: the summary's metric columns: the metrics shown in the "summary" view, by name (heading: the label, with the
#: metric's decimals; effort metrics over all the runs that count, the others over the paths found)
SUMMARY_METRICS: Mapping[str, Metric] = MetricMapping(lambda m: m, where=lambda m: "summary" in m.shown_in)
#: the share columns: the outcome metrics, by name, with their headings
SHARES: Mapping[str, str] = MetricMapping(lambda m: f"{m.label} %", where=lambda m: m.kind == "outcome")


def summary_keys(runs: pd.DataFrame) -> list[str]:
    """The grouping of the summary: the environment where it varies (as the paper's tables, one block per
    environment: path lengths of different maps do not pool), the planner, then steer and smoother where they
    vary, then the path variant where smoothers ran."""
    rows = counted(runs)
    keys = (["env"] if varying(rows, "env") else []) + ["planner"]
    keys += [c for c in ("steer", "smoother") if varying(rows, c)]
    if (rows["variant"] == "smoothed").any():
        keys.append("variant")
    return keys


def variant_rows(runs: pd.DataFrame, smoothed: bool) -> pd.DataFrame:
    """The counted runs as rows of the raw variant and, with ``smoothed``, also of the smoothed one (see
    :func:`benchmr.report.table.variant_view`); the smoothed planning time includes the smoothing time (s)."""
    frames = []
    for variant in ["raw", "smoothed"] if smoothed else ["raw"]:
        view = variant_view(runs, variant)
        view["planning_time"] = view["planning_time"].astype(float)
        if variant == "smoothed":
            view["planning_time"] = view["planning_time"] + view["smoothing_time"].astype(float).fillna(0.0)
        frames.append(view)
    return pd.concat(frames, ignore_index=True)


def summary_statistics(runs: pd.DataFrame) -> pd.DataFrame:
    """Numbers of the summary: per group, ``runs``, the three shares (%) and ``<metric>_mean``/``<metric>_std``."""
    keys = summary_keys(runs)
    rows = variant_rows(runs, smoothed="variant" in keys)
    found = rows["found"].fillna(False).astype(bool)
    table = []
    for key, group in rows.groupby(keys, sort=True):
        entry = dict(zip(keys, key if isinstance(key, tuple) else (key,), strict=True))
        entry["runs"] = len(group)
        ok = found.loc[group.index]
        for column in SHARES:
            hit = ok if column == "found" else ok & group[column].fillna(False).astype(bool)
            entry[column] = 100.0 * hit.mean()
        for metric, definition in SUMMARY_METRICS.items():
            over = group if definition.kind == "effort" else group.loc[ok]
            values = over[metric].astype(float)
            values = values.dropna()
            entry[f"{metric}_mean"] = values.mean() if len(values) else math.nan
            entry[f"{metric}_std"] = values.std() if len(values) > 1 else math.nan
        table.append(entry)
    return pd.DataFrame(table)


def _mean_std(mean: float, std: float, decimals: int, plus_minus: str) -> str:
    if math.isnan(mean):
        return "–"
    if math.isnan(std):
        return f"{mean:.{decimals}f}"
    return f"{mean:.{decimals}f}{plus_minus}{std:.{decimals}f}"


def _formatted(stats: pd.DataFrame, keys: list[str], plus_minus: str) -> list[list[str]]:
    lines = []
    for _, row in stats.iterrows():
        cells = [str(row[k]) for k in keys] + [str(int(row["runs"]))]
        cells += [f"{row[c]:.0f}" for c in SHARES]
        cells += [
            _mean_std(row[f"{m}_mean"], row[f"{m}_std"], d.decimals, plus_minus) for m, d in SUMMARY_METRICS.items()
        ]
        lines.append(cells)
    return lines


def _headings(keys: list[str]) -> list[str]:
    return [*keys, "runs", *SHARES.values(), *(d.label for d in SUMMARY_METRICS.values())]


#: what the summary's numbers are, printed under the Markdown table and as a comment above the LaTeX one
SUMMARY_CAPTION = (
    "Shares in % of the runs that count (exact and collision-free need a path found); planning time mean ± std "
    "over those runs (with the smoothing time for smoothed paths), path metrics mean ± std over the paths found."
)


def summary_markdown(runs: pd.DataFrame) -> str:
    """The summary as a Markdown table (mean ± std; numbers right-aligned), with a one-line caption."""
    keys = summary_keys(runs)
    headings = _headings(keys)
    rules = [":---" if i < len(keys) else "---:" for i in range(len(headings))]
    lines = ["| " + " | ".join(headings) + " |", "| " + " | ".join(rules) + " |"]
    lines += ["| " + " | ".join(cells) + " |" for cells in _formatted(summary_statistics(runs), keys, " ± ")]
    return "\n".join([*lines, "", SUMMARY_CAPTION]) + "\n"


def latex_escape(text: str) -> str:
    """Escape LaTeX's special characters in plain text."""
    replacements = {
        "\\": r"\textbackslash{}",
        "&": r"\&",
        "%": r"\%",
        "$": r"\$",
        "#": r"\#",
        "_": r"\_",
        "{": r"\{",
        "}": r"\}",
        "~": r"\textasciitilde{}",
        "^": r"\textasciicircum{}",
    }
    return "".join(replacements.get(ch, ch) for ch in text)


def summary_latex(runs: pd.DataFrame) -> str:
    """The summary as a LaTeX ``tabular`` (booktabs rules, a rule between environments), mean ± std in math
    mode."""
    keys = summary_keys(runs)
    headings = [latex_escape(h) for h in _headings(keys)]
    lines = [
        r"% benchmr summary: needs \usepackage{booktabs}",
        f"% {SUMMARY_CAPTION}",
        r"\begin{tabular}{" + "l" * len(keys) + "r" * (len(headings) - len(keys)) + "}",
        r"\toprule",
        " & ".join(headings) + r" \\",
        r"\midrule",
    ]
    block = None
    for cells in _formatted(summary_statistics(runs), keys, r" \pm "):
        if keys[0] == "env" and block is not None and cells[0] != block:
            lines.append(r"\midrule")  # one block per environment
        block = cells[0]
        text = [latex_escape(c) for c in cells[: len(keys)]]
        text += [c if c == "–" else f"${c}$" for c in cells[len(keys) :]]
        lines.append(" & ".join(text).replace("–", "--") + r" \\")
    lines += [r"\bottomrule", r"\end{tabular}"]
    return "\n".join(lines) + "\n"


#: the most rows :func:`console_summary` prints before it pools a factor
CONSOLE_MAX_ROWS = 25
#: the factors :func:`console_summary` pools, least important first, to stay within :data:`CONSOLE_MAX_ROWS`
CONSOLE_POOLING_ORDER = ("smoother", "steer", "env", "variant")


def console_keys(runs: pd.DataFrame, max_rows: int = CONSOLE_MAX_ROWS) -> tuple[list[str], dict[str, int]]:
    """The grouping of :func:`console_summary`: the summary's (:func:`summary_keys`), less the factors of
    :data:`CONSOLE_POOLING_ORDER` that have to be pooled so that at most ``max_rows`` rows remain (the planner is
    never pooled), and the pooled factors with their number of values."""
    keys = summary_keys(runs)
    rows = variant_rows(runs, smoothed="variant" in keys)
    pooled: dict[str, int] = {}
    for factor in CONSOLE_POOLING_ORDER:
        if len(rows[keys].drop_duplicates()) <= max_rows:
            break
        if factor in keys:
            keys.remove(factor)
            pooled[factor] = int(rows[factor].nunique())
    return keys, pooled


def console_statistics(runs: pd.DataFrame, keys: list[str]) -> pd.DataFrame:
    """The numbers of :func:`console_summary` grouped by ``keys``: ``runs``, the shares ``found``, ``exact`` and
    ``collision_free`` (%), ``median_length`` (m, over the paths found) and ``median_time`` (s, over the runs)."""
    rows = variant_rows(runs, smoothed="variant" in keys)
    table = []
    for key, group in rows.groupby(keys, sort=True):
        found = group["found"].fillna(False).astype(bool)
        lengths = group.loc[found, "path_length"].astype(float).dropna()
        entry = dict(zip(keys, key if isinstance(key, tuple) else (key,), strict=True))
        entry["runs"] = len(group)
        for column in SHARES:
            hit = found if column == "found" else found & group[column].fillna(False).astype(bool)
            entry[column] = 100.0 * hit.mean()
        entry["median_length"] = lengths.median() if len(lengths) else math.nan
        entry["median_time"] = group["planning_time"].astype(float).median()
        table.append(entry)
    return pd.DataFrame(table, columns=[*keys, "runs", *SHARES, "median_length", "median_time"])


def console_summary(runs: pd.DataFrame, max_rows: int = CONSOLE_MAX_ROWS) -> str:
    """A one-screen table grouped as the summary (:func:`summary_keys`: environment, planner, steer function
    and smoother where they vary, raw and smoothed paths where smoothers ran): runs, found, exact and
    collision-free shares (%), median path length (m, over the paths found) and median planning time (s, with
    the smoothing time for smoothed paths). With more than ``max_rows`` rows, the least important factors are
    pooled (:data:`CONSOLE_POOLING_ORDER`) and a footer line says which."""
    keys, pooled = console_keys(runs, max_rows)
    stats = console_statistics(runs, keys)
    headings = [*keys, "runs", *SHARES.values(), "median length m", "median time s"]
    rows = [
        [
            *(str(entry[k]) for k in keys),
            str(int(entry["runs"])),
            *(f"{entry[c]:.0f}" for c in SHARES),
            "-" if math.isnan(entry["median_length"]) else f"{entry['median_length']:.2f}",
            "-" if math.isnan(entry["median_time"]) else f"{entry['median_time']:.3f}",
        ]
        for _, entry in stats.iterrows()
    ]
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(headings)]

    def line(cells: list[str]) -> str:
        return "  ".join(
            c.ljust(w) if i < len(keys) else c.rjust(w) for i, (c, w) in enumerate(zip(cells, widths, strict=True))
        )

    lines = [line(headings), "  ".join("-" * w for w in widths), *map(line, rows)]
    if not rows:
        lines.append("(no run counts: every run ended invalid_scenario or error)")
    if pooled:
        what = [f"{factor} ({count} values)" for factor, count in pooled.items() if factor != "variant"]
        text = f"pooled over {', '.join(what)}" if what else ""
        if "variant" in pooled:
            text += ("; " if text else "") + "raw paths only"
        lines.append(f"({text} to keep within {max_rows} rows; the report's summary.md has every group)")
    excluded = int((runs["variant"] == "raw").sum()) - len(variant_view(runs, "raw"))
    if excluded:
        lines.append(f"({excluded} run(s) with status invalid_scenario or error not counted)")
    return "\n".join(lines)
