"""The ``hrc`` command line (also ``python -m hrc``).

::

    hrc run                              # the default tree, headless
    hrc run trees/assembly_demo.yaml --episodes 3 --seed 7 --log events.jsonl --report report.json
    hrc run --video run.mp4 --video-quality high --video-size 1280x720   # needs '.[video]'
    hrc validate trees/*.yaml            # FILE:LINE:COL: error: ... ; exit code 2 on any problem
    hrc show trees/assembly_demo.yaml --format btcpp > demo.xml    # open it in Groot2
    hrc list --json
    hrc schema --out hrc-tree.schema.json
    hrc experiment erao --out results/erao --quick   # a paper's protocol (erao, eirl, mrlc)
    hrc run box_assembly --monitor --monitor-speed 1  # watch it in a browser (prints the URL)
    hrc replay events.jsonl --monitor                # a logged run, with a timeline to scrub

Progress bars (tqdm) go to stderr only when it is a terminal: ``hrc run`` with several episodes
or a video, and ``hrc experiment``.

Exit codes: 0 success; 1 an episode failed; 2 invalid input or usage, or a file that cannot be
written; 130 interrupted (Ctrl-C, SIGINT), 143 terminated (SIGTERM), 129 hung up (SIGHUP): the
tree was halted, the episode closed in the log and the report still written.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import sys
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tqdm import tqdm

from hrc.errors import (
    FileError,
    HrcError,
    InputError,
    LocatedError,
    TreeError,
    UsageError,
    did_you_mean,
    escape,
    printable,
    shown,
)
from hrc.files import close_stream, open_stream, read_bytes, writable_target, write_text
from hrc.policies.registry import policy_kinds, problems
from hrc.policies.store import PolicyStateError
from hrc.source import MAX_FILE_BYTES, load_yaml_text

from . import __version__
from .experiments import EXPERIMENTS
from .hri.participant import PARTICIPANT, open_participant, profiles_by_model
from .ports import parse_key
from .registry import Registry
from .runner import DEFAULT_TIME_LIMIT_S, EpisodeResult, Runner, write_json_atomic
from .scene_names import look_up_scene
from .spec import TreeSpec
from .stopping import STOP, Stopped
from .treefile import load_tree, shipped_trees
from .validation import blackboard_keys
from .world import VIDEO_QUALITIES, MemoryWorld, WatchableWorld, World, WorldError, open_world

if TYPE_CHECKING:  # the monitor loads when asked for: its server needs the optional packages
    from .experiments.units import UnitsFailed
    from .monitor import Hub, LiveWatcher
    from .monitor.server import MonitorServer

DEFAULT_TREE = "pick_and_handover"
EXIT_OK, EXIT_FAILED, EXIT_INVALID, EXIT_INTERRUPTED = 0, 1, 2, 130


class _WarningPrinter(logging.Handler):
    """Prints the library's warnings (it logs, never prints) as ``hrc: warning: ...`` on stderr."""

    def emit(self, record: logging.LogRecord) -> None:
        print(printable(f"hrc: {record.levelname.lower()}: {record.getMessage()}"), file=sys.stderr)


def _print_warnings() -> None:
    """Route the warnings of every ``hrc.*`` logger to the terminal (once per process)."""
    logger = logging.getLogger("hrc")
    if not any(isinstance(h, _WarningPrinter) for h in logger.handlers):
        logger.addHandler(_WarningPrinter(logging.WARNING))


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        print(printable(f"hrc: error: {message}"), file=sys.stderr)
        raise SystemExit(EXIT_INVALID)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {shown(repr(text))}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a number >= 1, got {value}")
    return value


def _int(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {shown(repr(text))}") from None


MAX_SEED = 2**63 - 1
MAX_EPISODES = 1_000_000
MAX_TIME_LIMIT_S = 1e9  # simulated seconds (about 30 years): refuses 1e300, not a long run
MIN_PERIOD_S, MAX_PERIOD_S = 0.001, 1.0


def _seed(text: str) -> int:
    value = _int(text)
    if not 0 <= value <= MAX_SEED:
        raise argparse.ArgumentTypeError(f"expected a seed from 0 to 2**63-1, got {shown(text)}")
    return value


def _episodes(text: str) -> int:
    value = _positive_int(text)
    if value > MAX_EPISODES:
        raise argparse.ArgumentTypeError(f"expected at most {MAX_EPISODES} episodes, got {value}")
    return value


def _time_limit(text: str) -> float:
    value = _positive_float(text)
    if value > MAX_TIME_LIMIT_S:
        raise argparse.ArgumentTypeError(f"expected at most {MAX_TIME_LIMIT_S:g} seconds, got {shown(text)}")
    return value


def _period(text: str) -> float:
    """The control period: 1 ms to 1 s (a smaller one would make a run of a few seconds tick for
    hours; a larger one makes control meaningless)."""
    value = _positive_float(text)
    if not MIN_PERIOD_S <= value <= MAX_PERIOD_S:
        raise argparse.ArgumentTypeError(
            f"expected a period from {MIN_PERIOD_S:g} to {MAX_PERIOD_S:g} seconds, got {shown(text)}"
        )
    return value


def _positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, got {shown(repr(text))}") from None
    if not value > 0 or value != value or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a positive number of seconds, got {shown(repr(text))}")
    return value


MIN_VIDEO_SIDE, MAX_VIDEO_SIDE, MAX_VIDEO_FPS = 16, 4096, 240  # as hrc.scenes.video checks them


def _video_size(text: str) -> tuple[int, int]:
    """``WIDTHxHEIGHT`` in pixels, both even (H.264 in yuv420p halves the colour planes)."""
    width, sep, height = text.lower().partition("x")
    if not sep or not width.isdigit() or not height.isdigit():
        raise argparse.ArgumentTypeError(
            f"expected WIDTHxHEIGHT in pixels like 640x480, got {shown(repr(text))}"
        )
    size = int(width), int(height)
    if not all(MIN_VIDEO_SIDE <= side <= MAX_VIDEO_SIDE and side % 2 == 0 for side in size):
        raise argparse.ArgumentTypeError(
            f"expected even sides from {MIN_VIDEO_SIDE} to {MAX_VIDEO_SIDE} pixels, got {shown(text)}"
        )
    return size


def _video_fps(text: str) -> int:
    value = _positive_int(text)
    if value > MAX_VIDEO_FPS:
        raise argparse.ArgumentTypeError(f"expected at most {MAX_VIDEO_FPS} frames a second, got {value}")
    return value


def _parse_set(items: Sequence[str]) -> dict[str, Any]:
    """``KEY=VALUE`` pairs; VALUE is read as a YAML value (``3``, ``true``, ``[a, b]``, ``text``)."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or parse_key(key) != key:
            raise UsageError(f"--set expects KEY=VALUE with a key like 'part', got {shown(repr(item))}")
        try:
            out[key] = load_yaml_text(text, f"--set {key}") if text.strip() else ""
        except TreeError as exc:
            where = exc.diagnostics[0].location
            at = f"column {where.col}" if where.line == 1 else f"line {where.line}, column {where.col}"
            raise UsageError(
                f"--set {key}: {escape(exc.diagnostics[0].message)} (at {at} of the value)"
            ) from None
    return out


def _check_set_keys(tree: TreeSpec, overrides: dict[str, Any]) -> None:
    """Refuse ``--set`` of a key the tree never reads, writes or declares (a typo would be ignored)."""
    known = blackboard_keys(tree, Registry.default())
    for key in overrides:
        if key not in known:
            hint = did_you_mean(key, sorted(known))
            listed = ", ".join(sorted(known)) or "none"
            raise UsageError(
                f"--set {key}: {tree.file} never reads or writes key '{key}'"
                + (f"; {hint}" if hint else f" (its keys: {listed})")
            )


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="hrc",
        description="Behaviour trees in YAML for human-robot collaborative assembly.",
        epilog="Exit codes: 0 success, 1 an episode failed, 2 invalid input or usage, "
        "130/143/129 stopped by SIGINT/SIGTERM/SIGHUP.",
    )
    parser.add_argument("--version", action="version", version=f"hrc {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    shown_profiles = "; ".join(f"{model}: {', '.join(names)}" for model, names in profiles_by_model().items())
    p = sub.add_parser("run", help="run a tree headless and report what happened")
    p.add_argument(
        "tree",
        nargs="?",
        default=DEFAULT_TREE,
        help=f"a tree file, or the name of a shipped tree (default: {DEFAULT_TREE})",
    )
    p.add_argument("--episodes", type=_episodes, default=1, help="how many episodes (default 1)")
    p.add_argument("--seed", type=_seed, default=0, help="seed of the run; same seed, same run (default 0)")
    p.add_argument("--log", metavar="FILE", help="write the event log (JSON lines) to FILE")
    p.add_argument("--report", metavar="FILE", help="write the report (JSON) to FILE")
    p.add_argument(
        "--time-limit",
        type=_time_limit,
        default=DEFAULT_TIME_LIMIT_S,
        metavar="SECONDS",
        help=f"simulated seconds per episode before the tree is halted (default {DEFAULT_TIME_LIMIT_S:g})",
    )
    p.add_argument(
        "--period",
        type=_period,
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
        "--video-size", type=_video_size, metavar="WxH", help="the video's size in pixels (default 640x480)"
    )
    p.add_argument(
        "--video-fps",
        type=_video_fps,
        metavar="N",
        help="frames per simulated second of the video (default 30)",
    )
    p.add_argument("--viewer", action="store_true", help="watch the run in MuJoCo's viewer (needs a display)")
    p.add_argument(
        "--participant",
        metavar="NAME_OR_FILE",
        help=f"the participant: a shipped profile ({shown_profiles}), a profile file, "
        "or 'interactive' for a person at the terminal (default: the tree's 'participant:')",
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
    _monitor_options(p, run=True)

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
    _monitor_options(p, run=False)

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
        "--allow-include-outside",
        action="store_true",
        help="let the tree include files outside its folder and the shipped trees",
    )

    p = sub.add_parser("list", help="list the node types and their ports")
    p.add_argument("--json", action="store_true", help="machine-readable output")

    p = sub.add_parser("schema", help="print the JSON Schema of tree files (for editors)")
    p.add_argument("--out", metavar="FILE", help="write to FILE instead of the terminal")

    p = sub.add_parser("experiment", help="run a paper's protocol headless; write figures.json and PNG plots")
    p.add_argument("name", help=f"the experiment: {' or '.join(EXPERIMENTS)} (hrc.orchestrator.experiments)")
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
    p.add_argument("--seed", type=_seed, default=0, help="the first seed of the experiment (default 0)")
    p.add_argument(
        "--seeds",
        type=_positive_int,
        metavar="N",
        help="run every participant on N seeds, --seed, --seed + 1, ... (default: the experiment's)",
    )
    p.add_argument(
        "--participants",
        nargs="+",
        metavar="FILE",
        help="the participant profile files to run on (default: the experiment's shipped profiles)",
    )
    _add_sweep_parser(sub)
    return parser


def _add_sweep_parser(sub: Any) -> None:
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
    p.add_argument("--seeds", type=_positive_int, default=1, metavar="N", help="seeds per point (default 1)")
    p.add_argument("--seed", type=_seed, default=0, help="the first seed (default 0)")
    p.add_argument("--episodes", type=_positive_int, default=1, help="episodes per unit (default 1)")
    p.add_argument(
        "--physics", choices=["dynamic", "kinematic"], default="kinematic", help="default kinematic"
    )
    p.add_argument(
        "--time-limit", type=float, default=600.0, metavar="SECONDS", help="per episode (default 600)"
    )
    p.add_argument("--ray", nargs="?", const="", metavar="ADDRESS", help="run the units as Ray tasks")


def _parse_grid(items: Sequence[str]) -> dict[str, list[Any]]:
    """``KEY=V1,V2`` axes of a sweep; each value is read as YAML (the commas inside brackets stay)."""
    from .experiments.sweep import split_values

    grid: dict[str, list[Any]] = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key or key in grid:
            what = "given twice" if key in grid else "expected KEY=V1,V2"
            raise UsageError(f"--set {shown(repr(item))}: {what}")
        if key != "period" and not key.startswith("policy.") and parse_key(key) != key:
            raise UsageError(f"--set {key}: a blackboard key like 'part', policy.NAME.PARAM or period")
        values = []
        for value in split_values(text):
            try:
                values.append(load_yaml_text(value, f"--set {key}") if value else "")
            except TreeError as exc:
                raise UsageError(f"--set {key}: {escape(exc.diagnostics[0].message)} in {value!r}") from None
        grid[key] = values
    return grid


def _units_failed(failed: UnitsFailed, what: str, resume: str) -> int:
    """Say which units of a run failed (each with the last lines of its traceback), how many were
    kept, and the command that goes on; returns the exit code (1)."""
    for failure in failed.failures:
        print(printable(f"hrc: {failure.line()}"), file=sys.stderr)
        for line in failure.trace.rstrip().splitlines()[-3:]:
            print(printable(f"    {line}"), file=sys.stderr)
    print(
        printable(
            f"hrc: {what}: {len(failed.failures)} unit(s) failed, {failed.kept} kept in {failed.folder}; "
            f"fix the cause and run '{resume}'"
        ),
        file=sys.stderr,
    )
    return EXIT_FAILED


def cmd_sweep(args: argparse.Namespace) -> int:
    from .experiments.sweep import run_sweep
    from .experiments.units import Local, Ray, UnitsFailed

    backend = Local() if args.ray is None else Ray(args.ray or None)
    resume = args.resume is not None
    out = Path(args.resume if resume else args.out)
    grid = _parse_grid(args.set)
    if resume:
        given = [
            flag for flag, value in (("--set", args.set), ("--participants", args.participants)) if value
        ]
        if given:
            raise UsageError(
                f"--resume takes the sweep's own settings from its folder; leave out {', '.join(given)}"
            )
        if not out.is_dir():
            raise UsageError(f"--resume {shown(out)}: no such folder")
        record = out / "units" / "run.json"
        if not record.is_file():
            raise UsageError(
                f"--resume {shown(out)}: no sweep to go on with there ({shown(record)} is missing)"
            )
        try:
            asked = json.loads(read_bytes(record, MAX_FILE_BYTES, "run record"))
            tree, grid = asked["tree"], asked["grid"]
            seeds, seed, episodes = len(asked["seeds"]), asked["seed"], asked["episodes"]
            physics, limit = asked["physics"], asked["time_limit_s"]
            people = [p["file"] for p in asked["participants"]]
        except (ValueError, KeyError, TypeError) as exc:
            raise UsageError(
                f"--resume {shown(out)}: {shown(record)} is not a sweep's record ({exc})"
            ) from None
    else:
        tree, seeds, seed, episodes = args.tree, args.seeds, args.seed, args.episodes
        physics, limit, people = args.physics, args.time_limit, args.participants
    progress = ExperimentProgress()
    stopped: Stopped | None = None
    try:
        with STOP.handling(immediate=True):
            summary = run_sweep(
                tree, out, grid, people, seeds, seed, episodes, physics, limit, backend, resume, progress
            )
    except Stopped as stop:
        stopped = stop
    except UnitsFailed as failed:
        progress.close()
        return _units_failed(failed, "sweep", f"hrc sweep {args.tree} --resume {out}")
    finally:
        progress.close()
    if stopped is not None:
        again = f"'hrc sweep {args.tree} --resume {out}' runs the rest"
        print(printable(f"hrc: sweep {stopped.reason} ({stopped.signal_name}); {again}"), file=sys.stderr)
        return stopped.exit_code
    print(printable(f"sweep of {tree}: {len(summary)} grid points; tables in {out}"))
    for row in summary:
        point = ", ".join(f"{k}={json.dumps(row[k])}" for k in grid)
        print(
            printable(
                f"  {point or 'the tree as it is'}: success {row['success_rate_mean']:.3f} ± "
                f"{row['success_rate_sd']:.3f} over {row['units']} units"
            )
        )
    return EXIT_OK


def _port(text: str) -> int:
    value = _int(text)
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"expected a port from 0 (any free port) to 65535, got {value}")
    return value


def _speed(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {shown(repr(text))}") from None
    if not 0.01 <= value <= 1000:
        raise argparse.ArgumentTypeError(
            f"expected a speed from 0.01 to 1000 (1: real time), got {shown(text)}"
        )
    return value


def _monitor_options(p: argparse.ArgumentParser, run: bool) -> None:
    """The live monitor's options of ``run`` and ``replay``."""
    group = p.add_argument_group("live monitor (pip install 'hrc-orchestrator[monitor]')")
    group.add_argument(
        "--monitor",
        action="store_true",
        help=(
            "serve a web page that shows the run as it goes"
            if run
            else "serve the log on a web page with a timeline, until Ctrl-C"
        )
        + "; its URL is printed on a line of its own",
    )
    group.add_argument(
        "--monitor-host",
        default="127.0.0.1",
        metavar="HOST",
        help="the address to serve on (default 127.0.0.1, this machine only); any other gets a "
        "random token in the URL, and a request without it is refused",
    )
    group.add_argument(
        "--monitor-port", type=_port, default=0, metavar="PORT", help="the port (default 0: any free one)"
    )
    if not run:
        return
    group.add_argument(
        "--monitor-speed",
        type=_speed,
        metavar="X",
        help="pace the run to X simulated seconds per wall second (1: real time; default: unpaced)",
    )
    group.add_argument(
        "--monitor-start-on-connect",
        action="store_true",
        help="start the run only once a page has connected",
    )
    group.add_argument(
        "--monitor-wait",
        action="store_true",
        help="keep serving after the run until Ctrl-C (hrc then exits with the run's code)",
    )


def _check_monitor_options(args: argparse.Namespace, run: bool) -> None:
    """Refuse a monitor option without --monitor (it would be ignored)."""
    if args.monitor:
        return
    given = [("--monitor-host", args.monitor_host != "127.0.0.1"), ("--monitor-port", args.monitor_port != 0)]
    if run:
        given += [
            ("--monitor-speed", args.monitor_speed is not None),
            ("--monitor-start-on-connect", args.monitor_start_on_connect),
            ("--monitor-wait", args.monitor_wait),
        ]
    for flag, used in given:
        if used:
            raise UsageError(f"{flag} is an option of the live monitor; give --monitor too")


def _serve(hub: Hub, args: argparse.Namespace) -> MonitorServer:
    """Start the monitor's server for ``hub`` and print its URL on a line of its own."""
    from .monitor import start_server

    server = start_server(hub, args.monitor_host, args.monitor_port)
    _say(server.url)
    return server


def _wait_for_a_signal(message: str) -> None:
    """Say ``message`` (stderr), then block until SIGINT, SIGTERM or SIGHUP while the monitor
    serves; outside a run's handling. The handlers are in place before the message is out, so a
    signal sent once it is seen always ends the wait."""
    forever = threading.Event()
    try:
        with STOP.handling(immediate=True):
            print(message, file=sys.stderr, flush=True)
            while True:
                forever.wait(1.0)
    except (Stopped, KeyboardInterrupt):
        pass


class _LiveMonitor:
    """The live monitor of one ``hrc run --monitor``: its hub, the runner's hooks, its server."""

    def __init__(self) -> None:
        self.hub: Hub | None = None
        self.watcher: LiveWatcher | None = None
        self.server: MonitorServer | None = None

    def open(self, tree: TreeSpec, world: World, args: argparse.Namespace) -> None:
        from .monitor import LiveWatcher, live_hub

        self.hub = live_hub(tree, world)
        self.watcher = LiveWatcher(self.hub, speed=args.monitor_speed)
        self.server = _serve(self.hub, args)

    def hooks(self) -> dict[str, Any]:
        """The runner's ``on_event`` and ``on_tick``, or nothing without a monitor."""
        if self.watcher is None:
            return {}
        return {"on_event": self.watcher.on_event, "on_tick": self.watcher.on_tick}

    def wait_for_a_page(self) -> None:
        """Block until a page has connected, or a signal came (the run then stops before it starts)."""
        if self.hub is None or self.server is None:
            return
        print(f"hrc: the run starts once a page has opened {self.server.url}", file=sys.stderr)
        while not self.hub.connected.wait(0.2) and STOP.requested is None:
            pass

    def finish(self) -> None:
        """The run has ended: the pages are told; the renderer is released on this thread."""
        if self.hub is not None:
            self.hub.finish()
        if self.watcher is not None:
            self.watcher.close()

    def close(self) -> None:
        self.finish()
        if self.server is not None:
            self.server.close()
            self.server = None


#: The most diagnostics printed of one error: a file of 100,000 bad nodes is told in a screen.
MAX_DIAGNOSTICS_SHOWN = 100


def _print_diagnostics(exc: LocatedError) -> None:
    for diagnostic in exc.diagnostics[:MAX_DIAGNOSTICS_SHOWN]:
        print(printable(str(diagnostic)), file=sys.stderr)
    n = len(exc.diagnostics)
    if n > MAX_DIAGNOSTICS_SHOWN:
        print(f"... and {n - MAX_DIAGNOSTICS_SHOWN} more", file=sys.stderr)
    print(f"{n} error{'s' if n != 1 else ''}", file=sys.stderr)


def _write_text(path: str | None, text: str) -> None:
    if path is None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
        return
    write_text(path, text if text.endswith("\n") else text + "\n", dash=True)


def _episode_line(result: EpisodeResult) -> str:
    line = (
        f"episode {result.episode}: {result.status} after {result.sim_time_s:.2f} s simulated"
        f" ({result.ticks} ticks, {result.wall_time_s * 1000:.1f} ms wall)"
    )
    if result.stop_reason != "finished":
        line += f" [{result.stop_reason}]"
    elif result.failed_node is not None:
        line += f" — {result.failed_node} failed: {result.failure_reason or 'no reason given'}"
        if result.failure_message and result.failure_message != result.failure_reason:
            line += f" ({result.failure_message})"
    if result.error:
        line += f"\n  error: {result.error}"
    return line


def _say(line: str) -> None:
    """Print a progress line; a terminal that is gone (SIGHUP: EIO) never stops the run or its report."""
    try:
        print(printable(line), flush=True)
    except BrokenPipeError:  # `hrc run | head`: the reader has had enough (main exits 0)
        raise
    except OSError:
        pass


class RunProgress:
    """The bars of ``hrc run`` on stderr (tqdm): the episodes done, with several, and the video's
    frames and simulated seconds, with ``--video``. A bar draws only when its file is a terminal
    (tqdm's ``disable=None``), so logs, pipes and CI output get none of it; ``options`` go to
    tqdm (a test gives ``file=io.StringIO(), disable=False``)::

        progress = RunProgress(episodes=3, video=True)
        progress.frame(0.033)                 # after each video frame: its simulated time
        progress.say("episode 0: SUCCESS ...")  # a line on stdout, above the bars
        progress.episode_done()
        progress.close()
    """

    def __init__(self, episodes: int, video: bool, **options: Any):
        common: dict[str, Any] = {"file": sys.stderr, "disable": None, "leave": False, "dynamic_ncols": True}
        common.update(options)
        self.frames = 0
        self.episodes = (
            tqdm(total=episodes, desc="episodes", unit=" episodes", **common) if episodes > 1 else None
        )
        self.video = (
            tqdm(
                desc="video",
                unit=" frames",
                bar_format="{desc}: {n_fmt}{unit}{postfix} [{elapsed}, {rate_fmt}]",
                **common,
            )
            if video
            else None
        )

    def frame(self, time_s: float) -> None:
        """A video frame of simulated time ``time_s`` was rendered."""
        self.frames += 1
        if self.video is not None:
            self.video.set_postfix_str(f"{time_s:.2f} s simulated", refresh=False)
            self.video.update(1)

    def episode_done(self) -> None:
        if self.episodes is not None:
            self.episodes.update(1)

    def say(self, line: str) -> None:
        """Print a line on stdout, the bars cleared first and drawn again below it."""
        with tqdm.external_write_mode(file=sys.stdout):
            _say(line)

    def close(self) -> None:
        for bar in (self.video, self.episodes):
            if bar is not None:
                bar.close()


def _world_for(tree: TreeSpec, args: argparse.Namespace, progress: RunProgress) -> World:
    """The world a run happens in: the tree's scene (or --scene) in MuJoCo, else a plain clock."""
    scene = args.scene or tree.scene
    if args.camera != "overview" and not args.video:
        raise UsageError("--camera picks the camera of a --video; give --video FILE.mp4 too")
    for flag, value in (
        ("--video-quality", args.video_quality),
        ("--video-size", args.video_size),
        ("--video-fps", args.video_fps),
    ):
        if value is not None and not args.video:
            raise UsageError(f"{flag} is a setting of a --video; give --video FILE.mp4 too")
    if scene is None:
        for flag, value in (("--video", args.video), ("--viewer", args.viewer), ("--robot", args.robot)):
            if value:
                raise UsageError(f"{flag} needs a scene: the tree has no 'scene:' (give one with --scene)")
        return MemoryWorld(args.period)
    try:
        options = {"robot": args.robot} if args.robot else {}
        world = open_world(scene, physics=args.physics, control_period_s=args.period, **options)
    except WorldError as exc:
        raise UsageError(f"cannot open scene '{scene}': {exc}") from None
    if not (args.video or args.viewer):
        return world
    if not isinstance(world, WatchableWorld):
        world.close()
        raise UsageError(f"the world of scene '{scene}' ({type(world).__name__}) has no video or viewer")
    try:
        if args.video:
            if not args.video.endswith(".mp4"):
                raise UsageError(f"--video writes an mp4 file, got {args.video!r}")
            world.record_video(
                args.video,
                fps=args.video_fps or 30,
                camera=args.camera,
                quality=args.video_quality or "default",
                size=args.video_size or (640, 480),
                on_frame=progress.frame,
            )
        if args.viewer:
            world.open_viewer()
    except HrcError as exc:  # the world says why it cannot record or show
        world.close()
        raise UsageError(str(exc)) from None
    return world


def cmd_run(args: argparse.Namespace) -> int:
    """``hrc run``, with SIGINT, SIGTERM and SIGHUP deferred but in the tick loop: a signal at any
    moment halts the tree or stops the run before its next episode, and the report is written.
    With ``--monitor-wait`` the monitor then serves on until a signal, and the run's code is kept."""
    monitor = _LiveMonitor()
    try:
        with STOP.handling(immediate=False):
            code = _run(args, monitor)
            stopped = STOP.requested is not None
            code = STOP.requested.exit_code if STOP.requested is not None else code
        if monitor.server is not None and args.monitor_wait and not stopped:
            url = monitor.server.url
            _wait_for_a_signal(f"hrc: the run has ended; the monitor serves on at {url} until Ctrl-C")
        return code
    finally:
        monitor.close()


def _run(args: argparse.Namespace, monitor: _LiveMonitor) -> int:
    _check_monitor_options(args, run=True)
    overrides = _parse_set(args.set)
    tree = load_tree(args.tree, blackboard_keys=overrides, allow_outside=args.allow_include_outside)
    if tree.root is None:
        raise UsageError(f"{tree.file} has no 'root': it is a file of subtrees, to be included")
    _check_set_keys(tree, overrides)
    for option, path in (("--log", args.log), ("--report", args.report)):
        if path is not None and (not path or path.endswith(("/", os.sep))):
            raise UsageError(f"{option} needs a file name, got {path!r}")
        if path is not None and not Path(path).parent.exists():
            raise UsageError(f"cannot write {path}: folder {Path(path).parent} does not exist")
    if args.report is not None:  # a report that cannot be written is refused before the run, not after
        writable_target(args.report, "report")
    progress = RunProgress(args.episodes, video=bool(args.video), **({"disable": True} if args.quiet else {}))

    def on_episode(result: EpisodeResult) -> None:
        progress.episode_done()
        if not args.quiet:
            progress.say(_episode_line(result))

    log_stream = None
    log_closed_error: str | None = None
    try:
        if args.log is not None:
            log_stream = open_stream(args.log, "log")
        world = _world_for(tree, args, progress)
        if args.monitor:
            monitor.open(tree, world, args)  # prints the page's URL
        runner = Runner(
            tree,
            world=world,
            time_limit_s=args.time_limit,
            log=log_stream,
            blackboard=overrides,
            on_episode=on_episode,
            profile_dir=args.profile_dir,
            provide={PARTICIPANT: open_participant(args.participant)} if args.participant else None,
            **monitor.hooks(),
        )
        if args.monitor_start_on_connect:
            monitor.wait_for_a_page()
        try:
            result = runner.run(args.episodes, args.seed)
        except PolicyStateError as exc:
            raise UsageError(str(exc)) from None
        finally:
            monitor.finish()
    finally:
        progress.close()
        if log_stream is not None:  # a buffered log flushes here: a full disk shows here too
            log_closed_error = close_stream(log_stream)
    if result.log_error is None and log_closed_error is not None:
        result.log_error = log_closed_error
    summary = result.report()["summary"]
    if args.video and not args.quiet:
        (width, height), fps = args.video_size or (640, 480), args.video_fps or 30
        _say(
            f"video {args.video}: {progress.frames} frames, {width}x{height} at {fps} fps,"
            f" {args.video_quality or 'default'} quality"
        )
    _say(
        f"{tree.name}: {summary['succeeded']}/{summary['episodes']} episodes succeeded"
        f" (seed {args.seed}, {summary['sim_time_s']:.2f} s simulated)"
        + (f" — {result.stopped_by}" if result.stopped_by else "")
    )
    report_error: str | None = None
    if args.report is not None:  # written first, so that what follows says whether it is complete
        try:
            write_json_atomic(args.report, result.report())
        except FileError as exc:
            report_error = str(exc)
        except OSError as exc:
            report_error = f"cannot write {args.report}: {exc.strerror}"
    report = f"; the report {args.report} is complete" if args.report is not None and not report_error else ""
    if result.log_error is not None:
        print(
            printable(
                f"hrc: error: cannot write the event log {args.log}: {result.log_error}; logging stopped"
                f" there and the run stopped at the end of that episode ({len(result.episodes)} ran)" + report
            ),
            file=sys.stderr,
        )
    if result.save_error is not None:
        print(
            printable(
                f"hrc: error: {result.save_error}; the run stopped at the end of that episode "
                f"({len(result.episodes)} ran), and {args.profile_dir or 'the profile folder'} keeps "
                "the last set of policies saved whole" + report
            ),
            file=sys.stderr,
        )
    if report_error is not None:  # each output that failed has been said; this one ends it
        raise UsageError(report_error)
    return result.exit_code


def _replay_tree(
    log_file: str, log_tree: str | None, paths: set[str], args: argparse.Namespace
) -> TreeSpec | None:
    """The tree a replayed log ran: ``--tree``, else the shipped tree of the log's name, else None
    (the page draws the tree from the log's node paths)."""
    if args.tree is None and log_tree not in shipped_trees():
        named = f"tree '{log_tree}' is not a shipped tree" if log_tree else "the log names no tree"
        print(
            printable(
                f"hrc: warning: {log_file}: {named}; the page draws it from the log's node paths (nodes"
                " that never ran are missing): give --tree FILE for the whole tree"
            ),
            file=sys.stderr,
        )
        return None
    tree = load_tree(args.tree or str(log_tree), allow_outside=args.allow_include_outside)
    if tree.root is None:
        raise UsageError(f"{tree.file} has no 'root': give the tree the run used with --tree FILE")
    root = "/" + tree.root.label
    if paths and not any(p == root or p.startswith(root + "/") for p in paths):
        under = "/" + min(paths).split("/")[1]
        if args.tree is None:  # the shipped tree of that name has changed since the run
            print(
                printable(
                    f"hrc: warning: {log_file}: its nodes are under '{under}', the shipped {tree.name}'s"
                    f" root is '{root}'; the page draws the tree from the log's node paths: give --tree FILE"
                ),
                file=sys.stderr,
            )
            return None
        raise UsageError(
            f"{log_file} is not a run of {tree.file}: its nodes are under '{under}', the tree's root is"
            f" '{root}'; give the tree the run used with --tree FILE"
        )
    return tree


def cmd_replay(args: argparse.Namespace) -> int:
    """``hrc replay``: check a run's event log, and with ``--monitor`` serve it until a signal."""
    from .monitor import read_log, replay_hub

    _check_monitor_options(args, run=False)
    log = read_log(args.log)
    tree = _replay_tree(log.file, log.tree, log.paths, args)
    if not args.monitor:
        print(
            printable(
                f"{log.file}: {len(log.events)} events, {log.episodes} "
                f"episode{'s' if log.episodes != 1 else ''} of {log.tree or 'an unnamed tree'}; "
                "give --monitor to watch it in a browser"
            )
        )
        return EXIT_OK
    server = _serve(replay_hub(log, tree), args)
    try:
        _wait_for_a_signal("hrc: serving the replay until Ctrl-C")
    finally:
        server.close()
    return EXIT_OK


def cmd_validate(args: argparse.Namespace) -> int:
    status = EXIT_OK
    for file in args.files:
        try:
            tree = load_tree(file, allow_outside=args.allow_include_outside)
        except TreeError as exc:
            _print_diagnostics(exc)
            status = EXIT_INVALID
            continue
        n_nodes = sum(1 for _ in tree.root.walk()) if tree.root is not None else 0
        where = ""
        if tree.scene:  # the scene was read to check the tree against it: say what robot it runs
            lookup = look_up_scene(tree.scene)
            robot = lookup.names.robot if lookup is not None and lookup.names is not None else None
            where = f"; scene {tree.scene}" + (f", robot {robot}" if robot else "")
        print(printable(f"{tree.file}: ok ({n_nodes} nodes, {len(tree.subtrees)} subtrees{where})"))
    return status


def cmd_show(args: argparse.Namespace) -> int:
    from . import export

    tree = load_tree(args.tree, allow_outside=args.allow_include_outside)
    if tree.root is None:
        raise UsageError(f"{tree.file} has no 'root': nothing to show")
    render = {"text": export.to_text, "dot": export.to_dot, "btcpp": export.to_btcpp}[args.format]
    _write_text(args.out, render(tree))
    return EXIT_OK


def cmd_convert(args: argparse.Namespace) -> int:
    """``hrc convert FILE --to yaml|btcpp``: the tree validated, then written in the other format."""
    from . import export

    tree = load_tree(args.tree, allow_outside=args.allow_include_outside)
    render = {"yaml": export.to_yaml, "btcpp": export.to_btcpp}[args.to]
    _write_text(args.out, render(tree))
    return EXIT_OK


def cmd_list(args: argparse.Namespace) -> int:
    registry = Registry.default()
    kinds = policy_kinds()
    if args.json:
        listing = {
            "node_types": [t.describe() for t in registry],
            "sections": [{"key": s.key, "doc": s.doc} for s in registry.sections()],
            "policy_kinds": [kinds[k].describe() for k in sorted(kinds)],
            "problems": registry.problems + problems,
        }
        print(json.dumps(listing, indent=2))
        return EXIT_OK
    for node_type in registry:
        origin = "" if node_type.source == "builtin" else f"  [{node_type.source}]"
        print(f"{node_type.name} ({node_type.kind}){origin}")
        if node_type.doc:
            print(f"    {node_type.doc}")
        for port in node_type.ports:
            default = "" if port.required else f" = {port.default!r}"
            arrow = "->" if port.direction == "out" else "<-"
            print(f"    {arrow} {port.name}: {port.type_name}{default}  {port.doc}".rstrip())
    print("\nsections (top-level keys besides the core's):")
    for section in registry.sections():
        print(f"{section.key}\n    {section.doc}")
    print("\npolicy kinds:")
    for kind in sorted(kinds):
        info = kinds[kind].describe()
        print(f"{kind}\n    {info['doc']}")
        for param in info["params"]:
            print(f"    {param['name']}: {param['type']} = {param['default']!r}  {param['doc']}".rstrip())
    print(f"\nshipped trees: {', '.join(shipped_trees()) or 'none'}")
    for problem in registry.problems:
        print(f"warning: {problem}", file=sys.stderr)
    return EXIT_OK


def cmd_schema(args: argparse.Namespace) -> int:
    from .schema import schema_json

    _write_text(args.out, schema_json())
    return EXIT_OK


class ExperimentProgress:
    """The bar of ``hrc experiment`` on stderr (tqdm), fed the experiment's ``progress(stage,
    fraction)`` calls: ``pre-training:  35%|███▌      | [00:10<00:19]``. Quiet when stderr is not a
    terminal; ``options`` go to tqdm::

        progress = ExperimentProgress()
        run_experiment("erao", out, progress=progress)
        progress.close()
    """

    STEPS = 1000  # the bar's resolution: a fraction is rounded to a thousandth

    def __init__(self, **options: Any):
        settings: dict[str, Any] = {
            "file": sys.stderr,
            "disable": None,
            "leave": True,
            "dynamic_ncols": True,
            "bar_format": "{l_bar}{bar}| [{elapsed}<{remaining}]",
        }
        settings.update(options)
        self.bar = tqdm(total=self.STEPS, **settings)
        self.stage, self.done = "", 0  # kept here: a disabled tqdm keeps no description

    def __call__(self, stage: str, fraction: float) -> None:
        if stage != self.stage:
            self.stage = stage
            self.bar.set_description_str(stage, refresh=False)
        done = round(self.STEPS * max(0.0, min(1.0, fraction)))
        self.bar.update(done - self.done)
        self.done = done

    def close(self) -> None:
        self.bar.close()


def _seed_range(seeds: list[int]) -> str:
    """``0-4`` for five seeds from 0, ``7`` for one."""
    return str(seeds[0]) if len(seeds) == 1 else f"{seeds[0]}-{seeds[-1]}"


def cmd_experiment(args: argparse.Namespace) -> int:
    from .experiments import EXPERIMENTS, run_experiment, summary
    from .experiments.units import Local, Ray, UnitsFailed

    if args.name not in EXPERIMENTS:
        raise UsageError(f"unknown experiment '{args.name}' (experiments: {', '.join(sorted(EXPERIMENTS))})")
    resume = args.resume is not None
    if resume:
        given = [flag for flag, value in (("--quick", args.quick), ("--seeds", args.seeds),
                 ("--participants", args.participants), ("--seed", args.seed or None)) if value]  # fmt: skip
        if given:
            raise UsageError(
                f"--resume takes the run's own settings from {args.resume}/units/run.json; "
                f"leave out {', '.join(given)}"
            )
    backend = Local() if args.ray is None else Ray(args.ray or None)  # a cluster that is not there: now
    out = Path(args.resume if resume else args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {shown(out)} is a file, not a folder")
    if resume and not out.is_dir():
        raise UsageError(f"--resume {shown(out)}: no such folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot create {shown(out)}: {exc.strerror}") from None
    if (out / "figures.json").exists():  # said before the run, while it can still be stopped
        print(
            printable(
                f"hrc: warning: {out / 'figures.json'} of an earlier run is replaced when this one ends "
                "(and the plots beside it); give another --out to keep it"
            ),
            file=sys.stderr,
        )
    stopped: Stopped | None = None
    progress = ExperimentProgress()
    try:
        with STOP.handling(immediate=True):  # each run closes its episode, then the experiment stops
            figures = run_experiment(
                args.name,
                out,
                quick=args.quick,
                seed=args.seed,
                progress=progress,
                seeds=args.seeds,
                participants=args.participants,
                backend=backend,
                resume=resume,
            )
    except Stopped as stop:
        stopped = stop
    except UnitsFailed as failed:
        progress.close()
        return _units_failed(failed, f"experiment {args.name}", f"hrc experiment {args.name} --resume {out}")
    finally:
        progress.close()
    if stopped is not None:
        kept = len(list((out / "units").glob("*.json"))) - 1 if (out / "units").is_dir() else 0
        print(
            printable(
                f"hrc: experiment {args.name} {stopped.reason} ({stopped.signal_name}); "
                f"{max(0, kept)} finished unit(s) kept in {out / 'units'}: "
                f"'hrc experiment {args.name} --resume {out}' runs the rest"
            ),
            file=sys.stderr,
        )
        return stopped.exit_code
    seeds = figures.get("seeds") or [args.seed]
    runner = figures.get("runner", {})
    resumed = f", {runner['resumed']} of {runner['units']} units resumed" if runner.get("resumed") else ""
    print(
        printable(
            f"{args.name} ({figures.get('mode', 'quick' if args.quick else 'full')}, "
            f"seeds {_seed_range(seeds)}{resumed}): figures in {out}"
        )
    )
    for line in summary(args.name, figures):
        print(line)
    return EXIT_OK


COMMANDS = {
    "run": cmd_run,
    "replay": cmd_replay,
    "validate": cmd_validate,
    "show": cmd_show,
    "convert": cmd_convert,
    "list": cmd_list,
    "schema": cmd_schema,
    "experiment": cmd_experiment,
    "sweep": cmd_sweep,
}


def main(argv: Sequence[str] | None = None, early: Sequence[int] = ()) -> int:
    """Entry point of ``hrc``; returns the exit code. SIGINT, SIGTERM and SIGHUP are handled for
    the whole command (:data:`STOP`): a signal stops it with the signal's exit code, and a second
    one while it stops changes nothing. ``early``: the signals that came before (while ``hrc``
    was importing, see ``hrc.__main__``; read once the handlers are in place), which stop it
    before anything starts."""
    with STOP.handling(immediate=True):
        try:
            if early:
                raise Stopped(early[0])
            return _command(argv)
        except Stopped as stop:  # after the command's own handling: it had ended
            print(f"hrc: {stop.reason} ({stop.signal_name})", file=sys.stderr)
            return stop.exit_code
        finally:
            STOP.immediate = False  # from here on a signal is recorded, never raised


def _command(argv: Sequence[str] | None) -> int:
    _print_warnings()
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_INVALID
    try:
        return COMMANDS[args.command](args)
    except LocatedError as exc:
        _print_diagnostics(exc)
        return EXIT_INVALID
    except InputError as exc:
        print(printable(f"hrc: error: {exc}"), file=sys.stderr)
        return EXIT_INVALID
    except HrcError as exc:  # a failure that is not bad input (none is expected to get here)
        print(printable(f"hrc: error: {exc}"), file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt:
        print("hrc: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Stopped as stop:  # a signal outside a run's episodes, in code that stops at once
        print(f"hrc: {stop.reason} ({stop.signal_name})", file=sys.stderr)
        return stop.exit_code
    except BrokenPipeError:  # `hrc show ... | head`
        return EXIT_OK
