"""A tree that BehaviorTree.CPP itself reads and saves back still runs in hrc, with its sidecar.

``tests/btcpp/resave.cpp`` is BT.CPP's own reading and writing: it registers the file's node
models, creates the tree and prints ``BT::WriteTreeToXML`` of it — what an editor built on
BT.CPP would save, without hrc's ``<hrc>`` element. The scene and the sections travel in the
sidecar ``TREE.hrc.yaml`` (``hrc convert --to btcpp --sidecar``); the saved file, beside its
sidecar, must run exactly as the file hrc wrote: the same event log, event for event.

BT.CPP's writer gives every node its registration name as ``name`` (hrc reads that as no name),
writes every port's default out and keeps no name of a SubTree instance: a ``choose`` whose
branches are subtree instances, told apart by those names, loses its options (said at the line).

Needs BT.CPP 4.10.0 built by ``../shared/tools/btcpp/build.sh`` (``$BTCPP_BUILD``, default
``/tmp/btcpp-build``) and g++; skipped, saying so, without them.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest
from cli_run import hrc

from hrc.orchestrator import load_tree

HERE = Path(__file__).resolve().parent
BUILD = Path(os.environ.get("BTCPP_BUILD", "/tmp/btcpp-build"))


@pytest.fixture(scope="module")
def resave(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """resave.cpp compiled against the built BT.CPP."""
    library = BUILD / "lib" / "libbehaviortree_cpp.so"
    if not library.exists() or shutil.which("g++") is None:
        pytest.skip(f"BehaviorTree.CPP is not built at {BUILD} (../shared/tools/btcpp/build.sh), or no g++")
    program = tmp_path_factory.mktemp("resave") / "resave"
    source = BUILD / "src"
    includes = [f"-I{source / 'include'}", f"-I{source / '3rdparty' / 'tinyxml2'}"]
    libraries = [str(BUILD / "lib" / "3rdparty" / "tinyxml2" / "libtinyxml2.a"), f"-L{BUILD / 'lib'}"]
    command = ["g++", "-std=c++17", "-O1", "-o", str(program), str(HERE / "btcpp" / "resave.cpp"), *includes]
    command += [*libraries, "-lbehaviortree_cpp", f"-Wl,-rpath,{BUILD / 'lib'}", "-pthread"]
    built = subprocess.run(
        command,
        capture_output=True,
        text=True,
    )
    assert built.returncode == 0, built.stderr
    return program


def saved_by_btcpp(
    resave: Path, tree: str, folder: Path, capsys: pytest.CaptureFixture[str]
) -> tuple[Path, Path]:
    """hrc's XML of the shipped ``tree`` with its sidecar, and the same saved back by BT.CPP."""
    ours = folder / f"{tree}.xml"
    assert hrc(capsys, "convert", tree, "--to", "btcpp", "--out", str(ours), "--sidecar")[0] == 0
    done = subprocess.run([str(resave), str(ours)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    theirs = folder / f"{tree}_saved.xml"
    theirs.write_text(done.stdout)
    assert "_fullpath=" in done.stdout  # BT.CPP's writer's mark: this is its output, not hrc's
    shutil.copy(folder / f"{tree}.hrc.yaml", folder / f"{tree}_saved.hrc.yaml")
    return ours, theirs


@pytest.mark.parametrize(
    "tree", ["pick_and_handover", "assembly_demo", "hand_over_until_done", "box_assembly"]
)
def test_a_file_saved_by_btcpp_runs_as_the_one_hrc_wrote(resave: Path, tree: str, tmp_path: Path, capsys):
    ours, theirs = saved_by_btcpp(resave, tree, tmp_path, capsys)
    logs = []
    for path in (ours, theirs):
        log = path.with_suffix(".jsonl")
        code, _, err = hrc(capsys, "run", str(path), "--physics", "kinematic", "--quiet", "--log", str(log))
        assert code == 0, err
        logs.append([json.loads(line) for line in log.read_text().splitlines()])
    # event for event (a mapping's keys may come in another order), in the scene of the sidecar
    assert logs[0] == logs[1] and len(logs[0]) > 10


def test_a_choose_among_subtree_instances_loses_its_options_and_hrc_says_where(resave, tmp_path, capsys):
    _, theirs = saved_by_btcpp(resave, "letter_assembly", tmp_path, capsys)
    code, _, err = hrc(capsys, "validate", str(theirs))
    assert code == 2 and f"{theirs}:" in err and "two branches of 'choose' are both called 'fetch'" in err


def test_a_name_that_is_the_nodes_own_type_is_no_name(tmp_path: Path):
    # as BT.CPP's writer saves two unnamed gazes in a sequence: each named after its type
    xml = """<root BTCPP_format="4">
      <BehaviorTree ID="t">
        <Sequence name="Sequence">
          <gaze name="gaze" target="a"/>
          <gaze name="gaze" target="b"/>
          <Action ID="gaze" name="gaze" target="c"/>
          <gaze name="look" target="d"/>
        </Sequence>
      </BehaviorTree>
    </root>"""
    (tmp_path / "t.xml").write_text(xml)
    tree = load_tree(tmp_path / "t.xml")
    names = [(child.type, child.name) for child in tree.root.children]
    assert tree.root.name is None and names == [
        ("gaze", None),
        ("gaze", None),
        ("gaze", None),
        ("gaze", "look"),
    ]
