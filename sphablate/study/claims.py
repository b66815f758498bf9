"""The paper's claims C5-C8 tested on the model's runs (docs/physics_notes.md Sec. 3; Zhong et al. 2024, Secs 4-5).

The tests are pure (xarray / pandas in, a :class:`ClaimResult` out) and tested on synthetic cubes in
``tests/test_ablation.py``; the ablation report runs them on the variants' depth cube, the uncertainty
study on every band sample (:func:`sphablate.study.uncertainty.claims_across_band`):

- :func:`onset` / :func:`check_c5` -- where phase explosion starts (claim C5);
- :func:`mechanism_table` / :func:`check_c6` -- which removal mechanism dominates below and
  above ~1 GW/cm2 (claim C6);
- :func:`linear_fit` / :func:`check_c7` -- is the 0.5 ns depth linear in intensity (claim C7);
- :func:`check_c8` -- 515 nm, 10 ns, 7.5 J/cm2: recession mainly after the pulse peak, slower heating above
  0.8 Tc (claim C8, on one run's observables);
- :func:`claims` -- C5-C7 with their settings (:data:`DEFAULT_CLAIMS`); :func:`scorecard` -- per reading.

Each test returns a :class:`ClaimResult` whose ``statement`` is written from the computed numbers, and whose
``agrees`` is True, False, or None when the runs cannot decide (say, no run in range).
"""

from __future__ import annotations

import copy
import math
from dataclasses import asdict, dataclass, field

import numpy as np
import pandas as pd
import xarray as xr

__all__ = ["C8_DEFAULTS", "DEFAULT_CLAIMS", "SCORECARD_READINGS", "ClaimResult", "check_c5", "check_c6", "check_c7",
           "check_c8", "claim_settings", "claims", "intensity_GW_cm2", "intensity_on_cube", "linear_fit",
           "mechanism_table", "onset", "onset_table", "scorecard"]

#: Settings of the claim tests (override any of them with the config's ``ablation.claims``).
DEFAULT_CLAIMS = {
    "C5": {
        "dataset": "colina2011_1064nm_35ns",
        "variant": "full",
        "claim_fluences_J_cm2": [12.9, 17.4],  # PE depth 0 at the first, 0.2 um at the second
        "claim_depth_um": 0.2,
        "threshold_um": 1e-3,  # a phase-explosion depth above this counts as started
    },
    "C6": {
        "datasets": "all",
        "variant": "full",
        "intensity_GW_cm2": 1.0,
        "min_depth_um": 1e-3,  # runs removing less than this are left out (no mechanism)
        "tolerance": 0.05,  # a fall of the PE share by more than this is a decrease
    },
    "C7": {
        "dataset": "lutey2013_1064nm_0p5ns",
        "variant": "full",
        "fluence_range_J_cm2": [5.0, 20.0],
        "min_r2": 0.98,  # R^2 of the straight line at or above this counts as linear
    },
}


def claim_settings(overrides: dict | None) -> dict:
    """:data:`DEFAULT_CLAIMS` updated by ``overrides`` (the config's ``ablation.claims``); KeyError naming an unknown
    claim or setting."""
    merged = copy.deepcopy(DEFAULT_CLAIMS)
    for claim, values in (overrides or {}).items():
        if claim not in merged:
            raise KeyError(f"ablation.claims: unknown claim {claim!r} (claims: {', '.join(merged)})")
        unknown = [k for k in values if k not in merged[claim]]
        if unknown:
            raise KeyError(f"ablation.claims.{claim}: unknown setting(s) {', '.join(unknown)} "
                           f"(settings: {', '.join(merged[claim])})")
        merged[claim].update(values)
    return merged


# --------------------------------------------------------------------------
# intensity
# --------------------------------------------------------------------------


def intensity_GW_cm2(fluence_J_cm2, pulse_window_ns):
    """Peak intensity I_max [GW/cm2] of the Eq. 12 pulse of window tau [ns]: 2.154 F / tau.

    Uses :func:`sphablate.physics.laser.peak_intensity` (so the factor is the solver's).

    >>> round(float(intensity_GW_cm2(5.0, 0.5)), 1), round(float(intensity_GW_cm2(17.4, 35)), 2)
    (21.5, 1.07)
    """
    from sphablate.physics.laser import peak_intensity

    factor = peak_intensity(1.0, 1.0)  # I_max per unit F / tau
    # J/cm2 per ns = GW/cm2
    return factor * np.asarray(fluence_J_cm2, dtype=float) / np.asarray(pulse_window_ns, dtype=float)


def intensity_on_cube(depths: xr.Dataset) -> xr.DataArray:
    """I_max [GW/cm2] on (dataset, fluence)."""
    values = intensity_GW_cm2(depths["fluence"].values[None, :], depths["pulse_window_ns"].values[:, None])
    return xr.DataArray(values, dims=("dataset", "fluence"),
                        coords={"dataset": depths["dataset"], "fluence": depths["fluence"]},
                        attrs={"units": "GW/cm2", "long_name": "peak intensity 2.154 F / tau (tau the Eq. 12 window)"})


def verdict_word(agrees: bool | None) -> str:
    """``agrees``, ``DISAGREES`` or ``undecided`` (None) as the reports print a claim's verdict."""
    return {True: "agrees", False: "DISAGREES", None: "undecided"}[agrees]


@dataclass
class ClaimResult:
    """The outcome of one claim test.

    Attributes
    ----------
    claim : str
        ``C5``, ``C6`` or ``C7`` (docs/physics_notes.md Sec. 3).
    text : str
        The claim as the paper states it.
    agrees : bool or None
        Whether the model's runs bear it out; None when the runs cannot decide.
    statement : str
        One paragraph written from the numbers (what the report prints).
    numbers : dict
        The computed values behind the statement (JSON-serialisable).
    """

    claim: str
    text: str
    agrees: bool | None
    statement: str
    numbers: dict = field(default_factory=dict)

    @property
    def verdict(self) -> str:
        return verdict_word(self.agrees)

    def to_dict(self) -> dict:
        out = asdict(self)
        out["verdict"] = self.verdict
        return out


def _f(x, digits=3) -> str:
    """Format a number for a statement (``n/a`` for NaN/None)."""
    if x is None or (isinstance(x, float) and not np.isfinite(x)):
        return "n/a"
    return f"{x:.{digits}g}"


def onset(fluence, depth, threshold: float = 1e-3) -> dict:
    """Where a depth (e.g. the phase-explosion part) first exceeds ``threshold`` along fluence.

    Parameters
    ----------
    fluence, depth : array-like
        Simulated fluences [J/cm2] and depths [um]; NaN entries are dropped; sorted here.
    threshold : float
        Depth [um] above which the mechanism counts as started.

    Returns
    -------
    dict
        ``status``: ``"within"`` (started between two simulated fluences), ``"below_range"``
        (already at the lowest), ``"not_reached"`` (never) or ``"no_runs"``; ``lower`` (the
        highest fluence below the onset with depth <= threshold, None if none), ``upper`` (the
        first fluence with depth > threshold, None if none), ``estimate`` (their midpoint),
        ``resolution`` (half their distance: the estimate is +/- this) and ``n_runs``.
    """
    f = np.asarray(fluence, dtype=float)
    d = np.asarray(depth, dtype=float)
    ok = np.isfinite(f) & np.isfinite(d)
    f, d = f[ok], d[ok]
    order = np.argsort(f)
    f, d = f[order], d[order]
    out = {"status": "no_runs", "lower": None, "upper": None, "estimate": None, "resolution": None,
           "n_runs": int(len(f))}
    if not len(f):
        return out
    above = np.flatnonzero(d > threshold)
    if not len(above):
        out.update(status="not_reached", lower=float(f[-1]))
        return out
    first = int(above[0])
    out["upper"] = float(f[first])
    if first == 0:
        out["status"] = "below_range"
        return out
    out.update(status="within", lower=float(f[first - 1]),
               estimate=0.5 * float(f[first - 1] + f[first]), resolution=0.5 * float(f[first] - f[first - 1]))
    return out


def _describe_onset(o: dict) -> str:
    if o["status"] == "within":
        return (f"between {_f(o['lower'])} and {_f(o['upper'])} J/cm2 (estimate {_f(o['estimate'])} "
                f"+/- {_f(o['resolution'], 2)} J/cm2, the half-spacing of the simulated fluences)")
    if o["status"] == "below_range":
        return f"at or below the lowest simulated fluence, {_f(o['upper'])} J/cm2"
    if o["status"] == "not_reached":
        return f"none at any simulated fluence (up to {_f(o['lower'])} J/cm2)"
    return "undetermined (no runs)"


def onset_table(depths: xr.Dataset, dataset: str, variable: str = "depth_phase_explosion",
                threshold: float = 1e-3) -> pd.DataFrame:
    """:func:`onset` of ``variable`` for every variant of one dataset (one row per variant)."""
    rows = []
    for variant in depths["variant"].values:
        d = depths[variable].sel(dataset=dataset, variant=variant)
        o = onset(d["fluence"].values, d.values, threshold)
        if o["n_runs"]:
            rows.append({"variant": str(variant), **o})
    return pd.DataFrame(rows).set_index("variant")


def check_c5(depths: xr.Dataset, dataset: str = "colina2011_1064nm_35ns", variant: str = "full",
            claim_fluences_J_cm2=(12.9, 17.4), claim_depth_um: float = 0.2,
            threshold_um: float = 1e-3) -> ClaimResult:
    """C5: at 35 ns / 1064 nm the phase-explosion depth rises from 0 to 0.2 um between 12.9 and 17.4 J/cm2.

    The onset is located with :func:`onset` on the simulated fluences. The model agrees when
    the phase-explosion depth is zero (<= ``threshold_um``) at every simulated fluence up to
    the first claim fluence and positive at the second (interpolated linearly between
    simulated fluences if it was not simulated). The depth at the second fluence is given
    against the paper's 0.2 um.
    """
    lo, hi = (float(x) for x in claim_fluences_J_cm2)
    text = (f"35 ns, 1064 nm: phase-explosion depth rises from 0 to {claim_depth_um:g} um between "
            f"{lo:g} and {hi:g} J/cm2")
    if dataset not in depths["dataset"].values:
        return ClaimResult("C5", text, None, f"Dataset {dataset} is not in the ablation study: C5 not tested.")
    pe = depths["depth_phase_explosion"].sel(dataset=dataset, variant=variant)
    f, d = pe["fluence"].values, pe.values
    ok = np.isfinite(d)
    f, d = f[ok], d[ok]
    o = onset(f, d, threshold_um)
    numbers = {"dataset": dataset, "variant": variant, "onset": o, "threshold_um": threshold_um,
               "fluences_J_cm2": f.tolist(), "depth_phase_explosion_um": d.tolist()}
    if not len(f):
        return ClaimResult("C5", text, None, f"No {variant} runs for {dataset}: C5 not tested.", numbers)
    at_hi = float(np.interp(hi, f, d)) if f.min() <= hi <= f.max() else np.nan
    below = d[f <= lo + 1e-9]
    zero_below = bool(len(below) == 0 or (below <= threshold_um).all())
    numbers.update(depth_at_upper_claim_fluence_um=at_hi, zero_up_to_lower_claim_fluence=zero_below,
                   upper_claim_fluence_simulated=bool(np.isclose(f, hi).any()))
    decided = np.isfinite(at_hi)
    agrees = (zero_below and at_hi > threshold_um) if decided else None
    statement = (f"Phase-explosion onset in the {variant} model ({len(f)} runs from {_f(f.min())} to "
                 f"{_f(f.max())} J/cm2): {_describe_onset(o)}. ")
    if decided:
        how = "simulated" if numbers["upper_claim_fluence_simulated"] else "interpolated"
        statement += (f"Its depth at {hi:g} J/cm2 is {_f(at_hi, 2)} um ({how}) against the paper's "
                      f"{claim_depth_um:g} um")
        statement += (f", and zero up to {lo:g} J/cm2. " if zero_below
                      else f", but already {_f(float(below.max()), 2)} um at or below {lo:g} J/cm2. ")
    statement += {True: "The model agrees with C5.",
                  False: f"The model DISAGREES with C5: the onset is not between {lo:g} and {hi:g} J/cm2.",
                  None: f"C5 is undecided: {hi:g} J/cm2 is outside the simulated fluences."}[agrees]
    return ClaimResult("C5", text, agrees, statement, numbers)


def mechanism_table(depths: xr.Dataset, variant: str = "full", datasets="all",
                    min_depth_um: float = 1e-3) -> pd.DataFrame:
    """Which mechanism removed more, run by run: one row per (dataset, fluence) of ``variant``.

    Columns: ``dataset``, ``fluence_J_cm2``, ``intensity_GW_cm2`` (I_max), ``depth_um``,
    ``phase_explosion_um``, ``evaporation_um``, ``pe_share`` (phase explosion / (phase
    explosion + evaporation)) and ``dominant`` (``phase explosion``, ``evaporation`` or
    ``none`` when the run removes less than ``min_depth_um``). Sorted by intensity.
    """
    names = list(depths["dataset"].values) if datasets == "all" else list(datasets)
    intensity = intensity_on_cube(depths)
    rows = []
    for dataset in names:
        sel = depths.sel(dataset=dataset, variant=variant)
        for k, fluence in enumerate(depths["fluence"].values):
            total = float(sel["ablation_depth"].values[k])
            if not np.isfinite(total):
                continue
            pe = float(sel["depth_phase_explosion"].values[k])
            ev = float(sel["depth_evaporation"].values[k])
            removed = pe + ev
            share = pe / removed if removed > min_depth_um else np.nan
            dominant = "none" if not removed > min_depth_um else ("phase explosion" if share > 0.5 else "evaporation")
            rows.append({"dataset": str(dataset), "fluence_J_cm2": float(fluence),
                         "intensity_GW_cm2": float(intensity.sel(dataset=dataset).values[k]),
                         "depth_um": total, "phase_explosion_um": pe, "evaporation_um": ev,
                         "pe_share": share, "dominant": dominant})
    table = pd.DataFrame(rows, columns=["dataset", "fluence_J_cm2", "intensity_GW_cm2", "depth_um",
                                        "phase_explosion_um", "evaporation_um", "pe_share", "dominant"])
    return table.sort_values("intensity_GW_cm2").reset_index(drop=True)


def check_c6(depths: xr.Dataset, datasets="all", variant: str = "full", intensity_GW_cm2: float = 1.0,
            min_depth_um: float = 1e-3, tolerance: float = 0.05) -> ClaimResult:
    """C6: evaporation dominates below ~1 GW/cm2; phase explosion dominates increasingly above.

    From :func:`mechanism_table` (runs that remove material). The model agrees when every run
    below ``intensity_GW_cm2`` is evaporation-dominated, most runs above it are
    phase-explosion-dominated, and within each dataset the phase-explosion share does not
    fall (by more than ``tolerance``) as the intensity rises above it. The crossover (the
    lowest I_max at which phase explosion dominates, with the highest evaporation-dominated
    I_max below it) is given pooled over the datasets and per dataset.
    """
    text = f"Evaporation dominates below ~{intensity_GW_cm2:g} GW/cm2; phase explosion dominates increasingly above"
    table = mechanism_table(depths, variant, datasets, min_depth_um)
    active = table[table["dominant"] != "none"]
    below = active[active["intensity_GW_cm2"] < intensity_GW_cm2]
    above = active[active["intensity_GW_cm2"] >= intensity_GW_cm2]
    n_ev_below = int((below["dominant"] == "evaporation").sum())
    n_pe_above = int((above["dominant"] == "phase explosion").sum())
    falls = []
    for dataset, part in above.groupby("dataset"):
        share = part.sort_values("intensity_GW_cm2")["pe_share"].to_numpy()
        if len(share) > 1 and (np.diff(share) < -tolerance).any():
            falls.append(str(dataset))

    def crossover(part):
        pe = part[part["dominant"] == "phase explosion"]
        if pe.empty:
            return None, None
        first = float(pe["intensity_GW_cm2"].min())
        ev = part[(part["dominant"] == "evaporation") & (part["intensity_GW_cm2"] < first)]
        return (float(ev["intensity_GW_cm2"].max()) if not ev.empty else None), first

    pooled = crossover(active)
    per_dataset = {str(d): dict(zip(("evaporation_up_to", "phase_explosion_from"), crossover(p)))
                   for d, p in active.groupby("dataset")}
    numbers = {"variant": variant, "threshold_GW_cm2": intensity_GW_cm2, "n_runs_below": int(len(below)),
               "n_evaporation_dominated_below": n_ev_below, "n_runs_above": int(len(above)),
               "n_phase_explosion_dominated_above": n_pe_above, "pe_share_falls_in": falls,
               "crossover_GW_cm2": {"evaporation_up_to": pooled[0], "phase_explosion_from": pooled[1]},
               "crossover_per_dataset_GW_cm2": per_dataset,
               "n_runs_without_removal": int((table["dominant"] == "none").sum())}
    if active.empty or (below.empty and above.empty):
        return ClaimResult("C6", text, None, "No run removed material: C6 not tested.", numbers)
    ok_below = n_ev_below == len(below)
    ok_above = (len(above) > 0 and n_pe_above > len(above) / 2) and not falls
    agrees = (ok_below and ok_above) if len(below) and len(above) else None
    parts = [f"Below {intensity_GW_cm2:g} GW/cm2 evaporation dominates in {n_ev_below} of {len(below)} runs "
             f"that remove material; at or above it phase explosion dominates in {n_pe_above} of {len(above)}."]
    if pooled[1] is not None:
        lo = (f"evaporation dominates up to {_f(pooled[0])} GW/cm2 below that" if pooled[0] is not None
              else "no run below that is evaporation-dominated")
        parts.append(f"Pooled over the datasets, phase explosion first dominates at {_f(pooled[1])} GW/cm2 and "
                     f"{lo}.")
    else:
        parts.append("Phase explosion dominates in no run.")
    if falls:
        parts.append(f"The phase-explosion share falls with rising intensity in {', '.join(falls)}.")
    if agrees is True:
        parts.append("The model agrees with C6.")
    elif agrees is False:
        why = []
        if not ok_below:
            why.append(f"{len(below) - n_ev_below} run(s) below {intensity_GW_cm2:g} GW/cm2 are "
                       "phase-explosion dominated")
        if len(above) and not n_pe_above > len(above) / 2:
            why.append(f"evaporation still dominates {len(above) - n_pe_above} of {len(above)} runs above it")
        if falls:
            why.append("the phase-explosion share does not rise with intensity everywhere")
        parts.append("The model DISAGREES with C6: " + "; ".join(why) + ".")
    else:
        parts.append(f"C6 is undecided: no runs {'below' if not len(below) else 'above'} "
                     f"{intensity_GW_cm2:g} GW/cm2 remove material.")
    return ClaimResult("C6", text, agrees, " ".join(parts), numbers)


def linear_fit(x, y) -> dict:
    """Least-squares straight line y = slope x + intercept with R^2 (NaNs dropped).

    Returns ``slope``, ``intercept``, ``r2`` (1 - SS_res / SS_tot; 1.0 when y is constant
    and fitted exactly), ``max_abs_residual`` and ``n``; NaN values when n < 2.

    >>> fit = linear_fit([1, 2, 3], [2, 4, 6]); round(fit["slope"], 6), round(fit["r2"], 6)
    (2.0, 1.0)
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    out = {"slope": np.nan, "intercept": np.nan, "r2": np.nan, "max_abs_residual": np.nan, "n": int(len(x))}
    if len(x) < 2 or np.ptp(x) == 0:
        return out
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (slope * x + intercept)
    ss_tot = float(((y - y.mean()) ** 2).sum())
    ss_res = float((residual ** 2).sum())
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else (1.0 if ss_res < 1e-24 else 0.0)
    out.update(slope=float(slope), intercept=float(intercept), r2=float(r2),
               max_abs_residual=float(np.abs(residual).max()))
    return out


def check_c7(depths: xr.Dataset, dataset: str = "lutey2013_1064nm_0p5ns", variant: str = "full",
            fluence_range_J_cm2=(5.0, 20.0), min_r2: float = 0.98) -> ClaimResult:
    """C7: at 0.5 ns / 1064 nm, 5-20 J/cm2, the predicted depth is linear in intensity.

    Fits :func:`linear_fit` of the depth [um] against I_max [GW/cm2] over the runs in the
    fluence range (ends included). The model agrees when R^2 >= ``min_r2`` with at least
    three runs; two runs (or fewer) cannot decide.
    """
    lo, hi = (float(x) for x in fluence_range_J_cm2)
    text = f"0.5 ns, 1064 nm, {lo:g}-{hi:g} J/cm2: the predicted depth is linear in intensity"
    if dataset not in depths["dataset"].values:
        return ClaimResult("C7", text, None, f"Dataset {dataset} is not in the ablation study: C7 not tested.")
    d = depths["ablation_depth"].sel(dataset=dataset, variant=variant)
    f = d["fluence"].values
    keep = np.isfinite(d.values) & (f >= lo - 1e-9) & (f <= hi + 1e-9)
    tau = float(depths["pulse_window_ns"].sel(dataset=dataset))
    intensity = intensity_GW_cm2(f[keep], tau)
    fit = linear_fit(intensity, d.values[keep])
    numbers = {"dataset": dataset, "variant": variant, "fluences_J_cm2": f[keep].tolist(),
               "intensity_GW_cm2": intensity.tolist(), "depth_um": d.values[keep].tolist(), **fit,
               "slope_units": "um per GW/cm2", "min_r2": min_r2}
    if fit["n"] < 3:
        return ClaimResult("C7", text, None,
                           f"Only {fit['n']} {variant} run(s) between {lo:g} and {hi:g} J/cm2: a line "
                           "through two points says nothing about linearity; C7 is undecided.", numbers)
    agrees = bool(fit["r2"] >= min_r2)
    depth = d.values[keep]
    statement = (f"Over {fit['n']} runs from {_f(f[keep].min())} to {_f(f[keep].max())} J/cm2 "
                 f"(I_max {_f(intensity.min())}-{_f(intensity.max())} GW/cm2) the {variant} model's depth goes "
                 f"from {_f(float(depth.min()), 2)} to {_f(float(depth.max()), 2)} um; the straight line has slope "
                 f"{_f(fit['slope'])} um per GW/cm2, intercept {_f(fit['intercept'], 2)} um, R^2 = {fit['r2']:.4f} "
                 f"(largest residual {_f(fit['max_abs_residual'], 2)} um). ")
    statement += (f"R^2 >= {min_r2:g}: the model agrees with C7." if agrees
                  else f"R^2 < {min_r2:g}: the model DISAGREES with C7 (the depth is not linear in intensity).")
    if fit["n"] == 3:
        statement += " (Three runs only: weak evidence either way.)"
    return ClaimResult("C7", text, agrees, statement, numbers)


def claims(depths: xr.Dataset, settings: dict | None = None) -> dict:
    """Run the C5, C6 and C7 tests with :data:`DEFAULT_CLAIMS` updated by ``settings``.

    Returns ``{"C5": ClaimResult, "C6": ..., "C7": ...}``.
    """
    s = claim_settings(settings)
    c5 = s["C5"]
    c6 = s["C6"]
    c7 = s["C7"]
    return {
        "C5": check_c5(depths, c5["dataset"], c5["variant"], c5["claim_fluences_J_cm2"], c5["claim_depth_um"],
                      c5["threshold_um"]),
        "C6": check_c6(depths, c6["datasets"], c6["variant"], c6["intensity_GW_cm2"], c6["min_depth_um"],
                      c6["tolerance"]),
        "C7": check_c7(depths, c7["dataset"], c7["variant"], c7["fluence_range_J_cm2"], c7["min_r2"]),
    }


#: the readings the scorecard sets side by side: the prediction (variant full) and the paper's literal box
SCORECARD_READINGS = {"full": "prediction (converged, 1D column without side walls)",
                      "paper_box": "the paper's 4.8 um box with cold sides, 0.2 um, its rule"}


def scorecard(depths: xr.Dataset, settings: dict | None = None, readings: dict | None = None) -> pd.DataFrame:
    """The claims C5-C7 on each reading's runs side by side (one row per claim and reading).

    ``readings`` maps a variant of ``depths`` to its description (default :data:`SCORECARD_READINGS`; readings the
    cube lacks are left out). Columns ``claim``, ``reading``, ``variant``, ``verdict`` (agrees, disagrees,
    undecided), ``statement`` (the numbers behind it).
    """
    readings = readings or SCORECARD_READINGS
    s = claim_settings(settings)
    rows = []
    for variant, description in readings.items():
        if variant not in depths["variant"].values:
            continue
        results = claims(depths, {claim: {**s[claim], "variant": variant} for claim in ("C5", "C6", "C7")})
        for name, result in results.items():
            rows.append({"claim": name, "reading": description, "variant": variant, "verdict": result.verdict,
                         "statement": result.statement})
    return pd.DataFrame(rows, columns=["claim", "reading", "variant", "verdict", "statement"])


#: what C8 says (Zhong et al. 2024, Sec. 4)
C8_TEXT = ("10 ns, 515 nm, 7.5 J/cm2: surface recession occurs mainly after 5 ns; between 0.8 and 0.91 Tc "
           "the surface heats more slowly")
#: the settings of C8: its run and when it cannot decide
C8_DEFAULTS = {"dataset": "lutey2013_515nm_10ns_single", "fluence_J_cm2": 7.5, "min_depth_um": 1e-3,
               "min_rise_Tc": 0.02}


def check_c8(v: dict | None, settings: dict) -> ClaimResult:
    """C8 on one run's observables ``v`` (None: no such run): recession mainly after the pulse peak, and slower
    surface heating from 0.8 Tc (up to 0.91 Tc or the peak, if lower) than from 0.7 to 0.8 Tc.

    ``v`` holds ``ablation_depth``, ``depth_at_pulse_peak`` [um], ``time_to_0p7_Tc``, ``time_to_0p8_Tc``,
    ``time_to_0p91_Tc``, ``time_of_peak_temperature`` [s], ``peak_surface_temperature``, ``critical_temperature_K``
    [K]; ``settings`` :data:`C8_DEFAULTS` (``min_depth_um``: less removed is undecided; ``min_rise_Tc``: a surface
    peaking less than this above 0.8 Tc is undecided).
    """
    if v is None:
        return ClaimResult("C8", C8_TEXT, None, f"no run of {settings['dataset']} at {settings['fluence_J_cm2']:g} "
                           "J/cm2")
    v = dict(v)
    if not v["ablation_depth"] > settings["min_depth_um"]:
        return ClaimResult("C8", C8_TEXT, None, "nothing removed", v)
    v["recession_after_peak"] = 1.0 - v["depth_at_pulse_peak"] / v["ablation_depth"]
    peak = v["peak_surface_temperature"] / v["critical_temperature_K"]
    if not math.isfinite(v["time_to_0p8_Tc"]) or peak < 0.8 + settings["min_rise_Tc"]:
        return ClaimResult("C8", C8_TEXT, None, "the surface does not heat beyond 0.8 Tc", v)
    top = min(0.91, peak)
    t_top = v["time_to_0p91_Tc"] if peak >= 0.91 else v["time_of_peak_temperature"]
    v["heating_rate_ratio"] = ((top - 0.8) / (t_top - v["time_to_0p8_Tc"])) / (
        0.1 / (v["time_to_0p8_Tc"] - v["time_to_0p7_Tc"]))
    return ClaimResult("C8", C8_TEXT, bool(v["recession_after_peak"] > 0.5 and v["heating_rate_ratio"] < 1.0),
                       "", v)
