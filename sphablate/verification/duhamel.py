"""The analytic surface temperature of a half-space with constant properties under the laser pulse.

A semi-infinite body (conductivity k, density rho, heat capacity c, initially at T0) whose surface absorbs the
flux q(t) = (1 - R) I(t), with I the pulse of Zhong et al. (2024), Eq. 12 (:func:`sphablate.physics.laser.intensity`),
and loses nothing, has the surface temperature (Duhamel's theorem; Carslaw & Jaeger, Conduction of Heat in Solids,
2nd ed., Oxford 1959, Sec. 2.9)

    T_s(t) = T0 + 1 / sqrt(pi k rho c) int_0^t q(s) / sqrt(t - s) ds.

The substitution s = t - u^2 removes the singularity: int_0^sqrt(t) 2 q(t - u^2) du, integrated by the trapezoidal
rule on ``points`` nodes (the error falls as points^-2; 4001 nodes give < 1e-6 relative at 10 ns).

>>> round(float(surface_temperature([10e-9], 0.5e4, 10e-9, 0.9, 237.0, 2700.0, 897.0)[0]), 1)
502.0
"""

from __future__ import annotations

import numpy as np

from sphablate.physics.laser import intensity

__all__ = ["surface_temperature"]


def surface_temperature(times_s, fluence_J_m2: float, duration_s: float, reflectivity: float, conductivity_W_mK: float,
                        density_kg_m3: float, heat_capacity_J_kgK: float, initial_K: float = 300.0,
                        points: int = 4001) -> np.ndarray:
    """T_s [K] at each time [s] of a half-space under the pulse of fluence [J/m2] and duration [s] (see the module).
    """
    effusivity = np.sqrt(np.pi * conductivity_W_mK * density_kg_m3 * heat_capacity_J_kgK)
    out = []
    for t in np.asarray(times_s, dtype=float):
        u = np.linspace(0.0, np.sqrt(t), points)
        q = np.array([(1.0 - reflectivity) * intensity(t - x * x, fluence_J_m2, duration_s) for x in u])
        out.append(initial_K + np.trapezoid(2.0 * q, u) / effusivity)
    return np.array(out)
