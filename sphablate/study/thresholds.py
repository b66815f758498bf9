"""The model's onsets against the measured ones of the threshold cards (``snakemake thresholds``; docs/workflow.md,
"Threshold cards").

Every ``kind: threshold`` card of ``datasets_dir`` (or those the ``thresholds:`` section's ``datasets`` lists) gets
one job: the card's scene (:func:`sphablate.study.plan.dataset_scene`, the one merge chain of every sub-study, under
the section's ``variant``) is handed to :func:`sphablate.onset.find_onset`, and the result is written to
``results/<study>/thresholds/<card>.nc`` (:func:`onset_dataset`). :func:`collect_thresholds` gathers them into
``thresholds.nc`` on ``dataset``; :func:`threshold_metrics` makes their rows of ``metrics.csv``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from sphablate.datasets import THRESHOLD, load_cards
from sphablate.io import provenance_attrs
from sphablate.onset import FOUND
from sphablate.schema import merge

from .plan import _selected_ids, dataset_scene, variant_overrides

__all__ = ["THRESHOLD_COLUMNS", "collect_thresholds", "onset_dataset", "onset_search", "threshold_cards",
           "threshold_metrics"]

#: the columns of a threshold card's row of metrics.csv, after dataset, variant, geometry, n_points and status
THRESHOLD_COLUMNS = ("quantity", "onset_model_J_cm2", "onset_model_error_J_cm2", "onset_model_spacing_um",
                     "onset_measured_J_cm2", "onset_measured_low_J_cm2", "onset_measured_high_J_cm2",
                     "onset_bias_J_cm2", "onset_inside_measured")


def threshold_cards(config: dict, basedir: str | Path = ".") -> dict:
    """Id -> :class:`~sphablate.threshold_cards.ThresholdCard` of the study: the threshold cards of ``datasets_dir``
    the ``thresholds:`` section selects; {} without the section."""
    section = config.get("thresholds")
    if not section:
        return {}
    cards = load_cards(Path(basedir) / config["datasets_dir"], kind=THRESHOLD)
    ids = _selected_ids({"datasets": {"select": section["datasets"]}, "datasets_dir": config["datasets_dir"]}, cards)
    return {card_id: cards[card_id] for card_id in ids}


def onset_search(config: dict, card) -> dict:
    """The arguments of :func:`sphablate.onset.find_onset` for ``card`` (everything an onset job computes, so also
    its identity): ``scene``, the card's laser in the study's scene (:func:`~sphablate.study.plan.dataset_scene`)
    under the section's variant, the card's quantity, detection depth and search range, and the section's
    resolution."""
    from sphablate.scene import Scene

    overrides = variant_overrides(config, config["thresholds"]["variant"], "thresholds.variant")
    _, base = dataset_scene(config, card, card.id)
    return {"scene": Scene.from_dict(merge(base, overrides)), "quantity": card.quantity,
            "detection_depth_um": card.detection_depth_um, "search_range": card.search_range,
            "relative_resolution": config["thresholds"]["relative_resolution"]}


def onset_dataset(config: dict, card, progress=None, log=None) -> xr.Dataset:
    """One card's model onset (:func:`sphablate.onset.find_onset` of :func:`onset_search`) beside its measured onset,
    as a Dataset: scalars ``onset_model`` (with ``onset_model_low``/``_high``, its final bracket, and
    ``onset_discretisation_error``), ``onset_spacing``, ``onset_converged``, ``measured_onset`` (with
    ``_low``/``_high``), the refinement on ``refinement`` and the decisions, status, scene and provenance as
    attributes."""
    from sphablate.onset import find_onset
    from sphablate.solver.output import _var

    search = onset_search(config, card)
    onset = find_onset(**search, progress=progress, log=log)
    centre, low, high = card.measured
    fluence = "J/cm2"
    data = {
        "onset_model": _var((), onset.fluence_J_cm2, fluence, f"model {card.quantity}: peak fluence, the geometric "
                            "centre of the final bisection bracket at the finest spacing (NaN: none in the range)"),
        "onset_model_low": _var((), onset.bracket_J_cm2[0], fluence, "highest peak fluence of the final bracket "
                                "without the onset"),
        "onset_model_high": _var((), onset.bracket_J_cm2[1], fluence, "lowest peak fluence of the final bracket with "
                                 "the onset"),
        "onset_discretisation_error": _var((), onset.discretisation_error_J_cm2, fluence, "discretisation error of "
                                           "the model onset: grid convergence index of its finest three spacings"),
        "onset_spacing": _var((), onset.spacing_um * 1e-6, "m", "particle spacing of the model onset (the finest "
                              "of the refinement)"),
        "onset_converged": _var((), np.int8(onset.converged), "1", "1: the onsets of the finest three spacings "
                                "passed sphablate.prediction.check_refinement"),
        "measured_onset": _var((), centre, fluence, f"measured {card.quantity} (a stated value, or a bracket's "
                               "geometric centre)"),
        "measured_onset_low": _var((), low, fluence, "measured onset minus its stated uncertainty, or the bracket's "
                                   "low end"),
        "measured_onset_high": _var((), high, fluence, "measured onset plus its stated uncertainty, or the bracket's "
                                    "high end"),
        "refinement_spacing": _var(("refinement",), np.asarray(onset.spacings_um, float) * 1e-6, "m",
                                   "particle spacing of each refinement step"),
        "refinement_onset": _var(("refinement",), np.asarray(onset.onsets_J_cm2, float), fluence,
                                 "model onset at each refinement step"),
    }
    attrs = {"title": f"sphablate model onset for threshold card {card.id}", "dataset": card.id,
             "quantity": card.quantity, "status": onset.status, "n_runs": onset.n_runs,
             "synthetic": int(card.synthetic), "citation": card.data["citation"],
             "detection_depth_nm": card.data["detection_depth_nm"] or math.nan,
             "wavelength_nm": card.wavelength_nm, "pulse_duration_ns": card.pulse_duration_ns,
             "variant": config["thresholds"]["variant"], "reasons": "\n".join(onset.reasons),
             "scene": search["scene"].to_yaml(),
             **provenance_attrs(f"sphablate.study.thresholds.onset_dataset of card {card.id}")}
    coords = {"refinement": ("refinement", np.arange(len(onset.spacings_um)),
                             {"long_name": "refinement step (0: coarsest spacing)", "units": "1"})}
    return xr.Dataset(data, coords=coords, attrs=attrs)


#: the scalars of a card's onset file that thresholds.nc gathers on ``dataset``
_SCALARS = ("onset_model", "onset_model_low", "onset_model_high", "onset_discretisation_error", "onset_spacing",
            "onset_converged", "measured_onset", "measured_onset_low", "measured_onset_high")


def collect_thresholds(study: str, card_files: dict) -> xr.Dataset:
    """``thresholds.nc``: the scalars of every card's onset file (id -> path) on ``dataset``, with its quantity,
    status, laser and whether it is synthetic."""
    ids = list(card_files)
    values = {name: np.full(len(ids), np.nan) for name in _SCALARS}
    labels = {name: [""] * len(ids) for name in ("quantity", "status", "variant")}
    laser = {"wavelength_nm": np.full(len(ids), np.nan), "pulse_duration_ns": np.full(len(ids), np.nan)}
    synthetic = np.zeros(len(ids), np.int8)
    attrs = {}
    for i, card_id in enumerate(ids):
        with xr.open_dataset(card_files[card_id]) as ds:
            for name in _SCALARS:
                values[name][i] = float(ds[name])
                attrs.setdefault(name, dict(ds[name].attrs))
            for name in labels:
                labels[name][i] = str(ds.attrs[name])
            synthetic[i] = int(ds.attrs["synthetic"])
            for name in laser:
                laser[name][i] = float(ds.attrs[name])
    data = {name: ("dataset", values[name], attrs.get(name, {})) for name in _SCALARS}
    data["onset_converged"] = ("dataset", values["onset_converged"].astype(np.int8), attrs.get("onset_converged", {}))
    data.update({
        "quantity": ("dataset", np.array(labels["quantity"], str), {"long_name": "what the card measured: "
                                                                    "phase_explosion_onset | ablation_threshold"}),
        "status": ("dataset", np.array(labels["status"], str), {"long_name": "found | above search range | below "
                                                                "search range"}),
        "variant": ("dataset", np.array(labels["variant"], str), {"long_name": "model variant the onset is of"}),
        "synthetic": ("dataset", synthetic, {"units": "1", "long_name": "1: a synthetic test card, not a "
                                                                        "measurement"}),
    })
    coords = {"dataset": ("dataset", ids, {"long_name": "threshold card id"}),
              "wavelength_nm": ("dataset", laser["wavelength_nm"], {"units": "nm", "long_name": "laser wavelength"}),
              "pulse_duration_ns": ("dataset", laser["pulse_duration_ns"],
                                    {"units": "ns", "long_name": "pulse duration"})}
    return xr.Dataset(data, coords=coords, attrs={
        "title": f"sphablate study {study}: model onsets against the threshold cards' measured onsets",
        "study": study, **provenance_attrs(f"sphablate.study.thresholds.collect_thresholds of study {study}")})


def threshold_metrics(thresholds: xr.Dataset) -> pd.DataFrame:
    """The rows of ``metrics.csv`` of the threshold cards: ``dataset, variant, geometry`` (column), ``n_points`` (1),
    ``status`` (ok, or why no onset was compared), then :data:`THRESHOLD_COLUMNS`: the model onset with its
    discretisation error and spacing [um], the measured one (centre, low, high), the bias (model - measured centre)
    and whether the model lies inside the measured range (1/0; NaN without a model onset)."""
    rows = []
    for card_id in thresholds["dataset"].values:
        card = thresholds.sel(dataset=card_id)
        model = float(card["onset_model"])
        low, high = float(card["measured_onset_low"]), float(card["measured_onset_high"])
        status = str(card["status"].values)
        found = status == FOUND
        rows.append({
            "dataset": str(card_id), "variant": str(card["variant"].values), "geometry": "prediction: column",
            "n_points": 1,
            "status": ("ok" if found else f"no model onset: {status}") + (" (synthetic card)" if
                                                                          int(card["synthetic"]) else ""),
            "quantity": str(card["quantity"].values), "onset_model_J_cm2": model,
            "onset_model_error_J_cm2": float(card["onset_discretisation_error"]),
            "onset_model_spacing_um": float(card["onset_spacing"]) * 1e6,
            "onset_measured_J_cm2": float(card["measured_onset"]), "onset_measured_low_J_cm2": low,
            "onset_measured_high_J_cm2": high,
            "onset_bias_J_cm2": model - float(card["measured_onset"]) if found else math.nan,
            "onset_inside_measured": float(low <= model <= high) if found else math.nan,
        })
    return pd.DataFrame(rows)
