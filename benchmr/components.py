"""Building components from their config nodes, with errors that name the file, the key and what was expected.

Each component YAML (``conf/<group>/<name>.yaml``) names what it builds with ``_target_``; the keys beside it are
exactly the keyword arguments of that class or function. A component that takes a ``name`` gets the option's
name (the file name) unless its YAML sets one. A misspelt key fails here, before anything runs, with
the list of valid keys.
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Mapping
from pathlib import Path
from typing import Any, cast

from hydra.utils import instantiate
from omegaconf import DictConfig, OmegaConf

CONF_DIR = Path(__file__).resolve().parents[1] / "conf"

#: the component groups of a run, in the order of the data flow
GROUPS = ("env", "robot", "planner", "steer", "smoother", "objective")


class ConfigError(ValueError):
    """A configuration that cannot be built: names the config file, the key and what was expected."""


def _source(group: str, choice: str | None) -> str:
    if choice is None:
        return f"the '{group}' config"
    path = CONF_DIR / group / f"{choice}.yaml"
    return f"{path if path.is_file() else f'{group}={choice}'} ({group})"


def _target(node: Mapping[str, Any], where: str) -> Any:
    target = node.get("_target_")
    if not isinstance(target, str) or "." not in target:
        raise ConfigError(f"{where}: needs a '_target_' naming a class or function, e.g. benchmr.robots.point_robot")
    module_name, _, attribute = target.rpartition(".")
    try:
        return getattr(importlib.import_module(module_name), attribute)
    except (ImportError, AttributeError) as exc:
        raise ConfigError(f"{where}: _target_ {target!r} cannot be imported ({exc})") from exc


def check_keys(node: DictConfig, group: str, choice: str | None = None) -> None:
    """Raise :class:`ConfigError` if ``node`` has a key its ``_target_`` does not accept, or lacks a required one."""
    where = _source(group, choice)
    plain = cast(dict[str, Any], OmegaConf.to_container(node, resolve=False))
    target = _target(plain, where)
    signature = inspect.signature(target)
    parameters = signature.parameters
    if any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters.values()):
        return
    given = {k for k in plain if not (k.startswith("_") and k.endswith("_"))}
    if choice is not None and "name" in parameters:
        given.add("name")  # supplied by build() from the option's file name
    accepted = {name for name, p in parameters.items() if p.kind is not inspect.Parameter.VAR_POSITIONAL}
    unknown = sorted(given - accepted)
    if unknown:
        raise ConfigError(f"{where}: unknown key{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))}; "
                          f"valid keys are: {', '.join(sorted(accepted))}")
    required = [n for n, p in parameters.items() if p.default is inspect.Parameter.empty
                and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)]
    absent = [n for n in required if n not in given]
    if absent:
        raise ConfigError(f"{where}: missing required key{'s' if len(absent) > 1 else ''}: {', '.join(absent)}")


def _has_nested_target(value: Any) -> bool:
    if isinstance(value, dict):
        return any(k == "_target_" or _has_nested_target(v) for k, v in value.items())
    if isinstance(value, list):
        return any(_has_nested_target(v) for v in value)
    return False


def build(node: DictConfig, group: str, choice: str | None = None) -> Any:
    """Check the keys of ``node`` and instantiate it; any failure becomes a :class:`ConfigError` naming the file.

    A flat node (no nested ``_target_``) is called directly with its resolved keys, which is what Hydra's
    ``instantiate`` would do, at a fraction of its cost (runs build their components once per seed).
    """
    check_keys(node, group, choice)
    try:
        plain = cast(dict[str, Any], OmegaConf.to_container(node, resolve=True))
        arguments = {k: v for k, v in plain.items() if k != "_target_"}
        target = _target(plain, _source(group, choice))
        if choice is not None and "name" not in arguments and "name" in inspect.signature(target).parameters:
            arguments["name"] = choice  # the public name is the YAML file's name: no second list of names
        if any(k.startswith("_") and k.endswith("_") for k in arguments) or _has_nested_target(arguments):
            return instantiate(node, _convert_="all", **({"name": arguments["name"]} if "name" in arguments else {}))
        return target(**arguments)
    except ConfigError:
        raise
    except Exception as exc:
        cause: BaseException = exc
        while cause.__cause__ is not None and type(cause).__name__ == "InstantiationException":
            cause = cause.__cause__
        raise ConfigError(f"{_source(group, choice)}: {type(cause).__name__}: {cause}") from exc
