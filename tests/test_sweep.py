"""The padded fixed-stencil conduction sweep against a straightforward pair-by-pair reference.

The reference gathers, for every particle and every stencil offset, the
neighbour through the lattice's neighbour maps (mirror images across symmetry
planes) and sums c_ij (T_j - T_i) with c_ij = 4 G V_i V_j k_i k_j / (k_i + k_j):
Eq. 8 written the plain way, sharing no code with the sweep.
"""

import numba
import numpy as np
import pytest

from sphablate.solver import simulate
from sphablate.solver.lattice import Lattice
from sphablate.solver.state import Fields, Particles
from sphablate.solver.sweep import conduction_of, diffusion_may_limit, plan

DX = 0.2e-6


def reference_conduction(lat, T, k, V):
    """(P, C) per particle by gathering every neighbour of every particle."""
    nx, ny, nz = lat.shape
    ix, iy, iz = (a.ravel() for a in np.indices(lat.shape))
    maps = [lat.neighbour_map(0), lat.neighbour_map(1)]
    pad = lat.reach
    P, C = np.zeros(T.size), np.zeros(T.size)
    off, G, _ = lat.stencil
    for (ox, oy, oz), g in zip(off, G):
        jx, jy, jz = maps[0][ix + ox + pad], maps[1][iy + oy + pad], iz + oz
        ok = (jx >= 0) & (jy >= 0) & (jz >= 0) & (jz < nz)
        i = np.flatnonzero(ok)
        j = (jx[ok] * ny + jy[ok]) * nz + jz[ok]
        c = 4.0 * g * V[i] * V[j] * k[i] * k[j] / (k[i] + k[j] + 1e-300)
        P[i] += c * (T[j] - T[i])
        C[i] += c
    return P, C


def random_fields(lat, seed):
    rng = np.random.default_rng(seed)
    n = lat.n_particles
    T = 300.0 + 3000.0 * rng.random(n)
    k = 80.0 + 160.0 * rng.random(n)
    V = lat.particle_measure * (0.5 + 0.5 * rng.random(n))
    removed = rng.random(n) < 0.1
    k[removed] = 0.0
    V[removed] = 0.0
    return T, k, V, removed


LATTICES = [
    ((1, 1, 30), 1, 1.5, (False, False)),
    ((1, 1, 30), 1, 2.0, (False, False)),
    ((11, 1, 14), 2, 1.5, (False, False)),
    ((12, 1, 14), 2, 1.5, (True, False)),
    ((11, 1, 14), 2, 2.0, (True, False)),
    ((9, 8, 12), 3, 1.5, (False, False)),
    ((10, 10, 12), 3, 1.5, (True, True)),
    ((9, 10, 12), 3, 1.5, (True, True)),
    ((10, 9, 12), 3, 2.0, (True, False)),
]


@pytest.mark.parametrize("shape,dimension,h_over_dx,mirror", LATTICES)
def test_sweep_equals_the_pair_by_pair_reference(shape, dimension, h_over_dx, mirror):
    """Power and conductance of every particle to round-off, with removed particles and mirror planes."""
    lat = Lattice(shape, DX, dimension, 2, h_over_dx, mirror)
    T, k, V, removed = random_fields(lat, 1)
    P_ref, C_ref = reference_conduction(lat, T, k, V)
    P, C = conduction_of(plan(lat), T, k, V, removed)
    keep = ~removed
    np.testing.assert_allclose(P[keep], P_ref[keep], rtol=0, atol=1e-12 * np.abs(P_ref).max())
    np.testing.assert_allclose(C[keep], C_ref[keep], rtol=0, atol=1e-12 * C_ref.max())
    P_only, _ = conduction_of(plan(lat), T, k, V, removed, with_conductance=False)
    np.testing.assert_array_equal(P_only, P)


def test_sweep_of_the_top_layers_is_complete_there():
    """Sweeping only the top layers gives those layers their full sums (deeper ones are at 300 K)."""
    lat = Lattice((8, 8, 16), DX, 3, 2, 1.5, (True, True))
    T, k, V, removed = random_fields(lat, 2)
    depth = 5
    P_ref, _ = reference_conduction(lat, T, k, V)
    P, _ = conduction_of(plan(lat), T, k, V, removed, depth=depth)
    top = (np.indices(lat.shape)[2].ravel() < depth) & ~removed
    np.testing.assert_allclose(P[top], P_ref[top], rtol=0, atol=1e-12 * np.abs(P_ref).max())


def test_sweep_conserves_enthalpy_and_is_thread_count_invariant():
    """Pair terms cancel (sum P = 0 to round-off); 1 and 2 threads give bitwise equal sums."""
    lat = Lattice((14, 14, 20), DX, 3, 2, 1.5)
    T, k, V, removed = random_fields(lat, 3)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = conduction_of(plan(lat), T, k, V, removed)
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        two = conduction_of(plan(lat), T, k, V, removed)
    finally:
        numba.set_num_threads(threads)
    np.testing.assert_array_equal(one[0], two[0])
    np.testing.assert_array_equal(one[1], two[1])
    assert abs(one[0].sum()) < 1e-12 * np.abs(one[0]).sum()


@pytest.mark.parametrize("uniform", [True, False])
def test_conductance_bound_never_hides_a_binding_diffusion_limit(uniform):
    """diffusion_may_limit is True whenever min m c_p / C < dt; on a uniform lattice the bound is tight."""
    lat = Lattice((10, 10, 12), DX, 3, 2, 1.5, (True, True))
    T, k, V, removed = random_fields(lat, 4)
    if uniform:
        k[:], V[:], removed[:] = 200.0, lat.particle_measure, False
    state = np.where(removed, 2, 0).astype(np.int8)
    m0, cp = 2700.0 * lat.particle_measure, np.full(T.size, 900.0)
    mfrac = np.ones(T.size)
    _, C = conduction_of(plan(lat), T, k, V, removed)
    limit = np.min(m0 * cp[~removed] / C[~removed])
    sp = plan(lat)
    nz = lat.shape[2]
    unused = np.zeros(T.size)
    particles = Particles(h=unused, mfrac=mfrac, state=state, t_eject=unused, v_eject=unused)
    fields = Fields(T=T, k=k, V=V, cp=cp, source=unused)
    assert diffusion_may_limit(limit * 1.0001, m0, nz, sp, particles, fields, np.inf, 1.0)
    assert not diffusion_may_limit(limit * (0.9999 if uniform else 0.2), m0, nz, sp, particles, fields, np.inf, 1.0)


def test_diffusion_limited_steps_use_the_conductance_sums(make_scene, pure_conduction):
    """At 0.05 um with a coarse maximum step the diffusion limit binds: the sums are computed and the
    surface temperature matches a run whose maximum step is far below that limit.

    With the paper's 5e-12 s maximum step at 0.2 um the limit is ~30x above dt and no step needs them.
    """
    def scene(max_dt):
        return make_scene(
            domain={"dimension": 1, "size_um": [4.0], "spacing_um": 0.05},
            laser={"fluence_J_cm2": 0.5, "pulse_duration_ns": 10.0},
            physics=pure_conduction,
            numerics={"max_time_step_s": max_dt, "max_temperature_change_K": 1e3},
            output={"history_interval_ns": 0.5},
        )
    coarse, fine = simulate(scene(1e-10)), simulate(scene(1e-12))
    assert coarse.attrs["n_steps_with_conductance"] > 0.9 * coarse.attrs["n_steps"]
    assert fine.attrs["n_steps_with_conductance"] == 0
    rise = coarse.surface_temperature.values - 300.0
    np.testing.assert_allclose(rise, fine.surface_temperature.values - 300.0, rtol=0.01, atol=0.01 * rise.max())
    paper = make_scene(domain={"dimension": 1, "size_um": [4.0]}, laser={"fluence_J_cm2": 0.5})
    assert simulate(paper).attrs["n_steps_with_conductance"] == 0


# --------------------------------------------------------------------------
# the corrections to the sweep: interval pairs of the dielectric transition, mirror pairs of the surface
# --------------------------------------------------------------------------


def reference_interval_conduction(lat, T, k_metal, V, onset, k_d):
    """P per particle, each pair with (1 - phi) 2 k_i k_j / (k_i + k_j) + phi k_d, phi the part of
    [min T, max T] above the onset (the interval pairs of the dielectric transition), gathered plainly."""
    nx, ny, nz = lat.shape
    ix, iy, iz = (a.ravel() for a in np.indices(lat.shape))
    maps = [lat.neighbour_map(0), lat.neighbour_map(1)]
    pad = lat.reach
    P = np.zeros(T.size)
    off, G, _ = lat.stencil
    for (ox, oy, oz), g in zip(off, G):
        jx, jy, jz = maps[0][ix + ox + pad], maps[1][iy + oy + pad], iz + oz
        ok = (jx >= 0) & (jy >= 0) & (jz >= 0) & (jz < nz)
        i = np.flatnonzero(ok)
        j = (jx[ok] * ny + jy[ok]) * nz + jz[ok]
        lo, hi = np.minimum(T[i], T[j]), np.maximum(T[i], T[j])
        phi = np.where(hi < onset, 0.0, np.where(lo >= onset, 1.0, (hi - onset) / np.maximum(hi - lo, 1e-300)))
        k_pair = (1 - phi) * 2 * k_metal[i] * k_metal[j] / (k_metal[i] + k_metal[j]) + phi * k_d
        P[i] += 2.0 * g * V[i] * V[j] * k_pair * (T[j] - T[i])
    return P


@pytest.mark.parametrize("shape,dim,h_over_dx,mirror", LATTICES)
def test_interval_pairs_equal_the_plain_interval_reference(shape, dim, h_over_dx, mirror):
    from sphablate import materials
    from sphablate.solver.step import dielectric_pairs
    from sphablate.solver.sweep import copy_mirror_ghosts, padded_arrays

    mat = materials.load("aluminium")
    onset, k_d = mat.dielectric_onset_temperature, mat.parameters["dielectric_conductivity_W_mK"]
    lat = Lattice(shape, DX, dim, 0, h_over_dx, mirror)
    rng = np.random.default_rng(7)
    n = lat.n_particles
    T = onset - 1500.0 + 2500.0 * rng.random(n)  # pairs below, straddling and above the onset
    k = 80.0 + 40.0 * rng.random(n)
    V = lat.particle_measure * (0.5 + 2.0 * rng.random(n))
    sp = plan(lat)
    padded = padded_arrays(sp)
    padded.T[sp.index], padded.k[sp.index], padded.Vk[sp.index] = T, k, V * k
    copy_mirror_ghosts(sp, sp.nz, padded, False)
    from sphablate.solver.sweep import conduction

    conduction(sp, sp.nz, False, padded, False)
    dielectric_pairs(False, None, mat.params, sp.nz, sp, padded)
    want = reference_interval_conduction(lat, T, k, V, onset, k_d)
    np.testing.assert_allclose(padded.P[sp.index], want, rtol=0, atol=1e-12 * np.abs(want).max())


@pytest.mark.parametrize("dimension,size", [(1, [3.0]), (3, [1.6, 1.6, 2.0])])
def test_mirror_pairs_conserve_enthalpy_on_an_uneven_surface(make_scene, pure_conduction, dimension, size):
    """Pure conduction, an insulated box whose columns have lost different numbers of top layers:
    with the mirror pairs of the free surface the total enthalpy is constant to round-off."""
    from sphablate.solver import Run
    from sphablate.solver.lattice import EJECTED

    scene = make_scene(domain={"dimension": dimension, "size_um": size, "boundary_layers": 0},
                       laser={"fluence_J_cm2": 0.0}, physics=pure_conduction,
                       numerics={"reduce": False, "free_surface": "mirror"})
    run = Run(scene)
    nz = run.lattice.shape[2]
    rng = np.random.default_rng(3)
    ps = run.particles
    ps.h[:] = rng.uniform(0.0, run.material.enthalpy(900.0), ps.h.size)
    for c in range(run.columns.top.size):  # remove 0-2 top layers per column
        removed = int(rng.integers(0, 3))
        ps.state[c * nz: c * nz + removed] = EJECTED
        run.columns.top[c] = removed
    before = run.enthalpy_inventory()
    run.advance_to(0.5e-9)
    assert run.n_steps > 50
    assert run.enthalpy_inventory() == pytest.approx(before, rel=1e-12)


def test_mirror_pairs_act_as_ghost_particles_on_a_flat_surface():
    """1D, flat surface: the surface particle receives from the mirror pairs exactly what ghost
    particles above the surface holding the mirrored values would give it."""
    from sphablate.solver.state import new_columns
    from sphablate.solver.step import StepConfig, mirror_surface_pairs
    from sphablate.solver.sweep import conduction, padded_arrays

    nz = 20
    lat = Lattice((1, 1, nz), DX, 1, 0, 1.5, (False, False))
    rng = np.random.default_rng(5)
    T, k = 300.0 + 2000.0 * rng.random(nz), 80.0 + 100.0 * rng.random(nz)
    V = np.full(nz, DX)
    sp = plan(lat)
    padded = padded_arrays(sp)
    padded.T[sp.index], padded.k[sp.index], padded.Vk[sp.index] = T, k, V * k
    conduction(sp, nz, False, padded, False)
    fields = dict.fromkeys(StepConfig._fields, 0)
    fields.update(nx=1, ny=1, nz=nz, boundary_layers=0)
    offsets, G, _ = lat.stencil
    from sphablate.solver.state import Stencil

    stencil = Stencil(offsets=offsets, G=G, r=lat.stencil[2], xmap=lat.neighbour_map(0), ymap=lat.neighbour_map(1))
    mirror_surface_pairs(False, StepConfig(**fields), sp, stencil, new_columns(np.array([0]), 1, 300.0), padded)
    # ghosts: layer -g holds layer g - 1; a ghost pair is 4 G V_i V_g k_i k_g / (k_i + k_g) (T_g - T_i)
    ghost_T, ghost_k = np.concatenate([T[::-1], T]), np.concatenate([k[::-1], k])
    want = np.zeros(nz)
    for (oz,), g in zip(offsets[:, 2:], G):
        for i in range(nz):
            j = i + oz + nz  # index into the ghost-extended column
            if 0 <= j < 2 * nz:
                want[i] += 4 * g * DX * DX * k[i] * ghost_k[j] / (k[i] + ghost_k[j]) * (ghost_T[j] - T[i])
    np.testing.assert_allclose(padded.P[sp.index], want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
