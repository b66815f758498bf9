"""The continuum reference (sphablate.verification.finite_volume): energy audit with removal, convergence in the cell
size, and the no-removal heat problem."""

import pytest

from sphablate.scene import Scene
from sphablate.verification.finite_volume import ablation_grid, solve_ablation


def _column(wavelength, pulse, fluence, depth_um=4.0):
    return Scene.from_dict({"laser": {"wavelength_nm": wavelength, "pulse_duration_ns": pulse,
                                      "fluence_J_cm2": fluence},
                            "domain": {"dimension": 1, "size_um": [depth_um], "spacing_um": 0.2}})


def test_ablation_grid_is_uniform_then_grows():
    w = ablation_grid(4e-6, 2e-9, 1e-6)
    assert w.sum() == pytest.approx(4e-6)
    assert w[0] == w[499] == 2e-9 and w[500] > 2e-9 and w.max() <= 50e-9 * (1 + 1e-12)


@pytest.mark.parametrize("wavelength,pulse,fluence", [(1064, 0.5, 20.0), (515, 10, 25.0)])
def test_energy_balance_closes_with_removal(wavelength, pulse, fluence):
    """absorbed = loss + latent + evaporated sensible + ejected + sink + enthalpy change, to round-off."""
    r = solve_ablation(_column(wavelength, pulse, fluence, 4.0 if pulse < 1 else 8.0), cell_m=16e-9)
    assert r["depth"] > 0.1e-6
    assert abs(r["energy_balance_error"]) < 1e-10 * r["absorbed"]
    assert r["depth_phase_explosion"] + r["depth_evaporation"] == pytest.approx(r["depth"])


@pytest.mark.slow
def test_depth_is_independent_of_the_cell_size():
    """1064 nm / 0.5 ns / 10 J/cm2 (a phase-explosion front, the hardest case): 16 / 8 / 4 nm cells agree within
    0.5 % (measured 0.8300 / 0.8304 / 0.8340 um; the front moves one cell at a time, so the depth moves by a
    fraction of a cell, not monotonically); 515 nm / 10 ns / 7.5 J/cm2 (evaporation) within 0.05 %."""
    front = [solve_ablation(_column(1064, 0.5, 10.0), cell_m=c * 1e-9)["depth"] for c in (16, 8, 4)]
    assert max(front) - min(front) < 0.005 * front[-1], front
    evaporation = [solve_ablation(_column(515, 10, 7.5, 8.0), cell_m=c * 1e-9)["depth"] for c in (32, 16, 8)]
    assert max(evaporation) - min(evaporation) < 5e-4 * evaporation[-1], evaporation


def test_time_step_is_converged():
    """Halving the temperature change per step moves the 0.5 ns depth by < 0.1 %."""
    scene = _column(1064, 0.5, 10.0)
    coarse = solve_ablation(scene, cell_m=16e-9)["depth"]
    fine = solve_ablation(scene, cell_m=16e-9, max_temperature_change_K=10.0)["depth"]
    assert fine == pytest.approx(coarse, rel=1e-3)


def test_no_removal_switches_both_mechanisms_off():
    r = solve_ablation(_column(515, 10, 7.5, 4.0), cell_m=32e-9, removal=False)
    assert r["depth"] == 0.0 and r["evaporation_latent"] == 0.0 and r["ejected"] == 0.0
    assert abs(r["energy_balance_error"]) < 1e-10 * r["absorbed"]


def test_the_conductivity_factor_solves_the_problem_an_sph_lattice_converges_to():
    """k M2 (M2 < 1: the 1D column's lattice at h/dx = 1.5) keeps an evaporating surface hotter, so it removes more;
    the factor 1 is the reference itself, bitwise; the energy still balances."""
    scene = _column(515, 10, 7.5, 6.0)
    plain = solve_ablation(scene, cell_m=16e-9)
    assert solve_ablation(scene, cell_m=16e-9, conductivity_factor=1.0)["depth"] == plain["depth"]
    low = solve_ablation(scene, cell_m=16e-9, conductivity_factor=0.98765)
    assert plain["depth"] < low["depth"] < 1.05 * plain["depth"]
    assert low["peak_surface_temperature"] > plain["peak_surface_temperature"]
    assert abs(low["energy_balance_error"]) < 1e-10 * low["absorbed"]
