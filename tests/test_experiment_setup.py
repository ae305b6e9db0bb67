"""``hrc experiment ... --seeds N --participants FILE...``: which seeds and profiles an experiment runs."""

from __future__ import annotations

import hashlib

import pytest

from hrc.errors import TreeError, UsageError
from hrc.orchestrator.cli import main
from hrc.orchestrator.experiments import make_setup
from hrc.orchestrator.hri.participant import profiles_dir


def test_default_setup_is_the_shipped_profiles_and_the_experiments_seeds():
    from hrc.orchestrator.experiments import erao

    setup = make_setup("erao", quick=False, seed=7)
    assert [p.name for p in setup.participants] == list(erao.PROFILES)
    assert setup.seeds == tuple(range(7, 7 + erao.SEEDS["full"]))
    first = setup.participants[0]
    assert first.sha256 == hashlib.sha256(first.file.read_bytes()).hexdigest()
    assert setup.provenance()[0] == {
        "name": first.name, "file": str(first.file), "sha256": first.sha256, "calibration": [],
    }  # fmt: skip


def test_any_profile_file_and_any_number_of_seeds(tmp_path):
    mine = tmp_path / "mine.yaml"
    text = (profiles_dir() / "cautious.yaml").read_text().replace("name: cautious", "name: mine")
    mine.write_text(text)
    setup = make_setup("erao", quick=True, seed=3, seeds=4, participants=[mine])
    assert [p.name for p in setup.participants] == ["mine"] and setup.participants[0].file == mine
    assert setup.seeds == (3, 4, 5, 6)
    assert setup.participants[0].open().name == "mine"


def test_a_profile_of_another_model_is_refused_with_its_file(tmp_path):
    with pytest.raises(TreeError) as info:
        make_setup("erao", participants=[profiles_dir() / "alex.yaml"])
    assert "alex.yaml" in str(info.value) and "'erao'" in str(info.value)


def test_two_profiles_of_one_name_are_refused(tmp_path):
    copy = tmp_path / "again.yaml"
    copy.write_text((profiles_dir() / "cautious.yaml").read_text())
    with pytest.raises(UsageError, match="both named 'cautious'"):
        make_setup("erao", participants=[profiles_dir() / "cautious.yaml", copy])


def test_missing_profile_and_bad_seeds_are_usage_errors(tmp_path):
    with pytest.raises(UsageError, match="not a file"):
        make_setup("erao", participants=[tmp_path / "nobody.yaml"])
    with pytest.raises(UsageError, match="--seeds"):
        make_setup("erao", seeds=0)


@pytest.mark.parametrize(
    "argv, expected",
    [
        (["--seeds", "0"], "expected a number >= 1"),
        (["--seeds", "x"], "expected a whole number"),
        (["--participants", "nobody.yaml"], "nobody.yaml is not a file"),
    ],
)
def test_cli_refuses_bad_setups_with_exit_2(tmp_path, capsys, argv, expected):
    try:
        code = main(["experiment", "erao", "--quick", "--out", str(tmp_path / "out"), *argv])
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code
    assert code == 2
    assert expected in capsys.readouterr().err


def test_cli_names_the_line_of_a_broken_profile(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text((profiles_dir() / "cautious.yaml").read_text().replace("noise: 0.15", "noise: loud"))
    code = main(["experiment", "erao", "--quick", "--out", str(tmp_path / "out"), "--participants", str(bad)])
    err = capsys.readouterr().err
    assert code == 2
    line = next(i for i, t in enumerate(bad.read_text().splitlines(), 1) if "noise:" in t)
    assert f"bad.yaml:{line}:" in err and "'noise'" in err


@pytest.mark.parametrize(
    "name",
    ["../../../tmp/evil", "/tmp/evil", "..", ".hidden", "a/b", "a\x1b[31mred", "x" * 65, "''", "[1, 2]"],
)
def test_a_name_that_is_not_a_plain_file_name_is_refused_at_its_line(tmp_path, capsys, name):
    # a participant's name names their folders under --out: it never becomes a path outside it
    bad = tmp_path / "bad.yaml"
    text = (profiles_dir() / "cautious.yaml").read_text()
    bad.write_text(
        text.replace("name: cautious", f"name: {name!r}" if name[0] not in "'[" else f"name: {name}")
    )
    out = tmp_path / "out"
    code = main(["experiment", "erao", "--quick", "--out", str(out), "--participants", str(bad)])
    err = capsys.readouterr().err
    line = next(i for i, t in enumerate(bad.read_text().splitlines(), 1) if t.startswith("name:"))
    assert code == 2 and f"bad.yaml:{line}:" in err and "'name' must be a plain name" in err
    assert "\x1b" not in err and "Traceback" not in err
    assert not out.exists() or not any(out.iterdir())  # nothing written, inside --out or out of it
    assert sorted(p.name for p in tmp_path.iterdir()) in (["bad.yaml"], ["bad.yaml", "out"])


def test_without_a_name_the_participant_is_named_after_the_files_stem(tmp_path):
    text = (profiles_dir() / "cautious.yaml").read_text().replace("name: cautious\n", "")
    plain, odd = tmp_path / "alice_2.yaml", tmp_path / "my friend's.yaml"
    plain.write_text(text)
    odd.write_text(text)
    setup = make_setup("erao", quick=True, participants=[plain, odd])
    assert [p.name for p in setup.participants] == ["alice_2", "my_friend_s"]


def test_an_earlier_runs_figures_in_out_are_not_replaced_without_a_word(tmp_path, capsys, monkeypatch):
    import hrc.orchestrator.cli.experiment as command  # the command's own names, bound at its import

    monkeypatch.setattr(command, "run_experiment", lambda *a, **k: {"seeds": [0]})
    monkeypatch.setattr(command, "summary", lambda name, figures: [])
    out = tmp_path / "out"
    assert main(["experiment", "erao", "--quick", "--out", str(out)]) == 0
    assert "replaced" not in capsys.readouterr().err  # a new folder: nothing to say
    (out / "figures.json").write_text("{}")
    assert main(["experiment", "erao", "--quick", "--out", str(out)]) == 0
    err = capsys.readouterr().err
    assert f"warning: {out / 'figures.json'} of an earlier run is replaced" in err
