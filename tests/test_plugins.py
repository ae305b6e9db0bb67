"""Node types from an out-of-tree package, found through the entry-point group, used from YAML."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import fake_site

from hrc.errors import RegistryError
from hrc.orchestrator import Input, Node, Registry, Status, load_tree_text, run

PLUGIN = Path(__file__).parent / "plugins" / "hrc_demo_plugin"


@pytest.fixture(scope="module")
def plugin_site(tmp_path_factory) -> Path:
    """The example plug-in, installed with pip into a folder of its own (offline, no deps)."""
    target = tmp_path_factory.mktemp("site")
    source = tmp_path_factory.mktemp("src") / "hrc_demo_plugin"
    shutil.copytree(PLUGIN, source)  # build outside the repository: it leaves build files behind
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "--target",
            str(target),
            str(source),
        ],
        check=True,
        capture_output=True,
    )
    return target


def hrc(args: list[str], site: Path, tmp_path: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(site)}
    return subprocess.run(
        [sys.executable, "-m", "hrc", *args], env=env, cwd=tmp_path, capture_output=True, text=True
    )


def test_installed_plugin_appears_in_hrc_list(plugin_site, tmp_path):
    out = hrc(["list", "--json"], plugin_site, tmp_path)
    assert out.returncode == 0, out.stderr
    types = {t["name"]: t for t in json.loads(out.stdout)["node_types"]}
    beep = types["beep"]
    assert beep["kind"] == "leaf" and beep["source"].startswith("hrc-demo-plugin")
    assert [p["name"] for p in beep["ports"]] == ["times", "count"]


def test_a_tree_uses_the_plugin_node_unchanged(plugin_site, tmp_path):
    tree = tmp_path / "beeps.yaml"
    tree.write_text(
        "version: 1\nname: beeps\nroot:\n  sequence:\n    - beep: {times: 3, count: n}\n"
        "    - check: {key: n, value: 3}\n"
    )
    out = hrc(["run", str(tree), "--report", "r.json"], plugin_site, tmp_path)
    assert out.returncode == 0, out.stdout + out.stderr
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["episodes"][0]["outcomes"]["beep"]["SUCCESS"] == 1
    assert report["episodes"][0]["ticks"] == 3
    # and without the plug-in installed, the same file is invalid, with a clear message
    bare = subprocess.run(
        [sys.executable, "-m", "hrc", "validate", str(tree)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"},
    )
    assert bare.returncode == 2 and "beeps.yaml:5:7: error: unknown node type 'beep'" in bare.stderr


class Twice(Node):
    """Succeed on the second tick."""

    type_name = "twice"
    ports = (Input("label", str, "x", "a label"),)

    def initialise(self) -> None:
        self.ticks = 0

    def update(self) -> Status:
        self.ticks += 1
        return Status.SUCCESS if self.ticks == 2 else Status.RUNNING


def test_registering_a_node_type_in_code():
    registry = Registry.default().copy()
    registry.register(Twice)
    tree = load_tree_text("version: 1\nroot: {twice: {label: hi}}\n", registry=registry)
    result = run(tree, registry=registry)
    assert result.ok and result.episodes[0].ticks == 2
    with pytest.raises(RegistryError, match="already registered"):
        registry.register(Twice)


def test_a_broken_plugin_is_reported_and_does_not_break_the_others(tmp_path):
    ghost = "[hrc_orchestrator.nodes]\nghost = no_such_module:Ghost\n"
    site = fake_site(tmp_path / "site", "broken-plugin", ghost)
    out = hrc(["list"], site, tmp_path)
    assert out.returncode == 0
    assert "plug-in node type 'ghost' from broken-plugin" in out.stderr and "No module named" in out.stderr
    assert "sequence (composite)" in out.stdout


def test_a_learner_from_the_plugin_runs_in_a_tree_unchanged(plugin_site, tmp_path):
    tree = tmp_path / "learn.yaml"
    tree.write_text(
        "version: 1\nname: learn\nblackboard: {score: -1.0}\npolicies:\n  pick: {kind: alternate, start: 1}\n"
        "root:\n  sequence:\n    - choose:\n        policy: pick\n        decision: chosen\n"
        "        children:\n"
        "          - always_success: {name: a}\n          - always_success: {name: b}\n"
        '    - reward: {value: "{score}"}\n'
    )
    out = hrc(
        ["run", str(tree), "--episodes", "3", "--report", "r.json", "--profile-dir", "prof"],
        plugin_site,
        tmp_path,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    report = json.loads((tmp_path / "r.json").read_text())
    assert [e["policies"]["pick"]["decisions"] for e in report["episodes"]] == [1, 1, 1]
    assert (tmp_path / "prof" / "pick.npz").exists()
    listing = json.loads(hrc(["list", "--json"], plugin_site, tmp_path).stdout)
    assert "alternate" in {k["kind"] for k in listing["policy_kinds"]}


def test_a_section_from_the_plugin_is_read_checked_and_run_by_the_unchanged_cli(plugin_site, tmp_path):
    tree = tmp_path / "hello.yaml"
    tree.write_text("version: 1\nname: hello\ngreeting: hello there\nroot: always_success\n")
    out = hrc(["run", str(tree), "--report", "r.json"], plugin_site, tmp_path)
    assert out.returncode == 0, out.stdout + out.stderr
    assert json.loads((tmp_path / "r.json").read_text())["episodes"][0]["greeting"] == "hello there"
    schema = json.loads(hrc(["schema"], plugin_site, tmp_path).stdout)
    assert schema["properties"]["greeting"]["type"] == "string"
    tree.write_text("version: 1\nname: hello\ngreeting: [hello]\nroot: always_success\n")
    out = hrc(["validate", str(tree)], plugin_site, tmp_path)
    assert out.returncode == 2 and "hello.yaml:3:11: error: 'greeting' must be text" in out.stderr


def test_the_library_warns_of_a_broken_plugin_through_logging(monkeypatch, caplog):
    from importlib import metadata

    import hrc.orchestrator.registry as registry_module

    ghost = metadata.EntryPoint("ghost", "no_such_module:Ghost", registry_module.ENTRY_POINT_GROUP)
    monkeypatch.setattr(
        registry_module.metadata,
        "entry_points",
        lambda group: [ghost] if group == registry_module.ENTRY_POINT_GROUP else [],
    )
    Registry.reset_default()
    try:
        with caplog.at_level("WARNING", logger="hrc"):
            registry = Registry.default()
    finally:
        Registry.reset_default()  # the next test loads the real plug-ins again
    assert "sequence" in registry and "ghost" not in registry
    [record] = [r for r in caplog.records if r.name == "hrc.orchestrator.registry"]
    assert record.levelname == "WARNING" and "plug-in node type 'ghost'" in record.getMessage()
