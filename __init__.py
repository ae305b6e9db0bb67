"""hrc: behaviour trees in YAML for human-robot collaborative assembly.

The repository's top-level folders are this package's subpackages (``pyproject.toml`` maps
them): :mod:`hrc.orchestrator` (the tree core, the HRI nodes, the CLI and experiments),
:mod:`hrc.skills` (robot skills and the motion stack), :mod:`hrc.policies` (the learners),
:mod:`hrc.scenes` (MJCF scenes and the MuJoCo world) and ``hrc.trees`` (the shipped trees).
Installing hrc-orchestrator adds this one top-level import name.

The Python API in a few lines::

    from hrc import load_tree, run

    tree = load_tree("trees/assembly_demo.yaml")    # validates; raises TreeError
    result = run(tree, episodes=3, seed=1)          # headless, on the simulated clock
    assert result.ok, result.report()["summary"]
"""

import os

# Without a display MuJoCo renders offscreen through EGL; MUJOCO_GL is read when mujoco is first
# imported, and every module that imports it is under this package, so it is chosen here.
if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"

from typing import TYPE_CHECKING, Any

from .errors import HrcError, InputError, TreeError

if TYPE_CHECKING:
    from .orchestrator import Context, Node, RunResult, TreeSpec, load_tree, load_tree_text, run

__version__ = "0.1.0"

#: Names re-exported from :mod:`hrc.orchestrator`, imported on first use, so that importing a
#: lower layer (``hrc.policies``, ``hrc.skills.motion``) does not load the tree core.
_FROM_ORCHESTRATOR = ("Context", "Node", "RunResult", "TreeSpec", "load_tree", "load_tree_text", "run")


def __getattr__(name: str) -> Any:
    if name in _FROM_ORCHESTRATOR:
        from . import orchestrator

        return getattr(orchestrator, name)
    raise AttributeError(f"module 'hrc' has no attribute {name!r}")


__all__ = [
    "Context",
    "HrcError",
    "InputError",
    "Node",
    "RunResult",
    "TreeError",
    "TreeSpec",
    "__version__",
    "load_tree",
    "load_tree_text",
    "run",
]
