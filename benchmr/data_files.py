"""Locating the data files that benchmr ships (maps, scenarios, images, SVG worlds, footprints)."""

from __future__ import annotations

from pathlib import Path

DATA_DIR = Path(__file__).resolve().parent / "data"


def resolve_data_file(name: str | Path, folder: str) -> Path:
    """Return a shipped file's path (``data/<folder>/<name>``) for a bare shipped name, else ``name`` as a path.

    A bare name (no folder part) of a shipped file always means the shipped file, so that a stray file of the
    same name in the working directory cannot replace it; write ``./name`` to use a local file.
    Raises ``FileNotFoundError`` naming both places looked at.
    """
    given = Path(name).expanduser()
    shipped = DATA_DIR / folder / str(name)
    if given.name == str(name) and shipped.is_file():
        return shipped
    if given.is_file():
        return given.resolve()
    available = sorted(p.name for p in (DATA_DIR / folder).glob("*")) if (DATA_DIR / folder).is_dir() else []
    raise FileNotFoundError(
        f"{name}: no such file (looked for it as a path and as a shipped file in {folder}/; "
        f"shipped files there: {', '.join(available) or 'none'})"
    )
