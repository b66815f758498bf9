"""The :class:`Scene`: a complete, validated scene and its resolved, typed views."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import yaml

from sphablate.schema import fmt, key_hint, load_yaml, lookup, merge, undot

from .checks import SceneError, auto_spacing, end_time_ns, pulse_window_ns, spacings_per_side, validate
from .spec import SPEC, VALIDATED_RANGES

__all__ = ["Scene", "Section"]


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
# Views
# --------------------------------------------------------------------------


def _frozen(value: Any) -> Any:
    return tuple(_frozen(v) for v in value) if isinstance(value, list) else value


class Section:
    """A read-only view of one section of a scene, values by attribute: ``scene.laser.fluence_J_cm2``.

    Lists come as tuples; an unknown name raises AttributeError with the closest key.

    >>> Scene.defaults().laser.wavelength_nm
    515.0
    """

    __slots__ = ("_name", "_values")

    def __init__(self, name: str, values: dict):
        object.__setattr__(self, "_name", name)
        object.__setattr__(self, "_values", {key: _frozen(value) for key, value in values.items()})

    def __getattr__(self, key: str) -> Any:
        values = object.__getattribute__(self, "_values")
        if key in values:
            return values[key]
        name = object.__getattribute__(self, "_name")
        raise AttributeError(f"{name}.{key}: unknown key; {key_hint(f'{name}.', key, values)}")

    def __setattr__(self, key: str, value: Any) -> None:
        raise AttributeError(f"a scene is never modified in place: use scene.with_updates("
                             f"{{'{self._name}.{key}': ...}})")

    def as_dict(self) -> dict:
        """The section as a plain mapping (lists as lists)."""
        return {key: list(value) if isinstance(value, tuple) else value for key, value in self._values.items()}

    def __repr__(self) -> str:
        return f"{self._name}({', '.join(f'{k}={v!r}' for k, v in self._values.items())})"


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
        self._data = validate(raw)
        self._resolved: tuple[Scene, str] | None = None
        self._material = None
        self._views: dict[str, Section] = {}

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
                             f"not {fmt(raw)}")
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

    def _section(self, name: str) -> Section:
        """The view of section ``name``, made once (a scene never changes); the domain's of the resolved scene."""
        if name not in self._views:
            data = self.resolved()[0]._data if name == "domain" else self._data
            self._views[name] = Section(name, data[name])
        return self._views[name]

    @property
    def laser(self) -> Section:
        """The laser section, e.g. ``scene.laser.fluence_J_cm2`` [J/cm2]."""
        return self._section("laser")

    @property
    def domain(self) -> Section:
        """The domain section as simulated: ``spacing_um`` [um] is never ``auto`` (it is the spacing ``auto``
        stands for, and ``boundary_layers`` the layers that keep the sinks' thickness: :meth:`resolved`)."""
        return self._section("domain")

    @property
    def physics(self) -> Section:
        """The physics switches, e.g. ``scene.physics.plume_shielding``."""
        return self._section("physics")

    @property
    def numerics(self) -> Section:
        """The numerics section, e.g. ``scene.numerics.depth_tolerance``."""
        return self._section("numerics")

    @property
    def output(self) -> Section:
        """The output section, e.g. ``scene.output.probe_depths_um`` [um]."""
        return self._section("output")

    @property
    def material_name(self) -> str:
        """``material``: a built-in material's name or the path of a material file."""
        return self._data["material"]

    @property
    def material_parameters(self) -> dict:
        """``material_parameters``: overrides of the material's named parameters (a copy)."""
        return copy.deepcopy(self._data["material_parameters"])

    def material(self):
        """The scene's :class:`sphablate.materials.Material`: ``material`` with ``material_parameters`` and the
        physics switches that change its properties (``dielectric_transition``, ``temperature_dependent_properties``).
        """
        if self._material is None:
            from sphablate import materials

            physics = self._data["physics"]
            self._material = materials.load(self.material_name, self.material_parameters).with_options(
                dielectric_transition=physics["dielectric_transition"],
                constant_properties=not physics["temperature_dependent_properties"])
        return self._material

    def solid_reflectivity(self) -> float:
        """The solid reflectivity R [1]: ``laser.solid_reflectivity``, or where that is null the material's value at
        the scene's wavelength."""
        given = self._data["laser"]["solid_reflectivity"]
        if given is not None:
            return float(given)
        return float(self.material().solid_reflectivity(self._data["laser"]["wavelength_nm"] * 1e-9))

    @property
    def data(self) -> dict:
        """The complete nested scene as given (``spacing_um`` may be ``auto``) as plain Python types (a copy): for
        writing it out; read values through the views (``scene.laser``, ``scene.domain``, ...)."""
        return copy.deepcopy(self._data)

    def get(self, dotted: str) -> Any:
        """Value at a dotted key as given, e.g. ``scene.get("laser.fluence_J_cm2")``; KeyError if unknown (for
        code that handles keys by name: overlays, sweeps, tables)."""
        return copy.deepcopy(lookup(self._data, dotted))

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

        ra = self.physics.surface_roughness_um
        spacing = profile_spacing_um(ra, self.physics.roughness_spacing_um)
        wavelength_um = self.laser.wavelength_nm * 1e-3
        if ra > 0 and spacing < 2 * wavelength_um:
            notes.append(f"the roughness profile's spacing RSm = {spacing:g} um is below twice the wavelength "
                         f"({wavelength_um:g} um): the V-groove model of physics.surface_roughness_um is geometric "
                         "optics, for asperities larger than the wavelength; the absorption it gives is not reliable")
        if self.laser.repetition_rate_kHz is not None and self.laser.pulses == 1:
            notes.append(f"laser.repetition_rate_kHz = {self.laser.repetition_rate_kHz:g} kHz is ignored: "
                         "laser.pulses = 1 (a train needs pulses > 1)")
        if self.physics.roughness_spacing_um is not None and ra == 0:
            notes.append(f"physics.roughness_spacing_um = {self.physics.roughness_spacing_um:g} um is ignored: "
                         "physics.surface_roughness_um = 0 (a smooth surface)")
        return notes

    # derived quantities --------------------------------------------------

    @property
    def end_time_s(self) -> float:
        """Simulated end time (s): ``numerics.end_time_ns``, else the end of the last pulse's window."""
        return end_time_ns(self._data) * 1e-9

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

        return profile_double_reflection_fraction(self.physics.surface_roughness_um,
                                                  self.physics.roughness_spacing_um)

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
    def pulse_window_s(self) -> float:
        """The Eq. 12 window tau [s] of one pulse: ``laser.pulse_duration_ns`` itself (``pulse_duration_definition:
        window``) or that FWHM / 0.44747 (``fwhm``; :mod:`sphablate.physics.pulse_duration`)."""
        return pulse_window_ns(self._data["laser"]) * 1e-9

    @property
    def pulse_windows_s(self) -> list[tuple[float, float]]:
        """(start, end) [s] of each pulse, k / f and k / f + tau, that ends within the run."""
        laser, end = self._data["laser"], self.end_time_s
        tau, period = self.pulse_window_s, self.pulse_period_s
        starts = [k * period if k else 0.0 for k in range(laser["pulses"])]
        return [(start, start + tau) for start in starts if start + tau <= end * (1 + 1e-12)]

    def resolved(self) -> tuple[Scene, str]:
        """(this scene with ``domain.spacing_um: auto`` replaced by the spacing it stands for, the reason);
        (the scene itself, "") when the spacing is a number."""
        if self._resolved is None:
            if self._data["domain"]["spacing_um"] != "auto":
                self._resolved = (self, "")
            else:
                dx, layers, reason = auto_spacing(self._data)
                self._resolved = (self.with_updates({"domain.spacing_um": dx, "domain.boundary_layers": layers}),
                                  reason)
        return self._resolved

    @property
    def spacing_m(self) -> float:
        """Particle spacing dx (m) (the one ``auto`` stands for)."""
        return self.domain.spacing_um * 1e-6

    @property
    def lattice_shape(self) -> tuple[int, int, int]:
        """Particles per axis (nx, ny, nz) including boundary layers; 1 on unused axes.

        1D: (1, 1, nz); 2D: (nx, 1, nz); 3D: (nx, ny, nz).
        """
        *lateral, nz = (round(n) for n in spacings_per_side(self.resolved()[0]._data["domain"]))
        nx, ny = (lateral + [1, 1])[:2]
        return nx, ny, nz
