"""``hrc experiment erao --quick``: the ERAO paper's protocol end to end, through the CLI."""

from __future__ import annotations

import json

import pytest
from golden import same_as_saved

from hrc.orchestrator.cli import main
from hrc.orchestrator.hri.participant import open_participant, profiles_dir

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
PROFILES = ("cautious", "impatient", "indifferent")
EMOTIONS = ("anger", "disgust", "fear", "happiness", "neutral", "sadness", "surprise")


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    """``--quick`` on copies of the shipped profiles: any erao profile file runs (one run for CI)."""
    out, folder = tmp_path_factory.mktemp("erao"), tmp_path_factory.mktemp("people")
    files = []
    for name in PROFILES:
        files.append(folder / f"{name}.yaml")
        files[-1].write_text((profiles_dir() / f"{name}.yaml").read_text())
    argv = [
        "experiment",
        "erao",
        "--quick",
        "--out",
        str(out),
        "--seed",
        "0",
        "--participants",
        *map(str, files),
    ]
    code = main(argv)
    return code, out, json.loads((out / "figures.json").read_text()), files


def test_quick_run_writes_the_figures_per_participant_over_seeds(quick_run):
    code, _, figures, files = quick_run
    assert code == 0
    assert figures["mode"] == "quick" and figures["seeds"] == [0, 1]
    assert [p["name"] for p in figures["participants"]] == list(PROFILES)
    assert [p["file"] for p in figures["participants"]] == [str(f) for f in files]
    assert all(len(p["sha256"]) == 64 for p in figures["participants"])
    assert set(figures["per_participant"]) == set(PROFILES)
    for person in figures["per_participant"].values():
        for policy in ("erao", "default"):
            for window in ("0_15", "15_30"):
                cell = person[f"online_negative_rate_{policy}_{window}"]
                assert set(cell) == {"mean", "sd", "seeds"} and set(cell["seeds"]) == {"0", "1"}
                assert 0.0 <= cell["mean"] <= 1.0 and cell["sd"] >= 0.0
                assert cell["mean"] == pytest.approx(sum(cell["seeds"].values()) / 2)
            for key in ("test_negative_rate", "test_within_stated_tolerances_rate"):
                assert 0.0 <= person[f"{key}_{policy}_mean"] <= 1.0
            assert set(person[f"test_negative_rate_{policy}_shown"]) == {"mean", "sd", "seeds"}
        assert person["online_windows_minutes"] == [[0.0, 2.0], [2.0, 4.0]]  # --quick's two windows
        assert person["default_suits"] == (person["online_negative_rate_default_15_30"]["mean"] < 0.2)
        assert person["target_met"] in (True, False, None) and person["target"]
    assert "preference_match_rate" not in figures  # judged against a table derived from the model: gone


def test_the_online_phase_times_every_handover_and_runs_the_default_as_long(quick_run):
    _, _, figures, _ = quick_run
    for runs in figures["sessions"].values():
        for run in runs:
            for policy in ("erao", "default"):
                online = run["online"][policy]
                minutes = [h[0] for h in online["handover_log"]]
                assert minutes == sorted(minutes) and online["sim_minutes"] >= 4.0
                assert online["handovers"] == len(minutes) == sum(online["felt_counts"].values())
                # the windows count the handovers before 4 min, the rest of the last birdhouse aside
                assert sum(online["handovers_per_window"]) == sum(m < 4.0 for m in minutes)
            # the default never changes a setting: default speed, middle, no delay throughout
            assert {tuple(h[2:]) for h in run["online"]["default"]["handover_log"]} == {(0.6, "middle", 0.0)}


def test_the_fair_test_starts_erao_and_the_default_from_the_same_settings(quick_run):
    _, out, figures, _ = quick_run
    folder = out / "profiles" / "impatient" / "seed_0"
    for log in ("test_erao.jsonl", "test_default.jsonl"):
        starts = [
            e
            for e in map(json.loads, (folder / log).read_text().splitlines())
            if e["event"] == "episode_start"
        ]
        assert len(starts) == len(EMOTIONS)
        settings = {tuple(e["blackboard"][k] for k in ("speed", "halt", "drop_off", "delay")) for e in starts}
        assert settings == {(0.6, 0.0, "middle", 0.0)}, log
    for name, person in figures["per_participant"].items():
        for run in figures["sessions"][name]:
            unshown = person["unshown_emotions"][str(run["seed"])]
            felt = run["online"]["erao"]["felt_counts"]
            assert unshown == [e for e in EMOTIONS if not felt.get(e)]


def test_what_each_profile_can_reach_is_measured_in_the_world(quick_run):
    _, _, figures, _ = quick_run
    p = figures["per_participant"]
    # the cautious person needs the part brought to their hand, slowly: only a close drop-off at
    # stop or slow speed avoids a negative emotion; at the default's setting they are always uneasy
    cautious = p["cautious"]["reachable_settings"]
    assert cautious and all(s["drop_off_distance"] == "close" for s in cautious)
    assert {s["movement_speed"] for s in cautious} <= {"stop", "slow"}
    assert p["cautious"]["default_setting_negative_rate"] > 0.9
    assert p["impatient"]["default_setting_negative_rate"] < 0.05  # the default suits them
    assert all(p[n]["reachable"] for n in PROFILES)


def test_quick_shows_the_full_runs_direction_of_effect(quick_run):
    # the full run (docs/experiments.md): the default never suits the cautious person (1.00) and
    # suits the other two; ERAO stays far above it for the impatient person, learning on
    _, _, figures, _ = quick_run
    p = figures["per_participant"]
    assert [p[n]["default_suits"] for n in PROFILES] == [False, True, True]
    assert p["cautious"]["online_negative_rate_default_15_30"]["mean"] == 1.0
    impatient = p["impatient"]
    erao, default = (impatient[f"online_negative_rate_{k}_15_30"]["mean"] for k in ("erao", "default"))
    assert erao > default + 0.3 and impatient["target_met"] is False


def test_every_hyperparameter_is_recorded(quick_run):
    _, _, figures, _ = quick_run
    h = figures["hyperparameters"]
    assert set(h["layers"]) == {
        "adjustment",
        "movement_speed",
        "drop_off_distance",
        "reaction_time",
        "success_rate",
    }
    speed = h["layers"]["movement_speed"]
    assert speed["prior"] == {"fear": "stop"} and speed["epsilon_start"] == 0.3
    # issue 23's declared reading: the paper's only alpha and gamma (Sec. II-B), in every layer
    assert all((layer["alpha"], layer["gamma"]) == (0.4, 0.6) for layer in h["layers"].values())
    assert h["pretrain_reading"] == "prior" and h["pretrain_readings_run"] == ["prior", "random_emotion"]
    assert h["layers"]["adjustment"]["layer"] == "high"
    assert h["eq1_outcome"] == {
        "happiness": 1.0,
        "neutral": 0.0,
        "surprise": -1.0,
        "anger": -1.0,
        "disgust": -1.0,
        "fear": -1.0,
        "sadness": -1.0,
    }
    assert h["pretrain_schedule"] == {"epsilon_start": 1.0, "epsilon_decay": 0.99, "epsilon_min": 0.05}
    assert h["pretrain_episodes"] == 2000
    assert h["learning_phase_snapshot_minutes"] == [2.0, 4.0] and h["test_handovers_per_emotion"] == 1
    assert h["sub_actions"]["movement_speed"]["stop"] == {"speed": 0.3, "halt": 0.15}
    assert h["sub_actions"]["success_rate"]["incorrect"] == {"fetch": "{other}"}
    assert h["participants"]["cautious"]["carry_over"] == 0.5
    assert h["participants"]["cautious"]["recogniser_accuracy_per_emotion"]["fear"] == 0.751


def test_the_learning_phase_runs_for_simulated_minutes_and_the_test_phase_every_emotion(quick_run):
    _, _, figures, _ = quick_run
    for runs in figures["sessions"].values():
        for run in runs:
            learning = run["online"]["erao"]
            # snapshots at the end of the birdhouse during which the clock passed 2 and 4 minutes
            assert len(learning["q_high"]) == 2 and all(len(q) == 7 for q in learning["q_high"])
            first, second = learning["snapshot_at_minutes"]
            assert 2.0 <= first < second and 4.0 <= second == learning["sim_minutes"]
            assert second - 4.0 < 2.0  # within one birdhouse (about 1.5 min) of the mark
            for policy in ("erao", "default"):
                test = run["test"][policy]
                assert test["handovers"] == len(EMOTIONS)  # each emotion once in --quick
                assert set(test["negative_by_state"]) == set(EMOTIONS)
                assert 0 <= test["negative"] <= test["handovers"]
            assert run["test"]["default"]["halts"] == 0  # the default never stops


def test_quick_run_writes_png_plots(quick_run):
    _, out, figures, _ = quick_run
    names = ["fig5_pretraining.png", "online_negative_rate.png", "test_negative_rate.png"] + [
        f"fig6_q_{p}_{m}min.png" for p in PROFILES for m in (2, 4)
    ]
    assert sorted(figures["figures"]) == sorted(names)
    for name in names:
        data = (out / name).read_bytes()
        assert len(data) > 1000 and data.startswith(PNG_MAGIC), name
        svg = (out / name).with_suffix(".svg").read_text()
        assert "QUICK RUN" in svg, name  # every plot of a quick run says so
    for name in ("online_negative_rate.svg", "test_negative_rate.svg"):
        text = (out / name).read_text()
        assert "n = 2 seeds per bar" in text and "clipped to [0, 1]" in text


def test_the_event_logs_have_the_felt_and_the_recognised_emotion(quick_run):
    _, out, _, _ = quick_run
    lines = (out / "profiles" / "cautious" / "seed_0" / "learn.jsonl").read_text().splitlines()
    reacts = [e for e in map(json.loads, lines) if e["event"] == "participant" and e.get("action") == "react"]
    assert reacts and all(e["felt"] in EMOTIONS and e["emotion"] in EMOTIONS for e in reacts)


def test_pretrained_states_load_into_the_trees_policies(quick_run):
    from hrc.policies.erao import EraoLayer
    from hrc.policies.store import load_state

    _, out, _, _ = quick_run
    high = EraoLayer(layer="high")
    load_state(out / "profiles" / "pretrained" / "seed_0" / "adjustment.npz", high)
    assert list(high.options) == ["movement_speed", "drop_off_distance", "reaction_time", "success_rate"]
    assert high.epsilon("fear") == 0.3  # the person's phase starts its own schedule


def test_the_test_script_has_every_emotion_and_the_tolerances_are_the_profiles():
    from hrc.orchestrator.experiments.erao import _script, within_stated

    script = _script(3, 2)
    assert sorted(script) == sorted(EMOTIONS * 2) and sorted(script[:7]) == sorted(EMOTIONS)
    cautious = open_participant("cautious")  # comfort 0.25 + 0.15, reach 0.0 +- 0.05, patience 8 + 4
    ok = {"peak_tool_speed": 0.4, "reach_m": 0.05, "waited_s": 12.0, "right_part": True}
    assert within_stated(cautious, ok)  # type: ignore[arg-type]
    for key, value in (
        ("peak_tool_speed", 0.41),
        ("reach_m", 0.06),
        ("waited_s", 12.1),
        ("right_part", False),
    ):
        assert not within_stated(cautious, {**ok, key: value}), key  # type: ignore[arg-type]


def test_unknown_experiment_is_a_usage_error(tmp_path, capsys):
    assert main(["experiment", "nope", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "unknown experiment 'nope'" in err and "erao" in err


def test_out_that_is_a_file_is_a_usage_error(tmp_path, capsys):
    file = tmp_path / "taken"
    file.write_text("x")
    assert main(["experiment", "erao", "--quick", "--out", str(file)]) == 2
    assert "is a file" in capsys.readouterr().err


def test_both_readings_of_pretraining_are_reported_and_the_chosen_one_is_saved(quick_run):
    _, _, figures, _ = quick_run
    readings = figures["pretrain_readings"]
    assert set(readings) == {"prior", "random_emotion"} and figures["pretrain_reading"] == "prior"
    assert figures["pretrain_final_avg_reward"] == readings["prior"]["low"]["final"]["mean"]
    # a random reaction whatever the robot did: Eq. 1's mean case, -4/7, in both layers
    assert readings["random_emotion"]["low"]["final"]["mean"] == pytest.approx(-4 / 7, abs=0.03)
    assert readings["random_emotion"]["high"]["final"]["mean"] < 0
    for layer in ("low", "high"):
        assert len(readings["prior"][layer]["settled_at"]) == 2  # one per seed (None: not in the band)


def test_the_drift_table_reads_a_runs_figures(quick_run):
    # docs/erao_drift.py makes docs/experiments.md's table of why a target was missed
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "docs" / "erao_drift.py"
    spec = importlib.util.spec_from_file_location("erao_drift", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    _, out, figures, _ = quick_run
    table = module.drift(figures)
    assert set(table) == set(PROFILES)
    for name, row in table.items():
        assert row["suiting_settings"] == len(figures["per_participant"][name]["reachable_settings"])
        assert [w["minutes"] for w in row["windows"]] == [[0.0, 2.0], [2.0, 4.0]]
        for w in row["windows"]:
            assert all(
                v is None or 0.0 <= v <= 1.0 for k, v in w.items() if k not in ("minutes", "handovers")
            )
        assert len(row["first_speed_change_minute"]) == 2
    assert module.main([str(out)]) == 0 and module.main([]) == 2


def test_the_figures_are_the_ones_saved_before_the_runner_changed(quick_run):
    """The same seeds give the same figures as the code before the experiment runner (issue 25)."""
    assert same_as_saved("erao", quick_run[2]) == []
