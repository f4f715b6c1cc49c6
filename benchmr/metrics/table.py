"""The README's metric table, generated from :data:`benchmr.metrics.definitions.METRICS`.

    python -m benchmr.metrics.table            # print the table (Markdown)
    python -m benchmr.metrics.table --readme   # rewrite it in the repository's README.md, between the markers
    python -m benchmr.metrics.table --check    # exit 1 if README.md's table is not the generated one
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from benchmr.metrics import definitions

START_MARKER = "<!-- metrics-table:start"
END_MARKER = "<!-- metrics-table:end -->"
#: the line that opens the generated block (a comment: Markdown does not show it)
START_LINE = (
    f"{START_MARKER} generated from benchmr/metrics/definitions.py by: "
    "python -m benchmr.metrics.table --readme -->"
)
#: the README of the repository this package sits in
README = Path(__file__).resolve().parents[2] / "README.md"


def markdown_table() -> str:
    """The metric block as a Markdown table: one row per metric, in the table's order."""
    lines = [
        "| field | type | unit | kind | better | meaning |",
        "|---|---|---|---|---|---|",
    ]
    for m in definitions.METRICS:
        lines.append(
            f"| `{m.name}` | {m.schema_type.replace('|', '/')} | {m.unit or '–'} | {m.kind} | {m.better or '–'} "
            f"| {m.meaning} |"
        )
    lines += [
        "",
        "`kind`: outcome (did the run reach the goal, without collision), quality (of the path), effort (the time "
        "and work that produced it); `better`: which values are better (– where neither is). The report's figures "
        "and tables take their metrics, labels and units from the same definitions.",
    ]
    return "\n".join(lines) + "\n"


def replace_table(text: str) -> str:
    """``text`` (a README) with the block between the markers replaced by the generated table; a ``ValueError``
    when the markers are missing or out of order."""
    start = text.find(START_MARKER)
    end = text.find(END_MARKER)
    if start < 0 or end < start:
        raise ValueError(f"the README has no {START_MARKER} ... {END_MARKER} block")
    return text[:start] + START_LINE + "\n\n" + markdown_table() + "\n" + text[end:]


def readme_table(text: str) -> str:
    """What is between the markers of ``text`` now (without the marker lines and the blank lines around)."""
    start = text.find(START_MARKER)
    end = text.find(END_MARKER)
    if start < 0 or end < start:
        raise ValueError(f"the README has no {START_MARKER} ... {END_MARKER} block")
    return text[text.index("\n", start) + 1 : end].strip("\n") + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Print the table, or rewrite (``--readme``) or check (``--check``) the README's copy."""
    parser = argparse.ArgumentParser(prog="python -m benchmr.metrics.table", description="The README's metric table.")
    action = parser.add_mutually_exclusive_group()
    action.add_argument("--readme", action="store_true", help="rewrite the table in README.md")
    action.add_argument("--check", action="store_true", help="exit 1 if README.md's table differs")
    parser.add_argument("--file", type=Path, default=README, help=f"the README (default {README})")
    arguments = parser.parse_args(argv)
    if not (arguments.readme or arguments.check):
        print(markdown_table(), end="")
        return 0
    text = arguments.file.read_text(encoding="utf-8")
    updated = replace_table(text)
    if arguments.check:
        if updated != text:
            print(f"{arguments.file}: the metric table differs from benchmr/metrics/definitions.py; run "
                  "python -m benchmr.metrics.table --readme", file=sys.stderr)
            return 1
        return 0
    if updated != text:
        arguments.file.write_text(updated, encoding="utf-8")
        print(f"{arguments.file}: metric table updated")
    return 0


if __name__ == "__main__":
    sys.exit(main())
