"""The complete minimal participant model of docs/participants.md runs as the page shows it."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

DOC = Path(__file__).resolve().parents[1] / "docs" / "participants.md"


def test_the_minimal_participant_of_the_docs_asks_and_reacts_as_it_should():
    (block,) = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)
    namespace: dict = {"__name__": "docs_participants_example"}
    exec(compile(block, str(DOC), "exec"), namespace)  # the page's own assertions run here
    hurried = namespace["Hurried"]
    # and its profile check names the line of a bad value
    from hrc.errors import TreeError
    from hrc.source import load_yaml_text

    with pytest.raises(TreeError, match=r"p.yaml:2:14: error: speed_limit must be > 0 m/s, got -1"):
        hurried.from_profile(load_yaml_text("order: [roof]\nspeed_limit: -1\n", "p.yaml"), "p.yaml")
