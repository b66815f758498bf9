"""Optical properties: refractive index, reflectivity and absorption coefficient.

Solid (T < T_m): the room-temperature Lorentz-Drude model of Rakic et al.,
Appl. Opt. 37 (1998) 5271, with the dielectric function

    eps(w) = 1 - f_0 w_p^2 / (w (w + i G_0)) + sum_j f_j w_p^2 / (w_j^2 - w^2 - i w G_j)

(all energies in eV), whose normal-incidence reflectivity is held constant in
temperature as in the paper (Sec. 3.3), unless a scene overrides it.

Liquid below ``dielectric_fraction * T_c``: the free-electron Drude model of
Eq. 18 (Zhong et al. 2024; docs/physics_notes.md Sec. 2), with n_e = Z rho(T) / m_a,
sigma = 1 / rho_e(T), w_p^2 = n_e e^2 / (eps_0 m_e), gamma = eps_0 w_p^2 / sigma:

    eps_1 = 1 - w_p^2 / (gamma^2 + w^2),  eps_2 = w_p^2 gamma / (w (gamma^2 + w^2))
    n_R = sqrt((|eps| + eps_1) / 2),      n_I = sqrt((|eps| - eps_1) / 2)

Reflectivity from Eq. 17, R = ((n_R - 1)^2 + n_I^2) / ((n_R + 1)^2 + n_I^2),
absorption coefficient from Eq. 20, alpha = 4 pi n_I / lambda.

Above ``dielectric_fraction * T_c`` the paper's Eq. 19 is unknown; the material
names one of these models (``ABOVE_ONSET_MODELS``):

- ``drude_continued`` (0): Eq. 18 continued with the falling density and
  conductivity laws;
- ``dielectric_transition`` (1): the free-electron fraction falls linearly from
  1 at the onset to 0 at T_c (n_e and sigma scaled together, gamma unchanged),
  so eps -> 1: the metal turns into a transparent dielectric at T_c, the picture
  the paper takes from its ref. [21] (Porneala & Willis 2006);
- ``frozen`` (2): the refractive index stays at its value at the onset.
"""

import cmath
import math

from numba import njit

from .constants import (
    ELECTRON_MASS,
    ELEMENTARY_CHARGE,
    PLANCK_REDUCED_EV_S,
    SPEED_OF_LIGHT,
    VACUUM_PERMITTIVITY,
)
from .models import ABOVE_ONSET_MODELS  # noqa: F401 (re-exported: the codes of the models below)
from .thermo import electrical_resistivity, table_density

MIN_WAVELENGTH_M = 200e-9
MAX_WAVELENGTH_M = 2000e-9


@njit(cache=True)
def solid_refractive_index(wavelength, p):
    """Complex index n_R + i n_I of the solid from the Lorentz-Drude model (Rakic 1998)."""
    E = 2.0 * math.pi * SPEED_OF_LIGHT / wavelength * PLANCK_REDUCED_EV_S  # photon energy, eV
    wp2 = p.ld_plasma_energy**2
    eps = 1.0 - p.ld_f[0] * wp2 / (E * (E + 1j * p.ld_gamma[0]))
    for j in range(1, p.ld_f.size):
        eps += p.ld_f[j] * wp2 / ((p.ld_omega[j] ** 2 - E * E) - 1j * E * p.ld_gamma[j])
    return cmath.sqrt(eps)


@njit(cache=True)
def drude_refractive_index(electron_density, resistivity, wavelength):
    """Complex index from the free-electron Drude model (Eq. 18).

    Parameters: electron_density n_e [1/m3], resistivity rho_e [Ohm m],
    wavelength [m]. The principal square root gives n_I >= 0.
    """
    w = 2.0 * math.pi * SPEED_OF_LIGHT / wavelength
    wp2 = electron_density * ELEMENTARY_CHARGE**2 / (VACUUM_PERMITTIVITY * ELECTRON_MASS)
    gamma = VACUUM_PERMITTIVITY * wp2 * resistivity
    eps = 1.0 - wp2 / (w * (w + 1j * gamma))
    return cmath.sqrt(eps)


@njit(cache=True)
def liquid_refractive_index(T, wavelength, p):
    """Complex index of the liquid at T [K]: Eq. 18 below the onset, the chosen model above."""
    onset = p.dielectric_fraction * p.critical_temperature
    fraction = 1.0
    if T > onset:
        if p.above_onset_model == 2:
            T = onset
        elif p.above_onset_model == 1:
            fraction = max(0.0, (p.critical_temperature - T) / (p.critical_temperature - onset))
    n_e = fraction * p.valence * table_density(T, p) / p.atomic_mass
    if n_e <= 0.0:
        return 1.0 + 0.0j
    return drude_refractive_index(n_e, electrical_resistivity(T, p) / fraction, wavelength)


@njit(cache=True)
def refractive_index(T, wavelength, p):
    """Complex refractive index n_R + i n_I at temperature T [K] and wavelength [m]."""
    if T < p.melting_point:
        return solid_refractive_index(wavelength, p)
    return liquid_refractive_index(T, wavelength, p)


@njit(cache=True)
def fresnel_reflectivity(n):
    """Normal-incidence reflectivity of a complex index n (Eq. 17)."""
    return ((n.real - 1.0) ** 2 + n.imag**2) / ((n.real + 1.0) ** 2 + n.imag**2)


@njit(cache=True)
def reflectivity(T, wavelength, solid_value, fresnel, p):
    """Reflectivity R(T) used for the absorbed intensity (1 - R) I.

    ``solid_value`` is the solid's constant reflectivity (the material's or a
    scene override); with ``fresnel`` false it is used at every temperature.
    """
    if T < p.melting_point or not fresnel:
        return solid_value
    return fresnel_reflectivity(liquid_refractive_index(T, wavelength, p))


@njit(cache=True)
def lowest_reflectivity(T, wavelength, solid_value, fresnel, p):
    """The smallest reflectivity R(T) over the temperatures T [K] (array)."""
    lowest = math.inf
    for value in T:
        lowest = min(lowest, reflectivity(value, wavelength, solid_value, fresnel, p))
    return lowest


@njit(cache=True)
def absorption_coefficient(T, wavelength, p):
    """Optical absorption coefficient alpha = 4 pi n_I / lambda [1/m] (Eq. 20)."""
    return 4.0 * math.pi * refractive_index(T, wavelength, p).imag / wavelength
