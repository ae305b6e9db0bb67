"""What a tree's nodes need of the world it runs in, checked before the run starts.

A node type says which world protocols it needs (``needs_world``: a skill needs a robot world,
``face`` a world with a face, ...). ``hrc run`` refuses a tree whose nodes need what the world
it got does not offer — a tree with skills and no scene, most often — at each such node's line
and with the fix in the tree file's own terms (a BT.CPP XML file takes its scene from ``<hrc>``
or a sidecar ``TREE.hrc.yaml``); ``hrc validate`` warns about a tree without a scene::

    problems = unmet_needs(tree, MemoryWorld())   # [Diagnostic(t.yaml:4:5, "'pick' needs ...")]

Only the nodes the tree runs are looked at: its root and the subtrees it instantiates.
"""

from __future__ import annotations

from hrc.errors import Diagnostic

from .registry import Registry
from .spec import NodeSpec, TreeSpec

#: Nodes named at most, in one check (the rest are counted).
MAX_NAMED = 5


def scene_fix(tree_file: str) -> str:
    """How to give the tree at ``tree_file`` a scene, in its format's terms."""
    if tree_file.endswith(".xml"):
        stem = tree_file[: -len(".xml")]
        return (
            f'give {tree_file} a scene: <hrc version="1">scene: NAME</hrc> inside its <root>, or a '
            f"sidecar {stem}.hrc.yaml beside it with 'scene: NAME' (an editor that saves the file "
            "without <hrc> drops the scene)"
        )
    return "give the tree a 'scene:'"


def _run_nodes(tree: TreeSpec) -> list[NodeSpec]:
    """The node specs the tree runs: its root's, and those of every subtree it instantiates."""
    found: list[NodeSpec] = []
    seen: set[str] = set()
    stack = [tree.root] if tree.root is not None else []
    while stack:
        for spec in stack.pop().walk():
            found.append(spec)
            definition = tree.subtrees.get(spec.type)
            if definition is not None and definition.root is not None and spec.type not in seen:
                seen.add(spec.type)
                stack.append(definition.root)
    return found


def unmet_needs(
    tree: TreeSpec, world: object, registry: Registry | None = None, severity: str = "error"
) -> list[Diagnostic]:
    """A diagnostic at each node of ``tree`` whose type needs a protocol ``world`` lacks."""
    registry = registry or Registry.default()
    problems: list[Diagnostic] = []
    unmet = 0
    for spec in _run_nodes(tree):
        node_type = registry.get(spec.type)
        if node_type is None or not node_type.needs_world:
            continue
        missing = [protocol.__name__ for protocol in node_type.needs_world if not isinstance(world, protocol)]
        if not missing:
            continue
        unmet += 1
        if len(problems) >= MAX_NAMED:
            continue
        what = "a scene" if tree.scene is None else f"a world with {', '.join(missing)}"
        message = (
            f"'{spec.type}' needs {what} ({', '.join(missing)}), and the world here is {type(world).__name__}"
        )
        hint = scene_fix(tree.file) + ", or run it with --scene NAME" if tree.scene is None else None
        problems.append(Diagnostic(spec.loc, message, hint, severity=severity))
    if unmet > len(problems) and problems:
        last = problems[-1]
        more = unmet - len(problems)
        problems[-1] = Diagnostic(
            last.location,
            last.message + f" (and {more} more such node{'s' if more > 1 else ''})",
            last.hint,
            severity=severity,
        )
    return problems
