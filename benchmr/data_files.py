"""Locating the data files that benchmr ships (maps, scenarios, images, SVG worlds, footprints)."""

from __future__ import annotations

from pathlib import Path

DATA_DIR = Path(__file__).resolve().parent / "data"


def resolve_data_file(name: str | Path, folder: str) -> Path:
    """Return ``name`` as a path: an existing file path as given, else the shipped file ``data/<folder>/<name>``.

    Raises ``FileNotFoundError`` naming both places looked at.
    """
    given = Path(name).expanduser()
    if given.is_file():
        return given.resolve()
    shipped = DATA_DIR / folder / str(name)
    if shipped.is_file():
        return shipped
    available = sorted(p.name for p in (DATA_DIR / folder).glob("*")) if (DATA_DIR / folder).is_dir() else []
    raise FileNotFoundError(
        f"{name}: no such file (looked for it as a path and as a shipped file in {folder}/; "
        f"shipped files there: {', '.join(available) or 'none'})"
    )
