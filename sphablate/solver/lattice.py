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
    """Geometry of a particle lattice, whole or cut to a half/quarter by mirror planes.

    Parameters
    ----------
    full_shape : (nx, ny, nz) particle counts of the whole box (1 on unused axes:
        1D (1, 1, nz), 2D (nx, 1, nz)).
    spacing : dx [m].
    dimension : 1, 2 or 3.
    boundary_layers : thermal sink layers on the sides and the bottom.
    h_over_dx : smoothing length ratio h / dx.
    mirror : (x, y) flags: simulate only x >= 0 (y >= 0), a neighbour across the plane
        being the mirror image of a simulated particle (exact for a scene symmetric in x, y).
    """

    full_shape: tuple
    spacing: float
    dimension: int
    boundary_layers: int
    h_over_dx: float
    mirror: tuple = (False, False)

    @property
    def origin(self):
        """Full-box index of the first simulated particle on each axis."""
        return tuple(n // 2 if m else 0 for n, m in zip(self.full_shape[:2], self.mirror)) + (0,)

    @property
    def shape(self):
        """(nx, ny, nz) of the simulated particles."""
        return tuple(n - o for n, o in zip(self.full_shape, self.origin))

    @cached_property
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
        """(ix, iy, iz) full-box integer indices of every simulated particle, flattened order."""
        return tuple((a + o).ravel() for a, o in zip(np.indices(self.shape), self.origin))

    @cached_property
    def positions(self):
        """Initial particle centres (x, y, z) [m], shape (N, 3); z < 0 below the surface."""
        nx, ny, _ = self.full_shape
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
        nx, ny, nz = self.full_shape
        ix, iy, iz = self.indices
        side = self._lateral_boundary(ix, nx, self.dimension >= 2) | self._lateral_boundary(iy, ny, self.dimension == 3)
        bottom = iz >= nz - self.boundary_layers
        return np.where(side | bottom, BOUNDARY, ACTIVE).astype(np.int8)

    @cached_property
    def irradiated_columns(self):
        """Column numbers (ix * ny + iy, simulated indexing) of the interior columns the beam covers."""
        top = self.initial_state.reshape(-1, self.shape[2])[:, 0]
        return np.flatnonzero(top == ACTIVE).astype(np.int64)

    @cached_property
    def axis_columns(self):
        """The simulated column(s) nearest the beam axis: 1, 2 or 4 by parity of the box."""
        centre = []
        for axis, used in ((0, self.dimension >= 2), (1, self.dimension == 3)):
            n, o = self.full_shape[axis], self.origin[axis]
            full = [n // 2] if (n % 2 or not used) else [n // 2 - 1, n // 2]
            centre.append(sorted({i - o for i in full if i - o >= 0}))
        ny = self.shape[1]
        return np.array([ix * ny + iy for ix in centre[0] for iy in centre[1]], dtype=np.int64)

    @property
    def reach(self):
        """Largest |offset| of the stencil, in lattice steps."""
        return int(np.abs(self.stencil[0]).max()) if self.stencil[0].size else 0

    def neighbour_map(self, axis):
        """Map from (local index + offset + reach) to the simulated index on a lateral axis, -1 outside.

        Across a mirror plane the neighbour is the image of a simulated particle:
        -(l + o) - 1 for an even full count (plane between two columns), -(l + o)
        for an odd one (plane through the centre column).
        """
        pad = self.reach
        n = self.shape[axis]
        raw = np.arange(-pad, n + pad)
        mapped = np.where((raw >= 0) & (raw < n), raw, -1)
        if self.mirror[axis]:
            image = -raw - (1 if self.full_shape[axis] % 2 == 0 else 0)
            mapped = np.where((raw < 0) & (image < n), image, mapped)
        return mapped.astype(np.int64)

    @property
    def padded_layout(self):
        """(low, high, py, layer, size) of the padded arrays of the sweep (:mod:`.sweep`): ghost cells
        before and after the box on x and y (mirror images before a mirror plane, empty cells after
        the box, which also pad the next row's start), the padded row length, positions per layer
        and the length of a padded array. No allocation: sizes a run before it is built."""
        nx, ny, nz = self.shape
        reach = self.reach
        used = (self.dimension >= 2, self.dimension == 3)
        low = [reach if (u and m) else 0 for u, m in zip(used, self.mirror)]
        high = [reach if u else 0 for u in used]
        py = low[1] + ny + high[1]
        layer = (low[0] + nx + high[0]) * py
        return low, high, py, layer, int((nz + max(reach, 1) + 1) * layer)

    @cached_property
    def n_neighbour_pairs(self):
        """Unique neighbour pairs of the simulated initial lattice within the kernel support."""
        off = self.stencil[0]
        pad = self.reach
        maps = [self.neighbour_map(0), self.neighbour_map(1)]
        n = 0
        for ox, oy, oz in off:
            cx = np.count_nonzero(maps[0][pad + ox: pad + ox + self.shape[0]] >= 0)
            cy = np.count_nonzero(maps[1][pad + oy: pad + oy + self.shape[1]] >= 0)
            n += cx * cy * max(self.shape[2] - abs(oz), 0)
        return int(n // 2)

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
