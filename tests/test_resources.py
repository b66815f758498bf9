"""Cluster resources of a run estimated from its scene (sphablate.study.run_mem_mb etc.)."""

import pytest

from sphablate.scene import Scene
from sphablate.solver.resources import BASELINE_BYTES, BYTES_PER_PARTICLE, BYTES_PER_PARTICLE_SNAPSHOT
from sphablate.study import (
    EXTRA_STEPS,
    JOB_WRAPPER_MB,
    run_mem_mb,
    run_particles,
    run_runtime_min,
    run_steps,
)
from sphablate.study.resources import RUN_FIXED_SECONDS, _limit_min, _work_seconds, run_scenes

PAPER = {}  # the defaults are the paper's 3D box: 4.8 x 4.8 x 10.4 um at 0.2 um
QUICK_1D = {"domain": {"dimension": 1, "size_um": [6.0], "spacing_um": 0.2}}


def scene(updates=None, **laser):
    data = Scene.from_dict(updates or {}).data
    data["laser"].update(laser)
    return Scene.from_dict(data).data


def test_particles_are_the_box_lattice():
    assert run_particles(scene(PAPER)) == 29952
    nx, ny, nz = Scene.from_dict(QUICK_1D).lattice_shape
    assert run_particles(scene(QUICK_1D)) == nx * ny * nz < 100


def test_steps_grow_with_the_simulated_time():
    short, long = scene(pulse_duration_ns=0.5), scene(pulse_duration_ns=35)
    assert run_steps(short) == 200 + EXTRA_STEPS  # 2 x 0.5 ns / 5 ps (numerics.max_time_step_s)
    assert run_steps(long) == 14000 + EXTRA_STEPS
    # the solver's step counts seen in the studies stay below the estimate
    assert run_steps(short) > 1575 and run_steps(long) > 9738
    later = Scene.from_dict({"numerics": {"end_time_ns": 20}}).data
    assert run_steps(later) > run_steps(scene(pulse_duration_ns=10))


def test_memory_from_particles_and_snapshots():
    small, paper = run_mem_mb(scene(QUICK_1D)), run_mem_mb(scene(PAPER))
    baseline = BASELINE_BYTES / 1e6 + JOB_WRAPPER_MB
    assert baseline < small <= baseline + 100  # 1D: ~the baseline
    assert paper == 900
    assert all(mb % 100 == 0 for mb in (small, paper))
    snaps = Scene.from_dict({"output": {"snapshot_times_ns": [2, 4, 6, 8, 10]}}).data
    extra = 29952 * 5 * BYTES_PER_PARTICLE_SNAPSHOT / 1e6
    assert run_mem_mb(snaps) >= paper + extra - 100
    finer = Scene.from_dict({"domain": {"spacing_um": 0.1}}).data  # 8x the particles
    assert run_mem_mb(finer) >= paper + 7 * 29952 * BYTES_PER_PARTICLE / 1e6 - 100


def test_runtime_from_particles_time_and_threads():
    assert run_runtime_min(scene(QUICK_1D, pulse_duration_ns=35)) == 10  # the floor
    paper_35ns = scene(PAPER, pulse_duration_ns=35)
    one, two = run_runtime_min(paper_35ns, 1), run_runtime_min(paper_35ns, 2)
    assert (one, two) == (27, 15)
    assert run_runtime_min(scene(PAPER, pulse_duration_ns=10), 2) <= two
    finer = Scene.from_dict({"domain": {"spacing_um": 0.1}}).data
    assert run_runtime_min(finer, 2) > 2 * run_runtime_min(scene(PAPER), 2)
    assert run_runtime_min(scene(PAPER), 0) == run_runtime_min(scene(PAPER), 1)  # threads >= 1


@pytest.mark.parametrize("config", ["config/config.yaml", "config/quick.yaml"])
def test_every_run_of_the_studies_fits_a_small_node(config):
    """The requests stay modest: every run of both studies fits a 4 GB, 3-hour slot (upper estimates: the
    predictions of the experiments' pulses, each duration its FWHM and so a 2.235x longer window, estimate up to
    2.3 h for the refinement of the 35 ns column to 0.00625 um)."""
    from sphablate.study import make_plan
    from sphablate.study.config import load_config

    plan = make_plan(load_config(config))
    for run in plan.runs.values():
        scenes = run_scenes(run)  # a prediction: its column at every spacing of the refinement
        assert all(500 <= run_mem_mb(scene) <= 4000 for scene in scenes)
        assert 10 <= _limit_min(RUN_FIXED_SECONDS + sum(_work_seconds(scene, 2) for scene in scenes)) <= 180
