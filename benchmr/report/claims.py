"""An experiment file's claims, tested on its sweep's records: reproduced, contradicted or inconclusive.

An experiment file (``sweeps/*.yaml``) may state what its figure of the paper shows as a ``claims:`` list, plain
data (refused otherwise by :func:`benchmr.trust.check_claims`, key by key against
:data:`benchmr.trust.CLAIM_KEYS`). Each claim is one of two kinds:

- **two groups** (``a`` and ``b``): each a mapping of run columns to values (``{planner: rrt, smoother:
  simplify_max, variant: smoothed}``), or ``b`` a number (a one-sample claim: a's values against it); ``expect:
  lower`` or ``higher`` (a's metric against b's). The test is Wilcoxon's signed-rank over the runs that pair up on
  scenario and seed (at least :data:`benchmr.report.statistics.MIN_PAIRS`; effect: the matched-pairs rank-biserial
  r), else Mann-Whitney's U (effect: Cliff's delta).
- **a trend** (``trend``: a numeric run column such as ``env.corridor_radius`` or ``time_limit``): Spearman's rank
  correlation of the metric with it, ``expect: increasing`` or ``decreasing``; with ``per: planner`` one test per
  value of that column (Fig. 11: "for 5 of 5 planners"). Where the parameter varies on the same maps and seeds (a
  time limit), the metric is ranked within each map and seed first ("Spearman within maps"), so that the spread
  between maps does not hide the trend.

Common keys: ``id`` (a short name), ``figure``, ``words`` (the paper's statement), ``metric`` (a metric of
:mod:`benchmr.metrics.definitions`, or ``success``, ``collision_share``, ``steer_share``: see
:data:`DERIVED_METRICS`), ``within`` (a filter applied to both groups), ``note``. Quality metrics count successful
paths only and the planning time is censored at the limit, as in the summary
(:func:`benchmr.report.summary_tables.statistic_rows`); rows are raw paths unless a group names ``variant``.

The p-values of all tests of one file are Holm-adjusted together. Verdict at 5 %: **reproduced** (significant, in
the expected direction), **contradicted** (significant, the other way), **inconclusive** (not significant, or not
testable). Beside it: n, the effect size, and the smallest effect that n could have detected (the critical value
of the test at the strictest Holm level, 0.05 / tests, from a normal approximation of the statistic's null
variance: an effect this large is significant), "none" when even a perfect separation could not reach that level
with n.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import pandas as pd

#: the report's success rate and the time split's shares (of the planning time), besides the metric table's names
DERIVED_METRICS = ("success", "collision_share", "steer_share")
PAIR_EXPECTATIONS = ("lower", "higher")
TREND_EXPECTATIONS = ("increasing", "decreasing")
#: the significance level of the verdicts (Holm-adjusted over a file's tests)
ALPHA = 0.05
#: the power at which the smallest detectable effect is computed: 0.5, the test's critical value (the smallest
#: |effect| that reaches significance with n; at 80 % power it is 1.4 times larger)
POWER = 0.5
VERDICTS = ("reproduced", "contradicted", "inconclusive")
CLAIMS_FILE = "claims.md"
CLAIMS_CSV = "claims.csv"
#: where the claims section of summary.md starts (it is replaced on every report)
SECTION_MARK = "<!-- benchmr claims -->"


class ClaimError(ValueError):
    """A claim that cannot be tested as written (one line: which claim, which key, what was expected)."""


Scalar = str | int | float | bool


@dataclass(frozen=True)
class Claim:
    """One claim of an experiment file (see the module docstring)."""

    id: str
    words: str
    metric: str
    expect: str
    figure: str = ""
    a: Mapping[str, Scalar] = field(default_factory=dict)
    b: Mapping[str, Scalar] | float | None = None
    within: Mapping[str, Scalar] = field(default_factory=dict)
    trend: str | None = None
    per: str | None = None
    note: str = ""

    def compared(self) -> str:
        """What is compared, in words."""
        within = f" within {_spec_text(self.within)}" if self.within else ""
        if self.trend is not None:
            per = f", per {self.per}" if self.per else ""
            return f"trend along {self.trend}{per}{within}"
        b = f"{self.b:g}" if isinstance(self.b, float) else _spec_text(self.b or {})
        return f"{_spec_text(self.a)} vs {b}{within}"


def _spec_text(spec: Mapping[str, Scalar]) -> str:
    return ", ".join(f"{k}={v}" for k, v in spec.items()) or "all runs"


def _metric_names() -> tuple[str, ...]:
    from benchmr.metrics.definitions import METRICS

    return (*DERIVED_METRICS, *(m.name for m in METRICS))


def _text(claim: Mapping[str, Any], key: str, where: str, required: bool = True) -> str:
    value = claim.get(key)
    if value is None and not required:
        return ""
    if not isinstance(value, str) or not value.strip():
        raise ClaimError(f"{where}.{key}: expected a non-empty text, got {value!r}")
    return value.strip()


def _spec(claim: Mapping[str, Any], key: str, where: str) -> dict[str, Scalar]:
    value = claim.get(key)
    if value is None:
        return {}
    if not isinstance(value, Mapping) or not all(isinstance(v, str | int | float | bool) for v in value.values()):
        raise ClaimError(f"{where}.{key}: expected a mapping of run columns to values (e.g. {{planner: rrt}}), "
                         f"got {value!r}")
    return {str(k): v for k, v in value.items()}


def parse_claims(claims: Any, name: str = "claims") -> list[Claim]:
    """The claims of a ``claims:`` list (plain data, as read from an experiment file); a :class:`ClaimError` in one
    line for a claim that cannot be tested (unknown metric or expectation, missing groups, duplicate id)."""
    if claims is None:
        return []
    if not isinstance(claims, Sequence) or isinstance(claims, str):
        raise ClaimError(f"{name}: expected a list of claims, got {type(claims).__name__}")
    from benchmr.trust import CLAIM_KEYS

    parsed: list[Claim] = []
    for index, claim in enumerate(claims):
        where = f"{name}[{index}]"
        if not isinstance(claim, Mapping):
            raise ClaimError(f"{where}: expected a mapping, got {type(claim).__name__}")
        unknown = [str(k) for k in claim if str(k) not in CLAIM_KEYS]
        if unknown:
            raise ClaimError(f"{where}.{unknown[0]}: no such claim key (expected one of {', '.join(CLAIM_KEYS)})")
        identifier = _text(claim, "id", where)
        where = f"{name}[{index}] ({identifier})"
        metric = _text(claim, "metric", where)
        if metric not in _metric_names():
            raise ClaimError(f"{where}.metric: {metric!r} is not a metric (expected one of "
                             f"{', '.join(_metric_names())})")
        expect = _text(claim, "expect", where)
        trend = claim.get("trend")
        a = _spec(claim, "a", where)
        if trend is not None:
            if not isinstance(trend, str) or not trend:
                raise ClaimError(f"{where}.trend: expected a run column (e.g. env.corridor_radius), got {trend!r}")
            if "a" in claim or "b" in claim:
                raise ClaimError(f"{where}: a trend claim has no groups a and b (use within: to restrict it)")
            if expect not in TREND_EXPECTATIONS:
                raise ClaimError(f"{where}.expect: expected one of {', '.join(TREND_EXPECTATIONS)} for a trend, "
                                 f"got {expect!r}")
            b: Mapping[str, Scalar] | float | None = None
        else:
            if "a" not in claim or "b" not in claim:
                raise ClaimError(f"{where}: expected two groups a and b (or a trend)")
            raw_b = claim.get("b")
            b = float(raw_b) if isinstance(raw_b, int | float) and not isinstance(raw_b, bool) \
                else _spec(claim, "b", where)
            if expect not in PAIR_EXPECTATIONS:
                raise ClaimError(f"{where}.expect: expected one of {', '.join(PAIR_EXPECTATIONS)} (a's {metric} "
                                 f"against b's), got {expect!r}")
        per = claim.get("per")
        if per is not None and not isinstance(per, str):
            raise ClaimError(f"{where}.per: expected a run column (e.g. planner), got {per!r}")
        if any(c.id == identifier for c in parsed):
            raise ClaimError(f"{where}.id: {identifier!r} is used by an earlier claim")
        parsed.append(Claim(id=identifier, words=_text(claim, "words", where), metric=metric, expect=expect,
                            figure=_text(claim, "figure", where, required=False), a=a, b=b,
                            within=_spec(claim, "within", where), trend=trend, per=per,
                            note=_text(claim, "note", where, required=False)))
    return parsed


def sweep_claims(sweep_dir: Path) -> tuple[list[Claim], str | None]:
    """The claims of the sweep in ``sweep_dir`` and where they were read: the sweep's composed config
    (``multirun.yaml``), else a job's (``.hydra/config.yaml``), as the sweep ran; ``([], None)`` without any."""
    from omegaconf import OmegaConf

    candidates = [sweep_dir / "multirun.yaml"]
    candidates += sorted(sweep_dir.glob("*/.hydra/config.yaml"))[:1]
    for path in candidates:
        if not path.is_file():
            continue
        try:
            config = OmegaConf.to_container(OmegaConf.load(path), resolve=False)
        except Exception:  # a torn or foreign file: try the next
            continue
        if isinstance(config, dict) and "claims" in config:
            return parse_claims(config.get("claims"), f"{path.name}: claims"), str(path)
    return [], None


# ---- testing them ----------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Verdict:
    """One test of a claim (a trend claim with ``per`` has one per value of that column, ``group``)."""

    claim: Claim
    group: str
    n: int
    test: str
    effect: float
    effect_name: str
    p: float
    p_holm: float = math.nan
    detectable: float = math.nan
    verdict: str = "inconclusive"
    why: str = ""
    sizes: tuple[int, int] = (0, 0)


def _matches(rows: pd.DataFrame, spec: Mapping[str, Scalar]) -> tuple[pd.Series, str | None]:
    """Which rows have every value of ``spec`` (numbers compared as numbers); the first missing column, if any."""
    import pandas as pd

    keep = pd.Series(True, index=rows.index)
    for column, value in spec.items():
        if column not in rows.columns:
            return keep & False, column
        values = rows[column]
        if isinstance(value, int | float) and not isinstance(value, bool):
            keep &= pd.to_numeric(values, errors="coerce").sub(float(value)).abs().le(1e-9 * max(1.0, abs(value)))
        else:
            keep &= values.astype(object).map(lambda v, w=str(value): str(v) == w or str(v).lower() == w.lower())
    return keep, None


def claim_rows(runs: pd.DataFrame) -> pd.DataFrame:
    """The rows claims are tested on: the summary's statistic rows (raw and smoothed paths, quality over
    successes, planning time censored) with the derived metrics (:data:`DERIVED_METRICS`)."""
    from benchmr.report.runs_table import succeeded
    from benchmr.report.summary_tables import statistic_rows, variant_rows

    smoothed = bool((runs["variant"] == "smoothed").any())
    keys = ["variant"] if smoothed else []
    base = variant_rows(runs, smoothed)
    rows = statistic_rows(runs, keys).copy()
    rows["success"] = succeeded(base).astype(float).to_numpy()
    planning = base["planning_time"].astype(float).to_numpy()
    for share, column in (("collision_share", "collision_time"), ("steer_share", "steer_time")):
        measured = base[column].astype(float).to_numpy() if column in base.columns else planning * math.nan
        with_time = planning > 0
        rows[share] = [m / t if ok else math.nan for m, t, ok in zip(measured, planning, with_time, strict=True)]
    return rows


def _z(q: float) -> float:
    from scipy import stats

    return float(stats.norm.ppf(q))


def detectable_paired(n: int, level: float) -> float:
    """The smallest matched-pairs rank-biserial |r| that Wilcoxon's signed-rank test over ``n`` pairs detects (with
    :data:`POWER`) at the two-sided ``level``; inf when no outcome of n pairs reaches that level."""
    if n < 1 or 2.0 / 2.0**n > level:
        return math.inf
    return (_z(1 - level / 2) + _z(POWER)) * math.sqrt(2 * (2 * n + 1) / (3 * n * (n + 1)))


def detectable_unpaired(n_a: int, n_b: int, level: float) -> float:
    """The smallest |Cliff's delta| that Mann-Whitney's U test of ``n_a`` against ``n_b`` values detects (with
    :data:`POWER`) at the two-sided ``level``; inf when no outcome of those sizes reaches it."""
    if n_a < 1 or n_b < 1 or 2.0 / math.comb(n_a + n_b, n_a) > level:
        return math.inf
    return (_z(1 - level / 2) + _z(POWER)) * math.sqrt((n_a + n_b + 1) / (3 * n_a * n_b))


def detectable_trend(n: int, level: float) -> float:
    """The smallest |Spearman rho| detectable over ``n`` points (with :data:`POWER`) at the two-sided ``level``
    (Fisher's z with Spearman's variance 1.06 / (n - 3)); inf below 5 points."""
    if n < 5:
        return math.inf
    return math.tanh((_z(1 - level / 2) + _z(POWER)) * math.sqrt(1.06 / (n - 3)))


def _rank_biserial(differences: Any) -> float:
    import numpy as np
    from scipy import stats

    d = np.asarray(differences, dtype=float)
    d = d[d != 0]
    if len(d) == 0:
        return 0.0
    ranks = stats.rankdata(np.abs(d))
    total = ranks.sum()
    return float((ranks[d > 0].sum() - ranks[d < 0].sum()) / total)


def _finite_for_ranks(values: Any) -> Any:
    """+inf (a censored time) as one value above every finite value (rank tests see only the order)."""
    import numpy as np

    x = np.asarray(values, dtype=float)
    finite = x[np.isfinite(x)]
    top = 2.0 * float(np.abs(finite).max()) + 1.0 if len(finite) else 1.0
    return np.where(np.isinf(x), top, x)


def _pair_test(claim: Claim, rows: pd.DataFrame) -> Verdict:
    import numpy as np
    import pandas as pd
    from scipy import stats

    from benchmr.report import statistics

    smoothed = bool((rows["variant"] == "smoothed").any())

    def selected(spec: Mapping[str, Scalar]) -> tuple[pd.DataFrame, str | None]:
        spec = {**claim.within, **spec}
        if smoothed and "variant" not in spec:
            spec["variant"] = "raw"
        keep, missing = _matches(rows, spec)
        return rows[keep], missing

    group_a, missing = selected(claim.a)
    if missing is None and isinstance(claim.b, float):
        values = group_a[claim.metric].astype(float).dropna().to_numpy()
        d = _finite_for_ranks(values) - claim.b if len(values) else values
        p = math.nan if len(d) < 2 else 1.0 if not np.any(d != 0) else float(stats.wilcoxon(d).pvalue)
        return Verdict(claim, "", len(d), "signed-rank vs constant", _rank_biserial(d), "r", p)
    group_b, missing_b = selected(claim.b if isinstance(claim.b, Mapping) else {})
    missing = missing or missing_b
    if missing is not None:
        return Verdict(claim, "", 0, "–", math.nan, "", math.nan, why=f"the records have no column {missing}")
    both = pd.concat([group_a.assign(_group="a"), group_b.assign(_group="b")], ignore_index=True)
    comparison = statistics.compare(both, claim.metric, "a", "b", by="_group")
    if comparison.test == "wilcoxon":
        pairs = statistics.paired_values(both, claim.metric, "a", "b", by="_group")
        x = _finite_for_ranks(np.concatenate([pairs["a"].to_numpy(), pairs["b"].to_numpy()]))
        effect = _rank_biserial(x[: len(pairs)] - x[len(pairs):])
        return Verdict(claim, "", comparison.pairs, "Wilcoxon signed-rank (paired)", effect, "r", comparison.p)
    n = f"{comparison.n_a}/{comparison.n_b}"
    why = "" if comparison.test != "–" else f"too few values to test (a/b: {n})"
    return Verdict(claim, "", comparison.n_a + comparison.n_b, "Mann-Whitney U" if not why else "–",
                   comparison.delta, "δ", comparison.p, why=why, sizes=(comparison.n_a, comparison.n_b))


def _trend_tests(claim: Claim, rows: pd.DataFrame) -> list[Verdict]:
    import numpy as np
    import pandas as pd
    from scipy import stats

    spec = dict(claim.within)
    if bool((rows["variant"] == "smoothed").any()) and "variant" not in spec:
        spec["variant"] = "raw"
    keep, missing = _matches(rows, spec)
    assert claim.trend is not None
    for column in (claim.trend, claim.per):
        if column is not None and column not in rows.columns:
            missing = missing or column
    if missing is not None:
        return [Verdict(claim, "", 0, "–", math.nan, "", math.nan, why=f"the records have no column {missing}")]
    part = rows[keep]
    groups = part.groupby(claim.per, sort=True) if claim.per else [("", part)]
    found = []
    for key, group in groups:
        values = group.assign(_x=pd.to_numeric(group[claim.trend], errors="coerce"),
                              _y=group[claim.metric].astype(float)).dropna(subset=["_x", "_y"])
        label = f"{claim.per}={key}" if claim.per else ""
        test = "Spearman"
        if _blocked(values):  # the parameter varies on the same maps (a time limit): ranks within each map and seed
            values = values.assign(_y=values.groupby(["scenario_id", "seed"])["_y"].rank())
            test = "Spearman within maps"
        x = values["_x"].to_numpy(dtype=float)
        y = _finite_for_ranks(values["_y"].to_numpy(dtype=float)) if len(values) else np.array([])
        if len(x) < 3 or len(np.unique(x)) < 2 or len(np.unique(y)) < 2:
            found.append(Verdict(claim, label, len(x), test, math.nan, "ρ", math.nan,
                                 why="fewer than 3 values, or a constant parameter or metric"))
            continue
        result = stats.spearmanr(x, y)
        found.append(Verdict(claim, label, len(x), test, float(result.statistic), "ρ", float(result.pvalue)))
    return found


def _blocked(values: pd.DataFrame) -> bool:
    """Whether a trend's runs pair up on scenario and seed: most maps and seeds were run at 2 or more values of
    the parameter (a time limit; not a corridor width, which makes other maps). Then the metric is ranked within
    each map and seed before Spearman's test, so that differences between maps do not hide the trend."""
    if len(values) == 0:
        return False
    counts = values.groupby(["scenario_id", "seed"])["_x"].nunique()
    return bool((counts >= 2).mean() >= 0.5)


def judge_claims(claims: Sequence[Claim], runs: pd.DataFrame, alpha: float = ALPHA) -> list[Verdict]:
    """Every claim's test(s) on ``runs`` (the report's runs table), Holm-adjusted together, with its verdict."""
    from benchmr.report.statistics import holm

    if not claims:
        return []
    rows = claim_rows(runs)
    tests: list[Verdict] = []
    for claim in claims:
        tests += _trend_tests(claim, rows) if claim.trend is not None else [_pair_test(claim, rows)]
    adjusted = holm([t.p for t in tests])
    count = sum(1 for t in tests if not math.isnan(t.p))
    level = alpha / max(1, count)
    judged = []
    for test, p_holm in zip(tests, adjusted, strict=True):
        judged.append(_judged(test, p_holm, level, alpha))
    return judged


def _judged(test: Verdict, p_holm: float, level: float, alpha: float) -> Verdict:
    claim = test.claim
    if test.effect_name == "ρ":
        detectable = detectable_trend(test.n, level)
    elif test.test.startswith(("Wilcoxon", "signed-rank")):
        detectable = detectable_paired(test.n, level)
    elif test.test == "Mann-Whitney U":
        detectable = detectable_unpaired(*test.sizes, level)
    else:
        detectable = math.inf
    expected_sign = -1.0 if claim.expect in ("lower", "decreasing") else 1.0
    verdict, why = "inconclusive", test.why
    if not math.isnan(p_holm) and p_holm < alpha and not math.isnan(test.effect) and test.effect != 0:
        verdict = "reproduced" if math.copysign(1.0, test.effect) == expected_sign else "contradicted"
    elif not why:
        why = "not significant" + (" (n too small to detect any effect)" if math.isinf(detectable) else
                                   f" (|effect| {abs(test.effect):.2f} < {_detectable(detectable)} detectable)"
                                   if not math.isnan(test.effect) and abs(test.effect) < detectable else "")
    return Verdict(**{**test.__dict__, "p_holm": p_holm, "detectable": detectable, "verdict": verdict, "why": why})


# ---- writing them ----------------------------------------------------------------------------------------------


def _number(value: float, spec: str = ".2f") -> str:
    if math.isnan(value):
        return "–"
    if math.isinf(value):
        return "none"
    return format(value, spec)


def _detectable(value: float) -> str:
    """The smallest detectable |effect|: "> 1" where the normal approximation asks for more than the largest (1)."""
    return "> 1" if 1.0 <= value < math.inf else _number(value)


def _p(value: float) -> str:
    return "–" if math.isnan(value) else "< 0.001" if value < 0.001 else f"{value:.3f}"


HEADINGS = ["claim", "figure", "metric", "compared", "expected", "n", "test", "effect", "p (Holm)",
            "smallest detectable", "verdict"]
CAPTION = (f"Each claim of the experiment file tested on this sweep's records. n: paired runs (same scenario and "
           f"seed) for Wilcoxon, values of both groups for Mann-Whitney, points for Spearman. Effect: the matched-"
           f"pairs rank-biserial r, Cliff's δ (negative: a lower) or Spearman's ρ. p: Holm-adjusted over all tests "
           f"of the file; verdict at {ALPHA:g}: reproduced (significant, expected direction), contradicted "
           f"(significant, the other way), inconclusive. Smallest detectable: the |effect| at which n reaches "
           f"significance at the strictest Holm level ({ALPHA:g} / tests; the critical value, normal "
           f"approximation); none: no outcome of n runs could reach it; > 1: the approximation asks for more runs.")


def verdict_rows(verdicts: Sequence[Verdict]) -> list[list[str]]:
    """The verdict table's cells, one row per test."""
    rows = []
    for v in verdicts:
        compared = v.claim.compared() + (f" [{v.group}]" if v.group else "")
        effect = f"{v.effect_name} = {_number(v.effect)}" if v.effect_name else "–"
        rows.append([v.claim.id, v.claim.figure or "–", v.claim.metric, compared, v.claim.expect, str(v.n), v.test,
                     effect, _p(v.p_holm), _detectable(v.detectable), v.verdict + (f" ({v.why})" if v.why else "")])
    return rows


def claims_markdown(verdicts: Sequence[Verdict], source: str | None = None) -> str:
    """The claims section: the verdict table, the count per verdict, each claim's words."""
    if not verdicts:
        return ""
    lines = [SECTION_MARK, "", "## Claims", ""]
    if source:
        lines += [f"From `{source}` (the sweep's composed config, as it ran).", ""]
    counts = {name: sum(1 for v in verdicts if v.verdict == name) for name in VERDICTS}
    lines += ["Tests: " + ", ".join(f"{counts[name]} {name}" for name in VERDICTS) + ".", ""]
    lines.append("| " + " | ".join(HEADINGS) + " |")
    lines.append("|" + "|".join(["---"] * len(HEADINGS)) + "|")
    lines += ["| " + " | ".join(cell.replace("|", "\\|") for cell in row) + " |" for row in verdict_rows(verdicts)]
    lines += ["", CAPTION, "", "The claims' words:", ""]
    seen: list[str] = []
    for v in verdicts:
        if v.claim.id in seen:
            continue
        seen.append(v.claim.id)
        tests = [w for w in verdicts if w.claim.id == v.claim.id]
        tally = "" if len(tests) == 1 else \
            f" — reproduced in {sum(w.verdict == 'reproduced' for w in tests)} of {len(tests)} groups"
        note = f" ({v.claim.note})" if v.claim.note else ""
        lines.append(f"- **{v.claim.id}** ({v.claim.figure or 'no figure'}): “{v.claim.words}”{note}{tally}")
    return "\n".join(lines) + "\n"


def console_lines(verdicts: Sequence[Verdict]) -> list[str]:
    """One line per test for the console after a sweep (or ``benchmr-report``)."""
    return [f"claim {row[0]}{' ' + row[3].split(' [')[-1].rstrip(']') if v.group else ''}: {v.verdict} "
            f"({row[7]}, n = {row[5]}, Holm p = {row[8]}, smallest detectable {row[9]})"
            for v, row in zip(verdicts, verdict_rows(verdicts), strict=True)]


def write_claims(verdicts: Sequence[Verdict], folder: Path, source: str | None = None) -> list[Path]:
    """Write ``claims.md`` and ``claims.csv`` into ``folder`` (removing them when there are no claims)."""
    import csv

    paths = [folder / CLAIMS_FILE, folder / CLAIMS_CSV]
    if not verdicts:
        for path in paths:
            path.unlink(missing_ok=True)
        return []
    paths[0].write_text(claims_markdown(verdicts, source))
    with paths[1].open("w", newline="") as stream:
        writer = csv.writer(stream)
        writer.writerow(["claim", "figure", "words", "metric", "compared", "group", "expected", "n", "test",
                         "effect_name", "effect", "p", "p_holm", "smallest_detectable", "verdict", "why"])
        for v in verdicts:
            writer.writerow([v.claim.id, v.claim.figure, v.claim.words, v.claim.metric, v.claim.compared(), v.group,
                             v.claim.expect, v.n, v.test, v.effect_name, v.effect, v.p, v.p_holm, v.detectable,
                             v.verdict, v.why])
    return paths


def with_claims(summary: str, section: str) -> str:
    """``summary`` (summary.md's text) with its claims section replaced by ``section`` (none: removed)."""
    kept = summary.split(SECTION_MARK, 1)[0].rstrip("\n")
    return kept + ("\n\n" + section if section else "\n")
