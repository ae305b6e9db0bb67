"""The experiment runner (issue 25): units kept in files of their own, read back exactly, resumed,
and a unit that raises reported with its participant and seed while the others finish."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest
from cli_run import hrc

from hrc.orchestrator import experiments
from hrc.orchestrator.experiments.units import Unit, decode, digest, encode

PROBE = """
import json
from pathlib import Path
from hrc.orchestrator.experiments.units import Unit

MODEL = "erao"
PROFILES = ("cautious", "impatient")
SEEDS = {"quick": 2, "full": 2}
CALLS = Path(__file__).with_name("calls.txt")


def one(person, seed, out):
    with CALLS.open("a") as f:
        f.write(f"{person.name}-{seed}\\n")
    fail = (out / "fail").read_text() if (out / "fail").exists() else ""
    if fail == f"{person.name}-{seed}":
        raise ValueError("the learner diverged")
    return {"value": 10 * seed + len(person.name), "seed": seed}


def run(ctx):
    units = [
        Unit(f"{p.name}-seed{s}", one, (p, s, ctx.out), p.name, s)
        for p in ctx.setup.participants
        for s in ctx.setup.seeds
    ]
    return {"hyperparameters": {}, "values": [r["value"] for r in ctx.run_units(units)]}


def summary(figures):
    return [f"  values: {figures['values']}"]
"""


@pytest.fixture
def probe(tmp_path, monkeypatch):
    (tmp_path / "units_probe_experiment.py").write_text(PROBE)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setitem(experiments.EXPERIMENTS, "probe", "units_probe_experiment")
    monkeypatch.delitem(sys.modules, "units_probe_experiment", raising=False)  # this test's own file
    return tmp_path


def calls(folder):
    path = folder / "calls.txt"
    return path.read_text().split() if path.exists() else []


def test_a_unit_result_is_read_back_exactly():
    value = {
        "q": np.arange(6, dtype=np.float32).reshape(2, 3) / 7,
        "counts": np.array([1, 2], dtype=np.int64),
        "mask": np.array([True, False]),
        "pair": (1, "a", (2.5, None)),
        (0, "x"): [float("nan"), float("inf"), -0.0],
        3: {"nested": [np.float64(0.1), np.int32(7)]},
        "$hrc": "a key like the tag",
    }
    back = decode(json.loads(json.dumps(encode(value), allow_nan=False)))
    assert back["q"].dtype == np.float32 and np.array_equal(back["q"], value["q"])
    assert back["counts"].dtype == np.int64 and back["mask"].dtype == bool
    assert back["pair"] == (1, "a", (2.5, None)) and isinstance(back["pair"][2], tuple)
    nan, inf, zero = back[(0, "x")]
    assert math.isnan(nan) and inf == math.inf and math.copysign(1, zero) == -1
    assert back[3] == {"nested": [0.1, 7]} and back["$hrc"] == "a key like the tag"


def test_a_unit_that_returns_an_object_is_refused():
    with pytest.raises(TypeError, match="a object cannot be kept"):
        encode({"x": object()})
    with pytest.raises(TypeError, match="array of <U1"):
        encode(np.array(["a"]))


def test_a_units_digest_is_its_function_and_its_inputs(tmp_path):
    def unit(*args):
        return {}

    base = digest((unit, (1, {"b": 2, "a": 1}, tmp_path / "x")), tmp_path)
    assert base == digest((unit, (1, {"a": 1, "b": 2}, tmp_path / "sub" / ".." / "x")), tmp_path)
    assert base != digest((unit, (2, {"a": 1, "b": 2}, tmp_path / "x")), tmp_path)
    moved = tmp_path / "moved"
    assert base == digest((unit, (1, {"a": 1, "b": 2}, moved / "x")), moved)  # inside the run: relative


def test_a_unit_key_is_a_file_name():
    for bad in ("", "a/b", "../x", ".hidden", "a b"):
        with pytest.raises(ValueError, match="letters, digits"):
            Unit(bad, dict, ())


def test_each_unit_is_kept_in_its_file_and_a_resume_runs_none_again(capsys, probe):
    out = probe / "out"
    code, stdout, _ = hrc(capsys, "experiment", "probe", "--out", str(out))
    assert code == 0 and "values: [8, 18, 9, 19]" in stdout
    assert sorted(calls(probe)) == ["cautious-0", "cautious-1", "impatient-0", "impatient-1"]
    record = json.loads((out / "units" / "impatient-seed1.json").read_text())
    assert record["participant"] == "impatient" and record["seed"] == 1
    assert record["result"] == {"value": 19, "seed": 1} and len(record["digest"]) == 64
    assert json.loads((out / "units" / "run.json").read_text())["seeds"] == [0, 1]

    (out / "units" / "cautious-seed1.json").unlink()  # as if the run had stopped before it ended
    code, stdout, _ = hrc(capsys, "experiment", "probe", "--resume", str(out))
    assert code == 0 and "values: [8, 18, 9, 19]" in stdout and "3 of 4 units resumed" in stdout
    assert calls(probe)[4:] == ["cautious-1"]
    figures = json.loads((out / "figures.json").read_text())
    assert figures["runner"]["resumed"] == 3 and figures["runner"]["ran"] == 1
    assert figures["seeds"] == [0, 1] and [p["name"] for p in figures["participants"]] == [
        "cautious",
        "impatient",
    ]


def test_a_unit_that_raises_is_named_with_its_participant_and_seed_and_the_others_finish(capsys, probe):
    out = probe / "out"
    out.mkdir()
    (out / "fail").write_text("impatient-0")
    code, _, err = hrc(capsys, "experiment", "probe", "--out", str(out))
    assert code == 1
    assert (
        "hrc: unit impatient-seed0 (participant impatient, seed 0) raised ValueError: the learner diverged"
        in err
    )
    assert "1 unit(s) failed, 3 kept" in err and f"--resume {out}" in err
    assert len(calls(probe)) == 4 and not (out / "figures.json").exists()
    assert sorted(p.name for p in (out / "units").iterdir()) == [
        "cautious-seed0.json",
        "cautious-seed1.json",
        "impatient-seed1.json",
        "run.json",
    ]
    (out / "fail").unlink()  # the cause fixed
    code, stdout, _ = hrc(capsys, "experiment", "probe", "--resume", str(out))
    assert code == 0 and "values: [8, 18, 9, 19]" in stdout and calls(probe)[4:] == ["impatient-0"]


def test_a_fresh_run_never_overwrites_an_earlier_runs_units(capsys, probe):
    out = probe / "out"
    assert hrc(capsys, "experiment", "probe", "--out", str(out))[0] == 0
    before = (out / "units" / "cautious-seed0.json").read_bytes()
    code, _, err = hrc(capsys, "experiment", "probe", "--out", str(out), "--seeds", "1")
    assert code == 2 and "has the units of an earlier run" in err and "--resume" in err
    assert (out / "units" / "cautious-seed0.json").read_bytes() == before


def test_resume_takes_the_runs_own_settings(capsys, probe):
    out = probe / "out"
    code, _, err = hrc(capsys, "experiment", "probe", "--resume", str(out))
    assert code == 2 and "no such folder" in err
    out.mkdir()
    code, _, err = hrc(capsys, "experiment", "probe", "--resume", str(out))
    assert code == 2 and "no run to go on with there" in err
    assert hrc(capsys, "experiment", "probe", "--out", str(out), "--seeds", "1")[0] == 0
    code, _, err = hrc(capsys, "experiment", "probe", "--resume", str(out), "--seeds", "3")
    assert code == 2 and "leave out --seeds" in err
    code, _, err = hrc(capsys, "experiment", "erao", "--resume", str(out))
    assert code == 2 and "of experiment 'probe', not 'erao'" in err
    (out / "units" / "run.json").write_text("{not json")
    code, _, err = hrc(capsys, "experiment", "probe", "--resume", str(out))
    assert code == 2 and "is not a run record" in err and "Traceback" not in err


def test_a_unit_run_on_other_inputs_is_not_taken_for_this_one(capsys, probe):
    out = probe / "out"
    assert hrc(capsys, "experiment", "probe", "--out", str(out), "--seeds", "1")[0] == 0
    record = out / "units" / "cautious-seed0.json"
    kept = json.loads(record.read_text())
    record.write_text(json.dumps({**kept, "digest": "0" * 64}))  # as if run on an edited profile
    code, _, err = hrc(capsys, "experiment", "probe", "--resume", str(out))
    assert code == 2 and "unit cautious-seed0 was run on other inputs" in err
    record.write_text('{"key": "cautious-seed0", "res')  # a file cut short: the unit runs again
    code, _, _ = hrc(capsys, "experiment", "probe", "--resume", str(out))
    assert code == 0 and calls(probe)[-1] == "cautious-0"


def test_progress_tells_units_done_running_and_the_time_left(probe):
    from hrc.orchestrator.experiments import run_experiment

    seen = []
    run_experiment("probe", probe / "out", progress=lambda stage, f: seen.append((stage, f)))
    assert seen[0] == ("probe: 0/4 units, 0 running", 0.0)
    assert seen[-1][1] == 1.0 and seen[-1][0].startswith("probe: 4/4 units")
    assert any("running, ETA" in stage for stage, _ in seen)


def test_error_bars_stop_where_the_quantity_does():
    from hrc.orchestrator.experiments import clipped

    # a rate of 0.9 ± 0.2 reaches 1.0 above, 0.7 below; 0.1 ± 0.05 both ways; None draws nothing
    bars = clipped([0.9, 0.1, None], [0.2, 0.05, None])
    assert bars[:, :2].round(12).tolist() == [[0.2, 0.05], [0.1, 0.05]]
    assert np.isnan(bars[:, 2]).all() or (bars[:, 2] == 0).all()
    times = clipped([3.0, 1.0], [2.0, 4.0], 0.0, np.inf)  # a time: 0 below, no limit above
    assert times.tolist() == [[2.0, 1.0], [2.0, 4.0]]


def test_a_plot_is_written_as_png_and_svg_with_its_note_and_a_quick_runs_mark(tmp_path):
    from hrc.orchestrator.experiments import QUICK_RUN, figure, save_figure

    for quick in (False, True):
        fig, ax = figure(3, 2)
        ax.plot([0, 1], [0, 1])
        mode = QUICK_RUN.set(quick)
        try:
            save_figure(fig, tmp_path / f"p{quick}.png", "n = 5 seeds; error bars: ± 1 sd")
        finally:
            QUICK_RUN.reset(mode)
        svg = (tmp_path / f"p{quick}.svg").read_text()
        assert (tmp_path / f"p{quick}.png").read_bytes().startswith(b"\x89PNG")
        assert "n = 5 seeds; error bars: ± 1 sd" in svg and ("QUICK RUN" in svg) is quick
