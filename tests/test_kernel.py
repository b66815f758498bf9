"""Cubic spline kernel (Eq. 5) and the SPH Laplacian on the particle lattice."""

import numpy as np
import pytest

from sphablate.solver import kernel
from sphablate.solver.lattice import Lattice
from sphablate.solver.sweep import conduction_of, plan


@pytest.mark.parametrize("dimension", [1, 2, 3])
def test_kernel_integrates_to_one(dimension):
    # continuum normalisation: int W dV over the radial support, fine quadrature (error ~1e-8)
    h = 1.3
    r = np.linspace(0.0, 2 * h, 200001)
    shell = {1: 2.0, 2: 2 * np.pi * r, 3: 4 * np.pi * r**2}[dimension]
    assert np.trapezoid(kernel.value(r, h, dimension) * shell, r) == pytest.approx(1.0, abs=1e-8)


def test_kernel_derivative_matches_finite_difference():
    h, r = 0.7, np.linspace(0.05, 1.45, 57)
    fd = (kernel.value(r + 1e-7, h, 3) - kernel.value(r - 1e-7, h, 3)) / 2e-7
    np.testing.assert_allclose(kernel.derivative(r, h, 3), fd, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("dimension", [1, 2, 3])
@pytest.mark.parametrize("ratio", [1.2, 1.5, 2.0])
def test_lattice_moments(dimension, ratio):
    """Zeroth moment ~1, first moments vanish exactly, gradient moment ~ -identity."""
    lat = Lattice((1, 1, 1), 1.0, dimension, 0, ratio)
    off, G, r = lat.stencil
    dxs = off.astype(float)
    w_self = kernel.value(0.0, ratio, dimension)
    zeroth = w_self + np.sum(kernel.value(r, ratio, dimension))
    # lattice sums of the cubic spline are within 2.5 % of the integral for h/dx >= 1.2
    assert zeroth == pytest.approx(1.0, abs=2.5e-2)
    first = np.sum(dxs * kernel.value(r, ratio, dimension)[:, None], axis=0)
    np.testing.assert_allclose(first, 0.0, atol=1e-14)
    # sum_j V_j (r_j - r_i) (x) grad_i W_ij, with grad_i W = -(r_j - r_i) W'/r = (r_j - r_i) G
    grad_moment = -np.einsum("ma,mb,m->ab", dxs, dxs, G)
    used = [a for a, u in enumerate((dimension >= 2, dimension == 3, True)) if u]
    np.testing.assert_allclose(grad_moment[np.ix_(used, used)], -np.eye(dimension), atol=2.5e-2)


@pytest.mark.parametrize("dimension", [1, 2, 3])
def test_laplacian_of_quadratic_is_exact_up_to_lattice_moment(dimension):
    """Eq. 7 with uniform k on T = a x^2 + b y^2 + c z^2 + linear gives 2 k M2 (a + b + c) in the interior.

    M2, the lattice second moment, is 1 for an exact operator; it depends on h/dx
    only, so this is an identity to round-off, and M2 is within 2 % of 1.
    """
    dx = 0.2e-6
    n = {1: (1, 1, 16), 2: (16, 1, 16), 3: (12, 12, 12)}[dimension]
    lat = Lattice(n, dx, dimension, 0, 1.5)
    x, y, z = lat.positions.T
    a, b, c = 3.0e12, -1.0e12, 2.0e12
    used = np.array([dimension >= 2, dimension == 3, True])
    T = 500.0 + (a * x**2 + 1e6 * x) * used[0] + b * y**2 * used[1] + c * z**2 + 2e6 * z
    N = lat.n_particles
    k = np.ones(N)
    V = np.full(N, lat.particle_measure)
    power, _ = conduction_of(plan(lat), T, k, V)
    reach = int(np.ceil(2 * 1.5))
    interior = np.ones(N, bool)
    for axis, size in enumerate(n):
        if used[axis]:
            idx = lat.indices[axis]
            interior &= (idx >= reach) & (idx < size - reach)
    laplacian = power[interior] / V[interior]
    expected = 2.0 * lat.laplacian_moment * (a * used[0] + b * used[1] + c)
    np.testing.assert_allclose(laplacian, expected, rtol=1e-9)
    assert abs(lat.laplacian_moment - 1.0) < 0.02
