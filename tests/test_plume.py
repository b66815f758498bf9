"""Plume shielding (physics.plume_shielding): the vapour's Saha ionisation and inverse bremsstrahlung
against hand calculations, the limit with nothing removed, monotone attenuation, and the energy audit."""

import math

import numpy as np
import pytest

from sphablate import materials
from sphablate.physics import plume
from sphablate.physics.constants import BOLTZMANN, ELECTRON_MASS
from sphablate.scene import SceneError
from sphablate.solver import simulate

P = materials.load("aluminium").params


def test_free_free_coefficient_is_rybicki_lightman_by_hand():
    """alpha_ff = 3.692e8 T^-1/2 n_e n_i nu^-3 (1 - exp(-h nu / kT)) cm^-1 (cgs, Eq. 5.18b): 34.5 cm^-1 before the
    stimulated-emission factor at 11600 K, n_e = n_i = 1.5e19 cm^-3, 1064 nm; the kernel's electron-ion term at the
    same electron density (its Saha fraction x of a vapour of n = 1.5e25 m^-3 / x) equals it."""
    T, n_e_cgs, nu = 11600.0, 1.5e19, 2.99792458e10 / 1064e-7
    stimulated = 1.0 - math.exp(-6.62607015e-27 * nu / (1.380649e-16 * T))
    by_hand_per_cm = 3.692e8 * n_e_cgs**2 / (math.sqrt(T) * nu**3) * stimulated
    assert by_hand_per_cm == pytest.approx(34.5 * stimulated, rel=2e-3)
    p = P._replace(electron_neutral_cross_section=0.0)
    n = 1.5e25
    for _ in range(60):  # fixed point: the total density whose Saha electrons are 1.5e25 m^-3
        n = 1.5e25 / plume.saha_ionisation_fraction(n, T, p)
    assert plume.saha_ionisation_fraction(n, T, p) * n == pytest.approx(1.5e25, rel=1e-12)
    assert plume.inverse_bremsstrahlung_coefficient(n, T, 1064e-9, p) == pytest.approx(by_hand_per_cm * 100, rel=1e-6)


def test_fixed_vapour_column_transmits_the_textbook_beer_lambert_value():
    """A slab of N atoms/m2 over H at T: Tr = exp(-alpha H), alpha from Saha x and both IB terms by hand."""
    T, n, H = 9000.0, 1e25, 20e-6
    h = 6.62607015e-34
    S = 2 * P.partition_ratio * (2 * math.pi * ELECTRON_MASS * BOLTZMANN * T / h**2) ** 1.5 * math.exp(
        -P.ionisation_energy / (BOLTZMANN * T))
    x = (-S / n + math.sqrt((S / n) ** 2 + 4 * S / n)) / 2  # root of x^2 / (1 - x) = S / n
    assert x**2 / (1 - x) == pytest.approx(S / n, rel=1e-9)
    nu = 299792458.0 / 1064e-9
    stim = 1 - math.exp(-h * nu / (BOLTZMANN * T))
    n_e, n_0 = x * n, (1 - x) * n
    alpha = stim * (3.692e-2 * n_e**2 / (math.sqrt(T) * nu**3) + P.electron_neutral_cross_section * n_e * n_0)
    tau = plume.vapour_optical_depth(n * H, H, T, 1064e-9, P)
    assert plume.saha_ionisation_fraction(n, T, P) == pytest.approx(x, rel=1e-9)
    assert math.exp(-tau) == pytest.approx(math.exp(-alpha * H), rel=1e-9)


def test_saha_fraction_rises_with_temperature_and_falls_with_density():
    x_T = [plume.saha_ionisation_fraction(1e25, T, P) for T in (3000, 6000, 12000, 24000)]
    x_n = [plume.saha_ionisation_fraction(n, 12000, P) for n in (1e22, 1e24, 1e26)]
    assert np.all(np.diff(x_T) > 0) and np.all(np.diff(x_n) < 0)
    assert 0 < min(x_T) and max(x_T) < 1


def test_plume_temperature_inverts_the_energy_per_atom():
    for n, T in [(1e24, 5000.0), (1e26, 20000.0), (1e22, 80000.0)]:
        e = plume.energy_per_atom(n, T, P)
        assert plume.plume_temperature(e, n, P) == pytest.approx(T, rel=1e-9)


@pytest.mark.parametrize("column", ["atoms", "thickness_fixed_density"])
def test_attenuation_is_monotone_in_the_removed_column(column):
    """More vapour in the beam (at fixed T), or the same density over a longer path: lower transmission."""
    T, H = 8000.0, 10e-6
    atoms = np.geomspace(1e18, 1e23, 12)
    if column == "atoms":
        tau = [plume.vapour_optical_depth(N, H, T, 532e-9, P) for N in atoms]
    else:
        tau = [plume.vapour_optical_depth(1e25 * h, h, T, 532e-9, P) for h in np.geomspace(1e-7, 1e-3, 12)]
    assert np.all(np.diff(tau) > 0)


def test_droplet_absorption_is_the_rayleigh_limit():
    """kappa = 6 pi Im[(eps - 1)/(eps + 2)] / (lambda rho); a non-absorbing index gives 0."""
    m, rho, wl = complex(2.0, 10.0), 2000.0, 1e-6
    eps = m * m
    assert plume.droplet_mass_absorption(m, rho, wl) == pytest.approx(
        6 * math.pi / (wl * rho) * ((eps - 1) / (eps + 2)).imag, rel=1e-12)
    assert plume.droplet_mass_absorption(complex(1.5, 0.0), rho, wl) == 0.0


@pytest.mark.parametrize("wavelength_nm", [515, 1064])
def test_mie_droplets_tend_to_the_rayleigh_limit_and_to_geometric_optics(wavelength_nm):
    """Mie spheres (miepython, an independent implementation) of the liquid at 0.91 T_c: at 1 nm within 0.05 % of
    the Rayleigh formula, the difference falling as a^2 (the size correction's order: 1 against 0.5 nm, 4x within
    2 %); far above the wavelength the efficiencies settle, so the attenuation per mass falls as 1 / a (5 against
    10 um within 5 %)."""
    mat = materials.load("aluminium")
    T, wl = mat.phase_explosion_temperature, wavelength_nm * 1e-9
    index, rho = complex(*mat.refractive_index(T, wl)), float(mat.density(T))
    rayleigh = plume.droplet_mass_attenuation(index, rho, wl)
    assert rayleigh == plume.droplet_mass_absorption(index, rho, wl)
    error = [plume.droplet_mass_attenuation(index, rho, wl, a) / rayleigh - 1.0 for a in (0.5e-9, 1e-9)]
    assert 0.0 < error[1] < 5e-4
    assert error[1] / error[0] == pytest.approx(4.0, rel=0.02)
    assert (plume.droplet_mass_attenuation(index, rho, wl, 5e-6) / plume.droplet_mass_attenuation(index, rho, wl, 10e-6)
            == pytest.approx(2.0, rel=0.05))


def test_mie_droplets_count_absorption_and_the_scattering_out_of_the_forward_direction():
    """A non-absorbing sphere (Rayleigh value 0) still attenuates by scattering, 3 (1 - g) Q_sca / (4 a rho) > 0; on the
    liquid at 1064 nm and 200 nm the transport form is 5.13x the Rayleigh value, against 1.24x for Q_abs alone and
    5.38x for Q_ext (the three readings of docs/solver.md, pinned so that a change of form is caught)."""
    assert plume.droplet_mass_absorption(complex(1.5, 0.0), 2000.0, 1e-6) == 0.0
    assert plume.droplet_mass_attenuation(complex(1.5, 0.0), 2000.0, 1e-6, 200e-9) > 0.0
    mat = materials.load("aluminium")
    T, wl = mat.phase_explosion_temperature, 1064e-9
    index, rho = complex(*mat.refractive_index(T, wl)), float(mat.density(T))
    ratio = plume.droplet_mass_attenuation(index, rho, wl, 200e-9) / plume.droplet_mass_attenuation(index, rho, wl)
    assert ratio == pytest.approx(5.13, abs=0.01)


def test_the_droplet_radius_moves_the_shielded_depth(make_scene):
    """At 1064 nm / 0.5 ns / 20 J/cm2, where phase explosion ejects droplets into the beam: droplets of 1 nm give the
    Rayleigh run's depth and plume transmission; of 200 nm, which attenuate ~5x more per kg at 1064 nm, a more
    opaque plume and a shallower crater (measured with the conducting front: depth 0.220 against 0.069 um, lowest
    transmission 0.093 against 0.014)."""
    runs = {r: simulate(make_scene(laser={"wavelength_nm": 1064, "pulse_duration_ns": 0.5, "fluence_J_cm2": 20.0},
                                   domain={"dimension": 1, "size_um": [3.0], "spacing_um": 0.05},
                                   numerics={"max_time_step_s": 5e-11}, physics={"plume_shielding": True},
                                   material_parameters={"droplet_radius_nm": r}))
            for r in (None, 1.0, 200.0)}
    depth = {r: float(run["ablation_depth"]) for r, run in runs.items()}
    lowest = {r: float(run["plume_transmission"].min()) for r, run in runs.items()}
    assert depth[None] > 0 and lowest[None] < 0.5
    assert depth[1.0] == pytest.approx(depth[None], rel=1e-3) and lowest[1.0] == pytest.approx(lowest[None], rel=1e-3)
    assert depth[200.0] < 0.5 * depth[None] and lowest[200.0] < 0.25 * lowest[None]


def test_a_droplet_radius_without_miepython_is_refused(make_scene, monkeypatch):
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "miepython" else real(name, *a))
    refused = r"material_parameters\.droplet_radius_nm = 200(\.0)?: .*needs the package miepython"
    with pytest.raises(SceneError, match=refused):
        make_scene(physics={"plume_shielding": True}, material_parameters={"droplet_radius_nm": 200})
    make_scene(physics={"plume_shielding": False}, material_parameters={"droplet_radius_nm": 200})  # no plume: unused


def _scene(make_scene, fluence, **physics):
    return make_scene(laser={"wavelength_nm": 1064, "pulse_duration_ns": 10, "fluence_J_cm2": fluence},
                      domain={"dimension": 1, "size_um": [6.0], "spacing_um": 0.2}, physics=physics)


def test_without_removed_material_shielding_changes_nothing(make_scene):
    """Below the melting point nothing leaves the target: the run with plume shielding is identical."""
    off = simulate(_scene(make_scene, 0.3))
    on = simulate(_scene(make_scene, 0.3, plume_shielding=True))
    assert float(off["ablation_depth"]) == 0.0
    for name in ("surface_temperature", "temperature_probe", "absorbed_energy", "reflected_energy"):
        np.testing.assert_array_equal(on[name].values, off[name].values)
    assert float(on["plume_absorbed_energy"]) == 0.0
    assert np.all(on["plume_transmission"].values == 1.0)
    assert np.isnan(float(on["shielding_onset_time"]))
    assert "plume_transmission" not in off


def test_shielding_audit_closes_and_lowers_the_depth(make_scene):
    """At 30 J/cm2 the plume takes energy: incident = reflected + plume + absorbed to round-off, the
    target's audit closes below 1e-10, less reaches the target and the depth falls."""
    off = simulate(_scene(make_scene, 30.0))
    on = simulate(_scene(make_scene, 30.0, plume_shielding=True))
    terms = {k: float(on[k]) for k in ("incident_energy", "reflected_energy", "plume_absorbed_energy",
                                          "absorbed_energy")}
    closure = terms["incident_energy"] - terms["reflected_energy"] - terms["plume_absorbed_energy"] - terms[
        "absorbed_energy"]
    assert abs(closure) < 1e-10 * terms["incident_energy"]
    assert abs(float(on["energy_balance_error"])) < 1e-10
    assert terms["plume_absorbed_energy"] > 0.01 * terms["incident_energy"]
    assert float(on["absorbed_energy"]) < float(off["absorbed_energy"])
    assert float(on["ablation_depth"]) < float(off["ablation_depth"])
    onset = float(on["shielding_onset_time"])
    Tr = on["plume_transmission"]
    assert float(Tr.sel(time=onset)) < 0.99 and np.all(Tr.where(Tr["time"] < onset, drop=True).values >= 0.99)
    assert on["shielding_onset_intensity"].attrs["units"] == "W m-2"
    assert float(on["plume_temperature"][-1]) > 0 and on["plume_temperature"].attrs["units"] == "K"
    share = on["plume_vapour_share"].values
    assert np.all((share >= 0) & (share <= 1)) and share.max() > 0
    # without shielding the same split holds with no plume term
    assert float(off["reflected_energy"]) + float(off["absorbed_energy"]) == pytest.approx(
        float(off["incident_energy"]), rel=1e-12)


def test_a_pulse_train_with_shielding_is_refused(make_scene):
    with pytest.raises(SceneError, match=r"physics\.plume_shielding = true: models the plume of one pulse"):
        make_scene(laser={"pulses": 2, "repetition_rate_kHz": 1000}, physics={"plume_shielding": True})


@pytest.mark.parametrize("bad", [-3, 0, "big"])
def test_a_bad_droplet_radius_is_refused_naming_the_key(make_scene, bad):
    refused = r"material_parameters\.droplet_radius_nm = .*: must be a positive number or null"
    with pytest.raises(SceneError, match=refused):
        make_scene(physics={"plume_shielding": True}, material_parameters={"droplet_radius_nm": bad})
