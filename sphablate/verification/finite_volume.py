"""An independent continuum reference: the 1D ablation problem of a scene solved by finite volumes.

The SPH solver's continuum problem in a column of material (Zhong et al. 2024, Secs 3.1-3.3) is

    rho0 dh/dt = d/dz ( k_eff(T) dT/dz ) + s(z, t),      T = T(h),      s(t) < z < L      (1)

with h the specific enthalpy of the material (latent heat of fusion included), rho0 the 300 K
density (mass per lattice volume is fixed: the particles never move), and k_eff = k(T) with the
lattice density reading, k(T) (rho0 / rho(T))^2 with the paper's reading (``density``: V = m / rho(T)
in both particles of every pair, Eq. 8). The laser enters at the surface (``deposition="surface"``:
the flux (1 - R(T_s)) I(t) into the top cell, the limit of the paper's one-spacing absorption) or by
Beer-Lambert absorption (``"beer_lambert"``: s = -d/dz [(1 - R(T_s)) I(t) exp(-int alpha dz')] with
alpha(T) of each cell, Eqs 10, 20). The surface loses the Eq. 9 flux and, with evaporation, the
latent heat L_v mdot(T_s) of the Hertz-Knudsen flux (Eq. 15), which also removes its mass; material
that reaches 0.91 T_c is removed by phase explosion (Sec. 3.2). The bottom is held at 300 K.

Discretisation (independent of the SPH code, sharing only the material laws and the laser's exact
pulse integral): cell-centred finite volumes in material coordinates (a cell keeps its mass; the
removed surface moves through the cells), uniform cells of ``cell_m`` down to a depth the removal
cannot pass, then growing geometrically; the face flux is the Kirchhoff form
(phi(T_i) - phi(T_j)) / d_ij with phi = int k_eff dT evaluated by Simpson's rule over the two
temperatures; backward Euler in time with the enthalpy linearised about the latest iterate
(h^{k+1} = h^k + c_eff (T^{k+1} - T^k), a tridiagonal solve per pass, passes until |dT| < 0.01 K),
so the energy of every step balances to round-off; the step is limited by the temperature change per
step and by the removal (at most a few cells per step). The surface temperature (reflectivity,
evaporation, heat loss) is T at the top face, extrapolated from the top two cell centres. Removal: a
top cell whose centre reaches 0.91 T_c leaves whole (so the front is resolved to one cell), the
evaporated mass leaves the top cell, which merges into the next once thinner than a tenth of a cell.
Spatial order 1 in the front position and 2 in the temperatures; :func:`solve_ablation`'s error is
measured by halving ``cell_m`` (``tests/test_finite_volume.py``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sphablate.physics.laser import train_fluence_between
from sphablate.physics.losses import heat_loss_flux
from sphablate.physics.optics import absorption_coefficient, reflectivity
from sphablate.physics.removal import evaporation_flux
from sphablate.physics.roughness import rough_reflectivity
from sphablate.physics.thermo import conductivity, density, effective_heat_capacity, temperature

__all__ = ["geometric_grid", "ablation_grid", "solve_column", "solve_ablation"]

#: audit entries of :func:`solve_ablation` [J/m2], in the order the march returns them
AUDIT = ("incident", "absorbed", "surface_loss", "evaporation_latent", "evaporation_sensible", "ejected",
         "bottom_sink", "enthalpy_change")


def geometric_grid(depth_m: float, first_cell_m: float, growth: float = 1.03, largest_cell_m: float = 50e-9):
    """Cell widths [m] from the surface down: ``first_cell_m`` growing by ``growth`` per cell up to
    ``largest_cell_m``, the last cell cut so the widths sum to ``depth_m``."""
    widths, total, w = [], 0.0, first_cell_m
    while total + w < depth_m:
        widths.append(w)
        total += w
        w = min(w * growth, largest_cell_m)
    widths.append(depth_m - total)
    return np.asarray(widths)


def ablation_grid(depth_m: float, cell_m: float, uniform_m: float, growth: float = 1.05,
                  largest_cell_m: float = 50e-9):
    """Cell widths [m]: ``cell_m`` down to ``uniform_m`` (the depth the removal may reach and the layer it heats),
    then growing by ``growth`` per cell up to ``largest_cell_m``, summing to ``depth_m``."""
    uniform_m = min(uniform_m, depth_m)
    n = max(1, int(uniform_m / cell_m + 1e-9))
    widths = np.full(n, cell_m)
    rest = depth_m - n * cell_m
    if rest > 1e-3 * cell_m:
        widths = np.concatenate([widths, geometric_grid(rest, cell_m * growth, growth, largest_cell_m)])
    return widths


@njit(cache=True)
def _k_eff(T, p, lattice_density, rho0):
    k = conductivity(T, p)
    if lattice_density:
        return k
    ratio = rho0 / density(T, p)
    return k * ratio * ratio


@njit(cache=True)
def _face_conductivity(Ta, Tb, ka, kb, p, lattice_density, rho0):
    """(phi(Ta) - phi(Tb)) / (Ta - Tb), phi = int k_eff dT, by Simpson's rule [W/(m K)]."""
    return (ka + 4.0 * _k_eff(0.5 * (Ta + Tb), p, lattice_density, rho0) + kb) / 6.0


@njit(cache=True)
def _surface_temperature(T, widths, first):
    """T at the top face of cell ``first``, extrapolated linearly from the centres of the top two cells."""
    return T[first] + (T[first] - T[first + 1]) * widths[first] / (widths[first] + widths[first + 1])


@njit(cache=True)
def _surface_fluxes(Ts, incident, wavelength, solid_R, fresnel, double_fraction, p, evaporation, heat_loss):
    """(absorbed flux (1 - R(T_s)) I [W/m2], Hertz-Knudsen flux [kg/(m2 s)], heat-loss flux [W/m2]) at T_s [K]."""
    R = rough_reflectivity(reflectivity(Ts, wavelength, solid_R, fresnel, p), double_fraction)
    mdot = evaporation_flux(Ts, p) if evaporation and Ts >= p.melting_point else 0.0
    loss = heat_loss_flux(Ts, p) if heat_loss else 0.0
    return (1.0 - R) * incident, mdot, loss


@njit(cache=True)
def _thomas(lower, diag, upper, rhs, x, lo, hi):
    """Solve the tridiagonal system on rows lo..hi in place (x receives the solution; diag, rhs are overwritten)."""
    for i in range(lo + 1, hi + 1):
        w = lower[i] / diag[i - 1]
        diag[i] -= w * upper[i - 1]
        rhs[i] -= w * rhs[i - 1]
    x[hi] = rhs[hi] / diag[hi]
    for i in range(hi - 1, lo - 1, -1):
        x[i] = (rhs[i] - upper[i] * x[i + 1]) / diag[i]


@njit(cache=True)
def _march(h, widths, p, rho0, t_end, fluence, duration, pulses, period, wavelength, solid_R, fresnel,
           double_fraction, heat_loss, beer_lambert, lattice_density, evaporation, phase_explosion, dt_max, dT_max,
           cell_m, k_factor, sample_dt, samples, audit, state):
    """Step (1) from t = 0 to t_end [s]; h [J/kg] and widths [m] are updated in place (cells above state[0] removed).

    samples[j] = (t, T_s, depth) every sample_dt; audit (see AUDIT) and state = (first cell, peak T_s, depth
    [m], phase-explosion depth [m], steps) are filled in."""
    n = h.size
    T0 = p.ambient_temperature
    T_pe = p.phase_explosion_fraction * p.critical_temperature
    h_old = np.empty(n)
    T = np.empty(n)
    Tk = np.empty(n)
    c = np.empty(n)
    k = np.empty(n)
    G = np.zeros(n + 1)  # G[i]: conductance [W/(m2 K)] between cell i-1 and i (G[n]: the bottom sink)
    lower = np.empty(n)
    diag = np.empty(n)
    upper = np.empty(n)
    rhs = np.empty(n)
    source = np.zeros(n)
    for i in range(n):
        T[i] = temperature(h[i], p)
    first = 0
    t = 0.0
    dt = min(dt_max, t_end) * 1e-2
    next_sample = 0
    depth = 0.0
    depth_pe = 0.0
    peak = T0
    steps = 0
    energy_start = 0.0
    for i in range(n):
        energy_start += rho0 * widths[i] * h[i]
    while t < t_end * (1.0 - 1e-14) and first < n - 2:
        dt = min(dt, dt_max, t_end - t)
        # active cells: down to the deepest one warmer than 300 K + 1e-6 K plus a margin (deeper cells stay at 300 K)
        last = first + 2
        for i in range(first, n):
            if T[i] > T0 + 1e-6:
                last = i
        last = min(n - 1, last + 32)
        for i in range(first, last + 1):
            h_old[i] = h[i]
            Tk[i] = T[i]
        incident = train_fluence_between(t, t + dt, fluence, duration, pulses, period) / dt
        mdot = 0.0
        q = 0.0
        loss = 0.0
        Ts = T0
        for _ in range(20):
            for i in range(first, last + 1):
                c[i] = effective_heat_capacity(Tk[i], p)
                k[i] = _k_eff(Tk[i], p, lattice_density, rho0)
            for i in range(first + 1, last + 1):
                d = 0.5 * (widths[i - 1] + widths[i])
                G[i] = k_factor * _face_conductivity(Tk[i - 1], Tk[i], k[i - 1], k[i], p, lattice_density, rho0) / d
            # the cell below the active range is at 300 K (the column's bottom: the sink half a cell below)
            G[last + 1] = k_factor * (k[last] / (0.5 * widths[last]) if last == n - 1 else
                                      _face_conductivity(Tk[last], T0, k[last], _k_eff(T0, p, lattice_density, rho0),
                                                         p, lattice_density, rho0)
                                      / (0.5 * (widths[last] + widths[last + 1])))
            Ts = _surface_temperature(Tk, widths, first)
            q, mdot, loss = _surface_fluxes(Ts, incident, wavelength, solid_R, fresnel, double_fraction, p,
                                            evaporation, heat_loss)
            for i in range(first, last + 1):
                source[i] = 0.0
            if beer_lambert:
                optical = 0.0
                for i in range(first, last + 1):
                    top = math.exp(-optical)
                    optical += absorption_coefficient(Tk[i], wavelength, p) * widths[i]
                    source[i] = q * (top - math.exp(-optical))
                source[last] += q * math.exp(-optical)
            else:
                source[first] = q
            source[first] -= loss + p.latent_heat_vaporisation * mdot
            for i in range(first, last + 1):
                m = rho0 * widths[i]
                up = G[i] if i > first else 0.0
                down = G[i + 1]
                lower[i] = -dt * up
                upper[i] = -dt * down
                diag[i] = m * c[i] + dt * (up + down)
                rhs[i] = m * (c[i] * Tk[i] - h[i] + h_old[i]) + dt * source[i]
            rhs[last] += dt * G[last + 1] * T0
            _thomas(lower, diag, upper, rhs, T, first, last)
            change = 0.0
            for i in range(first, last + 1):
                h[i] = h[i] + c[i] * (T[i] - Tk[i])
                change = max(change, abs(T[i] - Tk[i]))
                Tk[i] = temperature(h[i], p)
            if change < 1e-2:
                break
        step_change = 0.0
        for i in range(first, last + 1):
            T[i] = Tk[i]
            step_change = max(step_change, abs(T[i] - temperature(h_old[i], p)))
        audit[0] += incident * dt
        audit[1] += q * dt
        audit[2] += loss * dt
        audit[3] += p.latent_heat_vaporisation * mdot * dt
        audit[6] += G[last + 1] * (T[last] - T0) * dt
        t += dt
        steps += 1
        peak = max(peak, Ts)
        # removal: evaporated mass from the top cell, then phase explosion of cells at 0.91 T_c
        removed = 0
        if mdot > 0.0:
            dz = min(mdot * dt / rho0, widths[first])
            audit[4] += rho0 * dz * h[first]
            widths[first] -= dz
            depth += dz
            if widths[first] < 0.1 * cell_m:
                # merge the sliver into the cell below (mass and enthalpy conserved)
                m0 = rho0 * widths[first]
                m1 = rho0 * widths[first + 1]
                h[first + 1] = (m0 * h[first] + m1 * h[first + 1]) / (m0 + m1)
                widths[first + 1] += widths[first]
                T[first + 1] = temperature(h[first + 1], p)
                widths[first] = 0.0
                first += 1
        while phase_explosion and first < n - 2 and T[first] >= T_pe:
            audit[5] += rho0 * widths[first] * h[first]
            depth += widths[first]
            depth_pe += widths[first]
            first += 1
            removed += 1
        while next_sample < samples.shape[0] and t >= next_sample * sample_dt * (1.0 - 1e-12):
            samples[next_sample, 0] = t
            samples[next_sample, 1] = _surface_temperature(T, widths, first)
            samples[next_sample, 2] = depth
            next_sample += 1
        # next step: about dT_max per step, fewer than four cells removed
        grow = dT_max / max(step_change, 1e-30)
        if removed > 3:
            grow = min(grow, 0.5)
        dt *= min(1.5, max(0.5, grow))
    energy_end = 0.0
    for i in range(first, n):
        energy_end += rho0 * widths[i] * h[i]
    audit[7] = energy_end - energy_start
    state[0] = first
    state[1] = peak
    state[2] = depth
    state[3] = depth_pe
    state[4] = steps


def _inputs(scene):
    """(the scene with its spacing resolved, material, wavelength [m], solid reflectivity, column depth [m])."""
    scene = scene.resolved()[0]
    depth = (scene.domain.size_um[-1] - scene.domain.boundary_layers * scene.domain.spacing_um)
    return scene, scene.material(), scene.laser.wavelength_nm * 1e-9, scene.solid_reflectivity(), depth * 1e-6


def solve_ablation(scene, cell_m: float = 1e-9, uniform_m: float | None = None, deposition: str = "surface",
                   removal: bool = True, widths=None, dt_max_s: float | None = None,
                   max_temperature_change_K: float = 20.0, samples: int = 501, conductivity_factor: float = 1.0):
    """Solve (1) for the laser, material and physics of a scene, with removal (its switches) or without.

    Parameters
    ----------
    scene : sphablate.scene.Scene
        Laser (wavelength, the peak fluence F0 on the axis whatever its convention, pulse train), material and
        ``physics`` switches (``evaporation``, ``phase_explosion``, ``fresnel_reflectivity``, ``heat_loss``, the
        roughness, ``density_in_conduction``, ``dielectric_transition``, ``temperature_dependent_properties``);
        the column depth is ``domain.size_um[-1]`` minus the sink layers.
    cell_m : float
        Width [m] of the uniform cells at the surface.
    uniform_m : float, optional
        Depth [m] of the uniform cells; default the recession bound of the reduction plus 1 um.
    deposition : {"surface", "beer_lambert"}
        Where the absorbed laser power enters.
    removal : bool
        False: no evaporation and no phase explosion whatever the scene says.
    widths : array, optional
        Cell widths [m] from the surface instead of :func:`ablation_grid`.
    dt_max_s : float, optional
        Largest step [s]; default the end time / 4000.
    max_temperature_change_K : float
        The step aims at this largest temperature change per step.
    samples : int
        History samples over the run.
    conductivity_factor : float
        k_eff multiplied by this: the continuum problem an SPH lattice of second moment M2 converges to (its
        Laplacian is M2 times the exact one; ``laplacian_moment`` of a run), so that the floor M2 leaves can be
        measured.

    Returns
    -------
    dict
        ``depth``, ``depth_phase_explosion``, ``depth_evaporation`` [m]; ``peak_surface_temperature`` [K];
        ``time`` [s], ``surface_temperature`` [K], ``depth_history`` [m] at the samples; ``T`` [K] and
        ``widths`` [m] of the cells left; ``steps``; the audit [J/m2] (:data:`AUDIT`) and
        ``energy_balance_error`` = absorbed - loss - latent - sensible - ejected - sink - enthalpy change.
    """
    from sphablate.solver import reduction

    if deposition not in ("surface", "beer_lambert"):
        raise ValueError(f"deposition = {deposition!r}: 'surface' or 'beer_lambert'")
    scene, material, wavelength, solid_R, depth = _inputs(scene)
    las, phy = scene.laser, scene.physics
    if widths is None:
        if uniform_m is None:
            uniform_m = reduction.max_recession(scene) + 1e-6
        widths = ablation_grid(depth, cell_m, uniform_m)
    widths = np.array(widths, dtype=float)
    rho0 = float(material.density(300.0))
    h = np.zeros(widths.size)
    end = scene.end_time_s
    table = np.full((samples, 3), np.nan)
    audit = np.zeros(len(AUDIT))
    state = np.zeros(5)
    _march(h, widths, material.params, rho0, end, scene.peak_fluence_J_m2, scene.pulse_window_s,
           las.pulses, scene.pulse_period_s if las.pulses > 1 else 1.0, wavelength, solid_R,
           phy.fresnel_reflectivity, scene.double_reflection_fraction, phy.heat_loss,
           deposition == "beer_lambert", phy.density_in_conduction == "lattice",
           removal and phy.evaporation, removal and phy.phase_explosion,
           dt_max_s if dt_max_s is not None else end / 4000, max_temperature_change_K, cell_m,
           conductivity_factor, end / (samples - 1), table, audit, state)
    first = int(state[0])
    result = dict(zip(AUDIT, audit.tolist()))
    result["energy_balance_error"] = (result["absorbed"] - result["surface_loss"] - result["evaporation_latent"]
                                      - result["evaporation_sensible"] - result["ejected"] - result["bottom_sink"]
                                      - result["enthalpy_change"])
    result.update(depth=float(state[2]), depth_phase_explosion=float(state[3]),
                  depth_evaporation=float(state[2] - state[3]), peak_surface_temperature=float(state[1]),
                  steps=int(state[4]), time=table[:, 0], surface_temperature=table[:, 1],
                  depth_history=table[:, 2], T=material.temperature(h[first:]), widths=widths[first:].copy())
    return result


def solve_column(scene, widths=None, deposition: str = "surface", samples: int = 501):
    """The heat problem (1) of a scene without removal (:func:`solve_ablation` with ``removal=False``) on
    ``widths`` (default :func:`geometric_grid` from 2 nm).

    Returns the dict of :func:`solve_ablation` plus ``enthalpy_change`` as the audit's closing term.
    """
    _, _, _, _, depth = _inputs(scene)
    widths = geometric_grid(depth, 2e-9) if widths is None else np.asarray(widths, dtype=float)
    return solve_ablation(scene, cell_m=float(widths[0]), deposition=deposition, removal=False, widths=widths,
                          samples=samples)
