"""Collection of a study's runs: the depth cube ``depths.nc`` and the metrics table.

The workflow's ``depths`` and ``metrics`` rules (``workflow/rules/collect.smk``) call
:func:`collect_depths` and :func:`study_metrics`; :func:`depth_cube` builds the cube from
the runs' scalars, so it can be tested without run files.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import xarray as xr

from sphablate.analysis.metrics import metrics_table
from sphablate.io import provenance_attrs
from sphablate.physics.pulse_duration import pulse_window_s
from sphablate.scene import Scene

from .plan import Plan, model_names, simulated_fluence

__all__ = ["COLLECTED", "RUN_ATTRIBUTES", "collect_depths", "depth_cube", "geometry_label", "read_runs",
           "study_metrics"]

#: run-file scalar -> (depths.nc name, factor, units, long name)
COLLECTED = {
    "ablation_depth": ("ablation_depth", 1e6, "um", "ablation depth on the beam axis at the end of the run"),
    "depth_phase_explosion": ("depth_phase_explosion", 1e6, "um", "part of the depth removed by phase explosion"),
    "depth_evaporation": ("depth_evaporation", 1e6, "um", "part of the depth removed by evaporation"),
    "peak_surface_temperature": ("peak_surface_temperature", 1.0, "K", "highest surface temperature on the beam axis"),
    "energy_balance_error": ("energy_balance_error", 1.0, "1", "relative error of the run's energy audit"),
    # runs with physics.plume_shielding only (NaN in the others, and where shielding never began)
    "shielding_onset_time": ("shielding_onset_time", 1e9, "ns", "time the plume's transmission on the beam axis "
                             "first falls below 0.99"),
    "shielding_onset_intensity": ("shielding_onset_intensity", 1.0, "W m-2", "incident intensity when the "
                                  "plume's transmission on the beam axis first falls below 0.99"),
    # predictions only (NaN for readings, which are run at their own spacing as given)
    "discretisation_error": ("discretisation_error", 1e6, "um", "discretisation error of the predicted depth: the "
                             "grid convergence index of its finest three spacings (NaN: a reading, not estimated)"),
    "prediction_converged": ("converged", 1.0, "1", "1: the prediction's order of convergence is "
                             "established and its error within numerics.depth_tolerance; 0: not; NaN: a reading"),
}


#: run-file attribute -> (units, long name) in depths.nc
RUN_ATTRIBUTES = {
    "spacing_um_simulated": ("um", "particle spacing of the run (a prediction: its finest, converged spacing)"),
    "wall_time_s": ("s", "solver wall time of the run"),
    "n_steps": ("1", "time steps of the run"),
    "depth_limited_by_box": ("1", "1: the removal front reached the bottom of the box, the depth is a lower bound"),
}
RUN_VALUES = (*COLLECTED, *RUN_ATTRIBUTES)


def _run_value(ds: xr.Dataset, name: str) -> float:
    if name in RUN_ATTRIBUTES:
        return float(ds.attrs[name])
    return float(ds[name].values) if name in ds else math.nan


def read_runs(plan: Plan, run_files: dict[tuple, str | Path]) -> dict[tuple, dict[str, float]]:
    """The collected scalars (:data:`COLLECTED`, ``wall_time_s``, ``n_steps``) of every run the plan's
    entries use, by run key.

    Raises
    ------
    ValueError
        A run file whose scene differs from the plan's (a stale or foreign file).
    """
    values = {}
    for key in dict.fromkeys(entry["run"] for entry in plan.entries):
        path = run_files[key]
        with xr.open_dataset(path) as ds:
            # a prediction stores the scene it was asked for beside the scene of its finest run
            stored = Scene.from_dict(_yaml_scene(ds.attrs.get("prediction_scene", ds.attrs["scene"]))).data
            if stored != plan.runs[key].scene:
                raise ValueError(f"{path}: its scene differs from the study's (stale file?)")
            values[key] = {name: _run_value(ds, name) for name in RUN_VALUES}
            values[key]["geometry"] = ds.attrs.get("prediction_geometry", geometry_label(ds))
    return values


def geometry_label(run: xr.Dataset) -> str:
    """What a reading's run simulated, in words: e.g. ``3D box 4.8 x 4.8 x 10.4 um at 0.2 um, 300 K sides``."""
    domain = _yaml_scene(run.attrs["scene"])["domain"]
    size = " x ".join(f"{x:g}" for x in domain["size_um"])
    sides = ", 300 K sides and bottom" if run.attrs.get("dimension_simulated", 1) > 1 else ", 300 K bottom"
    dimension = run.attrs.get("dimension_simulated", domain["dimension"])
    return f"{dimension}D box {size} um at {domain['spacing_um']:g} um{sides}"


def card_lasers(cards) -> dict:
    """The lasers of dataset cards as coordinates on ``dataset`` (name -> (dims, values, attrs)): wavelength, the
    pulse duration as stated, its definition and the Eq. 12 window the cards' predictions run."""
    return {
        "wavelength_nm": ("dataset", [c.wavelength_nm for c in cards],
                          {"units": "nm", "long_name": "laser wavelength"}),
        "pulse_duration_ns": ("dataset", [c.pulse_duration_ns for c in cards], {
            "units": "ns", "long_name": "pulse duration as the card states it (pulse_duration_definition)"}),
        "pulse_duration_definition": ("dataset", [c.pulse_duration_definition for c in cards], {
            "long_name": "what pulse_duration_ns is: fwhm (the Eq. 12 profile's full width at half maximum) or "
                         "window (the Eq. 12 window, the paper's reading)"}),
        "pulse_window_ns": ("dataset", [pulse_window_s(c.pulse_duration_ns, c.pulse_duration_definition) * 1e9
                                        for c in cards], {
            "units": "ns", "long_name": "Eq. 12 window of the card's pulse, the one its predictions run"}),
    }


def collect_depths(plan: Plan, run_files: dict[tuple, str | Path]) -> xr.Dataset:
    """Gather the runs of a study into one Dataset on (dataset, variant, fluence).

    :func:`read_runs` then :func:`depth_cube`; ``run_files`` maps each run key
    (condition, variant, tag) the plan's entries use to its netCDF path.
    """
    return depth_cube(plan, read_runs(plan, run_files))


def depth_cube(plan: Plan, run_values: dict[tuple, dict[str, float]]) -> xr.Dataset:
    """The depth cube of a study from the scalars of its runs (:func:`read_runs`).

    Returns
    -------
    xarray.Dataset
        ``ablation_depth``, ``depth_phase_explosion``, ``depth_evaporation`` [um],
        ``peak_surface_temperature`` [K], ``wall_time_s`` [s], ``n_steps``,
        ``energy_balance_error`` and ``depth_limited_by_box`` on (dataset, variant, fluence),
        ``shielding_onset_time`` [ns] and ``shielding_onset_intensity`` [W m-2] (runs with plume
        shielding) -- NaN where a combination was not simulated; ``run`` (the run file, relative path);
        the measured points ``measured_fluence`` [J/cm2], ``measured_run_fluence`` (the
        fluence of the run each is compared with, :func:`simulated_fluence`), ``measured_depth``
        and ``measured_depth_err`` [um] on (dataset, point) -- NaN padded -- with
        ``points_status`` and the laser of each dataset.
    """
    datasets = list(plan.cards)
    variants = list(plan.variants)
    fluences = sorted({e["fluence"] for e in plan.entries})
    shape = (len(datasets), len(variants), len(fluences))
    values = {name: np.full(shape, np.nan) for name in RUN_VALUES}
    run_label = np.full(shape, "", dtype=object)
    geometry = np.full(shape, "", dtype=object)
    kinds = [""] * len(variants)
    for entry in plan.entries:
        key = entry["run"]
        i, j = datasets.index(entry["dataset"]), variants.index(entry["variant"])
        k = fluences.index(entry["fluence"])
        for name in RUN_VALUES:
            values[name][i, j, k] = run_values[key].get(name, math.nan)
        run_label[i, j, k] = plan.runs[key].path(f"results/{plan.study}")
        geometry[i, j, k] = run_values[key].get("geometry", "")
        kinds[j] = plan.runs[key].kind
    dims = ("dataset", "variant", "fluence")
    data = {}
    for name, (new, factor, units, long_name) in COLLECTED.items():
        data[new] = (dims, values[name] * factor, {"units": units, "long_name": long_name})
    for name, (units, long_name) in RUN_ATTRIBUTES.items():
        data[name] = (dims, values[name], {"units": units, "long_name": long_name})
    data["run"] = (dims, run_label.astype(str), {"long_name": "run file (relative to the workflow directory)"})
    data["geometry"] = (dims, geometry.astype(str), {"long_name": "what was simulated: a prediction's geometry "
                        "(column: a 1D column without side walls) or a reading's box"})

    points = {d: plan.cards[d].points() for d in datasets}
    n_point = max([len(p) for p in points.values()] + [0])
    mp = {name: np.full((len(datasets), n_point), np.nan)
          for name in ("fluence_J_cm2", "depth_um", "depth_err_um")}
    for i, d in enumerate(datasets):
        for name in mp:
            mp[name][i, :len(points[d])] = points[d][name].to_numpy()
    data["measured_fluence"] = (("dataset", "point"), mp["fluence_J_cm2"],
                                {"units": "J/cm2", "long_name": "fluence of a measured point"})
    data["measured_depth"] = (("dataset", "point"), mp["depth_um"],
                              {"units": "um", "long_name": "measured ablation depth (from the dataset's points file)"})
    data["measured_depth_err"] = (("dataset", "point"), mp["depth_err_um"],
                                  {"units": "um", "long_name": "uncertainty of the measured depth (NaN: not given)"})
    simulated = set(fluences)
    run_fluence = np.array(
        [
            [simulated_fluence(f) if np.isfinite(f) and simulated_fluence(f) in simulated else np.nan for f in row]
            for row in mp["fluence_J_cm2"]
        ]
    ).reshape(mp["fluence_J_cm2"].shape)
    data["measured_run_fluence"] = (("dataset", "point"), run_fluence,
                                    {"units": "J/cm2", "long_name": "fluence of the run a measured point is compared "
                                     "with (sphablate.study.simulated_fluence); NaN: no run at it"})
    cards = [plan.cards[d] for d in datasets]
    data["points_status"] = (
        "dataset",
        np.array([c.points_status for c in cards], dtype=str),
        {"long_name": "state of the measured points: awaiting digitisation | digitised | synthetic"},
    )
    data["n_measured_points"] = ("dataset", np.array([len(points[d]) for d in datasets]),
                                 {"units": "1", "long_name": "number of measured points"})
    coords = {
        "dataset": ("dataset", datasets, {"long_name": "dataset id (the card file name in datasets_dir)"}),
        "variant": ("variant", variants, {"long_name": "model variant (config variants) or reading (config readings)"}),
        "variant_kind": ("variant", kinds, {"long_name": "prediction (sphablate predict: converged, the prediction's "
                         "geometry) or reading (the scene run as given)"}),
        "fluence": ("fluence", np.asarray(fluences, dtype=float), {"units": "J/cm2", "long_name": "laser fluence"}),
        **card_lasers(cards),
        "title": ("dataset", [c.title for c in cards], {"long_name": "title of the dataset (its card)"}),
    }
    attrs = {
        "title": f"sphablate study {plan.study}: ablation depth against fluence",
        "study": plan.study,
        "variants": "; ".join(f"{v}: {model_names(plan.config)[v][1]}" for v in variants),
        "note": "NaN where a (dataset, variant, fluence) combination was not simulated; measured "
                "points are padded with NaN along 'point'. Depths are in um. Open with "
                "sphablate.io.load_dataset (or xr.load_dataset(...).set_xindex('dataset_label'))",
        **provenance_attrs(f"sphablate.study.collect of the runs of study {plan.study}"),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _yaml_scene(text: str) -> Any:
    from sphablate.scene import load_yaml

    return load_yaml(text)


def study_metrics(depths: xr.Dataset, plan: Plan, uncertainty: xr.Dataset | None = None,
                  thresholds: xr.Dataset | None = None) -> pd.DataFrame:
    """metrics.csv of a study: :func:`sphablate.analysis.metrics.metrics_table` over the plan's
    (dataset, variant) pairs (with the band scores when ``uncertainty`` is given), then with ``thresholds``
    (``thresholds.nc``) one row per threshold card (:func:`sphablate.study.thresholds.threshold_metrics`: its
    columns :data:`~sphablate.study.thresholds.THRESHOLD_COLUMNS`, empty on the depth rows)."""
    table = metrics_table(depths, plan.pairs, uncertainty)
    if thresholds is None:
        return table
    from .thresholds import threshold_metrics

    return pd.concat([table, threshold_metrics(thresholds)], ignore_index=True)
