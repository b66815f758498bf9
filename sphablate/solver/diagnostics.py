"""What a run records while it steps: the depth of each column, the state of the axis surface, the
temperatures at the probe depths.

Compiled, and recorded inside the time loop (:func:`advance_through`): a run records a history point hundreds of
times (``output.history_interval_ns``, default end / 500), and a short 1D column spent more time going back and
forth between Python and the kernels for its records than stepping: the 358-record column of
``python benchmarks/bench_solver.py --threads 1`` (``column_run``) took 0.063 s with a kernel call and a record
from Python per stop, 0.013 s this way (AMD EPYC 2-core, 2026-12-18).
"""

import numpy as np
from numba import njit

from ..physics.laser import train_intensity
from .lattice import EJECTED, EVAPORATED
from .step import OK, advance, surface_reflectivity, surface_temperature

#: the columns of a history row (:func:`history_row`); the temperatures at the probe depths follow them
HISTORY_FIELDS = ("time", "depth", "surface_temperature", "reflectivity", "intensity", "plume_transmission",
                  "plume_temperature", "plume_vapour_share")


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


@njit(cache=True)
def history_row(row, cfg, p, particles, fields, columns, clock, axis_cols, axis_entries, probe_layers):
    """One history point now into ``row`` (:data:`HISTORY_FIELDS`, then the probes): time [s], mean axis depth [m],
    axis surface temperature [K] and reflectivity, incident intensity [W/m2], the axis plume's transmission [1] (1
    without plume shielding), vapour temperature [K] and the vapour's share of its optical depth [1] (means over the
    axis columns, at ``axis_entries`` among the irradiated ones), and the temperatures [K] at the ``probe_layers``."""
    t = clock.t[()]
    row[0] = t
    row[1] = column_depths(axis_cols, cfg.spacing, cfg.nz, particles.state, particles.mfrac, columns.top)[0].mean()
    row[2], row[3] = axis_surface(axis_cols, axis_entries, cfg, p, particles, fields, columns)
    row[4] = train_intensity(t, cfg.fluence, cfg.duration, cfg.pulses, cfg.period)
    n = axis_entries.size
    for f, values in enumerate((columns.transmission, columns.plume_temperature, columns.vapour_share)):
        total = 0.0
        for a in range(n):
            total += values[axis_entries[a]]
        row[5 + f] = total / n
    row[len(HISTORY_FIELDS):] = probe_temperatures(axis_cols, probe_layers, cfg.nz, fields.T)


@njit(cache=True)
def advance_through(stops, caps, records, pauses, k, budget, history, recorded, cfg, p, sp, particles, fields,
                    stencil, columns, padded, partials, clock, audit, axis_cols, axis_entries, probe_layers):
    """Step through the output stops from stop ``k`` on, recording the history on the way, for at most ``budget``
    steps; returns (OK or NON_FINITE, the first stop not yet passed).

    Stop ``k`` is reached at ``stops[k]`` [s] with no step crossing ``caps[k]`` (see :func:`.step.advance`); a stop
    with ``records[k]`` then writes :func:`history_row` into ``history[recorded]`` (``recorded``, a 0-d count,
    then grows) unless no time has passed since the last row; after a stop with ``pauses[k]`` (a snapshot: Python
    takes it) the call returns. One call replaces the Python loop of one kernel call and one record per stop.
    """
    first_step = clock.steps[()]
    while k < stops.size:
        t_stop = stops[k]
        if clock.t[()] < t_stop * (1.0 - 1e-14):
            left = budget - (clock.steps[()] - first_step)
            if left <= 0:
                return OK, k
            code = advance(t_stop, caps[k], left, cfg, p, sp, particles, fields, stencil, columns, padded, partials,
                           clock, audit)
            if code != OK or clock.t[()] < t_stop * (1.0 - 1e-14):
                return code, k
        n = recorded[()]
        if records[k] and (n == 0 or clock.t[()] > history[n - 1, 0]):
            history_row(history[n], cfg, p, particles, fields, columns, clock, axis_cols, axis_entries, probe_layers)
            recorded[()] = n + 1
        k += 1
        if pauses[k - 1]:
            return OK, k
    return OK, k
