"""Spatial beam profiles: the fluence each point of the surface receives (the pulse's course in time,
single or a train, is :mod:`.laser`). Pure NumPy: the scene checks use it without loading numba.

Spatial profiles (``laser.spatial_profile``), F(r) at radius r from the beam axis:

- ``flat``: F over the whole irradiated area (Zhong et al. 2024: a flat-top patch between cold walls);
- ``gaussian``: F(r) = F0 exp(-2 r^2 / w^2), w the 1/e^2 intensity radius (``laser.spot_radius_um``);
  a pulse of energy E has the peak fluence F0 = 2 E / (pi w^2) and the average fluence
  E / (pi w^2) = F0 / 2 (Liu, Opt. Lett. 7 (1982) 196, doi 10.1364/OL.7.000196);
- ``top_hat``: F(r) = F0 for r <= R, 0 beyond (R = ``laser.spot_radius_um``), F0 = E / (pi R^2).

``laser.fluence_J_cm2`` is the peak fluence F0 or the average fluence E / (pi w^2) as
``laser.fluence_convention`` says (the two agree for flat and top_hat); with ``laser.pulse_energy_uJ``
the fluence follows from the energy instead.
"""

import math

import numpy as np

PROFILES = ("flat", "gaussian", "top_hat")
CONVENTIONS = ("peak", "average")


def peak_fluence(profile, fluence, convention="peak", radius=None, pulse_energy=None):
    """F0 [J/m2], the fluence on the beam axis.

    Parameters
    ----------
    profile : one of :data:`PROFILES`
    fluence : float
        ``laser.fluence_J_cm2`` in J/m2 (ignored with ``pulse_energy``).
    convention : "peak" or "average"
        What ``fluence`` is: F0, or E / (pi w^2) (= F0 / 2 for a Gaussian; = F0 for flat and top_hat).
    radius : float, optional
        w (gaussian) or R (top_hat) [m].
    pulse_energy : float, optional
        E [J]: F0 = 2 E / (pi w^2) (gaussian), E / (pi R^2) (top_hat).

    >>> round(peak_fluence("gaussian", 0.0, radius=10e-6, pulse_energy=10e-6) * 1e-4, 3)  # J/cm2
    6.366
    >>> peak_fluence("gaussian", 5e4, convention="average", radius=1e-5) / 5e4
    2.0
    """
    if pulse_energy is not None:
        return (2.0 if profile == "gaussian" else 1.0) * pulse_energy / (math.pi * radius**2)
    return fluence * (2.0 if profile == "gaussian" and convention == "average" else 1.0)


def relative_fluence(r, profile, radius=None):
    """F(r) / F0 at radii r [m] (array-like) from the beam axis."""
    r = np.asarray(r, dtype=float)
    if profile == "gaussian":
        return np.exp(-2.0 * (r / radius) ** 2)
    if profile == "top_hat":
        return np.where(r <= radius, 1.0, 0.0)
    return np.ones_like(r)


def fraction_inside_square(profile, radius, half_x, half_y=None):
    """Share of a centred beam's energy that falls on the rectangle |x| <= half_x, |y| <= half_y [m]
    (a 2D slab: |x| <= half_x, the beam uniform along y; half_y None)."""
    if profile == "gaussian":
        share = [math.erf(math.sqrt(2.0) * h / radius) for h in (half_x, half_y) if h is not None]
        return float(np.prod(share))
    if profile == "top_hat" and half_y is not None:
        return 4.0 * _circle_in_quadrant_box(radius, half_x, half_y) / (math.pi * radius**2)
    if profile == "top_hat":
        return min(1.0, half_x / radius)
    return 1.0


def _circle_in_quadrant_box(R, a, b):
    """Area of the quarter disc x, y >= 0, x^2 + y^2 <= R^2 inside the box x <= a, y <= b (exact): the integral
    of min(sqrt(R^2 - x^2), b) over 0 <= x <= min(a, R), with int sqrt(R^2 - x^2) dx = (x sqrt(R^2 - x^2) +
    R^2 asin(x / R)) / 2."""
    def arc(x):
        return 0.5 * (x * math.sqrt(max(R * R - x * x, 0.0)) + R * R * math.asin(min(x / R, 1.0)))

    end = min(a, R)
    flat = min(end, math.sqrt(max(R * R - b * b, 0.0)))  # where the circle is above y = b
    return b * flat + arc(end) - arc(flat)
