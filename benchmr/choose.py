"""``benchmr-choose``: from a user's map and robot to a ranked recommendation, confirmed on held-out pairs.

    benchmr-choose map=./map.yaml robot.footprint=./footprint.yaml robot.turning_radius=1.5 budget_minutes=10
    benchmr-choose map=warehouse robot.preset=warehouse_robot budget_minutes=5
    benchmr-choose map=./floor.png map_cell_size=0.05 robot.footprint=0.3 robot.reverse=false

Steps: build the environment (``map``: a ROS ``map.yaml``, an image ``.png``/``.pgm``, an SVG world, or the
name of a shipped environment), generate start/goal pairs valid for the footprint (benchmr.scenario_set: each
with its stable id, difficulty and fixed split), pick the candidates (every ``planners`` × the steer functions
that suit the robot — forward-only robots get no reversing ones — × ``smoothers``), size the time limit so that
all runs fit the budget on ``cores`` workers, run the sweep on the choose pairs with benchmr's sweep engine
(``OUTPUT/sweep``: resumable and extendable like any sweep), rank, confirm the best ``confirm`` candidates on the
held-out pairs, and write ``OUTPUT/recommendation.json`` and ``OUTPUT/index.html``. A sweep still running when the
budget ends is stopped; what it recorded counts.

Keys (``key=value``, dotted, as Hydra overrides; a YAML file of them with ``config=FILE``): see :data:`DEFAULTS`.
"""

from __future__ import annotations

import html
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

PROGRAM = "benchmr-choose"

#: every key of benchmr-choose and its default (units: minutes, metres, radians)
DEFAULTS: dict[str, Any] = {
    "map": None,                  # ./map.yaml (ROS map_server), ./x.png|.pgm (image), ./x.svg, or a shipped env name
    "map_cell_size": 0.05,        # m per pixel of an image map (ROS maps carry their resolution)
    "map_threshold": 0.5,         # an image map's cell is occupied iff its luminance <= this
    "robot": {
        "preset": None,           # a shipped robot option (car, warehouse_robot, point); null: from footprint
        "footprint": None,        # ./footprint.yaml (footprint: [[x, y], ...] or robot_radius), ./x.svg, a radius (m)
        "turning_radius": 1.0,    # m
        "reverse": True,          # whether it may drive backwards (false: no reversing steer functions)
    },
    "budget_minutes": 10.0,       # wall-clock minutes for the whole command
    "cores": None,                # sweep workers; null: every core of the machine
    "pairs": 6,                   # start/goal pairs to choose on
    "held_out": 4,                # held-out pairs to confirm on
    "seeds": 2,                   # planner seeds per pair
    "seed": 0,                    # seed of the pair generator
    "planners": ["rrt", "rrt_star", "informed_rrt_star", "bit_star", "sst"],
    "steers": None,               # null: by the robot (reverse: reeds_shepp, dubins; forward only: dubins)
    "smoothers": ["none", "simplify_max"],
    "metrics": ["success", "time", "length", "curvature", "cusps"],  # the Pareto front's metrics (what matters)
    "confirm": 3,                 # candidates re-run on the held-out pairs
    "time_limit": None,           # s per run; null: sized to the budget
    "min_time_limit": 0.5,        # s: below this, fewer seeds and pairs (down to 1 seed, 2 + 1 pairs) instead
    "max_time_limit": 20.0,       # s
    "output": None,               # folder; null: outputs/choose/<map name>
    "config": None,               # a YAML file with any of these keys (the command line wins)
    "control": {"data_dirs": []},  # folders (besides the working directory) the map and footprint may lie in
}

#: the metrics of the ranking: name -> (column of the report's runs table, label, unit, lower is better)
METRICS: dict[str, tuple[str, str, str]] = {
    "time": ("first_time", "time to first solution", "s"),
    "length": ("path_length", "path length", "m"),
    "curvature": ("max_curvature", "max curvature", "1/m"),
    "cusps": ("cusps", "cusps", ""),
}
#: seconds a run costs beyond its time limit (composition, evaluation, the record), and the sweep's start-up (on
#: a loaded machine up to 3 times this: see effective_cores)
RUN_OVERHEAD = 0.4
STARTUP = 20.0
#: seconds kept at the end for ranking, the example paths and the page (at most 15 % of the budget)
FINISH = 20.0
#: share of the budget the sweeps may use (the rest: start-up, pairs, the page)
SWEEP_SHARE = 0.75
#: reversing steer functions and forward-only ones
REVERSING_STEERS = ["reeds_shepp"]
FORWARD_STEERS = ["dubins"]


class ChooseError(ValueError):
    """Bad input: one line naming the file or key and what was expected."""


def parse_arguments(arguments: Sequence[str]) -> dict[str, Any]:
    """The settings: :data:`DEFAULTS`, then a ``config=FILE`` YAML, then the command line's ``key=value``."""
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    settings: Any = OmegaConf.create(DEFAULTS)
    OmegaConf.set_struct(settings, True)
    dotlist = []
    for argument in arguments:
        if "=" not in argument:
            raise ChooseError(f"{argument!r}: expected key=value (e.g. map=./map.yaml budget_minutes=10)")
        dotlist.append(argument.lstrip("+"))
    try:
        given = OmegaConf.from_dotlist(dotlist)
        config_file = given.get("config")
        if config_file:
            import yaml

            path = Path(str(config_file))
            try:
                document = yaml.safe_load(path.read_text())
            except (OSError, yaml.YAMLError) as error:
                raise ChooseError(f"{path}: not a readable YAML file of benchmr-choose keys ({type(error).__name__})") \
                    from None
            if not isinstance(document, dict):
                raise ChooseError(f"{path}: expected a mapping of benchmr-choose keys")
            document.pop("control", None)  # only the command line names folders to read data from
            settings = OmegaConf.merge(settings, document)
        settings = OmegaConf.merge(settings, given)
    except OmegaConfBaseException as error:
        key = getattr(error, "full_key", None) or ""
        raise ChooseError(f"{key}: no such key of benchmr-choose (keys: {', '.join(DEFAULTS)})" if key
                          else str(error).splitlines()[0]) from None
    plain: dict[str, Any] = OmegaConf.to_container(settings, resolve=True)  # type: ignore[assignment]
    assert isinstance(plain, dict)
    if not plain["map"]:
        raise ChooseError("map: expected a map (map=./map.yaml, an image, an SVG world or a shipped env name)")
    for key in ("budget_minutes", "pairs", "held_out", "seeds", "confirm"):
        value = plain[key]
        if isinstance(value, bool) or not isinstance(value, int | float) or not value > 0:
            raise ChooseError(f"{key}: expected a number > 0, got {value!r}")
    for key in ("planners", "smoothers", "metrics"):
        if not isinstance(plain[key], list) or not plain[key]:
            raise ChooseError(f"{key}: expected a non-empty list, got {plain[key]!r}")
    unknown = [m for m in plain["metrics"] if m != "success" and m not in METRICS]
    if unknown:
        raise ChooseError(f"metrics: unknown {unknown} (expected some of success, {', '.join(METRICS)})")
    return plain


# -- the map and the robot as benchmr overrides -------------------------------------------------------------------
def shipped_options(group: str) -> list[str]:
    from benchmr.components import CONF_DIR

    return sorted(p.stem for p in (CONF_DIR / group).glob("*.yaml"))


def shipped_target(option: str) -> str:
    """The ``_target_`` of a shipped env option."""
    import yaml

    from benchmr.components import CONF_DIR

    document = yaml.safe_load((CONF_DIR / "env" / f"{option}.yaml").read_text()) or {}
    return str(document.get("_target_", ""))


def map_overrides(settings: dict[str, Any]) -> tuple[str, list[str], str]:
    """(env option, its overrides, a name for the output) of ``settings['map']``."""
    value = str(settings["map"])
    if value in shipped_options("env"):
        target = shipped_target(value)
        if target.endswith("ImageGrid"):
            return value, ["env.start=null", "env.goal=null"], value
        if target.endswith(("SvgWorld", "RosMap")):
            return value, [], value
        raise ChooseError(f"map: {value!r} draws or reads its own start and goal (no 'poses'): expected a ROS "
                          "map.yaml, an image, an SVG world, or a shipped image or SVG environment")
    path = Path(value).expanduser()
    suffix = path.suffix.lower()
    absolute = str(path.absolute())
    if suffix in (".yaml", ".yml"):
        return "ros_map", [f"env.path={absolute}"], path.stem
    if suffix in (".png", ".pgm", ".jpg", ".jpeg", ".bmp"):
        return "intel_lab", [f"env.source={absolute}", "env.width=null", "env.height=null",
                             f"env.cell_size={settings['map_cell_size']}",
                             f"env.occupancy_threshold={settings['map_threshold']}", "env.start=null",
                             "env.goal=null"], path.stem
    if suffix == ".svg":
        return "warehouse", [f"env.source={absolute}", "env.scenario=0"], path.stem
    raise ChooseError(f"map: {value!r}: expected a ROS map.yaml, an image (.png, .pgm), an SVG world or one of "
                      f"the shipped environments ({', '.join(shipped_options('env'))})")


def robot_overrides(settings: dict[str, Any], env_option: str) -> list[str]:
    robot = settings["robot"]
    preset = robot["preset"]
    footprint = robot["footprint"]
    if preset is not None and preset not in shipped_options("robot"):
        raise ChooseError(f"robot.preset: {preset!r}: expected one of {', '.join(shipped_options('robot'))}")
    turning = robot["turning_radius"]
    if isinstance(turning, bool) or not isinstance(turning, int | float) or not turning >= 0:
        raise ChooseError(f"robot.turning_radius: expected a radius >= 0 (m), got {turning!r}")
    if footprint is None:
        chosen = preset or ("warehouse_robot" if env_option.startswith("warehouse") and preset is None else "point")
        overrides = [f"robot={chosen}"]
        if preset is None and chosen == "point":
            overrides.append(f"robot.turning_radius={turning}")
        return overrides
    if isinstance(footprint, int | float) and not isinstance(footprint, bool):
        shown = str(float(footprint))
    else:
        shown = str(Path(str(footprint)).expanduser().absolute())
    return ["robot=car", f"robot.footprint={shown}", f"robot.turning_radius={turning}", "+robot.name=your_robot"]


def steer_options(settings: dict[str, Any]) -> list[str]:
    """The steer functions that suit the robot: a forward-only robot gets no reversing ones."""
    if settings["steers"]:
        steers = list(settings["steers"])
        if not settings["robot"]["reverse"]:
            reversing = [s for s in steers if "reeds_shepp" in s or s in ("linear", "posq")]
            if reversing:
                raise ChooseError(f"steers: {reversing} drive backwards, but robot.reverse is false")
        return steers
    if settings["robot"]["turning_radius"] == 0:
        return ["linear"]
    return (REVERSING_STEERS + FORWARD_STEERS) if settings["robot"]["reverse"] else list(FORWARD_STEERS)


def compose_base(overrides: list[str]) -> tuple[Any, Any]:
    """The environment and the robot of the sweep's config, built as a run builds them."""
    from hydra import compose, initialize_config_dir

    from benchmr.components import CONF_DIR, build

    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config", overrides=overrides, return_hydra_config=True)
    choices = cfg.hydra.runtime.choices
    return build(cfg.env, "env", str(choices["env"])), build(cfg.robot, "robot", str(choices["robot"]))


def pose_override(environment: Any, env_option: str, pairs: Sequence[Any]) -> str:
    """The sweep's ``env.poses`` axis: one single-pair list per pair, in the environment's own frame of poses."""
    from benchmr.environments.ros_map import RosMap

    values = []
    for pair in pairs:
        poses = []
        for pose in (pair.start, pair.goal):
            x, y, yaw = pose
            if isinstance(environment, RosMap):
                x, y = environment.to_map_frame(x, y)
            scaling = float(getattr(environment, "scaling", 1.0) or 1.0)
            if not isinstance(environment, RosMap):
                x, y = x / scaling, y / scaling
            poses.append(f"[{x:.6f},{y:.6f},{yaw:.6f}]")
        values.append(f"[{{start:{poses[0]},goal:{poses[1]}}}]")
    key = "env.poses" if env_option not in ("intel_lab", "freiburg") else "+env.poses"
    return f"{key}={','.join(values)}"


# -- sizing and running -----------------------------------------------------------------------------------------
def size_time_limit(budget_s: float, cores: float, runs: int, settings: dict[str, Any]) -> float:
    """The time limit (s) at which ``runs`` runs of ``RUN_OVERHEAD`` s overhead fit ``budget_s`` on ``cores``."""
    if settings["time_limit"] is not None:
        return float(settings["time_limit"])
    per_run = budget_s * cores / max(runs, 1) - RUN_OVERHEAD
    return float(min(settings["max_time_limit"], max(settings["min_time_limit"], per_run)))


def _fewer(pairs: list[Any]) -> list[Any]:
    """One pair less, keeping the spread in difficulty: the pairs are sorted by their ratio; drop the one next to
    the middle."""
    middle = len(pairs) // 2
    return pairs[:middle] + pairs[middle + 1:]


def benchmr_command() -> list[str]:
    found = shutil.which("benchmr", path=str(Path(sys.executable).parent)) or shutil.which("benchmr")
    return [found] if found else [sys.executable, "-c", "from benchmr.app import main; main()"]


def run_sweep(arguments: list[str], deadline: float, log: Path) -> tuple[int | None, float]:
    """Run ``benchmr -m ARGUMENTS`` until it ends or ``deadline`` (time.monotonic); (exit code or None if stopped,
    seconds)."""
    started = time.monotonic()
    with log.open("a") as out:
        out.write("$ benchmr -m " + " ".join(arguments) + "\n")
        out.flush()
        process = subprocess.Popen([*benchmr_command(), "-m", *arguments], stdout=out, stderr=subprocess.STDOUT,
                                   start_new_session=True)
        try:
            code: int | None = process.wait(timeout=max(1.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            _stop(process)
            code = None
        except BaseException:  # Ctrl-C or SIGTERM of benchmr-choose: its sweep ends with it
            _stop(process)
            raise
    return code, time.monotonic() - started


def _stop(process: subprocess.Popen[bytes]) -> None:
    """End the sweep's process group (it leads its own session): SIGTERM, then SIGKILL after 10 s."""
    try:
        os.killpg(process.pid, signal.SIGTERM)
        process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    except ProcessLookupError:
        pass


def effective_cores(cores: int) -> float:
    """The cores the sweep's workers can expect: ``cores``, scaled down by the machine's load beyond its cores
    (the 1-minute load average; other processes' work takes its share)."""
    machine = os.cpu_count() or 1
    try:
        load = os.getloadavg()[0]
    except OSError:
        return float(cores)
    return float(cores) * min(1.0, machine / max(load, 1e-9)) if load > machine else float(cores)


# -- ranking ----------------------------------------------------------------------------------------------------
@dataclass
class Candidate:
    """One combination's results on one set of pairs."""

    planner: str
    steer: str
    smoother: str
    runs: int
    successes: int
    success_low: float
    success_high: float
    medians: dict[str, tuple[float, float, float]]  # metric -> (median, low, high) over successes

    @property
    def name(self) -> str:
        return f"{self.planner} + {self.steer} + {self.smoother}"

    @property
    def success(self) -> float:
        return self.successes / self.runs if self.runs else 0.0

    def as_record(self) -> dict[str, Any]:
        return {"planner": self.planner, "steer": self.steer, "smoother": self.smoother, "runs": self.runs,
                "successes": self.successes, "success": self.success,
                "success_interval": [self.success_low, self.success_high],
                "medians": {m: {"median": v[0], "low": v[1], "high": v[2]} for m, v in self.medians.items()}}


def result_rows(sweep_dir: Path) -> Any:
    """The report's runs table of the sweep, one row per counted run and candidate: the raw path of a run without
    a smoother, the smoothed path of one with a smoother (a run whose planner found nothing to smooth counts as a
    failure of its candidate, :func:`variant_view`), with ``first_time``: the first solution's time, else the
    planning time."""
    import pandas as pd

    from benchmr.report.runs_table import NO_SMOOTHER, collect, succeeded, variant_view

    if not sweep_dir.is_dir() or next(sweep_dir.rglob("record.json"), None) is None:
        return pd.DataFrame()  # the budget ended before the first record
    runs, _ = collect(sweep_dir)
    if runs.empty:
        return runs
    raw = variant_view(runs, "raw")
    rows = pd.concat([raw[raw["smoother"].fillna(NO_SMOOTHER) == NO_SMOOTHER], variant_view(runs, "smoothed")],
                     ignore_index=True)
    rows["smoother"] = rows["smoother"].fillna(NO_SMOOTHER)
    rows["first_time"] = rows["first_solution_time"].where(rows["first_solution_time"].notna(),
                                                            rows["planning_time"])
    rows["success"] = succeeded(rows).astype(bool)
    return pd.DataFrame(rows)


def rank(rows: Any, ids: Sequence[str]) -> list[Candidate]:
    """Candidates on the pairs of ``ids``, best first: the lower bound of the success share's Wilson interval (a
    share of few runs ranks below the same share of many), the share, then the median time to the first
    solution and the median length."""
    from benchmr.report.statistics import median_interval, wilson_interval

    chosen = rows[rows["scenario.id"].isin(list(ids))]
    out = []
    for (planner, steer, smoother), group in chosen.groupby(["planner", "steer", "smoother"], sort=True):
        wins = group[group["success"]]
        low, high = wilson_interval(len(wins), len(group))
        medians = {}
        for metric, (column, _, _) in METRICS.items():
            values = wins[column].astype(float).to_numpy()
            medians[metric] = median_interval(values) if len(values) else (math.nan, math.nan, math.nan)
        out.append(Candidate(planner, steer, smoother, len(group), len(wins), low, high, medians))
    return sorted(out, key=lambda c: (-c.success_low, -c.success, _finite(c.medians["time"][0]),
                                      _finite(c.medians["length"][0])))


def _finite(value: float) -> float:
    return value if math.isfinite(value) else math.inf


def pareto_front(candidates: list[Candidate], metrics: Sequence[str]) -> list[Candidate]:
    """The candidates no other one beats on every named metric: success higher (the lower bound of its Wilson
    interval: 2/2 does not beat 10/10), the medians lower."""
    def values(c: Candidate) -> list[float]:
        return [(-c.success_low if m == "success" else _finite(c.medians[m][0])) for m in metrics]

    front = []
    for c in candidates:
        mine = values(c)
        dominated = any(all(o <= s for o, s in zip(values(d), mine, strict=True)) and values(d) != mine
                        for d in candidates if d is not c)
        if not dominated and c.successes > 0:
            front.append(c)
    return front


def recommend(candidates: list[Candidate], front: list[Candidate], metrics: Sequence[str]) -> Candidate | None:
    """The front's candidate with the highest lower bound of the success share's Wilson interval (the most success
    the runs vouch for; among candidates with every run done, if any), ties broken by the lowest median of the first
    named metric other than success (time if only success is named)."""
    if not front:
        return None
    most = max(c.runs for c in candidates)
    complete = [c for c in front if c.runs == most]  # a candidate the budget cut short is chosen only if no other
    front = complete or front
    best = max(c.success_low for c in front)
    close = [c for c in front if c.success_low >= best - 1e-12]
    primary = next((m for m in metrics if m != "success"), "time")
    return min(close, key=lambda c: (_finite(c.medians[primary][0]), -c.success))


def confirmation(chosen: Candidate, held: list[Candidate]) -> dict[str, Any]:
    """Whether the chosen candidate stays best on the held-out pairs, or within the best one's success interval."""
    mine = next((c for c in held if (c.planner, c.steer, c.smoother) == (chosen.planner, chosen.steer,
                                                                           chosen.smoother)), None)
    if mine is None or not held:
        return {"confirmed": None, "why": "no held-out runs of the chosen candidate (the budget ended first)"}
    top = held[0]
    if top is mine:
        return {"confirmed": True, "why": f"best on the held-out pairs ({mine.successes}/{mine.runs} successes)",
                "held_out": mine.as_record()}
    within = mine.success_high >= top.success_low and mine.success >= top.success_low
    return {"confirmed": bool(within),
            "why": (f"{'within' if within else 'outside'} the best held-out candidate's success interval: "
                    f"{mine.successes}/{mine.runs} vs {top.name} {top.successes}/{top.runs} "
                    f"(95 % Wilson {100 * top.success_low:.0f}-{100 * top.success_high:.0f} %)"),
            "held_out": mine.as_record(), "held_out_best": top.as_record()}


def sentence(chosen: Candidate | None, metrics: Sequence[str]) -> str:
    if chosen is None:
        return "No candidate solved any choose pair within the budget: give more budget_minutes or fewer planners."
    time_median = chosen.medians["time"][0]
    length_median = chosen.medians["length"][0]
    return (f"Use {chosen.planner} with the {chosen.steer} steer function and smoother {chosen.smoother}: it "
            f"solved {chosen.successes} of {chosen.runs} runs (95 % Wilson {100 * chosen.success_low:.0f}-"
            f"{100 * chosen.success_high:.0f} %), first solution after a median {time_median:.3g} s, median length "
            f"{length_median:.3g} m, on the Pareto front over {', '.join(metrics)}.")


# -- the page ---------------------------------------------------------------------------------------------------
def _cell(value: tuple[float, float, float], unit: str) -> str:
    median, low, high = value
    if not math.isfinite(median):
        return "–"
    interval = f"<br><small>[{low:.3g}, {high:.3g}]</small>" if math.isfinite(low) and math.isfinite(high) else ""
    return f"{median:.3g} {unit}{interval}"


def write_page(output: Path, result: dict[str, Any], candidates: list[Candidate], front: list[Candidate],
               held: list[Candidate], pictures: list[str]) -> Path:
    names = {c.name for c in front}
    header = "".join(f"<th>{html.escape(label)}</th>" for _, label, _ in METRICS.values())

    def table(rows: list[Candidate]) -> str:
        body = []
        for c in rows:
            mark = " ★" if c.name in names else ""
            cells = "".join(f"<td>{_cell(c.medians[m], unit)}</td>" for m, (_, _, unit) in METRICS.items())
            body.append(f"<tr><td>{html.escape(c.name)}{mark}</td><td>{c.successes}/{c.runs} "
                        f"({100 * c.success:.0f} %)<br><small>[{100 * c.success_low:.0f}, "
                        f"{100 * c.success_high:.0f}] %</small></td>{cells}</tr>")
        return (f"<table><tr><th>candidate</th><th>success</th>{header}</tr>{''.join(body)}</table>")

    confirm = result["confirmation"]
    state = {True: "confirmed", False: "not confirmed", None: "not run"}[confirm["confirmed"]]
    figures = "".join(f'<figure><img src="{html.escape(p)}" style="max-width:100%"><figcaption>'
                      f'{html.escape(p)}</figcaption></figure>' for p in pictures)
    title = f"benchmr-choose: {html.escape(result['map'])}"
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;max-width:1200px;margin:auto}}table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:4px 8px;text-align:right}}td:first-child{{text-align:left}}</style></head><body>
<h1>Recommendation for {html.escape(result['map'])}</h1>
<p><b>{html.escape(result['sentence'])}</b></p>
<p>Held-out confirmation: <b>{state}</b> — {html.escape(confirm['why'])}</p>
<p>Budget {result['budget_minutes']:g} min on {result['cores']} cores (load average {result['load_average']:.1f}
at the start: runs sized for {result['effective_cores']:.2g} cores), used {result['elapsed_s']:.0f} s;
time limit {result['time_limit']:.3g} s per run; {result['pairs']['choose']} choose pairs,
{result['pairs']['held_out']} held-out pairs, {result['seeds']} seeds. Medians over the successes with 95 %
order-statistic intervals; success with Wilson's 95 % interval; ★: on the Pareto front over
{html.escape(', '.join(result['metrics']))}. Time to first solution: an optimizing planner's first progress entry,
else its planning time.</p>
<h2>Ranking on the choose pairs</h2>{table(candidates)}
<h2>Held-out pairs</h2>{table(held) if held else '<p>none run</p>'}
<h2>Example paths of the recommended combination</h2>{figures or '<p>none</p>'}
<h2>Pairs</h2><pre>{html.escape(json.dumps(result['scenarios'], indent=1))}</pre>
</body></html>"""
    path = output / "index.html"
    path.write_text(page)
    return path


def draw_examples(output: Path, rows: Any, chosen: Candidate, deadline: float, limit: int = 3) -> list[str]:
    """Draw up to ``limit`` successful paths of the chosen candidate on the map (``examples/*.png``), while
    ``deadline`` (time.monotonic) is more than 3 s away."""
    from benchmr.records import read_record
    from benchmr.run import compose_scenario
    from benchmr.show import draw_scenario

    wins = rows[(rows["planner"] == chosen.planner) & (rows["steer"] == chosen.steer)
                & (rows["smoother"] == chosen.smoother) & rows["success"]]
    wins = wins.drop_duplicates("scenario.id").head(limit)
    drawn = []
    for index, (_, row) in enumerate(wins.iterrows()):
        if time.monotonic() > deadline - 3.0:
            break
        record = read_record(output / "sweep" / row["record"])
        config = record["config"]
        from omegaconf import OmegaConf

        scenario = compose_scenario(OmegaConf.create(config), {"env": str(row["env"]), "robot": str(row["robot"])})
        variant = "smoothed" if chosen.smoother != "none" and record["paths"].get("smoothed") else "raw"
        states = np.asarray(record["paths"][variant]["trajectory"], dtype=float)
        name = f"examples/path_{index}.png"
        draw_scenario(scenario, output / name, paths={f"{chosen.name} ({row['scenario.split']})": states})
        drawn.append(name)
    return drawn


def choose(settings: dict[str, Any], started: float | None = None) -> dict[str, Any]:
    """Do everything; returns what ``recommendation.json`` holds."""
    from benchmr.scenario_set import generate_pairs

    started = time.monotonic() if started is None else started
    budget = 60.0 * float(settings["budget_minutes"])
    deadline = started + budget
    cores = int(settings["cores"] or os.cpu_count() or 1)
    env_option, env_overrides, map_name = map_overrides(settings)
    base = [f"env={env_option}", *env_overrides, *robot_overrides(settings, env_option)]
    try:
        environment, robot = compose_base(base)
    except Exception as error:  # one line: the file and key are in benchmr's own message
        raise ChooseError(f"map/robot: {str(error).splitlines()[0]}") from None
    output = Path(settings["output"] or Path("outputs") / "choose" / map_name).absolute()
    output.mkdir(parents=True, exist_ok=True)
    sweep_dir = output / "sweep"
    log = output / "sweep.log"
    pairs = generate_pairs(environment, robot, int(settings["pairs"]), int(settings["held_out"]),
                           seed=int(settings["seed"]))
    choose_pairs = [p for p in pairs if p.split == "choose"]
    held_pairs = [p for p in pairs if p.split == "held_out"]
    if not choose_pairs:
        raise ChooseError(f"map: {settings['map']}: no start/goal pair is valid for this robot (is the footprint "
                          "larger than the free space, or the map all occupied?)")
    steers = steer_options(settings)
    planners, smoothers = list(settings["planners"]), list(settings["smoothers"])
    seeds = int(settings["seeds"])
    candidates_count = len(planners) * len(steers) * len(smoothers)
    confirm_count = min(int(settings["confirm"]), candidates_count)
    usable_cores = effective_cores(cores)
    startup = STARTUP * min(3.0, cores / usable_cores)  # a sweep's start-up, slower on a loaded machine
    sweep_budget = max(1.0, SWEEP_SHARE * (deadline - time.monotonic()) - 2 * startup)
    load_at_start = os.getloadavg()[0]

    def runs() -> int:
        return (candidates_count * len(choose_pairs) + confirm_count * len(held_pairs)) * seeds

    # below min_time_limit, fewer seeds, then fewer pairs (at least 2 to choose on and 1 held out), not less time
    while settings["time_limit"] is None and sweep_budget * usable_cores / runs() - RUN_OVERHEAD \
            < settings["min_time_limit"]:
        if seeds > 1:
            seeds -= 1
        elif len(choose_pairs) > 2 or len(held_pairs) > 1:
            if len(choose_pairs) > 2:
                choose_pairs = _fewer(choose_pairs)
            if len(held_pairs) > 1:
                held_pairs = _fewer(held_pairs)
        else:
            break
    pairs = choose_pairs + held_pairs
    time_limit = size_time_limit(sweep_budget, usable_cores, runs(), settings)
    common = [*base, f"time_limit={time_limit:.4g}", f"control.seeds=[{','.join(map(str, range(seeds)))}]",
              f"hydra.sweep.dir={sweep_dir}", "hydra.sweeper.report=false", "control.quiet=true",
              f"hydra.launcher.n_jobs={cores}"]
    if settings["control"]["data_dirs"]:
        common.append(f"control.data_dirs=[{','.join(map(str, settings['control']['data_dirs']))}]")
    phase_one = [*common, f"planner={','.join(planners)}", f"steer={','.join(steers)}",
                 f"smoother={','.join(smoothers)}", pose_override(environment, env_option, choose_pairs)]
    finish = min(FINISH, 0.15 * budget)
    left = deadline - time.monotonic() - finish
    share = (confirm_count * len(held_pairs)) / max(candidates_count * len(choose_pairs)
                                                    + confirm_count * len(held_pairs), 1)
    # the held-out sweep's share, at most 40 % of what is left: the choose pairs come first
    reserve = min(startup + share * max(left - 2 * startup, 0.0), 0.4 * left) if held_pairs else 0.0
    code_one, seconds_one = run_sweep(phase_one, deadline - finish - reserve, log)
    rows = result_rows(sweep_dir)
    ranked = rank(rows, [p.id for p in choose_pairs]) if len(rows) else []
    metrics = list(settings["metrics"])
    front = pareto_front(ranked, metrics)
    chosen = recommend(ranked, front, metrics)
    code_two: int | None = None
    # the held-out sweep starts if its start-up fits: as long as the first sweep took, at most the estimate
    if chosen is not None and held_pairs and time.monotonic() + min(startup, seconds_one) < deadline - finish:
        # one sweep: the chosen planner and the best others with the chosen steer function and smoother
        others = [c.planner for c in ranked if (c.steer, c.smoother) == (chosen.steer, chosen.smoother)
                  and c.planner != chosen.planner]
        confirmed_planners = [chosen.planner, *dict.fromkeys(others)][:confirm_count]
        phase_two = [*common, f"planner={','.join(confirmed_planners)}", f"steer={chosen.steer}",
                     f"smoother={chosen.smoother}", pose_override(environment, env_option, held_pairs)]
        code_two, _ = run_sweep(phase_two, deadline - finish, log)
        rows = result_rows(sweep_dir)
    held = rank(rows, [p.id for p in held_pairs]) if len(rows) else []
    confirm = confirmation(chosen, held) if chosen else {"confirmed": None, "why": "nothing was chosen"}
    result: dict[str, Any] = {
        "map": str(settings["map"]),
        "robot": settings["robot"],
        "recommended": chosen.as_record() if chosen else None,
        "sentence": sentence(chosen, metrics),
        "confirmation": confirm,
        "ranking": [c.as_record() for c in ranked],
        "pareto_front": [c.name for c in front],
        "held_out_ranking": [c.as_record() for c in held],
        "metrics": metrics,
        "candidates": {"planners": planners, "steers": steers, "smoothers": smoothers},
        "time_limit": time_limit,
        "seeds": seeds,
        "budget_minutes": float(settings["budget_minutes"]),
        "cores": cores,
        "effective_cores": usable_cores,
        "load_average": load_at_start,
        "pairs": {"choose": len(choose_pairs), "held_out": len(held_pairs)},
        "scenarios": [{"id": p.id, "split": p.split, "start": list(p.start), "goal": list(p.goal),
                       "difficulty": p.difficulty.as_record()} for p in pairs],
        "sweep": str(sweep_dir),
        "stopped_at_budget": {"choose": code_one is None, "held_out": bool(held_pairs) and code_two is None},
        "sweep_exit_codes": [code_one, code_two],
        "phase_one_seconds": seconds_one,
    }
    pictures = draw_examples(output, rows, chosen, deadline) if chosen is not None and len(rows) else []
    result["examples"] = pictures
    result["elapsed_s"] = time.monotonic() - started
    (output / "recommendation.json").write_text(json.dumps(_plain_json(result), indent=1, default=str))
    write_page(output, result, ranked, front, held, pictures)
    return result


def _plain_json(value: Any) -> Any:
    """``value`` with NaN and infinities as null (strict JSON)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _plain_json(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain_json(v) for v in value]
    return value


def _terminate(signum: int, frame: Any) -> None:
    raise SystemExit(128 + signum)


def main(argv: Sequence[str] | None = None) -> int:
    """Console entry point ``benchmr-choose``."""
    started = time.monotonic()
    signal.signal(signal.SIGTERM, _terminate)  # SIGTERM ends the running sweep too (see run_sweep)
    from benchmr.cli import answer_help_and_version, import_from_working_directory
    from benchmr.data_files import DataPathError, read_data_dirs

    arguments = list(sys.argv[1:] if argv is None else argv)
    answer_help_and_version(PROGRAM, "usage: benchmr-choose key=value ...\n" + (__doc__ or ""), arguments)
    import_from_working_directory()
    refused = read_data_dirs(arguments)
    if refused is not None:
        print(f"{PROGRAM}: {refused}", file=sys.stderr)
        return 2
    try:
        settings = parse_arguments(arguments)
        result = choose(settings, started)
    except (ChooseError, DataPathError, FileNotFoundError) as error:
        print(f"{PROGRAM}: {str(error).splitlines()[0]}", file=sys.stderr)
        return 2
    confirm = result["confirmation"]
    print(result["sentence"])
    state = {True: "confirmed", False: "not confirmed", None: "not run"}[confirm["confirmed"]]
    print(f"held-out: {state}"
          f" ({confirm['why']}); {result['elapsed_s']:.0f} s of {60 * result['budget_minutes']:.0f} s")
    print(f"-> {Path(result['sweep']).parent / 'recommendation.json'}, {Path(result['sweep']).parent / 'index.html'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
