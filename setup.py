"""The build hook that ships the repository's top-level ``conf/`` and ``sweeps/`` folders inside the package.

Everything else is declared in pyproject.toml. A wheel (and so a non-editable ``pip install``) gets copies in
``benchmr/_conf`` and ``benchmr/_sweeps``; an editable install gets none and reads the repository's folders, so
that edits show at once. ``benchmr.components.shipped_folder`` is the one place that decides which is used.
MANIFEST.in puts both folders into the source distribution, so that a wheel built from it has them too.
"""

from __future__ import annotations

from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
SHIPPED = {"conf": "_conf", "sweeps": "_sweeps"}  # repository folder -> folder inside the benchmr package


def shipped_files() -> list[tuple[Path, Path]]:
    """(source, destination relative to the build's package root) of every file benchmr ships as config."""
    if not (ROOT / "conf" / "config.yaml").is_file():
        raise SystemExit(f"benchmr's build needs {ROOT / 'conf' / 'config.yaml'}: conf/ and sweeps/ ship in the wheel")
    pairs = []
    for folder, inside in SHIPPED.items():
        for source in sorted((ROOT / folder).rglob("*")):
            if source.is_file() and "__pycache__" not in source.parts:
                pairs.append((source, Path("benchmr", inside, source.relative_to(ROOT / folder))))
    return pairs


class BuildPyWithConfigs(build_py):
    """``build_py`` that also copies conf/ and sweeps/ into the built package (not in editable mode)."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return
        for source, destination in shipped_files():
            target = Path(self.build_lib) / destination
            self.mkpath(str(target.parent))
            self.copy_file(str(source), str(target))

    def get_outputs(self, include_bytecode: bool = True) -> list[str]:
        outputs = list(super().get_outputs(include_bytecode))
        if not getattr(self, "editable_mode", False):
            outputs += [str(Path(self.build_lib) / destination) for _, destination in shipped_files()]
        return outputs


setup(cmdclass={"build_py": BuildPyWithConfigs})
