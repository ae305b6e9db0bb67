"""``hrc experiment NAME --ray ADDRESS`` (issue 25): a real two-node Ray cluster on this machine's
loopback (``ray start --head``, and a second node joined with ``ray start --address``) runs a quick
experiment's units; its figures are the local run's for the same seeds."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from cli_run import tiny_experiment
from golden import never_flipping_teacher, same_as_saved

from hrc.orchestrator.experiments import transparency

ray = pytest.importorskip("ray", reason="the [ray] extra is not installed")

HEAD, NODE, PORT = "127.0.0.2", "127.0.0.3", 6391  # loopback addresses: Ray keeps them as given
TINY = {"epochs": 6, "period_s": 0.05, "horizon_s": 16.0}  # as tests/test_experiment_transparency.py


#: Ray turns token authentication on when it finds ~/.ray/auth_token (which a local ray.init
#: writes) and then refuses a node that joins without it: the test cluster runs without, all of it.
ENV = {"RAY_USAGE_STATS_ENABLED": "0", "RAY_AUTH_MODE": "disabled"}


def _ray(*args: str) -> None:
    command = Path(sys.executable).with_name("ray")
    exe = str(command) if command.exists() else shutil.which("ray") or "ray"
    done = subprocess.run(
        [exe, *args], timeout=120, env={**os.environ, **ENV}, capture_output=True, text=True
    )
    assert done.returncode == 0, f"ray {' '.join(args)}: {done.stderr[-2000:]}"


@pytest.fixture(scope="module")
def cluster():
    with pytest.MonkeyPatch.context() as patch:
        for key, value in ENV.items():  # the driver, this process, too
            patch.setenv(key, value)
        _ray("start", "--head", f"--node-ip-address={HEAD}", f"--port={PORT}", "--num-cpus=1",
             "--include-dashboard=false", "--disable-usage-stats")  # fmt: skip
        try:
            _ray("start", f"--address={HEAD}:{PORT}", f"--node-ip-address={NODE}", "--num-cpus=1")
            yield f"{HEAD}:{PORT}"
        finally:
            _ray("stop", "--force")


def test_a_quick_experiment_on_a_two_node_cluster_gives_the_local_runs_figures(cluster, tmp_path):
    person = never_flipping_teacher(tmp_path)  # the same teacher as the local run's saved figures
    code, _, figures = tiny_experiment(
        transparency, TINY, tmp_path / "out", [person], "--seeds", "1", "--ray", cluster
    )
    assert code == 0
    runner = figures["runner"]
    units = len(transparency.CONDITIONS)  # one teacher, one seed: a session per condition
    assert runner["backend"] == f"ray ({cluster})" and runner["ran"] == runner["units"] == units
    assert runner["nodes"] == 2  # one CPU a node: six units at once go to both
    assert same_as_saved("transparency", figures) == []
    assert not ray.is_initialized()  # the driver left the cluster


def test_a_sweep_on_the_cluster_gives_the_local_sweeps_table(capsys, cluster, tmp_path):
    import csv

    from cli_run import hrc

    tables = {}
    for where, flags in (("local", ()), ("ray", ("--ray", cluster))):
        out = tmp_path / where
        code, _, err = hrc(capsys, "sweep", "assembly_demo", "--out", str(out), "--seeds", "2",
                           "--set", "period=0.05,0.1", *flags)  # fmt: skip
        assert code == 0, err
        with (out / "units.csv").open() as f:
            tables[where] = [
                {k: v for k, v in row.items() if k != "wall_time_s"} for row in csv.DictReader(f)
            ]
    assert tables["ray"] == tables["local"] and len(tables["local"]) == 4


def test_a_cluster_that_is_not_there_is_said_at_once_and_nothing_is_written(capsys, tmp_path):
    from cli_run import hrc

    out = tmp_path / "out"
    code, _, err = hrc(capsys, "experiment", "tlpc", "--quick", "--out", str(out), "--ray", f"{HEAD}:6399")
    assert code == 2 and "no Ray cluster answers there" in err and "ray start --head --port 6399" in err
    assert not out.exists()
    code, _, err = hrc(capsys, "experiment", "tlpc", "--quick", "--out", str(out), "--ray", "nonsense")
    assert code == 2 and "expected HOST:PORT" in err
