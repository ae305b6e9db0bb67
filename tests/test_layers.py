"""The import contract: every module of hrc belongs to one layer and imports only the layers below it.

The layers are written down in docs/architecture.md; this test is the same table as code. It reads
the import graph with grimp, which sees every import statement, at the top of a module or inside a
function alike, so a cycle cannot hide behind an import in a function body.
"""

from __future__ import annotations

import grimp
import pytest

#: Module prefix -> layer; a module belongs to the layer of its longest matching prefix.
LAYER_OF = {
    "hrc.errors": "kernel",
    "hrc.source": "kernel",
    "hrc.files": "kernel",
    "hrc.policies": "policies",
    "hrc.skills.motion": "motion",
    "hrc.scenes": "scenes",
    "hrc.orchestrator": "core",
    "hrc.skills": "skills",
    "hrc.orchestrator.hri": "hri",
    "hrc": "apps",
    "hrc.__main__": "apps",
    "hrc.orchestrator.cli": "apps",
    "hrc.orchestrator.experiments": "apps",
    "hrc.orchestrator.monitor": "apps",
}

#: Layer -> the layers it may import (its own included).
MAY_IMPORT = {
    "kernel": {"kernel"},
    "policies": {"policies", "kernel"},
    "motion": {"motion", "kernel"},
    "scenes": {"scenes", "motion", "kernel"},
    "core": {"core", "kernel"},
    "skills": {"skills", "core", "motion", "kernel"},
    "hri": {"hri", "core", "policies", "kernel"},
    "apps": {"apps", "hri", "skills", "core", "scenes", "motion", "policies", "kernel"},
}

#: Third-party packages a layer must not import (the simulator and the motion libraries stay out of
#: the tree core, the learners and the HRI layer; plotting stays in the apps).
FORBIDDEN_PACKAGES = {
    "kernel": {"numpy", "py_trees", "mujoco", "mink", "ruckig", "pinocchio", "matplotlib"},
    "policies": {"py_trees", "mujoco", "mink", "ruckig", "pinocchio", "matplotlib"},
    "motion": {"py_trees", "matplotlib"},
    "scenes": {"py_trees", "mink", "ruckig", "pinocchio", "matplotlib"},
    "core": {"mujoco", "mink", "ruckig", "pinocchio", "matplotlib"},
    "skills": {"mujoco", "mink", "ruckig", "pinocchio", "matplotlib"},
    "hri": {"mujoco", "mink", "ruckig", "pinocchio", "matplotlib"},
    "apps": set(),
}


def layer_of(module: str) -> str:
    prefixes = [p for p in LAYER_OF if module == p or module.startswith(p + ".")]
    return LAYER_OF[max(prefixes, key=len)]


@pytest.fixture(scope="module")
def graph() -> grimp.ImportGraph:
    return grimp.build_graph("hrc", include_external_packages=True)


def test_every_import_points_down_the_layers(graph):
    wrong = []
    for module in sorted(m for m in graph.modules if m.startswith("hrc")):
        layer = layer_of(module)
        for imported in sorted(graph.find_modules_directly_imported_by(module)):
            if imported.startswith("hrc"):
                if layer_of(imported) not in MAY_IMPORT[layer]:
                    lines = graph.get_import_details(importer=module, imported=imported)
                    where = ", ".join(f"line {d['line_number']}" for d in lines)
                    wrong.append(f"{module} ({layer}) imports {imported} ({layer_of(imported)}) at {where}")
            elif imported.split(".")[0] in FORBIDDEN_PACKAGES[layer]:
                wrong.append(f"{module} ({layer}) imports {imported}")
    assert not wrong, "imports against the layers (docs/architecture.md):\n" + "\n".join(wrong)


def test_the_layers_form_a_stack_without_cycles():
    # the table itself: no two layers may import each other, directly or round a circle
    order: list[str] = []
    remaining = {layer: set(below) - {layer} for layer, below in MAY_IMPORT.items()}
    while remaining:
        ready = sorted(layer for layer, below in remaining.items() if below <= set(order))
        assert ready, f"the layers {sorted(remaining)} import each other in a circle"
        order += ready
        for layer in ready:
            del remaining[layer]
    assert order[0] == "kernel" and order[-1] == "apps"


def test_within_a_layer_no_two_packages_import_each_other(graph):
    packages = sorted({m.rsplit(".", 1)[0] for m in graph.modules if m.startswith("hrc.")})
    cycles = []
    for a in packages:
        for b in packages:
            unrelated = not b.startswith(a + ".") and not a.startswith(b + ".")
            if a < b and unrelated and layer_of(a) == layer_of(b):
                if graph.chain_exists(a, b, as_packages=True) and graph.chain_exists(b, a, as_packages=True):
                    cycles.append(f"{a} <-> {b}")
    assert not cycles, "packages that import each other: " + ", ".join(cycles)


#: Imports that may stand inside a function: optional or heavy third-party modules, loaded when
#: the feature that needs them is used (a video, a viewer window, plots).
LAZY_THIRD_PARTY = {"imageio", "imageio.v2", "mujoco.viewer", "matplotlib", "matplotlib.figure", "trimesh"}


def test_no_import_inside_a_function_outside_the_apps():
    # the apps load the heavy commands' modules when the command runs; anywhere else an import in
    # a function would hide a dependency (or a cycle) from the reader and from this contract
    import ast
    import importlib.util

    wrong = []
    for module in sorted(m for m in grimp.build_graph("hrc").modules):
        spec = importlib.util.find_spec(module)
        if spec is None or spec.origin is None or not spec.origin.endswith(".py"):
            continue
        tree = ast.parse(open(spec.origin, encoding="utf-8").read())
        for func in ast.walk(tree):
            if not isinstance(func, ast.FunctionDef | ast.AsyncFunctionDef):
                continue
            for node in ast.walk(func):
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom):
                    names = ["." * node.level + (node.module or "")]
                else:
                    continue
                for name in names:
                    if name in LAZY_THIRD_PARTY or layer_of(module) == "apps":
                        continue
                    wrong.append(f"{module}:{node.lineno} imports {name} inside {func.name}()")
    assert not wrong, "imports inside functions:\n" + "\n".join(wrong)
