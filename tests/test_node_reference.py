"""docs/nodes.md documents every port of every node type hrc ships, as the registry declares it."""

from __future__ import annotations

import os
from pathlib import Path

from hrc.orchestrator import Registry
from hrc.orchestrator.reference import node_reference, shipped

PAGE = Path(__file__).resolve().parents[1] / "docs" / "nodes.md"


def test_every_shipped_node_type_and_port_says_what_it_is():
    undocumented = [t.name for t in shipped(Registry.default()) if not t.doc.strip()]
    undocumented += [
        f"{t.name}.{p.name}" for t in shipped(Registry.default()) for p in t.ports if not p.doc.strip()
    ]
    assert not undocumented, f"node types and ports without a doc string: {undocumented}"


def test_the_node_reference_page_is_the_registry():
    text = node_reference(shipped(Registry.default()))
    if os.environ.get("HRC_SAVE_DOCS"):
        PAGE.write_text(text, encoding="utf-8")
    assert PAGE.read_text(encoding="utf-8") == text, (
        "docs/nodes.md differs from the registry: HRC_SAVE_DOCS=1 pytest tests/test_node_reference.py"
    )


def test_a_plug_ins_node_types_are_not_in_the_page():
    registry = Registry.default().copy()

    class Beep:  # a plug-in's leaf
        type_name = "beep_for_the_reference_test"
        ports = ()

    registry.register(Beep, "someone-elses-package (pkg:Beep)")
    assert "beep_for_the_reference_test" not in node_reference(shipped(registry))
    assert "`pick`" in node_reference(shipped(registry))
