"""Stability at the corners of the parameter space (``snakemake stability``; docs/speed_accuracy.md).

:func:`make_stability_plan` expands the config's sweeps into runs (each with a snapshot at its end
time); :func:`check_stability_run` checks one run (finite, audit closed, no particle above T_c,
nothing removed where nothing should be) and :func:`stability_table` tabulates every run with
the monotonicity of depth along each sweep.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from sphablate.scene.checks import end_time_ns
from sphablate.schema import merge, undot

from .plan import Plan, Run, StudyError, make_plan, simulated_fluence, validated_scene

__all__ = ["STABILITY_VARIANT", "check_stability_run", "make_stability_plan", "stability_table"]

STABILITY_VARIANT = "stability"


def make_stability_plan(config: dict, plan: Plan | None = None, basedir: str | Path = ".") -> Plan | None:
    """Expand the ``stability:`` section into a :class:`Plan` (None without the section).

    Each sweep (``stability.sweeps``: ``name``, ``scene`` overrides, ``fluences_J_cm2``,
    optional ``expect_zero_depth`` and ``role``) runs its scene (``config.scene`` <- sweep
    scene) at each fluence, with a full particle snapshot at the end time added (the
    checks read the final states and temperatures). Runs go to
    ``runs/<sweep name>/stability/<F-tag>.nc``; ``entries`` hold ``sweep``, ``fluence``,
    ``expect_zero_depth``, ``role`` and ``run``.
    """
    section = config.get("stability")
    if not section:
        return None
    plan = plan or make_plan(config, basedir)
    common = undot(config.get("scene") or {})
    runs: dict = {}
    entries = []
    seen = set()
    for sweep in section["sweeps"]:
        name = sweep["name"]
        if not re.match(r"^[A-Za-z0-9][A-Za-z0-9_]*$", name) or name in seen:
            raise StudyError(f"stability.sweeps: name {name!r} must be unique, letters, digits and _ only")
        seen.add(name)
        scene0 = merge(common, undot(sweep.get("scene") or {}))
        for fluence in sorted({simulated_fluence(f) for f in sweep["fluences_J_cm2"]}):
            scene = merge(scene0, {"laser": {"fluence_J_cm2": fluence}})
            data, dimension = validated_scene(scene, f"stability sweep {name}, {fluence:g} J/cm2")
            end_ns = end_time_ns(data)
            # one snapshot at the end time (<= end time by construction: the scene stays valid)
            data = merge(data, {"output": {"snapshot_times_ns": [float(end_ns)]}})
            run = Run(name, STABILITY_VARIANT, fluence, data, dimension)
            runs[run.key] = run
            entries.append({"sweep": name, "fluence": fluence, "run": run.key,
                            "expect_zero_depth": bool(sweep.get("expect_zero_depth", False)),
                            "role": sweep.get("role", "")})
    return Plan(plan.study, {}, runs, entries, [], [STABILITY_VARIANT], plan.evolution, [], config)


def check_stability_run(ds, energy_tolerance: float = 1e-9, expect_zero_depth: bool = False) -> dict:
    """The checks every stability run must pass, from its netCDF (opened as ``ds``).

    - ``finite``: no NaN/Inf in any numeric variable;
    - ``audit_ok``: |energy_balance_error| < ``energy_tolerance``;
    - ``max_T_target_K``: highest temperature of a particle still in the target (state
      active) in the end snapshot, and ``peak_surface_temperature`` over the run; both must
      stay <= T_c + ``numerics.max_temperature_change_K`` (``temperature_ok``);
    - with ``expect_zero_depth``: depth exactly 0, no ejected or evaporated particle, every
      mass fraction 1, no evaporation latent energy and no ejected enthalpy (``zero_ok``).
    """
    from sphablate.scene import Scene, load_yaml

    scene = Scene.from_dict(load_yaml(ds.attrs["scene"]))
    finite = all(bool(np.all(np.isfinite(v.values))) for v in ds.data_vars.values() if v.dtype.kind == "f")
    tc = float(ds.attrs["critical_temperature_K"])
    tol_T = float(scene.numerics.max_temperature_change_K)
    max_T = math.nan
    removed = 0
    mass_ok = True
    if "temperature" in ds:
        state = ds["state"].values[-1]
        active = state == 0
        max_T = float(ds["temperature"].values[-1][active].max()) if active.any() else math.nan
        removed = int(np.sum((state == 2) | (state == 3)))
        mass_ok = bool(np.all(ds["mass_fraction"].values[-1] == 1.0))
    peak = float(ds["peak_surface_temperature"])
    err = float(ds["energy_balance_error"])
    depth = float(ds["ablation_depth"]) * 1e6
    row = {"steps": int(ds.attrs["n_steps"]), "wall_time_s": float(ds.attrs["wall_time_s"]),
           "dimension": int(ds.attrs["dimension_simulated"]), "n_particles": int(ds.attrs["n_particles"]),
           "depth_um": depth, "energy_balance_error": err, "audit_ok": bool(abs(err) < energy_tolerance),
           "finite": finite, "max_T_target_K": max_T, "peak_surface_T_K": peak, "Tc_K": tc,
           "T_limit_K": tc + tol_T,
           "temperature_ok": bool((not math.isfinite(max_T) or max_T <= tc + tol_T) and peak <= tc + tol_T),
           "end_time_ns": scene.end_time_s * 1e9, "max_time_step_s": float(scene.numerics.max_time_step_s),
           "floor_steps": int(math.ceil(round(scene.end_time_s / scene.numerics.max_time_step_s, 6)))}
    if expect_zero_depth:
        row["zero_ok"] = bool(
            depth == 0.0
            and removed == 0
            and mass_ok
            and float(ds["evaporation_latent_energy"]) == 0.0
            and float(ds["ejected_enthalpy"]) == 0.0
        )
    else:
        row["zero_ok"] = True
    return row


def stability_table(plan, run_files: dict, energy_tolerance: float = 1e-9):
    """One row per stability run (pandas DataFrame) with the checks and the monotonicity per sweep.

    ``monotone_ok`` is per sweep: depth non-decreasing in fluence along the sweep (tested on
    every row of the sweep); ``passed`` is every check of the row.
    """
    import pandas as pd
    import xarray as xr

    rows = []
    for entry in plan.entries:
        with xr.open_dataset(run_files[entry["run"]]) as ds:
            row = check_stability_run(ds, energy_tolerance, entry.get("expect_zero_depth", False))
        rows.append({"sweep": entry["sweep"], "scene": f"{entry['sweep']} @ {entry['fluence']:g} J/cm2",
                     "fluence_J_cm2": entry["fluence"], "role": entry.get("role", ""), **row,
                     "run": plan.runs[entry["run"]].path(f"results/{plan.study}")})
    table = pd.DataFrame(rows)
    if table.empty:
        return table
    table = table.sort_values(["sweep", "fluence_J_cm2"], kind="stable").reset_index(drop=True)
    mono = {s: bool(np.all(np.diff(g["depth_um"].to_numpy()) >= 0)) for s, g in table.groupby("sweep", sort=False)}
    table["monotone_ok"] = table["sweep"].map(mono)
    table["passed"] = table[["finite", "audit_ok", "temperature_ok", "zero_ok", "monotone_ok"]].all(axis=1)
    return table


def report_tables(table) -> dict:
    """The stability report's tables by file name (``workflow/rules/stability.smk`` writes them, the notebook shows
    them): ``cost.csv``, the explicit conduction's cost against spacing with the dielectric transition (k = 2000 W/(m K)
    above 0.8 Tc) and without it: steps, wall time [s], particles, the floor end time / max step, the excess steps the
    transition forces, steps over the floor and the solver's time per particle and step [us]."""
    cost = table[table["role"].isin(["diffusion", "diffusion_reference"])].copy()
    cost["spacing_um"] = cost["sweep"].str.extract(r"_(\d+p\d+)um")[0].str.replace("p", ".").astype(float)
    cost["k2000"] = cost["role"] == "diffusion"
    pivot = cost.pivot_table(index=["dimension", "spacing_um"], columns="k2000",
                             values=["steps", "wall_time_s", "n_particles"])
    pivot.columns = [f"{a}_{'k2000' if b else 'no_transition'}" for a, b in pivot.columns]
    pivot["floor_steps"] = cost.groupby(["dimension", "spacing_um"])["floor_steps"].first()
    pivot["excess_steps"] = pivot["steps_k2000"] - pivot["steps_no_transition"]
    pivot["steps_over_floor"] = pivot["steps_k2000"] / pivot["floor_steps"]
    pivot["us_per_particle_step"] = 1e6 * pivot["wall_time_s_k2000"] / (pivot["steps_k2000"] *
                                                                         pivot["n_particles_k2000"])
    return {"cost.csv": pivot}
