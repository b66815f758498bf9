"""The speed/accuracy trade (``snakemake speed_accuracy``; docs/speed_accuracy.md).

Per representative scene, every spacing of the sweep is run with a base setting (h/dx, maximum
time step, reductions) and, one setting at a time, with every value of a sweep
(:func:`make_speed_accuracy_plan`); :func:`collect_speed_accuracy` gathers depth, wall time, steps
and cost per point, and :func:`analyse_speed_accuracy` adds the convergence of each sequence
(:mod:`sphablate.analysis.convergence`), the error of every point against its scene's reference
depth, the Pareto front and the recommended setting.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from sphablate.analysis.convergence import ASYMPTOTIC_ORDERS, convergence, pareto_front, recommend
from sphablate.datasets import load_cards
from sphablate.io import provenance_attrs
from sphablate.schema import merge, undot

from .plan import Plan, RunSet, StudyError, _check_name, _number_tag, dataset_scene, make_plan, simulated_fluence

__all__ = ["SPEED_ACCURACY_PREFIX", "analyse_speed_accuracy", "collect_speed_accuracy", "make_speed_accuracy_plan",
           "speed_accuracy_variant"]

SPEED_ACCURACY_PREFIX = "sa"


def _is_multiple(length: float, dx: float) -> bool:
    n = length / dx
    return abs(n - round(n)) < 1e-6 and round(n) >= 1


def speed_accuracy_variant(spacing: float, h_over_dx: float, max_dt: float, reduce: bool) -> str:
    """Wildcard-safe variant name of one sweep point, e.g. ``sa_dx0p2_h1p5_dt5em12_r1``."""
    return (f"{SPEED_ACCURACY_PREFIX}_dx{_number_tag(spacing)}_h{_number_tag(h_over_dx)}"
            f"_dt{_number_tag(max_dt)}_r{int(bool(reduce))}")


def make_speed_accuracy_plan(config: dict, plan: Plan | None = None, basedir: str | Path = ".") -> Plan | None:
    """Expand the ``speed_accuracy:`` section into a :class:`Plan` (None without the section).

    Per scene (``speed_accuracy.scenes``: a dataset id and a fluence), every spacing of
    ``spacings_um`` (or the scene's own ``spacings_um``) is run with the ``base`` setting
    (``smoothing_length_ratio``, ``max_time_step_s``, ``reduce``) and, one setting at a time,
    with every value of ``sweeps.<setting>`` (at the spacings of
    ``sweep_spacings_um.<setting>`` when given, for cost). The geometry is the same at
    every spacing: ``domain.size_um`` and the sink thickness ``boundary_um`` must be
    multiples of each spacing (``boundary_layers = boundary_um / spacing``); a spacing that
    does not divide them is refused (StudyError), never silently re-shaped.

    The scene of a point is ``config.scene`` <- card laser <- dataset ``options.scene`` <-
    ``speed_accuracy.scene`` <- the scene item's own ``scene`` <- the point's domain and numerics <- its
    fluence. Runs go to ``runs/<condition>/sa_dx.._h.._dt.._r<0|1>/<F-tag>.nc`` (``..._<scene name>`` for an
    item with its own ``scene``). ``entries`` hold per point:
    ``scene`` (the scene's name), ``dataset``, ``fluence``, ``spacing_um``,
    ``smoothing_length_ratio``, ``max_time_step_s``, ``reduce``, ``run``.
    """
    section = config.get("speed_accuracy")
    if not section:
        return None
    plan = plan or make_plan(config, basedir)
    all_cards = load_cards(Path(basedir) / config["datasets_dir"])
    extra_scene = undot(section.get("scene") or {})
    domain = dict(section.get("domain") or {})
    size = list(domain.get("size_um", [4.8, 4.8, 10.4]))
    boundary_um = float(section.get("boundary_um", 0.4))
    base = {"smoothing_length_ratio": 1.5, "max_time_step_s": 5.0e-12, "reduce": True, **(section.get("base") or {})}
    sweeps = section.get("sweeps") or {}
    sweep_spacings = section.get("sweep_spacings_um") or {}
    unknown = [k for k in [*sweeps, *sweep_spacings] if k not in base]
    if unknown:
        raise StudyError(f"speed_accuracy.sweeps: unknown setting(s) {', '.join(unknown)} "
                         f"(settings: {', '.join(base)})")
    runs = RunSet()
    entries = []
    names = []
    for item in section["scenes"]:
        dataset = item["dataset"]
        if dataset not in all_cards:
            raise StudyError(f"speed_accuracy.scenes: no card for {dataset}")
        card = all_cards[dataset]
        name = item.get("name") or dataset
        _check_name("speed_accuracy scene", name)
        if name in names:
            raise StudyError(f"speed_accuracy.scenes: duplicate name {name!r}")
        names.append(name)
        condition, scene0 = dataset_scene(config, card, dataset)
        fluence = simulated_fluence(item["fluence_J_cm2"])
        scene0 = merge(merge(scene0, extra_scene), undot(item.get("scene") or {}))
        spacings = [float(s) for s in item.get("spacings_um", section["spacings_um"])]
        for dx in spacings:
            bad = [x for x in [*size, boundary_um] if not _is_multiple(x, dx)]
            if bad:
                raise StudyError(f"speed_accuracy, scene {name}: spacing {dx:g} um does not divide "
                                 f"{', '.join(f'{b:g}' for b in bad)} um (domain.size_um / boundary_um): the geometry "
                                 "would differ between spacings; drop the spacing or change the box")
        points = [(dx, dict(base)) for dx in spacings]
        for key, values in sweeps.items():
            at = [float(s) for s in sweep_spacings.get(key, spacings)]
            for value in values:
                points += [(dx, {**base, key: value}) for dx in spacings if any(abs(dx - s) < 1e-9 for s in at)]
        seen = set()
        for dx, setting in points:
            ident = (dx, float(setting["smoothing_length_ratio"]), float(setting["max_time_step_s"]),
                     bool(setting["reduce"]))
            if ident in seen:
                continue
            seen.add(ident)
            variant = speed_accuracy_variant(*ident)
            if item.get("scene"):  # a scene of its own: its runs apart from other scenes on the same laser
                variant += f"_{name}"
            scene = merge(scene0, {
                "domain": {**domain, "size_um": size, "spacing_um": dx,
                           "boundary_layers": int(round(boundary_um / dx)),
                           "smoothing_length_ratio": ident[1]},
                "numerics": {"max_time_step_s": ident[2], "reduce": ident[3]},
                "laser": {"fluence_J_cm2": fluence}})
            key = runs.add(condition, variant, fluence, scene, f"speed_accuracy, scene {name}, {variant}")
            entries.append({"scene": name, "dataset": dataset, "fluence": fluence, "spacing_um": dx,
                            "smoothing_length_ratio": ident[1], "max_time_step_s": ident[2],
                            "reduce": ident[3], "run": key})
    return Plan(plan.study, {d: all_cards[d] for d in dict.fromkeys(e["dataset"] for e in entries)}, runs.runs,
                entries, [], [], plan.evolution, [], config)


_POINT_FIELDS = ("scene", "dataset", "spacing_um", "smoothing_length_ratio", "max_time_step_s", "reduce")


def collect_speed_accuracy(plan, run_files: dict):
    """The speed/accuracy sweep as an xarray Dataset on ``point`` (one per run).

    ``plan`` is :func:`sphablate.study.make_speed_accuracy_plan`'s; ``run_files`` maps each
    run key to its netCDF. Variables: ``depth`` [um], ``wall_time_s`` (solver wall time, the
    run's ``wall_time_s`` attribute), ``n_steps``, ``n_particles`` (simulated), ``dimension``
    (simulated), ``energy_balance_error``, ``reduction`` (the solver's reasons), ``run``; the
    analysis of :func:`analyse_speed_accuracy` is added by that function.
    """
    import xarray as xr

    rows = []
    for entry in plan.entries:
        with xr.open_dataset(run_files[entry["run"]]) as ds:
            rows.append({**{k: entry[k] for k in _POINT_FIELDS},
                         "fluence_J_cm2": entry["fluence"],
                         "depth": float(ds["ablation_depth"]) * 1e6,
                         "wall_time_s": float(ds.attrs["wall_time_s"]),
                         "n_steps": int(ds.attrs["n_steps"]),
                         "n_particles": int(ds.attrs["n_particles"]),
                         "pair_steps": float(ds.attrs["n_neighbour_pairs"]) * int(ds.attrs["n_steps"]),
                         "dimension": int(ds.attrs["dimension_simulated"]),
                         "energy_balance_error": float(ds["energy_balance_error"]),
                         "reduction": str(ds.attrs["reduction"]),
                         "run": plan.runs[entry["run"]].path(f"results/{plan.study}")})
    n = len(rows)
    units = {"depth": "um", "wall_time_s": "s", "spacing_um": "um", "max_time_step_s": "s", "fluence_J_cm2": "J/cm2"}
    data = {}
    for name in rows[0] if rows else []:
        values = np.array([r[name] for r in rows])
        if values.dtype.kind in "UO":
            values = values.astype(str)
        data[name] = ("point", values, {"units": units[name]} if name in units else {})
    data["reduce"] = ("point", np.array([int(r["reduce"]) for r in rows], np.int8),
                      {"long_name": "numerics.reduce (1 reduced, 0 the box as given)"})
    ds = xr.Dataset(
        data,
        coords={"point": np.arange(n)},
        attrs={
            "title": f"sphablate study {plan.study}: speed/accuracy sweep",
            "study": plan.study,
            "tolerance": float(plan.config["speed_accuracy"].get("tolerance", 0.02)),
            "wall_time_note": "solver wall time of each run (attribute wall_time_s), not the job's",
            **provenance_attrs(f"sphablate.study.speed_accuracy of study {plan.study}"),
        },
    )
    return analyse_speed_accuracy(ds, plan.config["speed_accuracy"])


def _setting(ds, i):
    return (float(ds.smoothing_length_ratio[i]), float(ds.max_time_step_s[i]), int(ds["reduce"][i]))


def analyse_speed_accuracy(ds, section: dict):
    """Add the convergence sequences, the errors and the recommendation per scene to ``ds``.

    For every (scene, h/dx, max time step, reduce) setting run at three or more spacings,
    :func:`convergence` gives a sequence (dimension ``sequence``). The reference depth of a
    scene is the convergence result of its ``base`` setting (``speed_accuracy.base``): the
    Richardson depth when the sequence is monotone, else the finest depth (status says so).
    Each point gets ``relative_error`` against its scene's reference; the recommendation
    (dimension ``scene_name``) is the cheapest point within ``tolerance`` of it.
    """
    base = section.get("base") or {}
    base_setting = (float(base.get("smoothing_length_ratio", 1.5)), float(base.get("max_time_step_s", 5e-12)),
                    int(bool(base.get("reduce", True))))
    tol = float(section.get("tolerance", 0.02))
    cost_name = section.get("cost", "pair_steps")
    groups: dict = {}
    for i in range(ds.sizes["point"]):
        groups.setdefault((str(ds.scene[i].values), _setting(ds, i)), []).append(i)
    seq = []
    for (scene, setting), idx in groups.items():
        if len({float(ds.spacing_um[i]) for i in idx}) < 3:
            continue
        try:
            conv = convergence([float(ds.spacing_um[i]) for i in idx], [float(ds.depth[i]) for i in idx])
        except ValueError:
            continue
        seq.append((scene, setting, conv))
    scenes = list(dict.fromkeys(str(s) for s in ds.scene.values))
    refs = {}
    for scene in scenes:
        mine = [c for s, st, c in seq if s == scene and st == base_setting]
        refs[scene] = mine[0] if mine else None
    out = ds.copy()
    if seq:
        out = out.assign_coords(sequence=np.arange(len(seq)))
        out["sequence_scene"] = ("sequence", np.array([s for s, _, _ in seq], dtype=str))
        for j, name in enumerate(("sequence_smoothing_length_ratio", "sequence_max_time_step_s", "sequence_reduce")):
            out[name] = ("sequence", np.array([st[j] for _, st, _ in seq]))
        out["sequence_spacings_um"] = ("sequence", np.array([" ".join(f"{x:g}" for x in c.spacings) for *_, c in seq]))
        out["sequence_status"] = ("sequence", np.array([c.status for *_, c in seq], dtype=str))
        out["observed_order"] = ("sequence", np.array([c.order for *_, c in seq]),
                                 {"long_name": "observed order p = log(|d1-d2|/|d2-d3|)/log(r) (NaN: not monotone)"})
        out["extrapolated_depth"] = ("sequence", np.array([c.extrapolated for *_, c in seq]),
                                     {"units": "um", "long_name": "Richardson depth d3 + (d3-d2)/(r^p-1)"})
        out["extrapolation_error"] = (
            "sequence",
            np.array([c.error for *_, c in seq]),
            {"units": "um", "long_name": "GCI (Fs 1.25) of the finest depth; the spread when not monotone"},
        )
        out["sequence_note"] = ("sequence", np.array([c.note for *_, c in seq], dtype=str))
        out["sequence_asymptotic"] = ("sequence", np.array([int(c.asymptotic) for *_, c in seq], np.int8),
                                      {"long_name": f"1: monotone with p in {ASYMPTOTIC_ORDERS}"})
    ref_point = np.array([refs[str(s)].reference if refs[str(s)] else np.nan for s in ds.scene.values])
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(ref_point != 0, (ds.depth.values - ref_point) / np.abs(ref_point),
                       np.where(ds.depth.values == 0, 0.0, np.inf))
    out["reference_depth"] = ("point", ref_point, {"units": "um"})
    out["relative_error"] = ("point", rel, {"long_name": "(depth - scene reference depth) / |reference|"})
    rec_rows = []
    for scene in scenes:
        idx = np.flatnonzero(ds.scene.values == scene)
        conv = refs[scene]
        ref = conv.reference if conv else math.nan
        pick = recommend(ds.depth.values[idx], ds[cost_name].values[idx], ref, tol)
        row = {"scene_name": scene, "reference_depth": ref, "reference_kind": conv.reference_kind if conv else "none",
               "reference_error": conv.error if conv else math.nan, "order": conv.order if conv else math.nan,
               "status": (conv.status + ("" if conv.asymptotic or conv.status != "monotone" else " (p not asymptotic)"))
               if conv else "no base sequence of three spacings"}
        if pick is None:
            row.update(recommended_point=-1, recommended=("none within tolerance" if conv else "no reference"))
        else:
            i = int(idx[pick])
            caveat = (
                ""
                if conv.reference_kind in ("richardson", "exact") and (conv.asymptotic or conv.status == "exact")
                else f"NOT CONVERGED ({conv.status}; reference = {conv.reference_kind}), provisional: "
            )
            row.update(recommended_point=i, recommended=caveat + (
                f"dx {float(ds.spacing_um[i]):g} um, h/dx {float(ds.smoothing_length_ratio[i]):g}, "
                f"max dt {float(ds.max_time_step_s[i]):g} s, reduce {bool(ds['reduce'][i])}: depth "
                f"{float(ds.depth[i]):.4g} um ({100 * float(rel[i]):+.2f} %), {float(ds.wall_time_s[i]):.3g} s, "
                f"{float(ds.pair_steps[i]):.3g} pair-steps, "
                f"{int(ds.n_steps[i])} steps, {int(ds.n_particles[i])} particles ({int(ds.dimension[i])}D)"))
        rec_rows.append(row)
    out = out.assign_coords(scene_name=np.array(scenes, dtype=str))
    for name in ("reference_depth", "reference_error", "order"):
        out[f"scene_{name}"] = ("scene_name", np.array([r[name] for r in rec_rows], float))
    for name in ("reference_kind", "status", "recommended"):
        out[f"scene_{name}"] = ("scene_name", np.array([r[name] for r in rec_rows], dtype=str))
    out["scene_recommended_point"] = ("scene_name", np.array([r["recommended_point"] for r in rec_rows]))
    out["front"] = ("point", np.zeros(ds.sizes["point"], np.int8))
    for scene in scenes:
        idx = np.flatnonzero(ds.scene.values == scene)
        front = pareto_front(ds.wall_time_s.values[idx], np.abs(rel[idx]))
        out["front"].values[idx[front]] = 1
    out["front"].attrs["long_name"] = "1: on the scene's Pareto front of (wall time, |relative error|)"
    out.attrs["tolerance"] = tol
    out.attrs["cost"] = f"recommendation by {cost_name}" + (
        " (neighbour pairs x steps: deterministic, independent of "
        "the machine's load; wall times on a loaded machine are noisy)"
        if cost_name == "pair_steps"
        else ""
    )
    out.attrs["base_setting"] = json.dumps({"smoothing_length_ratio": base_setting[0],
                                            "max_time_step_s": base_setting[1], "reduce": bool(base_setting[2])})
    return out


def report_tables(results) -> dict:
    """The speed/accuracy report's tables by file name (``workflow/rules/speed_accuracy.smk`` writes them, the notebook
    shows them): ``recommendation.csv``, per scene its reference depth [um] (kind, error), observed order, status and
    the recommended (cheapest within tolerance) setting."""
    import pandas as pd

    return {"recommendation.csv": pd.DataFrame({
        "scene": results.scene_name.values,
        "reference_depth_um": results.scene_reference_depth.values,
        "reference": results.scene_reference_kind.values,
        "reference_error_um": results.scene_reference_error.values,
        "observed_order": results.scene_order.values,
        "status": results.scene_status.values,
        "recommended": results.scene_recommended.values,
    })}
