"""Numerical stability at the corners of the parameter space (small, fast scenes)."""

import numpy as np
import pytest

from sphablate.scene import Scene
from sphablate.solver import Run, simulate
from sphablate.solver.lattice import ACTIVE

COLUMN = {"dimension": 1, "size_um": [6.0], "spacing_um": 0.2}


def _check_run(scene):
    """Run a scene and check what every run must satisfy; returns the Run."""
    run = Run(scene)
    run.advance_to(scene.end_time_s)
    from sphablate.solver.output import energy_audit

    terms, error = energy_audit(run)
    assert np.all(np.isfinite(run.particles.h)) and np.all(np.isfinite(run.fields.T))
    assert abs(error) < 1e-9, f"energy audit error {error}"
    in_target = run.particles.state == ACTIVE
    limit = run.material.critical_temperature + scene.get("numerics.max_temperature_change_K")
    assert in_target.any(), "the column was ablated to its bottom: make it deeper"
    assert run.fields.T[in_target].max() <= limit, f"a particle in the target at {run.fields.T[in_target].max():.0f} K"
    assert np.all((run.particles.mfrac >= 0) & (run.particles.mfrac <= 1))
    return run


@pytest.mark.parametrize("pulse,fluence", [(0.5, 20.0), (0.5, 100.0), (35.0, 46.5), (10.0, 35.0)],
                         ids=["0.5ns_20J", "0.5ns_100J_430GW", "35ns_46.5J", "10ns_35J"])
def test_extreme_pulses_stay_finite_and_conserve_energy(pulse, fluence):
    scene = Scene.from_dict({"laser": {"wavelength_nm": 1064, "pulse_duration_ns": pulse, "fluence_J_cm2": fluence},
                             "domain": {**COLUMN, "size_um": [24.0]}})
    run = _check_run(scene)
    assert run.column_depths()[0].mean() > 0


def test_below_threshold_nothing_is_removed_in_1d_2d_3d():
    for domain in (COLUMN, {"dimension": 2, "size_um": [2.0, 3.0], "spacing_um": 0.2},
                   {"dimension": 3, "size_um": [1.6, 1.6, 2.0], "spacing_um": 0.2}):
        run = _check_run(Scene.from_dict({"laser": {"fluence_J_cm2": 0.5}, "domain": domain}))
        assert run.column_depths()[0].max() == 0.0
        assert np.all(run.particles.mfrac == 1.0) and np.all(run.particles.state <= 1)
        assert run.audit.evaporation_latent == 0.0  # no mass left


def test_ten_times_the_default_time_step_is_kept_stable_by_the_adaptive_limits():
    base = Scene.from_dict({"laser": {"pulse_duration_ns": 10.0, "fluence_J_cm2": 15.0}, "domain": COLUMN})
    default = _check_run(base)
    coarse = _check_run(base.with_updates({"numerics.max_time_step_s": 5.0e-11}))
    assert coarse.n_steps < default.n_steps
    d0, d1 = default.column_depths()[0].mean(), coarse.column_depths()[0].mean()
    assert d1 == pytest.approx(d0, rel=0.05)


@pytest.mark.parametrize("spacing", [0.4, 0.05])
def test_coarsest_and_finest_spacing(spacing):
    size = 6.0 if spacing == 0.4 else 3.0
    _check_run(Scene.from_dict({"laser": {"pulse_duration_ns": 0.5, "wavelength_nm": 1064, "fluence_J_cm2": 10.0},
                                "domain": {"dimension": 1, "size_um": [size], "spacing_um": spacing}}))


def test_depth_does_not_decrease_with_fluence():
    depths = []
    for fluence in (2.0, 5.0, 10.0, 15.0, 20.0):
        ds = simulate(
            Scene.from_dict(
                {"laser": {"pulse_duration_ns": 0.5, "wavelength_nm": 1064, "fluence_J_cm2": fluence}, "domain": COLUMN}
            )
        )
        depths.append(float(ds["ablation_depth"]))
    assert np.all(np.diff(depths) >= 0), depths
