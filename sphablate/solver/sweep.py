"""The conduction sweep: Eq. 8 over the fixed lattice stencil, each neighbour pair computed once.

Particles never move on the lattice, so their neighbours are a fixed set of
lattice offsets. The sweep copies T, k and V k into *padded* arrays laid out
layer by layer (depth slowest, y fastest) with ghost cells round the box, in
which every stencil offset is one constant shift ``d`` of the flat position.
For each offset with d > 0 (one of each +/- pair) and each layer, one
contiguous loop computes every pair (i, j = i + d) once:

    c_ij = 4 G_ij V_i k_i V_j k_j / (k_i + k_j)        [W/K]   (Eq. 8, harmonic-mean k)
    f_ij = c_ij (T_j - T_i)                           [W]
    P_i += f_ij,  Q_j -= f_ij     (and C_i += c_ij, D_j += c_ij if asked for)

so the power into i is P_i + Q_i (Q holds the terms where i is the second of a
pair; two arrays so the loop has no dependence between its iterations and
vectorises) and conduction conserves the enthalpy to round-off. Ghosts outside
the box have V k = 0, k = 1 (so c = 0); across a symmetry plane they hold the
mirror image's values. Removed particles are given V k = 0 as well.

Threads share the layers in blocks of ``reach`` layers: a block writes only its
own layers and the ``reach`` below, so the even blocks run together, then the
odd ones. Every particle sums its terms in the same order whatever the number
of threads, so results do not depend on it.

The conductances C = sum_j c_ij feed only the diffusion limit of the step size;
:func:`diffusion_may_limit` tells when that limit cannot bind, and the sweep
then leaves them out (they cost a third of the sweep).
"""

from collections import namedtuple

import numba
import numpy as np
from numba import njit, prange

from .lattice import ACTIVE
from .state import Padded

#: The padded layout of one lattice (built by :func:`plan`); positions are flat padded indices.
SweepPlan = namedtuple(
    "SweepPlan",
    [
        "index",        # (N,) padded position of each particle
        "shifts",       # (M/2,) flat shift d > 0 of each offset kept (one of each +/- pair)
        "weights",      # (M/2,) 4 G of those offsets [1/m^(d+2)]
        "weight_sum",   # sum of G over the whole stencil [1/m^(d+2)] (for the conductance bound)
        "layer",        # positions per layer
        "span",         # positions swept per layer (low mirror ghosts and the real rows)
        "reach",        # largest |offset| in lattice steps (= the block height in layers)
        "nz",           # layers of the lattice
        "ghost_dst",    # (K,) layer-0 positions of mirror ghosts
        "ghost_src",    # (K,) layer-0 positions they copy
        "size",         # length of a padded array
    ],
)


def plan(lattice):
    """The :class:`SweepPlan` of a :class:`~sphablate.solver.lattice.Lattice`."""
    nx, ny, nz = lattice.shape
    offsets, G, _ = lattice.stencil
    reach = lattice.reach
    low, _, py, layer, size = lattice.padded_layout

    def position(ix, iy, iz):
        return iz * layer + (ix + low[0]) * py + (iy + low[1])

    ix, iy, iz = (a.ravel() for a in np.indices(lattice.shape))
    index = position(ix, iy, iz).astype(np.int64)
    shift = position(offsets[:, 0], offsets[:, 1], offsets[:, 2]) - position(0, 0, 0)
    keep = shift > 0
    # mirror ghosts: the padded cells of layer 0 before the box on a mirrored axis
    maps = [lattice.neighbour_map(0), lattice.neighbour_map(1)]
    gx, gy = np.meshgrid(np.arange(-low[0], nx), np.arange(-low[1], ny), indexing="ij")
    gx, gy = gx.ravel(), gy.ravel()
    ghost = (gx < 0) | (gy < 0)
    gx, gy = gx[ghost], gy[ghost]
    sx, sy = maps[0][gx + reach], maps[1][gy + reach]
    image = (sx >= 0) & (sy >= 0)
    return SweepPlan(
        index=index, shifts=shift[keep].astype(np.int64), weights=4.0 * G[keep], weight_sum=float(G.sum()),
        layer=int(layer), span=int((low[0] + nx) * py), reach=max(reach, 1), nz=int(nz),
        ghost_dst=position(gx[image], gy[image], 0).astype(np.int64),
        ghost_src=position(sx[image], sy[image], 0).astype(np.int64),
        size=size,
    )


def padded_arrays(sweep_plan):
    """The :class:`~.state.Padded` arrays of a plan: empty ghosts (k = 1, V k = 0), zero sums."""
    n = sweep_plan.size
    return Padded(T=np.zeros(n), k=np.ones(n), Vk=np.zeros(n), P=np.zeros(n), C=np.zeros(n), Q=np.zeros(n),
                  D=np.zeros(n))


@njit(cache=True, inline="always")
def _ghosts_of_layer(la, sp, Tp, kp, Vkp):
    """The mirror ghosts of layer ``la``. Inlined into a ``prange`` body, it takes the arrays it writes as
    arguments, each bound to a name before the loop (writes through a bundle there are lost, see :mod:`.state`)."""
    shift = la * sp.layer
    for g in range(sp.ghost_dst.size):
        dst = sp.ghost_dst[g] + shift
        src = sp.ghost_src[g] + shift
        Tp[dst] = Tp[src]
        kp[dst] = kp[src]
        Vkp[dst] = Vkp[src]


@njit(parallel=True, cache=True)
def copy_mirror_ghosts(sp, layers, padded, serial):
    """Fill the mirror ghosts of T, k and V k in the top ``layers`` layers from their images (none without
    mirror planes; a plain loop if ``serial``: a run on one thread)."""
    if sp.ghost_dst.size == 0:
        return
    # one statement per array, before the prange: writes through a tuple are lost (see .state)
    Tp = padded.T
    kp = padded.k
    Vkp = padded.Vk
    if serial:
        for la in range(layers):
            _ghosts_of_layer(la, sp, Tp, kp, Vkp)
    else:
        for la in prange(layers):
            _ghosts_of_layer(la, sp, Tp, kp, Vkp)


@njit(cache=True, inline="always")
def diffusion_may_limit(dt, m0, depth, sp, particles, fields, k_always, factor):
    """False when no active particle of the top ``depth`` layers can have m c_p / sum_j c_ij < dt [s].

    m0 [kg] is the initial particle mass, ``particles`` and ``fields`` the
    :class:`~.state.Particles` and :class:`~.state.Fields` of the step. With k_j <= k_max
    and V_j <= V_max, c_ij <= 4 G_ij V_i V_max k_i k_max / (k_i + k_max)
    (k k' / (k + k') grows with k'), so sum_j c_ij <= that bound times sum G, times ``factor``
    (2 with the mirror pairs of the free surface, which can add to a surface particle's sum).
    True whenever a particle has k >= ``k_always`` [W/(m K)] (the interval pairs give a particle
    next to one at 2000 W/(m K) more than its own k allows for).
    """
    state, mfrac = particles.state, particles.mfrac
    k, V, cp = fields.k, fields.V, fields.cp
    k_max = k.max()
    if k_max >= k_always:
        return True
    V_max = V.max()
    scale = 4.0 * V_max * sp.weight_sum * factor * (1.0 + 1e-12)
    nz = sp.nz
    for col in range(state.size // nz):
        for i in range(col * nz, col * nz + depth):
            if state[i] != ACTIVE:
                continue
            bound = scale * V[i] * k[i] * k_max / (k[i] + k_max)
            if mfrac[i] * m0 * cp[i] < dt * bound:
                return True
    return False


@njit(cache=True, inline="always")
def _sweep_column(first, depth, with_conductance, sp, Tp, kp, Vkp, P, C, Q, D):
    """:func:`_sweep_block` of a 1D column (one cell per layer): the same terms in the same order, indexed instead
    of sliced (a slice per offset and layer costs more than its one pair)."""
    L = sp.layer
    for la in range(first, min(depth, first + sp.reach)):
        i = la * L
        for o in range(sp.shifts.size):
            j = i + sp.shifts[o]
            c = sp.weights[o] * (Vkp[i] * Vkp[j]) / (kp[i] + kp[j])
            f = c * (Tp[j] - Tp[i])
            P[i] += f
            Q[j] -= f
            if with_conductance:
                C[i] += c
                D[j] += c


@njit(cache=True, inline="always")
def _sweep_layers(first, depth, with_conductance, sp, Tp, kp, Vkp, P, C, Q, D):
    """The pair terms of one block of layers: indexed pairs in a 1D column (:func:`_sweep_column`), sliced rows
    elsewhere (:func:`_sweep_block`)."""
    if sp.span == 1:
        _sweep_column(first, depth, with_conductance, sp, Tp, kp, Vkp, P, C, Q, D)
    else:
        _sweep_block(first, depth, with_conductance, sp, Tp, kp, Vkp, P, C, Q, D)


@njit(cache=True, inline="always")
def _sweep_block(first, depth, with_conductance, sp, Tp, kp, Vkp, P, C, Q, D):
    """The pair terms of the layers ``first`` ... ``first + reach - 1`` (below ``depth``) of :func:`conduction`
    (the arrays as for :func:`_ghosts_of_layer`)."""
    L = sp.layer
    for la in range(first, min(depth, first + sp.reach)):
        s = la * L
        e = s + sp.span
        n = e - s
        Ti, ki, Vi, Pi, Ci = Tp[s:e], kp[s:e], Vkp[s:e], P[s:e], C[s:e]
        for o in range(sp.shifts.size):
            d = sp.shifts[o]
            g = sp.weights[o]
            Tj, kj, Vj = Tp[s + d:e + d], kp[s + d:e + d], Vkp[s + d:e + d]
            Qj, Dj = Q[s + d:e + d], D[s + d:e + d]
            if with_conductance:
                for t in range(n):
                    c = g * (Vi[t] * Vj[t]) / (ki[t] + kj[t])
                    f = c * (Tj[t] - Ti[t])
                    Pi[t] += f
                    Qj[t] -= f
                    Ci[t] += c
                    Dj[t] += c
            else:
                for t in range(n):
                    f = g * (Vi[t] * Vj[t]) / (ki[t] + kj[t]) * (Tj[t] - Ti[t])
                    Pi[t] += f
                    Qj[t] -= f


@njit(cache=True, inline="always")
def _clear(lo, hi, with_conductance, P, C, Q, D):
    for a in range(lo, hi):
        P[a] = 0.0
        Q[a] = 0.0
        if with_conductance:
            C[a] = 0.0
            D[a] = 0.0


@njit(cache=True, inline="always")
def _fold(lo, hi, with_conductance, P, C, Q, D):
    for a in range(lo, hi):
        P[a] += Q[a]
        if with_conductance:
            C[a] += D[a]


@njit(parallel=True, cache=True, error_model="numpy")
def conduction(sp, depth, with_conductance, padded, serial):
    """Power padded.P [W] (and conductance padded.C [W/K] if asked; else C is left as it was) into the
    top layers, from padded.T, k and Vk.

    Pairs with i in the top ``depth`` layers are computed; the sums are complete
    for those layers and for the ``reach`` layers below them as far as they
    couple to the top ones (deeper particles are at 300 K). Blocks of ``reach`` layers, even then odd, so that no
    two threads add to one particle; each layer's terms in the same order whatever the thread count (``serial``,
    a run on one thread: plain loops, as a parallel region costs microseconds even then; in a 1D column, indexed
    pairs instead of slices).
    """
    # one statement per array, before the prange: writes through a tuple are lost (see .state)
    Tp = padded.T
    kp = padded.k
    Vkp = padded.Vk
    P = padded.P
    C = padded.C
    Q = padded.Q
    D = padded.D
    L = sp.layer
    block = sp.reach
    layers = depth + block + 1  # every layer a pair of the top layers can reach (depth <= nz)
    n_blocks = (depth + block - 1) // block
    if serial:  # the blocks in the threads' order: even, then odd (the same sums, bitwise)
        _clear(0, layers * L, with_conductance, P, C, Q, D)
        for phase in range(2):
            for b in range((n_blocks - phase + 1) // 2):
                _sweep_layers((2 * b + phase) * block, depth, with_conductance, sp, Tp, kp, Vkp, P, C, Q, D)
        _fold(0, layers * L, with_conductance, P, C, Q, D)
        return
    for la in prange(layers):
        _clear(la * L, (la + 1) * L, with_conductance, P, C, Q, D)
    for phase in range(2):
        for b in prange((n_blocks - phase + 1) // 2):
            _sweep_layers((2 * b + phase) * block, depth, with_conductance, sp, Tp, kp, Vkp, P, C, Q, D)
    for la in prange(layers):
        _fold(la * L, (la + 1) * L, with_conductance, P, C, Q, D)


def conduction_of(sp, T, k, V, removed=None, with_conductance=True, depth=None):
    """Power P_i [W] and conductance C_i [W/K] per particle for given fields (one sweep).

    For tests and benchmarks: loads fresh padded arrays from per-particle T [K],
    k [W/(m K)] and V (SPH volume), ``removed`` particles exchanging nothing, and
    sweeps the top ``depth`` layers (default all).
    """
    padded = padded_arrays(sp)
    padded.T[sp.index] = T
    keep = np.ones(T.size, bool) if removed is None else ~np.asarray(removed)
    padded.k[sp.index[keep]] = k[keep]
    padded.Vk[sp.index[keep]] = V[keep] * k[keep]
    serial = numba.get_num_threads() == 1
    copy_mirror_ghosts(sp, sp.nz, padded, serial)
    conduction(sp, sp.nz if depth is None else depth, with_conductance, padded, serial)
    return padded.P[sp.index], padded.C[sp.index]
