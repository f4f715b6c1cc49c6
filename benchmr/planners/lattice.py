"""Lattice planners (SBPL's, as benchmr's own compiled code): ARA*, AD*, ANA* and MHA* over an (x, y, heading)
lattice of motion primitives (:mod:`benchmr.lattice`).

They plan with their primitives, not with the run's steer function (which they ignore): the path is a
:class:`~benchmr.core.path.Trajectory` of the primitives' intermediate poses, with driving directions, that the
run evaluates as it is and re-checks densely (Bench-MR trusted SBPL's paths unchecked). The start is a lattice
point (the lattice is anchored on it; a start heading between lattice headings is turned to in place first);
goal states are the lattice states within the goal tolerance, or the nearest one (then the result is
``approximate``). Costs and parameters are SBPL's as Bench-MR set them (nominal speed 0.2 m/s, 0.6 s per 45° in
place, initial ε 3, search for the whole time limit).

Counts: ``nodes`` are expansions; ``collision_checks`` are swept-footprint lookups (one per cell and primitive,
cached); ``collision_time`` is the time spent in those lookups, measured inside the compiled search with the
time-stamp counter (:mod:`benchmr.planners.cycles`). The lattice's preparation (raster, swept cells, heuristic)
is part of the planning time, not of the collision time. No steer function is called (``steer_calls`` and
``steer_time`` are null: the primitives are precomputed). ``progress`` holds each solution's time and the run
objective's cost, as a running best; the returned path is the best one by the objective (each solution's lattice
cost and ε are in the message).
"""

from __future__ import annotations

import inspect
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from benchmr.core.path import Trajectory
from benchmr.lattice.heuristics import HEURISTICS, goal_cells, heuristic, octile_dijkstra
from benchmr.lattice.lattice import Lattice
from benchmr.lattice.primitives import PrimitiveSet, generate_primitives, load_primitives
from benchmr.lattice.warm import NATIVE_SEARCH, warm_problem
from benchmr.objectives.path_length import PathLength
from benchmr.planners import cycles
from benchmr.planners.base import Planner, PlanResult, PlanStatus, Problem
from benchmr.search import lattice as search
from benchmr.search.heap import heap_grown, heap_push

#: expansions per compiled slice between two looks at the clock
SLICE = 4096


def objective_refusal(planner: Planner, problem: Problem, minimises: str) -> PlanResult | None:
    """A failed result naming the objective when it is not path length (benchmr's native search planners
    minimise their own cost and report progress in path length), else ``None``."""
    if isinstance(problem.objective, PathLength):
        return None
    return PlanResult(status="failed", nodes=0, collision_checks=0,
                      message=f"planner {planner.name} minimises {minimises} and reports path length; objective "
                              f"{problem.objective.name} is not supported (use objective=path_length)")


@dataclass
class _Search:
    """What one solve shares between its phases."""

    lattice: Lattice
    start: int
    targets: np.ndarray
    target_mask: np.ndarray
    h: np.ndarray
    started: float
    deadline: float
    #: [expansions, collision checks, collision ticks] (:mod:`benchmr.search.lattice`)
    counters: np.ndarray = field(default_factory=lambda: np.zeros(3, dtype=np.int64))
    solutions: list[tuple[float, float, float, np.ndarray, np.ndarray]] = field(default_factory=list)


class LatticePlanner(Planner):
    """Common part of the lattice planners (see the module docstring).

    Args:
        name: the public name.
        primitives: a shipped ``.mprim`` file name or a path.
        nominal_speed: forward speed (m/s) of the cost.
        time_to_turn_45_degs: seconds per 45° turned in place.
        heuristic: ``euclidean`` (SBPL's Euclidean distance over the speed) or ``dijkstra`` (the heading-free
            relaxation's exact cost-to-go, obstacles included); both admissible. On Berlin_0_256 rows the
            Euclidean one reached ARA*'s first solution about twice as fast: the inflated search follows the
            obstacle-aware one into gaps that the primitives cannot turn into.
        goal_tolerance_x, goal_tolerance_y: a goal box (m); ``null``: the scenario's goal radius.
        goal_tolerance_theta: heading tolerance (rad); ``null``: the scenario's.
        search_until_first_solution: stop at the first solution.
        generate: generate the primitives instead of reading ``primitives``: the keyword arguments of
            :func:`benchmr.lattice.primitives.generate_primitives` (``turning_radius`` m, ``resolution`` m,
            ``headings``, ``forward``, ``backward``, ``turn_in_place``, ``long_straight_m``).
    """

    optimizing = True
    backend = NATIVE_SEARCH
    #: whether the search runs from the start to the goal (AD* runs backward)
    searches_forward = True

    def __init__(self, name: str = "lattice", primitives: str = "unicycle_0.25.mprim", nominal_speed: float = 0.2,
                 time_to_turn_45_degs: float = 0.6, heuristic: str = "euclidean",
                 goal_tolerance_x: float | None = None, goal_tolerance_y: float | None = None,
                 goal_tolerance_theta: float | None = None, search_until_first_solution: bool = False,
                 generate: dict[str, Any] | None = None) -> None:
        self.name = name
        if heuristic not in HEURISTICS:
            raise ValueError(f"planner {name}: heuristic must be one of {', '.join(HEURISTICS)}, got {heuristic!r}")
        for key, value in (("nominal_speed", nominal_speed), ("time_to_turn_45_degs", time_to_turn_45_degs)):
            if not (isinstance(value, int | float) and value > 0 and math.isfinite(value)):
                raise ValueError(f"planner {name}: {key} must be a number > 0, got {value!r}")
        if generate is not None:
            options = dict(generate)
            allowed = set(inspect.signature(generate_primitives).parameters)
            unknown = sorted(set(options) - allowed)
            if unknown or "turning_radius" not in options or "resolution" not in options:
                raise ValueError(f"planner {name}: generate takes {', '.join(sorted(allowed))} (turning_radius and "
                                 f"resolution required), got {', '.join(sorted(options)) or 'nothing'}")
            self.primitive_set: PrimitiveSet = generate_primitives(**options)
        else:
            self.primitive_set = load_primitives(primitives)
        self.generate = None if generate is None else dict(generate)
        self.primitives_name = primitives if generate is None else self.primitive_set.source
        self.nominal_speed = float(nominal_speed)
        self.time_to_turn_45_degs = float(time_to_turn_45_degs)
        self.heuristic = heuristic
        self.tolerance = (goal_tolerance_x, goal_tolerance_y, goal_tolerance_theta)
        self.search_until_first_solution = bool(search_until_first_solution)

    def parameters(self) -> dict[str, Any]:
        return {"primitives": self.primitives_name, "generate": self.generate, "nominal_speed": self.nominal_speed,
                "time_to_turn_45_degs": self.time_to_turn_45_degs, "heuristic": self.heuristic,
                "goal_tolerance_x": self.tolerance[0], "goal_tolerance_y": self.tolerance[1],
                "goal_tolerance_theta": self.tolerance[2],
                "search_until_first_solution": self.search_until_first_solution}

    # -- the common frame ----------------------------------------------------------------------------------
    def solve(self, problem: Problem) -> PlanResult:
        refused = objective_refusal(self, problem, "SBPL's driving time over the lattice")
        if refused is not None:
            return refused
        cycles.calibrate()  # once per process (the parent's rate is inherited)
        started = time.perf_counter()
        #: the last solve's solutions: (elapsed s, lattice cost ms, ε or bound), in the order found
        self.solutions: list[tuple[float, float, float]] = []
        lattice = Lattice(self.primitive_set, problem.scenario, self.nominal_speed, self.time_to_turn_45_degs)
        start_pose = problem.scenario.start
        start = lattice.nearest_state(start_pose.x, start_pose.y, start_pose.yaw)
        ix, iy, _ = lattice.decode(start) if start is not None else (0, 0, 0)
        if start is None or not lattice.arrays.free[iy, ix]:
            return self._failed(started, "the start lies in a blocked cell of the lattice's raster "
                                         f"(resolution {lattice.resolution} m)")
        targets = lattice.goal_states(*self.tolerance)
        if targets.size == 0:
            return self._failed(started, "the goal lies outside the lattice")
        mask = np.zeros(lattice.state_count, dtype=np.bool_)
        mask[targets] = True
        if self.searches_forward:
            h = heuristic(lattice, goal_cells(lattice, targets), self.heuristic,
                          origin=start // lattice.heading_count).ravel()
        else:  # a backward search makes its own heuristic (to the start)
            h = np.zeros(0)
        state = _Search(lattice, start, targets, mask, h, started, started + problem.time_limit)
        prepared = time.perf_counter() - started
        message = self._search(state)
        result = self._result(problem, state, message)
        result.message += f"; lattice and heuristic prepared in {prepared:.3f} s"
        return result

    def _search(self, state: _Search) -> str:
        raise NotImplementedError

    def _failed(self, started: float, message: str) -> PlanResult:
        return PlanResult(status="failed", planning_time_s=time.perf_counter() - started, nodes=0,
                          collision_checks=0, collision_time_s=0.0, message=message, parameters=self.parameters())

    def _chain(self, state: _Search, parent_primitive: np.ndarray, end: int,
               forward: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """The poses and directions from the start to the goal state, following the primitives back from
        ``end`` (forward: the primitive that reached a state leads back to its parent; backward: the primitive
        applied at a state leads on to its parent)."""
        lattice, a = state.lattice, state.lattice.arrays
        states = [int(end)]
        primitives = []
        while True:
            s = states[-1]
            p = int(parent_primitive[s])
            if p < 0:
                break
            ix, iy, _ = lattice.decode(s)
            if forward:
                parent = lattice.state(ix - int(a.dx[p]), iy - int(a.dy[p]), int(a.start_heading[p]))
            else:
                parent = lattice.state(ix + int(a.dx[p]), iy + int(a.dy[p]), int(a.end_heading[p]))
            primitives.append(p)
            states.append(parent)
        if forward:
            states.reverse()
            primitives.reverse()
        return state.lattice.poses(states, primitives)

    def _record(self, state: _Search, lattice_cost: float, epsilon: float, poses: np.ndarray,
                directions: np.ndarray) -> None:
        state.solutions.append((time.perf_counter() - state.started, lattice_cost, epsilon, poses, directions))
        self.solutions.append((state.solutions[-1][0], lattice_cost, epsilon))

    def _result(self, problem: Problem, state: _Search, message: str) -> PlanResult:
        elapsed = time.perf_counter() - state.started
        nodes, checks = int(state.counters[0]), int(state.counters[1])
        collision_time = float(state.counters[2]) / cycles.calibrate()
        if not state.solutions:
            return PlanResult(status="failed", planning_time_s=elapsed, nodes=nodes, collision_checks=checks,
                              collision_time_s=collision_time, message=message or "no solution",
                              parameters=self.parameters())
        scenario = problem.scenario
        start = np.array([scenario.start.x, scenario.start.y, scenario.start.yaw])
        progress: list[tuple[float, float]] = []
        best: tuple[float, np.ndarray, np.ndarray] | None = None
        for when, _cost, _eps, poses, directions in state.solutions:
            if abs((poses[0, 2] - start[2] + math.pi) % (2 * math.pi) - math.pi) > 1e-9:
                poses = np.vstack([start, poses])  # turn in place to the lattice heading first
                directions = np.concatenate([[1.0], directions])
            poses = poses.copy()
            poses[:, 2] = (poses[:, 2] + math.pi) % (2 * math.pi) - math.pi
            objective = float(problem.objective.path_cost(poses))
            if best is None or objective < best[0]:
                best = (objective, poses, directions)
            progress.append((when, best[0]))
        assert best is not None
        cost, poses, directions = best
        status: PlanStatus = "exact" if scenario.reaches_goal(poses[-1]) else "approximate"
        trail = ", ".join(f"ε {eps:g}: {lattice_cost / 1000:.2f} s at {when:.3f} s"
                          for when, lattice_cost, eps, _, _ in state.solutions)
        text = f"{len(state.solutions)} solution(s) ({trail})" + (f"; {message}" if message else "")
        return PlanResult(status=status, path=Trajectory(poses, directions), planning_time_s=elapsed, nodes=nodes,
                          cost=cost, collision_checks=checks, collision_time_s=collision_time, progress=progress,
                          message=text,
                          parameters=self.parameters())


def _tree(states: int) -> tuple[np.ndarray, np.ndarray]:
    """g (inf) and the primitive that reached each state; the latter is read only where g is finite, so it is
    left uninitialised (no page is touched before the search writes it)."""
    return np.full(states, np.inf), np.empty(states, dtype=np.int16)


def _heap() -> tuple[np.ndarray, np.ndarray]:
    return np.empty(1024), np.empty(1024, dtype=np.int64)


class ARAStar(LatticePlanner):
    """ARA* (Likhachev, Gordon and Thrun 2003): weighted A* with ε decreasing from ``initial_epsilon`` by
    ``epsilon_decrement`` after each solution, reusing its search; each solution is ε-suboptimal in lattice cost.

    Args (besides :class:`LatticePlanner`'s):
        initial_epsilon: the first inflation (Bench-MR: 3).
        epsilon_decrement: the step between iterations (SBPL: 0.2).
    """


    def __init__(self, name: str = "arastar", initial_epsilon: float = 3.0, epsilon_decrement: float = 0.2,
                 **options: Any) -> None:
        super().__init__(name=name, **options)
        if not (isinstance(initial_epsilon, int | float) and initial_epsilon >= 1.0):
            raise ValueError(f"planner {name}: initial_epsilon must be a number >= 1, got {initial_epsilon!r}")
        if not (isinstance(epsilon_decrement, int | float) and epsilon_decrement > 0):
            raise ValueError(f"planner {name}: epsilon_decrement must be a number > 0, got {epsilon_decrement!r}")
        if (initial_epsilon - 1.0) / epsilon_decrement > 30000:
            raise ValueError(f"planner {name}: epsilon_decrement {epsilon_decrement} takes more than 30000 "
                             f"iterations from initial_epsilon {initial_epsilon} to 1")
        self.initial_epsilon = float(initial_epsilon)
        self.epsilon_decrement = float(epsilon_decrement)

    def parameters(self) -> dict[str, Any]:
        return {**super().parameters(), "initial_epsilon": self.initial_epsilon,
                "epsilon_decrement": self.epsilon_decrement}

    def _search(self, state: _Search) -> str:
        lattice, a = state.lattice, state.lattice.arrays
        n = lattice.state_count
        g, parent_primitive = _tree(n)
        closed = np.zeros(n, dtype=np.int16)  # the iteration (from 1) that expanded a state
        incons_flag = np.zeros(n, dtype=np.bool_)
        incons = np.empty(1024, dtype=np.int64)
        cache = np.zeros(lattice.nx * lattice.ny * len(a.cost), dtype=np.uint8)
        keys, items = _heap()
        if self.searches_forward:
            roots, target, h = np.array([state.start]), state.target_mask, state.h
            by_ptr, by_ids = a.by_start, a.by_start_ids
        else:  # backward: from every goal state to the start, with the heuristic to the start
            roots = state.targets
            target = np.zeros(n, dtype=np.bool_)
            target[state.start] = True
            h = heuristic(lattice, goal_cells(lattice, np.array([state.start])), self.heuristic, reverse=True,
                          origin=int(state.targets[0]) // lattice.heading_count).ravel()
            by_ptr, by_ids = a.by_end, a.by_end_ids
        size = 0
        eps = self.initial_epsilon
        for root in roots:
            g[root] = 0.0
            parent_primitive[root] = -1
            if size == keys.size:
                keys, items = heap_grown(keys, items)
            size = heap_push(keys, items, size, eps * h[root // lattice.heading_count], int(root))
        best = next((int(root) for root in roots if target[root]), -1)
        iteration, n_incons = 1, 0
        while True:
            status, size, keys, items, n_incons, incons, best = search.ara_improve(
                eps, SLICE, self.searches_forward, g, parent_primitive, closed, iteration, incons_flag, incons,
                n_incons, keys, items, size, h, target, best, a.free, a.dx, a.dy, a.start_heading, a.end_heading,
                a.cost, a.swept_start, a.swept, by_ptr, by_ids, cache, state.counters)
            now = time.perf_counter()
            if status == search.SOLVED:
                if best < 0:
                    return "the lattice holds no path to the goal" if size == 0 else ""
                poses, directions = self._chain(state, parent_primitive, best, self.searches_forward)
                if not state.solutions or g[best] < state.solutions[-1][1]:
                    self._record(state, float(g[best]), eps, poses, directions)
                if eps <= 1.0 or self.search_until_first_solution:
                    return "optimal in lattice cost (ε = 1)" if eps <= 1.0 else "stopped at the first solution"
                if time.perf_counter() >= state.deadline:
                    return f"time limit reached after ε {eps:g}"
                eps = max(1.0, eps - self.epsilon_decrement)
                iteration += 1
                keys, items, size = search.ara_reopen(eps, g, closed, iteration, incons_flag, incons, n_incons,
                                                      keys, items, size, h, lattice.heading_count)
                n_incons = 0
            if now >= state.deadline:
                return f"time limit reached at ε {eps:g}"


class ADStar(ARAStar):
    """AD* (Likhachev et al. 2005) as SBPL's ADPlanner runs it on a static map: ARA*'s anytime search, backward
    from the goal states to the start (the D* family's direction, so a moving robot could reuse the search). The
    map never changes during a run, so AD*'s repair of edges whose cost rises (under-consistent states) never
    triggers and is not implemented."""

    searches_forward = False

    def __init__(self, name: str = "adstar", **options: Any) -> None:
        super().__init__(name=name, **options)


class ANAStar(LatticePlanner):
    """ANA* (van den Berg, Shah, Huang and Goldberg 2011): anytime without an ε schedule; it expands the state
    of largest (G − g)/h, where G is the best solution's cost, and each new solution prunes the open list."""

    def __init__(self, name: str = "anastar", **options: Any) -> None:
        super().__init__(name=name, **options)

    def _search(self, state: _Search) -> str:
        lattice, a = state.lattice, state.lattice.arrays
        n = lattice.state_count
        g, parent_primitive = _tree(n)
        queued = np.zeros(n, dtype=np.bool_)
        cache = np.zeros(lattice.nx * lattice.ny * len(a.cost), dtype=np.uint8)
        keys, items = _heap()
        bound = np.array([np.inf])
        g[state.start] = 0.0
        parent_primitive[state.start] = -1
        queued[state.start] = True
        size = heap_push(keys, items, 0, float(state.h[state.start // lattice.heading_count]), state.start)
        best, best_cost = -1, math.inf
        while True:
            status, size, keys, items, found = search.ana_improve(
                SLICE, g, parent_primitive, queued, keys, items, size, state.h, state.target_mask, best,
                best_cost, a.free, a.dx, a.dy, a.end_heading, a.cost, a.swept_start, a.swept, a.by_start,
                a.by_start_ids, cache, state.counters, bound)
            if status == search.SOLVED:
                if best < 0:
                    return "the lattice holds no path to the goal"
                return "optimal in lattice cost (open list exhausted)"
            if status == search.IMPROVED:
                best, best_cost = found, float(g[found])
                poses, directions = self._chain(state, parent_primitive, best)
                self._record(state, best_cost, float(bound[0]), poses, directions)
                if self.search_until_first_solution:
                    return "stopped at the first solution"
                if time.perf_counter() >= state.deadline:
                    return f"time limit reached (bound E {bound[0]:.3g})"
                keys, items, size = search.ana_rekey(g, queued, keys, items, size, state.h, best_cost,
                                                     lattice.heading_count)
            if time.perf_counter() >= state.deadline:
                return f"time limit reached (bound E {bound[0]:.3g})"


class MHAStar(LatticePlanner):
    """Shared MHA* (Aine et al. 2016): an anchor search with the admissible heuristic and one with the
    inadmissible 8-connected grid distance (:func:`benchmr.lattice.heuristics.octile_dijkstra`); the solution
    costs at most ``w1 · w2`` times the optimal lattice cost. One search (not anytime).

    Args (besides :class:`LatticePlanner`'s):
        w1: inflation of both heuristics (SBPL's MHA* initial ε 3 is Bench-MR's setting; default 2).
        w2: how far the inadmissible queue may lead the anchor (default 1.5).
    """

    optimizing = False

    def __init__(self, name: str = "mhastar", w1: float = 2.0, w2: float = 1.5, **options: Any) -> None:
        super().__init__(name=name, **options)
        for key, value in (("w1", w1), ("w2", w2)):
            if not (isinstance(value, int | float) and value >= 1.0):
                raise ValueError(f"planner {name}: {key} must be a number >= 1, got {value!r}")
        self.w1, self.w2 = float(w1), float(w2)

    def parameters(self) -> dict[str, Any]:
        return {**super().parameters(), "w1": self.w1, "w2": self.w2}

    def _search(self, state: _Search) -> str:
        lattice, a = state.lattice, state.lattice.arrays
        n = lattice.state_count
        g, parent_primitive = _tree(n)
        closed_anchor = np.zeros(n, dtype=np.bool_)
        closed_inadmissible = np.zeros(n, dtype=np.bool_)
        cache = np.zeros(lattice.nx * lattice.ny * len(a.cost), dtype=np.uint8)
        h1 = octile_dijkstra(lattice, goal_cells(lattice, state.targets)).ravel()
        keys0, items0 = _heap()
        keys1, items1 = _heap()
        cell = state.start // lattice.heading_count
        g[state.start] = 0.0
        parent_primitive[state.start] = -1
        size0 = heap_push(keys0, items0, 0, self.w1 * float(state.h[cell]), state.start)
        size1 = heap_push(keys1, items1, 0, self.w1 * float(h1[cell]), state.start)
        best = int(state.start) if state.target_mask[state.start] else -1
        while True:
            status, size0, keys0, items0, size1, keys1, items1, best = search.mha_search(
                SLICE, self.w1, self.w2, g, parent_primitive, closed_anchor, closed_inadmissible, keys0,
                items0, size0, keys1, items1, size1, state.h, h1, state.target_mask, best, a.free, a.dx, a.dy,
                a.end_heading, a.cost, a.swept_start, a.swept, a.by_start, a.by_start_ids, cache, state.counters)
            if status == search.SOLVED:
                if best < 0:
                    return "the lattice holds no path to the goal"
                poses, directions = self._chain(state, parent_primitive, best)
                self._record(state, float(g[best]), self.w1 * self.w2, poses, directions)
                return f"within {self.w1 * self.w2:g} × the optimal lattice cost"
            if time.perf_counter() >= state.deadline:
                return "time limit reached"


def _warm_up() -> None:
    """Run every lattice planner once on :func:`~benchmr.lattice.warm.warm_problem` (loads its compiled searches)."""
    problem = warm_problem()
    for planner in (ARAStar(primitives="unicycle_0.25.mprim"), ADStar(), ANAStar(), MHAStar()):
        planner.solve(problem)


NATIVE_SEARCH.serves(_warm_up)
