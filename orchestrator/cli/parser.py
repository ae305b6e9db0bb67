"""The parser of ``hrc``: :func:`build_parser`, every command's options.

::

    args = build_parser().parse_args(["run", "box_assembly", "--episodes", "3"])
    (args.command, args.tree, args.episodes) == ("run", "box_assembly", 3)

Building it imports only light modules, so that ``hrc --help`` and a command's usage errors come
at once: a help text that needs a heavy module (the shipped participant profiles, read from their
YAML files; the runner's default time limit; the experiments) is a :class:`Later`, written only
when a help page shows it.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import Any

from hrc.errors import printable

from .. import __version__
from ..world import VIDEO_QUALITIES
from . import args as value
from .common import DEFAULT_TREE, EXIT_INVALID
from .monitor_options import add_monitor_options


class Later(str):
    """A help text written only when a help page shows it: ``Later(lambda: f"... {heavy()}")``.
    Until then it reads as ``...`` (argparse only checks that a help text is not empty)."""

    text: Callable[[], str]

    def __new__(cls, text: Callable[[], str]) -> Later:
        self = super().__new__(cls, "...")
        self.text = text
        return self


class _Formatter(argparse.HelpFormatter):
    def _get_help_string(self, action: argparse.Action) -> str | None:
        if isinstance(action.help, Later):
            return action.help.text()
        return action.help


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", _Formatter)  # the subcommands' parsers too
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        print(printable(f"hrc: error: {message}"), file=sys.stderr)
        raise SystemExit(EXIT_INVALID)


def _profiles() -> str:
    from ..hri.participant import profiles_by_model

    return "; ".join(f"{model}: {', '.join(names)}" for model, names in profiles_by_model().items())


def _default_time_limit() -> float:
    from ..stopping import DEFAULT_TIME_LIMIT_S

    return DEFAULT_TIME_LIMIT_S


def _experiments() -> str:
    from ..experiments import EXPERIMENTS

    return " or ".join(EXPERIMENTS)


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``hrc`` and its commands; an error exits 2 with the usage and ``hrc: error:``."""
    parser = _Parser(
        prog="hrc",
        description="Behaviour trees in YAML for human-robot collaborative assembly.",
        epilog="Exit codes: 0 success, 1 an episode failed, 2 invalid input or usage, "
        "130/143/129 stopped by SIGINT/SIGTERM/SIGHUP.",
    )
    parser.add_argument("--version", action="version", version=f"hrc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    _add_run(sub)
    _add_replay(sub)
    _add_tree_commands(sub)
    _add_experiment(sub)
    _add_sweep(sub)
    return parser


def _add_run(sub: Any) -> None:
    p = sub.add_parser("run", help="run a tree headless and report what happened")
    p.add_argument(
        "tree",
        nargs="?",
        default=DEFAULT_TREE,
        help=f"a tree file, or the name of a shipped tree (default: {DEFAULT_TREE})",
    )
    p.add_argument("--episodes", type=value.episodes, default=1, help="how many episodes (default 1)")
    p.add_argument(
        "--seed", type=value.seed, default=0, help="seed of the run; same seed, same run (default 0)"
    )
    p.add_argument("--log", metavar="FILE", help="write the event log (JSON lines) to FILE")
    p.add_argument("--report", metavar="FILE", help="write the report (JSON) to FILE")
    p.add_argument(
        "--time-limit",
        type=value.time_limit,
        default=None,  # the runner's: the runner is imported when a run starts
        metavar="SECONDS",
        help=Later(
            lambda: (
                f"simulated seconds per episode before the tree is halted (default {_default_time_limit():g})"
            )
        ),
    )
    p.add_argument(
        "--period",
        type=value.period,
        default=0.02,
        metavar="SECONDS",
        help="control period: simulated seconds between ticks, 0.001 to 1 (default 0.02)",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override an initial blackboard value (repeatable); VALUE is read as YAML",
    )
    p.add_argument(
        "--scene", help="run in this scene instead of the tree's 'scene:' (a name or an MJCF path)"
    )
    p.add_argument(
        "--robot",
        metavar="NAME_OR_SPEC",
        help="put this robot in the scene's robot slot instead of the scene's own (a shipped robot: "
        "panda, ur10, xarm7, icub; or a robot spec file)",
    )
    p.add_argument(
        "--physics",
        choices=("dynamic", "kinematic"),
        default="dynamic",
        help="dynamic: contact physics; kinematic: trajectories followed exactly, for long runs",
    )
    p.add_argument("--video", metavar="FILE.mp4", help="render the run offscreen to an mp4 video")
    p.add_argument(
        "--camera", default="overview", help="the scene's camera the video is seen by (default overview)"
    )
    p.add_argument(
        "--video-quality",
        choices=VIDEO_QUALITIES,
        help="how the video's frames are drawn: fast (no shadows), default (shadows, at most about "
        "60 ms a 640x480 frame on 2 CPU cores), high (the scenes' full look, about 4x slower)",
    )
    p.add_argument(
        "--video-size",
        type=value.video_size,
        metavar="WxH",
        help="the video's size in pixels (default 640x480)",
    )
    p.add_argument(
        "--video-fps",
        type=value.video_fps,
        metavar="N",
        help="frames per simulated second of the video (default 30)",
    )
    p.add_argument("--viewer", action="store_true", help="watch the run in MuJoCo's viewer (needs a display)")
    p.add_argument(
        "--participant",
        metavar="NAME_OR_FILE",
        help=Later(
            lambda: (
                f"the participant: a shipped profile ({_profiles()}), a profile file, "
                "'interactive' for a person at the terminal, or 'web' for a person at the live monitor's "
                "page (the monitor opens, paced at real time; default: the tree's 'participant:')"
            )
        ),
    )
    p.add_argument(
        "--profile-dir",
        metavar="DIR",
        help="load the policies' learned states from DIR/<policy>.npz and save them there after each episode",
    )
    p.add_argument("--quiet", action="store_true", help="print only the summary line (and no progress bar)")
    p.add_argument(
        "--allow-include-outside",
        action="store_true",
        help="let the tree include files outside its folder and the shipped trees",
    )
    add_monitor_options(p, run=True)


def _add_replay(sub: Any) -> None:
    p = sub.add_parser(
        "replay", help="show a run's event log (hrc run --log) in the live monitor, with a timeline"
    )
    p.add_argument("log", metavar="EVENTS.jsonl", help="an event log written by 'hrc run --log'")
    p.add_argument(
        "--tree",
        metavar="TREE",
        help="the tree the run used, a file or a shipped tree's name (default: the log's tree, "
        "if it is a shipped one; else the tree is drawn from the log's node paths)",
    )
    p.add_argument(
        "--allow-include-outside",
        action="store_true",
        help="let the tree include files outside its folder and the shipped trees",
    )
    add_monitor_options(p, run=False)


def _add_tree_commands(sub: Any) -> None:
    """``validate``, ``show``, ``convert``, ``list`` and ``schema``."""
    p = sub.add_parser("validate", help="check tree files without running them")
    p.add_argument("files", nargs="+", metavar="FILE")
    p.add_argument(
        "--allow-include-outside",
        action="store_true",
        help="let the tree include files outside its folder and the shipped trees",
    )

    p = sub.add_parser("show", help="print a tree as text, Graphviz dot or BehaviorTree.CPP XML")
    p.add_argument("tree", help="a tree file or the name of a shipped tree")
    p.add_argument(
        "--allow-include-outside",
        action="store_true",
        help="let the tree include files outside its folder and the shipped trees",
    )
    p.add_argument("--format", choices=("text", "dot", "btcpp"), default="text")
    p.add_argument("--out", metavar="FILE", help="write to FILE instead of the terminal")

    p = sub.add_parser(
        "convert", help="convert a tree between YAML and BehaviorTree.CPP v4 XML (Groot2's format)"
    )
    p.add_argument("tree", help="a tree file (.yaml or .xml) or the name of a shipped tree")
    p.add_argument("--to", choices=("yaml", "btcpp"), required=True, help="the format to write")
    p.add_argument("--out", metavar="FILE", help="write to FILE instead of the terminal")
    p.add_argument(
        "--sidecar",
        action="store_true",
        help="with --to btcpp --out FILE.xml: the scene and sections in FILE.hrc.yaml beside it, "
        "not in <hrc> (for editors that drop it, e.g. Groot2)",
    )
    p.add_argument(
        "--allow-include-outside",
        action="store_true",
        help="let the tree include files outside its folder and the shipped trees",
    )

    p = sub.add_parser("list", help="list the node types and their ports")
    p.add_argument("--json", action="store_true", help="machine-readable output")

    p = sub.add_parser("schema", help="print the JSON Schema of tree files (for editors)")
    p.add_argument("--out", metavar="FILE", help="write to FILE instead of the terminal")


def _add_experiment(sub: Any) -> None:
    p = sub.add_parser("experiment", help="run a paper's protocol headless; write figures.json and PNG plots")
    p.add_argument(
        "name", help=Later(lambda: f"the experiment: {_experiments()} (hrc.orchestrator.experiments)")
    )
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--out", metavar="DIR", help="the folder for figures.json, the plots and the units")
    where.add_argument(
        "--resume",
        metavar="DIR",
        help="go on with the run in DIR (stopped or half failed): only its missing units run",
    )
    p.add_argument(
        "--ray",
        nargs="?",
        const="",
        metavar="ADDRESS",
        help="run the units as Ray tasks: on a Ray started here, or on the cluster at ADDRESS "
        "('auto', or HOST:PORT of 'ray start --head'); needs the [ray] extra",
    )
    p.add_argument("--quick", action="store_true", help="a reduced run (under two minutes, for CI)")
    p.add_argument("--seed", type=value.seed, default=0, help="the first seed of the experiment (default 0)")
    p.add_argument(
        "--seeds",
        type=value.positive_int,
        metavar="N",
        help="run every participant on N seeds, --seed, --seed + 1, ... (default: the experiment's)",
    )
    p.add_argument(
        "--participants",
        nargs="+",
        metavar="FILE",
        help="the participant profile files to run on (default: the experiment's shipped profiles)",
    )


def _add_sweep(sub: Any) -> None:
    p = sub.add_parser(
        "sweep",
        help="run a tree's episodes over a grid of --set values, participants and seeds; write tables",
    )
    p.add_argument("tree", help="a tree file, or the name of a shipped tree")
    where = p.add_mutually_exclusive_group(required=True)
    where.add_argument("--out", metavar="DIR", help="the folder for the tables and the units")
    where.add_argument(
        "--resume", metavar="DIR", help="go on with the sweep in DIR: only its missing units run"
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=V1,V2",
        help="a grid axis (repeatable): a blackboard key, policy.NAME.PARAM or period; each value YAML",
    )
    p.add_argument("--participants", nargs="+", default=[], metavar="FILE", help="participant profile files")
    p.add_argument(
        "--seeds", type=value.positive_int, default=1, metavar="N", help="seeds per point (default 1)"
    )
    p.add_argument("--seed", type=value.seed, default=0, help="the first seed (default 0)")
    p.add_argument("--episodes", type=value.positive_int, default=1, help="episodes per unit (default 1)")
    p.add_argument(
        "--physics", choices=["dynamic", "kinematic"], default="kinematic", help="default kinematic"
    )
    p.add_argument(
        "--time-limit", type=float, default=600.0, metavar="SECONDS", help="per episode (default 600)"
    )
    p.add_argument("--ray", nargs="?", const="", metavar="ADDRESS", help="run the units as Ray tasks")
