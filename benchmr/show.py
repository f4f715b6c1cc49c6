"""Pictures of a scenario: the environment, start and goal poses, the robot's footprint and optional paths.

    benchmr-show env=moving_ai env.scenario=-2 robot=car
    benchmr-show env=intel_lab show.output=/tmp/intel.png

``benchmr-show`` composes the same config as ``benchmr``, builds the scenario (no planning) and writes
``scenario.png`` into the Hydra output folder, or to ``show.output`` when given; it prints the file's path.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import hydra
import numpy as np
from hydra.core.hydra_config import HydraConfig
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Polygon
from omegaconf import DictConfig, OmegaConf

from benchmr.components import CONF_DIR
from benchmr.geometry import Pose, as_path
from benchmr.scenario import Scenario

#: the file written into the Hydra output folder
SHOW_FILE = "scenario.png"
START_COLOUR = "tab:green"
GOAL_COLOUR = "tab:red"


def draw_scenario(
    scenario: Scenario,
    path: Path,
    paths: dict[str, np.ndarray] | None = None,
    footprint_every: int | None = None,
    dpi: int = 150,
) -> Path:
    """Draw ``scenario`` (and optional named ``(N, 3)`` paths) to the PNG file ``path``; returns ``path``.

    Start and goal are arrows of a length proportional to the map's size; the robot's footprint is drawn at
    both, and along each path at every ``footprint_every``-th pose (default: about 12 along the path).
    Axes are in metres with equal aspect. Drawn with matplotlib's Agg renderer (no display, no pyplot state).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    environment = scenario.environment
    bounds = environment.bounds
    aspect = bounds.height / bounds.width if bounds.width > 0 else 1.0
    figure = Figure(figsize=(8.0, min(12.0, max(3.0, 8.0 * aspect + 1.0))), layout="constrained")
    ax = figure.add_subplot()
    environment.draw(ax)
    arrow = 0.04 * max(bounds.width, bounds.height)
    for index, (label, states) in enumerate((paths or {}).items()):
        _draw_path(ax, scenario, label, as_path(states), f"C{index % 10}", footprint_every)
    for label, pose, colour in (("start", scenario.start, START_COLOUR), ("goal", scenario.goal, GOAL_COLOUR)):
        _draw_footprint(ax, scenario, pose, colour, alpha=0.5, linewidth=1.5)
        ax.annotate(
            "",
            xy=(pose.x + arrow * math.cos(pose.yaw), pose.y + arrow * math.sin(pose.yaw)),
            xytext=(pose.x, pose.y),
            arrowprops={"arrowstyle": "-|>", "color": colour, "linewidth": 2.0},
            zorder=6,
        )
        ax.plot([pose.x], [pose.y], "o", color=colour, markersize=4, label=label, zorder=6)
    ax.set_xlim(bounds.x_min, bounds.x_max)
    ax.set_ylim(bounds.y_min, bounds.y_max)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{environment.describe().get('name', environment.kind)} — robot {scenario.robot.name}")
    ax.legend(loc="best", fontsize="small")
    figure.savefig(path, dpi=dpi)
    return path


def _draw_path(
    ax: Axes, scenario: Scenario, label: str, states: np.ndarray, colour: str, footprint_every: int | None
) -> None:
    if len(states) == 0:
        return
    ax.plot(states[:, 0], states[:, 1], "-", color=colour, linewidth=1.5, label=label, zorder=4)
    if scenario.robot.is_point:
        return
    step = footprint_every if footprint_every is not None else max(1, len(states) // 12)
    if step <= 0:
        raise ValueError(f"footprint_every must be a positive number of poses, got {footprint_every}")
    for x, y, yaw in states[::step]:
        _draw_footprint(ax, scenario, Pose(float(x), float(y), float(yaw)), colour, alpha=0.25, linewidth=0.8)


def _draw_footprint(ax: Axes, scenario: Scenario, pose: Pose, colour: str, alpha: float, linewidth: float) -> None:
    if scenario.robot.is_point:
        return
    vertices = scenario.robot.footprint_at(pose.x, pose.y, pose.yaw)
    ax.add_patch(
        Polygon(vertices, closed=True, fill=False, edgecolor=colour, alpha=alpha, linewidth=linewidth, zorder=5)
    )


def output_path(cfg: DictConfig, output_dir: Path) -> Path:
    """``show.output`` when the config sets it, else ``scenario.png`` in ``output_dir``."""
    given = OmegaConf.select(cfg, "show.output", default=None)
    return Path(str(given)).expanduser() if given else output_dir / SHOW_FILE


@hydra.main(config_path=str(CONF_DIR), config_name="config", version_base="1.3")
def _hydra_main(cfg: DictConfig) -> None:
    from benchmr.components import GROUPS
    from benchmr.run import compose_scenario

    hydra_cfg = HydraConfig.get()
    choices = {group: str(hydra_cfg.runtime.choices.get(group)) for group in GROUPS}
    try:
        scenario = compose_scenario(cfg, choices)
    except (ValueError, FileNotFoundError) as exc:
        raise SystemExit(f"benchmr-show: {exc}") from exc
    written = draw_scenario(scenario, output_path(cfg, Path(hydra_cfg.runtime.output_dir)))
    reason = scenario.invalid_reason()
    if reason is not None:
        print(f"warning: {reason}")
    print(written, flush=True)


def main() -> None:
    """Console entry point ``benchmr-show``."""
    from benchmr.cli import answer_help_and_version, config_errors_exit_2, import_from_working_directory
    from benchmr.data_files import read_data_dirs
    from benchmr.trust import RefusedConfig

    answer_help_and_version("benchmr-show", "usage: benchmr-show [OVERRIDES ...]\n\n" + __doc__, sys.argv[1:])
    import_from_working_directory()
    refused = read_data_dirs(sys.argv[1:])
    if refused is not None:
        print(f"benchmr-show: {refused}", file=sys.stderr)
        raise SystemExit(2)
    try:
        with config_errors_exit_2("benchmr-show"):
            _hydra_main()
    except RefusedConfig as exc:
        print(f"benchmr-show: {exc}", file=sys.stderr)
        raise SystemExit(2) from None


if __name__ == "__main__":
    main()
