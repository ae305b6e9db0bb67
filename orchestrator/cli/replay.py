"""``hrc replay``: a run's event log (``hrc run --log``) checked, and with ``--monitor`` served
in the live monitor with a timeline to scrub, until Ctrl-C::

    hrc replay events.jsonl                   # what the log holds
    hrc replay events.jsonl --monitor         # watch it in a browser (prints the URL)
    hrc replay events.jsonl --monitor --tree trees/my_tree.yaml
"""

from __future__ import annotations

import argparse
import sys

from hrc.errors import UsageError, printable

from ..spec import TreeSpec
from ..treefile import load_tree, shipped_trees
from .common import EXIT_OK
from .monitor_options import check_monitor_options, serve, wait_for_a_signal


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
    from ..monitor import read_log, replay_hub

    check_monitor_options(args, run=False)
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
    server = serve(replay_hub(log, tree), args)
    try:
        wait_for_a_signal("hrc: serving the replay until Ctrl-C")
    finally:
        server.close()
    return EXIT_OK
