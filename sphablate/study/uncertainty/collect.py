"""The part files into ``uncertainty.nc`` (bands, Sobol' indices), the claims across the band and the report's
tables."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np

from ..collect import card_lasers
from ..plan import simulated_fluence
from .inputs import resolved_value
from .jobs import RUN_OUTPUTS
from .plan import BAND, SALTELLI, UncertaintyPlan, job_params

#: the quantiles of the band [1]
QUANTILES = (0.05, 0.5, 0.95)



def _fluence_bands(fluences: list, n_bands: int) -> list[list[float]]:
    """The dataset's fluences split into ``n_bands`` contiguous groups of (nearly) equal size."""
    n_bands = max(1, min(int(n_bands), len(fluences)))
    return [list(part) for part in np.array_split(np.asarray(fluences, float), n_bands)]


BAND_NAMES = {1: ["all"], 2: ["low", "high"], 3: ["low", "mid", "high"]}


def collect_uncertainty(plan: UncertaintyPlan, parts: dict, predictions: dict | None = None):
    """``uncertainty.nc`` from the jobs' part Datasets (job -> Dataset or path) and, by run key, the nominal
    predictions' files (their discretisation errors; needed with a ``reference_variant``).

    Raises
    ------
    ValueError
        A part file made for other samples, fluences or inputs (a stale file); a reference variant without the
        predictions.
    """
    import xarray as xr

    from sphablate.analysis.sensitivity import sobol_indices
    from sphablate.io import provenance_attrs

    datasets = [d for cond in plan.conditions.values() for d in cond.datasets]
    fluences = sorted({f for cond in plan.conditions.values() for f in cond.fluences})
    n_s, n_d, n_f = len(plan.design), len(datasets), len(fluences)
    cube = {name: np.full((n_s, n_d, n_f), np.nan) for name in RUN_OUTPUTS}
    reference = np.full((n_s, n_d, n_f), np.nan)
    spacing, spacing_reference = np.full((n_d, n_f), np.nan), np.full((n_d, n_f), np.nan)
    for job in plan.jobs:
        part = parts[job]
        part = xr.load_dataset(part) if isinstance(part, (str, Path)) else part
        if part.attrs.get("params") != job_params(plan, job):
            raise ValueError(f"{job.path('results/' + plan.study)}: made for other samples, fluences or inputs "
                             "(stale file?)")
        cond = plan.job_condition(job)
        rows = list(job.samples)
        k = fluences.index(job.fluence)
        for dataset in cond.datasets:
            if job.fluence not in cond.dataset_fluences[dataset]:
                continue
            j = datasets.index(dataset)
            if job.reference:
                reference[rows, j, k] = part["ablation_depth"].values[:, 0]
            else:
                for name in RUN_OUTPUTS:
                    cube[name][rows, j, k] = part[name].values[:, 0]
            (spacing_reference if job.reference else spacing)[j, k] = float(part["spacing"].values[0]) * 1e6
    dims = ("sample", "dataset", "fluence")
    data = {name: (dims, cube[name], {"units": u, "long_name": ln}) for name, (u, ln) in RUN_OUTPUTS.items()}
    if predictions is not None:
        data |= _discretisation_errors(plan, predictions, datasets, fluences)
    if plan.reference:
        if predictions is None:
            raise ValueError(f"uncertainty.reference_variant = {plan.reference!r}: the nominal predictions' files "
                             "are needed (their discretisation errors decide C9 across the band)")
        data["ablation_depth_reference"] = (dims, reference, {
            "units": "um", "long_name": f"ablation depth of the reference variant {plan.reference} with the "
            "sample's inputs (nominal and band rows; NaN: not run)"})
        data["spacing_reference"] = (("dataset", "fluence"), spacing_reference, {
            "units": "um", "long_name": "particle spacing of the reference runs: its nominal prediction's"})

    band = plan.design == BAND
    depth = cube["ablation_depth"]
    data["ablation_depth_quantile"] = (
        ("quantile", "dataset", "fluence"), np.quantile(depth[band], QUANTILES, axis=0),
        {"units": "um", "long_name": "quantiles of the ablation depth over the band samples (input uncertainty)"})
    data["ablation_depth_nominal"] = (("dataset", "fluence"), depth[0],
                                      {"units": "um", "long_name": "ablation depth of the nominal inputs "
                                       "(the prediction's run at its converged spacing)"})
    data["spacing"] = (("dataset", "fluence"), spacing,
                       {"units": "um", "long_name": "particle spacing of every sample: the nominal prediction's"})
    data["ablation_depth_band_std"] = (("dataset", "fluence"), np.std(depth[band], axis=0, ddof=1),
                                       {"units": "um", "long_name": "standard deviation of the depth over the "
                                        "band samples"})

    n_inputs = len(plan.inputs)
    saltelli = plan.design == SALTELLI
    conf = float(plan.section["conf_level"])
    seed = int(plan.section["seed"])
    sobol = {key: np.full((n_d, n_f, n_inputs), np.nan) for key in ("S1", "S1_conf", "ST", "ST_conf")}
    names = BAND_NAMES.get(int(plan.section["fluence_bands"]))
    n_bands = len(names) if names else int(plan.section["fluence_bands"])
    names = names or [f"band{b + 1}" for b in range(n_bands)]
    sobol_band = {key: np.full((n_d, n_bands, n_inputs), np.nan) for key in sobol}
    band_edges = np.full((n_d, n_bands, 2), np.nan)
    for j, dataset in enumerate(datasets):
        grid = plan.dataset_condition(dataset).dataset_fluences[dataset]
        for f in grid:
            k = fluences.index(f)
            result = sobol_indices(depth[saltelli, j, k], n_inputs, seed, conf)
            for key in sobol:
                sobol[key][j, k] = result[key]
        for b, group in enumerate(_fluence_bands(grid, n_bands)):
            ks = [fluences.index(f) for f in group]
            result = sobol_indices(depth[saltelli][:, j, ks].mean(axis=1), n_inputs, seed, conf)
            for key in sobol:
                sobol_band[key][j, b] = result[key]
            band_edges[j, b] = group[0], group[-1]
    long = {"S1": "first-order Sobol' index of the ablation depth",
            "ST": "total Sobol' index of the ablation depth"}
    out_names = {"S1": "sobol_first_order", "ST": "sobol_total"}
    for key, name in out_names.items():
        for suffix, arrays, dims_, what in (("", sobol, ("dataset", "fluence", "input"), ""),
                                            ("_band", sobol_band, ("dataset", "fluence_band", "input"),
                                             " of the mean depth over a fluence band")):
            data[name + suffix] = (dims_, arrays[key], {"units": "1", "long_name": long[key] + what})
            data[name + suffix + "_conf"] = (dims_, arrays[key + "_conf"], {
                "units": "1", "long_name": f"half-width of the {conf:.0%} bootstrap confidence interval of "
                + long[key] + what})
    data["fluence_band_lower"] = (("dataset", "fluence_band"), band_edges[..., 0],
                                  {"units": "J/cm2", "long_name": "lowest fluence of the band"})
    data["fluence_band_upper"] = (("dataset", "fluence_band"), band_edges[..., 1],
                                  {"units": "J/cm2", "long_name": "highest fluence of the band"})

    for inp in plan.inputs:
        var = f"input_{inp.name}"
        if inp.categorical:
            labels = [plan.values(next(iter(plan.conditions)), s)[inp.name] for s in range(n_s)]
            data[var] = ("sample", np.array([v or "nominal" for v in labels], dtype=str),
                         {"long_name": f"sampled {inp.name} ({inp.key}); nominal: the scene's own"})
        else:
            values = np.full((n_s, n_d), np.nan)
            for j, dataset in enumerate(datasets):
                cond = plan.dataset_condition(dataset)
                values[1:, j] = [plan.values(cond.name, s)[inp.name] for s in range(1, n_s)]
                if not inp.mix:  # the nominal row's value: the scene's own (a mix fraction has none)
                    values[0, j] = resolved_value(inp.key, cond.scene)
            data[var] = (("sample", "dataset"), values,
                         {"units": "1" if inp.mix else _units_of(inp.key),
                          "long_name": f"sampled {inp.name} ({inp.key or 'mix fraction of ' + ', '.join(inp.mix)})"})
    data["unit_sample"] = (("sample", "input"), plan.unit,
                           {"units": "1", "long_name": "unit-cube coordinates of the design row (NaN: nominal)"})
    coords = {
        "sample": ("sample", np.arange(n_s, dtype=np.int32), {"long_name": "design row", "units": "1"}),
        "design": ("sample", plan.design.astype(str), {"long_name": "nominal | band (scrambled Sobol' points) | "
                                                      "saltelli (SALib design for the indices)"}),
        "dataset": ("dataset", datasets, {"long_name": "dataset id"}),
        "fluence": ("fluence", np.asarray(fluences, float), {"units": "J/cm2", "long_name": "laser fluence"}),
        "input": ("input", [i.name for i in plan.inputs], {"long_name": "uncertain input"}),
        "input_source": ("input", [i.source for i in plan.inputs], {"long_name": "source of the input's range"}),
        "quantile": ("quantile", np.asarray(QUANTILES), {"units": "1", "long_name": "quantile level"}),
        "fluence_band": ("fluence_band", names, {"long_name": "contiguous part of each dataset's fluence grid"}),
        "condition": ("dataset", [plan.dataset_condition(d).name for d in datasets],
                      {"long_name": "simulated condition (datasets of one laser share their runs)"}),
        **card_lasers([plan.cards[d] for d in datasets]),
    }
    s = plan.section
    attrs = {
        "title": f"sphablate study {plan.study}: input uncertainty of the ablation depth",
        "study": plan.study,
        "variant": plan.variant,
        "reference_variant": plan.reference,
        "c9_statements": json.dumps(plan.c9_statements or {}),
        "design": (f"row 0 nominal; {int(band.sum())} band rows (scrambled Sobol', scipy.stats.qmc, seed "
                   f"{s['seed']}); {int(saltelli.sum())} Saltelli rows (SALib, N = {s['sobol_base_samples']}, "
                   f"first-order and total indices)"),
        "geometry": "prediction (sphablate.prediction): each sample in the nominal prediction's geometry at its "
                    "converged spacing, the column as deep as the sample's recession bound",
        "inputs": json.dumps([vars(i) for i in plan.inputs], default=list),
        "note": "NaN where a dataset was not run at a fluence. Depths in um. Open with sphablate.io.load_dataset.",
        **provenance_attrs(f"sphablate.study.uncertainty.collect_uncertainty of study {plan.study}"),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def _discretisation_errors(plan: UncertaintyPlan, predictions: dict, datasets: list, fluences: list) -> dict:
    """``discretisation_error_nominal`` (and ``_reference``) [um] on (dataset, fluence): the discretisation
    error of each nominal prediction (the grid convergence index of its finest three spacings), read from its file
    (run key -> Dataset or path)."""
    import xarray as xr

    out = {}
    for suffix, conds, variant in (("nominal", plan.conditions, plan.variant),
                                   ("reference", plan.reference_conditions or {}, plan.reference)):
        if not conds:
            continue
        error = np.full((len(datasets), len(fluences)), np.nan)
        for cond in conds.values():
            for fluence, key in zip(cond.fluences, cond.predictions):
                run = predictions[key]
                if isinstance(run, (str, Path)):   # one scalar of the file: not the whole run loaded
                    with xr.open_dataset(run) as opened:
                        value = float(opened["discretisation_error"]) * 1e6
                else:
                    value = float(run["discretisation_error"]) * 1e6
                for dataset in cond.datasets:
                    if fluence in cond.dataset_fluences[dataset]:
                        error[datasets.index(dataset), fluences.index(fluence)] = value
        out[f"discretisation_error_{suffix}"] = (("dataset", "fluence"), error, {
            "units": "um", "long_name": f"discretisation error of the nominal prediction of {variant} (grid "
            "convergence index of its finest three spacings), taken for every sample run at its spacing"})
    return out


def _units_of(key: str) -> str:
    for suffix, units in (("_K", "K"), ("_Ohm_m", "Ohm m"), ("_nm", "nm"), ("_um", "um"), ("_J_cm2", "J/cm2")):
        if key.endswith(suffix):
            return units
    return "1"


def claims_across_band(unc, settings: dict | None = None) -> dict:
    """The claim tests C5-C7 (:func:`sphablate.study.claims.claims`) and C8 (:func:`~sphablate.study.claims.check_c8`)
    on every band sample, and C9 where the band has paired reference runs (:func:`_c9_across_band`).

    Returns claim -> ``{"text", "agrees", "disagrees", "undecided", "undecided_because", "n",
    "share_agrees", "nominal"}`` (the counts over the band samples, the reasons of the undecided ones;
    ``nominal`` the verdict of the nominal row). C8's settings: ``dataset``, ``fluence_J_cm2``,
    ``min_depth_um`` (less removed: undecided) and ``min_rise_Tc`` (a surface peaking less than this
    above 0.8 Tc: undecided).
    """
    import xarray as xr

    from ..claims import C8_DEFAULTS, claims

    rows = np.flatnonzero(unc["design"].values == BAND)
    picked = np.concatenate([[0], rows])
    variants = [f"s{int(s)}" for s in picked]
    cube = xr.Dataset(
        {name: (("dataset", "variant", "fluence"), unc[name].values[picked].transpose(1, 0, 2))
         for name in ("ablation_depth", "depth_phase_explosion", "depth_evaporation")},
        coords={"dataset": unc["dataset"].values, "variant": variants, "fluence": unc["fluence"].values,
                "pulse_window_ns": ("dataset", unc["pulse_window_ns"].values)})
    c8 = {**C8_DEFAULTS, **((settings or {}).get("C8") or {})}
    others = {k: v for k, v in (settings or {}).items() if k != "C8"}
    out: dict = {}
    for variant in variants:
        verdicts = claims(cube, {c: {**others.get(c, {}), "variant": variant} for c in ("C5", "C6", "C7")})
        verdicts["C8"] = _check_c8(unc, int(variant[1:]), c8)
        for claim, result in verdicts.items():
            entry = out.setdefault(claim, _tally_entry(result.text))
            # the reason without the sample's name, so that equal reasons add up
            _tally(entry, variant == "s0", result.agrees, re.sub(rf"\b{variant}\b ?", "", result.statement))
    out |= _c9_across_band(unc, picked)
    for entry in out.values():
        entry["n"] = entry["agrees"] + entry["disagrees"] + entry["undecided"]
        entry["share_agrees"] = entry["agrees"] / entry["n"] if entry["n"] else math.nan
    return out


def _tally_entry(text: str, **extra) -> dict:
    """An empty count of a claim over the band: its text, agrees / disagrees / undecided, the undecided reasons."""
    return {"text": text, "agrees": 0, "disagrees": 0, "undecided": 0, "undecided_because": {}, **extra}


def _tally(entry: dict, nominal: bool, agrees: bool | None, reason: str = "") -> None:
    """Count one row's verdict into ``entry`` (:func:`_tally_entry`); the nominal row sets ``nominal`` instead."""
    from ..claims import verdict_word

    if nominal:
        entry["nominal"] = verdict_word(agrees)
        return
    entry[{True: "agrees", False: "disagrees", None: "undecided"}[agrees]] += 1
    if agrees is None:
        entry["undecided_because"][reason] = entry["undecided_because"].get(reason, 0) + 1


#: C9's direction (sphablate.study.ablation.c9_direction) -> agrees
_C9_AGREES = {"toward": True, "away": False, "none": None}


def _c9_across_band(unc, picked) -> dict:
    """C9 on the rows ``picked`` (nominal first) of a band with paired reference runs (``ablation_depth_reference``):
    ``C9 (<omission>)`` for each statement of the attribute ``c9_statements``
    (:func:`sphablate.study.uncertainty.c9_statements`), agreeing where the depth moves from the reference's the way
    C9 asks at the fluence it names by more than the two nominal predictions' discretisation errors (within them,
    a run missing or an error unknown: undecided), and ``C9``: agrees where every part agrees, disagrees where one
    disagrees. Each part also gives ``dataset``, ``fluence_J_cm2``, ``tolerance_um`` and ``change_um``: the 5, 50,
    95 % change over the band rows run (None: none). {} without a reference."""
    from ..ablation import c9_direction

    statements = json.loads(unc.attrs.get("c9_statements", "{}"))
    if "ablation_depth_reference" not in unc or not statements:
        return {}
    reference, variant = unc.attrs["reference_variant"], unc.attrs["variant"]
    parts: dict = {}
    rows = []
    for omission, st in statements.items():
        at = {"dataset": st["dataset"], "fluence": st["fluence_J_cm2"]}
        change = (unc["ablation_depth"] - unc["ablation_depth_reference"]).sel(**at).values[picked]
        tolerance = float(sum(unc[f"discretisation_error_{of}"].sel(**at) for of in ("nominal", "reference")))
        band = change[1:][np.isfinite(change[1:])]
        moves = "lowers" if st["sign"] < 0 else "raises"
        entry = _tally_entry(
            f"{variant}, which adds {' and '.join(st['added'])} to {reference}, {moves} the "
            f"{st['dataset']} depth at its {st['end']} fluence, {st['fluence_J_cm2']:g} J/cm2, as Zhong et al. 2024 "
            f"(Sec. 4) say {omission} would, by more than the two predictions' discretisation errors "
            f"({tolerance:.2g} um)", dataset=st["dataset"], fluence_J_cm2=st["fluence_J_cm2"],
            tolerance_um=tolerance if math.isfinite(tolerance) else None,
            change_um=dict(zip(("q05", "median", "q95"), np.quantile(band, QUANTILES).tolist())) if band.size
            else None)
        row = []
        for i, value in enumerate(change):
            if math.isnan(value):
                agrees, reason = None, "a run of the pair is missing"
            elif not math.isfinite(tolerance):
                agrees, reason = None, "a nominal prediction's discretisation error is unknown (one spacing)"
            else:
                agrees = _C9_AGREES[c9_direction(value, st["sign"], tolerance)]
                reason = "the change is within the predictions' discretisation errors"
            _tally(entry, i == 0, agrees, reason)
            row.append(agrees)
        parts[f"C9 ({omission})"] = entry
        rows.append(row)
    combined = _tally_entry("every omission the band's variant adds moves the depth the way Zhong et al. 2024 "
                            f"(Sec. 4) say: {' and '.join(parts)} both agree")
    for i, row in enumerate(zip(*rows)):
        agrees = False if False in row else (True if all(row) else None)
        _tally(combined, i == 0, agrees, "a part is undecided")
    return {"C9": combined, **parts}


def _check_c8(unc, sample: int, settings: dict):
    """C8 (:func:`sphablate.study.claims.check_c8`) on the observables of one sample's run."""
    from ..claims import check_c8

    dataset, fluence = settings["dataset"], simulated_fluence(settings["fluence_J_cm2"])
    if dataset not in unc["dataset"].values or fluence not in unc["fluence"].values:
        return check_c8(None, settings)
    return check_c8({name: float(unc[name].sel(sample=sample, dataset=dataset, fluence=fluence))
                     for name in ("ablation_depth", "depth_at_pulse_peak", "time_to_0p7_Tc", "time_to_0p8_Tc",
                                  "time_to_0p91_Tc", "time_of_peak_temperature", "peak_surface_temperature",
                                  "critical_temperature_K")}, settings)


# --------------------------------------------------------------------------
# tables of the report
# --------------------------------------------------------------------------



def band_table(unc):
    """One row per (dataset, fluence) run: the 5 %, 50 %, 95 % depths [um], the nominal depth and the band width."""
    import pandas as pd

    rows = []
    for dataset in unc["dataset"].values:
        q = unc["ablation_depth_quantile"].sel(dataset=dataset)
        for k, fluence in enumerate(unc["fluence"].values):
            lo, mid, hi = (float(q.values[i, k]) for i in range(3))
            if not math.isfinite(mid):
                continue
            nominal = float(unc["ablation_depth_nominal"].sel(dataset=dataset).values[k])
            rows.append({"dataset": str(dataset), "fluence_J_cm2": float(fluence), "depth_q05_um": lo,
                         "depth_median_um": mid, "depth_q95_um": hi, "depth_nominal_um": nominal,
                         "band_width_um": hi - lo, "band_width_relative": (hi - lo) / mid if mid > 0 else math.nan})
    return pd.DataFrame(rows)


def sobol_table(unc):
    """Long table of the indices: one row per (dataset, fluence band or fluence, input)."""
    import pandas as pd

    rows = []
    for j, dataset in enumerate(unc["dataset"].values):
        for b, band in enumerate(unc["fluence_band"].values):
            for i, name in enumerate(unc["input"].values):
                rows.append({"dataset": str(dataset), "fluence_band": str(band),
                             "fluence_lower_J_cm2": float(unc["fluence_band_lower"].values[j, b]),
                             "fluence_upper_J_cm2": float(unc["fluence_band_upper"].values[j, b]),
                             "input": str(name), **{key: float(unc[f"sobol_{var}_band{conf}"].values[j, b, i])
                                                    for key, var, conf in _INDEX_COLUMNS}})
        for k, fluence in enumerate(unc["fluence"].values):
            for i, name in enumerate(unc["input"].values):
                values = {key: float(unc[f"sobol_{var}{conf}"].values[j, k, i]) for key, var, conf in _INDEX_COLUMNS}
                if math.isfinite(values["S1"]) or math.isfinite(values["ST"]):
                    rows.append({"dataset": str(dataset), "fluence_band": f"F={fluence:g}",
                                 "fluence_lower_J_cm2": float(fluence), "fluence_upper_J_cm2": float(fluence),
                                 "input": str(name), **values})
    return pd.DataFrame(rows)


_INDEX_COLUMNS = (("S1", "first_order", ""), ("S1_conf", "first_order", "_conf"), ("ST", "total", ""),
                  ("ST_conf", "total", "_conf"))


def input_ranking(unc):
    """Inputs ranked by their total index on the fluence bands, averaged over the datasets and bands, with the
    interval of that mean.

    Columns: ``input``, ``rank`` (1: measure this first: fixing it removes the largest share of the depth's
    variance), ``mean_total_index`` and ``mean_total_index_conf``, the half-width of its interval: the mean of the
    bands' bootstrap half-widths (the bands share their design rows, so their errors are taken as fully correlated,
    the widest reading), ``above_next`` (its interval lies wholly above the next input's: the order of the two is
    resolved; False for the last), ``max_total_index`` (and where), ``mean_first_order``, ``source``.
    """
    import pandas as pd

    st = unc["sobol_total_band"]
    st_conf = unc["sobol_total_band_conf"]
    s1 = unc["sobol_first_order_band"]
    rows = []
    for i, name in enumerate(unc["input"].values):
        values = st.values[..., i]
        finite = np.isfinite(values)
        if finite.any():
            j, b = np.unravel_index(np.nanargmax(np.where(finite, values, -np.inf)), values.shape)
            where = f"{unc['dataset'].values[j]} ({unc['fluence_band'].values[b]} fluences)"
        else:
            where = ""
        rows.append({"input": str(name),
                     "mean_total_index": float(np.nanmean(values)) if finite.any() else math.nan,
                     "mean_total_index_conf": float(np.mean(st_conf.values[..., i][finite])) if finite.any()
                     else math.nan,
                     "max_total_index": float(np.nanmax(values)) if finite.any() else math.nan, "max_where": where,
                     "mean_first_order": float(np.nanmean(s1.values[..., i])) if finite.any() else math.nan,
                     "source": str(unc["input_source"].values[i])})
    table = pd.DataFrame(rows).sort_values("mean_total_index", ascending=False, na_position="last")
    table = table.reset_index(drop=True)
    table.insert(1, "rank", np.arange(1, len(table) + 1))
    low = table["mean_total_index"] - table["mean_total_index_conf"]
    high_next = (table["mean_total_index"] + table["mean_total_index_conf"]).shift(-1)
    table.insert(4, "above_next", (low > high_next).to_numpy())
    return table


def report_tables(unc, claim_overrides: dict | None = None) -> dict:
    """The uncertainty report's tables by file name (``workflow/rules/uncertainty.smk`` writes them, the notebook
    shows them): ``bands.csv`` (:func:`band_table`), ``sobol_indices.csv`` (:func:`sobol_table`), ``ranking.csv``
    (:func:`input_ranking`) and ``claims.json`` (:func:`claims_across_band`)."""
    return {"bands.csv": band_table(unc), "sobol_indices.csv": sobol_table(unc), "ranking.csv": input_ranking(unc),
            "claims.json": claims_across_band(unc, claim_overrides)}
