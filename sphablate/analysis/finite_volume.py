"""An independent reference: the 1D heat problem of a scene solved by finite volumes (no removal).

The SPH solver's continuum problem in a column, without evaporation or phase explosion, is

    rho0 dh/dt = d/dz ( k_eff(T) dT/dz ) + s(z, t),      T = T(h),      0 < z < L      (1)

with h the specific enthalpy of the material (latent heat of fusion included), rho0 the 300 K
density (the particles never move: mass per lattice volume is fixed), and k_eff = k(T) with
the lattice density reading, k(T) (rho0 / rho(T))^2 with the paper's reading (``density``:
V = m / rho(T) in both particles of every pair, Eq. 8). The laser enters either at the surface
(``deposition="surface"``: flux (1 - R(T_s)) I(t) into the top cell) or by Beer-Lambert
absorption (``"beer_lambert"``: the source s = -d/dz [(1 - R(T_s)) I(t) exp(-int_0^z alpha dz')]
with alpha(T) of each cell, Eqs 10, 20 of Zhong et al. 2024). The surface loses the Eq. 9 flux;
the bottom is held at 300 K (the sink layers).

Discretisation (independent of the SPH code, sharing only the material laws): cell-centred
finite volumes on a grid that is fine at the surface and grows geometrically with depth; the
face flux is the Kirchhoff form (phi(T_i) - phi(T_j)) / d_ij with phi = int k_eff dT evaluated
by Simpson's rule over the two temperatures (a steady flux with k(T) to third order); explicit
Euler on the enthalpy with dt below the stability bound; the pulse energy of each step is the
exact Eq. 12 integral; the surface temperature (reflectivity, heat loss, the reported value) is
T at z = 0 extrapolated from the top two cell centres. Spatial order 2, time order 1 with steps
(set by the nm-wide surface cells) far below the spatial error.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sphablate.physics.laser import fluence_between
from sphablate.physics.losses import heat_loss_flux
from sphablate.physics.optics import absorption_coefficient, reflectivity
from sphablate.physics.roughness import rough_reflectivity
from sphablate.physics.thermo import conductivity, density, effective_heat_capacity, temperature

__all__ = ["geometric_grid", "solve_column"]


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
def _surface_temperature(T, centres, widths):
    """T at z = 0, extrapolated linearly from the centres of the top two cells (second order)."""
    return T[0] + (T[0] - T[1]) * 0.5 * widths[0] / (centres[1] - centres[0])


@njit(cache=True)
def _march(h, widths, p, rho0, t_end, fluence, duration, wavelength, solid_R, fresnel, double_fraction, heat_loss,
           beer_lambert, lattice_density, sample_dt, samples, peak):
    n = h.size
    centres = np.empty(n)
    z = 0.0
    for i in range(n):
        centres[i] = z + 0.5 * widths[i]
        z += widths[i]
    T = np.empty(n)
    k = np.empty(n)
    c = np.empty(n)
    flux = np.empty(n + 1)  # flux[i]: into cell i through its top face, W/m2 (flux[n]: bottom face)
    source = np.empty(n)
    t = 0.0
    next_sample = 0
    absorbed = 0.0
    lost = 0.0
    sunk = 0.0
    while t < t_end * (1.0 - 1e-14):
        dt_limit = t_end - t
        for i in range(n):
            T[i] = temperature(h[i], p)
            k[i] = _k_eff(T[i], p, lattice_density, rho0)
            c[i] = effective_heat_capacity(T[i], p)
        for i in range(1, n):
            d = centres[i] - centres[i - 1]
            keff = _face_conductivity(T[i - 1], T[i], k[i - 1], k[i], p, lattice_density, rho0)
            flux[i] = keff * (T[i - 1] - T[i]) / d
            # explicit stability: each cell gives at most 0.4 of its heat capacity per kelvin per face
            cap = rho0 * min(widths[i - 1] * c[i - 1], widths[i] * c[i]) * d
            dt_limit = min(dt_limit, 0.4 * cap / keff)
        # bottom face to the 300 K sink half a cell below the last centre
        flux[n] = k[n - 1] * (T[n - 1] - p.ambient_temperature) / (0.5 * widths[n - 1])
        dt_limit = min(dt_limit, 0.2 * rho0 * widths[n - 1] ** 2 * c[n - 1] / k[n - 1])
        dt = dt_limit
        Ts = _surface_temperature(T, centres, widths)
        R = rough_reflectivity(reflectivity(Ts, wavelength, solid_R, fresnel, p), double_fraction)
        incident = fluence_between(t, t + dt, fluence, duration) / dt  # mean intensity over the step, W/m2
        q = (1.0 - R) * incident
        loss = heat_loss_flux(Ts, p) if heat_loss else 0.0
        for i in range(n):
            source[i] = 0.0
        if beer_lambert:
            optical = 0.0
            for i in range(n):
                a = absorption_coefficient(T[i], wavelength, p)
                top = math.exp(-optical)
                optical += a * widths[i]
                source[i] = q * (top - math.exp(-optical))
            source[n - 1] += q * math.exp(-optical)  # what passes the column is absorbed at its bottom
        else:
            source[0] = q
        source[0] -= loss
        flux[0] = 0.0
        for i in range(n):
            h[i] += dt * (flux[i] - flux[i + 1] + source[i]) / (rho0 * widths[i])
        absorbed += q * dt
        lost += loss * dt
        sunk += flux[n] * dt
        t += dt
        for i in range(2):
            T[i] = temperature(h[i], p)
        Tn = _surface_temperature(T, centres, widths)
        if Tn > peak[0]:
            peak[0] = Tn
        while next_sample < samples.shape[0] and t >= next_sample * sample_dt:
            samples[next_sample, 0] = t
            samples[next_sample, 1] = Tn
            next_sample += 1
    return absorbed, lost, sunk


def solve_column(scene, widths=None, deposition: str = "surface", samples: int = 501):
    """Solve (1) for the laser and material of a scene (its removal switched off by construction).

    Parameters
    ----------
    scene : sphablate.scene.Scene
        Laser, material, ``physics`` switches (``fresnel_reflectivity``, ``heat_loss``, the roughness,
        ``density_in_conduction``, ``dielectric_transition``, ``temperature_dependent_properties``)
        and the column depth (``domain.size_um[-1]`` minus the sink layers) are taken from it.
    widths : array, optional
        Cell widths [m] from the surface; default :func:`geometric_grid` from 2 nm.
    deposition : {"surface", "beer_lambert"}
        Where the absorbed laser power enters.
    samples : int
        Surface-temperature samples over the run.

    Returns
    -------
    dict
        ``time`` [s] and ``surface_temperature`` [K] (at z = 0, extrapolated from the top two cells)
        at the samples,
        ``peak_surface_temperature`` [K] over every step, ``T`` [K] per cell at the end,
        ``widths`` [m], and the audit: ``absorbed``, ``surface_loss``, ``bottom_sink`` and
        ``enthalpy_change`` [J/m2].
    """
    from sphablate import materials

    d = scene.data
    dom, las, phy = d["domain"], d["laser"], d["physics"]
    material = materials.load(d["material"], d.get("material_parameters") or {}).with_options(
        dielectric_transition=phy["dielectric_transition"],
        constant_properties=not phy["temperature_dependent_properties"])
    wavelength = las["wavelength_nm"] * 1e-9
    solid_R = float(material.solid_reflectivity(wavelength) if las["solid_reflectivity"] is None
                    else las["solid_reflectivity"])
    depth = (dom["size_um"][-1] - dom["boundary_layers"] * dom["spacing_um"]) * 1e-6
    widths = geometric_grid(depth, 2e-9) if widths is None else np.asarray(widths, dtype=float)
    if deposition not in ("surface", "beer_lambert"):
        raise ValueError(f"deposition = {deposition!r}: 'surface' or 'beer_lambert'")
    rho0 = float(material.density(300.0))
    h = np.zeros(widths.size)
    end = scene.end_time_s
    table = np.full((samples, 2), np.nan)
    peak = np.array([material.parameters["ambient_temperature_K"]])
    absorbed, lost, sunk = _march(h, widths, material.params, rho0, end, las["fluence_J_cm2"] * 1e4,
                                  las["pulse_duration_ns"] * 1e-9, wavelength, solid_R, phy["fresnel_reflectivity"],
                                  scene.double_reflection_fraction,
                                  phy["heat_loss"], deposition == "beer_lambert",
                                  phy["density_in_conduction"] == "lattice", end / (samples - 1), table, peak)
    return {"time": table[:, 0], "surface_temperature": table[:, 1], "peak_surface_temperature": float(peak[0]),
            "T": material.temperature(h), "widths": widths, "absorbed": absorbed, "surface_loss": lost,
            "bottom_sink": sunk, "enthalpy_change": float(np.sum(rho0 * widths * h))}
