"""The warmed backends of benchmr's own planners: imports go one way (planner -> backend), and each planner
module registers its own warm-up."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import benchmr

ROOT = Path(benchmr.__file__).resolve().parent


def imported_modules(path: Path) -> set[str]:
    """Every module ``path`` imports, at the top or inside a function."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            names.update(f"{node.module}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
    return names


@pytest.mark.parametrize(("backend_file", "planners"), [
    ("lattice/warm.py", ("benchmr.planners.grid", "benchmr.planners.lattice")),
    ("planners/propagation.py", ("benchmr.planners.fp_sst", "benchmr.planners.fp_pdst")),
])
def test_a_backend_module_imports_none_of_its_planners(backend_file: str, planners: tuple[str, ...]) -> None:
    assert not imported_modules(ROOT / backend_file) & set(planners)


def test_each_planner_module_registers_its_warm_up() -> None:
    from benchmr.lattice.warm import NATIVE_SEARCH
    from benchmr.planners import fp_pdst, fp_sst, grid, lattice, propagation

    assert {grid._warm_up, lattice._warm_up} <= set(NATIVE_SEARCH._warm_ups)
    assert {fp_sst._warm_up, fp_pdst._warm_up} <= set(propagation.PROPAGATION._warm_ups)
    assert grid.GridSearchPlanner.backend is lattice.ARAStar.backend is NATIVE_SEARCH
