"""OMPL's geometric planners (through the ``ompl`` wheel) behind benchmr's :class:`Planner` interface.

One class, :class:`OmplPlanner`, serves every OMPL planner; one YAML file per planner in ``conf/planner/`` names
the OMPL class (``ompl_name``) and lists every declared OMPL parameter at its OMPL default. The declared parameters
come from a committed table (``benchmr.backends.ompl.parameters``), generated from the wheel's
``printSettings()`` by ``python -m benchmr.backends.ompl.planners``, so a configuration is validated without
creating OMPL objects (the parent process must never create one). Units: metres, radians, seconds.
"""

from __future__ import annotations

import json
import math
import re
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from benchmr.backends.ompl import OMPL
from benchmr.backends.ompl.objectives import PYTHON_OBJECTIVE_DEADLOCKS, is_python_objective
from benchmr.backends.ompl.parameters import DECLARED_PARAMETERS
from benchmr.backends.ompl.release import STATUS_NAMES, solve_without_gil
from benchmr.backends.ompl.sampling import VALID_STATE_SAMPLER_PLANNERS, install_halton
from benchmr.backends.ompl.setup import make_setup, path_to_array, planner_data_vertices
from benchmr.dynamics.steer import geometric_refusal
from benchmr.planners.base import Planner, PlanResult, PlanStatus, Problem, WaypointPath
from benchmr.sampling import check_sampler
from benchmr.sampling.halton import HaltonSequence, seed_offset
from benchmr.steering.base import SteerFunction

#: the OMPL geometric planners the wheel binds and that work on SE(2)-type spaces (AORRTC segfaults: left out)
OMPL_PLANNERS = (
    "RRT", "RRTConnect", "RRTstar", "InformedRRTstar", "SORRTstar", "BITstar", "FMT", "BFMT",
    "PRM", "PRMstar", "KPIECE1", "BKPIECE1", "LBKPIECE1",
)  # fmt: skip
#: asymptotically optimal planners
OPTIMIZING_PLANNERS = frozenset({"RRTstar", "InformedRRTstar", "SORRTstar", "BITstar", "FMT", "BFMT", "PRMstar"})
#: planners whose best cost the wheel exposes (``bestCost()``), sampled into the anytime progress
BEST_COST_PLANNERS = frozenset({"RRTstar", "InformedRRTstar", "SORRTstar", "BITstar"})
#: planners that evaluate the termination condition in a second C++ thread: a Python condition would wait for
#: the GIL held by ``solve()`` and deadlock (measured), so they get OMPL's C++ timed condition
CPP_TERMINATION_PLANNERS = frozenset({"PRM", "PRMstar"})
#: planners that validate edges in the reverse direction and so return invalid paths with an asymmetric
#: (forward-only Dubins) distance; an OMPL limitation measured in the wheel notes (§2)
REVERSE_EDGE_PLANNERS = frozenset({"BFMT", "PRM", "PRMstar", "BKPIECE1", "LBKPIECE1"})
#: planners that give valid paths with forward-only Dubins steering
#: planners whose rewiring picks neighbours by the distance in one direction only: with an asymmetric steer
#: function (forward-only Dubins) they keep their first solution (measured: random_indoor, point, 2 s, no
#: improvement for RRTstar, InformedRRTstar and SORRTstar; BITstar improves)
ONE_WAY_REWIRING_PLANNERS = frozenset({"RRTstar", "InformedRRTstar", "SORRTstar"})
FORWARD_ONLY_PLANNERS = ("RRT", "RRTConnect", "RRTstar", "InformedRRTstar", "SORRTstar", "BITstar", "KPIECE1")
#: OMPL setters whose name does not follow ``set`` + CamelCase(parameter name); lists are tried in order
SETTER_ALIASES: dict[str, tuple[str, ...]] = {
    "use_k_nearest": ("setKNearest", "setUseKNearest", "setNearestK"),
    "delay_collision_checking": ("setDelayCC",),
    "number_sampling_attempts": ("setNumSamplingAttempts",),
    "ordering_batch_size": ("setBatchSize",),
    "use_admissible_heuristic": ("setAdmissibleCostToCome",),
    "cache_cc": ("setCacheCC",),
    "extended_fmt": ("setExtendedFMT",),
    "failed_expansion_score_factor": ("setFailedExpansionCellScoreFactor",),
    "delay_rewiring_to_first_solution": ("setDelayRewiringUntilInitialSolution",),
    "drop_unconnected_samples_on_prune": ("setDropSamplesOnPrune",),
    "find_approximate_solutions": ("setConsiderApproximateSolutions",),
    "prune_threshold_as_fractional_cost_change": ("setPruneThresholdFraction",),
    "stop_on_each_solution_improvement": ("setStopOnSolnImprovement",),
    "use_graph_pruning": ("setPruning",),
    "use_just_in_time_sampling": ("setJustInTimeSampling",),
    "use_strict_queue_ordering": ("setStrictQueueOrdering",),
}

ParameterValue = bool | int | float


class DeclaredParameter(NamedTuple):
    """One declared OMPL planner parameter: its type (``bool``/``int``/``float``), OMPL default and setter."""

    kind: str
    default: ParameterValue
    setter: str | None


def declared_parameters(ompl_name: str) -> dict[str, DeclaredParameter]:
    """The declared parameters of OMPL planner ``ompl_name`` (from the committed table, no OMPL objects)."""
    if ompl_name not in DECLARED_PARAMETERS:
        raise ValueError(_unknown_planner_message(ompl_name))
    return {key: DeclaredParameter(*entry) for key, entry in DECLARED_PARAMETERS[ompl_name].items()}


class OmplPlanner(Planner):
    backend = OMPL

    """An OMPL geometric planner.

    Args:
        ompl_name: the OMPL class, e.g. ``"RRTstar"`` (one of :data:`OMPL_PLANNERS`).
        params: OMPL parameters by their declared names (numbers and bools, not strings). Only values that
            differ from OMPL's default are set, through the typed setters.
        name: the public name (the YAML file's name); defaults to ``ompl_name``.
        sampler: ``uniform`` (OMPL's own sampling) or ``halton`` (:mod:`benchmr.sampling.halton`, with an index
            offset from the run's seed); only PRM and PRM* can take ``halton`` (the wheel cannot replace the
            state sampler the others draw from).
    """

    def __init__(self, ompl_name: str, params: Mapping[str, Any] | None = None, name: str | None = None,
                 sampler: str = "uniform") -> None:
        declared = declared_parameters(ompl_name)
        self.ompl_name = ompl_name
        self.name = name or ompl_name
        check_sampler(self.name, sampler)
        if sampler != "uniform" and ompl_name not in VALID_STATE_SAMPLER_PLANNERS:
            raise ValueError(
                f"planner {self.name} ({ompl_name}): sampler {sampler!r} is not possible: it draws from OMPL's "
                "state sampler, which the ompl wheel cannot replace; only PRM and PRM* (valid-state sampler) "
                "take sampler=halton"
            )
        self.sampler = sampler
        self.optimizing = ompl_name in OPTIMIZING_PLANNERS
        self.params: dict[str, ParameterValue] = {}
        for key, value in (params or {}).items():
            key = str(key)
            if key not in declared:
                raise ValueError(
                    f"planner {ompl_name}: unknown parameter {key!r}; valid parameters: "
                    f"{', '.join(sorted(declared)) or 'none (it declares no parameters)'}"
                )
            self.params[key] = _checked_value(ompl_name, key, declared[key], value)

    def changed_params(self) -> dict[str, ParameterValue]:
        """The configured parameters whose value differs from OMPL's default (the ones :meth:`solve` sets)."""
        declared = declared_parameters(self.ompl_name)
        return {key: value for key, value in self.params.items() if value != declared[key].default}

    def check_compatible(self, steer: SteerFunction) -> None:
        """Refuse steer functions this planner cannot use or gives invalid paths with (``ValueError``)."""
        refusal = geometric_refusal(steer, f"{self.name} ({self.ompl_name})")
        if refusal is not None:
            raise ValueError(refusal)
        if not steer.symmetric and self.ompl_name in REVERSE_EDGE_PLANNERS:
            raise ValueError(
                f"planner {self.name} ({self.ompl_name}) returns invalid paths with the forward-only steer "
                f"function {steer.name!r}: it validates edges in the reverse direction, which an asymmetric "
                f"distance does not allow (an OMPL limitation). Use steer=reeds_shepp or steer=linear, or one of "
                f"the OMPL planners {', '.join(FORWARD_ONLY_PLANNERS)}"
            )

    def solve(self, problem: Problem) -> PlanResult:
        """Plan with OMPL within ``problem.time_limit`` s. OMPL must already be seeded (``seed_ompl``)."""
        self.check_compatible(problem.steer)
        # PRM and PRM* deadlock with a Python objective while solve() holds Python's lock: they solve without it
        release_gil = self.ompl_name in PYTHON_OBJECTIVE_DEADLOCKS and is_python_objective(problem)
        if not (math.isfinite(problem.time_limit) and problem.time_limit > 0):
            raise ValueError(
                f"planner {self.name}: time_limit must be a finite number > 0 (s), got {problem.time_limit!r}"
            )
        setup = make_setup(problem, f"planner {self.name} ({self.ompl_name})")
        simple_setup = setup.simple_setup
        planner = getattr(og, self.ompl_name)(setup.space_information)
        self._apply_parameters(planner)
        halton_offset = seed_offset(problem.seed) if self.sampler == "halton" else None
        halton_samplers: list[Any] = []  # keeps OMPL's Python samplers alive through the solve
        if halton_offset is not None:
            bounds = problem.scenario.environment.bounds
            sequence = HaltonSequence((bounds.x_min, bounds.x_max), (bounds.y_min, bounds.y_max), halton_offset)
            halton_samplers = install_halton(setup.space_information, sequence, problem.checker.is_free)
        simple_setup.setPlanner(planner)
        simple_setup.setup()

        def best_cost() -> float:
            return float(planner.bestCost().value())

        # One check before the clock: the first call of a numba checker may compile it, which must not eat the
        # planning time. The counters then start from zero for the solve.
        start = np.asarray(problem.scenario.start, dtype=float)
        problem.checker.is_free(*start)
        problem.motion.warm_up(start)
        problem.reset_counters()
        # the progress records falling costs: a maximised objective (clearance) gets its final cost only
        sample_best = self.ompl_name in BEST_COST_PLANNERS and not getattr(problem.objective, "maximize", False)
        sampler = _ProgressSampler(problem.time_limit, best_cost if sample_best else None)
        if self.ompl_name in CPP_TERMINATION_PLANNERS:
            termination = ob.timedPlannerTerminationCondition(problem.time_limit)  # its clock starts here
        else:
            termination = ob.PlannerTerminationCondition(sampler)
        started = time.perf_counter()
        sampler.started = started
        if release_gil:
            status_text = STATUS_NAMES[solve_without_gil(planner, problem.time_limit)]
        else:
            status_text = simple_setup.solve(termination).asString()
        planning_time = time.perf_counter() - started

        status: PlanStatus = "failed"
        waypoints = np.zeros((0, 3))
        cost: float | None = None
        message = f"OMPL status: {status_text}"
        if release_gil:
            message += "; solved with Python's lock released (PRM/PRM* with a Python objective)"
        if not problem.steer.symmetric and self.ompl_name in ONE_WAY_REWIRING_PLANNERS:
            message += (f"; note: {self.ompl_name}'s rewiring assumes a symmetric steer function, so with "
                        f"{problem.steer.name!r} it rarely improves its first solution (an OMPL limitation)")
        if simple_setup.haveSolutionPath():
            path = og.PathGeometric(simple_setup.getSolutionPath())  # a copy: the original dangles later
            waypoints = path_to_array(path)
            cost = float(path.cost(setup.objective).value())
            if simple_setup.haveExactSolutionPath():
                status = "exact"
            else:
                status = "approximate"
                difference = simple_setup.getProblemDefinition().getSolutionDifference()
                message += f"; approximate solution, {difference:.4g} from the goal (state-space distance)"
        progress = list(sampler.progress)
        if self.optimizing and status == "exact" and cost is not None and math.isfinite(cost):
            progress.append((planning_time, cost))  # the final best cost
        counters = problem.counters()
        del halton_samplers
        solution = WaypointPath(waypoints)
        message += objective_note(problem, solution, cost, self.optimizing or self.ompl_name == "PRM")
        if halton_offset is not None:
            message += f"; sampler halton, index offset {halton_offset} (from seed {problem.seed})"
        return PlanResult(
            status=status,
            path=solution,
            planning_time_s=planning_time,
            nodes=planner_data_vertices(setup, planner),
            cost=cost,
            collision_checks=counters.collision_checks,
            collision_time_s=counters.collision_time_s,
            steer_calls=counters.steer_calls,
            steer_time_s=counters.steer_time_s,
            nearest_metric=setup.metric.describe(),
            progress=progress,
            message=message,
            parameters=_read_back(self.ompl_name, planner.printSettings()),
        )

    def _apply_parameters(self, planner: Any) -> None:
        """Set the changed parameters through their typed setters and check that OMPL holds them.

        Some setters depend on another parameter (BITstar's just-in-time sampling needs ``use_k_nearest`` off),
        so the ones OMPL did not take are set a second time. A value OMPL still refuses (mutually exclusive
        options, options without effect in OMPL 2.0) raises ``ValueError``: a silently ignored setting would
        make the record lie.
        """
        declared = declared_parameters(self.ompl_name)
        pending = self.changed_params()
        if not pending:
            return
        for _ in range(2):
            for key, value in pending.items():
                setter = declared[key].setter
                assert setter is not None  # the constructor refuses changes to parameters without a setter
                getattr(planner, setter)(value)
            held = _read_back(self.ompl_name, planner.printSettings())
            pending = {key: value for key, value in pending.items() if not _same_value(held.get(key), value)}
            if not pending:
                return
        refused = ", ".join(f"{key}={value!r} (it holds {held.get(key)!r})" for key, value in pending.items())
        raise ValueError(
            f"planner {self.name} ({self.ompl_name}): OMPL did not accept {refused}; OMPL's log (a warning or an "
            "error) says why, e.g. mutually exclusive options"
        )


def final_objective_cost(problem: Problem, path: WaypointPath) -> float | None:
    """The objective's cost of the path as the record evaluates it (the steer-resampled evaluation states)."""
    if len(path.waypoints) < 2:
        return None
    value = problem.objective.path_cost(path.evaluation_states(problem.steer))
    return value if math.isfinite(value) else None


def objective_note(problem: Problem, path: WaypointPath, ompl_cost: float | None, optimizing: bool) -> str:
    """``; objective NAME optimized: final cost C (OMPL's cost O)`` for the record's message ("" without a path);
    ``objective NAME (not optimized): ...`` for a planner that stops at its first solution."""
    final = final_objective_cost(problem, path)
    if final is None:
        return ""
    ompl = f" (OMPL's cost {ompl_cost:.6g})" if ompl_cost is not None and math.isfinite(ompl_cost) else ""
    how = "optimized" if optimizing else "(not optimized)"
    return f"; objective {problem.objective.name} {how}: final cost {final:.6g}{ompl}"


def _same_value(held: Any, wanted: ParameterValue) -> bool:
    """Whether a read-back value equals the wanted one (printSettings prints 6 significant digits)."""
    if isinstance(wanted, float) and isinstance(held, float):
        return math.isclose(held, wanted, rel_tol=1e-5, abs_tol=1e-12)
    return held == wanted


class _ProgressSampler:
    """A Python termination condition: true once ``time_limit`` s have passed since ``started``.

    OMPL polls it once per planner iteration; at every poll it asks the planner's best cost and records
    ``(elapsed s, best cost)`` whenever that cost is finite and lower than the last one recorded, so each
    improvement is time-stamped at the first poll after the iteration that made it (at most one iteration late),
    not on a fixed sampling period.
    """

    def __init__(self, time_limit: float, best_cost: Callable[[], float] | None) -> None:
        self.time_limit = time_limit
        self.best_cost = best_cost
        self.started = time.perf_counter()
        self.progress: list[tuple[float, float]] = []
        self._last_cost = math.inf

    def __call__(self) -> bool:
        elapsed = time.perf_counter() - self.started
        if self.best_cost is not None:
            cost = self.best_cost()
            if cost < self._last_cost:  # NaN and +inf (no solution yet) never compare lower
                self._last_cost = cost
                self.progress.append((elapsed, cost))
        return elapsed >= self.time_limit


def _checked_value(ompl_name: str, key: str, parameter: DeclaredParameter, value: Any) -> ParameterValue:
    where = f"planner {ompl_name}: parameter {key!r}"
    if parameter.kind == "bool":
        if not isinstance(value, bool):
            raise ValueError(f"{where} must be true or false, got {value!r}")
        checked: ParameterValue = value
    elif parameter.kind == "int":
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise ValueError(f"{where} must be an integer >= 0, got {value!r}")
        checked = int(value)
    else:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise ValueError(f"{where} must be a finite number, got {value!r}")
        checked = float(value)
    if parameter.setter is None and checked != parameter.default:
        raise ValueError(
            f"{where} cannot be changed: the ompl wheel binds no setter for it; keep its default "
            f"{parameter.default!r}"
        )
    return checked


#: a ``name = value`` line of ``printSettings()`` (compiled at import: before a run's fork, not in every child)
_SETTING = re.compile(r"^(\S+) = (.*?)\s*$", flags=re.M)


def parse_settings(text: str) -> dict[str, str]:
    """The ``name = value`` lines of OMPL's ``Planner.printSettings()`` (the wheel cannot return ``params()``)."""
    return dict(_SETTING.findall(text))


def _parse_value(kind: str, text: str) -> ParameterValue:
    if kind == "bool":
        return text.strip() not in ("0", "false")
    if kind == "int":
        return int(text)
    return float(text)


def _read_back(ompl_name: str, settings: str) -> dict[str, Any]:
    """The planner's effective parameters after solving (``range = 0`` shows the range chosen at setup)."""
    declared = declared_parameters(ompl_name)
    values: dict[str, Any] = {}
    for key, text in parse_settings(settings).items():
        values[key] = _parse_value(declared[key].kind, text) if key in declared else text
    return values


def _unknown_planner_message(ompl_name: str) -> str:
    if ompl_name == "AORRTC":
        return "planner AORRTC is refused: it segfaults in the ompl wheel on SE(2)-type spaces, even in its destructor"
    return f"unknown OMPL planner {ompl_name!r}; expected one of {', '.join(OMPL_PLANNERS)}"


def _find_setter(planner: Any, key: str) -> str | None:
    candidates = SETTER_ALIASES.get(key, ("set" + "".join(word.capitalize() for word in key.split("_")),))
    return next((name for name in candidates if hasattr(planner, name)), None)


def _infer_kind(text: str) -> str:
    if text in ("0", "1"):
        return "bool"
    return "int" if re.fullmatch(r"-?\d+", text) else "float"


def generate_parameter_table() -> dict[str, dict[str, tuple[str, ParameterValue, str | None]]]:
    """Build the declared-parameter table from the installed wheel (creates OMPL objects: child or script only).

    The type of each parameter is the type its getter returns; a parameter without a bound setter (BFMT's
    ``balanced``, ``optimality``) gets a type inferred from its printed default.
    """
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_ERROR)
    space = ob.SE2StateSpace()
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0.0)
    bounds.setHigh(1.0)
    space.setBounds(bounds)
    space_information = ob.SpaceInformation(space)
    table: dict[str, dict[str, tuple[str, ParameterValue, str | None]]] = {}
    for ompl_name in OMPL_PLANNERS:
        planner = getattr(og, ompl_name)(space_information)
        entries: dict[str, tuple[str, ParameterValue, str | None]] = {}
        for key, text in sorted(parse_settings(planner.printSettings()).items()):
            setter = _find_setter(planner, key)
            getter = getattr(planner, "get" + setter[3:], None) if setter else None
            kind = type(getter()).__name__ if getter is not None else _infer_kind(text)
            entries[key] = (kind, _parse_value(kind, text), setter)
        table[ompl_name] = entries
    return table


def render_parameter_table(table: Mapping[str, Mapping[str, tuple[str, ParameterValue, str | None]]]) -> str:
    """The Python source of ``benchmr/backends/ompl/parameters.py`` for ``table``."""
    from importlib.metadata import version

    def literal(value: object) -> str:
        return json.dumps(value) if isinstance(value, str) else repr(value)

    lines = [
        '"""The declared parameters of the OMPL planners: (type, OMPL default, typed setter or None).',
        "",
        f"Generated from the printSettings() of the ompl {version('ompl')} wheel by",
        "``python -m benchmr.backends.ompl.planners``; do not edit by hand. tests/planners/test_ompl_parameters.py",
        "checks that it still matches the wheel.",
        '"""',
        "",
        "DECLARED_PARAMETERS: dict[str, dict[str, tuple[str, bool | int | float, str | None]]] = {",
    ]
    for ompl_name, entries in table.items():
        lines.append(f"    {literal(ompl_name)}: {{" + ("" if entries else "},"))
        for key, (kind, default, setter) in entries.items():
            lines.append(f"        {literal(key)}: ({literal(kind)}, {literal(default)}, {literal(setter)}),")
        if entries:
            lines.append("    },")
    lines.append("}")
    return "\n".join(lines) + "\n"


def main() -> None:
    """Regenerate ``benchmr/backends/ompl/parameters.py`` from the installed wheel."""
    target = Path(__file__).with_name("parameters.py")
    target.write_text(render_parameter_table(generate_parameter_table()))
    print(f"wrote {target}")


if __name__ == "__main__":
    main()
