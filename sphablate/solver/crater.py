"""The crater of a round spot (``laser.spatial_profile`` gaussian or top_hat): depth profile on a radius
coordinate, mechanism split, peak surface temperature, crater volume and diameter.

Two models, chosen as a reduction (:func:`.reduction.crater_columns`, recorded in the output):

- **independent 1D columns**: where lateral heat flow cannot matter, the crater at radius r is a 1D
  column at the local fluence F(r) (:func:`sphablate.physics.beam.relative_fluence`), one column per
  radius: ``numerics.crater_columns`` radii from the axis to 1.5 w (gaussian, F = 1.1 % of F0 there) or
  the rim and one radius beyond it (top_hat). Volume V = int_0 d(r) 2 pi r dr (trapezoid rule);
- **3D**: the beam's F(r)/F0 on each column of the box; the profile is the mean depth of the columns in
  rings one spacing wide, the volume the sum of column depth x column area over the whole box (each
  simulated column counted as often as the mirror planes repeat it).

The diameter is 2 r* with r* the first radius where the depth falls below
``output.crater_depth_threshold_um`` (linear between the two radii around it); NaN when the crater
reaches the last radius.
"""

import math
import warnings

import numpy as np

from ..errors import SphablateWarning
from ..physics.beam import relative_fluence
from .output import _var, balance_sides

#: radii of a gaussian's columns span 0 ... COLUMN_SPAN w (F / F0 = exp(-2 x 1.5^2) = 1.1 % at the end)
COLUMN_SPAN = 1.5


def column_radii(scene):
    """Radii [m] of the independent columns of a round spot."""
    laser = scene.laser
    radius = laser.spot_radius_um * 1e-6
    if laser.spatial_profile == "top_hat":
        return np.array([0.0, radius, radius * (1.0 + 1e-9)])
    return np.linspace(0.0, COLUMN_SPAN * radius, scene.numerics.crater_columns)


def column_scene(scene, fluence_J_m2):
    """The 1D column of ``scene`` at a local fluence [J/m2] (flat, one column as deep as the box)."""
    return scene.with_updates({
        "laser": {"spatial_profile": "flat", "spot_radius_um": None, "pulse_energy_uJ": None,
                  "fluence_convention": "peak", "fluence_J_cm2": fluence_J_m2 * 1e-4},
        "domain": {"dimension": 1, "size_um": [scene.domain.size_um[-1]]},
    })


def simulate_columns(scene, reason, simulate, progress=None, check_memory=True):
    """The crater of ``scene`` as independent 1D columns, each run by ``simulate`` (the dispatcher,
    :func:`sphablate.solver.simulate`): the axis column's Dataset with the crater variables."""
    laser = scene.laser
    radius = laser.spot_radius_um * 1e-6
    r = column_radii(scene)
    local = scene.peak_fluence_J_m2 * relative_fluence(r, laser.spatial_profile, radius)
    runs = {}
    for k, fluence in enumerate(local):
        if fluence in runs:  # a top_hat's columns inside the rim are one run
            continue
        if k == 0:  # the axis column warns as the scene would (scope, a depth capped by the box)
            runs[fluence] = simulate(column_scene(scene, fluence), progress, check_memory)
            continue
        with warnings.catch_warnings():  # off the axis: lower fluences, shallower (no scope or box warnings)
            warnings.simplefilter("ignore", SphablateWarning)
            runs[fluence] = simulate(column_scene(scene, fluence), None, check_memory)
    columns = [runs[f] for f in local]
    axis = columns[0]
    weights = _ring_weights(r)
    audit = {name: float(np.sum(weights * [float(c[name]) for c in columns]))
             for name in ("incident_energy", "absorbed_energy")}
    left, right = np.array([[float(side) for side in balance_sides(c)] for c in columns]).T
    L, R = float(np.sum(weights * left)), float(np.sum(weights * right))
    profile = {name: np.array([float(c[source]) for c in columns]) for name, source in (
        ("depth", "ablation_depth"), ("pe", "depth_phase_explosion"), ("evaporation", "depth_evaporation"),
        ("peak", "peak_surface_temperature"))}
    variables = crater_variables(scene, r, local, profile, volume=float(np.sum(weights * profile["depth"])))
    variables["crater_incident_energy"] = _var((), audit["incident_energy"], "J", "laser energy on the target")
    variables["crater_absorbed_energy"] = _var((), audit["absorbed_energy"], "J", "laser energy absorbed")
    variables["crater_energy_balance_error"] = _var((), (L - R) / max(abs(audit["absorbed_energy"]), 1e-300), "1",
                                                    "relative error of the crater's energy audit (integrated over r)")
    ds = axis.assign(variables)
    ds.attrs.update({
        "scene": scene.to_yaml(),
        "crater_model": "independent 1D columns",
        "reduction": f"{reason}; {len(runs)} column runs at {len(r)} radii; axis column: {axis.attrs['reduction']}",
        "wall_time_s": sum(c.attrs["wall_time_s"] for c in runs.values()),
        "n_steps": sum(c.attrs["n_steps"] for c in runs.values()),
    })
    return ds


def _ring_weights(r):
    """Weights w_k [m2] with sum w_k f(r_k) the trapezoid rule of int f(r) 2 pi r dr over [r_0, r_end]."""
    g = 2.0 * math.pi * r
    w = np.zeros_like(r)
    dr = np.diff(r)
    w[:-1] += 0.5 * dr * g[:-1]
    w[1:] += 0.5 * dr * g[1:]
    return w


def crater_variables(scene, radius, local_fluence, profile, volume):
    """The crater's Dataset variables from its depth profile [m] on ``radius`` [m]."""
    threshold = scene.output.crater_depth_threshold_um * 1e-6
    return {
        "radius": _var(("radius",), radius, "m", "distance from the beam axis"),
        "local_fluence": _var(("radius",), local_fluence * 1e-4, "J/cm2", "incident fluence at the radius"),
        "crater_depth": _var(("radius",), profile["depth"], "m", "ablation depth at the radius"),
        "crater_depth_phase_explosion": _var(("radius",), profile["pe"], "m",
                                             "part of the depth removed by phase explosion"),
        "crater_depth_evaporation": _var(("radius",), profile["evaporation"], "m",
                                         "part of the depth removed by evaporation"),
        "crater_peak_surface_temperature": _var(("radius",), profile["peak"], "K",
                                                "highest surface temperature at the radius"),
        "crater_volume": _var((), volume, "m3", "ablated volume of the crater"),
        "crater_diameter": _var((), crater_diameter(radius, profile["depth"], threshold), "m",
                                f"crater diameter at the depth {threshold * 1e6:g} um "
                                "(output.crater_depth_threshold_um)"),
    }


def crater_diameter(radius, depth, threshold):
    """2 r* with r* the first radius where depth < threshold (linear between neighbours); NaN if never.

    >>> crater_diameter(np.array([0.0, 1.0, 2.0]), np.array([3.0, 1.0, 0.0]), 0.5)
    3.0
    """
    below = np.flatnonzero(depth < threshold)
    if below.size == 0:
        return math.nan
    k = below[0]
    if k == 0:
        return 0.0
    r0, r1, d0, d1 = radius[k - 1], radius[k], depth[k - 1], depth[k]
    return float(2.0 * (r0 + (d0 - threshold) / (d0 - d1) * (r1 - r0)))


def column_multiplicity(lattice):
    """How many columns of the whole box each irradiated simulated column stands for (mirror planes)."""
    nz = lattice.shape[2]
    mult = np.ones(lattice.irradiated_columns.size)
    for axis in (0, 1):
        if lattice.mirror[axis]:
            index = lattice.indices[axis][lattice.irradiated_columns * nz]
            n = lattice.full_shape[axis]
            mult *= np.where((n % 2 == 1) & (index == n // 2), 1.0, 2.0)
    return mult


def box_crater_variables(run):
    """The crater variables of a 3D run of a round spot: ring means of the column depths, volume over the box."""
    lat = run.lattice
    cols = lat.irradiated_columns
    total, pe, evap, _ = run.column_depths(cols)
    mult = column_multiplicity(lat)
    ring = np.floor(run.column_radius / lat.spacing + 1e-9).astype(np.int64)
    used = np.unique(ring)
    weight = np.bincount(ring, mult)[used]

    def ring_mean(values):
        return np.bincount(ring, mult * values)[used] / weight

    peak = np.full(ring.max() + 1, -np.inf)
    np.maximum.at(peak, ring, run.columns.peak)  # columns.number is the irradiated columns, in order
    profile = {"depth": ring_mean(total), "pe": ring_mean(pe), "evaporation": ring_mean(evap), "peak": peak[used]}
    radius = ring_mean(run.column_radius)
    laser = run.scene.laser
    local = run.cfg.fluence * relative_fluence(radius, laser.spatial_profile, laser.spot_radius_um * 1e-6)
    area = lat.column_area
    variables = crater_variables(run.scene, radius, local, profile, volume=float(np.sum(total * mult) * area))
    incident = float(np.sum(run.cfg.fluence * run.columns.beam * mult) * area)
    variables["crater_incident_energy"] = _var((), incident, "J", "laser energy on the simulated box")
    return variables


def in_box_note(scene):
    """A warning text when more than 1 % of a round spot's energy falls outside the 3D box, else ''."""
    from ..physics.beam import fraction_inside_square

    laser, domain = scene.laser, scene.domain
    layers, dx = domain.boundary_layers, domain.spacing_um
    half = [(side / 2 - layers * dx) * 1e-6 for side in domain.size_um[:2]]
    inside = fraction_inside_square(laser.spatial_profile, laser.spot_radius_um * 1e-6, *half)
    if inside >= 0.99:
        return ""
    return (f"{(1 - inside) * 100:.1f} % of the {laser.spatial_profile} spot's energy falls on the box's cold "
            "walls or outside it: make domain.size_um wider (about 4 spot radii)")

