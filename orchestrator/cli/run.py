"""``hrc run``: a tree's episodes headless (or in a video, a viewer, the live monitor), with the
summary, the event log and the report::

    hrc run trees/assembly_demo.yaml --episodes 3 --seed 7 --log events.jsonl --report report.json

SIGINT, SIGTERM and SIGHUP halt the tree (or stop the run before its next episode): the episode
is closed in the log, the report still written, and the exit code is the signal's.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hrc.errors import FileError, HrcError, TreeError, UsageError, did_you_mean, escape, printable, shown
from hrc.files import close_stream, open_stream, writable_target
from hrc.policies.store import PolicyStateError
from hrc.source import load_yaml_text

from ..hri.participant import PARTICIPANT
from ..needs import unmet_needs
from ..ports import parse_key
from ..registry import Registry
from ..runner import DEFAULT_TIME_LIMIT_S, EpisodeResult, Runner, write_json_atomic
from ..spec import TreeSpec
from ..stopping import STOP
from ..treefile import load_tree
from ..validation import blackboard_keys
from ..world import MemoryWorld, WatchableWorld, World, WorldError, open_world
from .common import say
from .monitor_options import LiveMonitor, check_monitor_options, wait_for_a_signal
from .progress import RunProgress


def parse_set(items: Sequence[str]) -> dict[str, Any]:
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
    monitor = LiveMonitor()
    try:
        with STOP.handling(immediate=False):
            code = _run(args, monitor)
            stopped = STOP.requested is not None
            code = STOP.requested.exit_code if STOP.requested is not None else code
        if monitor.server is not None and args.monitor_wait and not stopped:
            url = monitor.server.url
            wait_for_a_signal(f"hrc: the run has ended; the monitor serves on at {url} until Ctrl-C")
        return code
    finally:
        monitor.close()


def _run(args: argparse.Namespace, monitor: LiveMonitor) -> int:
    check_monitor_options(args, run=True)
    overrides = parse_set(args.set)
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
        unmet = unmet_needs(tree, world)
        if unmet:  # a tree with skills and no scene: refused at its nodes' lines, before it runs
            world.close()
            raise TreeError(unmet)
        if args.monitor:
            monitor.open(tree, world, args)  # prints the page's URL
        runner = Runner(
            tree,
            world=world,
            time_limit_s=DEFAULT_TIME_LIMIT_S if args.time_limit is None else args.time_limit,
            log=log_stream,
            blackboard=overrides,
            on_episode=on_episode,
            profile_dir=args.profile_dir,
            provide={PARTICIPANT: monitor.participant(args.participant)} if args.participant else None,
            **monitor.hooks(),
        )
        if monitor.waits_for_a_page(args):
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
        say(
            f"video {args.video}: {progress.frames} frames, {width}x{height} at {fps} fps,"
            f" {args.video_quality or 'default'} quality"
        )
    say(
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
    if result.policy_error is not None:  # a learner refused its data: bad input, exit 2
        print(
            printable(
                f"hrc: error: {result.policy_error}; the run stopped at the end of that episode "
                f"({len(result.episodes)} ran)" + report
            ),
            file=sys.stderr,
        )
    if report_error is not None:  # each output that failed has been said; this one ends it
        raise UsageError(report_error)
    return result.exit_code
