"""The kernels' named bundles (sphablate/solver/state.py): built right, read and written where named.

A swapped field of the same type (G for r, k for V) compiles silently, and numba loses the
writes a prange makes through a tuple (state.py): these tests catch both. The recorded
results were produced by the solver before the bundles (commit 1eb556d, positional
arguments) and are reproduced bitwise on this machine; the tolerance only allows for
another libm.
"""

import numpy as np
import pytest

from sphablate.solver import Run, state
from sphablate.solver.lattice import EJECTED
from sphablate.solver.step import position_divergence, update_properties
from sphablate.solver.sweep import conduction, conduction_of

BUNDLES = [state.Particles, state.Fields, state.Stencil, state.Columns, state.ColumnPartials, state.Padded,
           state.Clock, state.Audit]


@pytest.mark.parametrize("bundle", BUNDLES, ids=lambda b: b.__name__)
def test_every_bundle_field_is_documented_with_its_units(bundle):
    for field in bundle._fields:
        doc = getattr(bundle, field).__doc__
        assert not doc.startswith("Alias for field"), f"{bundle.__name__}.{field} has no docstring"
        assert "[" in doc, f"{bundle.__name__}.{field}: no units in {doc!r}"


def _mirrored_box(make_scene):
    """A quarter of a 3D box (mirror planes on x and y), 360 particles."""
    return make_scene(domain={"dimension": 3, "size_um": [2.4, 2.4, 2.0]},
                      laser={"fluence_J_cm2": 8.0, "pulse_duration_ns": 2.0, "wavelength_nm": 532.0},
                      numerics={"surface_detection": "divergence"})


def test_run_builds_its_bundles_from_the_lattice(make_scene):
    run = Run(_mirrored_box(make_scene))
    lat = run.lattice
    nx, ny, _ = lat.shape
    n, n_cols = lat.n_particles, lat.irradiated_columns.size
    assert lat.mirror == (True, True) and n_cols < nx * ny
    ps = run.particles
    assert all(getattr(ps, f).shape == (n,) for f in ps._fields)
    assert np.array_equal(ps.state, lat.initial_state) and ps.state.dtype == np.int8
    assert np.all(ps.h == 0.0) and np.all(ps.mfrac == 1.0) and np.all(np.isnan(ps.t_eject))
    assert all(getattr(run.fields, f).shape == (n,) for f in run.fields._fields)
    offsets, G, r = lat.stencil
    st = run.stencil
    assert np.array_equal(st.offsets, offsets) and np.array_equal(st.G, G) and np.array_equal(st.r, r)
    assert np.array_equal(st.xmap, lat.neighbour_map(0)) and np.array_equal(st.ymap, lat.neighbour_map(1))
    cols = run.columns
    assert np.array_equal(cols.number, lat.irradiated_columns)
    assert cols.top.shape == (nx * ny,) and cols.top.dtype == np.int64
    for f in ("peak", "R", "mdot", "loss", "n_shares", "dm"):
        assert getattr(cols, f).shape == (n_cols,), f
    assert cols.share_index.shape == cols.share.shape == (n_cols, 3)
    assert all(getattr(run.partials, f).shape == (nx * ny,) for f in run.partials._fields)
    assert all(getattr(run.padded, f).shape == (run.sweep.size,) for f in run.padded._fields)
    assert all(getattr(run.clock, f).shape == () for f in run.clock._fields)
    assert all(getattr(run.audit, f).shape == () for f in run.audit._fields)
    assert run.clock.t.dtype == np.float64 and run.clock.steps.dtype == np.int64


def test_property_update_and_sweep_write_the_fields_they_name(make_scene):
    """Random enthalpies and removed particles: each field equals the material law of its name, the
    padded copies match, and the sweep's power equals one from freshly loaded arrays."""
    run = Run(_mirrored_box(make_scene))
    mat, ps, f = run.material, run.particles, run.fields
    rng = np.random.default_rng(5)
    ps.h[:] = rng.uniform(0.0, mat.enthalpy(3000.0), ps.h.size)
    ps.mfrac[:] = rng.uniform(0.5, 1.0, ps.h.size)
    ps.state[rng.random(ps.h.size) < 0.1] = EJECTED
    nz = run.lattice.shape[2]
    update_properties(run.cfg, mat.params, nz, ps, f, run.sweep, run.padded)
    present = ps.state < EJECTED
    np.testing.assert_allclose(f.T, mat.temperature(ps.h), rtol=1e-13)
    np.testing.assert_allclose(f.cp, mat.heat_capacity(f.T), rtol=1e-13)
    np.testing.assert_allclose(f.k[present], mat.conductivity(f.T[present]), rtol=1e-13)
    V = ps.mfrac * run.cfg.measure * run.cfg.rho0 / mat.density(f.T)
    np.testing.assert_allclose(f.V[present], V[present], rtol=1e-13)
    assert np.all(f.k[~present] == 0.0) and np.all(f.V[~present] == 0.0)
    index = run.sweep.index
    assert np.array_equal(run.padded.T[index], f.T)
    assert np.array_equal(run.padded.k[index][present], f.k[present])
    assert np.array_equal(run.padded.Vk[index], f.V * f.k)
    conduction(run.sweep, nz, True, run.padded, False)
    P, C = conduction_of(run.sweep, f.T, f.k, f.V, removed=~present)
    assert np.array_equal(run.padded.P[index], P) and np.array_equal(run.padded.C[index], C)
    assert np.abs(P).max() > 0.0 and C.max() > 0.0


def test_position_divergence_reads_the_stencil_it_names(make_scene):
    """div r = d M2 inside a full lattice (M2 the lattice second moment), below the surface threshold
    on the top layer, and in the mirrored quarter box the same as at the same place of the whole box
    (an x-y asymmetric box, so the x and y maps cannot stand in for each other)."""
    box = make_scene(domain={"dimension": 3, "size_um": [2.4, 2.0, 2.0]}, laser={"fluence_J_cm2": 1.0})
    full, quarter = Run(box.with_updates({"numerics.reduce": False})), Run(box)
    assert quarter.lattice.mirror == (True, True)

    def divergence(run, ix, iy, iz):
        _, ny, nz = run.lattice.shape
        ps = run.particles
        i = (ix * ny + iy) * nz + iz
        return position_divergence(i, run.cfg, run.stencil, ps.state, run.fields.V)

    nx, ny, nz = full.lattice.shape
    inside = divergence(full, nx // 2, ny // 2, nz // 2)
    assert inside == pytest.approx(3 * full.lattice.laplacian_moment, rel=1e-12)
    assert divergence(full, nx // 2, ny // 2, 0) < full.cfg.divergence_threshold
    ox, oy, _ = quarter.lattice.origin
    qx, qy, qz = quarter.lattice.shape
    for ix, iy, iz in [(0, 0, 0), (qx - 1, 0, 1), (0, qy - 1, 2), (qx - 2, qy - 1, 0), (1, 2, qz // 2)]:
        assert divergence(quarter, ix, iy, iz) == pytest.approx(divergence(full, ix + ox, iy + oy, iz), rel=1e-12)


def test_step_config_groups_name_every_field_once():
    from sphablate.solver.step import STEP_CONFIG_GROUPS, StepConfig

    names = [name for group in STEP_CONFIG_GROUPS.values() for name in group]
    assert sorted(names) == sorted(StepConfig._fields) and len(set(names)) == len(names)
