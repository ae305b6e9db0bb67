"""The hrc command line: exit codes, messages without tracebacks, files written safely."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from cli_run import hrc
from conftest import DATA

REPO = Path(__file__).parents[1]


def test_run_default_tree(capsys, tmp_path):
    code, out, err = hrc(
        capsys, "run", "--report", str(tmp_path / "r.json"), "--log", str(tmp_path / "e.jsonl")
    )
    assert code == 0, err
    assert "pick_and_handover: 1/1 episodes succeeded (seed 0" in out
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["summary"]["succeeded"] == 1
    assert (tmp_path / "e.jsonl").read_text().count("\n") > 10


def test_run_exit_code_1_when_an_episode_fails(capsys, tmp_path):
    tree = tmp_path / "fail.yaml"
    tree.write_text("version: 1\nroot: {always_failure: {reason: nope}}\n")
    code, out, _ = hrc(capsys, "run", str(tree), "--episodes", "2")
    assert code == 1
    assert "episode 0: FAILURE" in out and "0/2 episodes succeeded" in out


def test_run_invalid_tree_exit_2_with_diagnostics(capsys):
    code, out, err = hrc(capsys, "run", str(DATA / "broken" / "many_errors.yaml"))
    assert code == 2 and out == ""
    assert "many_errors.yaml:6:3: error: unknown node type 'sequnce'" in err
    assert err.rstrip().endswith("10 errors") and "Traceback" not in err


def test_time_limit_and_set(capsys, tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text(
        "version: 1\nblackboard: {n: 0}\nroot:\n  sequence:\n    - check: {key: n, value: 4}\n    - running\n"
    )
    code, out, _ = hrc(capsys, "run", str(tree), "--set", "n=4", "--time-limit", "0.5", "--period", "0.1")
    assert code == 1 and "after 0.50 s simulated (6 ticks" in out and "[time_limit]" in out


def test_set_of_a_key_the_tree_never_reads_is_exit_2_with_a_did_you_mean(capsys):
    code, out, err = hrc(capsys, "run", "box_assembly", "--set", "deviaton_plan={heater: slip}")
    assert code == 2 and out == ""
    assert err == (
        "hrc: error: --set deviaton_plan: trees/box_assembly.yaml never reads or writes key "
        "'deviaton_plan'; did you mean 'deviation_plan' or 'deviation_chance' or 'deviation_kinds'?\n"
    )


def test_set_of_a_key_only_a_node_writes_is_accepted(capsys, tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text(
        "version: 1\nroot:\n  sequence:\n    - set: {key: n, value: 1}\n    - check: {key: n, value: 1}\n"
    )
    code, _, err = hrc(capsys, "run", str(tree), "--set", "n=4", "--quiet")
    assert code == 0, err


def test_a_failed_episode_line_names_the_failing_node_and_its_reason(capsys, tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text(
        "version: 1\nroot:\n  sequence:\n    name: job\n    children:\n"
        "      - selector:\n          - always_failure: {reason: first}\n          - always_success\n"
        "      - always_failure: {reason: part_missing}\n"
    )
    code, out, _ = hrc(capsys, "run", str(tree))
    assert code == 1
    assert out.splitlines()[0].endswith(" wall) — /job/always_failure failed: part_missing")


def test_a_timeout_is_named_as_the_failing_node_not_the_child_it_halted(capsys, tmp_path):
    tree = tmp_path / "t.yaml"
    tree.write_text("version: 1\nroot:\n  timeout:\n    seconds: 0.1\n    child: running\n")
    code, out, _ = hrc(capsys, "run", str(tree))
    assert code == 1
    assert out.splitlines()[0].endswith(" — /timeout failed: timeout (timed out after 0.1 s)")


@pytest.mark.parametrize(
    "args, message",
    [
        (["run", "--episodes", "0"], "expected a number >= 1"),
        (["run", "--episodes", "many"], "expected a whole number"),
        (["run", "--time-limit", "-1"], "expected a positive number of seconds"),
        (["run", "--period", "nan"], "expected a positive number of seconds"),
        (["run", "--set", "no-equals"], "--set expects KEY=VALUE"),
        (["run", "--set", "bad key=1"], "--set expects KEY=VALUE"),
        (["run", "--set", "k=[1,"], "--set k: YAML syntax error"),
        (["run", "--log", "/no/such/folder/e.jsonl"], "cannot write /no/such/folder/e.jsonl"),
        (["run", "no_such_tree"], "no_such_tree:1:1: error: cannot read file"),
        (["show", "assembly_demo", "--format", "svg"], "invalid choice: 'svg'"),
        (["frobnicate"], "invalid choice: 'frobnicate'"),
    ],
)
def test_bad_input_exits_2_without_traceback(capsys, args, message):
    code, _, err = hrc(capsys, *args)
    assert code == 2
    assert message in err and "Traceback" not in err


def test_run_refuses_a_file_of_subtrees(capsys):
    code, _, err = hrc(capsys, "run", str(DATA / "include" / "library.yaml"))
    assert code == 2 and "has no 'root'" in err


def test_validate_many_files(capsys):
    good = str(DATA / "include" / "main.yaml")
    code, out, err = hrc(capsys, "validate", good, str(DATA / "broken" / "version.yaml"))
    assert code == 2
    assert "main.yaml: ok (4 nodes, 1 subtrees)" in out
    assert "version.yaml:1:10: error: unsupported version 2" in err
    assert hrc(capsys, "validate", good)[0] == 0


def test_every_shipped_tree_validates(capsys):
    trees = sorted((REPO / "trees").glob("*.yaml"))
    assert trees
    code, _, err = hrc(capsys, "validate", *map(str, trees))
    assert code == 0, err


def test_list_json_and_text(capsys):
    code, out, _ = hrc(capsys, "list", "--json")
    data = json.loads(out)
    names = {t["name"] for t in data["node_types"]}
    assert {
        "sequence",
        "reactive_selector",
        "parallel",
        "timeout",
        "for_each",
        "set",
        "check",
        "wait_for",
    } <= names
    timeout = next(t for t in data["node_types"] if t["name"] == "timeout")
    assert timeout["ports"][0] == {
        "name": "seconds",
        "type": "number",
        "direction": "in",
        "required": True,
        "minimum": 0.0,
        "static": True,
        "doc": "simulated seconds the child may run",
    }
    code, out, _ = hrc(capsys, "list")
    assert code == 0 and "timeout (decorator)" in out and "<- seconds: number" in out


def test_show_writes_each_format(capsys, tmp_path):
    for fmt, marker in (("text", "assembly_demo"), ("dot", "digraph"), ("btcpp", 'BTCPP_format="4"')):
        out_file = tmp_path / f"tree.{fmt}"
        code, _, err = hrc(capsys, "show", "assembly_demo", "--format", fmt, "--out", str(out_file))
        assert code == 0, err
        assert marker in out_file.read_text()


def test_schema_is_json(capsys, tmp_path):
    code, out, _ = hrc(capsys, "schema")
    assert code == 0 and json.loads(out)["$schema"].startswith("http://json-schema.org/")


def test_an_existing_report_survives_a_failed_write(capsys, tmp_path):
    report = tmp_path / "report.json"
    report.write_text('{"old": true}\n')
    code, _, _ = hrc(capsys, "run", str(DATA / "broken" / "version.yaml"), "--report", str(report))
    assert code == 2 and json.loads(report.read_text()) == {"old": True}


def test_python_dash_m_and_no_command():
    out = subprocess.run(
        [sys.executable, "-m", "hrc", "run", "--quiet"], cwd=REPO, capture_output=True, text=True
    )
    assert out.returncode == 0 and "episodes succeeded" in out.stdout
    out = subprocess.run([sys.executable, "-m", "hrc"], cwd=REPO, capture_output=True, text=True)
    assert out.returncode == 2 and "usage: hrc" in out.stdout


def test_ctrl_c_halts_the_tree_writes_the_report_and_exits_130(tmp_path):
    import select
    import signal

    tree = tmp_path / "forever.yaml"
    tree.write_text("version: 1\nroot:\n  repeat: {times: 1000000000, child: always_success}\n")
    report = tmp_path / "r.json"
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "hrc",
            "run",
            str(tree),
            "--time-limit",
            "1e9",
            "--log",
            "/dev/stdout",
            "--report",
            str(report),
        ],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    ready, _, _ = select.select([proc.stdout], [], [], 120)  # a guard against a hang, not a timing
    assert ready, "the run printed nothing"
    first = proc.stdout.readline()  # the run has started once the log has reached the pipe
    assert '"event":"episode_start"' in first
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    episode = json.loads(report.read_text())["episodes"][0]
    assert episode["stop_reason"] == "interrupted" and episode["status"] == "FAILURE"
    assert '"to":"HALTED"' in out  # the running repeat was halted


def test_the_main_job_in_kinematic_mode_and_with_another_scene(capsys, tmp_path):
    code, _, err = hrc(capsys, "run", "--physics", "kinematic", "--report", str(tmp_path / "r.json"))
    assert code == 0, err
    report = json.loads((tmp_path / "r.json").read_text())
    assert report["world"]["physics"] == "kinematic" and report["world"]["scene"] == "workcell_demo"
    skills = [s["type"] for s in report["episodes"][0]["skills"]]
    assert skills == ["gaze", "pick", "gaze", "handover", "go_home"]
    code, _, err = hrc(capsys, "run", "--scene", "no_such_scene")
    assert code == 2 and "cannot open scene 'no_such_scene'" in err and "shipped scenes:" in err


def test_video_is_rendered_offscreen(capsys, tmp_path):
    tree = tmp_path / "look.yaml"
    tree.write_text("version: 1\nscene: workcell_demo\nroot:\n  gaze: {target: person_hand}\n")
    video = tmp_path / "look.mp4"
    code, _, err = hrc(capsys, "run", str(tree), "--video", str(video))
    assert code == 0, err
    # decoded in a process of its own, frame by frame (the reader has no length: nframes is inf)
    probe = (
        "import sys, imageio.v2 as io; fs = [f for f in io.get_reader(sys.argv[1], format='FFMPEG')];"
        "print(len(fs), fs[0].shape[0], fs[0].shape[1], round(float(fs[-1].std()), 1))"
    )
    out = subprocess.run(
        [sys.executable, "-c", probe, str(video)], capture_output=True, text=True, check=True
    )
    frames, height, width, spread = out.stdout.split()
    assert int(frames) >= 3 and (int(width), int(height)) == (640, 480)
    assert float(spread) > 10  # a rendered scene, not a blank frame


@pytest.mark.parametrize(
    "args, message",
    [
        (["run", "assembly_demo", "--video", "x.mp4"], "--video needs a scene"),
        (["run", "--video", "x.avi"], "--video writes an mp4 file"),
        (["run", "--physics", "wobbly"], "invalid choice: 'wobbly'"),
        (["run", "--video", "x.mp4", "--camera", "nope"], "has no camera 'nope'; its cameras: overview"),
        (["run", "--camera", "top"], "--camera picks the camera of a --video"),
    ],
)
def test_bad_world_options_exit_2(capsys, args, message):
    code, _, err = hrc(capsys, *args)
    assert code == 2 and message in err and "Traceback" not in err


def test_viewer_without_a_display_says_so(capsys, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    code, _, err = hrc(capsys, "run", "--viewer")
    assert code == 2 and "--viewer needs a display" in err


def test_every_skill_is_listed_with_its_ports(capsys):
    code, out, _ = hrc(capsys, "list", "--json")
    assert code == 0
    types = {t["name"]: t for t in json.loads(out)["node_types"]}
    for skill in (
        "move_to",
        "go_home",
        "open_gripper",
        "close_gripper",
        "pick",
        "place",
        "handover",
        "point",
        "gaze",
    ):
        assert skill in types, skill
        ports = {p["name"] for p in types[skill]["ports"]}
        assert "reason" in ports and ("speed" in ports) == (
            skill not in ("gaze", "open_gripper", "close_gripper")
        )
    handover = {p["name"]: p for p in types["handover"]["ports"]}
    assert handover["drop_off_distance"]["choices"] == ["close", "middle", "far"]
    assert {"part", "delay_s", "requested", "max_wait_s", "experience"} <= set(handover)


def test_the_participant_help_names_every_shipped_profile(capsys):
    from hrc.orchestrator.hri.participant import shipped_profiles

    code, out, _ = hrc(capsys, "run", "--help")
    assert code == 0
    text = " ".join(out.split())
    assert shipped_profiles() and all(name in text for name in shipped_profiles())


def test_an_experiment_says_what_it_prints_through_its_summary():
    from hrc.orchestrator.experiments import summary

    def mean(m, sd=0.0):
        return {"mean": m, "sd": sd}

    steps = {s: {"actions": n, "assisted_s": mean(10.0), "exploration_s": mean(12.5)} for s, n in
             (("heater", 4), ("tray", 3), ("ring", 2))}  # fmt: skip
    teacher = {
        "test_queries_per_situation": mean(0.25),
        "match_rate": mean(0.8, 0.1),
        "learned_match_rate": mean(0.9),
        "match_ceiling_one_vector": mean(0.95),
        "handling_by_step": steps,
    }
    figures = {"per_participant": {"alex": teacher}, "targets": {"match_at_least_0.9": False}}
    lines = summary("eirl", figures)
    assert lines[0].startswith(
        "  alex: queries/situation 0.25, match 0.80 ± 0.10 (learned best action 0.90, one-vector ceiling "
        "0.95); assisted/exploring: heater (4)"
    )
    assert "ring (2) 10.0/12.5 s" in lines[0] and lines[1] == "  match_at_least_0.9: False"

    def rate(mean: float, spread: float) -> dict[str, float]:
        return {"mean": mean, "sd": spread}

    person = {
        "online_negative_rate_erao_0_15": rate(0.8, 0.1),
        "online_negative_rate_erao_15_30": rate(0.4, 0.05),
        "online_negative_rate_default_15_30": rate(0.9, 0.1),
        "default_suits": False,
        "target_met": True,
    }
    erao = {"pretrain_final_avg_reward": 0.25, "per_participant": {"cautious": person}}
    assert summary("erao", erao) == [
        "  pretrain_final_avg_reward: 0.250",
        "  cautious: negative rate online, ERAO 0.800 ± 0.100 then 0.400 ± 0.050, default 0.900 ± 0.100 "
        "(default suits: False; target met)",
    ]
    unknown = {**person, "online_negative_rate_erao_15_30": {"mean": None, "sd": None}, "target_met": None}
    assert "then none" in summary("erao", {"per_participant": {"p": unknown}})[0]
    assert summary("erao", {"per_participant": {"p": unknown}})[0].endswith("target does not apply)")


def _every_subclass(cls: type) -> list[type]:
    found = []
    for sub in cls.__subclasses__():
        found += [sub, *_every_subclass(sub)]
    return found


def test_every_kind_of_bad_input_is_exit_2_and_other_errors_exit_1_without_traceback(capsys, monkeypatch):
    import importlib

    from hrc import errors

    for module in ("hrc.skills.motion", "hrc.skills.skill"):  # their errors join the hierarchy
        importlib.import_module(module)
    from hrc.orchestrator import cli

    kinds = sorted({errors.InputError, *_every_subclass(errors.InputError)}, key=lambda c: c.__name__)
    assert {errors.TreeError, errors.SceneError, errors.PolicyError, errors.ParticipantError} <= set(kinds)
    assert errors.UsageError in kinds and errors.RobotSpecError in kinds
    for kind in [*kinds, errors.HrcError]:
        located = issubclass(kind, errors.LocatedError)
        where = errors.Location("t.yaml", 3, 5)
        exc = kind([errors.Diagnostic(where, "bad value 7")]) if located else kind("bad value 7")

        def raising(args, exc=exc):
            raise exc

        monkeypatch.setitem(cli.COMMANDS, "validate", raising)
        code, _, err = hrc(capsys, "validate", "x.yaml")
        expected = 1 if kind is errors.HrcError else 2
        assert code == expected, kind.__name__
        assert "bad value 7" in err and "Traceback" not in err, kind.__name__
        assert ("t.yaml:3:5: error: bad value 7" in err) == located, kind.__name__


def _loaded_by(*argv: str) -> set[str]:
    """The modules ``hrc ARGV`` loads, in a fresh process, beyond those ``import hrc.orchestrator``
    loads (the tree core, which every command needs)."""
    script = (
        "import contextlib, io, sys\n"
        "before = set(sys.modules)\n"
        "from hrc.orchestrator.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    try:\n"
        f"        main({list(argv)!r})\n"
        "    except SystemExit:\n"
        "        pass\n"
        "print('\\n'.join(sorted(set(sys.modules) - before)))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], cwd=REPO, capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    return set(done.stdout.split())


def _under(modules: set[str], *packages: str) -> list[str]:
    return sorted(m for m in modules if any(m == p or m.startswith(p + ".") for p in packages))


#: What no command loads before it runs, and a command that does not use them never.
HEAVY = ("numpy", "py_trees", "mujoco", "mink", "pinocchio", "ruckig", "matplotlib", "tqdm", "starlette")
HEAVY_HRC = (
    "hrc.skills",
    "hrc.scenes",
    "hrc.policies",
    "hrc.orchestrator.monitor",
    "hrc.orchestrator.experiments",
)


def test_help_and_the_parser_load_no_command_and_nothing_heavy():
    loaded = _loaded_by("--help")
    assert _under(loaded, *HEAVY, *HEAVY_HRC) == []
    parser_only = {
        f"hrc.orchestrator.cli{m}" for m in ("", ".args", ".common", ".monitor_options", ".parser")
    }
    # the packages (light: their names load on first use), what stops a run, the World protocol
    light = {"hrc", "hrc.errors", "hrc.orchestrator", "hrc.orchestrator.stopping", "hrc.orchestrator.world"}
    assert _under(loaded, "hrc") == sorted(parser_only | light)
    # a command's help page writes the texts that need more (the shipped profiles) and no more
    loaded = _loaded_by("run", "--help")
    assert _under(loaded, *HEAVY, *HEAVY_HRC, "hrc.orchestrator.cli.run") == []


def test_validate_loads_neither_the_other_commands_nor_the_monitor_nor_the_experiments():
    loaded = _loaded_by("validate", "trees/assembly_demo.yaml", "trees/pick_and_handover.yaml")
    others = [f"hrc.orchestrator.cli.{m}" for m in ("run", "replay", "experiment", "sweep", "progress")]
    assert _under(loaded, "matplotlib", "tqdm", "starlette", "uvicorn", *HEAVY_HRC[3:], *others) == []


def test_the_names_the_cli_had_as_one_module_read_and_patch_where_they_are_now(monkeypatch):
    from hrc.orchestrator import cli
    from hrc.orchestrator.cli import run as run_command
    from hrc.orchestrator.runner import Runner

    assert cli.Runner is Runner and cli._parse_set(["n=4"]) == {"n": 4}
    monkeypatch.setattr(cli, "Runner", object)  # as tests patch what `hrc run` builds
    assert run_command.Runner is object
    monkeypatch.undo()
    assert run_command.Runner is Runner
