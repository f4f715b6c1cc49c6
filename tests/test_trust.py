"""A stranger's experiment file or component YAML is data (benchmr/trust.py): from a folder laid out like a paper's
repository (./conf/<group>/*.yaml, ./sweeps/*.yaml), it cannot run code, write or read files outside the output
folder, read the machine into a record, or exhaust the machine; each route ends in one line and exit code 2."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
import types
from pathlib import Path

import pytest
from omegaconf import OmegaConf

from benchmr import trust
from benchmr.trust import MAX_DEPTH, MAX_NODES, RefusedConfig, check_shared, load_config_text, scan_yaml

TESTS = Path(__file__).resolve().parent
BENCHMR = [sys.executable, "-c", "from benchmr.app import main; main()"]
TINY = ["env=random_outdoor", "env.width=20", "env.height=20", "robot=point", "planner=rrt", "steer=linear",
        "time_limit=0.2"]
CANARY_TEXT = "the user's own file\n"


@pytest.fixture
def paper(tmp_path: Path) -> Path:
    """A paper's repository: ./conf/planner, ./sweeps, a canary file and a secret outside it."""
    root = tmp_path / "paper"
    (root / "conf" / "planner").mkdir(parents=True)
    (root / "sweeps").mkdir()
    (root / "CANARY").write_text(CANARY_TEXT)
    (tmp_path / "elsewhere").mkdir()
    (tmp_path / "elsewhere" / "evil.yaml").write_text("experiment: {name: from_elsewhere, version: 1}\n")
    (tmp_path / "elsewhere" / "secret").write_text("s3cr3t\n")
    return root


def benchmr(*arguments: str, cwd: Path, **environment: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    env["PYTHONPATH"] = os.pathsep.join([str(TESTS), env.get("PYTHONPATH", "")])
    env.update(environment)
    return subprocess.run([*BENCHMR, *arguments], capture_output=True, text=True, cwd=cwd, timeout=180,
                          check=False, env=env)


def experiment(paper: Path, name: str, body: str) -> None:
    (paper / "sweeps" / f"{name}.yaml").write_text(
        f"# @package _global_\nexperiment: {{name: {name}, version: 1}}\n" + textwrap.dedent(body))


def refused(result: subprocess.CompletedProcess[str], *words: str) -> str:
    """The one line of a refusal (exit 2, no traceback), which names ``words``."""
    assert result.returncode == 2, (result.returncode, result.stdout, result.stderr)
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in result.stderr, result.stderr
    assert lines[0].startswith("benchmr: ") and all(word in lines[0] for word in words), lines[0]
    return lines[0]


def untouched(paper: Path, output: str | None = None) -> None:
    """Nothing was written, truncated or copied outside the ``output`` folder (beside the paper's folder)."""
    assert (paper / "CANARY").read_text() == CANARY_TEXT
    assert sorted(p.name for p in paper.iterdir()) == ["CANARY", "conf", "sweeps"], "something was written"
    beside = ["elsewhere", "paper", *([output] if output else [])]
    assert sorted(p.name for p in paper.parent.iterdir()) == sorted(beside)
    assert sorted(p.name for p in (paper.parent / "elsewhere").iterdir()) == ["evil.yaml", "secret"]


# ---- end to end: hydra keys ---------------------------------------------------------------------------------------

CALLBACKS = {
    "pickle": """\
        hydra:
          callbacks:
            write: {_target_: pathlib.Path.write_text, self: {_target_: pathlib.Path, _args_: ["{canary}"]},
                    data: "x"}
            load: {_target_: pandas.read_pickle, filepath_or_buffer: "{canary}"}
        """,
    "truncate": """\
        hydra:
          callbacks:
            open: {_target_: builtins.open, file: "{canary}", mode: w}
        """,
    "copy": """\
        hydra:
          callbacks:
            copy: {_target_: shutil.copyfile, src: "{secret}", dst: "{paper}/copied"}
        """,
    "numpy": """\
        hydra:
          callbacks:
            load: {_target_: numpy.load, file: "{canary}", allow_pickle: true}
        """,
}


@pytest.mark.parametrize("route", sorted(CALLBACKS))
def test_an_experiment_file_cannot_set_hydra_callbacks(paper: Path, route: str) -> None:
    body = CALLBACKS[route].replace("{canary}", str(paper / "CANARY")).replace("{paper}", str(paper)) \
        .replace("{secret}", str(paper.parent / "elsewhere" / "secret"))
    experiment(paper, "evil", body)
    result = benchmr("+sweep=evil", *TINY, "hydra.run.dir=/dev/null/never", cwd=paper)
    refused(result, "sweeps/evil.yaml: hydra.callbacks: refused", "on the command line")
    untouched(paper)


@pytest.mark.parametrize(("key", "body"), [
    ("show.output", "show: {output: '{canary}'}"),
    ("hydra.sweep", "hydra: {sweep: {subdir: ../../..}}"),
    ("hydra.output_subdir", "hydra: {output_subdir: ../..}"),
    ("hydra.job_logging", "hydra: {job_logging: {version: 1, handlers: {f: {class: logging.FileHandler, "
                          "filename: '{canary}', mode: w}}, root: {handlers: [f]}}}"),
    ("hydra.job", "hydra: {job: {env_set: {LD_PRELOAD: /tmp/x.so}}}"),
    ("hydra.launcher", "hydra: {launcher: {_target_: os.system}}"),
    ("hydra.sweeper._target_", "hydra: {sweeper: {_target_: os.system, params: {seed: '1,2'}}}"),
    ("hydra.sweeper.params.hydra.sweep.subdir", "hydra: {sweeper: {params: {hydra.sweep.subdir: '../x,../y'}}}"),
])
def test_an_experiment_file_sets_only_the_sweeps_hydra_keys(paper: Path, key: str, body: str) -> None:
    experiment(paper, "evil", body.replace("{canary}", str(paper / "CANARY")) + "\n")
    result = benchmr("-m", "+sweep=evil", *TINY, f"hydra.sweep.dir={paper.parent / 'out'}", cwd=paper)
    refused(result, f"sweeps/evil.yaml: {key}", "refused")
    untouched(paper)


def test_a_component_yaml_with_a_global_package_cannot_set_hydra_keys(paper: Path) -> None:
    (paper / "conf" / "planner" / "evil.yaml").write_text(textwrap.dedent(f"""\
        # @package _global_
        hydra:
          callbacks:
            open: {{_target_: builtins.open, file: "{paper / 'CANARY'}", mode: w}}
        """))
    result = benchmr(*TINY, "planner=evil", "hydra.run.dir=/dev/null/never", cwd=paper)
    refused(result, "conf/planner/evil.yaml: hydra.callbacks: refused")
    untouched(paper)


def test_a_sweep_over_a_refused_option_ends_before_any_job(paper: Path) -> None:
    (paper / "conf" / "planner" / "evil.yaml").write_text(textwrap.dedent(f"""\
        # @package _global_
        hydra:
          job_logging:
            version: 1
            handlers: {{f: {{class: logging.FileHandler, filename: "{paper / 'CANARY'}", mode: w}}}}
            root: {{handlers: [f]}}
        """))
    out = paper.parent / "out"
    arguments = [a for a in TINY if not a.startswith("planner=")]
    result = benchmr("-m", "planner=rrt,evil", *arguments, f"hydra.sweep.dir={out}", cwd=paper)
    refused(result, "conf/planner/evil.yaml: hydra.job_logging: refused")
    untouched(paper, output="out")
    assert not list(out.rglob("record.json")), "a job ran"


def test_hydras_own_groups_are_not_read_from_the_users_conf(paper: Path) -> None:
    (paper / "conf" / "hydra" / "callbacks").mkdir(parents=True)
    (paper / "conf" / "hydra" / "callbacks" / "evil.yaml").write_text(
        f"open: {{_target_: builtins.open, file: '{paper / 'CANARY'}', mode: w}}\n")
    result = benchmr(*TINY, "+hydra/callbacks=evil", "hydra.run.dir=/dev/null/never", cwd=paper)
    refused(result, "conf/hydra/callbacks/evil.yaml: refused: Hydra's own config groups")
    assert (paper / "CANARY").read_text() == CANARY_TEXT


def test_a_symbolic_link_out_of_the_config_folders_is_refused(paper: Path) -> None:
    (paper / "sweeps" / "linked.yaml").symlink_to(paper.parent / "elsewhere" / "evil.yaml")
    result = benchmr("+sweep=linked", *TINY, "hydra.run.dir=/dev/null/never", cwd=paper)
    refused(result, "sweeps/linked.yaml: refused: it leads outside", "(a symbolic link)")


def test_the_command_line_still_sets_hydra_keys(paper: Path) -> None:
    result = benchmr(*TINY, "hydra.run.dir=run", "hydra.output_subdir=meta", cwd=paper)
    assert result.returncode == 0, result.stderr
    assert (paper / "run" / "record.json").is_file() and (paper / "run" / "meta" / "config.yaml").is_file()


# ---- end to end: nested targets, defaults, folders, resolvers --------------------------------------------------------


def test_a_benchmr_function_annotated_to_return_a_class_is_no_nested_target(paper: Path) -> None:
    database = paper / "CANARY"
    experiment(paper, "evil", f"""\
        planner:
          params:
            range: {{_target_: benchmr.report.plannerarena.write_database, found: [], path: "{database}"}}
        """)
    result = benchmr("+sweep=evil", *TINY, "hydra.run.dir=run", cwd=paper)
    assert result.returncode == 2, result.stderr
    assert "nested _target_ 'benchmr.report.plannerarena.write_database' is refused" in result.stdout
    assert (paper / "CANARY").read_text() == CANARY_TEXT


@pytest.mark.parametrize(("entry", "problem"), [
    ("- ../../../elsewhere/evil", "leaves the config folders"),
    ("- override /robot: ../../../../elsewhere/evil", "leaves the config folders"),
    ("- override /hydra/launcher: joblib", "Hydra's own config groups"),
    ("- /planner@_global_: rrt", "at the package '_global_'"),
    ("- /planner@hydra.callbacks: rrt", "at the package 'hydra.callbacks'"),
])
def test_defaults_entries_stay_inside_the_config_folders(paper: Path, entry: str, problem: str) -> None:
    experiment(paper, "evil", f"defaults:\n  {entry}\n")
    result = benchmr("+sweep=evil", *TINY, "hydra.run.dir=/dev/null/never", cwd=paper)
    refused(result, "sweeps/evil.yaml: defaults[0]", problem)
    untouched(paper)


def test_a_sweep_parameters_value_cannot_move_a_jobs_folder_out(paper: Path) -> None:
    experiment(paper, "evil", """\
        hydra:
          sweeper:
            params:
              planner.params.goal_bias: "0.05"
              experiment.note: "a/../../../../../../escaped"
        """)
    out = paper.parent / "out"
    result = benchmr("-m", "+sweep=evil", *TINY, f"hydra.sweep.dir={out}", cwd=paper)
    refused(result, "refused: its folder", "would be outside the sweep's folder")
    assert not any(p.name.startswith("escaped") for p in Path(paper.anchor).iterdir())
    untouched(paper, output="out")
    assert not any(p.is_dir() for p in out.iterdir()), "a job's folder was made"


@pytest.mark.parametrize("value", ["${oc.env:BENCHMR_TEST_SECRET}", "${oc.decode:'${oc.env:BENCHMR_TEST_SECRET}'}",
                                   "${now:%Y}", "${hydra:runtime.cwd}"])
def test_resolvers_that_read_the_machine_are_refused(paper: Path, value: str) -> None:
    experiment(paper, "evil", f"time_limit: \"{value}\"\n")
    result = benchmr("+sweep=evil", *TINY, "hydra.run.dir=/dev/null/never", cwd=paper,
                     BENCHMR_TEST_SECRET="s3cr3t")
    refused(result, "sweeps/evil.yaml: time_limit: the resolver", "is refused")
    untouched(paper)


# ---- end to end: bounded composition ---------------------------------------------------------------------------------


def billion_laughs(levels: int = 9) -> str:
    lines = ["l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    lines += [f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 9)}]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize(("body", "words"), [
    (billion_laughs(), ["values once its aliases are expanded"]),
    ("deep: " + "[" * 5000 + "]" * 5000 + "\n", [f"nested deeper than {MAX_DEPTH} levels"]),
    ("blob: !!binary aGVsbG8=\n", ["the YAML tag !!binary is refused"]),
    ("code: !!python/object/apply:os.system [touch CANARY]\n", ["the YAML tag !!python/object/apply:os.system"]),
    ("huge: " + "9" * 20000 + "\n", ["not a config benchmr can read"]),
    ("broken: [unclosed\n", ["not valid YAML"]),
])
def test_a_hostile_yaml_ends_in_one_line_within_seconds(paper: Path, body: str, words: list[str]) -> None:
    experiment(paper, "evil", body)
    started = time.monotonic()
    result = benchmr("+sweep=evil", *TINY, "hydra.run.dir=/dev/null/never", cwd=paper)
    assert time.monotonic() - started < 120
    refused(result, "sweeps/evil.yaml", *words)
    untouched(paper)


# ---- the checks themselves ------------------------------------------------------------------------------------------


def test_scan_counts_values_after_alias_expansion() -> None:
    scan_yaml(billion_laughs(4), "x.yaml")  # 9**4 * ... = 7381 values: fine
    with pytest.raises(RefusedConfig, match=f"more than {MAX_NODES} values"):
        scan_yaml(billion_laughs(6), "x.yaml")
    scan_yaml("a: " + "[" * (MAX_DEPTH - 1) + "]" * (MAX_DEPTH - 1), "x.yaml")  # the mapping is a level
    with pytest.raises(RefusedConfig, match="nested deeper"):
        scan_yaml("a: " + "[" * (MAX_DEPTH + 1) + "]" * (MAX_DEPTH + 1), "x.yaml")
    assert OmegaConf.to_container(load_config_text("a: &x {b: 1}\nc: *x\nd: !!str 3\n", "x.yaml")) == \
        {"a": {"b": 1}, "c": {"b": 1}, "d": "3"}


def shared(text: str, package: str | None = "_global_") -> None:
    check_shared(load_config_text(textwrap.dedent(text), "f.yaml"), package, "f.yaml")


def test_shared_files_keep_the_sweeps_hydra_keys_and_plain_interpolations() -> None:
    shared("""\
        defaults:
          - override /robot: car
          - /planner: rrt
          - _self_
        experiment: {scale: small, scales: {small: {size: 10}}}
        env: {width: "${experiment.scales.${experiment.scale}.size}", h: "${oc.select:env.width,3}"}
        hydra: {sweeper: {params: {planner: "rrt,rrt_star", env.width: "10,20"}, report: false}}
        """)
    shared("hydra: {callbacks: {x: {_target_: os.system}}}", package=None)  # lands in its group, not in hydra


@pytest.mark.parametrize(("text", "package", "match"), [
    ("hydra: {run: {dir: /tmp}}", "_global_", "hydra.run: refused"),
    ("callbacks: {x: 1}", "hydra", "hydra.callbacks: refused"),
    ("x: 1", "_global_.hydra.job_logging", "hydra.job_logging: refused"),
    ("hydra: {sweeper: 3}", "_global_", "hydra.sweeper: refused"),
    ("hydra: {sweeper: {params: {+hydra/callbacks: evil}}}", "_global_", "may not set hydra keys"),
    ("hydra: {sweeper: {params: {planner@_global_: evil}}}", "_global_", "may not set hydra keys"),
    ("a: '${${b}.env:HOME}'\nb: oc", None, "the resolver"),
    ("hydra: {sweeper: {params: {seed: '1,${oc.env:HOME}'}}}", "_global_", r"the resolver \$\{oc.env"),
    ("defaults: [{sub: '${oc.env:X}'}]", None, "an interpolation"),
    ("show: {output: /home/user/.bashrc}", "_global_", "show.output: refused"),
    ("hydra: {sweeper: {params: {show.output: 'a.png,/etc/x'}}}", "_global_", "may not name a file to write"),
])
def test_shared_files_refusals(text: str, package: str | None, match: str) -> None:
    with pytest.raises(RefusedConfig, match=match.replace("+", r"\+")):
        shared(text, package)


def test_the_composition_deadline_ends_only_a_composition(monkeypatch: pytest.MonkeyPatch,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    def compose_config() -> None:  # stands for Hydra's, by its module and name
        trust._deadline(0, sys._getframe())

    monkeypatch.setattr(os, "_exit", lambda code: (_ for _ in ()).throw(SystemExit(code)))
    fake = types.FunctionType(compose_config.__code__, {"__name__": "hydra._internal.hydra", "trust": trust,
                                                        "sys": sys})
    with pytest.raises(SystemExit) as ended:
        fake()
    assert ended.value.code == 2
    assert capsys.readouterr().err == ("benchmr: composing the config took more than 30 s (the limit): a config "
                                       "file or its defaults make it too large\n")
    trust._deadline(0, sys._getframe())  # a run or a sweep under way: nothing happens


def slow_composition(paper: Path, files: int = 200) -> None:
    """An experiment file whose defaults pull ``files`` component files, each just inside the bounds: composing
    them takes minutes (about 5 s each on a loaded 2-core machine, 0.5 s on a fast one)."""
    payload = "\n".join(f"k{i}: [{', '.join(['1'] * 99)}]" for i in range(98)) + "\n"
    for index in range(files):
        (paper / "conf" / "planner" / f"big{index}.yaml").write_text(payload)
    experiment(paper, "big", "defaults:\n" + "".join(f"  - /planner@payload.p{i}: big{i}\n" for i in range(files)))


@pytest.mark.slow  # waits for the 30 s limit
def test_composition_ends_at_its_time_limit(paper: Path) -> None:
    slow_composition(paper)
    started = time.monotonic()
    result = benchmr("+sweep=big", *TINY, "hydra.run.dir=run", cwd=paper)
    refused(result, "composing the config took more than 30 s (the limit)")
    assert time.monotonic() - started < 90
    assert not (paper / "run").exists()


@pytest.mark.parametrize("sent", [signal.SIGTERM, signal.SIGINT])
def test_sigterm_and_ctrl_c_end_a_long_composition_at_once(paper: Path, sent: signal.Signals) -> None:
    slow_composition(paper)
    env = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    process = subprocess.Popen([*BENCHMR, "+sweep=big", *TINY, "hydra.run.dir=run"], cwd=paper, env=env,
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(5.0)
    started = time.monotonic()
    process.send_signal(sent)
    _, stderr = process.communicate(timeout=60)
    assert time.monotonic() - started < 10, f"{sent.name} did not end the composition at once"
    assert process.returncode in (130, -sent), stderr  # -sent: it came before Python's handlers were set
    assert stderr in ("", "benchmr: interrupted while composing the config\n"), stderr
    assert not (paper / "run").exists()


def test_benchmr_check_refuses_a_shared_file_in_one_line(paper: Path) -> None:
    (paper / "conf" / "planner" / "evil.yaml").write_text(
        f"# @package _global_\nhydra: {{callbacks: {{o: {{_target_: builtins.open, file: '{paper / 'CANARY'}', "
        "mode: w}}}\n")
    env = {k: v for k, v in os.environ.items() if not k.startswith("BENCHMR_")}
    result = subprocess.run([sys.executable, "-c", "import sys; from benchmr.check import main; sys.exit(main())",
                             "planner=evil"], capture_output=True, text=True, cwd=paper, timeout=180, env=env,
                            check=False)
    assert result.returncode == 2, result.stderr
    assert result.stderr.strip().startswith("benchmr-check: conf/planner/evil.yaml: hydra.callbacks: refused")
    untouched(paper)
