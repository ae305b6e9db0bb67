"""``hrc experiment erao --quick``: the ERAO paper's protocol end to end, through the CLI."""

from __future__ import annotations

import json

import pytest

from hrc.orchestrator.cli import main

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("erao")
    code = main(["experiment", "erao", "--quick", "--out", str(out), "--seed", "0"])
    return code, out


def test_quick_run_succeeds_and_writes_the_figures(quick_run):
    code, out = quick_run
    assert code == 0
    figures = json.loads((out / "figures.json").read_text())
    assert -1.0 <= figures["pretrain_final_avg_reward"] <= 1.0
    for key in ("negative_rate_erao", "negative_rate_default", "preference_match_rate"):
        assert isinstance(figures[key], float) and 0.0 <= figures[key] <= 1.0, key
    assert figures["mode"] == "quick"
    assert set(figures["profiles"]) == {"cautious", "impatient", "indifferent"}
    assert len(figures["curves"]["low_running"]) == figures["pretrain_episodes"]
    for profile in figures["profiles"].values():  # a negative share per birdhouse, for both policies
        for policy in ("erao", "default"):
            curve = profile[policy]["negative_rate_per_episode"]
            assert len(curve) == figures["episodes_per_profile"]
            assert all(0.0 <= v <= 1.0 for v in curve)
        assert [x["seed"] for x in profile["sessions"]] == figures["seeds"] == [0]


def test_quick_run_writes_png_plots(quick_run):
    _, out = quick_run
    names = ["pretrain.png", "negative_rate.png"] + [
        f"q_{p}_{m}min.png" for p in ("cautious", "impatient", "indifferent") for m in (15, 30)
    ]
    for name in names:
        data = (out / name).read_bytes()
        assert len(data) > 1000 and data.startswith(PNG_MAGIC), name


def test_pretrained_states_load_into_the_trees_policies(quick_run):
    from hrc.policies.erao import EraoLayer
    from hrc.policies.store import load_state

    _, out = quick_run
    high = EraoLayer(layer="high")
    load_state(out / "profiles" / "pretrained" / "adjustment.npz", high)
    assert list(high.options) == ["movement_speed", "drop_off_distance", "reaction_time", "success_rate"]


def test_unknown_experiment_is_a_usage_error(tmp_path, capsys):
    assert main(["experiment", "nope", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "unknown experiment 'nope'" in err and "erao" in err


def test_out_that_is_a_file_is_a_usage_error(tmp_path, capsys):
    file = tmp_path / "taken"
    file.write_text("x")
    assert main(["experiment", "erao", "--quick", "--out", str(file)]) == 2
    assert "is a file" in capsys.readouterr().err
