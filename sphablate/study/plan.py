"""The plan of a study: from a study config and dataset cards to the runs it simulates.

Shared by every sub-study (the main study here; :mod:`.ablation`, :mod:`.speed_accuracy`,
:mod:`.stability`): the run names, the one chain that builds a dataset's scene
(:func:`dataset_scene`) and the one registry that keeps every run unique (:class:`RunSet`).

Expansion of the main study
---------------------------
Each dataset of the study (by default every card in ``datasets_dir``) is swept
over ``fluence_points`` fluences evenly spaced across its card's
``fluence_range_J_cm2``, plus every fluence that has a measured point, each
mapped to its run by :func:`simulated_fluence`. Each fluence is run for each
variant and reading that applies to the dataset (default: ``full`` and every
reading). The scene of one run is, merged in this order (later wins)::

    config.scene  <-  card (wavelength, pulse duration, solid_reflectivity, beam)
                  <-  dataset options.scene
                  <-  config.variants[variant] or config.readings[reading]
                  <-  {laser.fluence_J_cm2: F}

A **variant** is a prediction (:mod:`sphablate.prediction`): the model with the variant's physics and
material, in the geometry, column depth and converged spacing the prediction chooses (its domain keys
are not used). A **reading** is a scene run as given, e.g. the paper's literal 4.8 um box with cold
sides at 0.2 um (``paper_box``): its own curve, never mixed with the prediction.

Runs are named by what they simulate, not by dataset: datasets that share a
laser (Lutey 515 nm single and multi-pulse) share their runs. A run is
``runs/<condition>/<variant>/<F-tag>.nc`` with a condition such as
``515nm_10ns`` (``_R0p800`` appended for a solid-reflectivity override and
``_<dataset>`` for dataset-specific scene overrides) and a fluence tag such as
``F12p900``; all parts are wildcard-safe (no dots, no slashes).

The study also runs one "evolution" scene (Figs 5-6): variant ``evolution``.
"""

from __future__ import annotations

import copy
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sphablate.datasets import FLUENCE_DECIMALS, Card, load_cards, run_fluence
from sphablate.scene import Scene, SceneError
from sphablate.schema import InputError, merge, undot

__all__ = [
    "EVOLUTION", "FLUENCE_DECIMALS", "PREDICTION", "READING", "Plan", "Run", "RunSet", "StudyError",
    "condition_id", "dataset_scene", "model_names", "variant_overrides",
    "fluence_grid", "fluence_tag", "make_plan", "parse_fluence_tag", "simulated_fluence",
]

EVOLUTION = "evolution"
_TAG = re.compile(rf"^F(\d+)p(\d{{{FLUENCE_DECIMALS}}})$")
_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_-]*$")


class StudyError(InputError):
    """An inconsistent study config (unknown dataset, variant or figure entry)."""


# --------------------------------------------------------------------------
# names
# --------------------------------------------------------------------------


def simulated_fluence(fluence: float) -> float:
    """The fluence [J/cm2] of the run that simulates ``fluence`` (:func:`sphablate.datasets.run_fluence`: rounded
    to :data:`FLUENCE_DECIMALS`), refusing a fluence that is not a positive number.

    The one rule that maps a fluence (a grid point, a measured point, a configured value) to its
    run: the planner makes the run at this value, ``depths.nc`` records it for every measured point
    (``measured_run_fluence``) and the metrics look the run up by that recorded value; a points file
    or an import with two points on one run is refused by the same rule.

    >>> simulated_fluence(15.0145), simulated_fluence(12.9)
    (15.014, 12.9)
    """
    fluence = float(fluence)
    if not (math.isfinite(fluence) and fluence > 0):
        raise StudyError(f"fluence {fluence!r} must be a positive number")
    return run_fluence(fluence)


def fluence_tag(fluence: float) -> str:
    """Wildcard-safe fluence tag of the run at ``fluence``: ``12.9 -> "F12p900"`` (3 decimals).

    >>> fluence_tag(0.5), fluence_tag(46.5)
    ('F0p500', 'F46p500')
    """
    return "F" + f"{simulated_fluence(fluence):.{FLUENCE_DECIMALS}f}".replace(".", "p")


def parse_fluence_tag(tag: str) -> float:
    """Inverse of :func:`fluence_tag`: ``"F12p900" -> 12.9``."""
    match = _TAG.match(tag)
    if not match:
        raise StudyError(f"{tag!r} is not a fluence tag like F12p900")
    return float(f"{match.group(1)}.{match.group(2)}")


def _number_tag(value: float) -> str:
    return f"{value:g}".replace(".", "p").replace("-", "m").replace("+", "")


def condition_id(card: Card, dataset_scene: dict | None = None) -> str:
    """Name of the simulated condition of a dataset, e.g. ``515nm_10ns`` or ``1064nm_0p5ns``.

    ``_R<r>`` is appended for a solid-reflectivity override on the card, ``_gaussian<w>um`` (or
    ``_top_hat<R>um``, ``_avg`` for the average-fluence convention) for its spot, ``_<N>x<f>kHz``
    for its pulse train, and
    ``_<dataset id>`` when the study gives the dataset its own scene overrides.
    """
    name = f"{_number_tag(card.wavelength_nm)}nm_{_number_tag(card.pulse_duration_ns)}ns"
    if card.solid_reflectivity is not None:
        name += "_R" + f"{card.solid_reflectivity:.3f}".replace(".", "p")
    beam = card.beam
    if beam.get("spatial_profile", "flat") != "flat":
        name += f"_{beam['spatial_profile']}{_number_tag(beam['spot_radius_um'])}um"
        if beam.get("fluence_convention") == "average":
            name += "_avg"
    if beam.get("pulses", 1) > 1:
        name += f"_{beam['pulses']}x{_number_tag(beam['repetition_rate_kHz'])}kHz"
    if dataset_scene:
        name += "_" + card.id
    return name


def fluence_grid(card: Card, n: int, measured=(), include_measured: bool = True, extra=()) -> list[float]:
    """The fluences [J/cm2] to simulate for a dataset.

    Parameters
    ----------
    card : Card
    n : int
        Points evenly spaced over the card's fluence range, ends included
        (``n = 1``: the middle of the range).
    measured : sequence of float
        Fluences of the measured points [J/cm2].
    include_measured : bool
        Add the measured fluences to the grid.
    extra : sequence of float
        More fluences [J/cm2] to add (a sub-study's, e.g. those a claim names).

    Returns
    -------
    list of float
        Sorted, unique, each rounded to :data:`FLUENCE_DECIMALS` decimals.
    """
    lo, hi = card.fluence_range
    if n < 1:
        raise StudyError(f"fluence_points = {n}: must be >= 1")
    grid = [0.5 * (lo + hi)] if n == 1 else list(np.linspace(lo, hi, n))
    if include_measured:
        grid += [float(f) for f in measured]
    grid += [float(f) for f in extra]
    return sorted({simulated_fluence(f) for f in grid})


# --------------------------------------------------------------------------
# runs and plans
# --------------------------------------------------------------------------


#: what a run is: the prediction of its scene (sphablate predict) or its scene run as given (sphablate run)
PREDICTION, READING = "prediction", "reading"


@dataclass(frozen=True)
class Run:
    """One simulation: where it goes, its (validated) scene as a nested dict and its kind
    (:data:`PREDICTION`: ``sphablate predict`` of the scene; :data:`READING`: ``sphablate run``)."""

    condition: str
    variant: str
    fluence: float
    scene: dict = field(repr=False, hash=False, compare=False)
    dimension: int | str = 3  # 1, 2, 3 or 'auto'
    kind: str = READING

    @property
    def tag(self) -> str:
        return fluence_tag(self.fluence)

    @property
    def key(self) -> tuple[str, str, str]:
        """(condition, variant, fluence tag): the run's wildcards."""
        return self.condition, self.variant, self.tag

    def path(self, root: str = "results/{study}") -> str:
        """Relative path of the run's netCDF under ``root``."""
        return f"{root}/runs/{self.condition}/{self.variant}/{self.tag}.nc"

    def scene_path(self, root: str = "results/{study}") -> str:
        """Relative path of the run's scene file under ``root`` (``sphablate run`` repeats the run)."""
        return f"{root}/scenes/{self.condition}/{self.variant}/{self.tag}.yaml"


@dataclass
class Plan:
    """Everything the workflow needs from a study config.

    Attributes
    ----------
    study : str
        Study name (output folders ``results/<study>``, ``reports/<study>``).
    cards : dict of Card
        The study's datasets, by id.
    runs : dict
        (condition, variant, tag) -> :class:`Run`, each simulated once.
    entries : list of dict
        One per (dataset, variant, fluence): ``dataset``, ``variant``,
        ``fluence``, ``run`` (the key into ``runs``).
    pairs : list of (dataset, variant)
        The simulated combinations, in config order.
    variants : list of str
        All variant names used, in config order.
    evolution : Run
        The Figs 5-6 run.
    depth_figures : list of dict
        ``name``, ``datasets``, ``title`` of each depth-vs-fluence figure.
    config : dict
        The config the plan was made from.
    """

    study: str
    cards: dict
    runs: dict
    entries: list
    pairs: list
    variants: list
    evolution: Run
    depth_figures: list
    config: dict

    def run_paths(self, root: str | None = None) -> list[str]:
        """Paths of every run netCDF (the evolution run included)."""
        root = root or f"results/{self.study}"
        return [run.path(root) for run in self.runs.values()]

    def dataset_run_paths(self, root: str | None = None) -> list[str]:
        """Paths of the runs that enter ``depths.nc`` (one per entry, unique)."""
        root = root or f"results/{self.study}"
        return sorted({self.runs[e["run"]].path(root) for e in self.entries})

    def points_files(self) -> list[str]:
        return [str(card.points_path) for card in self.cards.values()]

    def card_files(self) -> list[str]:
        return [str(card.path) for card in self.cards.values()]


def study_runs(plans) -> dict:
    """Run key -> run of every run of the given plans once: the first plan that has a run owns it (so the main
    study, given first, never waits for a sub-study's). Each run is its own simulate job (rule ``simulate``), its
    identity its key (condition, variant, fluence tag) and its scene: a run added beside it changes nothing of it.

    Raises
    ------
    StudyError
        Two plans with different scenes for one run path.
    """
    runs: dict = {}
    for plan in plans:
        for key, run in (plan.runs if plan is not None else {}).items():
            previous = runs.setdefault(key, run)
            if previous.scene != run.scene or previous.kind != run.kind:
                raise StudyError(f"run {run.path()} has two different scenes in the study's plans")
    return runs


class RunSet:
    """The runs of a plan by key, each simulated once.

    :meth:`add` refuses a run whose path (condition, variant, fluence tag) another run already
    holds with a different scene, and with ``share=True`` hands back the key of an existing run
    with the same condition, fluence and scene instead of adding a second one (so that, say, an
    ablation variant whose scene equals the full model's uses the full model's run).
    """

    def __init__(self, runs: dict | None = None):
        self.runs: dict = {}
        self._by_scene: dict = {}
        for run in (runs or {}).values():
            self._keep(run)

    def _keep(self, run: Run) -> tuple:
        self.runs.setdefault(run.key, run)
        self._by_scene.setdefault((run.condition, run.tag, run.kind, json.dumps(run.scene, sort_keys=True)), run.key)
        return run.key

    def add(self, condition: str, variant: str, fluence: float, scene: dict, what: str, *,
            validated: tuple | None = None, share: bool = False, kind: str = READING) -> tuple:
        """The key of the run of ``scene`` (added unless it exists).

        Parameters
        ----------
        scene : dict
            The run's (possibly partial) scene; validated here unless ``validated`` gives its
            resolved data and dimension already.
        what : str
            Names the run in error messages.
        share : bool
            Reuse an existing run of the same condition, fluence, resolved scene and kind.
        kind : str
            :data:`PREDICTION` or :data:`READING`.

        Raises
        ------
        StudyError
            An invalid scene, or a path taken by a run with a different scene.
        """
        data, dimension = validated or validated_scene(scene, what)
        run = Run(condition, variant, fluence, data, dimension, kind)
        if share:
            same = self._by_scene.get((condition, run.tag, kind, json.dumps(data, sort_keys=True)))
            if same is not None:
                return same
        previous = self.runs.get(run.key)
        if previous is not None and (previous.scene != data or previous.kind != kind):
            raise StudyError(f"{what}: run {run.path()} would have two different scenes; "
                             "give the dataset its own condition (datasets.options.<id>.scene)")
        return self._keep(run)


def validated_scene(scene: dict, what: str) -> tuple[dict, int | str]:
    """(resolved scene, domain dimension) of a partial scene; StudyError naming ``what`` if invalid."""
    try:
        resolved = Scene.from_dict(scene)
    except SceneError as exc:
        raise StudyError(f"{what}: invalid scene:\n" + "\n".join(exc.errors)) from None
    return resolved.data, resolved.domain.dimension


def dataset_scene(config: dict, card: Card, dataset: str) -> tuple[str, dict]:
    """(condition name, base scene) of a dataset: the one merge chain of every sub-study.

    ``config.scene`` <- the card's laser (wavelength, pulse duration and its definition, solid reflectivity, beam) <-
    the dataset's ``datasets.options.<id>.scene``. Variants or readings and fluences go on top.
    """
    options = config["datasets"].get("options") or {}
    own_scene = undot((options.get(dataset) or {}).get("scene") or {})
    laser = {"wavelength_nm": card.wavelength_nm, "pulse_duration_ns": card.pulse_duration_ns,
             "pulse_duration_definition": card.pulse_duration_definition}
    if card.solid_reflectivity is not None:
        laser["solid_reflectivity"] = card.solid_reflectivity
    laser.update(card.beam)
    base = merge(undot(config.get("scene") or {}), {"laser": laser})
    return condition_id(card, own_scene), merge(base, own_scene)


def variant_overrides(config: dict, variant: str, where: str) -> dict:
    """The scene overrides of ``variant`` (config ``variants``), for the config key ``where`` that names it; a
    StudyError naming the key and the variants there are when it is not one of them."""
    if variant not in config["variants"]:
        raise StudyError(f"{where} = {variant!r}: one of the config's variants ({', '.join(config['variants'])})")
    return undot(config["variants"][variant] or {})


def model_names(config: dict) -> dict:
    """Name -> (kind, scene overrides) of every variant (:data:`PREDICTION`) and reading (:data:`READING`)
    of a config; StudyError when a name is both."""
    variants, readings = config["variants"], config.get("readings") or {}
    both = sorted(set(variants) & set(readings))
    if both:
        raise StudyError(f"{', '.join(both)}: a name in both variants and readings")
    return {**{name: (PREDICTION, value or {}) for name, value in variants.items()},
            **{name: (READING, value or {}) for name, value in readings.items()}}


def _check_name(kind: str, name: str) -> None:
    if not isinstance(name, str) or not _NAME.match(name) or name == EVOLUTION and kind == "variant":
        raise StudyError(f"{kind} name {name!r}: letters, digits, _ and - only"
                         + (f" (and not {EVOLUTION!r}, which is reserved)" if kind == "variant" else ""))


#: scene keys the study sets for each run: from each dataset's card and fluence grid, the evolution,
#: speed/accuracy and stability sections
CARD_KEYS = ("laser.wavelength_nm", "laser.pulse_duration_ns")
FLUENCE_KEY = "laser.fluence_J_cm2"


def _check_study_owned_keys(config: dict) -> None:
    """Refuse scene overrides of keys the study sets per run (they would be silently replaced).

    ``scene`` and a reading may not set the laser's wavelength, pulse duration or fluence;
    a variant, a dataset's ``options.scene``, ``speed_accuracy`` scenes and ``stability`` sweep
    scenes may not set the fluence (each has its own fluence list).
    """
    sections = [("scene", config.get("scene"), (*CARD_KEYS, FLUENCE_KEY))]
    sections += [(f"readings.{name}", value, (*CARD_KEYS, FLUENCE_KEY))
                 for name, value in (config.get("readings") or {}).items()]
    sections += [(f"variants.{name}", value, (FLUENCE_KEY,)) for name, value in (config.get("variants") or {}).items()]
    sections += [(f"datasets.options.{name}.scene", (value or {}).get("scene"), (FLUENCE_KEY,))
                 for name, value in ((config.get("datasets") or {}).get("options") or {}).items()]
    speed = config.get("speed_accuracy") or {}
    sections += [("speed_accuracy.scene", speed.get("scene"), (FLUENCE_KEY,))]
    sections += [(f"speed_accuracy.scenes[{i}].scene", item.get("scene"), (FLUENCE_KEY,))
                 for i, item in enumerate(speed.get("scenes") or [])]
    sections += [(f"stability.sweeps[{i}].scene", sweep.get("scene"), (FLUENCE_KEY,))
                 for i, sweep in enumerate((config.get("stability") or {}).get("sweeps") or [])]
    errors = []
    for where, overrides, keys in sections:
        nested = undot(overrides or {})
        for key in keys:
            value = nested
            for part in key.split("."):
                value = value.get(part, _ABSENT) if isinstance(value, dict) else _ABSENT
            if value is not _ABSENT:
                who = ("each dataset's fluence grid (fluence_points, measured points) or the section's own "
                       "fluence list" if key == FLUENCE_KEY else "each dataset's card")
                errors.append(f"{where}.{key} = {json.dumps(value)}: set per run by the study from {who}; "
                              "remove it from the config")
    if errors:
        raise StudyError("\n".join(errors))


_ABSENT = object()


def _selected_ids(config: dict, cards: dict) -> list[str]:
    select = config["datasets"].get("select", "all")
    if select == "all":
        return list(cards)
    missing = [d for d in select if d not in cards]
    if missing:
        raise StudyError(f"datasets.select: no card for {', '.join(missing)} in {config['datasets_dir']} "
                         f"(cards: {', '.join(cards)})")
    return list(select)


def make_plan(config: dict, basedir: str | Path = ".") -> Plan:
    """Expand a (schema-validated) study config into runs and collection entries.

    Parameters
    ----------
    config : dict
        The study config (see ``workflow/schemas/config.schema.yaml``).
    basedir : path
        Directory that relative paths in the config (``datasets_dir``) start from.

    Raises
    ------
    StudyError
        Unknown dataset, variant or figure dataset; an invalid scene; two
        datasets whose runs would share a path with different scenes.
    DatasetError
        A malformed card or points file.
    """
    config = copy.deepcopy(config)
    _check_study_owned_keys(config)
    data_dir = Path(basedir) / config["datasets_dir"]
    all_cards = load_cards(data_dir)
    ids = _selected_ids(config, all_cards)
    cards = {i: all_cards[i] for i in ids}
    names = model_names(config)
    for name in names:
        _check_name("variant", name)
    options = config["datasets"].get("options") or {}
    unknown = [d for d in options if d not in all_cards]
    if unknown:
        raise StudyError(f"datasets.options: no card for {', '.join(unknown)}")
    n_default = config["fluence_points"]
    include_measured = config["include_measured_fluences"]

    runs = RunSet()
    entries, pairs, used_variants = [], [], []
    for dataset in ids:
        card = cards[dataset]
        opts = options.get(dataset) or {}
        condition, base = dataset_scene(config, card, dataset)
        points = card.points()
        grid = fluence_grid(card, opts.get("fluence_points", n_default),
                            points["fluence_J_cm2"].tolist(), include_measured)
        for variant in opts.get("variants", ["full", *(config.get("readings") or {})]):
            if variant not in names:
                raise StudyError(f"datasets.options.{dataset}.variants: unknown variant or reading {variant!r} "
                                 f"(variants and readings: {', '.join(names)})")
            if variant not in used_variants:
                used_variants.append(variant)
            pairs.append((dataset, variant))
            kind, overrides = names[variant]
            scene_v = merge(base, undot(overrides))
            for fluence in grid:
                scene = merge(scene_v, {"laser": {"fluence_J_cm2": fluence}})
                key = runs.add(condition, variant, fluence, scene,
                               f"dataset {dataset}, variant {variant}, {fluence:g} J/cm2", kind=kind)
                entries.append({"dataset": dataset, "variant": variant, "fluence": fluence, "run": key})

    evo_cfg = config["evolution"]
    evo_laser = {"wavelength_nm": evo_cfg["wavelength_nm"], "pulse_duration_ns": evo_cfg["pulse_duration_ns"],
                 "fluence_J_cm2": simulated_fluence(evo_cfg["fluence_J_cm2"])}
    evo_res = undot(evo_cfg.get("resolution") or {})
    evo_scene = merge(merge(merge(undot(config.get("scene") or {}), evo_res), undot(evo_cfg.get("scene") or {})),
                       {"laser": evo_laser,
                        "output": {"snapshot_times_ns": list(evo_cfg["snapshot_times_ns"]),
                                   "probe_depths_um": list(evo_cfg["probe_depths_um"])}})
    evo_condition = f"{_number_tag(evo_laser['wavelength_nm'])}nm_{_number_tag(evo_laser['pulse_duration_ns'])}ns"
    evo_key = runs.add(evo_condition, EVOLUTION, evo_laser["fluence_J_cm2"], evo_scene, "evolution (Figs 5-6)")

    figures = []
    for figure in config.get("depth_figures") or []:
        _check_name("figure", figure["name"])
        missing = [d for d in figure["datasets"] if d not in cards]
        if missing:
            raise StudyError(f"depth_figures {figure['name']}: datasets not in the study: {', '.join(missing)}")
        figures.append({"name": figure["name"], "datasets": list(figure["datasets"]),
                        "title": figure.get("title") or ""})
    names = [f["name"] for f in figures]
    if len(set(names)) != len(names):
        raise StudyError(f"depth_figures: duplicate names in {names}")
    return Plan(config["study"], cards, runs.runs, entries, pairs, used_variants, runs.runs[evo_key], figures,
                config)
