"""Scene files: the complete description of one ablation simulation.

A scene is a nested YAML mapping. Every key, its default and a one-line doc
live in :data:`SPEC`; validation, defaults and the commented YAML printed by
``sphablate scene --defaults`` are all generated from it.

Examples
--------
>>> scene = Scene.from_dict({"laser": {"fluence_J_cm2": 12.9}})
>>> scene.get("laser.fluence_J_cm2")
12.9
>>> scene.with_updates({"domain.dimension": 1, "domain.size_um": [10.4]}).lattice_shape
(1, 1, 52)
"""

from __future__ import annotations

import copy
import difflib
import json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

__all__ = ["SPEC", "Param", "Scene", "SceneError", "load_yaml"]

_SPACING_RTOL = 1e-6


class SceneError(ValueError):
    """An invalid scene; ``errors`` holds one message per problem."""

    def __init__(self, errors: list[str] | str):
        self.errors = [errors] if isinstance(errors, str) else list(errors)
        super().__init__("\n".join(self.errors))


class _Invalid(Exception):
    """Raised by a value check; the message says what is allowed."""


class _Loader(yaml.SafeLoader):
    """SafeLoader that also reads ``1e-12`` and ``2E5`` as floats (as YAML 1.2 does) and refuses a key given
    twice in one mapping (plain YAML keeps the last silently)."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"the key {key!r} appears twice in one mapping (keep one)", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def load_yaml(text: str) -> Any:
    """Parse YAML like ``yaml.safe_load``, but with exponent-only floats such as ``1e-12``.

    Raises
    ------
    yaml.YAMLError
        If ``text`` is not valid YAML.
    """
    return yaml.load(text, Loader=_Loader)


# --------------------------------------------------------------------------
# Value checks: each has ``allowed`` (text for docs and errors) and
# ``parse(value)`` returning the normalised value or raising _Invalid.
# --------------------------------------------------------------------------


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _fmt(value: Any) -> str:
    """Format a value for an error message, YAML/JSON style."""
    return json.dumps(value, default=str)


class _Number:
    """A real (or integer) number within optional bounds.

    Parameters
    ----------
    low, high : float, optional
        Bounds; open when ``low_open`` / ``high_open``.
    unit : str
        Unit shown in messages, e.g. ``"J/cm2"``.
    integer : bool
        Require an ``int`` (floats are refused).
    nullable : bool
        Accept ``null``.
    """

    def __init__(self, low=None, high=None, *, low_open=False, high_open=False,
                 unit="", integer=False, nullable=False):
        self.low, self.high = low, high
        self.low_open, self.high_open = low_open, high_open
        self.unit, self.integer, self.nullable = unit, integer, nullable

    @property
    def range_text(self) -> str:
        lo = f"{'>' if self.low_open else '>='} {self.low:g}" if self.low is not None else ""
        hi = f"{'<' if self.high_open else '<='} {self.high:g}" if self.high is not None else ""
        text = " and ".join(part for part in (lo, hi) if part)
        unit = f" ({self.unit})" if self.unit else ""
        return (text + unit).strip()

    @property
    def allowed(self) -> str:
        kind = "an integer" if self.integer else "a number"
        text = f"{kind} {self.range_text}".strip()
        return f"null or {text}" if self.nullable else text

    def in_range(self, value: float) -> bool:
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return self.high is None or (value < self.high if self.high_open else value <= self.high)

    def parse(self, value):
        if value is None and self.nullable:
            return None
        right_kind = isinstance(value, int) if self.integer else _is_number(value)
        if isinstance(value, bool) or not right_kind or not math.isfinite(value):
            raise _Invalid(f"must be {self.allowed}")
        if not self.in_range(value):
            raise _Invalid(f"must be {self.range_text}")
        return int(value) if self.integer else float(value)


class _NumberOrAuto(_Number):
    """A number within bounds, or the word ``auto``."""

    @property
    def allowed(self) -> str:
        return f'"auto" or {super().allowed}'

    def parse(self, value):
        if value == "auto":
            return value
        return super().parse(value)


class _NumberList:
    """A list of numbers, each satisfying ``element``."""

    def __init__(self, element: _Number, *, min_length: int = 0):
        self.element, self.min_length = element, min_length

    @property
    def allowed(self) -> str:
        size = "a non-empty list" if self.min_length else "a list"
        return f"{size} of numbers {self.element.range_text}".strip()

    def parse(self, value):
        if not isinstance(value, list) or len(value) < self.min_length \
                or not all(_is_number(v) and math.isfinite(v) for v in value):
            raise _Invalid(f"must be {self.allowed}")
        if not all(self.element.in_range(v) for v in value):
            raise _Invalid(f"every entry must be {self.element.range_text}")
        return [float(v) for v in value]


class _Choice:
    """One of a fixed set of values (bools never match ints)."""

    def __init__(self, *choices):
        self.choices = choices

    @property
    def allowed(self) -> str:
        return "one of " + ", ".join(_fmt(c) for c in self.choices)

    def parse(self, value):
        if isinstance(value, bool) or value not in self.choices:
            raise _Invalid(f"must be {self.allowed}")
        return value


class _Bool:
    """``true`` or ``false`` (0 and 1 are refused)."""

    allowed = "true or false"

    def parse(self, value):
        if not isinstance(value, bool):
            raise _Invalid(f"must be {self.allowed}")
        return value


class _Text:
    """A non-empty string."""

    allowed = "a non-empty string"

    def parse(self, value):
        if not isinstance(value, str) or not value.strip():
            raise _Invalid(f"must be {self.allowed}")
        return value


class _Mapping:
    """A mapping with string keys (its values are checked by whoever uses them)."""

    allowed = "a mapping of names to values"

    def parse(self, value):
        if not isinstance(value, dict) or not all(isinstance(k, str) for k in value):
            raise _Invalid(f"must be {self.allowed}")
        return copy.deepcopy(value)


@dataclass(frozen=True)
class Param:
    """One scene key: its default, a one-line doc and its value check."""

    default: Any
    doc: str
    check: Any


SPEC: dict[str, Any] = {
    "material": Param("aluminium", "built-in material name or path to a material file", _Text()),
    "material_parameters": Param(
        {}, "overrides of the material's named parameters, e.g. {critical_temperature_K: 7500}",
        _Mapping()),
    "laser": {
        "wavelength_nm": Param(515, "laser wavelength", _Number(200, 2000, unit="nm")),
        "pulse_duration_ns": Param(10, "pulse duration tau (at most 1 ms: beyond, nothing is nanosecond ablation)",
                                   _Number(0, 1e6, low_open=True, unit="ns")),
        "fluence_J_cm2": Param(7.5, "pulse fluence over the irradiated area (at most 10 kJ/cm2, 200x the paper's "
                               "largest: beyond, the depth bound overflows)", _Number(0, 1e4, unit="J/cm2")),
        "temporal_profile": Param(
            "zhong2024", "Eq. 12 of Zhong et al. 2024 on 0 <= t <= tau, peak at tau/2, "
            "normalised to the fluence", _Choice("zhong2024")),
        "spatial_profile": Param(
            "flat", "fluence over the surface: flat (the whole irradiated area: the paper), gaussian "
            "(F0 exp(-2 r^2 / w^2), w = spot_radius_um) or top_hat (F0 within r <= spot_radius_um), centred "
            "on the box", _Choice("flat", "gaussian", "top_hat")),
        "spot_radius_um": Param(None, "the 1/e^2 radius w (gaussian) or the radius (top_hat); null for flat",
                                _Number(0, low_open=True, unit="um", nullable=True)),
        "fluence_convention": Param(
            "peak", "what fluence_J_cm2 is: peak (F0 on the axis) or average (E / (pi w^2) = F0 / 2 for "
            "gaussian; the same as peak for flat and top_hat)", _Choice("peak", "average")),
        "pulse_energy_uJ": Param(
            None, "pulse energy E instead of fluence_J_cm2: F0 = 2 E / (pi w^2) (gaussian), E / (pi R^2) "
            "(top_hat); null: fluence_J_cm2 holds", _Number(0, low_open=True, unit="uJ", nullable=True)),
        "pulses": Param(1, "number of pulses N of a pulse train", _Number(1, integer=True)),
        "repetition_rate_kHz": Param(
            None, "pulse repetition rate f of a train (pulse k starts at k / f); null for one pulse",
            _Number(0, low_open=True, unit="kHz", nullable=True)),
        "solid_reflectivity": Param(
            None, "solid reflectivity R; null: the material's value for this wavelength",
            _Number(0, 1, high_open=True, nullable=True)),
    },
    "domain": {
        "dimension": Param(3, "1 (column), 2 (x-z slab), 3, or auto (3D box; the solver may use a 1D "
                                 "column where the sides cannot reach the axis)", _Choice(1, 2, 3, "auto")),
        "size_um": Param(
            [4.8, 4.8, 10.4], "whole box incl. boundary layers: 1D [depth], 2D [x, depth], "
            "3D [x, y, depth]", _NumberList(_Number(0, low_open=True, unit="um"), min_length=1)),
        "spacing_um": Param(0.2, "particle spacing dx; each size must be a multiple of it; auto: the coarsest "
                                 "of 0.4, 0.2, 0.1, 0.05, 0.025 um that numerics.depth_tolerance allows",
                            _NumberOrAuto(0, low_open=True, unit="um")),
        "boundary_layers": Param(2, "thermal sink particle layers at 300 K on the sides and bottom (with "
                                    "spacing auto: layers of 0.2 um, the sinks keep that thickness)",
                                 _Number(0, integer=True)),
        "smoothing_length_ratio": Param(1.5, "smoothing length h / dx",
                                        _Number(1.0, 2.5, low_open=True)),
    },
    "physics": {
        "evaporation": Param(True, "surface evaporation", _Bool()),
        "phase_explosion": Param(True, "phase explosion removal", _Bool()),
        "temperature_dependent_properties": Param(
            True, "temperature-dependent properties; false: the 300 K values throughout", _Bool()),
        "fresnel_reflectivity": Param(
            True, "Fresnel reflectivity of the heated surface; false: solid reflectivity throughout",
            _Bool()),
        "dielectric_transition": Param(True, "dielectric transition: k = 2000 W/(m K) above 0.8 Tc",
                                       _Bool()),
        "dielectric_transition_pairs": Param(
            "interval", "how k = 2000 W/(m K) above 0.8 Tc enters a pair: particle (each particle's k, the "
            "harmonic mean of Eq. 8: the paper) or interval (the part of the pair's temperature interval "
            "above 0.8 Tc takes 2000, the rest the metal's mean: the same continuum, converges with dx)",
            _Choice("particle", "interval")),
        "heat_loss": Param(True, "heat loss at the free surface", _Bool()),
        "density_in_conduction": Param("temperature", "density used in heat conduction",
                                       _Choice("temperature", "lattice")),
        "plume_shielding": Param(
            False, "shielding by the removed material above the surface: the evaporated vapour (inverse "
            "bremsstrahlung, Saha ionisation) and the phase-explosion droplets (Rayleigh absorption) attenuate "
            "the beam (Beer-Lambert); false: the paper's model, the light reaches the surface", _Bool()),
        "surface_roughness_um": Param(
            0.0, "arithmetic mean roughness Ra of the target; > 0 raises the absorption by reflections between "
                 "the asperities (V-groove model); 0: smooth, the paper's model", _Number(0, unit="um")),
        "roughness_spacing_um": Param(
            None, "mean spacing RSm of the roughness profile (facet slope tan = 8 Ra / RSm, at most 45 degrees); "
                  "null: 8 Ra, 45-degree facets, the model's upper bound on the absorption",
            _Number(0, low_open=True, unit="um", nullable=True)),
    },
    "numerics": {
        "max_time_step_s": Param(5.0e-12, "upper bound of the time step",
                                 _Number(0, low_open=True, unit="s")),
        "max_time_step_between_pulses_s": Param(
            None, "upper bound of the time step while no pulse is on (between the pulses of a train, after the "
            "last); null: max_time_step_s. The other step limits (temperature change, mass loss, diffusion) "
            "still hold", _Number(0, low_open=True, unit="s", nullable=True)),
        "max_temperature_change_K": Param(30, "largest temperature change per step",
                                          _Number(0, low_open=True, unit="K")),
        "max_mass_loss_fraction": Param(1.0e-3, "largest mass fraction a particle loses per step",
                                        _Number(0, 1, low_open=True)),
        "depth_tolerance": Param(0.02, "relative discretisation error of the depth that domain.spacing_um: auto "
                                       "aims at", _Number(0, 1, low_open=True)),
        "end_time_ns": Param(None, "simulated end time; null: the pulse duration",
                             _Number(0, low_open=True, unit="ns", nullable=True)),
        "surface_detection": Param("voxel", "free-surface particle detection",
                                   _Choice("voxel", "divergence")),
        "laser_absorption": Param(
            "one_spacing", "where the absorbed laser energy goes: one_spacing (all in one spacing of material, "
            "shared by surface_detection: the paper) or beer_lambert (Eq. 10 integrated over each particle's "
            "depth with its alpha(T), Eq. 20)", _Choice("one_spacing", "beer_lambert")),
        "surface_temperature": Param(
            "particle", "the temperature of the surface that sets R, evaporation and the heat loss: particle (the "
            "surface particle's, its mean over a spacing: the paper) or extrapolated (linearly from the centres "
            "of the surface particle and the one below to its top face, at most T_c)",
            _Choice("particle", "extrapolated")),
        "phase_explosion_front": Param(
            "held", "the surface temperature once phase explosion has begun in a column: held (0.91 T_c, the "
            "removal front's temperature, while the surface particle keeps gaining heat, then the particle's again: "
            "the continuum's front, converges at 0.5 ns at 20x coarser spacings; identical where nothing is "
            "ejected) or particle (the surface particle's, so each ejection exposes the mean of a colder particle "
            "that reflects like the solid: the paper's literal rule)",
            _Choice("particle", "held")),
        "free_surface": Param(
            "open", "the kernel support at the free surface: open (truncated: the paper) or mirror (each missing "
            "neighbour above the surface is the mirror image of a particle below, as an extra pair that "
            "conserves energy)", _Choice("open", "mirror")),
        "reduce": Param(True, "simulate the smallest equivalent model (mirror symmetry, untouched depth, "
                              "1D for dimension auto, a gaussian or top_hat crater as 1D columns where "
                              "lateral heat flow cannot matter); false: the box as given", _Bool()),
        "crater_model": Param(
            "auto", "how a gaussian or top_hat crater is simulated (dimension 3 or auto): auto (independent 1D "
            "columns where the lateral diffusion length is short against the beam's gradient length, else 3D; "
            "with reduce: true), columns, or 3d", _Choice("auto", "columns", "3d")),
        "crater_columns": Param(16, "1D columns (radii from the axis to 1.5 w) of a gaussian crater simulated as "
                                    "independent columns", _Number(2, integer=True)),
    },
    "output": {
        "probe_depths_um": Param([0.0, 0.2, 0.4, 0.6, 0.8],
                                 "depths below the initial surface with temperature histories; "
                                 "< box depth", _NumberList(_Number(0, unit="um"))),
        "snapshot_times_ns": Param([], "times of full particle snapshots; <= end time",
                                   _NumberList(_Number(0, unit="ns"))),
        "history_interval_ns": Param(None, "interval of recorded histories; null: end time / 500",
                                     _Number(0, low_open=True, unit="ns", nullable=True)),
        "crater_depth_threshold_um": Param(0.01, "depth that defines the crater diameter (gaussian, top_hat)",
                                           _Number(0, low_open=True, unit="um")),
    },
}


#: laser parameters over which Zhong et al. (2024) validated the model (their Sec. 4); a scene
#: outside them runs, with a warning (:meth:`Scene.scope_warnings`)
VALIDATED_RANGES = {
    "laser.wavelength_nm": (515.0, 1064.0, "nm"),
    "laser.pulse_duration_ns": (0.5, 35.0, "ns"),
    "laser.fluence_J_cm2": (0.5, 46.5, "J/cm2"),
}


#: spacings [um] that ``domain.spacing_um: auto`` chooses from, coarsest first (each halves the last)
AUTO_SPACINGS_UM = (0.4, 0.2, 0.1, 0.05, 0.025)
#: the spacing [um] whose layers ``domain.boundary_layers`` counts with ``spacing_um: auto``
REFERENCE_SPACING_UM = 0.2
#: the error model behind ``spacing_um: auto``: relative depth error = A dx / L with L = sqrt(a tau) the
#: thermal diffusion length of the pulse (a: the material's 300 K diffusivity). A is the largest of the
#: default model's measured errors at 0.2 um against its converged depth (1D columns, dielectric
#: transition on; docs/solver.md, Convergence): 0.145 (515 nm, 10 ns, 25 J/cm2), 0.17 (532 nm, 10 ns,
#: 15 J/cm2), 0.06 (1064 nm, 35 ns, 46.5 J/cm2)
AUTO_ERROR_COEFFICIENT = 0.17


def _auto_spacing(data: dict) -> tuple[float, int, str]:
    """(spacing [um], boundary layers, reason) for ``domain.spacing_um: auto``."""
    from sphablate import materials

    a = materials.diffusivity_300(data["material"], data["material_parameters"])
    tau = data["laser"]["pulse_duration_ns"] * 1e-9
    length_um = math.sqrt(a * tau) * 1e6
    tol = data["numerics"]["depth_tolerance"]
    sink_um = data["domain"]["boundary_layers"] * REFERENCE_SPACING_UM
    limit = tol * length_um / AUTO_ERROR_COEFFICIENT
    fits = [dx for dx in AUTO_SPACINGS_UM
            if all(abs(x / dx - round(x / dx)) < _SPACING_RTOL * x / dx for x in [*data["domain"]["size_um"], sink_um])]
    good = [dx for dx in fits if dx <= limit * (1 + 1e-9)]
    dx = good[0] if good else (fits[-1] if fits else AUTO_SPACINGS_UM[-1])
    candidates = ", ".join(f"{x:g}" for x in AUTO_SPACINGS_UM)
    reason = (f"spacing auto: {dx:g} um, the coarsest of {candidates} um that divides "
              f"the box with error {AUTO_ERROR_COEFFICIENT:g} dx / L <= {tol:g} (L = sqrt(a tau) = {length_um:.3g} um, "
              f"a = {a:.3g} m2/s at 300 K)")
    if not good:
        reason += f"; none reaches it: the finest that divides the box ({dx:g} um) is used"
    return dx, int(round(sink_um / dx)), reason


# --------------------------------------------------------------------------
# Nested-dict helpers
# --------------------------------------------------------------------------


def _defaults(spec: dict) -> dict:
    return {key: _defaults(item) if isinstance(item, dict) else copy.deepcopy(item.default)
            for key, item in spec.items()}


def merge(base: dict, updates: dict) -> dict:
    """Deep copy of ``base`` with ``updates`` merged in (mappings merge, other values replace)."""
    merged = copy.deepcopy(base)
    for key, value in updates.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def undot(updates: dict) -> dict:
    """``{"a.b": 1, "c": {"d.e": 2}}`` -> ``{"a": {"b": 1}, "c": {"d": {"e": 2}}}``."""
    nested: dict = {}
    for key, value in updates.items():
        *sections, leaf = str(key).split(".")
        item = {leaf: undot(value) if isinstance(value, dict) else copy.deepcopy(value)}
        for section in reversed(sections):
            item = {section: item}
        nested = merge(nested, item)
    return nested


# --------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------


def _error(key: str, value: Any, problem: str) -> str:
    return f"{key} = {_fmt(value)}: {problem}"


def _check_fields(spec: dict, raw: dict, prefix: str = "") -> tuple[dict, list[str]]:
    """Check every key of ``raw`` against ``spec``; return normalised data and errors."""
    data, errors = {}, []
    for key in raw:
        if key not in spec:
            errors.append(_unknown_key(prefix, key, raw[key], spec))
    for key, item in spec.items():
        dotted, value = prefix + key, raw[key]
        if isinstance(item, dict):
            if isinstance(value, dict):
                data[key], sub_errors = _check_fields(item, value, dotted + ".")
                errors += sub_errors
            else:
                errors.append(_error(dotted, value, f"must be a mapping of {key} settings"))
            continue
        try:
            data[key] = item.check.parse(value)
        except _Invalid as exc:
            errors.append(_error(dotted, value, str(exc)))
    return data, errors


def _unknown_key(prefix: str, key: Any, value: Any, spec: dict) -> str:
    close = difflib.get_close_matches(str(key), list(spec), n=1)
    hint = f"did you mean {prefix}{close[0]}?" if close else \
        "allowed keys: " + ", ".join(prefix + k for k in spec)
    return _error(f"{prefix}{key}", value, f"unknown key; {hint}")


def _lookup(data: dict, dotted: str) -> Any:
    """Value at a dotted key such as ``"laser.fluence_J_cm2"``; KeyError if absent."""
    value = data
    for part in dotted.split("."):
        if not isinstance(value, dict) or part not in value:
            raise KeyError(dotted)
        value = value[part]
    return value


def _has(data: dict, dotted: str) -> bool:
    try:
        _lookup(data, dotted)
    except KeyError:
        return False
    return True


def _spacings_per_side(domain: dict) -> list[float]:
    """Each box side divided by the particle spacing (an integer when valid)."""
    return [side / domain["spacing_um"] for side in domain["size_um"]]


def _check_domain(data: dict) -> list[str]:
    domain = data["domain"]
    if domain["spacing_um"] == "auto":
        dx, layers, _ = _auto_spacing(data)
        domain = {**domain, "spacing_um": dx, "boundary_layers": layers}
    size, spacing, layers = domain["size_um"], domain["spacing_um"], domain["boundary_layers"]
    dimension = 3 if domain["dimension"] == "auto" else domain["dimension"]
    axes = {1: "[depth]", 2: "[x, depth]", 3: "[x, y, depth]"}[dimension]
    if len(size) != dimension:
        return [_error("domain.size_um", size,
                       f"a {domain['dimension']}{'' if domain['dimension'] == 'auto' else 'D'} scene "
                       f"takes size_um: {axes}")]
    if spacing > min(size):
        return [_error("domain.spacing_um", spacing,
                       f"must not exceed the smallest box side ({min(size):g} um)")]
    ratios = _spacings_per_side(domain)
    off = [side for side, n in zip(size, ratios) if abs(n - round(n)) > _SPACING_RTOL * n]
    if off:
        return [_error("domain.size_um", size,
                       f"each size must be an integer multiple of domain.spacing_um = "
                       f"{spacing:g} (not: {', '.join(f'{s:g}' for s in off)})")]
    *lateral, depth = counts = [round(n) for n in ratios]
    if any(n - 2 * layers < 1 for n in lateral) or depth - layers < 1:
        return [_error("domain.boundary_layers", layers,
                       f"leaves no interior particle in a box of "
                       f"{' x '.join(map(str, counts))} particles {axes} (needs "
                       "n - 2*layers >= 1 on lateral axes and n - layers >= 1 in depth)")]
    return []


def _check_probes(data: dict) -> list[str]:
    depth, probes = data["domain"]["size_um"][-1], data["output"]["probe_depths_um"]
    deep = [d for d in probes if d >= depth]
    if not deep:
        return []
    return [_error("output.probe_depths_um", probes,
                   f"every depth must be < the box depth {depth:g} um "
                   f"(not: {', '.join(f'{d:g}' for d in deep)})")]


def _check_snapshots(data: dict) -> list[str]:
    end_ns, times = _end_time_ns(data), data["output"]["snapshot_times_ns"]
    late = [t for t in times if t > end_ns]
    if not late:
        return []
    return [_error("output.snapshot_times_ns", times,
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
            return [message if message.startswith(key) else _error(key, data[key], message)]
    return []


def _end_time_ns(data: dict) -> float:
    """``numerics.end_time_ns``, else the end of the last pulse, (N - 1) / f + tau."""
    end, laser = data["numerics"]["end_time_ns"], data["laser"]
    if end is not None:
        return end
    if laser.get("pulses", 1) > 1 and laser.get("repetition_rate_kHz"):
        return (laser["pulses"] - 1) * 1e6 / laser["repetition_rate_kHz"] + laser["pulse_duration_ns"]
    return laser["pulse_duration_ns"]


def _check_beam(data: dict) -> list[str]:
    laser, dimension = data["laser"], data["domain"]["dimension"]
    profile, radius = laser["spatial_profile"], laser["spot_radius_um"]
    if profile == "flat":
        for key in ("spot_radius_um", "pulse_energy_uJ"):
            if laser[key] is not None:
                return [_error(f"laser.{key}", laser[key], "needs laser.spatial_profile gaussian or top_hat "
                               "(flat covers the whole irradiated area); or null")]
    elif radius is None:
        return [_error("laser.spot_radius_um", radius, f"laser.spatial_profile {profile} needs a radius > 0 (um)")]
    elif dimension == 2:
        return [_error("laser.spatial_profile", profile, "a 2D slab has no round spot: use dimension 1 (the "
                       "axis column), 3 or auto, or the flat profile")]
    if laser["pulses"] > 1:
        rate = laser["repetition_rate_kHz"]
        if rate is None:
            return [_error("laser.repetition_rate_kHz", rate, f"a train of {laser['pulses']} pulses needs a "
                           "repetition rate > 0 (kHz)")]
        if 1e6 / rate <= laser["pulse_duration_ns"]:
            return [_error("laser.repetition_rate_kHz", rate, f"the interval 1/f = {1e6 / rate:g} ns must be "
                           f"longer than the pulse ({laser['pulse_duration_ns']:g} ns)")]
    return []


def _check_plume(data: dict) -> list[str]:
    pulses = data["laser"]["pulses"]
    if data["physics"]["plume_shielding"] and pulses > 1:
        return [_error("physics.plume_shielding", True, f"models the plume of one pulse; with laser.pulses = "
                       f"{pulses} every earlier pulse's plume would stay in the beam for ever (a planar plume does "
                       "not leave): use one pulse")]
    return []


def _check_roughness(data: dict) -> list[str]:
    from sphablate.physics.roughness import MAX_FACET_SLOPE_DEG, facet_slope_deg

    ra, rsm = data["physics"]["surface_roughness_um"], data["physics"]["roughness_spacing_um"]
    slope = facet_slope_deg(ra, rsm) if ra > 0 and rsm is not None else 0.0
    if slope > MAX_FACET_SLOPE_DEG + 1e-9:
        return [_error("physics.roughness_spacing_um", rsm, f"must be >= 8 x physics.surface_roughness_um = "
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
    (("physics.plume_shielding", "laser.pulses"), _check_plume),
)


def _validate(raw: Any) -> dict:
    """Merge ``raw`` over the defaults and check it all; raise one SceneError listing every problem."""
    if not isinstance(raw, dict):
        raise SceneError(f"a scene must be a mapping of keys to values, not {_fmt(raw)}")
    data, errors = _check_fields(SPEC, merge(_defaults(SPEC), raw))
    for keys, check in _CROSS_CHECKS:
        if all(_has(data, key) for key in keys):
            errors += check(data)
    if errors:
        raise SceneError(errors)
    return data


# --------------------------------------------------------------------------
# YAML output
# --------------------------------------------------------------------------


def _yaml_scalar(value: Any) -> str:
    """One value as inline (flow-style) YAML."""
    text = yaml.safe_dump(value, default_flow_style=True, width=float("inf"))
    return text.removesuffix("\n...\n").strip()


def _rows(spec: dict, data: dict, indent: str = "") -> list[tuple[str, str]]:
    """(``key: value`` text, comment) rows for a section, recursively."""
    rows = []
    for key, item in spec.items():
        if isinstance(item, dict):
            rows.append((f"{indent}{key}:", ""))
            rows += _rows(item, data[key], indent + "  ")
        else:
            rows.append((f"{indent}{key}: {_yaml_scalar(data[key])}",
                         f"{item.doc}; {item.check.allowed}"))
    return rows


def _commented_yaml(data: dict) -> str:
    """The complete scene as YAML with each key's doc as a trailing comment."""
    rows = _rows(SPEC, data)
    width = max(len(text) for text, comment in rows if comment)
    lines = ["# sphablate scene: every key with its doc and allowed values. A scene file may give",
             "# only some keys; the rest take their defaults (`sphablate scene --defaults`)."]
    lines += [f"{text:<{width}}  # {comment}" if comment else text for text, comment in rows]
    return "\n".join(lines) + "\n"


# --------------------------------------------------------------------------
# Scene
# --------------------------------------------------------------------------


class Scene:
    """A complete, validated scene.

    Build one with :meth:`from_yaml`, :meth:`from_dict` or :meth:`defaults`;
    derive variants with :meth:`with_updates`. A scene is never modified in place.

    Parameters
    ----------
    raw : dict
        Possibly partial nested scene, merged over the defaults.

    Raises
    ------
    SceneError
        Listing every problem, one per line.
    """

    def __init__(self, raw: dict):
        self._data = _validate(raw)

    # construction --------------------------------------------------------

    @classmethod
    def defaults(cls) -> Scene:
        """The default scene."""
        return cls({})

    @classmethod
    def from_dict(cls, raw: dict) -> Scene:
        """Scene from a (possibly partial) nested dict merged over the defaults."""
        return cls(raw)

    @classmethod
    def from_yaml(cls, path: str | Path) -> Scene:
        """Scene from a YAML file (a possibly partial mapping).

        Raises
        ------
        FileNotFoundError
            If ``path`` does not exist.
        SceneError
            If the file is not YAML, not a mapping, or the scene is invalid.
        """
        path = Path(path)
        try:
            raw = load_yaml(path.read_text(encoding="utf-8"))
        except UnicodeDecodeError as exc:
            raise SceneError(f"{path}: not UTF-8 text (byte 0x{exc.object[exc.start]:02x} at offset {exc.start}); "
                             "save the file as UTF-8") from None
        except yaml.YAMLError as exc:
            raise SceneError(f"{path}: not valid YAML: " + " ".join(str(exc).split())) from None
        if not isinstance(raw, dict):
            raise SceneError(f"{path}: a scene file must be a mapping of keys to values, "
                             f"not {_fmt(raw)}")
        return cls(raw)

    def with_updates(self, updates: dict) -> Scene:
        """A new validated scene with ``updates`` applied.

        Parameters
        ----------
        updates : dict
            Nested dicts and/or dotted keys, e.g. ``{"laser.fluence_J_cm2": 12.9}``
            or ``{"laser": {"fluence_J_cm2": 12.9}}``. Mappings merge; other
            values replace.
        """
        return Scene(merge(self._data, undot(updates)))

    # access --------------------------------------------------------------

    @property
    def data(self) -> dict:
        """The complete nested scene as plain Python types (a copy)."""
        return copy.deepcopy(self._data)

    def get(self, dotted: str) -> Any:
        """Value at a dotted key, e.g. ``scene.get("laser.fluence_J_cm2")``; KeyError if unknown."""
        return copy.deepcopy(_lookup(self._data, dotted))

    def to_yaml(self) -> str:
        """The complete scene as commented YAML; :meth:`from_yaml` reads it back equal."""
        return _commented_yaml(self._data)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Scene):
            return NotImplemented
        return self._data == other._data

    __hash__ = None

    def __repr__(self) -> str:
        laser, domain = self._data["laser"], self._data["domain"]
        return (f"Scene(material={self._data['material']!r}, {domain['dimension']}D, "
                f"fluence={laser['fluence_J_cm2']:g} J/cm2, "
                f"pulse={laser['pulse_duration_ns']:g} ns)")

    def scope_warnings(self) -> list[str]:
        """One message per laser parameter outside :data:`VALIDATED_RANGES`, per roughness the V-groove model
        cannot describe and per key that is set but ignored (empty when none).

        >>> Scene.from_dict({"laser": {"wavelength_nm": 355}}).scope_warnings()[0][:47]
        'laser.wavelength_nm = 355 nm is outside 515-106'
        """
        notes = []
        for key, (low, high, unit) in VALIDATED_RANGES.items():
            # the fluence the paper's flat patch had is the fluence on the axis, F0, whatever the convention or
            # the pulse energy it is given by
            value = self.peak_fluence_J_m2 * 1e-4 if key == "laser.fluence_J_cm2" else self.get(key)
            name = "the peak fluence F0" if key == "laser.fluence_J_cm2" and abs(value - self.get(key)) > 1e-12 \
                else key
            if not low <= value <= high:
                notes.append(f"{name} = {value:g} {unit} is outside {low:g}-{high:g} {unit}, the range over which "
                             "Zhong et al. (2024) validated the model against experiment: the result is an "
                             "extrapolation")
        from sphablate.physics.roughness import profile_spacing_um

        ra = self.get("physics.surface_roughness_um")
        spacing = profile_spacing_um(ra, self.get("physics.roughness_spacing_um"))
        wavelength_um = self.get("laser.wavelength_nm") * 1e-3
        if ra > 0 and spacing < 2 * wavelength_um:
            notes.append(f"the roughness profile's spacing RSm = {spacing:g} um is below twice the wavelength "
                         f"({wavelength_um:g} um): the V-groove model of physics.surface_roughness_um is geometric "
                         "optics, for asperities larger than the wavelength; the absorption it gives is not reliable")
        if self.get("laser.repetition_rate_kHz") is not None and self.get("laser.pulses") == 1:
            notes.append(f"laser.repetition_rate_kHz = {self.get('laser.repetition_rate_kHz'):g} kHz is ignored: "
                         "laser.pulses = 1 (a train needs pulses > 1)")
        if self.get("physics.roughness_spacing_um") is not None and ra == 0:
            notes.append(f"physics.roughness_spacing_um = {self.get('physics.roughness_spacing_um'):g} um is ignored: "
                         "physics.surface_roughness_um = 0 (a smooth surface)")
        return notes

    # derived quantities --------------------------------------------------

    @property
    def end_time_s(self) -> float:
        """Simulated end time (s): ``numerics.end_time_ns``, else the pulse duration."""
        return _end_time_ns(self._data) * 1e-9

    @property
    def history_interval_s(self) -> float:
        """Interval of recorded histories (s): ``output.history_interval_ns``, else end time / 500."""
        interval_ns = self._data["output"]["history_interval_ns"]
        return self.end_time_s / 500 if interval_ns is None else interval_ns * 1e-9

    @property
    def double_reflection_fraction(self) -> float:
        """Fraction [1] of the light reflected twice by the target's roughness (0 on a smooth target;
        :func:`sphablate.physics.roughness.profile_double_reflection_fraction`)."""
        from sphablate.physics.roughness import profile_double_reflection_fraction

        return profile_double_reflection_fraction(self.get("physics.surface_roughness_um"),
                                                  self.get("physics.roughness_spacing_um"))

    @property
    def peak_fluence_J_m2(self) -> float:
        """F0 [J/m2], the fluence on the beam axis: ``laser.fluence_J_cm2`` read by its convention, or from
        ``laser.pulse_energy_uJ`` (:func:`sphablate.physics.beam.peak_fluence`)."""
        from sphablate.physics.beam import peak_fluence

        laser = self._data["laser"]
        radius, energy = laser["spot_radius_um"], laser["pulse_energy_uJ"]
        return peak_fluence(laser["spatial_profile"], laser["fluence_J_cm2"] * 1e4, laser["fluence_convention"],
                            None if radius is None else radius * 1e-6, None if energy is None else energy * 1e-6)

    @property
    def pulse_period_s(self) -> float:
        """Interval between the pulses of a train, 1 / f [s] (inf for one pulse)."""
        laser = self._data["laser"]
        return 1e-3 / laser["repetition_rate_kHz"] if laser["pulses"] > 1 else math.inf

    @property
    def pulse_windows_s(self) -> list[tuple[float, float]]:
        """(start, end) [s] of each pulse, k / f and k / f + tau, that ends within the run."""
        laser, end = self._data["laser"], self.end_time_s
        tau, period = laser["pulse_duration_ns"] * 1e-9, self.pulse_period_s
        starts = [k * period if k else 0.0 for k in range(laser["pulses"])]
        return [(start, start + tau) for start in starts if start + tau <= end * (1 + 1e-12)]

    def resolved(self) -> tuple[Scene, str]:
        """(this scene with ``domain.spacing_um: auto`` replaced by the spacing it stands for, the reason);
        (the scene itself, "") when the spacing is a number."""
        if self._data["domain"]["spacing_um"] != "auto":
            return self, ""
        dx, layers, reason = _auto_spacing(self._data)
        return self.with_updates({"domain.spacing_um": dx, "domain.boundary_layers": layers}), reason

    @property
    def spacing_m(self) -> float:
        """Particle spacing dx (m) (the one ``auto`` stands for)."""
        return self.resolved()[0]._data["domain"]["spacing_um"] * 1e-6

    @property
    def lattice_shape(self) -> tuple[int, int, int]:
        """Particles per axis (nx, ny, nz) including boundary layers; 1 on unused axes.

        1D: (1, 1, nz); 2D: (nx, 1, nz); 3D: (nx, ny, nz).
        """
        *lateral, nz = (round(n) for n in _spacings_per_side(self.resolved()[0]._data["domain"]))
        nx, ny = (lateral + [1, 1])[:2]
        return nx, ny, nz
