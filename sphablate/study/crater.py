"""Craters of a round spot per dataset (``snakemake crater``; docs/solver.md, "Round spots").

The cards of the paper's datasets do not state the experiments' spot sizes, so the ``crater:``
section states the spot the study assumes (``spot_radius_um``, a 1/e^2 radius, and the fluence
convention): the study's fluences of each dataset are then the peak (or average) fluences of that
Gaussian spot. A dataset whose card gives its own ``beam`` keeps it. :func:`make_crater_plan`
expands the section into runs (variant ``crater``), simulated by the simulate jobs like any other;
:func:`collect_craters` gathers their profiles into ``results/<study>/craters.nc``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from sphablate.datasets import load_cards
from sphablate.schema import merge

from .plan import Plan, RunSet, _selected_ids, dataset_scene, fluence_grid, make_plan

__all__ = ["CRATER_VARIANT", "collect_craters", "make_crater_plan"]

CRATER_VARIANT = "crater"
def make_crater_plan(config: dict, plan: Plan | None = None, basedir: str | Path = ".") -> Plan | None:
    """Expand the ``crater:`` section into a :class:`Plan` (None without the section).

    Settings (defaults in the config schema; the config completed by :func:`sphablate.study.config.load_config`):
    ``spot_radius_um`` and ``fluence_convention`` of the
    assumed Gaussian spot, ``fluences_per_dataset`` evenly over each card's range, ``datasets``
    (``all`` or ids), ``radii`` (points of the common radius grid, 0 ... 1.5 w, of ``craters.nc``).
    Entries hold ``dataset``, ``fluence`` and ``run``.
    """
    section = config.get("crater")
    if not section:
        return None
    settings = section
    plan = plan or make_plan(config, basedir)
    # chosen among every card of datasets_dir (as the ablation study does), so a study that selects
    # fewer datasets can still run the crater section it inherits
    cards = load_cards(Path(basedir) / config["datasets_dir"])
    ids = _selected_ids({"datasets": {"select": settings["datasets"]}, "datasets_dir": config["datasets_dir"]}, cards)
    runs, entries = RunSet(), []
    for dataset in ids:
        card = cards[dataset]
        condition, base = dataset_scene(config, card, dataset)
        spot = card.beam or {"spatial_profile": "gaussian", "spot_radius_um": float(settings["spot_radius_um"]),
                             "fluence_convention": settings["fluence_convention"]}
        box = spot_box(base, spot)
        for fluence in fluence_grid(card, int(settings["fluences_per_dataset"]), include_measured=False):
            scene = merge(merge(base, box), {"laser": {**spot, "fluence_J_cm2": fluence}})
            key = runs.add(condition, CRATER_VARIANT, fluence, scene, f"crater of {dataset} at {fluence:g} J/cm2")
            entries.append({"dataset": dataset, "fluence": fluence, "run": key})
    return Plan(plan.study, {d: cards[d] for d in ids}, runs.runs, entries, [], [CRATER_VARIANT],
                plan.evolution, [], {**config, "crater": settings})


def spot_box(base: dict, spot: dict) -> dict:
    """The domain update that makes a scene's 3D box 4 spot radii wide (2 w from the axis to the sink layers), so
    that a crater simulated in 3D sees the whole spot; the depth stays. Nothing for a flat beam."""
    from sphablate.scene import Scene

    if spot.get("spatial_profile", "flat") == "flat":
        return {}
    resolved = Scene.from_dict(merge(base, {"laser": spot})).resolved()[0]
    dx, layers = resolved.domain.spacing_um, resolved.domain.boundary_layers
    side = round(2 * (math.ceil(2.0 * spot["spot_radius_um"] / dx - 1e-9) + layers) * dx, 6)
    return {"domain": {"dimension": "auto" if base.get("domain", {}).get("dimension") == "auto" else 3,
                       "size_um": [side, side, resolved.domain.size_um[-1]]}}


def collect_craters(plan: Plan, run_files: dict):
    """``craters.nc``: on (dataset, fluence, radius) the depth profile interpolated onto 0 ... 1.5 w, on
    (dataset, fluence) the central depth, volume, diameter and the crater model each run used."""
    import xarray as xr

    from sphablate.io import provenance_attrs

    settings = plan.config["crater"]
    ids = list(plan.cards)
    fluences = sorted({e["fluence"] for e in plan.entries})
    radius = np.linspace(0.0, 1.5 * settings["spot_radius_um"] * 1e-6, int(settings["radii"]))
    shape = (len(ids), len(fluences))
    profile = np.full(shape + (radius.size,), np.nan)
    scalars = {name: np.full(shape, np.nan) for name in ("ablation_depth", "crater_volume", "crater_diameter")}
    model = np.full(shape, "", dtype=object)
    for entry in plan.entries:
        i, k = ids.index(entry["dataset"]), fluences.index(entry["fluence"])
        with xr.open_dataset(run_files[entry["run"]]) as ds:
            r, d = ds["radius"].values, ds["crater_depth"].values
            profile[i, k] = np.interp(radius, r, d, right=np.nan)
            for name in scalars:
                scalars[name][i, k] = float(ds[name])
            model[i, k] = ds.attrs["crater_model"]
    data = {
        "crater_depth": (("dataset", "fluence", "radius"), profile,
                         {"units": "m", "long_name": "ablation depth at the radius"}),
        "ablation_depth": (("dataset", "fluence"), scalars["ablation_depth"],
                           {"units": "m", "long_name": "ablation depth on the beam axis"}),
        "crater_volume": (("dataset", "fluence"), scalars["crater_volume"],
                          {"units": "m3", "long_name": "ablated volume of the crater"}),
        "crater_diameter": (("dataset", "fluence"), scalars["crater_diameter"],
                            {"units": "m", "long_name": "crater diameter at output.crater_depth_threshold_um"}),
        "crater_model": (("dataset", "fluence"), model.astype(str),
                         {"long_name": "how the crater was simulated (independent 1D columns or 3D)"}),
    }
    coords = {"dataset": ("dataset", ids, {"long_name": "dataset id"}),
              "fluence": ("fluence", np.asarray(fluences, float),
                          {"units": "J/cm2", "long_name": f"{settings['fluence_convention']} fluence of the spot"}),
              "radius": ("radius", radius, {"units": "m", "long_name": "distance from the beam axis"})}
    attrs = {"title": f"sphablate craters of study {plan.study}",
             "spot": (f"gaussian, 1/e^2 radius {settings['spot_radius_um']:g} um, "
                      f"{settings['fluence_convention']} fluence convention (assumed: the cards state no spot)"),
             **provenance_attrs("sphablate.study.crater.collect_craters")}
    return xr.Dataset(data, coords=coords, attrs=attrs)
