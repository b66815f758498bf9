"""The particle lattice of a scene: shape, positions, boundary layers, irradiated columns, stencil.

Particles sit on a fixed cubic lattice of spacing dx (they move only once
ejected), so neighbours are a fixed stencil of lattice offsets within the
kernel support 2h. Arrays are flattened with the depth index fastest,
``i = (ix * ny + iy) * nz + iz``; ``iz = 0`` is the initial top layer, whose
particles' centres lie dx/2 below the initial surface z = 0. The box is centred
on the beam axis x = y = 0.
"""

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import kernel

ACTIVE, BOUNDARY, EJECTED, EVAPORATED = 0, 1, 2, 3


@dataclass(frozen=True)
class Lattice:
    """Geometry of a particle lattice.

    Parameters
    ----------
    shape : (nx, ny, nz) particle counts (1 on unused axes: 1D (1, 1, nz), 2D (nx, 1, nz)).
    spacing : dx [m].
    dimension : 1, 2 or 3.
    boundary_layers : thermal sink layers on the sides and the bottom.
    h_over_dx : smoothing length ratio h / dx.
    """

    shape: tuple
    spacing: float
    dimension: int
    boundary_layers: int
    h_over_dx: float

    @property
    def n_particles(self):
        return int(np.prod(self.shape))

    @property
    def smoothing_length(self):
        return self.h_over_dx * self.spacing

    @property
    def particle_measure(self):
        """dx^d: the lattice volume (length, area) of one particle in d dimensions."""
        return self.spacing**self.dimension

    @property
    def column_area(self):
        """dx^(d-1): the irradiated cross-section of one particle column."""
        return self.spacing ** (self.dimension - 1)

    @cached_property
    def indices(self):
        """(ix, iy, iz) integer arrays of every particle, flattened order."""
        return tuple(a.ravel() for a in np.indices(self.shape))

    @cached_property
    def positions(self):
        """Initial particle centres (x, y, z) [m], shape (N, 3); z < 0 below the surface."""
        nx, ny, _ = self.shape
        ix, iy, iz = self.indices
        dx = self.spacing
        x = (ix - 0.5 * (nx - 1)) * dx
        y = (iy - 0.5 * (ny - 1)) * dx
        z = -(iz + 0.5) * dx
        return np.stack([x, y, z], axis=1)

    def _lateral_boundary(self, i, n, axis_used):
        b = self.boundary_layers
        return axis_used & ((i < b) | (i >= n - b))

    @cached_property
    def initial_state(self):
        """ACTIVE or BOUNDARY per particle (int8)."""
        nx, ny, nz = self.shape
        ix, iy, iz = self.indices
        side = self._lateral_boundary(ix, nx, self.dimension >= 2) | self._lateral_boundary(iy, ny, self.dimension == 3)
        bottom = iz >= nz - self.boundary_layers
        return np.where(side | bottom, BOUNDARY, ACTIVE).astype(np.int8)

    @cached_property
    def irradiated_columns(self):
        """Column numbers (ix * ny + iy) of the interior columns, which the flat-top beam covers."""
        nx, ny, nz = self.shape
        top = self.initial_state.reshape(nx * ny, nz)[:, 0]
        return np.flatnonzero(top == ACTIVE).astype(np.int64)

    @cached_property
    def axis_columns(self):
        """The irradiated column(s) nearest the beam axis: 1, 2 or 4 by parity of the interior."""
        nx, ny, _ = self.shape
        centre = []
        for n, used in ((nx, self.dimension >= 2), (ny, self.dimension == 3)):
            centre.append([n // 2] if (n % 2 or not used) else [n // 2 - 1, n // 2])
        return np.array([ix * ny + iy for ix in centre[0] for iy in centre[1]], dtype=np.int64)

    @cached_property
    def stencil(self):
        """Neighbour offsets within the support and their conduction weights.

        Returns (offsets (M, 3) int64, G (M,) [1/m^(d+2)], r (M,) [m]) for every
        lattice offset with 0 < r < 2h in the used dimensions.
        """
        reach = int(np.ceil(kernel.SUPPORT * self.h_over_dx))
        span = np.arange(-reach, reach + 1)
        axes = [span if used else np.array([0]) for used in (self.dimension >= 2, self.dimension == 3, True)]
        off = np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=1)
        r = np.linalg.norm(off, axis=1) * self.spacing
        keep = (r > 0) & (r < kernel.SUPPORT * self.smoothing_length * (1 - 1e-12))
        off, r = off[keep], r[keep]
        G = kernel.conduction_weight(r, self.smoothing_length, self.dimension)
        return off.astype(np.int64), G, r

    @property
    def laplacian_moment(self):
        """M2 = sum_j dx^d x_j^2 G_j, the lattice second moment (1 for an exact Laplacian).

        The SPH Laplacian of a quadratic field on a full lattice equals M2 times the
        exact one; M2 depends on h/dx only (e.g. 1.0101 in 3D at h/dx = 1.5).
        """
        off, G, _ = self.stencil
        return float(np.sum(self.particle_measure * (off[:, 2] * self.spacing) ** 2 * G))
