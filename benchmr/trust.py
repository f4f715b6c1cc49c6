"""The trust boundary for config files: a shared experiment file or component YAML is data.

Experiment files (``sweeps/*.yaml``, shipped or the working directory's) and component YAMLs
(``conf/<group>/*.yaml``, shipped or the working directory's ``./conf``) travel between papers. Before Hydra merges
(let alone instantiates) anything, every such file is read here with bounds and checked:

- **Bounded reading** (:func:`read_config_file`): at most :data:`MAX_FILE_BYTES` bytes, :data:`MAX_DEPTH` levels of
  nesting and :data:`MAX_NODES` values after alias expansion (a "billion laughs" file ends at once), only YAML's
  plain value types (no ``!!binary``, ``!!python/...`` or other tags); anything OmegaConf cannot hold ends in one line.
- **Hydra keys** (:func:`check_shared`): of ``hydra.*`` only :data:`SHARED_HYDRA_KEYS` (the sweep's parameters
  and harmless sweeper switches); callbacks, logging, output and sweep folders, job environment, launcher and
  sweeper targets come only from the command line or the primary config (``config.yaml``). The sweep's
  parameters may not name ``hydra`` keys or groups either.
- **Defaults lists**: entries name config groups and options inside the config folders (no ``..``, no absolute
  option paths, no interpolation), never Hydra's own groups (``hydra/...``) nor a package at the root or in ``hydra``.
- **Claims** (:func:`check_claims`): an experiment file's ``claims:`` list is plain data, each claim a mapping of
  :data:`CLAIM_KEYS` only (the report tests them: :mod:`benchmr.report.claims`), without interpolations.
- **Resolvers**: only :data:`SHARED_RESOLVERS` (those that read the config itself); ``${oc.env:...}``, ``${now:...}``,
  ``${hydra:...}``, ``${oc.decode:...}`` and any other resolver that reads the machine are refused.

A refusal is a :class:`RefusedConfig`: one line naming the file, the key and what was expected; ``benchmr`` prints
it and exits with code 2. Composing the config is also bounded in time (:func:`composition_deadline`), and SIGTERM
or Ctrl-C end it at once (``benchmr.app.main`` turns SIGTERM into an interrupt before composing).
"""

from __future__ import annotations

import contextlib
import io
import os
import signal
import sys
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import yaml
from omegaconf import DictConfig, ListConfig, OmegaConf

#: bytes of one config file
MAX_FILE_BYTES = 1 << 20
#: levels of nesting of mappings and lists in one config file
MAX_DEPTH = 64
#: values (mappings, lists and scalars) of one config file after alias expansion
MAX_NODES = 10_000

#: s that composing benchmr's config may take (about a second in practice)
COMPOSITION_SECONDS = 30.0

#: the ``hydra.*`` keys (and everything below them) a shared config file may set
SHARED_HYDRA_KEYS = ("hydra.sweeper.params", "hydra.sweeper.report", "hydra.sweeper.split",
                     "hydra.sweeper.max_batch_size", "hydra.sweeper.resume")

#: keys that name a file to write or a folder to read: only the command line (or the user's config.yaml) sets them
COMMAND_LINE_KEYS = ("show.output",)  # control.data_dirs: refused with its own message (benchmr.app)

#: the resolvers a shared config file may use: they read only the config itself
SHARED_RESOLVERS = frozenset({"oc.select", "oc.dict.keys", "oc.dict.values"})

#: the keys a claim of an experiment file's ``claims:`` list may have (see :mod:`benchmr.report.claims`)
CLAIM_KEYS = ("id", "figure", "words", "metric", "a", "b", "within", "trend", "per", "expect", "note")

#: YAML tags a config file may spell out (the ones plain YAML values have anyway)
_PLAIN_TAGS = frozenset(f"tag:yaml.org,2002:{name}" for name in ("str", "int", "float", "bool", "null", "seq", "map"))


class RefusedConfig(BaseException):
    """A config file that benchmr refuses to compose (one line: the file, the key, what was expected).

    A :class:`BaseException`, so that it passes through Hydra's own error reporting (which would print a stack
    trace and exit 1); ``benchmr`` prints the line and exits 2.
    """


def shown(path: Path) -> str:
    """``path`` relative to the working directory when it is inside it (for messages)."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except (ValueError, OSError):
        return str(path)


# ---- bounded reading ----------------------------------------------------------------------------------------------


def read_config_file(path: Path, shared: bool) -> tuple[DictConfig | ListConfig, dict[str, str | None]]:
    """The config and Hydra header (``# @package ...``) of the YAML file ``path``, read within the bounds above and,
    when it is ``shared`` (an experiment file or a component YAML), checked by :func:`check_shared`."""
    text = _read_text(path)
    cfg = load_config_text(text, shown(path))
    from hydra.plugins.config_source import ConfigSource

    header = ConfigSource._get_header_dict(text[:512])
    if shared:
        check_shared(cfg, header.get("package"), shown(path))
    return cfg, header


def _read_text(path: Path) -> str:
    name = shown(path)
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise RefusedConfig(f"{name}: {size} bytes: a config file may have at most {MAX_FILE_BYTES} bytes")
        with path.open("rb") as stream:
            data = stream.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise RefusedConfig(f"{name}: cannot be read ({type(exc).__name__}: {exc.strerror or exc})") from None
    if len(data) > MAX_FILE_BYTES:
        raise RefusedConfig(f"{name}: a config file may have at most {MAX_FILE_BYTES} bytes")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise RefusedConfig(f"{name}: not UTF-8 text (byte {exc.start})") from None
    return text


def load_config_text(text: str, name: str) -> DictConfig | ListConfig:
    """The OmegaConf config of the YAML ``text`` (of the file ``name``), within the bounds above."""
    scan_yaml(text, name)
    try:
        return OmegaConf.load(io.StringIO(text))
    except (Exception, RecursionError) as exc:
        cause: BaseException | None = exc
        while cause is not None:  # an interrupt that OmegaConf's clean-up replaced by its own error
            if isinstance(cause, KeyboardInterrupt):
                raise cause from None
            cause = cause.__context__
        reason = (str(exc).strip().splitlines() or [""])[0][:200]
        raise RefusedConfig(f"{name}: not a config benchmr can read ({type(exc).__name__}: {reason})") from None


def scan_yaml(text: str, name: str) -> None:
    """Raise :class:`RefusedConfig` if the YAML ``text`` nests deeper than :data:`MAX_DEPTH`, holds more than
    :data:`MAX_NODES` values once its aliases are expanded, or spells out a tag other than the plain ones.

    Reads YAML's event stream (no value is built, no recursion), counting each alias as the size of its anchor.
    """
    sizes: dict[str, int] = {}  # anchor -> values below it, expanded
    stack: list[list[Any]] = []  # open collections: [anchor, values so far]
    total = 0
    try:
        for event in yaml.parse(text, Loader=yaml.SafeLoader):
            if isinstance(event, yaml.CollectionStartEvent | yaml.ScalarEvent):
                tag = event.tag
                if tag is not None and tag not in _PLAIN_TAGS:
                    spelled = tag.replace("tag:yaml.org,2002:", "!!")
                    raise RefusedConfig(f"{name}{_line(event)}: the YAML tag {spelled} is refused: a config file "
                                        "holds plain values (strings, numbers, true/false, null, lists, mappings)")
            size = 0
            if isinstance(event, yaml.CollectionStartEvent):
                stack.append([event.anchor, 1])
                if len(stack) > MAX_DEPTH:
                    raise RefusedConfig(f"{name}{_line(event)}: nested deeper than {MAX_DEPTH} levels")
                continue
            if isinstance(event, yaml.CollectionEndEvent):
                anchor, size = stack.pop()
                if anchor is not None:
                    sizes[anchor] = size
            elif isinstance(event, yaml.ScalarEvent):
                size = 1
                if event.anchor is not None:
                    sizes[event.anchor] = 1
            elif isinstance(event, yaml.AliasEvent):
                if event.anchor not in sizes:
                    raise RefusedConfig(f"{name}{_line(event)}: the alias *{event.anchor} refers to no complete "
                                        "anchor before it")
                size = sizes[event.anchor]
            else:
                continue
            if stack:
                stack[-1][1] += size
                count = stack[-1][1]
            else:
                total += size
                count = total
            if count > MAX_NODES or total > MAX_NODES:
                raise RefusedConfig(f"{name}{_line(event)}: more than {MAX_NODES} values once its aliases are "
                                    "expanded: a config file may hold at most that many")
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark is not None else ""
        problem = getattr(exc, "problem", None) or type(exc).__name__
        raise RefusedConfig(f"{name}{where}: not valid YAML ({problem})") from None


def _line(event: yaml.Event) -> str:
    mark = event.start_mark
    return f" (line {mark.line + 1})" if mark is not None else ""


# ---- what a shared file may say -----------------------------------------------------------------------------------


def check_shared(cfg: DictConfig | ListConfig, package: str | None, name: str) -> None:
    """Raise :class:`RefusedConfig` if the shared config ``cfg`` (file ``name``, header package ``package``) sets a
    ``hydra`` key outside :data:`SHARED_HYDRA_KEYS`, has a defaults entry that leaves the config folders or
    names Hydra's groups, or uses a resolver outside :data:`SHARED_RESOLVERS`."""
    if not isinstance(cfg, DictConfig):
        return
    plain = OmegaConf.to_container(cfg, resolve=False)
    assert isinstance(plain, dict)
    defaults = plain.pop("defaults", None)
    if defaults is not None:
        check_defaults(defaults, name)
    target = _absolute_package(package)
    if target is not None:
        placed: Any = plain
        for part in reversed(target.split(".") if target else []):
            placed = {part: placed}
        for key, value in placed.items():
            if str(key) == "hydra" or str(key).startswith("hydra."):
                _check_hydra(value, str(key), name)
        _check_command_line_keys(placed, name)
        if "claims" in placed:
            check_claims(placed["claims"], name)
    for where, text in _strings(plain, ()):
        _check_resolvers(text, where, name)


def _absolute_package(package: str | None) -> str | None:
    """Where the file's content lands when its header says ``package``: "" (the root), a dotted key, or None (in
    its config group, below the root: no ``hydra`` key can be reached)."""
    if package is None or package in ("_group_", "_here_"):
        return None
    if package == "_global_":
        return ""
    return package.removeprefix("_global_.")


def _check_hydra(value: Any, key: str, name: str) -> None:
    if any(key == allowed or key.startswith(allowed + ".") for allowed in SHARED_HYDRA_KEYS):
        if key.startswith("hydra.sweeper.params"):
            _check_params(value, key, name)
        return
    if isinstance(value, dict) and any(allowed.startswith(key + ".") for allowed in SHARED_HYDRA_KEYS):
        for inner, item in value.items():
            _check_hydra(item, f"{key}.{inner}", name)
        return
    raise RefusedConfig(f"{name}: {key}: refused in a shared config file (an experiment file or component YAML may "
                        f"set only {', '.join(SHARED_HYDRA_KEYS)}); give other hydra settings on the command line")


def _check_command_line_keys(placed: dict[str, Any], name: str) -> None:
    """Refuse a :data:`COMMAND_LINE_KEYS` key set (to anything but null or empty) by a shared file."""
    for dotted in COMMAND_LINE_KEYS:
        value: Any = placed
        for part in dotted.split("."):
            value = value.get(part) if isinstance(value, dict) else None
        if value not in (None, [], ""):
            raise RefusedConfig(f"{name}: {dotted}: refused in a shared config file (it names a file to write or a "
                                "folder to read); give it on the command line")


def _check_params(value: Any, key: str, name: str) -> None:
    """The sweep's parameters are overrides of each job: they may not reach ``hydra`` either."""
    if not isinstance(value, dict):
        return
    for parameter in map(str, value):
        bare = parameter.lstrip("+~")
        if bare in COMMAND_LINE_KEYS:
            raise RefusedConfig(f"{name}: {key}.{parameter}: refused: the sweep's parameters of a shared config file "
                                "may not name a file to write or a folder to read; give it on the command line")
        if bare == "hydra" or bare.startswith(("hydra.", "hydra/")) or "@" in bare:
            raise RefusedConfig(f"{name}: {key}.{parameter}: refused: the sweep's parameters of a shared config file "
                                "may not set hydra keys or groups, nor move a config to another package (@)")


def check_claims(claims: Any, name: str) -> None:
    """Raise :class:`RefusedConfig` unless ``claims`` (an experiment file's ``claims:``) is a list of mappings with
    only :data:`CLAIM_KEYS`, plain values and no interpolations; what the values mean is checked by
    :func:`benchmr.report.claims.parse_claims`, whose one-line refusal is raised here too."""
    if claims is None:
        return
    if not isinstance(claims, list):
        raise RefusedConfig(f"{name}: claims: expected a list of claims (mappings), got {type(claims).__name__}")
    for index, claim in enumerate(claims):
        if not isinstance(claim, dict):
            raise RefusedConfig(f"{name}: claims[{index}]: expected a mapping with keys among "
                                f"{', '.join(CLAIM_KEYS)}, got {type(claim).__name__}")
        for key in map(str, claim):
            if key not in CLAIM_KEYS:
                raise RefusedConfig(f"{name}: claims[{index}].{key}: no such claim key (expected one of "
                                    f"{', '.join(CLAIM_KEYS)})")
        for where, _ in _strings(claim, (f"claims[{index}]",)):
            raise RefusedConfig(f"{name}: {where}: a claim is plain data: no interpolation (${{...}})")
    from benchmr.report.claims import ClaimError, parse_claims

    try:
        parse_claims(claims)
    except ClaimError as exc:
        raise RefusedConfig(f"{name}: {exc}") from None


def check_defaults(defaults: Any, name: str) -> None:
    """Raise :class:`RefusedConfig` for a defaults entry of a shared file that could load a file from outside the
    config folders, select one of Hydra's own groups or place a config at the root or in ``hydra``."""
    if not isinstance(defaults, list):
        return  # Hydra reports a malformed defaults list itself
    for index, entry in enumerate(defaults):
        if isinstance(entry, str):
            spelled, options = entry, []
        elif isinstance(entry, dict) and len(entry) == 1:
            spelled, value = next(iter(entry.items()))
            options = value if isinstance(value, list) else [value]
        else:
            continue
        spelled = str(spelled)
        words = spelled.split()
        path = words[-1] if words else ""
        if path == "_self_":
            continue
        group, _, package = path.partition("@")
        problem = _path_problem(group)
        if problem is None and "hydra" in group.strip("/").split("/"):
            problem = "names one of Hydra's own config groups"
        if problem is None and package and {"_global_", "_here_", "hydra"} & set(package.split(".")):
            problem = f"places a config at the package {package!r}"
        for option in options:
            if problem is None and option is not None:
                problem = _path_problem(str(option), option=True)
        if problem is not None:
            raise RefusedConfig(f"{name}: defaults[{index}] ({spelled}): refused: {problem}; a shared config file's "
                                "defaults name benchmr's config groups and their options (e.g. override /robot: car)")


def _path_problem(path: str, option: bool = False) -> str | None:
    if "${" in path:
        return "an interpolation in a defaults entry"
    parts = path.split("/")
    if option and path.startswith("/"):
        return "an absolute path"
    if any(part in ("..", ".") for part in parts) or "\\" in path:
        return "a path that leaves the config folders"
    return None


def _strings(value: Any, where: tuple[str, ...]) -> Iterator[tuple[str, str]]:
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _strings(item, (*where, str(key)))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from _strings(item, (*where, str(index)))
    elif isinstance(value, str) and "${" in value:
        yield ".".join(where), value


def _check_resolvers(text: str, where: str, name: str) -> None:
    from omegaconf.grammar.gen.OmegaConfGrammarParser import OmegaConfGrammarParser
    from omegaconf.grammar_parser import parse

    try:
        tree = parse(text)
    except Exception:
        return  # OmegaConf refuses such a string when it loads the file (it parses every interpolation then)
    nodes: list[Any] = [tree]
    while nodes:
        node = nodes.pop()
        if isinstance(node, OmegaConfGrammarParser.InterpolationResolverContext):
            resolver = node.resolverName()
            spelled = resolver.getText()
            computed = any(isinstance(child, OmegaConfGrammarParser.InterpolationContext)
                           for child in resolver.getChildren())
            if computed or spelled not in SHARED_RESOLVERS:
                _refuse_resolver(spelled, where, name)
        nodes.extend(getattr(node, "children", None) or [])


def _refuse_resolver(spelled: str, where: str, name: str) -> None:
    raise RefusedConfig(f"{name}: {where}: the resolver ${{{spelled}:...}} is refused in a shared config file "
                        f"(allowed: {', '.join(sorted(SHARED_RESOLVERS))} and plain ${{key}} interpolations); give "
                        "machine-dependent values on the command line")


# ---- composition time -----------------------------------------------------------------------------------------------

#: the module and function of Hydra that compose the app's config before a run or a sweep (the frame
#: :func:`_deadline` looks for; a sweep's later per-job compositions do not pass through it)
_COMPOSING = ("hydra._internal.hydra", "compose_config")


def _composing(frame: Any) -> bool:
    """Whether ``frame`` (or a caller of it) is Hydra composing the app's config."""
    while frame is not None:
        if (frame.f_globals.get("__name__"), frame.f_code.co_name) == _COMPOSING:
            return True
        frame = frame.f_back
    return False


def end_composition(frame: Any, reason: str, code: int) -> None:
    """For a signal handler: if Hydra is composing the config (``frame`` is where the signal landed), print
    ``benchmr: reason`` and end the process with exit ``code`` at once. Nothing is written yet then (no output
    folder, no record), and an exception raised instead could be swallowed or replaced by the code it interrupts
    (OmegaConf's clean-up replaces it with a ConfigKeyError)."""
    if _composing(frame):
        sys.stdout.flush()
        sys.stderr.write(f"benchmr: {reason}\n")
        sys.stderr.flush()
        os._exit(code)


def _deadline(signum: int, frame: Any) -> None:
    end_composition(frame, f"composing the config took more than {COMPOSITION_SECONDS:g} s (the limit): a config "
                           "file or its defaults make it too large", 2)


@contextlib.contextmanager
def composition_deadline(seconds: float = COMPOSITION_SECONDS) -> Iterator[None]:
    """End a composition of benchmr's config that is still running after ``seconds`` (one line, exit code 2).

    One timer (SIGALRM) for the first ``seconds`` of the block: when it fires while Hydra is still composing, the
    composition ends; once composed (a run or a sweep under way), it does nothing. Only in the main thread.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGALRM, _deadline)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
