"""The committed declared-parameter table matches the installed wheel; seeding rules of ``seed_ompl``."""

from __future__ import annotations

from typing import Any

import pytest
from limits import CHILD_HARD_LIMIT_S

from benchmr.backends.ompl.parameters import DECLARED_PARAMETERS
from benchmr.backends.ompl.planners import OMPL_PLANNERS, generate_parameter_table, parse_settings
from benchmr.backends.ompl.setup import seed_ompl
from benchmr.isolation import run_isolated


def in_child(target: Any) -> Any:
    outcome = run_isolated(target, hard_limit_s=CHILD_HARD_LIMIT_S)
    assert outcome.status == "ok", outcome.message
    return outcome.value


def test_committed_table_matches_the_wheel() -> None:
    table = in_child(generate_parameter_table)
    assert table == DECLARED_PARAMETERS, "regenerate it with: python -m benchmr.backends.ompl.planners"
    assert list(DECLARED_PARAMETERS) == list(OMPL_PLANNERS)


def test_every_settable_parameter_round_trips_through_its_setter() -> None:
    """Set each parameter alone (on a fresh planner) to a non-default value and read it back (printSettings)."""

    def target() -> dict[tuple[str, str], str]:
        from ompl import base as ob
        from ompl import geometric as og

        seed_ompl(1, "none")
        space_information = ob.SpaceInformation(ob.SE2StateSpace())
        read_back: dict[tuple[str, str], str] = {}
        for ompl_name, entries in DECLARED_PARAMETERS.items():
            for key, (kind, default, setter) in entries.items():
                if setter is not None:
                    planner = getattr(og, ompl_name)(space_information)
                    getattr(planner, setter)(changed(kind, default))
                    read_back[ompl_name, key] = parse_settings(planner.printSettings())[key]
        return read_back

    read_back = in_child(target)
    ignored = {
        ("BITstar", "delay_rewiring_to_first_solution"),  # no effect in OMPL 2.0 (it warns)
        ("BITstar", "use_strict_queue_ordering"),  # no effect in OMPL 2.0 (it warns)
        ("BITstar", "use_just_in_time_sampling"),  # refused with k-nearest, the default
    }
    for ompl_name, entries in DECLARED_PARAMETERS.items():
        for key, (kind, default, setter) in entries.items():
            if setter is None or (ompl_name, key) in ignored:
                continue
            expected = changed(kind, default)
            text = read_back[ompl_name, key]
            got = (text == "1") if kind == "bool" else type(expected)(float(text) if kind == "float" else int(text))
            assert got == pytest.approx(expected), (ompl_name, key, text)


def changed(kind: str, default: bool | int | float) -> bool | int | float:
    if kind == "bool":
        return not default
    if kind == "int":
        return int(default) + 3
    return 0.25 if default != 0.25 else 0.5


def test_seed_ompl_refuses_a_generator_that_already_started() -> None:
    def target() -> str:
        from ompl import util as ou

        ou.setLogLevel(ou.LOG_NONE)
        ou.RNG().uniform01()  # starts OMPL's generator
        try:
            seed_ompl(5, "none")
        except RuntimeError as error:
            return str(error)
        return "no error"

    assert "already started" in in_child(target)


def test_seed_ompl_seeds_with_an_offset_and_validates() -> None:
    assert in_child(lambda: seed_ompl(0, "none")) == 1
    with pytest.raises(ValueError, match="integer >= 0"):
        seed_ompl(-1)
    with pytest.raises(ValueError, match="unknown log_level 'loud'"):
        seed_ompl(1, "loud")
