"""Model reduction: simulate only what a scene requires (``numerics.reduce``, ``domain.dimension: auto``).

Four reductions, each recorded with its reason in the output attributes:

- **symmetry** (exact): the beam (flat, or round and centred) on a box centred on the axis is symmetric
  in x and y, so only x >= 0 (and y >= 0) is simulated, neighbours across a plane
  being mirror images (:meth:`Lattice.neighbour_map`);
- **depth**: layers deeper than the surface can recede plus DEPTH_REACH thermal
  diffusion lengths L = sqrt(a_max t_end) are replaced by the same 300 K sink. The
  recession is bounded by energy: at most (1 - R_min) N F0 / (rho_0 e_min) (N pulses of peak fluence F0), with e_min
  the least specific energy that removes material (h(0.91 T_c) by phase explosion,
  h(T_m) + L_v by evaporation);
- **dimension** (``dimension: auto`` only, flat beam): when LATERAL_REACH diffusion lengths are
  shorter than the distance from the axis to the cold side layers, the sides cannot
  influence the axis and a 1D column gives the axis depth; otherwise 3D is kept, and the run
  says by how much the sides moved the axis depth (:func:`auto_dimension`: the 1D column is run
  first; where its surface reaches 0.8 T_c the diffusion length is the near-critical layer's);
- **crater columns** (a gaussian or top_hat spot, dimension 3 or auto): when the lateral diffusion
  length is short against the length over which the fluence changes (:func:`crater_columns`),
  each radius is an independent 1D column at its local fluence F(r) (:mod:`.crater`).

a_max is the largest k / (rho c_p) of the material between 300 K and 0.8 T_c (the
paper's 2000 W/(m K) above 0.8 T_c acts only in the thin layer about to be ejected).
"""

import math
from dataclasses import dataclass

import numpy as np

from ..physics.optics import lowest_reflectivity
from ..physics.roughness import rough_reflectivity

DEPTH_REACH = 6.0  # erfc(3) = 2e-5: the sink's influence on the surface is far below that
LATERAL_REACH = 3.0  # the axis sees the sides' cooling at the erfc(1.5) = 3 % level at most


@dataclass(frozen=True)
class Reduction:
    """What is simulated: the (possibly reduced) domain, the mirror planes and the reasons."""

    dimension: int
    size_um: tuple
    mirror: tuple
    reasons: tuple

    @property
    def summary(self):
        return "; ".join(self.reasons)


def max_diffusivity(material):
    """Largest thermal diffusivity k / (rho c_p) [m2/s] between 300 K and the dielectric onset."""
    T = np.linspace(300.0, material.dielectric_onset_temperature * (1 - 1e-9), 4000)
    plain = material.with_options(dielectric_transition=False)
    return float(np.max(plain.conductivity(T) / (plain.density(T) * plain.effective_heat_capacity(T))))


def max_recession(scene):
    """Upper bound [m] of the surface recession: all absorbed energy (peak fluence, every pulse, the lowest
    reflectivity of the surface, roughness included) spent removing material."""
    material, solid_reflectivity = scene.material(), scene.solid_reflectivity()
    wavelength = scene.laser.wavelength_nm * 1e-9
    T = np.linspace(300.0, material.critical_temperature, 2000)
    fresnel = scene.physics.fresnel_reflectivity
    # the roughness's effective R is increasing in R: the lowest R gives the lowest effective R
    R_min = rough_reflectivity(lowest_reflectivity(T, wavelength, solid_reflectivity, fresnel, material.params),
                               scene.double_reflection_fraction)
    absorbed = (1.0 - R_min) * scene.peak_fluence_J_m2 * scene.laser.pulses
    costs = []
    if scene.physics.phase_explosion:
        costs.append(float(material.enthalpy(material.phase_explosion_temperature)))
    if scene.physics.evaporation:
        costs.append(float(material.enthalpy(material.melting_point)) + material.latent_heat_vaporisation)
    if not costs:
        return 0.0
    return absorbed / (float(material.density(300.0)) * min(costs))


def near_critical_diffusivity(material, lattice_density=False):
    """Largest thermal diffusivity [m2/s] of the near-critical layer, between the dielectric onset (0.8 T_c) and
    0.91 T_c, as the conduction sums see it: k (rho0 / rho)^2 / (rho0 c_p) with the temperature density
    (``physics.density_in_conduction``, Eq. 8; k / (rho0 c_p) with the lattice density). With the paper's
    k = 2000 W/(m K) this is 10-100 times the metal's (:func:`max_diffusivity`); 0 without the dielectric
    transition."""
    onset, top = material.dielectric_onset_temperature, material.phase_explosion_temperature
    if not material.params.dielectric_switch:
        return 0.0
    T = np.linspace(onset, top, 400)
    rho0 = float(material.density(300.0))
    ratio = 1.0 if lattice_density else rho0 / material.density(T)
    return float(np.max(material.conductivity(T) * ratio**2 / (rho0 * material.effective_heat_capacity(T))))


def axis_to_sides_um(scene):
    """Distance [um] from the beam axis to the cold side layers of a 3D box."""
    dom = scene.domain
    dx = dom.spacing_um
    return (round(dom.size_um[0] / dx) - 2 * dom.boundary_layers) / 2 * dx


def auto_dimension(scene, peak_surface_temperature):
    """(dimension, reason) of a flat-beam ``dimension: auto`` box: 1 when its cold sides cannot reach the axis,
    else 3.

    The sides cannot reach the axis when LATERAL_REACH diffusion lengths L = sqrt(a t_end) stay short of them,
    with a the metal's diffusivity (:func:`max_diffusivity`) or, where the surface reached the dielectric onset
    (``peak_surface_temperature`` [K] of the 1D column), the near-critical layer's
    (:func:`near_critical_diffusivity`): above 0.8 T_c that layer conducts with k = 2000 W/(m K), ten to a
    hundred times the metal, and carries the absorbed energy sideways.
    """
    lattice = scene.physics.density_in_conduction == "lattice"
    material = scene.material()
    a, what = max_diffusivity(material), "the metal's"
    if peak_surface_temperature >= material.dielectric_onset_temperature:
        a_nc = near_critical_diffusivity(material, lattice)
        if a_nc > a:
            a, what = a_nc, (f"the near-critical layer's (the surface reached {peak_surface_temperature:.0f} K "
                             f">= 0.8 T_c, where k = {material.params.dielectric_conductivity:g} W/(m K))")
    reach = LATERAL_REACH * math.sqrt(a * scene.end_time_s) * 1e6
    to_sides = axis_to_sides_um(scene)
    lengths = f"{LATERAL_REACH:g} diffusion lengths with {what} diffusivity {a:.3g} m2/s ({reach:.2f} um)"
    if reach < to_sides:
        return 1, f"1D column: {lengths} < {to_sides:.2f} um from the axis to the cold sides"
    return 3, f"3D kept: {lengths} >= {to_sides:.2f} um from the axis to the cold sides"


def plan(scene, auto=None):
    """The reduction of a scene (with ``numerics.reduce: false``: the box as given, 3D for auto).

    ``auto`` is the (dimension, reason) that ``dimension: auto`` stands for (:func:`auto_dimension`; default 3D,
    and always 3D for a round spot, which varies across the box)."""
    dom = scene.domain
    size = list(dom.size_um)
    dimension = 3 if dom.dimension == "auto" else dom.dimension
    if not scene.numerics.reduce:
        return Reduction(dimension, tuple(size), (False, False), ("no reduction (numerics.reduce: false)",))
    dx, layers = dom.spacing_um, dom.boundary_layers
    reasons = []
    L = math.sqrt(max_diffusivity(scene.material()) * scene.end_time_s) * 1e6  # um
    if dom.dimension == "auto" and scene.laser.spatial_profile != "flat":
        reasons.append(f"3D kept: a {scene.laser.spatial_profile} spot varies across the box")
    elif dom.dimension == "auto":
        dimension, reason = auto or (3, "3D kept (dimension auto)")
        reasons.append(reason)
        if dimension == 1:
            size = [size[-1]]
    recession = max_recession(scene) * 1e6
    probe = max(scene.output.probe_depths_um, default=0.0)
    reach_layers = math.ceil(2.0 * dom.smoothing_length_ratio)
    keep = max(recession + DEPTH_REACH * L, probe + dx)
    layers_kept = math.ceil(keep / dx - 1e-9) + reach_layers + layers
    if layers_kept < round(size[-1] / dx):
        reasons.append(f"depth {layers_kept * dx:.1f} of {size[-1]:g} um: recession <= {recession:.2f} um plus "
                       f"{DEPTH_REACH:g} diffusion lengths ({DEPTH_REACH * L:.2f} um), then the 300 K sink")
        size[-1] = round(layers_kept * dx, 9)
    else:
        reasons.append(f"full depth: recession bound {recession:.2f} um plus {DEPTH_REACH:g} diffusion lengths "
                       f"({DEPTH_REACH * L:.2f} um) reach the bottom")
    mirror = (dimension >= 2, dimension == 3)
    if any(mirror):
        reasons.append({2: "half box, mirror plane x = 0", 3: "quarter box, mirror planes x = 0 and y = 0"}[dimension]
                       + f" ({scene.laser.spatial_profile} beam on a centred box: exact)")
    return Reduction(dimension, tuple(size), mirror, tuple(reasons))


#: largest L / l_F (diffusion length over the fluence's gradient length) for which a round spot's crater is
#: simulated as independent 1D columns; a choice, its error against 3D measured in docs/solver.md
CRATER_COLUMN_RATIO = 0.25


def crater_columns(scene):
    """(True, reason) when a gaussian or top_hat crater may be simulated as independent 1D columns, else
    (False, reason).

    The columns model neglects lateral heat flow, which over the run carries heat L = sqrt(a_max t_end)
    sideways. It holds when L is short against the length over which the fluence changes:
    l_F = F / |dF/dr| = w^2 / (4 r), taken at r = w (w / 4, the crater's flank) for a gaussian; the
    radius R for a top_hat (the ring within L of the rim is the part in error). Columns when
    L <= CRATER_COLUMN_RATIO l_F.
    """
    laser = scene.laser
    radius = laser.spot_radius_um
    L = math.sqrt(max_diffusivity(scene.material()) * scene.end_time_s) * 1e6
    length = radius / 4 if laser.spatial_profile == "gaussian" else radius
    what = "w / 4, the gaussian's flank" if laser.spatial_profile == "gaussian" else "the top_hat radius"
    ok = L <= CRATER_COLUMN_RATIO * length
    verdict = "independent 1D columns" if ok else "3D kept"
    relation = "at most" if ok else "more than"
    return ok, (f"crater: {verdict}, as the lateral diffusion length {L:.2f} um is {L / length:.2f} of {what} "
                f"({length:.2f} um): {relation} the {CRATER_COLUMN_RATIO:g} up to which columns hold")
