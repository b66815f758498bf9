"""Cubic spline smoothing kernel, Eq. 5 (Monaghan 1992), in 1, 2 and 3 dimensions.

    W(q, h) = a_D * { 1 - 3/2 q^2 + 3/4 q^3     0 <= q < 1
                    { 1/4 (2 - q)^3            1 <= q < 2
                    { 0                        q >= 2,        q = r / h

with a_D = 2/(3h) in 1D, 10/(7 pi h^2) in 2D and 1/(pi h^3) in 3D, so that
int W dV = 1. The conduction term uses G(r) = -W'(r) / r >= 0, with which
r_ij . grad_i W_ij / r_ij^2 = -G (Eqs 7-8).
"""

import numpy as np

SUPPORT = 2.0  # the kernel vanishes beyond q = 2


def normalisation(h, dimension):
    """a_D of the cubic spline [1/m^d]."""
    return {1: 2.0 / (3.0 * h), 2: 10.0 / (7.0 * np.pi * h**2), 3: 1.0 / (np.pi * h**3)}[dimension]


def value(r, h, dimension):
    """W(r, h) [1/m^d] for distances r [m] (array)."""
    q = np.asarray(r, dtype=float) / h
    w = np.where(q < 1.0, 1.0 - 1.5 * q**2 + 0.75 * q**3, np.where(q < 2.0, 0.25 * (2.0 - q) ** 3, 0.0))
    return normalisation(h, dimension) * w


def derivative(r, h, dimension):
    """dW/dr [1/m^(d+1)] for distances r [m] (array)."""
    q = np.asarray(r, dtype=float) / h
    dw = np.where(q < 1.0, -3.0 * q + 2.25 * q**2, np.where(q < 2.0, -0.75 * (2.0 - q) ** 2, 0.0))
    return normalisation(h, dimension) * dw / h


def conduction_weight(r, h, dimension):
    """G(r) = -W'(r) / r [1/m^(d+2)], the weight of the SPH Laplacian (Eqs 7-8); r > 0."""
    r = np.asarray(r, dtype=float)
    return -derivative(r, h, dimension) / r
