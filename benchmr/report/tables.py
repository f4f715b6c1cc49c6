"""Summary tables like the paper's: per planner (and steer function / smoother where the sweep varies them).

Shares (found, exact, collision-free) are percentages of the runs that count (status not invalid_scenario or
error); exact and collision-free also require a path. The planning time is the mean ± std over those runs
(for a smoothed path, planning time plus smoothing time, as Bench-MR's smoother statistics); the path metrics
are the mean ± std over the paths found. A standard deviation needs two values; with one it is left out.
"""

from __future__ import annotations

import math

import pandas as pd

from benchmr.report.table import counted, variant_view, varying

#: the summary columns: (metric, heading, decimals)
SUMMARY_METRICS = (
    ("planning_time", "planning time (s)", 3),
    ("path_length", "path length (m)", 2),
    ("max_curvature", "max curvature (1/m)", 3),
    ("mean_clearance", "mean clearance (m)", 2),
    ("cusps", "cusps", 2),
)
SHARES = (("found", "found %"), ("exact", "exact %"), ("collision_free", "collision-free %"))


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


def summary_statistics(runs: pd.DataFrame) -> pd.DataFrame:
    """Numbers of the summary: per group, ``runs``, the three shares (%) and ``<metric>_mean``/``<metric>_std``."""
    keys = summary_keys(runs)
    variants = ["raw", "smoothed"] if "variant" in keys else ["raw"]
    frames = []
    for variant in variants:
        view = variant_view(runs, variant)
        view["planning_time"] = view["planning_time"].astype(float)
        if variant == "smoothed":
            view["planning_time"] = view["planning_time"] + view["smoothing_time"].astype(float).fillna(0.0)
        frames.append(view)
    rows = pd.concat(frames, ignore_index=True)
    found = rows["found"].fillna(False).astype(bool)
    table = []
    for key, group in rows.groupby(keys, sort=True):
        entry = dict(zip(keys, key if isinstance(key, tuple) else (key,), strict=True))
        entry["runs"] = len(group)
        ok = found.loc[group.index]
        for column, _ in SHARES:
            hit = ok if column == "found" else ok & group[column].fillna(False).astype(bool)
            entry[column] = 100.0 * hit.mean()
        for metric, _, _ in SUMMARY_METRICS:
            values = group[metric].astype(float) if metric == "planning_time" else group.loc[ok, metric].astype(float)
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
        cells += [f"{row[c]:.0f}" for c, _ in SHARES]
        cells += [_mean_std(row[f"{m}_mean"], row[f"{m}_std"], d, plus_minus) for m, _, d in SUMMARY_METRICS]
        lines.append(cells)
    return lines


def _headings(keys: list[str]) -> list[str]:
    return [*keys, "runs", *(h for _, h in SHARES), *(h for _, h, _ in SUMMARY_METRICS)]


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


def console_summary(runs: pd.DataFrame) -> str:
    """A one-screen table per planner (and steer function where it varies) of the raw paths: runs, found,
    exact and collision-free shares (%), median path length (m, over found paths) and median planning time (s)."""
    raw = variant_view(runs, "raw")
    keys = ["planner"] + (["steer"] if varying(raw, "steer") else [])
    headings = [*keys, "runs", "found %", "exact %", "free %", "median length m", "median time s"]
    rows = []
    for key, group in raw.groupby(keys, sort=True):
        found = group["found"].fillna(False).astype(bool)
        lengths = group.loc[found, "path_length"].astype(float).dropna()
        times = group["planning_time"].astype(float).dropna()
        rows.append(
            [
                *map(str, key if isinstance(key, tuple) else (key,)),
                str(len(group)),
                f"{100 * found.mean():.0f}",
                f"{100 * (found & group['exact'].fillna(False).astype(bool)).mean():.0f}",
                f"{100 * (found & group['collision_free'].fillna(False).astype(bool)).mean():.0f}",
                f"{lengths.median():.2f}" if len(lengths) else "-",
                f"{times.median():.3f}" if len(times) else "-",
            ]
        )
    excluded = int((runs["variant"] == "raw").sum()) - len(raw)
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(headings)]
    lines = [
        "  ".join(
            h.ljust(w) if i < len(keys) else h.rjust(w) for i, (h, w) in enumerate(zip(headings, widths, strict=True))
        )
    ]
    lines.append("  ".join("-" * w for w in widths))
    for row in rows:
        lines.append(
            "  ".join(
                c.ljust(w) if i < len(keys) else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths, strict=True))
            )
        )
    if not rows:
        lines.append("(no run counts: every run ended invalid_scenario or error)")
    if excluded:
        lines.append(f"({excluded} run(s) with status invalid_scenario or error not counted)")
    return "\n".join(lines)
