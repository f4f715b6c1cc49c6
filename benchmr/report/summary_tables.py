"""Summary tables: per planner (and per environment, swept parameter, steer function and smoother where the sweep
varies them), with intervals and tests (:mod:`benchmr.report.statistics`).

Which runs count: every run whose status is not invalid_scenario or error. Success is an exact, collision-free
path (found, within the goal tolerance and passing the dense re-check: :func:`benchmr.report.runs_table.succeeded`);
its share gets Wilson's 95 % interval, and the share of colliding paths (exact but failing the re-check) is shown
beside it. Quality metrics are taken over the successful paths only (an approximate path that stops short of the
goal would look short, a colliding one that cuts through a wall too: their quality is missing, never pooled);
the planning time over every run that counts, an unsolved run censored at its time limit (it enters medians and
rank tests as larger than every measured time). Medians carry a 95 % interval from order statistics (ten runs or
more per group: six at the least), n stated. Planners are compared pairwise within each group (Wilcoxon
signed-rank over runs on the same scenario and seed, Mann-Whitney otherwise; Holm-adjusted over the comparisons
of one metric; Cliff's delta); where the sweep varies a planner's sampler (any categorical parameter), the
objective or the smoother, the values of that axis are compared the same way within each planner (Fig. 9: PRM*
uniform against Halton; Fig. 10: PRM's objectives). Planners are ranked over all scenarios with Friedman's test
(Nemenyi's critical difference). The mean ± std table of the paper stays, over the same rows.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import cast

import pandas as pd

from benchmr.metrics.definitions import Metric, MetricMapping
from benchmr.metrics.definitions import metric as metric_definition
from benchmr.report import statistics
from benchmr.report.runs_table import collided, counted, planner_choices, succeeded, swept_axes, variant_view, varying

#: the summary's metric columns: the metrics shown in the "summary" view, by name (heading: the label, with the
#: metric's decimals; effort metrics over all the runs that count, the others over the exact paths)
SUMMARY_METRICS: Mapping[str, Metric] = MetricMapping(lambda m: m, where=lambda m: "summary" in m.shown_in)
#: the share columns: the outcome metrics, by name, with their headings
SHARES: Mapping[str, str] = MetricMapping(lambda m: f"{m.label} %", where=lambda m: m.kind == "outcome")
#: the metric that an unsolved run enters as censored at its time limit (the others: missing)
CENSORED_METRIC = "planning_time"


def summary_keys(runs: pd.DataFrame) -> list[str]:
    """The grouping of the summary: the environment where it varies (as the paper's tables, one block per
    environment: path lengths of different maps do not pool), the swept parameters
    (:func:`benchmr.report.runs_table.swept_axes`), the planner, then steer, smoother, objective and the planner's
    categorical parameters (its sampler) where they vary, then the path variant where smoothers ran."""
    rows = counted(runs)
    keys = (["env"] if varying(rows, "env") else []) + swept_axes(rows) + ["planner"]
    keys += [c for c in ("steer", "smoother", "objective") if varying(rows, c)] + planner_choices(rows)
    if (rows["variant"] == "smoothed").any():
        keys.append("variant")
    return list(dict.fromkeys(keys))  # a sampler is both a swept axis and a planner choice: once


def variant_rows(runs: pd.DataFrame, smoothed: bool) -> pd.DataFrame:
    """The counted runs as rows of the raw variant and, with ``smoothed``, also of the smoothed one (see
    :func:`benchmr.report.runs_table.variant_view`); the smoothed planning time includes the smoothing time (s)."""
    frames = []
    for variant in ["raw", "smoothed"] if smoothed else ["raw"]:
        view = variant_view(runs, variant)
        view["planning_time"] = view["planning_time"].astype(float)
        if variant == "smoothed":
            view["planning_time"] = view["planning_time"] + view["smoothing_time"].astype(float).fillna(0.0)
        frames.append(view)
    return pd.concat(frames, ignore_index=True)


def statistic_rows(runs: pd.DataFrame, keys: Sequence[str]) -> pd.DataFrame:
    """The rows the statistics are taken over: the counted runs (raw and, where ``keys`` has ``variant``,
    smoothed), each summary metric as a float; quality metrics NaN where the path is not a success
    (:func:`benchmr.report.runs_table.succeeded`), the planning time +inf (censored) where the run did not succeed."""
    rows = variant_rows(runs, smoothed="variant" in keys).copy()
    exact = succeeded(rows)
    for metric, definition in SUMMARY_METRICS.items():
        values = rows[metric].astype(float)
        if metric == CENSORED_METRIC:
            rows[metric] = values.where(exact, math.inf)
        elif definition.kind != "effort":
            rows[metric] = values.where(exact)
        else:
            rows[metric] = values
    rows["seed"] = rows["seed"].astype(int)
    return rows


def _key_dict(keys: Sequence[str], key: object) -> dict[str, object]:
    return dict(zip(keys, key if isinstance(key, tuple) else (key,), strict=True))


def summary_statistics(runs: pd.DataFrame) -> pd.DataFrame:
    """Numbers of the summary, per group: ``runs``, ``success`` (%, exact and collision-free) with
    ``success_low``/``success_high`` (%, Wilson's interval), the three outcome shares (%), ``colliding`` (%, exact
    paths that fail the re-check) and ``colliding_paths``, ``successes``, and for each summary metric
    ``<metric>_median``, ``<metric>_low``, ``<metric>_high`` (95 %; +inf: censored), ``<metric>_n`` and
    ``<metric>_mean`` / ``<metric>_std`` (quality over the successes; the planning time's mean over the runs, its
    median censored)."""
    keys = summary_keys(runs)
    rows = statistic_rows(runs, keys)
    raw_times = variant_rows(runs, smoothed="variant" in keys)["planning_time"].astype(float)
    found = rows["found"].fillna(False).astype(bool)
    table = []
    for key, group in rows.groupby(keys, sort=True, dropna=False):
        entry = _key_dict(keys, key)
        entry["runs"] = len(group)
        ok = found.loc[group.index]
        for column in SHARES:
            hit = ok if column == "found" else ok & group[column].fillna(False).astype(bool)
            entry[column] = 100.0 * hit.mean()
        successes = int(succeeded(group).sum())
        low, high = statistics.wilson_interval(successes, len(group))
        entry["success"] = 100.0 * successes / len(group)
        entry["success_low"], entry["success_high"] = 100.0 * low, 100.0 * high
        entry["successes"] = successes
        colliding = int(collided(group).sum())
        entry["colliding_paths"], entry["colliding"] = colliding, 100.0 * colliding / len(group)
        for metric in SUMMARY_METRICS:
            values = group[metric].dropna()
            entry[f"{metric}_n"] = len(values)
            median, low, high = statistics.median_interval(values.to_numpy())
            entry[f"{metric}_median"], entry[f"{metric}_low"], entry[f"{metric}_high"] = median, low, high
            plain = raw_times.loc[group.index].dropna() if metric == CENSORED_METRIC else values
            entry[f"{metric}_mean"] = plain.mean() if len(plain) else math.nan
            entry[f"{metric}_std"] = plain.std() if len(plain) > 1 else math.nan
        table.append(entry)
    return pd.DataFrame(table)


def _number(value: float, decimals: int, limit: str = "> limit") -> str:
    if math.isnan(value):
        return "–"
    if math.isinf(value):
        return limit
    return f"{value:.{decimals}f}"


def _median_cell(row: Mapping[str, object], metric: str, decimals: int) -> str:
    median = float(row[f"{metric}_median"])  # type: ignore[arg-type]
    if math.isnan(median):
        return "–"
    low, high = float(row[f"{metric}_low"]), float(row[f"{metric}_high"])  # type: ignore[arg-type]
    interval = "" if math.isnan(low) else f" [{_number(low, decimals)}, {_number(high, decimals)}]"
    return f"{_number(median, decimals)}{interval}"


def _mean_std(mean: float, std: float, decimals: int, plus_minus: str) -> str:
    if math.isnan(mean):
        return "–"
    if math.isnan(std):
        return f"{mean:.{decimals}f}"
    return f"{mean:.{decimals}f}{plus_minus}{std:.{decimals}f}"


def _key_cells(row: Mapping[str, object], keys: Sequence[str]) -> list[str]:
    from benchmr.report.figures.common import value_text

    return ["–" if pd.isna(row[k]) else value_text(row[k]) for k in keys]


def _median_rows(stats: pd.DataFrame, keys: list[str]) -> list[list[str]]:
    lines = []
    for _, row in stats.iterrows():
        cells = [*_key_cells(row, keys), str(int(row["runs"]))]
        cells.append(f"{row['success']:.0f} [{row['success_low']:.0f}, {row['success_high']:.0f}]")
        cells += [f"{row[c]:.0f}" for c in SHARES]
        cells.append(_colliding_cell(row))
        cells.append(str(int(row["successes"])))
        cells += [_median_cell(row, m, d.decimals) for m, d in SUMMARY_METRICS.items()]
        lines.append(cells)
    return lines


def _median_headings(keys: list[str]) -> list[str]:
    return [*keys, "runs", "success % [95 % CI]", *SHARES.values(), COLLIDING_HEADING, "successes",
            *(d.label for d in SUMMARY_METRICS.values())]


#: the heading of the colliding share: exact paths that fail the dense re-check, % of the runs (and how many)
COLLIDING_HEADING = "colliding % (n)"


def _colliding_cell(row: Mapping[str, object]) -> str:
    share, count = float(cast(float, row["colliding"])), int(cast(float, row["colliding_paths"]))
    return f"{share:.0f} ({count})"


def _mean_rows(stats: pd.DataFrame, keys: list[str], plus_minus: str) -> list[list[str]]:
    lines = []
    for _, row in stats.iterrows():
        cells = [*_key_cells(row, keys), str(int(row["runs"]))]
        cells += [f"{row['success']:.0f}", *(f"{row[c]:.0f}" for c in SHARES), _colliding_cell(row)]
        cells += [
            _mean_std(row[f"{m}_mean"], row[f"{m}_std"], d.decimals, plus_minus) for m, d in SUMMARY_METRICS.items()
        ]
        lines.append(cells)
    return lines


def _headings(keys: list[str]) -> list[str]:
    return [*keys, "runs", "success %", *SHARES.values(), COLLIDING_HEADING,
            *(d.label for d in SUMMARY_METRICS.values())]


#: what the median table's numbers are, printed under it
MEDIAN_CAPTION = (
    "Success: exact and collision-free paths, % of the runs that count, with Wilson's 95 % interval; colliding: "
    "exact paths that fail the dense re-check, % of the runs (how many), never a success. Path metrics: median "
    "[95 % interval from order statistics] over the successes (approximate and colliding paths are left out, not "
    "pooled; an interval needs 6 paths or more). Planning time: median over every run that counts, a run without "
    "success censored at its time limit ('> limit': the value lies beyond it)."
)
#: what the paper-style table's numbers are
SUMMARY_CAPTION = (
    "As the paper's tables: shares in % of the runs that count (exact and collision-free need a path found; "
    "success: both; colliding: exact, not collision-free); planning time mean ± std over those runs (with the "
    "smoothing time for smoothed paths), path metrics mean ± std over the successes."
)


def _markdown_table(headings: list[str], rows: list[list[str]], keys: int) -> list[str]:
    rules = [":---" if i < keys else "---:" for i in range(len(headings))]
    lines = ["| " + " | ".join(headings) + " |", "| " + " | ".join(rules) + " |"]
    return lines + ["| " + " | ".join(cells) + " |" for cells in rows]


def comparison_groups(keys: Sequence[str]) -> list[str]:
    """What the pairwise comparisons are made within: the summary's groups without the planner."""
    return [k for k in keys if k != "planner"]


#: the summary keys whose values are compared within a planner when the sweep varies them (besides the planner's
#: categorical parameters, ``planner.<key>``): objectives, smoothers (their smoothed paths), steer functions, and
#: the path variant (a run's smoothed path against its own raw path: paired on the run)
COMPARED_AXES = ("objective", "smoother", "steer", "variant")


def compared_axes(keys: Sequence[str]) -> list[tuple[str, list[str]]]:
    """The varied axes of the summary ``keys`` compared within a planner (:data:`COMPARED_AXES`, the planner's
    categorical parameters such as its sampler), each with what it is compared within: the other keys."""
    axes = [k for k in keys if k in COMPARED_AXES or k.startswith("planner.")]
    return [(axis, [k for k in keys if k != axis]) for axis in axes]


def all_comparisons(runs: pd.DataFrame, rows: pd.DataFrame | None = None) -> list[statistics.Comparison]:
    """Every pairwise comparison of planners on each summary metric within each group, and of the values of each
    compared axis within each planner (:func:`compared_axes`; smoothers on their smoothed paths only: the raw
    paths they start from do not differ by smoother), Holm-adjusted per metric; ``rows``: :func:`statistic_rows`
    of ``runs``, if already computed."""
    keys = summary_keys(runs)
    rows = statistic_rows(runs, keys) if rows is None else rows
    found: list[statistics.Comparison] = []
    for metric in SUMMARY_METRICS:
        per_metric = statistics.compare_values(rows, metric, "planner", comparison_groups(keys))
        for axis, within in compared_axes(keys):
            part = rows[rows["variant"] == "smoothed"] if axis == "smoother" and "variant" in within else rows
            per_metric += statistics.compare_values(part, metric, axis, within)
        found += statistics.holm_adjusted(per_metric)
    return found


def _axis_label(by: str) -> str:
    """How a compared axis names its values in sentences: ``sampler`` for ``planner.sampler``, ``path`` for the
    variant (raw, smoothed)."""
    return "path" if by == "variant" else by.removeprefix("planner.")


def _value_name(by: str, value: str) -> str:
    """A compared value in a sentence: the planner's name, ``the smoothed path``, ``steer dubins``."""
    if by == "planner":
        return value
    return f"the {value} path" if by == "variant" else f"{_axis_label(by)} {value}"


def friedman_groups(keys: Sequence[str]) -> list[str]:
    """What the Friedman ranks are taken within: the comparison groups without the environment (ranks pool
    scenarios)."""
    return [k for k in comparison_groups(keys) if k != "env"]


def all_friedman(
    runs: pd.DataFrame, rows: pd.DataFrame | None = None
) -> list[tuple[dict[str, object], statistics.FriedmanResult]]:
    """Friedman's test of each summary metric within each group of :func:`friedman_groups` (3 planners or more);
    ``rows``: :func:`statistic_rows` of ``runs``, if already computed."""
    keys = summary_keys(runs)
    rows = statistic_rows(runs, keys) if rows is None else rows
    groups = friedman_groups(keys)
    results = []
    for key, group in rows.groupby(groups, sort=True, dropna=False) if groups else [((), rows)]:
        for metric, definition in SUMMARY_METRICS.items():
            result = statistics.friedman_ranks(group, metric, lower_is_better=definition.lower_is_better is not False)
            if result is not None:
                results.append((_key_dict(groups, key) if groups else {}, result))
    return results


def _p_text(p: float) -> str:
    if math.isnan(p):
        return "–"
    return "< 0.001" if p < 0.001 else f"{p:.3f}"


def _p_equation(p: float) -> str:
    """``< 0.001`` or ``= 0.012``."""
    text = _p_text(p)
    return text if text.startswith("<") else f"= {text}"


def _group_words(group: Sequence[str], keys: Sequence[str]) -> str:
    return ", ".join(f"{k} {v}" for k, v in zip(keys, group, strict=True))


def significance_statements(comparisons: Sequence[statistics.Comparison], keys: Sequence[str]) -> list[str]:
    """One sentence per comparison significant at 5 % after Holm's correction, in the field's words."""
    lines = []
    for c in comparisons:
        if math.isnan(c.p_holm) or c.p_holm >= statistics.ALPHA:
            continue
        definition = metric_definition(c.metric)
        better = definition.lower_is_better is not False
        named = {v: _value_name(c.by, v) for v in (c.a, c.b)}
        median = {named[c.a]: c.median_a, named[c.b]: c.median_b}
        lower, higher = (named[c.a], named[c.b]) if c.delta < 0 else (named[c.b], named[c.a])
        unit = "" if definition.unit in ("1", "count") else f" {definition.unit}"
        where = _group_words(c.group, c.group_keys or keys)
        winner = lower if better else higher
        name = definition.label.split(" (")[0]
        test = (
            f"Wilcoxon signed-rank over {c.pairs} paired runs"
            if c.test == "wilcoxon"
            else f"Mann-Whitney U, n = {c.n_a} and {c.n_b}"
        )
        lines.append(
            f"{where + ': ' if where else ''}{lower}'s {name} is lower than {higher}'s "
            f"(median {_number(median[lower], definition.decimals)}{unit} vs "
            f"{_number(median[higher], definition.decimals)}{unit}; {test}; Holm-adjusted p {_p_equation(c.p_holm)}; "
            f"Cliff's δ = {-abs(c.delta):+.2f}, {statistics.effect_size_words(c.delta)}): {winner} is better."
        )
    return lines


def _comparison_rows(comparisons: Sequence[statistics.Comparison]) -> list[list[str]]:
    rows = []
    for c in comparisons:
        decimals = metric_definition(c.metric).decimals
        rows.append([
            *c.group, metric_definition(c.metric).label, f"{c.a} vs {c.b}",
            f"{_number(c.median_a, decimals)} vs {_number(c.median_b, decimals)}",
            f"{c.n_a} / {c.n_b}" + (f" ({c.pairs} paired)" if c.test == "wilcoxon" else ""),
            c.test, _p_text(c.p), _p_text(c.p_holm),
            "–" if math.isnan(c.delta) else f"{c.delta:+.2f} ({statistics.effect_size_words(c.delta)})",
        ])  # fmt: skip
    return rows


def comparison_blocks(
    comparisons: Sequence[statistics.Comparison], groups: Sequence[str]
) -> list[tuple[str, list[str], list[statistics.Comparison]]]:
    """The comparisons as tables ``(title, group columns, comparisons)``: the planners' (within ``groups``), then
    one per compared axis (its values within each planner), in the order first met; empty tables left out."""
    blocks: dict[str, tuple[str, list[str], list[statistics.Comparison]]] = {
        "planner": ("Pairwise comparisons", list(groups), [])}
    for c in comparisons:
        if c.by not in blocks:
            blocks[c.by] = (f"Pairwise comparisons of the {_axis_label(c.by)} values within a planner",
                            list(c.group_keys), [])
        blocks[c.by][2].append(c)
    return [block for block in blocks.values() if block[2]]


COMPARISON_CAPTION = (
    "Two-sided tests of a against b within each group: Wilcoxon signed-rank over runs on the same scenario and "
    f"seed (at least {statistics.MIN_PAIRS} pairs), Mann-Whitney U otherwise; p adjusted with Holm's method over "
    "the comparisons of one metric; Cliff's δ = P(a > b) − P(a < b) (negligible < 0.147 ≤ small < 0.33 ≤ medium "
    "< 0.474 ≤ large). Runs without success: censored at the time limit for the planning time, missing for path "
    "metrics."
)


@dataclass(frozen=True)
class Trend:
    """Spearman's rank correlation of a metric with a swept numeric parameter (``axis``: ``time_limit``, an
    ``env.<key>``) within one group (``group``: values of ``group_keys``); ``p_holm`` over the trends of one
    metric. ``success`` is the share of successful runs (each run 0 or 1)."""

    metric: str
    axis: str
    group: tuple[str, ...]
    group_keys: tuple[str, ...]
    n: int
    rho: float
    p: float
    p_holm: float = math.nan


#: the metric of a trend that is a run's success (1) or not (0), beside the summary metrics
SUCCESS = "success"


def trend_axes(runs: pd.DataFrame, keys: Sequence[str]) -> list[str]:
    """The numeric swept parameters among the summary ``keys`` (time limit, environment parameters that are
    physical quantities): each gets a trend test per group of the other keys."""
    from benchmr.report.runs_table import physical_parameters

    quantities, _ = physical_parameters(counted(runs))
    return [k for k in keys if k == "time_limit" or k in quantities]


def all_trends(runs: pd.DataFrame, rows: pd.DataFrame | None = None) -> list[Trend]:
    """Every trend (:class:`Trend`) of the success and the summary metrics along each :func:`trend_axes` axis,
    within each group of the other summary keys (the planner among them), Holm-adjusted per metric and axis."""
    from scipy import stats as scipy_stats

    keys = summary_keys(runs)
    axes = trend_axes(runs, keys)
    if not axes:
        return []
    rows = statistic_rows(runs, keys) if rows is None else rows
    rows = rows.assign(**{SUCCESS: succeeded(rows).astype(float)})
    found: list[Trend] = []
    for axis in axes:
        within = [k for k in keys if k != axis]
        for metric in [SUCCESS, *SUMMARY_METRICS]:
            part: list[Trend] = []
            for key, group in rows.groupby(within, sort=True, dropna=False) if within else [((), rows)]:
                values = group.assign(_x=pd.to_numeric(group[axis], errors="coerce"),
                                      _y=group[metric].astype(float)).dropna(subset=["_x", "_y"])
                if len(values) and bool((values.groupby(["scenario_id", "seed"])["_x"].nunique() >= 2).mean() >= 0.5):
                    values = values.assign(_y=values.groupby(["scenario_id", "seed"])["_y"].rank())  # within maps
                x = values["_x"].to_numpy(dtype=float)
                y = values["_y"].to_numpy(dtype=float)
                y = statistics._rankable(y, y)[0] if len(y) else y
                label = tuple(str(k) for k in (key if isinstance(key, tuple) else (key,)))
                if len(x) < 3 or len(set(x)) < 2 or len(set(y)) < 2:
                    continue
                result = scipy_stats.spearmanr(x, y)
                part.append(Trend(metric, axis, label, tuple(within), len(x), float(result.statistic),
                                  float(result.pvalue)))
            adjusted = statistics.holm([tr.p for tr in part])
            found += [Trend(**{**tr.__dict__, "p_holm": q}) for tr, q in zip(part, adjusted, strict=True)]
    return found


TREND_CAPTION = (
    "Spearman's rank correlation ρ of each metric with the swept parameter, within each group (n runs; success: "
    "each run 1 or 0; path metrics over successful paths; planning time censored at the limit; where the "
    "parameter varies on the same maps and seeds, such as a time limit, the metric ranked within each); p "
    "adjusted with Holm's method over the groups of one metric and parameter. ρ > 0: the metric grows with the "
    "parameter."
)


def _trend_markdown(trends: Sequence[Trend]) -> list[str]:
    lines: list[str] = []
    for axis in dict.fromkeys(tr.axis for tr in trends):
        block = [tr for tr in trends if tr.axis == axis]
        within = list(block[0].group_keys)
        lines += ["", f"#### Trends along {axis} (Spearman)", ""]
        headings = [*within, "metric", "n", "ρ", "p", "p (Holm)"]
        cells = [[*tr.group, tr.metric if tr.metric == SUCCESS else metric_definition(tr.metric).label, str(tr.n),
                  f"{tr.rho:+.2f}", _p_text(tr.p), _p_text(tr.p_holm)] for tr in block]
        lines += _markdown_table(headings, cells, len(within) + 1)
        lines += ["", TREND_CAPTION]
    return lines


@dataclass
class SummaryNumbers:
    """Everything the summary shows, computed once for its Markdown and LaTeX forms."""

    keys: list[str]
    stats: pd.DataFrame
    comparisons: list[statistics.Comparison]
    friedman: list[tuple[dict[str, object], statistics.FriedmanResult]]
    trends: list[Trend] = field(default_factory=list)

    @classmethod
    def of(cls, runs: pd.DataFrame) -> SummaryNumbers:
        rows = statistic_rows(runs, summary_keys(runs))  # computed once for the tests of both
        return cls(summary_keys(runs), summary_statistics(runs), all_comparisons(runs, rows), all_friedman(runs, rows),
                   all_trends(runs, rows))


def summary_markdown(runs: pd.DataFrame, numbers: SummaryNumbers | None = None) -> str:
    """The summary in Markdown: medians with intervals, the paper's mean ± std table, the significant
    differences in words, every pairwise comparison and Friedman's ranks (``numbers``: already computed)."""
    numbers = numbers or SummaryNumbers.of(runs)
    keys, stats = numbers.keys, numbers.stats
    lines = _markdown_table(_median_headings(keys), _median_rows(stats, keys), len(keys))
    lines += ["", MEDIAN_CAPTION, "", "#### Mean ± std (the paper's tables)", ""]
    lines += _markdown_table(_headings(keys), _mean_rows(stats, keys, " ± "), len(keys))
    lines += ["", SUMMARY_CAPTION]
    comparisons = numbers.comparisons
    groups = comparison_groups(keys)
    statements = significance_statements(comparisons, groups)
    lines += ["", "#### Significant differences (5 %, Holm-adjusted)", ""]
    lines += [f"- {text}" for text in statements] or ["(none: no pairwise difference is significant at 5 %)"]
    for title, within, block in comparison_blocks(comparisons, groups):
        headings = [*within, "metric", "a vs b", "median a vs b", "n a / b", "test", "p", "p (Holm)", "Cliff's δ"]
        lines += ["", f"#### {title}", ""]
        lines += _markdown_table(headings, _comparison_rows(block), len(within) + 2)
        lines += ["", COMPARISON_CAPTION]
    lines += _trend_markdown(numbers.trends)
    lines += _friedman_markdown(numbers.friedman)
    return "\n".join(lines) + "\n"


def _friedman_markdown(results: Sequence[tuple[dict[str, object], statistics.FriedmanResult]]) -> list[str]:
    lines = ["", "#### Ranks over scenarios (Friedman)", ""]
    if not results:
        return [*lines, "(left out: Friedman's test needs 3 planners or more with values on 2 scenarios or more)"]
    for group, result in results:
        where = _group_words([str(v) for v in group.values()], list(group))
        ranks = ", ".join(f"{p} {r:.2f}" for p, r in sorted(result.mean_ranks.items(), key=lambda item: item[1]))
        lines.append(
            f"- {where + ', ' if where else ''}{metric_definition(result.metric).label}: mean ranks {ranks} "
            f"(1 is best) over {result.blocks} scenario-seed blocks; χ² = {result.statistic:.2f}, "
            f"p {_p_equation(result.p)}; Nemenyi's critical difference {result.critical_difference:.2f}"
        )
    return lines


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


#: opens a table's box: at its natural width, or shrunk to the text (column) width where it is wider (``\width`` is
#: the natural width inside ``\resizebox``); needs graphicx
LATEX_FIT_WIDTH = r"\resizebox{\ifdim\width>\linewidth\linewidth\else\width\fi}{!}{%"


def _latex_table(headings: list[str], rows: list[list[str]], keys: list[str], caption: str) -> list[str]:
    lines = [
        f"% {caption}",
        LATEX_FIT_WIDTH,
        r"\begin{tabular}{" + "l" * len(keys) + "r" * (len(headings) - len(keys)) + "}",
        r"\toprule",
        " & ".join(latex_escape(h) for h in headings) + r" \\",
        r"\midrule",
    ]
    block = None
    for cells in rows:
        if keys and keys[0] == "env" and block is not None and cells[0] != block:
            lines.append(r"\midrule")  # one block per environment
        block = cells[0]
        text = [latex_escape(c) for c in cells[: len(keys)]]
        text += [c if c == "–" else f"${latex_escape(c)}$" for c in cells[len(keys) :]]
        lines.append(" & ".join(text).replace("–", "--").replace("±", r"\pm") + r" \\")
    return [*lines, r"\bottomrule", r"\end{tabular}", "}"]


def summary_latex(runs: pd.DataFrame, numbers: SummaryNumbers | None = None) -> str:
    """The summary as LaTeX ``tabular`` s (booktabs rules, a rule between environments): the medians with their
    intervals, the paper's mean ± std, and the pairwise comparisons (``numbers``: already computed)."""
    numbers = numbers or SummaryNumbers.of(runs)
    keys, stats = numbers.keys, numbers.stats
    lines = [r"% benchmr summary: needs \usepackage{booktabs,graphicx}; each table fits the text width"]
    lines += _latex_table(_median_headings(keys), _median_rows(stats, keys), keys, MEDIAN_CAPTION)
    lines += [""]
    lines += _latex_table(_headings(keys), _mean_rows(stats, keys, " ± "), keys, SUMMARY_CAPTION)
    for title, within, block in comparison_blocks(numbers.comparisons, comparison_groups(keys)):
        headings = [*within, "metric", "a vs b", "median a vs b", "n a / b", "test", "p", "p (Holm)", "Cliff's δ"]
        rows = [[c.replace("δ", "") for c in row] for row in _comparison_rows(block)]
        lines += ["", f"% {title}"]
        lines += _latex_table(headings, rows, [*within, "metric", "pair"], COMPARISON_CAPTION)
    return "\n".join(lines).replace("δ", r"$\delta$").replace("χ²", r"$\chi^2$") + "\n"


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
    """The numbers of :func:`console_summary` grouped by ``keys``: ``runs``, ``success`` (%), the shares
    ``found``, ``exact`` and ``collision_free`` (%), ``colliding`` (how many exact paths fail the re-check),
    ``median_length`` (m, over the successes) and ``median_time`` (s, over the runs)."""
    rows = variant_rows(runs, smoothed="variant" in keys)
    table = []
    for key, group in rows.groupby(keys, sort=True, dropna=False):
        found = group["found"].fillna(False).astype(bool)
        lengths = group.loc[succeeded(group), "path_length"].astype(float).dropna()
        entry = dict(zip(keys, key if isinstance(key, tuple) else (key,), strict=True))
        entry["runs"] = len(group)
        entry["success"] = 100.0 * succeeded(group).mean()
        for column in SHARES:
            hit = found if column == "found" else found & group[column].fillna(False).astype(bool)
            entry[column] = 100.0 * hit.mean()
        entry["colliding"] = int(collided(group).sum())
        entry["median_length"] = lengths.median() if len(lengths) else math.nan
        entry["median_time"] = group["planning_time"].astype(float).median()
        table.append(entry)
    return pd.DataFrame(table, columns=[*keys, "runs", "success", *SHARES, "colliding", "median_length",
                                        "median_time"])


def console_summary(runs: pd.DataFrame, max_rows: int = CONSOLE_MAX_ROWS) -> str:
    """A one-screen table grouped as the summary (:func:`summary_keys`: environment, planner, steer function
    and smoother where they vary, raw and smoothed paths where smoothers ran): runs, success, found, exact and
    collision-free shares (%), how many paths collided (exact but failing the re-check), median path length (m,
    over the successes) and median planning time (s, with
    the smoothing time for smoothed paths). With more than ``max_rows`` rows, the least important factors are
    pooled (:data:`CONSOLE_POOLING_ORDER`) and a footer line says which."""
    keys, pooled = console_keys(runs, max_rows)
    stats = console_statistics(runs, keys)
    headings = [*keys, "runs", "success %", *SHARES.values(), "colliding", "median length m", "median time s"]
    rows = [
        [
            *_key_cells(entry, keys),
            str(int(entry["runs"])),
            f"{entry['success']:.0f}",
            *(f"{entry[c]:.0f}" for c in SHARES),
            str(int(entry["colliding"])),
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
