"""Fixtures of the report tests: a fresh synthetic sweep (see report_records.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from report.report_records import write_sweep


@pytest.fixture
def sweep(tmp_path: Path) -> Path:
    """A fresh synthetic sweep folder."""
    return write_sweep(tmp_path / "sweep")
