"""The small study through a real single-node SLURM equals the same study run locally.

The test installs Debian's slurm-wlm and munge when missing (apt-get, as root), starts munged,
slurmctld and slurmd for localhost with every file under a temporary folder
(tests/slurm/localslurm.py), runs the study of tests/slurm/study.yaml once with the local
executor and once with ``--workflow-profile profiles/slurm`` (the shipped profile,
unchanged), each in its own copy of the workflow with its own copy of the session's numba cache (warm
when the session has compiled the kernels: the test is of the workflow, not of the compile), and checks:

- every SLURM job of the study completed, the simulate jobs asked for the CPUs, memory and
  time that the rule computes from the scene (2 CPUs for the 3D run on 2 numba threads);
- ``depths.nc`` of the SLURM run equals the local run's (all but the wall times).

The daemons are ended by the fixture's finalizer (and ``atexit``, and on SIGTERM), with every
process they started. It skips with the reason where it cannot run: not root, no package
access, the executor plugin not installed (``pip install -e ".[slurm]"``), a SLURM of the
machine's own configured (/etc/slurm/slurm.conf); ``SPHABLATE_SKIP_SLURM=1`` skips it too.
See docs/cluster.md for the configuration and why each setting is there.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent / "slurm"))
import localslurm  # noqa: E402

from sphablate import _cache  # noqa: E402
from sphablate.study.config import load_config  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
STUDY = "slurmtest"
CONFIGS = ["config/quick.yaml", "config/slurmtest.yaml"]
TARGETS = [f"results/{STUDY}/depths.nc", f"results/{STUDY}/runs/515nm_10ns/evolution/F7p500.nc"]
# tests/slurm/study.yaml: 4 predictions into depths.nc + the evolution run, in simulate jobs
N_RUNS = 5
# A failure, not a pass, when a run has not finished by then (the study takes ~1-3 min).
RUN_LIMIT_S = 600

pytestmark = pytest.mark.slow


def _skip_reason() -> str | None:
    if os.environ.get("SPHABLATE_SKIP_SLURM", "") not in ("", "0"):
        return "SPHABLATE_SKIP_SLURM is set"
    if not sys.platform.startswith("linux"):
        return "a local SLURM needs Linux"
    if os.geteuid() != 0:
        return "not root: cannot install slurm-wlm/munge or run slurmd"
    if importlib.util.find_spec("snakemake_executor_plugin_slurm") is None:
        return 'snakemake-executor-plugin-slurm not installed (pip install -e ".[slurm]")'
    return None


@pytest.fixture(scope="module")
def slurm(tmp_path_factory):
    reason = _skip_reason()
    if reason:
        pytest.skip(reason)
    try:
        localslurm.ensure_packages()
    except localslurm.SlurmUnavailable as exc:
        pytest.skip(f"no SLURM on this machine: {exc}")
    cluster = localslurm.LocalSlurm(tmp_path_factory.mktemp("slurm"))
    previous = signal.getsignal(signal.SIGTERM)

    def on_term(signum, frame):  # a killed test run still ends the daemons (finalizer, atexit)
        raise SystemExit(128 + signum)

    signal.signal(signal.SIGTERM, on_term)
    try:
        try:
            cluster.start()
        except localslurm.SlurmUnavailable as exc:
            pytest.skip(f"no SLURM on this machine: {exc}")
        yield cluster
    finally:
        cluster.stop()
        signal.signal(signal.SIGTERM, previous)
    assert cluster.marked_pids() == [], "processes of the test cluster outlived it"
    assert not (localslurm.SYSTEM_CONF.is_symlink() and Path(os.readlink(localslurm.SYSTEM_CONF)) == cluster.conf)


def _workflow_copy(dest: Path) -> Path:
    """Snakefile, workflow/, profiles/, config/, data/ in ``dest``: a working directory of its own."""
    dest.mkdir(parents=True)
    shutil.copy2(ROOT / "Snakefile", dest / "Snakefile")
    ignore = shutil.ignore_patterns("__pycache__", ".ipynb_checkpoints")
    for sub in ("workflow", "profiles", "config", "data"):
        shutil.copytree(ROOT / sub, dest / sub, ignore=ignore)
    shutil.copy2(ROOT / "tests" / "slurm" / "study.yaml", dest / "config" / "slurmtest.yaml")
    session_cache = Path(_cache.configure_numba_cache())
    if session_cache.is_dir():  # the rule's numba_cache_dir (.numba_cache) keyed by the same source digest
        shutil.copytree(session_cache, dest / ".numba_cache" / session_cache.name)
    return dest


def _snakemake(workdir: Path, args: list[str], env: dict, cluster=None) -> float:
    """Run snakemake in ``workdir``; its wall time [s]. Fails with the logs if it fails or hangs."""
    env = {**env}
    env.pop("SPHABLATE_CACHE_DIR", None)  # the rule sets it from config numba_cache_dir
    cmd = [sys.executable, "-m", "snakemake", *args, "--configfile", *CONFIGS, "--", *TARGETS]
    t0 = time.monotonic()
    try:
        result = subprocess.run(cmd, cwd=workdir, env=env, stdin=subprocess.DEVNULL, capture_output=True,
                                text=True, timeout=RUN_LIMIT_S)
    except subprocess.TimeoutExpired as exc:
        err = exc.stderr.decode(errors="replace") if isinstance(exc.stderr, bytes) else (exc.stderr or "")
        extra = ""
        if cluster is not None:
            extra = _run(["squeue", "--states=all", "-o", "%i %j %k %T %r %C %m %l"], cluster).stdout
            extra += "\n" + cluster.logs()
        pytest.fail(f"snakemake {' '.join(args)} did not finish in {RUN_LIMIT_S} s (hang):\n"
                    f"{err[-4000:]}\n{extra}")
    wall = time.monotonic() - t0
    if result.returncode != 0:
        found = sorted(workdir.glob(".snakemake/slurm_logs/**/*.log"))
        logs = "".join(f"\n--- {p}\n{p.read_text()[-2000:]}" for p in found)
        pytest.fail(f"snakemake {' '.join(args)} failed ({result.returncode}):\n{result.stderr[-6000:]}{logs}")
    return wall


def _run(cmd, cluster):
    return subprocess.run(cmd, env=cluster.env(), stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)


def _jobs(cluster) -> list[dict]:
    """Every job the cluster saw: id, name, comment (the plugin's rule_<rule>_wildcards_...),
    state, CPUs, memory, time limit."""
    out = _run(["squeue", "--states=all", "--noheader", "-o", "%i|%j|%k|%T|%C|%m|%l"], cluster).stdout
    keys = ("id", "name", "comment", "state", "cpus", "mem", "limit")
    return [dict(zip(keys, line.split("|"))) for line in out.strip().splitlines()]


def _comparable(path: Path):
    import xarray as xr

    with xr.open_dataset(path) as ds:
        ds = ds.load()
    # wall times and the creation time in 'history' differ between any two runs; everything else must not
    ds.attrs.pop("history", None)
    return ds.drop_vars([v for v in ds.data_vars if "wall_time" in v])


def test_small_study_through_slurm_equals_local(slurm, tmp_path, capsys):
    import xarray as xr

    from sphablate.study import make_plan, run_mem_mb
    from sphablate.study.resources import job_requests

    local_dir = _workflow_copy(tmp_path / "local")
    slurm_dir = _workflow_copy(tmp_path / "slurm")

    local_s = _snakemake(local_dir, ["--cores", "2"], dict(os.environ))
    slurm_s = _snakemake(slurm_dir, ["--workflow-profile", "profiles/slurm"], slurm.env(), cluster=slurm)
    with capsys.disabled():
        print(f"\n[test_slurm] small study, wall time: local (--cores 2) {local_s:.0f} s, "
              f"SLURM (profiles/slurm) {slurm_s:.0f} s")

    # the jobs went through SLURM and completed, with the resources the rules ask for
    jobs = _jobs(slurm)
    assert jobs, "SLURM saw no job"
    assert {job["state"] for job in jobs} == {"COMPLETED"}, jobs
    simulate = [job for job in jobs if job["comment"].startswith("rule_simulate")]
    config = load_config(*CONFIGS, root=slurm_dir)
    plan = make_plan(config, basedir=slurm_dir)
    assert len(plan.runs) == N_RUNS
    assert len(simulate) == N_RUNS, [job["comment"] for job in jobs]  # one SLURM job per run
    assert any(job["comment"].startswith("rule_depths") for job in jobs)
    evolution = [job for job in simulate if "_evolution_" in job["comment"]]
    assert len(evolution) == 1, simulate
    assert evolution[0]["cpus"] == "2"  # 3D run: 2 numba threads = 2 CPUs per task
    assert evolution[0]["mem"] == f"{run_mem_mb(plan.evolution.scene)}M"
    threads = {int(key[0]): value for key, value in config["threads"].items()}
    requests = job_requests(plan.evolution, threads, config["particles_per_thread"])
    assert evolution[0]["limit"] == f"{requests['runtime']}:00"
    assert all(job["cpus"] == "1" for job in simulate if job not in evolution)

    # the same numbers as the local run
    local, remote = (_comparable(d / TARGETS[0]) for d in (local_dir, slurm_dir))
    xr.testing.assert_identical(local, remote)
    assert np.isfinite(local["ablation_depth"].values).any()
    with xr.open_dataset(local_dir / TARGETS[1]) as a, xr.open_dataset(slurm_dir / TARGETS[1]) as b:
        assert a.attrs["n_steps"] == b.attrs["n_steps"]
        for name in a.data_vars:
            np.testing.assert_array_equal(a[name].values, b[name].values, err_msg=name)

