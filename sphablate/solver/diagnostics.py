"""What a run records while it steps: the depth of each column, the state of the axis surface, the
temperatures at the probe depths.

Compiled, because a run records a history point hundreds of times (``output.history_interval_ns``,
default end / 500) and a 1D column spends more time recording than stepping: as NumPy calls from
Python a record cost 0.38 ms, compiled 0.17 ms (``python benchmarks/bench_solver.py``,
``history_record_ms``; 2-core AMD EPYC KVM machine, 2026-12-17).
"""

import numpy as np
from numba import njit

from .lattice import EJECTED, EVAPORATED
from .step import surface_reflectivity, surface_temperature


@njit(cache=True)
def column_depths(cols, spacing, nz, state, mfrac, top):
    """(total, phase-explosion, evaporation, phase-explosion layers) depth [m] of the columns ``cols``.

    Depth from the initial surface to the current surface: dx per removed particle plus
    dx (1 - f) for the surface particle of mass fraction f (``top`` = nz: nothing left). The
    phase-explosion part is dx times the mass fractions the ejected particles still had (what
    evaporated from them first is evaporation's); the layers variant counts each ejected particle
    as a whole dx.
    """
    n = cols.size
    total = np.empty(n)
    pe = np.empty(n)
    layers = np.empty(n)
    for a in range(n):
        first = cols[a] * nz
        removed = 0
        ejected = 0
        pe_fraction = 0.0
        for k in range(nz):
            if state[first + k] == EJECTED:
                ejected += 1
                pe_fraction += mfrac[first + k]
            elif state[first + k] == EVAPORATED:
                removed += 1
        t = top[cols[a]]
        partial = 1.0 - mfrac[first + t] if t < nz else 0.0
        total[a] = spacing * (removed + ejected + partial)
        pe[a] = spacing * pe_fraction
        layers[a] = spacing * ejected
    return total, pe, total - pe, layers


@njit(cache=True)
def axis_surface(cols, entries, cfg, p, particles, fields, columns):
    """(temperature [K], reflectivity) of the surface of the columns ``cols`` (at ``entries`` among the irradiated
    columns), each a mean over them; the temperature as the surface physics takes it
    (``numerics.surface_temperature``, ``numerics.phase_explosion_front``)."""
    nz = cfg.nz
    last = nz - cfg.boundary_layers
    T_sum = 0.0
    R_sum = 0.0
    for a in range(cols.size):
        t = columns.top[cols[a]]
        Ts = surface_temperature(cols[a] * nz + min(t, nz - 1), t + 1 < last, cfg, p, particles.mfrac,
                                 particles.state, fields.T)
        if cfg.held_front and columns.front[entries[a]]:
            Ts = p.phase_explosion_fraction * p.critical_temperature
        T_sum += Ts
        R_sum += surface_reflectivity(Ts, cfg, p)
    return T_sum / cols.size, R_sum / cols.size


@njit(cache=True)
def probe_temperatures(cols, layers, nz, T):
    """Temperature [K] of the particles of the columns ``cols`` in each layer of ``layers``, a mean
    over the columns."""
    out = np.zeros(layers.size)
    for b in range(layers.size):
        for a in range(cols.size):
            out[b] += T[cols[a] * nz + layers[b]]
        out[b] /= cols.size
    return out
