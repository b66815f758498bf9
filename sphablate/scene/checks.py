"""Checking a scene: its values one by one (the spec's types), then the checks across keys, and the spacing that
``domain.spacing_um: auto`` stands for."""

from __future__ import annotations

import math
from typing import Any

from sphablate.physics.pulse_duration import pulse_window_s
from sphablate.schema import InputError, check_fields, defaults, error, fmt, has, merge

from .spec import AUTO_ERROR_COEFFICIENT, AUTO_SPACINGS_UM, REFERENCE_SPACING_UM, SPEC

__all__ = ["SceneError", "auto_spacing", "end_time_ns", "spacings_per_side", "validate"]

#: relative tolerance of "each box side is an integer multiple of the spacing"
SPACING_RTOL = 1e-6


class SceneError(InputError):
    """An invalid scene; ``errors`` holds one message per problem."""


def auto_spacing(data: dict) -> tuple[float, int, str]:
    """(spacing [um], boundary layers, reason) for ``domain.spacing_um: auto``."""
    from sphablate import materials

    a = materials.diffusivity_300(data["material"], data["material_parameters"])
    tau = pulse_window_ns(data["laser"]) * 1e-9
    length_um = math.sqrt(a * tau) * 1e6
    tol = data["numerics"]["depth_tolerance"]
    sink_um = data["domain"]["boundary_layers"] * REFERENCE_SPACING_UM
    limit = tol * length_um / AUTO_ERROR_COEFFICIENT
    fits = [dx for dx in AUTO_SPACINGS_UM
            if all(abs(x / dx - round(x / dx)) < SPACING_RTOL * x / dx for x in [*data["domain"]["size_um"], sink_um])]
    good = [dx for dx in fits if dx <= limit * (1 + 1e-9)]
    dx = good[0] if good else (fits[-1] if fits else AUTO_SPACINGS_UM[-1])
    candidates = ", ".join(f"{x:g}" for x in AUTO_SPACINGS_UM)
    reason = (f"spacing auto: {dx:g} um, the coarsest of {candidates} um that divides "
              f"the box with error {AUTO_ERROR_COEFFICIENT:g} dx / L <= {tol:g} (L = sqrt(a tau) = {length_um:.3g} um, "
              f"a = {a:.3g} m2/s at 300 K)")
    if not good:
        reason += f"; none reaches it: the finest that divides the box ({dx:g} um) is used"
    return dx, int(round(sink_um / dx)), reason



def spacings_per_side(domain: dict) -> list[float]:
    """Each box side divided by the particle spacing (an integer when valid)."""
    return [side / domain["spacing_um"] for side in domain["size_um"]]


def _check_domain(data: dict) -> list[str]:
    domain = data["domain"]
    if domain["spacing_um"] == "auto":
        dx, layers, _ = auto_spacing(data)
        domain = {**domain, "spacing_um": dx, "boundary_layers": layers}
    size, spacing, layers = domain["size_um"], domain["spacing_um"], domain["boundary_layers"]
    dimension = 3 if domain["dimension"] == "auto" else domain["dimension"]
    axes = {1: "[depth]", 2: "[x, depth]", 3: "[x, y, depth]"}[dimension]
    if len(size) != dimension:
        return [error("domain.size_um", size,
                       f"a {domain['dimension']}{'' if domain['dimension'] == 'auto' else 'D'} scene "
                       f"takes size_um: {axes}")]
    if spacing > min(size):
        return [error("domain.spacing_um", spacing,
                       f"must not exceed the smallest box side ({min(size):g} um)")]
    ratios = spacings_per_side(domain)
    off = [side for side, n in zip(size, ratios) if abs(n - round(n)) > SPACING_RTOL * n]
    if off:
        return [error("domain.size_um", size,
                       f"each size must be an integer multiple of domain.spacing_um = "
                       f"{spacing:g} (not: {', '.join(f'{s:g}' for s in off)})")]
    *lateral, depth = counts = [round(n) for n in ratios]
    if any(n - 2 * layers < 1 for n in lateral) or depth - layers < 1:
        return [error("domain.boundary_layers", layers,
                       f"leaves no interior particle in a box of "
                       f"{' x '.join(map(str, counts))} particles {axes} (needs "
                       "n - 2*layers >= 1 on lateral axes and n - layers >= 1 in depth)")]
    return []


def _check_probes(data: dict) -> list[str]:
    depth, probes = data["domain"]["size_um"][-1], data["output"]["probe_depths_um"]
    deep = [d for d in probes if d >= depth]
    if not deep:
        return []
    return [error("output.probe_depths_um", probes,
                   f"every depth must be < the box depth {depth:g} um "
                   f"(not: {', '.join(f'{d:g}' for d in deep)})")]


def _check_snapshots(data: dict) -> list[str]:
    end_ns, times = end_time_ns(data), data["output"]["snapshot_times_ns"]
    late = [t for t in times if t > end_ns]
    if not late:
        return []
    return [error("output.snapshot_times_ns", times,
                   f"every time must be <= the end time {end_ns:g} ns "
                   f"(not: {', '.join(f'{t:g}' for t in late)})")]


def _check_material(data: dict) -> list[str]:
    """Load the material, then with its overrides, to check both."""
    from sphablate import materials

    checks = [("material", {})]
    if data["material_parameters"]:
        checks.append(("material_parameters", {"overrides": data["material_parameters"]}))
    for key, kwargs in checks:
        try:
            materials.validate(data["material"], **kwargs)
        except materials.MaterialError as exc:
            message = str(exc)
            return [message if message.startswith(key) else error(key, data[key], message)]
    return []


def pulse_window_ns(laser: dict) -> float:
    """The Eq. 12 window tau [ns] of a scene's ``laser`` section (:func:`sphablate.physics.pulse_duration.
    pulse_window_s`: the stated duration, or the stated FWHM / 0.44747)."""
    definition = laser.get("pulse_duration_definition", SPEC["laser"]["pulse_duration_definition"].default)
    return pulse_window_s(laser["pulse_duration_ns"], definition) * 1e9


def end_time_ns(data: dict) -> float:
    """``numerics.end_time_ns``, else the end of the last pulse's window, (N - 1) / f + tau."""
    end, laser = data["numerics"]["end_time_ns"], data["laser"]
    if end is not None:
        return end
    if laser.get("pulses", 1) > 1 and laser.get("repetition_rate_kHz"):
        return (laser["pulses"] - 1) * 1e6 / laser["repetition_rate_kHz"] + pulse_window_ns(laser)
    return pulse_window_ns(laser)


def _check_beam(data: dict) -> list[str]:
    laser, dimension = data["laser"], data["domain"]["dimension"]
    profile, radius = laser["spatial_profile"], laser["spot_radius_um"]
    if profile == "flat":
        for key in ("spot_radius_um", "pulse_energy_uJ"):
            if laser[key] is not None:
                return [error(f"laser.{key}", laser[key], "needs laser.spatial_profile gaussian or top_hat "
                               "(flat covers the whole irradiated area); or null")]
    elif radius is None:
        return [error("laser.spot_radius_um", radius, f"laser.spatial_profile {profile} needs a radius > 0 (um)")]
    elif dimension == 2:
        return [error("laser.spatial_profile", profile, "a 2D slab has no round spot: use dimension 1 (the "
                       "axis column), 3 or auto, or the flat profile")]
    if laser["pulses"] > 1:
        rate = laser["repetition_rate_kHz"]
        if rate is None:
            return [error("laser.repetition_rate_kHz", rate, f"a train of {laser['pulses']} pulses needs a "
                           "repetition rate > 0 (kHz)")]
        if 1e6 / rate <= pulse_window_ns(laser):
            return [error("laser.repetition_rate_kHz", rate, f"the interval 1/f = {1e6 / rate:g} ns must be "
                           f"longer than the pulse's window ({pulse_window_ns(laser):g} ns)")]
    return []


def _check_plume(data: dict) -> list[str]:
    import importlib.util

    from sphablate import materials

    if not data["physics"]["plume_shielding"]:
        return []
    pulses = data["laser"]["pulses"]
    if pulses > 1:
        return [error("physics.plume_shielding", True, f"models the plume of one pulse; with laser.pulses = "
                       f"{pulses} every earlier pulse's plume would stay in the beam for ever (a planar plume does "
                       "not leave): use one pulse")]
    if importlib.util.find_spec("miepython") is not None:
        return []   # any radius can be computed: no need to read the material again
    try:
        radius = materials.parameter(data["material"], "droplet_radius_nm", data["material_parameters"])
    except materials.MaterialError:
        return []   # reported by _check_material
    if radius is not None:
        return [error("material_parameters.droplet_radius_nm", radius, "droplets of a radius take their "
                       "attenuation from Mie theory, which needs the package miepython (pip install "
                       "'sphablate[study]' or pip install miepython); null: the Rayleigh limit, no extra package")]
    return []


def _check_roughness(data: dict) -> list[str]:
    from sphablate.physics.roughness import MAX_FACET_SLOPE_DEG, facet_slope_deg

    ra, rsm = data["physics"]["surface_roughness_um"], data["physics"]["roughness_spacing_um"]
    slope = facet_slope_deg(ra, rsm) if ra > 0 and rsm is not None else 0.0
    if slope > MAX_FACET_SLOPE_DEG + 1e-9:
        return [error("physics.roughness_spacing_um", rsm, f"must be >= 8 x physics.surface_roughness_um = "
                       f"{8 * ra:g} um: the facets would be steeper ({slope:.1f} degrees) than "
                       "the 45 degrees the V-groove model holds for")]
    return []


# Checks across keys, each run only when the keys it reads are individually valid.
_CROSS_CHECKS = (
    (("domain.dimension", "domain.size_um", "domain.spacing_um", "domain.boundary_layers", "material",
      "material_parameters", "laser.pulse_duration_ns", "numerics.depth_tolerance"),
     _check_domain),
    (("domain.size_um", "output.probe_depths_um"), _check_probes),
    (("laser.pulse_duration_ns", "laser.pulses", "laser.repetition_rate_kHz", "numerics.end_time_ns",
      "output.snapshot_times_ns"), _check_snapshots),
    (("material", "material_parameters"), _check_material),
    (("laser.spatial_profile", "laser.spot_radius_um", "laser.pulse_energy_uJ", "laser.pulses",
      "laser.repetition_rate_kHz", "laser.pulse_duration_ns", "domain.dimension"), _check_beam),
    (("physics.surface_roughness_um", "physics.roughness_spacing_um"), _check_roughness),
    (("physics.plume_shielding", "laser.pulses", "material", "material_parameters"), _check_plume),
)


def validate(raw: Any) -> dict:
    """Merge ``raw`` over the defaults and check it all; raise one SceneError listing every problem."""
    if not isinstance(raw, dict):
        raise SceneError(f"a scene must be a mapping of keys to values, not {fmt(raw)}")
    data, errors = check_fields(SPEC, merge(defaults(SPEC), raw))
    for keys, check in _CROSS_CHECKS:
        if all(has(data, key) for key in keys):
            errors += check(data)
    if errors:
        raise SceneError(errors)
    return data
