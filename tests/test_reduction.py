"""Model reductions (numerics.reduce, domain.dimension auto) against the unreduced model."""

import numpy as np
import pytest

from sphablate.errors import SphablateWarning
from sphablate.scene import Scene
from sphablate.solver import Run, simulate
from sphablate.solver.reduction import auto_dimension, plan

PAPER_BOX = {"size_um": [4.8, 4.8, 10.4], "spacing_um": 0.2}


def _scene(wavelength, pulse, fluence, **domain):
    return Scene.from_dict(
        {"laser": {"wavelength_nm": wavelength, "pulse_duration_ns": pulse, "fluence_J_cm2": fluence}, "domain": domain}
    )


def _plan(scene):
    return plan(scene)


@pytest.mark.parametrize("wavelength,pulse,fluence", [(515, 2.0, 6.0), (532, 2.0, 8.0)])
def test_mirror_symmetry_is_exact(wavelength, pulse, fluence):
    """Quarter box with mirror planes = the whole box, to round-off (the 515/532 nm datasets, small 3D box)."""
    box = {"dimension": 3, "size_um": [2.4, 2.0, 2.4], "spacing_um": 0.2}  # even x, even y counts
    full = simulate(_scene(wavelength, pulse, fluence, **box).with_updates({"numerics.reduce": False}))
    quarter = simulate(_scene(wavelength, pulse, fluence, **box))
    assert "quarter box" in quarter.attrs["reduction"]
    assert quarter.attrs["n_particles"] * 4 == full.attrs["n_particles"]
    for name in ("ablation_depth", "ablation_depth_mean", "peak_surface_temperature", "absorbed_energy"):
        assert float(quarter[name]) == pytest.approx(float(full[name]), rel=1e-9, abs=1e-15), name
    np.testing.assert_allclose(quarter["temperature_probe"], full["temperature_probe"], rtol=1e-9)


def test_mirror_symmetry_with_odd_counts_and_in_2d():
    for box in ({"dimension": 3, "size_um": [2.2, 2.6, 2.0]}, {"dimension": 2, "size_um": [2.2, 2.0]}):
        scene = _scene(515, 2.0, 6.0, spacing_um=0.2, **box)
        full = Run(scene.with_updates({"numerics.reduce": False}))
        part = Run(scene)
        full.advance_to(2e-9)
        part.advance_to(2e-9)
        assert part.lattice.n_particles < full.lattice.n_particles
        assert part.column_depths()[0].mean() == pytest.approx(full.column_depths()[0].mean(), rel=1e-9, abs=1e-15)
        assert part.axis_surface()[0] == pytest.approx(full.axis_surface()[0], rel=1e-12)


def test_auto_box_whose_sides_cannot_reach_the_axis_is_the_1d_column():
    """515 nm / 10 ns / 2 J/cm2 (the surface stays below 0.8 Tc): the metal's diffusion length is short of the
    sides of a 12 um box, so ``dimension: auto`` is the 1D column. The sides indeed do not reach the axis (a box
    twice as wide gives the same axis temperature); the 1D and 3D kernels differ by their discretisation at
    0.4 um (a few %)."""
    box = {"dimension": "auto", "size_um": [12.0, 12.0, 3.2], "spacing_um": 0.4, "boundary_layers": 1}
    scene = _scene(515, 10.0, 2.0, **box)
    reduced = simulate(scene)
    assert reduced.attrs["dimension_simulated"] == 1
    assert "1D column" in reduced.attrs["reduction"] and "the metal's" in reduced.attrs["reduction"]
    narrow = simulate(scene.with_updates({"domain.dimension": 3}))
    wide = simulate(scene.with_updates({"domain.dimension": 3, "domain.size_um": [24.0, 24.0, 3.2]}))
    peak = float(narrow["peak_surface_temperature"])
    assert float(wide["peak_surface_temperature"]) == pytest.approx(peak, rel=1e-6)
    assert float(reduced["peak_surface_temperature"]) == pytest.approx(peak, rel=0.05)


def test_auto_box_counts_the_near_critical_layer_and_says_what_its_sides_do():
    """515 nm / 10 ns / 25 J/cm2 in the paper's box: the surface passes 0.8 Tc, the near-critical layer's
    conduction reaches the cold sides, 3D is kept and the run says how far its axis depth is from the column's."""
    scene = _scene(515, 10.0, 25.0, dimension="auto", **PAPER_BOX)
    with pytest.warns(SphablateWarning, match="cold sides of this box reach the axis"):
        ds = simulate(scene)
    assert ds.attrs["dimension_simulated"] == 3
    assert "near-critical" in ds.attrs["reduction"]
    assert ds.attrs["column_ablation_depth_um"] > 1.05 * float(ds["ablation_depth"]) * 1e6


def test_depth_cut_matches_the_full_column():
    """The 300 K sink below the reachable depth changes the depth by far less than 1 %."""
    scene = _scene(1064, 0.5, 5.0, dimension=1, size_um=[10.4], spacing_um=0.1)
    reduced, full = simulate(scene), simulate(scene.with_updates({"numerics.reduce": False}))
    assert reduced.attrs["n_particles"] < full.attrs["n_particles"] / 2
    assert float(reduced["ablation_depth"]) == pytest.approx(float(full["ablation_depth"]), rel=0.01)
    peak = float(full["peak_surface_temperature"])
    assert float(reduced["peak_surface_temperature"]) == pytest.approx(peak, rel=1e-4)


@pytest.mark.parametrize("pulse,peak,dimension", [(10.0, 4000.0, 3), (35.0, 3000.0, 3),
                                                  (0.5, 5500.0, 3), (0.5, 3000.0, 1)])
def test_auto_dimension_uses_the_near_critical_diffusivity_where_the_surface_reaches_it(pulse, peak, dimension):
    """The paper's box: the metal's diffusion length reaches its sides at 10 and 35 ns, not at 0.5 ns; above 0.8 Tc the
    near-critical layer's does at every pulse duration."""
    scene = _scene(1064, pulse, 17.4, dimension="auto", **PAPER_BOX)
    assert auto_dimension(scene, peak)[0] == dimension


def test_reduce_false_reproduces_the_box_as_given():
    reduction = _plan(_scene(515, 10.0, 7.5, dimension="auto", **PAPER_BOX).with_updates({"numerics.reduce": False}))
    assert (reduction.dimension, reduction.size_um, reduction.mirror) == (3, (4.8, 4.8, 10.4), (False, False))


def test_an_explicit_dimension_is_never_changed():
    reduction = _plan(_scene(1064, 0.5, 10.0, dimension=3, **PAPER_BOX))
    assert reduction.dimension == 3
