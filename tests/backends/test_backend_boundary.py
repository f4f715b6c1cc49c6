"""Only the OMPL backend knows OMPL: no other module of benchmr imports ``ompl`` or the OMPL backend."""

from __future__ import annotations

import ast
from pathlib import Path

import benchmr

PACKAGE = Path(benchmr.__file__).resolve().parent
OMPL_BACKEND = PACKAGE / "backends" / "ompl"


def imported_modules(path: Path) -> set[str]:
    """Every module an ``import`` or ``from ... import`` statement of ``path`` names, at any depth."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return names


def offenders(prefixes: tuple[str, ...]) -> list[str]:
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if OMPL_BACKEND in path.parents:
            continue
        bad = sorted(n for n in imported_modules(path) if any(n == p or n.startswith(p + ".") for p in prefixes))
        found += [f"{path.relative_to(PACKAGE.parent)} imports {name}" for name in bad]
    return found


def test_only_the_ompl_backend_imports_ompl() -> None:
    assert offenders(("ompl",)) == []


def test_no_module_outside_the_backend_depends_on_it() -> None:
    assert offenders(("benchmr.backends.ompl",)) == []


def test_the_check_sees_imports_inside_functions(tmp_path: Path) -> None:
    module = tmp_path / "m.py"
    module.write_text("def f():\n    from ompl import base\n    import ompl.geometric\n")
    assert imported_modules(module) == {"ompl", "ompl.geometric"}
