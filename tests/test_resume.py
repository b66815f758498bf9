"""Interrupt a small study and resume it with the documented commands (docs/workflow.md).

A study interrupted by Ctrl-C (SIGINT to Snakemake's process group, as a terminal sends it) is
finished by re-running the same command; one killed hard (SIGKILL: a crash, a lost node) needs
``snakemake --unlock`` first. Either way the outputs equal those of an uninterrupted run.
"""

import os
import shutil
import signal
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

from sphablate.study.config import load_config

REPO = Path(__file__).resolve().parents[1]
SYNTHETIC = REPO / "tests" / "data" / "synthetic"
TARGETS = ["results/resume/depths.nc", "results/resume/metrics.csv"]


def _workdir(tmp_path, name):
    work = tmp_path / name
    work.mkdir()
    for item in ("Snakefile", "workflow", "profiles", "config", "data"):
        source = REPO / item
        (shutil.copytree if source.is_dir() else shutil.copy)(source, work / item)
    for path in SYNTHETIC.iterdir():
        shutil.copy(path, work / "data" / "experimental" / path.name)
    config = load_config("config/quick.yaml", root=REPO)
    config.update(study="resume", fluence_points=6, numba_cache_dir=str(REPO / ".numba_cache"))
    config["datasets"] = {"select": ["synthetic_test_515nm_10ns"]}
    config["readings"] = {}
    config["uncertainty"] = None  # the band is not what this test is about (and it costs minutes)
    config["depth_figures"] = []
    (work / "config" / "resume.yaml").write_text(yaml.safe_dump(config))
    return work


def _command(*extra):
    # the documented resume command is this same command, run again
    return ["snakemake", *TARGETS, "--cores", "2", "--configfile", "config/resume.yaml", *extra]


def _interrupt(work, signum):
    """Start the study on one core (one job at a time, so the state it is interrupted in is always the same: one
    finished run, the next in flight), wait for its first finished run, then send ``signum`` to its process group."""
    proc = subprocess.Popen(_command("--cores", "1"), cwd=work, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)
    runs = work / "results" / "resume" / "runs"
    deadline = time.monotonic() + 600
    while not list(runs.rglob("*.nc")) and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    assert proc.poll() is None, "the study finished before it could be interrupted"
    os.killpg(proc.pid, signum)
    proc.wait(timeout=300)
    finished = len(list(runs.rglob("*.nc")))
    assert finished == 1, f"{finished} runs had finished when the study was interrupted (one job at a time: 1)"
    return finished


def _depths(work):
    with xr.open_dataset(work / TARGETS[0]) as ds:
        return {name: ds[name].values.copy() for name in ("ablation_depth", "depth_phase_explosion",
                                                          "depth_evaporation", "n_steps", "energy_balance_error")}


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    work = _workdir(tmp_path_factory.mktemp("resume"), "reference")
    out = subprocess.run(_command(), cwd=work, capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-3000:]
    return _depths(work)


@pytest.mark.slow
@pytest.mark.parametrize("signum, before", [(signal.SIGINT, []), (signal.SIGKILL, ["--unlock"])],
                         ids=["ctrl-c", "hard-kill"])
def test_an_interrupted_study_resumes_to_the_same_outputs(tmp_path, reference, signum, before):
    work = _workdir(tmp_path, "interrupted")
    _interrupt(work, signum)
    if before:  # after a hard kill: snakemake --unlock (same config), then the same command again
        unlock = subprocess.run(_command(*before), cwd=work, capture_output=True, text=True, timeout=300)
        assert unlock.returncode == 0, unlock.stderr[-3000:]
    again = subprocess.run(_command(), cwd=work, capture_output=True, text=True, timeout=900)
    assert again.returncode == 0, again.stderr[-3000:]
    resumed = _depths(work)
    for name, values in reference.items():
        np.testing.assert_array_equal(resumed[name], values, err_msg=name)
    assert not list(work.rglob("*.part")), "a temporary file was left behind"
    done = subprocess.run(_command("-n"), cwd=work, capture_output=True, text=True, timeout=300)
    assert "Nothing to be done" in done.stdout + done.stderr
