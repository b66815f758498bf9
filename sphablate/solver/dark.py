"""The dark time of a pulse train: implicit cool-down steps between pulses (``numerics.dark_time_stepping``).

Between two pulses of a train at a common repetition rate (10 kHz: 100 us between 10 ns pulses) nothing happens
but conduction once the surface has solidified: no light, no evaporation (it comes from the liquid only, below
T_m its flux is < 1e-8 kg m-2 s-1), no removal. The explicit update of :func:`.step.advance` is stable only for
steps below m c_p / sum_j c_ij (~1e-11 s at 0.05 um), so it would need ~1e7 steps for that gap. Once every
irradiated surface is below T_m, with no pulse on and a later pulse to come, :func:`dark_step` instead takes one
backward-Euler step of the same SPH conduction (Eq. 8, the same pairs, conductances and sink layers) on each 1D
column:

    (m_i c_i + dt sum_j c_ij) dT_i - dt sum_j c_ij dT_j = dt sum_j c_ij (T_j - T_i) + S_i,
    c_ij = 4 G_ij V_i k_i V_j k_j / (k_i + k_j)    (k, V, c_i = dh/dT at the step's start; sink particles fixed),

a banded system solved exactly (:func:`_solve_banded`), then h_i += (dt sum_j c_ij (T'_j - T'_i) + S_i) / m_i with
T' = T + dT, which conserves the enthalpy to round-off (the pair terms cancel; what the sink particles receive is
the boundary sink of the audit). S_i is the surface's heat loss (Eq. 9, at the step's start) on the surface particle.
The step grows with the time since the pulse ended (:data:`GROWTH` of it), is shortened until no temperature
changes by more than ``numerics.max_temperature_change_K``, and ends at the next pulse's start: the 100 us between
two pulses at 10 kHz take at most about 900 steps (most of them explicit, until the surface has solidified) instead of
2e7 (tests/test_beam.py: under 3x the steps of one pulse; three pulses at 100 kHz within 1 % of the explicit
train).

Scope: 1D lattices with the open free surface and without plume shielding (the plume's expansion is stepped
explicitly); elsewhere the dark time is stepped explicitly at ``numerics.max_time_step_between_pulses_s``.
"""

import math

import numpy as np
from numba import njit

from ..physics.laser import time_to_next_pulse
from ..physics.thermo import effective_heat_capacity
from .lattice import ACTIVE, BOUNDARY

#: an implicit dark step lasts at most this share of the time since the last pulse ended (steps grow
#: geometrically through the gap, ~24 per decade of time; backward Euler's error is then a few % of a small
#: cooling rate late in the gap)
GROWTH = 0.1


@njit(cache=True, inline="always")
def relaxed(t, cfg, p, particles, fields, columns):
    """True when the step from t [s] may be a :func:`dark_step`: the switch is on, the lattice is one 1D column
    with the open surface and no plume, no pulse is on at t and a later one is to come, the surface particle is
    below the melting point and nothing evaporates (:func:`.step.surface_rates` gave mdot = 0)."""
    if (not cfg.implicit_dark or cfg.dimension != 1 or cfg.nx * cfg.ny != 1 or cfg.mirror_surface
            or cfg.plume_shielding or columns.number.size != 1):
        return False
    gap = time_to_next_pulse(t, cfg.duration, cfg.pulses, cfg.period)
    if gap <= 0.0 or gap == math.inf:
        return False
    top = columns.top[0]
    if top >= cfg.nz - cfg.boundary_layers:
        return False
    return fields.T[top] < p.melting_point and columns.mdot[0] == 0.0


@njit(cache=True)
def _solve_banded(band, rhs, b):
    """Solve the banded system ``band`` (row i: A[i, i - b ... i + b] at columns 0 ... 2b) x = rhs by Gaussian
    elimination without pivoting (the matrix is symmetric and diagonally dominant); rhs becomes x."""
    n = rhs.size
    for k in range(n):
        pivot = band[k, b]
        for i in range(k + 1, min(n, k + b + 1)):
            f = band[i, b + k - i] / pivot
            if f != 0.0:
                for j in range(k, min(n, k + b + 1)):
                    band[i, b + j - i] -= f * band[k, b + j - k]
                rhs[i] -= f * rhs[k]
    for k in range(n - 1, -1, -1):
        s = rhs[k]
        for j in range(k + 1, min(n, k + b + 1)):
            s -= band[k, b + j - k] * rhs[j]
        rhs[k] = s / band[k, b]


@njit(cache=True)
def _conductances(cfg, stencil, particles, fields, columns):
    """The pair conductances c_ij = 4 G V_i k_i V_j k_j / (k_i + k_j) [W/K] (Eq. 8, as the sweep takes them) of the
    column's active particles (row r: particle top + r) with the one ``offsets[o]`` below (column o; 0 where the
    offset points up or there is no active or sink particle), and the largest offset below (the half-bandwidth)."""
    top = columns.top[0]
    n = cfg.nz - cfg.boundary_layers - top
    offsets, G, k, V, state = stencil.offsets, stencil.G, fields.k, fields.V, particles.state
    pairs = np.zeros((n, G.size))
    b = 0
    for o in range(G.size):
        dz = offsets[o, 2]
        b = max(b, dz)
        for r in range(n):
            i = top + r
            j = i + dz
            if dz > 0 and j < cfg.nz and (state[j] == ACTIVE or state[j] == BOUNDARY):
                pairs[r, o] = 4.0 * G[o] * (V[i] * k[i]) * (V[j] * k[j]) / (k[i] + k[j])
    return pairs, b


@njit(cache=True)
def _solve(dt, loss, pairs, b, cfg, p, stencil, particles, fields, columns):
    """The temperature changes dT [K] of the column's active particles (surface first) over a backward-Euler step
    dt [s] losing ``loss`` [J] at the surface, with the :func:`_conductances` ``pairs``."""
    last = cfg.nz - cfg.boundary_layers
    top = columns.top[0]
    n = last - top
    offsets, T = stencil.offsets, fields.T
    band = np.zeros((n, 2 * b + 1))
    rhs = np.zeros(n)
    rhs[0] = -loss
    for r in range(n):
        i = top + r
        band[r, b] += particles.mfrac[i] * cfg.m0 * effective_heat_capacity(T[i], p)
        for o in range(pairs.shape[1]):
            if pairs[r, o] == 0.0:
                continue
            dz = offsets[o, 2]
            c = dt * pairs[r, o]
            flow = c * (T[i + dz] - T[i])
            band[r, b] += c
            rhs[r] += flow
            if i + dz < last:  # a sink particle's temperature is fixed
                band[r + dz, b] += c
                band[r, b + dz] -= c
                band[r + dz, b - dz] -= c
                rhs[r + dz] -= flow
    _solve_banded(band, rhs, b)
    return rhs


@njit(cache=True)
def _apply(dt, loss, dT, pairs, cfg, stencil, particles, fields, columns):
    """h_i += (dt sum_j c_ij (T'_j - T'_i) + S_i) / m_i with T' = T + dT [K] (conservative: each pair's term is
    added to one particle and taken from the other); returns the energy [J] into the sink particles."""
    last = cfg.nz - cfg.boundary_layers
    top = columns.top[0]
    offsets, T = stencil.offsets, fields.T
    gain = np.zeros(dT.size)
    gain[0] = -loss
    sink = 0.0
    for r in range(dT.size):
        i = top + r
        for o in range(pairs.shape[1]):
            if pairs[r, o] == 0.0:
                continue
            dz = offsets[o, 2]
            j = i + dz
            after = T[j] + dT[r + dz] if j < last else T[j]
            flow = dt * pairs[r, o] * (after - (T[i] + dT[r]))
            gain[r] += flow
            if j < last:
                gain[r + dz] -= flow
            else:
                sink -= flow
    for r in range(dT.size):
        i = top + r
        particles.h[i] += gain[r] / (particles.mfrac[i] * cfg.m0)
    return sink


@njit(cache=True)
def dark_step(t, t_cap, cfg, p, stencil, particles, fields, columns, clock, audit):
    """One implicit cool-down step from t [s] (the module docstring; :func:`relaxed` holds and the fields are
    current on every layer), ending at or before the next pulse's start and t_cap [s]. Returns the step [s]."""
    gap = time_to_next_pulse(t, cfg.duration, cfg.pulses, cfg.period)
    pulse = min(int(math.floor(t / cfg.period)), cfg.pulses - 1)
    since = t - (pulse * cfg.period + cfg.duration)
    dt = min(gap, t_cap - t, cfg.max_dt_dark, max(cfg.max_dt, GROWTH * since))
    pairs, b = _conductances(cfg, stencil, particles, fields, columns)
    while True:  # shorten the step until no temperature changes by more than max_dT (at least the in-pulse cap)
        loss = columns.loss[0] * dt if cfg.heat_loss else 0.0
        dT = _solve(dt, loss, pairs, b, cfg, p, stencil, particles, fields, columns)
        largest = np.abs(dT).max()
        if largest <= cfg.max_dT or dt <= cfg.max_dt:
            break
        dt = max(cfg.max_dt, dt * 0.5 * cfg.max_dT / largest)
    audit.sink[()] += _apply(dt, loss, dT, pairs, cfg, stencil, particles, fields, columns)
    audit.loss[()] += loss
    for s in range(columns.n_shares[0]):  # the surface power surface_rates put in at t is not deposited
        fields.source[columns.share_index[0, s]] = 0.0
    columns.dm[0] = 0.0
    return dt
