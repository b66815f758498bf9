"""Verification of the SPH solver: conservation, an analytic solution, the energy audit, symmetry, threads."""

import numba
import numpy as np
import pytest

from sphablate import materials
from sphablate.physics.laser import fluence_between, intensity, peak_intensity
from sphablate.solver import Run, simulate
from sphablate.solver import threads as thread_choice
from sphablate.solver.lattice import ACTIVE
from sphablate.verification.duhamel import surface_temperature

K, RHO, CP = 237.0, 2700.0, 897.0  # the material's 300 K values, used by constant-property runs


def test_pulse_delivers_the_fluence_and_its_peak():
    F, tau = 5.0e4, 0.5e-9  # 5 J/cm2, 0.5 ns: C4 says 21.5 GW/cm2
    assert peak_intensity(F, tau) / 1e13 == pytest.approx(21.5, abs=0.05)
    assert fluence_between(0.0, tau, F, tau) == pytest.approx(F, rel=1e-12)
    # midpoint rule: the window cuts the profile off at t = tau, where I jumps from 0.117 I_max to 0
    edges = np.linspace(0.0, tau, 200001)
    mid = 0.5 * (edges[1:] + edges[:-1])
    assert np.sum([intensity(x, F, tau) for x in mid]) * (tau / mid.size) == pytest.approx(F, rel=1e-8)
    assert intensity(0.5 * tau, F, tau) == pytest.approx(peak_intensity(F, tau), rel=1e-14)


@pytest.mark.parametrize("dimension,size", [(1, [4.0]), (2, [2.0, 3.0]), (3, [1.6, 1.6, 2.0])])
def test_conduction_conserves_enthalpy_to_round_off(make_scene, pure_conduction, dimension, size):
    """No sources, insulated box, random initial field: sum m h is constant over 300 steps."""
    scene = make_scene(
        domain={"dimension": dimension, "size_um": size, "boundary_layers": 0},
        laser={"fluence_J_cm2": 0.0},
        physics={**pure_conduction, "temperature_dependent_properties": True},
        numerics={"reduce": False},
    )
    run = Run(scene)
    rng = np.random.default_rng(1)
    run.particles.h[:] = rng.uniform(0.0, run.material.enthalpy(900.0), run.particles.h.size)
    before = run.enthalpy_inventory()
    run.advance_to(1e-9)
    assert run.n_steps >= 200
    assert abs(run.enthalpy_inventory() - before) <= 1e-12 * before
    initial_spread = np.std(run.material.temperature(rng.uniform(0.0, run.material.enthalpy(900.0), 100)))
    assert run.fields.T.std() < 0.5 * initial_spread


def test_1d_surface_temperature_converges_to_the_analytic_solution(make_scene, pure_conduction):
    """Constant properties, no removal, 1D: surface temperature against the Duhamel integral.

    h/dx = 2 makes the lattice second moment exactly 1, so the remaining error is the
    surface discretisation (energy absorbed over the top spacing, particle centre at dx/2),
    which the measured order (~0.8-1) confirms.
    """
    errors = []
    spacings = [0.2, 0.1, 0.05]
    for dx in spacings:
        scene = make_scene(domain={"dimension": 1, "size_um": [8.0], "spacing_um": dx, "smoothing_length_ratio": 2.0},
                           laser={"fluence_J_cm2": 0.5, "pulse_duration_ns": 10.0, "wavelength_nm": 1064.0},
                           physics=pure_conduction, output={"probe_depths_um": [0.0]})
        ds = simulate(scene)
        late = ds.time.values >= 2e-9
        exact = surface_temperature(ds.time.values[late], 0.5e4, 10e-9, ds.attrs["solid_reflectivity"], K, RHO, CP)
        assert exact.max() < 933.0  # stays solid: the analytic solution applies
        errors.append(np.max(np.abs(ds.surface_temperature.values[late] - exact)) / np.max(exact - 300.0))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert errors[-1] < 0.025, errors
    assert np.all(orders > 0.7), f"observed orders {orders}, errors {errors}"


@pytest.mark.parametrize("overrides", [
    {},
    {"laser": {"fluence_J_cm2": 20.0, "pulse_duration_ns": 0.5, "wavelength_nm": 1064.0},
     "domain": {"dimension": 1, "size_um": [10.0]}},
    {"numerics": {"surface_detection": "divergence"}},
    {"physics": {"density_in_conduction": "lattice"}},
    {"physics": {"dielectric_transition_pairs": "particle"}},
    {"laser": {"fluence_J_cm2": 15.0}, "domain": {"dimension": 1, "size_um": [8.0]},
     "numerics": {"free_surface": "mirror", "laser_absorption": "beer_lambert", "surface_temperature": "extrapolated"}},
    {"laser": {"fluence_J_cm2": 15.0}, "domain": {"dimension": 3, "size_um": [1.6, 1.6, 6.0]},
     "numerics": {"free_surface": "mirror", "laser_absorption": "beer_lambert"}},
], ids=["default", "short_pulse_phase_explosion", "divergence", "lattice_density", "paper_pairs",
        "mirror_beer_lambert_extrapolated", "mirror_beer_lambert_3d"])
def test_energy_audit_closes_with_every_source(make_scene, overrides):
    """Absorbed = enthalpy change + evaporated + ejected + boundary sink + losses, to round-off."""
    base = {"domain": {"dimension": 1, "size_um": [4.0]}, "material": "aluminium_zhong2024_calibrated"}
    for key, value in overrides.items():
        base[key] = value
    ds = simulate(make_scene(**base))
    assert ds["absorbed_energy"] > 0
    assert ds["evaporation_latent_energy"] > 0
    assert abs(float(ds["energy_balance_error"])) < 1e-10
    fluence = base.get("laser", {}).get("fluence_J_cm2", 7.5) * 1e4
    assert float(ds["incident_energy"]) == pytest.approx(fluence, rel=1e-12)
    assert float(ds["ablation_depth"]) == pytest.approx(float(ds["depth_phase_explosion"] + ds["depth_evaporation"]))


def test_short_intense_pulse_ejects_by_phase_explosion(make_scene):
    ds = simulate(make_scene(domain={"dimension": 1, "size_um": [4.0]}, material="aluminium_zhong2024_calibrated",
                             laser={"fluence_J_cm2": 20.0, "pulse_duration_ns": 0.5, "wavelength_nm": 1064.0}))
    assert float(ds["depth_phase_explosion"]) >= 0.2e-6
    assert np.all(np.diff(ds["depth"].values) >= 0)  # the surface only recedes
    assert float(ds["ejected_enthalpy"]) > 0


def _small_3d(make_scene, **extra):
    return make_scene(domain={"dimension": 3, "size_um": [2.4, 2.4, 2.4], "spacing_um": 0.2},
                      laser={"fluence_J_cm2": 6.0, "pulse_duration_ns": 2.0}, **extra)


def test_3d_is_mirror_symmetric_in_x_and_y(make_scene):
    run = Run(_small_3d(make_scene, numerics={"reduce": False}))
    run.advance_to(2e-9)
    nx, ny, nz = run.lattice.shape
    T = run.fields.T.reshape(nx, ny, nz)
    assert T.max() > 1500.0  # melted: the nonlinear properties are exercised
    scale = T.max()
    for mirrored in (T[::-1], T[:, ::-1], np.swapaxes(T, 0, 1)):
        assert np.max(np.abs(T - mirrored)) <= 1e-11 * scale


def test_results_identical_with_one_and_two_threads(make_scene):
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba has a single thread on this machine")
    # 8,000 particles: large enough that the solver uses both threads
    scene = make_scene(domain={"dimension": 3, "size_um": [4.0, 4.0, 4.0], "spacing_um": 0.2},
                       laser={"fluence_J_cm2": 6.0, "pulse_duration_ns": 1.0}, numerics={"reduce": False})
    results = []
    before = numba.get_num_threads()
    try:
        for threads in (1, 2):
            numba.set_num_threads(threads)
            thread_choice.set_thread_choice(threads)  # exactly this count (auto would choose for itself)
            run = Run(scene)
            run.advance_to(1e-9)
            assert run.threads == threads
            ps = run.particles
            results.append((ps.h.copy(), ps.mfrac.copy(), ps.state.copy(), run.n_steps))
    finally:
        numba.set_num_threads(before)
    (h1, m1, s1, n1), (h2, m2, s2, n2) = results
    assert n1 == n2
    assert np.array_equal(h1, h2) and np.array_equal(m1, m2) and np.array_equal(s1, s2)


def test_no_removal_below_threshold(make_scene):
    """A pulse that does not melt removes nothing: depth exactly zero, no mass lost."""
    ds = simulate(make_scene(domain={"dimension": 1, "size_um": [4.0]}, laser={"fluence_J_cm2": 0.3}))
    assert float(ds["ablation_depth"]) == 0.0
    assert float(ds["evaporation_latent_energy"]) == 0.0
    assert float(ds["peak_surface_temperature"]) < materials.load("aluminium").melting_point


def test_boundary_particles_stay_at_300K_and_absorb_heat(make_scene):
    run = Run(make_scene(domain={"dimension": 2, "size_um": [2.0, 2.0], "spacing_um": 0.2},
                         laser={"fluence_J_cm2": 4.0, "pulse_duration_ns": 2.0}))
    run.advance_to(2e-9)
    boundary = run.particles.state != ACTIVE
    assert np.all(run.fields.T[boundary] == 300.0)
    assert run.audit.sink > 0


@pytest.mark.slow
def test_melting_surface_temperature_converges_to_the_finite_volume_reference(make_scene):
    """515 nm, 10 ns, 2 J/cm2, no removal (the surface melts): the SPH surface particle's peak
    temperature against an independent finite-volume solution of the same 1D problem with the same
    material laws (sphablate.verification.finite_volume, converged to ~0.03 % on its nm grid).

    Measured (docs/solver.md, Verification): error of the peak rise -24.3 / -11.1 / -4.9 % at
    dx = 0.2 / 0.1 / 0.05 um, observed order 1.1-1.2 (the particle is the mean over its spacing
    of a profile that is steepest at the surface).
    """
    from sphablate.verification.finite_volume import geometric_grid, solve_column

    laser = {"wavelength_nm": 515, "pulse_duration_ns": 10, "fluence_J_cm2": 2.0}
    physics = {"evaporation": False, "phase_explosion": False}
    reference = solve_column(make_scene(laser=laser, physics=physics, domain={"dimension": 1, "size_um": [8.0]}),
                             geometric_grid(7.6e-6, 8e-9))
    assert reference["peak_surface_temperature"] > 1000.0  # melted (T_m = 933 K)
    audit = reference["absorbed"] - reference["surface_loss"] - reference["bottom_sink"] - reference["enthalpy_change"]
    assert abs(audit) < 1e-12 * reference["absorbed"]
    errors = []
    for dx in (0.2, 0.1, 0.05):
        ds = simulate(make_scene(laser=laser, physics=physics, domain={
            "dimension": 1, "size_um": [8.0], "spacing_um": dx, "boundary_layers": round(0.4 / dx)}))
        rise = reference["peak_surface_temperature"] - 300.0
        errors.append((float(ds["peak_surface_temperature"]) - reference["peak_surface_temperature"]) / rise)
    orders = np.log2(np.abs(errors[:-1]) / np.abs(errors[1:]))
    assert -0.30 < errors[0] < -0.15, errors
    assert abs(errors[-1]) < 0.06, errors
    assert np.all(orders >= 0.8), (errors, orders)


def test_results_do_not_depend_on_the_steps_per_kernel_call(make_scene, monkeypatch):
    """A large box reports progress after fewer steps per kernel call (run.PARTICLE_STEPS_PER_CALL): the same run."""
    from sphablate.solver import run as run_module

    scene = make_scene(domain={"dimension": 3, "size_um": [1.6, 1.6, 4.0]}, laser={"pulse_duration_ns": 2.0})
    reference = simulate(scene)
    monkeypatch.setattr(run_module, "PARTICLE_STEPS_PER_CALL", 7 * 1280)  # 7 steps per call on 1,280 particles
    chunked = simulate(scene)
    assert chunked.attrs["n_steps"] == reference.attrs["n_steps"]
    for name in ("ablation_depth", "peak_surface_temperature", "surface_temperature", "depth"):
        np.testing.assert_array_equal(chunked[name].values, reference[name].values, err_msg=name)
