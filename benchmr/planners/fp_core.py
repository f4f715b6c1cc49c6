"""The compiled loops of benchmr's forward-propagation planners that test collision, written against one collision
kernel named ``POSE_FREE`` (a global, not an argument).

numba caches a compiled function across processes only when the functions it calls are globals, so each
collision kernel gets its own copy of this module (:func:`benchmr.planners.propagation.specialized`) whose
``# kernel`` import line names that kernel; each copy is compiled once and then loaded from numba's cache by every
later process (a run's child included). This file itself is the copy for the grid's point-robot test.
Units: metres, radians, seconds.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from benchmr.collision.grid import _point_pose_free as POSE_FREE  # kernel
from benchmr.dynamics.equations import bound, wrap
from benchmr.dynamics.integrate import rk4_step, step_count
from benchmr.planners import cycles
from benchmr.planners.propagation import (
    BEST_NODE,
    CLOSEST_NODE,
    COLLISION_TICKS,
    ITERATIONS,
    NODES,
    PROPAGATIONS,
    SAMPLES,
    STEER_TICKS,
    TESTED,
    WITNESSES,
    goal_gap,
    grid_cell,
    grid_cheapest_within,
    grid_insert,
    grid_nearest,
    reaches_goal,
    sample_control,
    sample_state,
    sample_steps,
)


@njit(cache=True)
def segment_free(collision_args: tuple, a: np.ndarray, b: np.ndarray, check_step: float,
                  rotation_radius: float) -> tuple[bool, int]:
    """Whether the straight samples after ``a`` up to ``b`` (included) are free; ``(free, poses tested)``."""
    span = math.hypot(b[0] - a[0], b[1] - a[1]) + rotation_radius * abs(wrap(b[2] - a[2]))
    count = max(1, math.ceil(span / check_step)) if span > 0.0 else 1
    turn = wrap(b[2] - a[2])
    for i in range(1, count + 1):
        t = i / count
        x = a[0] + t * (b[0] - a[0])
        y = a[1] + t * (b[1] - a[1])
        yaw = wrap(a[2] + t * turn)
        if not POSE_FREE(x, y, yaw, *collision_args):
            return False, i
    return True, count


@njit(cache=True)
def propagate_while_valid(kind: int, params: np.ndarray, integration_step: float,
                          state: np.ndarray, control: np.ndarray, steps: int, propagation_step: float,
                          collision_args: tuple, check_step: float,
                          rotation_radius: float, counts: np.ndarray) -> tuple[np.ndarray, int, int, float]:
    """Apply ``control`` from ``state`` for up to ``steps`` propagation steps, testing collision densely.

    Returns ``(end state, valid steps, poses tested, arc length m)``: the state after the last propagation step
    whose every tested pose is free, how many such steps there were (0: the first one collides), and the path
    length driven up to it (the sum of the integrated states' position changes). Each propagation step is first
    integrated, then tested; the time-stamp counter's ticks of each part are added to ``counts[STEER_TICKS]``
    (integration) and ``counts[COLLISION_TICKS]`` (collision tests), three readings per propagation step.
    """
    sub = step_count(propagation_step, integration_step)
    dt = propagation_step / sub
    current = state.copy()
    piece = np.empty((sub + 1, state.shape[0]))
    tested = 0
    length = 0.0
    for k in range(steps):
        began = cycles.ticks()
        piece[0] = current
        for i in range(sub):
            following = rk4_step(kind, piece[i], control, dt, params)
            bound(kind, following, params)
            piece[i + 1] = following
        integrated = cycles.ticks()
        counts[STEER_TICKS] += integrated - began
        driven = 0.0
        for i in range(sub):
            free, count = segment_free(collision_args, piece[i], piece[i + 1], check_step, rotation_radius)
            tested += count
            if not free:
                counts[COLLISION_TICKS] += cycles.ticks() - integrated
                return current, k, tested, length
            driven += math.hypot(piece[i + 1, 0] - piece[i, 0], piece[i + 1, 1] - piece[i, 1])
        counts[COLLISION_TICKS] += cycles.ticks() - integrated
        current = piece[sub].copy()
        length += driven
    return current, steps, tested, length


@njit(cache=True)
def sst_batch(iterations: int, kind: int, params: np.ndarray, integration_step: float,
               control_low: np.ndarray, control_high: np.ndarray, state_low: np.ndarray, state_high: np.ndarray,
               halton: bool, halton_offset: int, goal_state: np.ndarray, position_tolerance: float,
               heading_tolerance: float, goal_bias: float,
               selection_radius: float, pruning_radius: float, propagation_step: float, min_steps: int,
               max_steps: int, collision_args: tuple, check_step: float, rotation_radius: float,
               states: np.ndarray, parent: np.ndarray, controls: np.ndarray, steps: np.ndarray, cost: np.ndarray,
               active: np.ndarray, in_tree: np.ndarray, children: np.ndarray, witness_states: np.ndarray,
               witness_node: np.ndarray, witness_used: np.ndarray, grid: np.ndarray, node_head: np.ndarray,
               node_next: np.ndarray, witness_head: np.ndarray, witness_next: np.ndarray, counts: np.ndarray,
               best: np.ndarray, drawn: np.ndarray) -> None:
    """``iterations`` SST iterations on the arrays (capacity for ``iterations`` more nodes and witnesses). The k-th
    state sample of the tree (``counts[SAMPLES]``) is uniform or, with ``halton``, the Halton point of index
    ``halton_offset + k``; the first ``len(drawn)`` of them are kept in ``drawn``."""
    for _ in range(iterations):
        counts[ITERATIONS] += 1
        if np.random.random() < goal_bias:
            sample = goal_state.copy()
        else:
            counts[SAMPLES] += 1
            sample = sample_state(state_low, state_high, halton, halton_offset + counts[SAMPLES])
            if counts[SAMPLES] <= drawn.shape[0]:
                drawn[counts[SAMPLES] - 1] = sample
        chosen = grid_cheapest_within(sample, selection_radius, grid, node_head, node_next, states, active, cost)
        if chosen < 0:
            chosen, _ = grid_nearest(sample, grid, node_head, node_next, states, active)
        control = sample_control(control_low, control_high)
        duration = sample_steps(min_steps, max_steps)
        end, valid, tested, length = propagate_while_valid(
            kind, params, integration_step, states[chosen], control, duration, propagation_step,
            collision_args, check_step, rotation_radius, counts)
        counts[TESTED] += tested
        counts[PROPAGATIONS] += 1
        if valid < min_steps:
            continue
        new_cost = cost[chosen] + length
        witness, witness_distance = grid_nearest(end, grid, witness_head, witness_next, witness_states,
                                                 witness_used)
        if witness < 0 or witness_distance > pruning_radius:
            witness = counts[WITNESSES]
            witness_states[witness] = end
            witness_node[witness] = -1
            witness_used[witness] = True
            grid_insert(witness_head, witness_next, witness, grid_cell(end, grid))
            counts[WITNESSES] += 1
        previous = witness_node[witness]
        if previous >= 0 and not new_cost < cost[previous]:
            continue
        node = counts[NODES]
        states[node] = end
        parent[node] = chosen
        controls[node] = control
        steps[node] = valid
        cost[node] = new_cost
        active[node] = True
        in_tree[node] = True
        children[node] = 0
        children[chosen] += 1
        counts[NODES] += 1
        grid_insert(node_head, node_next, node, grid_cell(end, grid))
        witness_node[witness] = node
        if reaches_goal(end, goal_state, position_tolerance, heading_tolerance) and new_cost < best[0]:
            best[0] = new_cost
            counts[BEST_NODE] = node
        gap = goal_gap(end, goal_state)
        if gap < best[1]:
            best[1] = gap
            counts[CLOSEST_NODE] = node
        if previous >= 0:  # the dominated representative turns inactive; inactive leaves leave the tree
            active[previous] = False
            leaf = previous
            while leaf >= 0 and not active[leaf] and children[leaf] == 0 and in_tree[leaf]:
                in_tree[leaf] = False
                up = parent[leaf]
                if up >= 0:
                    children[up] -= 1
                leaf = up


@njit(cache=True)
def checked_steps(kind: int, params: np.ndarray, integration_step: float, states: np.ndarray, controls: np.ndarray,
                  propagation_step: float, collision_args: tuple, check_step: float, rotation_radius: float,
                  counts: np.ndarray) -> int:
    """One collision-checked propagation step from each state under its control (for ``benchmr-bench
    propagation``); returns the poses tested (ticks into ``counts`` as :func:`propagate_while_valid`)."""
    tested = 0
    for i in range(states.shape[0]):
        _, _, count, _ = propagate_while_valid(kind, params, integration_step, states[i], controls[i], 1,
                                               propagation_step, collision_args, check_step, rotation_radius,
                                               counts)
        tested += count
    return tested


@njit(cache=True)
def _leaf_of(x: float, y: float, cells: np.ndarray, children: np.ndarray) -> int:
    """The leaf of the binary space partition containing (x, y); cells rows are ``[x0, y0, x1, y1]``."""
    cell = 0
    while children[cell] >= 0:
        left = children[cell]
        box = cells[left]
        cell = left if (x < box[2] and y < box[3]) and x >= box[0] and y >= box[1] else left + 1
    return cell


@njit(cache=True)
def pdst_batch(iterations: int, kind: int, params: np.ndarray, integration_step: float, control_low: np.ndarray,
               control_high: np.ndarray, goal_state: np.ndarray, position_tolerance: float,
               heading_tolerance: float, goal_bias: float, propagation_step: float, min_steps: int, max_steps: int,
               collision_args: tuple, check_step: float, rotation_radius: float, starts: np.ndarray,
               ends: np.ndarray, parent: np.ndarray, branch: np.ndarray, controls: np.ndarray, steps: np.ndarray,
               selected: np.ndarray, cell_of: np.ndarray, cells: np.ndarray, children: np.ndarray,
               counts: np.ndarray, best: np.ndarray) -> None:
    """``iterations`` PDST iterations; stops early once a sample's end reaches the goal (``counts[BEST_NODE]``).

    ``counts[WITNESSES]`` holds the number of BSP cells here (capacity: 2 more per iteration)."""
    for _ in range(iterations):
        if counts[BEST_NODE] >= 0:
            return
        counts[ITERATIONS] += 1
        samples = counts[NODES]
        chosen = -1
        if np.random.random() < goal_bias:  # benchmr's goal bias: the sample that ends nearest the goal
            nearest = math.inf
            for i in range(samples):
                gap = goal_gap(ends[i], goal_state)
                if gap < nearest:
                    nearest = gap
                    chosen = i
        else:  # Ladd & Kavraki's priority: rarely selected samples in large cells first
            score = math.inf
            for i in range(samples):
                box = cells[cell_of[i]]
                value = 2.0 ** selected[i] / ((box[2] - box[0]) * (box[3] - box[1]))
                if value < score:
                    score = value
                    chosen = i
        selected[chosen] += 1
        # a random state along the chosen sample's path segment: after 0..steps of its propagation steps
        at = np.random.randint(0, steps[chosen] + 1) if chosen > 0 else 0
        origin = starts[chosen].copy()
        if at > 0:
            began = cycles.ticks()
            sub = step_count(propagation_step, integration_step)
            dt = propagation_step / sub
            for _ in range(at * sub):
                origin = rk4_step(kind, origin, controls[chosen], dt, params)
                bound(kind, origin, params)
            counts[STEER_TICKS] += cycles.ticks() - began
        control = sample_control(control_low, control_high)
        duration = sample_steps(min_steps, max_steps)
        end, valid, tested, _ = propagate_while_valid(kind, params, integration_step, origin, control, duration,
                                                      propagation_step, collision_args, check_step,
                                                      rotation_radius, counts)
        counts[TESTED] += tested
        counts[PROPAGATIONS] += 1
        if valid >= min_steps:
            node = samples
            starts[node] = origin
            ends[node] = end
            parent[node] = chosen
            branch[node] = at
            controls[node] = control
            steps[node] = valid
            selected[node] = 0
            cell_of[node] = _leaf_of(end[0], end[1], cells, children)
            counts[NODES] += 1
            if reaches_goal(end, goal_state, position_tolerance, heading_tolerance):
                counts[BEST_NODE] = node
            gap = goal_gap(end, goal_state)
            if gap < best[1]:
                best[1] = gap
                counts[CLOSEST_NODE] = node
        # subdivide the chosen sample's cell along its longer side; its samples move to the halves
        cell = cell_of[chosen]
        box = cells[cell]
        first = counts[WITNESSES]
        cells[first] = box
        cells[first + 1] = box
        if box[2] - box[0] >= box[3] - box[1]:
            middle = 0.5 * (box[0] + box[2])
            cells[first, 2] = middle
            cells[first + 1, 0] = middle
        else:
            middle = 0.5 * (box[1] + box[3])
            cells[first, 3] = middle
            cells[first + 1, 1] = middle
        children[cell] = first
        children[first] = -1
        children[first + 1] = -1
        counts[WITNESSES] += 2
        for i in range(counts[NODES]):
            if cell_of[i] == cell:
                x, y = ends[i, 0], ends[i, 1]
                inside = cells[first, 0] <= x < cells[first, 2] and cells[first, 1] <= y < cells[first, 3]
                cell_of[i] = first if inside else first + 1
