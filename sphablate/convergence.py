"""Grid convergence, Richardson extrapolation, the speed/accuracy trade and the stability checks.

Formulas (three spacings dx1 > dx2 > dx3 with a constant refinement ratio r = dx1/dx2 = dx2/dx3
and depths d1, d2, d3; Roache 1998, Celik et al. 2008, J. Fluids Eng. 130 078001):

- observed order ``p = log(|d1 - d2| / |d2 - d3|) / log(r)`` (:func:`observed_order`), defined
  only for **monotone** convergence: the two differences have the same sign and shrink;
- Richardson-extrapolated depth ``d* = d3 + (d3 - d2) / (r**p - 1)`` (:func:`richardson`);
- error estimate of the finest depth, the grid convergence index
  ``GCI = Fs |d3 - d2| / (r**p - 1)`` with safety factor Fs = 1.25 (three grids), in the unit of
  the depths (= Fs |d* - d3|).

A sequence that is not monotone gets no order and no extrapolation (NaN); its status says why
(``oscillatory``: the differences change sign; ``divergent``: they do not shrink; ``exact``:
d1 = d2 = d3, e.g. zero depth below threshold) and the error estimate falls back to the spread
max(d) - min(d) of the three depths, never to an invented order.

The module also holds the pure functions behind ``snakemake speed_accuracy`` and
``snakemake stability`` (:func:`collect_speed_accuracy`, :func:`analyse_speed_accuracy`,
:func:`recommend`, :func:`pareto_front`, :func:`check_stability_run`, :func:`stability_table`);
the workflow only calls them.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["ASYMPTOTIC_ORDERS", "GCI_SAFETY_FACTOR", "Convergence", "analyse_speed_accuracy", "check_stability_run",
           "collect_speed_accuracy", "convergence", "gci", "observed_order", "pareto_front",
           "recommend", "richardson", "stability_table"]

#: Roache's safety factor of the grid convergence index for a three-grid study
GCI_SAFETY_FACTOR = 1.25
#: observed orders taken as asymptotic: the conduction scheme is ~first to second order in dx
#: (docs/solver.md: 0.8-1 against the analytic 1D solution); far outside, the sequence is not
#: yet in its asymptotic range and the Richardson value is flagged as unreliable
ASYMPTOTIC_ORDERS = (0.5, 3.0)


def observed_order(d1: float, d2: float, d3: float, ratio: float = 2.0) -> float:
    """Observed order of convergence of a coarse-medium-fine sequence (NaN unless monotone).

    Parameters
    ----------
    d1, d2, d3 : float
        The quantity at spacings dx, dx/r, dx/r**2 (coarse to fine).
    ratio : float
        Constant refinement ratio r > 1.

    Returns
    -------
    float
        ``log(|d1 - d2| / |d2 - d3|) / log(r)``; NaN when the differences change sign,
        do not shrink, or are zero (see :func:`convergence` for the reason).

    >>> round(observed_order(1.0 + 0.4**2, 1.0 + 0.2**2, 1.0 + 0.1**2), 12)
    2.0
    """
    status = _status(d1, d2, d3)
    if status != "monotone":
        return math.nan
    return math.log(abs(d1 - d2) / abs(d2 - d3)) / math.log(ratio)


def richardson(d2: float, d3: float, order: float, ratio: float = 2.0) -> float:
    """Richardson-extrapolated value ``d3 + (d3 - d2) / (r**p - 1)`` (NaN for a NaN order).

    >>> richardson(1.04, 1.01, 2.0)
    1.0
    """
    if not math.isfinite(order) or order <= 0:
        return math.nan
    return d3 + (d3 - d2) / (ratio ** order - 1.0)


def gci(d2: float, d3: float, order: float, ratio: float = 2.0, safety: float = GCI_SAFETY_FACTOR) -> float:
    """Grid convergence index of the finest value, absolute: ``Fs |d3 - d2| / (r**p - 1)``."""
    if not math.isfinite(order) or order <= 0:
        return math.nan
    return safety * abs(d3 - d2) / (ratio ** order - 1.0)


def _status(d1, d2, d3, rtol=1e-12):
    e12, e23 = d1 - d2, d2 - d3
    scale = max(abs(d1), abs(d2), abs(d3), 1e-300)
    if abs(e12) <= rtol * scale and abs(e23) <= rtol * scale:
        return "exact"
    if e12 * e23 <= 0:
        return "oscillatory"
    if abs(e23) >= abs(e12):
        return "divergent"
    return "monotone"


@dataclass(frozen=True)
class Convergence:
    """The convergence of one coarse-medium-fine sequence.

    Attributes
    ----------
    spacings, values : tuple of float
        The three spacings (coarse to fine) and their values.
    ratio : float
        Refinement ratio.
    status : str
        ``monotone``, ``oscillatory``, ``divergent`` or ``exact``.
    order : float
        Observed order (NaN unless monotone).
    extrapolated : float
        Richardson value (NaN unless monotone; equal to the values if exact).
    error : float
        Error estimate of the finest value: the GCI when monotone, 0 when exact, otherwise
        the spread of the three values.
    reference : float
        The best estimate of the converged value: ``extrapolated`` when it exists, else the
        finest value (``reference_kind`` says which).
    reference_kind : str
    """

    spacings: tuple
    values: tuple
    ratio: float
    status: str
    order: float
    extrapolated: float
    error: float
    reference: float
    reference_kind: str

    @property
    def asymptotic(self) -> bool:
        """Monotone with an order in :data:`ASYMPTOTIC_ORDERS` (the scheme is first/second order)."""
        return self.status == "monotone" and ASYMPTOTIC_ORDERS[0] <= self.order <= ASYMPTOTIC_ORDERS[1]

    @property
    def note(self) -> str:
        if self.status == "monotone":
            text = (f"monotone convergence, observed order {self.order:.2f}; Richardson depth "
                    f"{self.extrapolated:.4g} +/- {self.error:.2g} (GCI, Fs = {GCI_SAFETY_FACTOR})")
            if not self.asymptotic:
                text += (f"; p outside {ASYMPTOTIC_ORDERS[0]:g}-{ASYMPTOTIC_ORDERS[1]:g}: the spacings are not in the "
                         "asymptotic range (e.g. depth quantised by whole particles), the extrapolation is not reliable")
            return text
        if self.status == "exact":
            return "identical at every spacing (exact): no order, no extrapolation needed"
        return (f"{self.status} (not monotone): no observed order and no extrapolation; reference = the "
                f"finest value {self.values[-1]:.4g}, uncertainty = the spread {self.error:.2g}")


def convergence(spacings, values, rtol: float = 1e-6) -> Convergence:
    """Convergence of the three finest spacings that share a constant refinement ratio.

    Parameters
    ----------
    spacings, values : sequence of float
        Spacings (any order, at least three) and the quantity at each.
    rtol : float
        Tolerance on the equality of the two refinement ratios.

    Raises
    ------
    ValueError
        Fewer than three spacings, or no three consecutive ones with a constant ratio.
    """
    pairs = sorted(zip((float(s) for s in spacings), (float(v) for v in values)), reverse=True)
    if len(pairs) < 3:
        raise ValueError(f"convergence needs three spacings, got {len(pairs)}")
    for i in range(len(pairs) - 3, -1, -1):  # the finest constant-ratio triple
        (s1, d1), (s2, d2), (s3, d3) = pairs[i:i + 3]
        r1, r2 = s1 / s2, s2 / s3
        if abs(r1 - r2) <= rtol * r1 and r1 > 1:
            break
    else:
        raise ValueError(f"no three spacings with a constant refinement ratio in {[p[0] for p in pairs]}")
    status = _status(d1, d2, d3)
    if status == "monotone":
        p = observed_order(d1, d2, d3, r1)
        ext = richardson(d2, d3, p, r1)
        return Convergence((s1, s2, s3), (d1, d2, d3), r1, status, p, ext, gci(d2, d3, p, r1), ext, "richardson")
    if status == "exact":
        return Convergence((s1, s2, s3), (d1, d2, d3), r1, status, math.nan, d3, 0.0, d3, "exact")
    spread = max(d1, d2, d3) - min(d1, d2, d3)
    return Convergence((s1, s2, s3), (d1, d2, d3), r1, status, math.nan, math.nan, spread, d3, "finest")


def pareto_front(cost, error) -> np.ndarray:
    """Boolean mask of the points no other point beats in both cost and error (ties kept)."""
    cost, error = np.asarray(cost, float), np.asarray(error, float)
    keep = np.isfinite(cost) & np.isfinite(error)
    front = np.zeros(cost.size, bool)
    for i in np.flatnonzero(keep):
        better = keep & (cost <= cost[i]) & (error <= error[i]) & ((cost < cost[i]) | (error < error[i]))
        front[i] = not better.any()
    return front


def recommend(depth, cost, reference, tolerance: float = 0.02):
    """Index of the cheapest point within ``tolerance`` (relative) of ``reference``, or None.

    A zero reference (no removal) accepts exactly zero depths only.
    """
    depth, cost = np.asarray(depth, float), np.asarray(cost, float)
    if not math.isfinite(reference):
        return None
    within = np.abs(depth - reference) <= tolerance * abs(reference)
    within &= np.isfinite(cost)
    if not within.any():
        return None
    idx = np.flatnonzero(within)
    return int(idx[np.argmin(cost[idx])])


# --------------------------------------------------------------------------
# snakemake speed_accuracy
# --------------------------------------------------------------------------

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
    ds = xr.Dataset(data, coords={"point": np.arange(n)},
                    attrs={"title": f"sphablate study {plan.study}: speed/accuracy sweep",
                           "study": plan.study, "tolerance": float(plan.config["speed_accuracy"].get("tolerance", 0.02)),
                           "wall_time_note": "solver wall time of each run (attribute wall_time_s), not the job's",
                           "Conventions": "CF-1.8"})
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
    import xarray as xr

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
        out["extrapolation_error"] = ("sequence", np.array([c.error for *_, c in seq]),
                                      {"units": "um", "long_name": "GCI (Fs 1.25) of the finest depth; the spread when not monotone"})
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
            caveat = ("" if conv.reference_kind in ("richardson", "exact") and (conv.asymptotic or conv.status == "exact")
                      else f"NOT CONVERGED ({conv.status}; reference = {conv.reference_kind}), provisional: ")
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
    out.attrs["cost"] = (f"recommendation by {cost_name}" + (" (neighbour pairs x steps: deterministic, independent of "
                         "the machine's load; wall times on a loaded machine are noisy)" if cost_name == "pair_steps" else ""))
    out.attrs["base_setting"] = json.dumps({"smoothing_length_ratio": base_setting[0],
                                            "max_time_step_s": base_setting[1], "reduce": bool(base_setting[2])})
    return out


# --------------------------------------------------------------------------
# snakemake stability
# --------------------------------------------------------------------------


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
    tol_T = float(scene.get("numerics.max_temperature_change_K"))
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
           "end_time_ns": scene.end_time_s * 1e9, "max_time_step_s": float(scene.get("numerics.max_time_step_s")),
           "floor_steps": int(math.ceil(round(scene.end_time_s / scene.get("numerics.max_time_step_s"), 6)))}
    if expect_zero_depth:
        row["zero_ok"] = bool(depth == 0.0 and removed == 0 and mass_ok
                              and float(ds["evaporation_latent_energy"]) == 0.0 and float(ds["ejected_enthalpy"]) == 0.0)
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
