"""How long validating a BT.CPP XML file takes per megabyte, for the two shapes that once took
quadratic time (issue 24): one element with very many attributes, and very many unknown nodes.

Each shape is generated at two sizes (full: 0.25 and 1 MB, just under the reader's 1 MB cap;
quick: 0.05 and 0.1 MB) and validated as ``hrc validate`` does (every file is refused: each
attribute and each node is an error). Figures:

- ``xml_validate_s_per_mb``: the larger of the two shapes' seconds per MB at the larger size;
- ``xml_validate_s_per_mb_attributes`` / ``_nodes``: each shape's, at the larger size;
- ``xml_validate_linearity_attributes`` / ``_nodes``: seconds per MB at the larger size over the
  same at the smaller one (about 1 for a reader linear in its input, about 4 for a quadratic one).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from hrc.errors import TreeError
from hrc.orchestrator.treefile import load_tree

HEAD = '<root BTCPP_format="4"><BehaviorTree ID="t"><Sequence>'
TAIL = "</Sequence></BehaviorTree></root>"


def _attributes(size: int) -> str:
    """One ``<Sleep>`` with as many attributes as make ``size`` bytes."""
    opening = '<Sleep msec="1"'
    n = (size - len(HEAD) - len(TAIL) - len(opening) - 2) // len(' a0000000="v"')
    return HEAD + opening + "".join(f' a{i:07d}="v"' for i in range(n)) + "/>" + TAIL


def _nodes(size: int) -> str:
    """As many unknown nodes as make ``size`` bytes."""
    return HEAD + "<Mystery/>" * ((size - len(HEAD) - len(TAIL)) // 10) + TAIL


def _seconds(text: str, folder: Path) -> float:
    assert len(text.encode()) < 1_000_000, "the reader refuses a file over its cap unread"
    path = folder / "t.xml"
    path.write_text(text, encoding="utf-8")
    start = time.perf_counter()
    try:
        load_tree(str(path))
    except TreeError:
        pass  # refused, as expected: every attribute or node is an error
    return time.perf_counter() - start


def measure(quick: bool) -> dict[str, float | int]:
    small, large = (50_000, 100_000) if quick else (250_000, 990_000)
    out: dict[str, float | int] = {}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        _seconds(_nodes(1000), folder)  # the registry's first load is not the reader's time
        for name, make in (("attributes", _attributes), ("nodes", _nodes)):
            per_mb = {}
            for size in (small, large):
                text = make(size)
                per_mb[size] = _seconds(text, folder) / (len(text.encode()) / 1e6)
            out[f"xml_validate_s_per_mb_{name}"] = round(per_mb[large], 4)
            out[f"xml_validate_linearity_{name}"] = round(per_mb[large] / per_mb[small], 3)
    out["xml_validate_s_per_mb"] = max(
        out["xml_validate_s_per_mb_attributes"], out["xml_validate_s_per_mb_nodes"]
    )
    return out
