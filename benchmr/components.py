"""Building components from their config nodes, with errors that name the file, the key and what was expected.

Each component YAML (``conf/<group>/<name>.yaml``) names what it builds with ``_target_``; the keys beside it are
exactly the keyword arguments of that class or function. A component that takes a ``name`` gets the option's
name (the file name) unless its YAML sets one. A misspelt key fails here, before anything runs, with
the list of valid keys.

A config file is data, also when it comes from someone else (an experiment file shared between papers): a
``_target_`` is built only when it is what its group claims, checked before anything is called (importing the
target's module is the only code that runs):

- the component itself must be a class that subclasses its group's interface (:data:`INTERFACES`), or a
  function whose return annotation names such a class (``def polygon_robot(...) -> Robot``);
- a nested ``_target_`` (at any depth of the node, in mappings and lists) must be a class, or a function
  annotated to return a class, defined in a module of ``benchmr`` or of the top-level package that defines the
  component (a plug-in's own package). Any class is not enough: ``subprocess.Popen`` is a class that runs a
  command, ``io.FileIO`` one that truncates a file. Trusting the code that the component itself comes from adds
  no code to trust.

Everything else (``os.system``, ``subprocess.run``, ``builtins.eval``, a lambda, a partial) is refused with one
:class:`ConfigError` line naming where the target came from, the key and what was expected.

This module also decides where benchmr's own configs are (:func:`shipped_folder`) and where a user's are
(:func:`user_folder`).
"""

from __future__ import annotations

import contextlib
import functools
import importlib
import inspect
import json
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, cast

from omegaconf import DictConfig, OmegaConf

from benchmr.data_files import DataPathError

PACKAGE_DIR = Path(__file__).resolve().parent

#: the folders of configs that benchmr ships: component groups (``conf``) and experiment files (``sweeps``)
SHIPPED_FOLDERS = ("conf", "sweeps")


def shipped_folder(name: str) -> Path:
    """Where benchmr's own ``conf`` or ``sweeps`` folder is: the one definition every other place uses.

    Installed from a wheel, it is the copy the build put into the package (``benchmr/_conf``,
    ``benchmr/_sweeps``; see ``setup.py``). In a source checkout or an editable install there is no such copy,
    and it is the repository's top-level folder, so that edits show at once.
    """
    if name not in SHIPPED_FOLDERS:
        raise ValueError(f"benchmr ships {' and '.join(SHIPPED_FOLDERS)}, not {name!r}")
    packaged = PACKAGE_DIR / f"_{name}"
    return packaged if packaged.is_dir() else PACKAGE_DIR.parent / name


def user_folder(name: str) -> Path | None:
    """The working directory's own ``conf`` or ``sweeps`` folder, found beside the shipped one (None: there is
    none, or it is the shipped one, when benchmr runs from its repository)."""
    folder = Path.cwd() / name
    if not folder.is_dir():
        return None
    folder = folder.resolve()
    return None if folder == shipped_folder(name).resolve() else folder


CONF_DIR = shipped_folder("conf")
SWEEPS_DIR = shipped_folder("sweeps")

#: the component groups of a run, in the order of the data flow
GROUPS = ("env", "robot", "planner", "steer", "smoother", "objective")

#: each group's interface (imported when first needed: the interfaces import most of benchmr) and its noun
INTERFACES: dict[str, tuple[str, str]] = {
    "env": ("benchmr.environments.base.Environment", "an environment"),
    "robot": ("benchmr.robots.Robot", "a robot"),
    "planner": ("benchmr.planners.base.Planner", "a planner"),
    "steer": ("benchmr.steering.base.SteerFunction", "a steer function"),
    "smoother": ("benchmr.smoothers.base.Smoother", "a smoother"),
    "objective": ("benchmr.objectives.base.Objective", "an objective"),
}

#: Hydra's reserved keys that benchmr honours in a component node (``_convert_`` is accepted and moot: components
#: always get plain dicts and lists)
SPECIAL_KEYS = frozenset({"_target_", "_args_", "_partial_", "_recursive_", "_convert_"})


class ConfigError(ValueError):
    """A configuration that cannot be built: names the config file, the key and what was expected."""


@functools.cache
def interface(group: str) -> type:
    """The class every component of ``group`` must be (or a factory of)."""
    path = INTERFACES[group][0]
    module_name, _, attribute = path.rpartition(".")
    return cast(type, getattr(importlib.import_module(module_name), attribute))


# ---- where a value came from, for messages ----------------------------------------------------------------------


def _shown(path: Path) -> str:
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def config_file(group: str, choice: str) -> Path | None:
    """The YAML file that ``group=choice`` names: the user's ``./conf/<group>/<choice>.yaml`` if there is one
    (it wins over a shipped file of the same name), else the shipped one; None if neither exists."""
    for root in (user_folder("conf"), CONF_DIR):
        if root is not None and (root / group / f"{choice}.yaml").is_file():
            return root / group / f"{choice}.yaml"
    return None


def experiment_file(name: str) -> Path | None:
    """The experiment file that ``+sweep=name`` names (the user's ``./sweeps/`` first, as Hydra looks it up)."""
    for root in (user_folder("sweeps"), SWEEPS_DIR):
        if root is not None and (root / f"{name}.yaml").is_file():
            return root / f"{name}.yaml"
    return None


def _source(group: str, choice: str | None) -> str:
    if choice is None:
        return f"the '{group}' config"
    path = config_file(group, choice)
    return f"{_shown(path) if path is not None else f'{group}={choice}'} ({group})"


def _hydra_overrides() -> tuple[list[str], str | None]:
    """The task overrides and the chosen experiment file of the running Hydra job (empty outside one)."""
    try:
        from hydra.core.hydra_config import HydraConfig

        if not HydraConfig.initialized():
            return [], None
        hydra_cfg = HydraConfig.get()
        sweep = hydra_cfg.runtime.choices.get("sweep")
        return [str(o) for o in hydra_cfg.overrides.task], None if sweep is None else str(sweep)
    except Exception:  # only used to word a message
        return [], None


def _origin(group: str, choice: str | None, keys: tuple[str | int, ...], value: Any) -> str:
    """Where the value ``value`` at ``keys`` of the group's node came from: an override on the command line, the
    option's YAML file, the experiment file, or else ``group=choice``."""
    dotted = ".".join([group, *map(str, keys)])
    overrides, sweep = _hydra_overrides()
    for override in overrides:
        if override.lstrip("+~").partition("=")[0] == dotted:
            return f"the command line ('{override}')"
    path = config_file(group, choice) if choice is not None else None
    if path is not None:
        try:
            node: Any = OmegaConf.to_container(OmegaConf.load(path), resolve=False)
            for step in keys:
                node = node[step]
            if node == value:
                return _shown(path)
        except Exception:
            pass
    if sweep is not None:
        experiment = experiment_file(sweep)
        return _shown(experiment) if experiment is not None else f"+sweep={sweep}"
    return f"{group}={choice}" if choice is not None else f"the '{group}' config"


# ---- checking targets ---------------------------------------------------------------------------------------------


def _locate(target: str) -> Any:
    """Import ``target`` the way Hydra resolves a ``_target_`` (module, then attributes); never calls it."""
    from hydra._internal.utils import _locate as hydra_locate

    return hydra_locate(target)


def _declared_class(obj: Any) -> type | None:
    """The class that a Python function's return annotation names (None: not a function, or no such class).

    String annotations (``from __future__ import annotations``) are looked up as dotted names in the function's
    module, never evaluated.
    """
    function = obj.__func__ if inspect.ismethod(obj) else obj
    if not inspect.isfunction(function):
        return None
    annotation = function.__annotations__.get("return")
    if isinstance(annotation, str):
        parts = annotation.strip().split(".")
        if not all(part.isidentifier() for part in parts):
            return None
        namespace = inspect.unwrap(function).__globals__
        if parts[0] not in namespace:
            return None
        annotation = namespace[parts[0]]
        for part in parts[1:]:
            annotation = inspect.getattr_static(annotation, part, None)
    return annotation if inspect.isclass(annotation) else None


def _qualified(obj: Any) -> str:
    return f"{getattr(obj, '__module__', '?')}.{getattr(obj, '__qualname__', type(obj).__name__)}"


def _top_package(obj: Any) -> str | None:
    module = getattr(obj, "__module__", None)
    return module.partition(".")[0] if isinstance(module, str) and module else None


class _Checked:
    """A target that passed its check: the object to call."""

    __slots__ = ("obj",)

    def __init__(self, obj: Any) -> None:
        self.obj = obj


def _where(group: str, choice: str | None, keys: tuple[str | int, ...], target: Any) -> str:
    """``origin (group.key.path)``, for a message about the ``_target_`` at ``keys`` (found only on failure)."""
    origin = _origin(group, choice, (*keys, "_target_"), target)
    return f"{origin} ({'.'.join([group, *map(str, keys)])})"


def _check_tree(value: Any, group: str, choice: str | None, keys: tuple[str | int, ...],
                packages: frozenset[str]) -> Any:
    """``value`` with every nested ``_target_`` (below the component's own) replaced by its checked object."""
    if isinstance(value, list):
        return [_check_tree(v, group, choice, (*keys, i), packages) for i, v in enumerate(value)]
    if not isinstance(value, dict):
        return value
    checked = {k: _check_tree(v, group, choice, (*keys, k), packages) for k, v in value.items() if k != "_target_"}
    if "_target_" not in value:
        return checked
    target = value["_target_"]
    expected = (f"expected a class (or a function annotated to return one) defined in "
                f"{' or '.join(sorted(packages))}")
    obj = _import_target(target, lambda: _where(group, choice, keys, target), expected)
    declared = obj if inspect.isclass(obj) else _declared_class(obj)
    if declared is None or _top_package(obj) not in packages:
        raise ConfigError(f"{_where(group, choice, keys, target)}: nested _target_ {target!r} is refused: "
                          f"{expected}, got {_describe(obj)}")
    checked["_target_"] = _Checked(obj)
    return checked


def _import_target(target: Any, where: Callable[[], str], expected: str) -> Any:
    if not isinstance(target, str) or "." not in target:
        raise ConfigError(f"{where()}: needs a '_target_' naming a class or function ({expected}), got {target!r}")
    try:
        return _locate(target)
    except Exception as exc:
        cause = exc.__cause__ if isinstance(exc.__cause__, Exception) else exc  # Hydra wraps the import's error
        reason = (str(cause).strip().splitlines() or [""])[0]
        raise ConfigError(f"{where()}: _target_ {target!r} cannot be imported ({type(cause).__name__}: {reason})"
                          ) from exc


def _describe(obj: Any) -> str:
    if inspect.isclass(obj):
        return f"the class {_qualified(obj)}"
    if inspect.isfunction(obj) or inspect.ismethod(obj):
        annotated = "" if _declared_class(obj) is not None else " (no return annotation naming a class)"
        return f"the function {_qualified(obj)}{annotated}"
    if inspect.isbuiltin(obj):
        return f"the built-in function {_qualified(obj)}"
    return f"the {type(obj).__name__} {_qualified(obj) if hasattr(obj, '__qualname__') else repr(obj)[:80]}"


def _resolved(node: DictConfig | Mapping[str, Any], group: str, choice: str | None) -> dict[str, Any]:
    """The node as plain data, resolved (a plain mapping, e.g. from the run's resolved config, is taken as is)."""
    if not isinstance(node, DictConfig):
        return dict(node)
    try:
        return cast(dict[str, Any], OmegaConf.to_container(node, resolve=True))
    except Exception as exc:
        raise ConfigError(f"{_source(group, choice)}: {type(exc).__name__}: {str(exc).splitlines()[0]}") from exc


def _checked_component(plain: dict[str, Any], group: str, choice: str | None) -> tuple[dict[str, Any], Any]:
    """The resolved node with every target checked (see the module's docstring), and the component's target."""
    if group not in INTERFACES:
        raise ConfigError(f"{_source(group, choice)}: unknown component group {group!r} (one of {', '.join(GROUPS)})")
    required = interface(group)
    noun = INTERFACES[group][1]
    target = plain.get("_target_")
    expected = f"expected a subclass of {INTERFACES[group][0]} (or a factory returning one)"
    obj = _import_target(target, lambda: _where(group, choice, (), target), expected)
    declared = obj if inspect.isclass(obj) else _declared_class(obj)
    if declared is None or not issubclass(declared, required):
        raise ConfigError(f"{_where(group, choice, (), target)}: _target_ {target!r} is not {noun}: {expected}")
    own = _top_package(obj)
    packages = frozenset({"benchmr"} if own is None else {"benchmr", own})
    checked = _check_tree({k: v for k, v in plain.items() if k != "_target_"}, group, choice, (), packages)
    return checked, obj


@functools.lru_cache(maxsize=1024)
def _parameters(target: Callable[..., Any]) -> Mapping[str, inspect.Parameter] | None:
    """The keyword parameters ``target`` accepts (None: it has no inspectable signature); cached, signatures cost
    ~1 ms each. A class whose ``__init__`` passes ``**options`` on to its base's accepts the base's parameters
    too (followed up the class hierarchy); only a ``**kwargs`` that no base ``__init__`` names stays open."""
    try:
        parameters = dict(inspect.signature(target).parameters)
    except (TypeError, ValueError):
        return None
    if not inspect.isclass(target) or not _open(parameters):
        return parameters
    for base in target.__mro__[1:]:
        if "__init__" not in vars(base) or base is object:
            continue
        try:
            inherited = inspect.signature(vars(base)["__init__"]).parameters
        except (TypeError, ValueError):
            return parameters
        parameters = {**{k: v for k, v in inherited.items() if k != "self"},
                      **{k: v for k, v in parameters.items() if v.kind is not inspect.Parameter.VAR_KEYWORD}}
        if _open(inherited):
            parameters.update({k: v for k, v in inherited.items() if v.kind is inspect.Parameter.VAR_KEYWORD})
            continue
        return parameters
    return parameters


def _open(parameters: Mapping[str, inspect.Parameter]) -> bool:
    """Whether a signature takes any keyword (``**kwargs``)."""
    return any(p.kind is inspect.Parameter.VAR_KEYWORD for p in parameters.values())


def _check_signature(plain: Mapping[str, Any], target: Callable[..., Any], where: Callable[[], str],
                     named: bool) -> None:
    parameters = _parameters(target)
    if parameters is None or _open(parameters):
        return
    given = {k for k in plain if not (k.startswith("_") and k.endswith("_"))}
    if named and "name" in parameters:
        given.add("name")  # supplied by build() from the option's file name
    accepted = {name for name, p in parameters.items() if p.kind is not inspect.Parameter.VAR_POSITIONAL}
    unknown = sorted(given - accepted)
    if unknown:
        raise ConfigError(f"{where()}: unknown key{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))}; "
                          f"valid keys are: {', '.join(sorted(accepted))}")
    positional = len(plain.get("_args_") or [])
    required = [n for n, p in parameters.items() if p.default is inspect.Parameter.empty
                and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)][positional:]
    absent = [n for n in required if n not in given]
    if absent:
        raise ConfigError(f"{where()}: missing required key{'s' if len(absent) > 1 else ''}: {', '.join(absent)}")


def check_keys(node: DictConfig | Mapping[str, Any], group: str, choice: str | None = None) -> None:
    """Raise :class:`ConfigError` if a ``_target_`` of ``node`` is not what its group claims (see the module's
    docstring), or if ``node`` has a key its ``_target_`` does not accept, or lacks a required one."""
    _checked(_resolved(node, group, choice), group, choice)


#: checked components by (group, option, resolved node): filled by :func:`prepare` before a run's fork, so
#: that the child only constructs
_prepared: dict[str, tuple[dict[str, Any], Any]] = {}


def _prepared_key(plain: Mapping[str, Any], group: str, choice: str | None) -> str | None:
    try:
        return json.dumps([group, choice, plain], sort_keys=True)
    except (TypeError, ValueError):
        return None


def _checked(plain: dict[str, Any], group: str, choice: str | None) -> tuple[dict[str, Any], Any]:
    """:func:`_checked_component` and the key check of ``plain``, taken from :func:`prepare`'s cache if there."""
    key = _prepared_key(plain, group, choice)
    if key is not None and key in _prepared:
        return _prepared[key]
    checked, target = _checked_component(plain, group, choice)
    _check_signature(checked, target, lambda: _source(group, choice), choice is not None)
    return checked, target


def prepare(node: DictConfig | Mapping[str, Any], group: str, choice: str | None = None) -> None:
    """Check ``node``'s targets and keys now and remember the result, so that :func:`build` of the same node
    (in a process forked after this call) only constructs. Never raises: :func:`build` reports a problem."""
    with contextlib.suppress(Exception):  # the build in the run's child reports it, naming the file and the key
        plain = _resolved(node, group, choice)
        key = _prepared_key(plain, group, choice)
        if key is not None and key not in _prepared:
            _prepared[key] = _checked(plain, group, choice)


# ---- building ---------------------------------------------------------------------------------------------------


def _construct(value: Any) -> Any:
    """Call the checked targets of a tree, innermost first (Hydra's instantiate semantics for the keys benchmr
    honours: ``_args_``, ``_partial_``, ``_recursive_``)."""
    if isinstance(value, list):
        return [_construct(v) for v in value]
    if not isinstance(value, dict):
        return value
    if not isinstance(value.get("_target_"), _Checked):
        return {k: _construct(v) for k, v in value.items()}
    recursive = value.get("_recursive_", True) is not False
    arguments = {k: (_construct(v) if recursive else _plain(v)) for k, v in value.items() if k not in SPECIAL_KEYS}
    positional = [_construct(v) if recursive else _plain(v) for v in value.get("_args_") or []]
    target = value["_target_"].obj
    if value.get("_partial_", False) is True:
        return functools.partial(target, *positional, **arguments)
    return target(*positional, **arguments)


def _plain(value: Any) -> Any:
    """A checked tree back as plain data (for ``_recursive_: false``)."""
    if isinstance(value, list):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: (v.obj.__module__ + "." + v.obj.__qualname__ if isinstance(v, _Checked) else _plain(v))
                for k, v in value.items()}
    return value


def build(node: DictConfig | Mapping[str, Any], group: str, choice: str | None = None) -> Any:
    """Check the targets and keys of ``node`` and build it; any failure becomes a :class:`ConfigError` naming the
    file.

    The node is resolved once (a plain mapping is taken as resolved); its checked targets are called directly
    with the resolved keys (nested targets first), which is what Hydra's ``instantiate`` would do, at a fraction
    of its cost (runs build their components once per seed). The built object must be an instance of the group's
    interface.
    """
    checked, target = _checked(_resolved(node, group, choice), group, choice)
    try:
        arguments = dict(checked)
        parameters = _parameters(target)
        if choice is not None and "name" not in arguments and parameters is not None and "name" in parameters:
            arguments["name"] = choice  # the public name is the YAML file's name: no second list of names
        component = _construct({"_target_": _Checked(target), **arguments})
    except ConfigError:
        raise
    except DataPathError as exc:  # one line naming the file (and key) that set the path, nothing of the file's
        key = f"{group}.{exc.key}" if exc.key else group
        where = _origin(group, choice, (exc.key,), exc.value) if exc.key else _source(group, choice)
        raise ConfigError(f"{where}: {key}: {exc}") from None
    except Exception as exc:
        raise ConfigError(f"{_source(group, choice)}: {type(exc).__name__}: {exc}") from exc
    if not isinstance(component, interface(group)):
        raise ConfigError(f"{_source(group, choice)}: _target_ built {type(component).__name__}, not "
                          f"{INTERFACES[group][1]}: expected an instance of {INTERFACES[group][0]}")
    return component
