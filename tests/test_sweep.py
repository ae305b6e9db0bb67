"""``hrc sweep TREE --set KEY=V1,V2 ...`` (issue 25): a tree's episodes over a grid, through the
experiment runner, into tables of what each unit did."""

from __future__ import annotations

import csv
import json

import pytest
from cli_run import hrc

from hrc.errors import UsageError
from hrc.orchestrator.experiments.sweep import grid_points, split_values
from hrc.orchestrator.hri.participant import profiles_dir


def test_values_split_at_the_commas_outside_brackets():
    assert split_values("0.1, 0.2") == ["0.1", "0.2"]
    assert split_values("[a, b],c,{x: 1, y: 2}") == ["[a, b]", "c", "{x: 1, y: 2}"]
    assert split_values("one") == ["one"]


def test_the_grid_is_every_combination_the_first_axis_slowest():
    assert grid_points({"a": [1, 2], "b": ["x", "y", "z"]}) == [
        {"a": 1, "b": "x"}, {"a": 1, "b": "y"}, {"a": 1, "b": "z"},
        {"a": 2, "b": "x"}, {"a": 2, "b": "y"}, {"a": 2, "b": "z"},
    ]  # fmt: skip
    assert grid_points({}) == [{}]
    with pytest.raises(UsageError, match="at most"):
        grid_points({"a": list(range(200)), "b": list(range(200))})


def read_csv(path):
    with path.open() as f:
        return list(csv.DictReader(f))


def test_a_sweep_writes_a_row_per_unit_and_a_summary_per_point(capsys, tmp_path):
    out = tmp_path / "out"
    code, stdout, err = hrc(capsys, "sweep", "assembly_demo", "--out", str(out), "--seeds", "2",
                            "--set", "period=0.02,0.1")  # fmt: skip
    assert code == 0, err
    assert "2 grid points" in stdout and "period=0.1: success 1.000 ± 0.000 over 2 units" in stdout
    rows = read_csv(out / "units.csv")
    assert [(r["period"], r["seed"]) for r in rows] == [
        ("0.02", "0"),
        ("0.02", "1"),
        ("0.1", "0"),
        ("0.1", "1"),
    ]
    ticks = {r["period"]: float(r["ticks"]) for r in rows}
    sim = {r["period"]: float(r["sim_time_s"]) for r in rows}
    # the period set is the period run: the same task in about five times fewer ticks
    assert ticks["0.02"] == pytest.approx(sim["0.02"] / 0.02, abs=2)
    assert ticks["0.1"] == pytest.approx(sim["0.1"] / 0.1, abs=2)
    lines = [json.loads(line) for line in (out / "units.jsonl").read_text().splitlines()]
    assert [line["ticks"] for line in lines] == [float(r["ticks"]) for r in rows]
    summary = read_csv(out / "summary.csv")
    assert [s["units"] for s in summary] == ["2", "2"] and summary[1]["ticks_mean"] == rows[2]["ticks"]
    figures = json.loads((out / "summary.json").read_text())
    assert figures["runner"]["units"] == 4 and figures["seeds"] == [0, 1]
    assert figures["points"][0]["period"] == 0.02


def test_a_policy_parameter_and_participants_are_axes_too(capsys, tmp_path):
    out = tmp_path / "out"
    people = [str(profiles_dir() / f"mrlc_0{k}.yaml") for k in (1, 2)]
    axis = "policy.intent.gamma=0.5,0.9"
    code, _, err = hrc(
        capsys, "sweep", "jenga_tower", "--out", str(out), "--set", axis, "--participants", *people
    )
    assert code == 0, err
    rows = read_csv(out / "units.csv")
    assert [(r["policy.intent.gamma"], r["participant"]) for r in rows] == [
        ("0.5", "mrlc_01"), ("0.5", "mrlc_02"), ("0.9", "mrlc_01"), ("0.9", "mrlc_02"),
    ]  # fmt: skip
    assert all(r["episodes"] == "1" for r in rows)
    names = [p["name"] for p in json.loads((out / "summary.json").read_text())["participants"]]
    assert names == ["mrlc_01", "mrlc_02"]


@pytest.mark.parametrize(
    ("axis", "said"),
    [
        ("speeed=1,2", "never reads or writes key 'speeed'"),
        ("policy.intnt.gamma=0.5", "has no policy 'intnt' (its policies: intent)"),
        ("policy.intent.gama=0.5", "a ddqn policy has no parameter 'gama'"),
        ("period=0,0.1", "expected simulated seconds from 0.001 to 1"),
        ("period=[0.1", "--set period:"),
        ("nokey", "expected KEY=V1,V2"),
    ],
)
def test_a_bad_axis_is_said_before_anything_runs_or_is_written(capsys, tmp_path, axis, said):
    out = tmp_path / "out"
    code, _, err = hrc(capsys, "sweep", "jenga_tower", "--out", str(out), "--set", axis)
    assert code == 2 and said in err and "Traceback" not in err, err
    assert not out.exists()


def test_a_resumed_sweep_runs_only_its_missing_units_and_gives_the_same_tables(capsys, tmp_path):
    out = tmp_path / "out"
    args = ("sweep", "assembly_demo", "--set", "period=0.05,0.1", "--seeds", "2")
    assert hrc(capsys, *args, "--out", str(out))[0] == 0
    before = read_csv(out / "units.csv")
    (out / "units" / "p0001-tree-seed1.json").unlink()
    code, _, err = hrc(capsys, "sweep", "assembly_demo", "--resume", str(out))
    assert code == 0, err
    after = read_csv(out / "units.csv")
    strip = [{k: v for k, v in r.items() if k != "wall_time_s"} for r in before]
    assert [{k: v for k, v in r.items() if k != "wall_time_s"} for r in after] == strip
    figures = json.loads((out / "summary.json").read_text())
    assert figures["runner"]["resumed"] == 3 and figures["runner"]["ran"] == 1
    code, _, err = hrc(capsys, "sweep", "assembly_demo", "--resume", str(out), "--set", "period=0.5")
    assert code == 2 and "leave out --set" in err
    code, _, err = hrc(capsys, "sweep", "assembly_demo", "--resume", str(tmp_path / "none"))
    assert code == 2 and "no such folder" in err
