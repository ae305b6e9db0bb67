"""The commands on tree files that run nothing: ``hrc validate``, ``show``, ``convert``, ``list``
and ``schema``::

    hrc validate trees/*.yaml            # FILE:LINE:COL: error: ... ; exit code 2 on any problem
    hrc show trees/assembly_demo.yaml --format btcpp > demo.xml    # open it in Groot2
    hrc convert demo.xml --to yaml --out demo.yaml
    hrc list --json
    hrc schema --out hrc-tree.schema.json
"""

from __future__ import annotations

import argparse
import json
import sys

from hrc.errors import TreeError, UsageError, printable
from hrc.policies.registry import policy_kinds, problems

from ..needs import unmet_needs
from ..registry import Registry
from ..scene_names import look_up_scene
from ..treefile import load_tree, shipped_trees
from ..world import MemoryWorld
from .common import EXIT_INVALID, EXIT_OK, print_diagnostics, write_out


def cmd_validate(args: argparse.Namespace) -> int:
    status = EXIT_OK
    for file in args.files:
        try:
            tree = load_tree(file, allow_outside=args.allow_include_outside)
        except TreeError as exc:
            print_diagnostics(exc)
            status = EXIT_INVALID
            continue
        n_nodes = sum(1 for _ in tree.root.walk()) if tree.root is not None else 0
        if not tree.scene:  # valid, and still it cannot run as it is: say so, at the nodes' lines
            for warning in unmet_needs(tree, MemoryWorld(), severity="warning"):
                print(printable(str(warning)), file=sys.stderr)
        where = ""
        if tree.scene:  # the scene was read to check the tree against it: say what robot it runs
            lookup = look_up_scene(tree.scene)
            robot = lookup.names.robot if lookup is not None and lookup.names is not None else None
            where = f"; scene {tree.scene}" + (f", robot {robot}" if robot else "")
        print(printable(f"{tree.file}: ok ({n_nodes} nodes, {len(tree.subtrees)} subtrees{where})"))
    return status


def cmd_show(args: argparse.Namespace) -> int:
    from .. import export

    tree = load_tree(args.tree, allow_outside=args.allow_include_outside)
    if tree.root is None:
        raise UsageError(f"{tree.file} has no 'root': nothing to show")
    render = {"text": export.to_text, "dot": export.to_dot, "btcpp": export.to_btcpp}[args.format]
    write_out(args.out, render(tree))
    return EXIT_OK


def cmd_convert(args: argparse.Namespace) -> int:
    """``hrc convert FILE --to yaml|btcpp``: the tree validated, then written in the other format."""
    from .. import export

    if args.sidecar and (args.to != "btcpp" or not args.out or args.out == "-"):
        raise UsageError(
            "--sidecar writes FILE.hrc.yaml beside --out FILE.xml: give --to btcpp and --out FILE"
        )
    tree = load_tree(args.tree, allow_outside=args.allow_include_outside)
    if args.sidecar:
        from ..btcpp.reader import sidecar_path
        from ..btcpp.writer import sections_yaml, to_btcpp

        xml = to_btcpp(tree, sidecar=True)
        # the sidecar first: the XML, once written without <hrc>, needs it
        write_out(str(sidecar_path(args.out)), sections_yaml(tree, block=True) or "{}\n")
        write_out(args.out, xml)
        return EXIT_OK
    render = {"yaml": export.to_yaml, "btcpp": export.to_btcpp}[args.to]
    write_out(args.out, render(tree))
    if args.to == "btcpp" and args.out and args.out != "-":
        from ..btcpp.reader import sidecar_path

        old = sidecar_path(args.out)
        if old.exists():  # left by an earlier --sidecar: the file now has <hrc> too, which hrc refuses
            sys.stderr.write(
                f"hrc: warning: {printable(str(old))} beside it gives the sections too, which hrc "
                "refuses: remove it, or convert with --sidecar\n"
            )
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
    from ..schema import schema_json

    write_out(args.out, schema_json())
    return EXIT_OK
