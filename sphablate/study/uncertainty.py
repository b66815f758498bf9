"""The uncertainty study (config ``uncertainty:``): bands and Sobol' indices of the inputs the paper does not give.

``snakemake uncertainty`` -> ``results/<study>/uncertainty.nc`` and ``reports/<study>/uncertainty.html``;
Figs 7-10 and ``metrics.csv`` use the bands when the config has the section (docs/uncertainty.md).

Inputs as data
--------------
Each entry of ``uncertainty.inputs`` is one uncertain input::

    critical_temperature:
      key: material_parameters.critical_temperature_K      # the scene key the sampled value goes to
      distribution: {name: truncnorm, mean: 6700, sd: 400, lower: 5900, upper: 7500}
      source: "Morel et al. 2009: 6700 +/- 800 K"

Distributions: ``uniform`` / ``loguniform`` (``lower``, ``upper``), ``normal`` (``mean``, ``sd``),
``truncnorm`` (``mean``, ``sd``, ``lower``, ``upper``) and ``categorical`` (``values``, equally
likely). A bound may be ``material``: the value the scene has without the override (e.g. the
material's ideal solid reflectivity at each dataset's wavelength). Instead of ``key``, ``mix``
maps several keys linearly, ``{key: [value at 0, value at 1]}``, from a sample in [0, 1]
(lg P_v = A0 - B0/T is linear in A0 and B0, so a uniform mix of the handbook and the printed
constants is a log-uniform vapour pressure between the two at every T); ``set`` fixes keys for
every sample (e.g. ``vapour_pressure_constants: paper``, so the mixed constants are the ones used).

Design and propagation
----------------------
Row 0 is the nominal run (no override: the study's deterministic scene). Then ``band_samples``
points of a scrambled Sobol' sequence (:func:`sphablate.analysis.sensitivity.band_design`) for the
bands, then the Saltelli design of ``sobol_base_samples`` N, N (D + 2) rows
(:func:`~sphablate.analysis.sensitivity.saltelli_design`) for the indices. Each row's unit
coordinates go through its input's inverse CDF (``scipy.stats``). Every row runs at every fluence of
its dataset's grid (``fluence_points`` over the card's range, ``extra_fluences``, the measured
fluences) in the prediction's geometry and at the spacing the nominal prediction converged at
(:mod:`sphablate.prediction`: the study's ``full`` prediction at that fluence, a run of this plan,
:attr:`UncertaintyPlan.runs`), in a column as deep as the sample's own recession bound requires: the
band and the prediction are one quantity, and the band's discretisation error is the prediction's.
Runs of one condition go in jobs of at most ``runs_per_job`` (``workflow/rules/uncertainty.smk``);
each job writes one part file.

Outputs
-------
:func:`collect_uncertainty` builds ``uncertainty.nc`` on (sample, dataset, fluence): depth and its
split, the sampled inputs, the quantiles of the band rows, and the first-order and total indices
with their confidence intervals per (dataset, fluence) and per fluence band (the mean depth over a
contiguous part of the dataset's grid). :func:`claims_across_band` runs the claim tests C5-C8 on
every band sample.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sphablate.schema import merge, undot

from .plan import (
    PREDICTION,
    Plan,
    RunSet,
    StudyError,
    _selected_ids,
    dataset_scene,
    fluence_grid,
    make_plan,
    simulated_fluence,
    validated_scene,
)

__all__ = ["DISTRIBUTIONS", "MATERIAL", "Input", "Job", "UncertaintyPlan", "claims_across_band",
           "collect_uncertainty", "make_uncertainty_plan", "parse_inputs", "run_job", "run_scene", "sample_scene"]

#: distribution name -> its parameters
DISTRIBUTIONS = {
    "uniform": ("lower", "upper"),
    "loguniform": ("lower", "upper"),
    "normal": ("mean", "sd"),
    "truncnorm": ("mean", "sd", "lower", "upper"),
    "categorical": ("values",),
}
#: a bound that stands for the scene's own value without the override
MATERIAL = "material"
#: design row kinds
NOMINAL, BAND, SALTELLI = "nominal", "band", "saltelli"
#: the quantiles of the band [1]
QUANTILES = (0.05, 0.5, 0.95)
#: per-run values of a part file -> (units, long name); depths in um
RUN_OUTPUTS = {
    "ablation_depth": ("um", "ablation depth on the beam axis at the end of the run"),
    "depth_phase_explosion": ("um", "part of the depth removed by phase explosion"),
    "depth_evaporation": ("um", "part of the depth removed by evaporation"),
    "peak_surface_temperature": ("K", "highest surface temperature on the beam axis"),
    "energy_balance_error": ("1", "relative error of the run's energy audit"),
    "depth_limited_by_box": ("1", "1: the removal front reached the bottom of the box"),
    "critical_temperature_K": ("K", "critical temperature of the run's material"),
    "depth_at_pulse_peak": ("um", "ablation depth on the beam axis at the pulse peak (tau / 2; C8)"),
    "time_to_0p7_Tc": ("s", "first time the axis surface reaches 0.7 Tc (NaN: never; C8)"),
    "time_to_0p8_Tc": ("s", "first time the axis surface reaches 0.8 Tc (NaN: never; C8)"),
    "time_to_0p91_Tc": ("s", "first time the axis surface reaches 0.91 Tc (NaN: never; C8)"),
    "time_of_peak_temperature": ("s", "time of the highest axis surface temperature (C8)"),
    "wall_time_s": ("s", "solver wall time of the run"),
}


# --------------------------------------------------------------------------
# inputs
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class Input:
    """One uncertain input (an entry of ``uncertainty.inputs``)."""

    name: str
    distribution: dict
    key: str | None = None
    mix: dict | None = None
    set: dict | None = None
    source: str = ""

    @property
    def categorical(self) -> bool:
        return self.distribution["name"] == "categorical"

    def bounds(self, nominal: dict) -> dict:
        """The distribution's parameters with ``material`` bounds replaced by the nominal scene's value."""
        out = dict(self.distribution)
        for name in ("lower", "upper"):
            if out.get(name) == MATERIAL:
                out[name] = _resolved_value(self.key, nominal)
        return out

    def value(self, u: float, nominal: dict):
        """The input's value at unit coordinate ``u`` in [0, 1] (its inverse CDF)."""
        from scipy import stats

        d = self.bounds(nominal)
        u = min(max(float(u), 0.0), 1.0 - 1e-12)
        name = d["name"]
        if name == "categorical":
            return d["values"][min(int(u * len(d["values"])), len(d["values"]) - 1)]
        if name == "uniform":
            return float(d["lower"] + u * (d["upper"] - d["lower"]))
        if name == "loguniform":
            return float(math.exp(math.log(d["lower"]) + u * (math.log(d["upper"]) - math.log(d["lower"]))))
        if name == "normal":
            return float(stats.norm.ppf(max(u, 1e-12), d["mean"], d["sd"]))
        a, b = (d["lower"] - d["mean"]) / d["sd"], (d["upper"] - d["mean"]) / d["sd"]
        return float(stats.truncnorm.ppf(u, a, b, loc=d["mean"], scale=d["sd"]))

    def overrides(self, value) -> dict:
        """The dotted scene keys the value sets (``key``, the ``mix`` keys, the ``set`` keys)."""
        out = dict(self.set or {})
        if self.key is not None:
            out[self.key] = value
        for key, (at0, at1) in (self.mix or {}).items():
            out[key] = float(at0 + value * (at1 - at0))
        return out


def _resolved_value(key: str, scene: dict):
    """The value a (validated) scene has for a dotted key, or the material's where the scene leaves it null."""
    from sphablate import materials

    parts = key.split(".")
    if parts[0] == "material_parameters":
        given = (scene.get("material_parameters") or {}).get(parts[1])
        return given if given is not None else materials.load(scene["material"]).parameters[parts[1]]
    value = scene
    for part in parts:
        value = value[part]
    if value is None and key == "laser.solid_reflectivity":
        from sphablate.scene import Scene

        return Scene.from_dict(scene).solid_reflectivity()
    return value


def parse_inputs(section: dict, where: str = "uncertainty.inputs") -> list[Input]:
    """The inputs of the section, checked: each error names the field, its value and what is allowed.

    Raises
    ------
    StudyError
        An unknown distribution, a missing or extra parameter, bounds in the wrong order, an input
        with neither or both of ``key`` and ``mix``.
    """
    errors, inputs = [], []
    for name, spec in (section or {}).items():
        at = f"{where}.{name}"
        if not isinstance(spec, dict):
            errors.append(f"{at} = {spec!r}: must be a mapping with key or mix, distribution and source")
            continue
        dist = dict(spec.get("distribution") or {})
        kind = dist.get("name")
        if kind not in DISTRIBUTIONS:
            errors.append(f"{at}.distribution.name = {kind!r}: must be one of {', '.join(DISTRIBUTIONS)}")
            continue
        wanted = set(DISTRIBUTIONS[kind])
        given = set(dist) - {"name"}
        if given != wanted:
            errors.append(f"{at}.distribution: {kind} takes {', '.join(sorted(wanted))}, got "
                          f"{', '.join(sorted(given)) or 'nothing'}")
            continue
        if ("key" in spec) == ("mix" in spec):
            errors.append(f"{at}: give either key (the scene key the value goes to) or mix ({{key: [at 0, at 1]}})")
            continue
        if kind == "categorical":
            if not isinstance(dist["values"], list) or not dist["values"] or "mix" in spec:
                errors.append(f"{at}.distribution.values = {dist['values']!r}: a non-empty list, with key")
                continue
        else:
            numbers = {p: dist[p] for p in DISTRIBUTIONS[kind]}
            bad = [p for p, v in numbers.items()
                   if not (v == MATERIAL and p in ("lower", "upper") and "key" in spec)
                   and not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v))]
            if bad:
                errors.append(f"{at}.distribution.{bad[0]} = {numbers[bad[0]]!r}: must be a number"
                              + (f" or {MATERIAL!r} (the scene's own value)" if bad[0] in ("lower", "upper") else ""))
                continue
            if "sd" in numbers and not numbers["sd"] > 0:
                errors.append(f"{at}.distribution.sd = {numbers['sd']}: must be > 0")
                continue
            lo, hi = numbers.get("lower"), numbers.get("upper")
            if MATERIAL not in (lo, hi) and lo is not None and hi is not None and lo > hi:
                errors.append(f"{at}.distribution: lower = {lo} > upper = {hi}")
                continue
            if kind == "loguniform" and MATERIAL not in (lo, hi) and not lo > 0:
                errors.append(f"{at}.distribution.lower = {lo}: a loguniform needs lower > 0")
                continue
            if kind == "truncnorm" and MATERIAL not in (lo, hi) and not lo < hi:
                errors.append(f"{at}.distribution: a truncnorm needs lower < upper, got {lo}, {hi}")
                continue
        mix = spec.get("mix")
        if mix is not None:
            if not isinstance(mix, dict) or not mix or any(
                    not (isinstance(v, list) and len(v) == 2 and all(isinstance(x, (int, float)) for x in v))
                    for v in mix.values()):
                errors.append(f"{at}.mix = {mix!r}: a mapping of scene keys to [value at 0, value at 1]")
                continue
            mix = {k: (float(v[0]), float(v[1])) for k, v in mix.items()}
        if not str(spec.get("source") or "").strip():
            errors.append(f"{at}.source: missing (where the range comes from, or that it is a bound)")
            continue
        unknown = set(spec) - {"key", "mix", "set", "distribution", "source"}
        if unknown:
            errors.append(f"{at}: unknown field(s) {', '.join(sorted(unknown))} (allowed: key, mix, set, "
                          "distribution, source)")
            continue
        inputs.append(Input(name, dist, spec.get("key"), mix, dict(spec.get("set") or {}), str(spec["source"])))
    if errors:
        raise StudyError("\n".join(errors))
    if not inputs:
        raise StudyError(f"{where}: no inputs (name at least one uncertain input)")
    return inputs


# --------------------------------------------------------------------------
# the plan
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class Job:
    """One workflow job: every fluence of ``samples`` of one condition (rule ``uncertainty_<name>``)."""

    condition: str
    index: int
    samples: tuple

    @property
    def name(self) -> str:
        return f"{self.condition}_{self.index}".replace("-", "_")

    def path(self, root: str) -> str:
        return f"{root}/uncertainty/{self.condition}/part{self.index}.nc"


@dataclass
class Condition:
    """The runs of one simulated condition: its nominal scene (no fluence), fluences and datasets."""

    name: str
    scene: dict
    fluences: list
    datasets: list
    dataset_fluences: dict
    #: the run key of the nominal prediction at each fluence
    predictions: list = None


@dataclass
class UncertaintyPlan:
    """Everything the uncertainty rules need (:func:`make_uncertainty_plan`)."""

    study: str
    inputs: list
    unit: np.ndarray     # (S, D) unit coordinates; row 0 (nominal) NaN
    design: np.ndarray   # (S,) NOMINAL | BAND | SALTELLI
    conditions: dict
    jobs: list
    section: dict
    cards: dict
    #: the nominal predictions (the study's ``full`` variant at every fluence of the plan), by run key
    runs: dict

    def prediction_paths(self, condition: str, root: str) -> list[str]:
        """The nominal predictions of a condition, in the order of its fluences."""
        cond = self.conditions[condition]
        return [self.runs[key].path(root) for key in cond.predictions]

    @property
    def n_runs(self) -> int:
        return len(self.design) * sum(len(c.fluences) for c in self.conditions.values())

    def part_paths(self, root: str | None = None) -> list[str]:
        root = root or f"results/{self.study}"
        return [job.path(root) for job in self.jobs]

    def values(self, condition: str, sample: int) -> dict:
        """Input name -> the value of sample ``sample`` for ``condition`` (None for the nominal row)."""
        nominal = self.conditions[condition].scene
        if self.design[sample] == NOMINAL:
            return {i.name: None for i in self.inputs}
        return {i.name: i.value(self.unit[sample, d], nominal) for d, i in enumerate(self.inputs)}


def sample_overrides(plan: UncertaintyPlan, condition: str, sample: int) -> dict:
    """The dotted scene overrides of one design row ({} for the nominal row)."""
    out: dict = {}
    for inp, value in zip(plan.inputs, plan.values(condition, sample).values()):
        if value is not None:
            out.update(inp.overrides(value))
    return out


def run_scene(scene: dict, overrides: dict, fluence: float) -> dict:
    """``scene`` (no fluence) with a design row's dotted ``overrides`` and ``fluence`` [J/cm2]."""
    return merge(merge(scene, undot(overrides)), {"laser": {"fluence_J_cm2": float(fluence)}})


def sample_scene(plan: UncertaintyPlan, condition: str, sample: int, fluence: float) -> dict:
    """The scene of one run: the condition's nominal scene, the sample's overrides, the fluence."""
    return run_scene(plan.conditions[condition].scene, sample_overrides(plan, condition, sample), fluence)


#: defaults of the section's settings
def make_uncertainty_plan(config: dict, plan: Plan | None = None, basedir: str | Path = ".") -> UncertaintyPlan | None:
    """The runs of the ``uncertainty:`` section (None without it).

    Raises
    ------
    StudyError
        A bad input (:func:`parse_inputs`), an unknown dataset, a sample count that is not a power
        of 2, a sampled scene the solver refuses (checked at both ends of every range).
    """
    from sphablate.analysis.sensitivity import band_design, saltelli_design

    section = config.get("uncertainty")
    if not section:
        return None
    plan = plan or make_plan(config, basedir)
    s = section  # completed with the schema's defaults (sphablate.study.config)
    inputs = parse_inputs(section.get("inputs"))
    n = len(inputs)
    try:
        band = band_design(n, s["band_samples"], seed=int(s["seed"]))
        saltelli = saltelli_design(n, s["sobol_base_samples"], seed=int(s["seed"]) + 1)
    except ValueError as exc:
        raise StudyError(f"uncertainty: {exc}") from None
    unit = np.vstack([np.full((1, n), np.nan), band, saltelli])
    design = np.array([NOMINAL] + [BAND] * len(band) + [SALTELLI] * len(saltelli))

    ids = _selected_ids({"datasets": {"select": s["datasets"]}, "datasets_dir": config["datasets_dir"]},
                        plan.cards)
    extra = section.get("extra_fluences") or {}
    n_points = int(section.get("fluence_points", config["fluence_points"]))
    include_measured = config["include_measured_fluences"]
    conditions: dict = {}
    runs = RunSet(plan.runs)
    full = undot(config["variants"]["full"] or {})
    for dataset in ids:
        card = plan.cards[dataset]
        condition, base = dataset_scene(config, card, dataset)
        base = merge(base, full)
        grid = fluence_grid(card, n_points, card.points()["fluence_J_cm2"].tolist(), include_measured,
                            extra.get(dataset, ()))
        cond = conditions.get(condition)
        if cond is None:
            scene, _ = validated_scene(merge(base, {"laser": {"fluence_J_cm2": grid[0]}}),
                                       f"uncertainty: dataset {dataset}")
            del scene["laser"]["fluence_J_cm2"]
            cond = conditions[condition] = Condition(condition, scene, [], [], {})
        cond.datasets.append(dataset)
        cond.dataset_fluences[dataset] = grid
        cond.fluences = sorted({*cond.fluences, *grid})
    for cond in conditions.values():
        cond.predictions = [runs.add(cond.name, "full", f, merge(cond.scene, {"laser": {"fluence_J_cm2": f}}),
                                     f"uncertainty: the nominal prediction of {cond.name} at {f:g} J/cm2",
                                     kind=PREDICTION, share=True) for f in cond.fluences]
    used = {key for cond in conditions.values() for key in cond.predictions}
    result = UncertaintyPlan(plan.study, inputs, unit, design, conditions, [], s, {d: plan.cards[d] for d in ids},
                             {key: run for key, run in runs.runs.items() if key in used})
    for cond in conditions.values():
        _check_extremes(result, cond)
        per_job = max(1, int(s["runs_per_job"]) // len(cond.fluences))
        for index, start in enumerate(range(0, len(design), per_job)):
            result.jobs.append(Job(cond.name, index, tuple(range(start, min(start + per_job, len(design))))))
    return result


def _check_extremes(plan: UncertaintyPlan, cond: Condition) -> None:
    """Validate the scene at both ends of every input's range (and every category), all others nominal."""
    nominal = cond.scene
    for inp in plan.inputs:
        ends = inp.distribution["values"] if inp.categorical else [inp.value(0.0, nominal), inp.value(1.0, nominal)]
        for value in ends:
            scene = merge(merge(nominal, undot(inp.overrides(value))), {"laser": {"fluence_J_cm2": 1.0}})
            validated_scene(scene, f"uncertainty.inputs.{inp.name} = {value!r} ({cond.name})")


def job_params(plan: UncertaintyPlan, job: Job) -> str:
    """Everything a job runs, as JSON: the rule's params (a change re-runs the job) and the input of
    :func:`run_job` (a job does not plan again): condition, nominal scene, fluences, design rows and
    each row's scene overrides."""
    cond = plan.conditions[job.condition]
    return json.dumps({"condition": job.condition, "index": job.index, "scene": cond.scene,
                       "fluences": cond.fluences, "samples": list(job.samples),
                       "overrides": [sample_overrides(plan, job.condition, s) for s in job.samples]},
                      sort_keys=True)


# --------------------------------------------------------------------------
# the runs of a job
# --------------------------------------------------------------------------


def c8_observables(run, pulse_duration_ns: float) -> dict:
    """What the C8 test needs from a run Dataset of a pulse of ``pulse_duration_ns``: the depth at the pulse
    peak and when the axis surface first reaches 0.7, 0.8 and 0.91 Tc and its peak (NaN: never)."""
    t = run["time"].values
    peak = 0.5 * pulse_duration_ns * 1e-9
    tc = float(run.attrs["critical_temperature_K"])
    temperature = run["surface_temperature"].values

    def first(level):
        above = np.flatnonzero(temperature >= level * tc)
        return float(t[above[0]]) if len(above) else math.nan

    return {"depth_at_pulse_peak": float(np.interp(peak, t, run["depth"].values)) * 1e6,
            "time_to_0p7_Tc": first(0.7), "time_to_0p8_Tc": first(0.8), "time_to_0p91_Tc": first(0.91),
            "time_of_peak_temperature": float(t[int(np.argmax(temperature))])}


def run_job(params: str, spacings_um, progress=None):
    """Simulate every fluence of a job's design rows; the part Dataset on (sample, fluence).

    ``params`` is the job's :func:`job_params`; ``spacings_um`` the spacing the nominal prediction converged at, per
    fluence (each run: :func:`sphablate.prediction.prediction_scene` of the sample's scene at it);
    ``progress(done, total, text)`` is called after each run.
    """
    import xarray as xr

    from sphablate.io import provenance_attrs
    from sphablate.prediction import prediction_scene
    from sphablate.scene import Scene
    from sphablate.solver import simulate

    spec = json.loads(params)
    shape = (len(spec["samples"]), len(spec["fluences"]))
    values = {name: np.full(shape, np.nan) for name in RUN_OUTPUTS}
    total = shape[0] * shape[1]
    for i, (sample, overrides) in enumerate(zip(spec["samples"], spec["overrides"])):
        for k, fluence in enumerate(spec["fluences"]):
            scene = prediction_scene(Scene.from_dict(run_scene(spec["scene"], overrides, fluence)), spacings_um[k])
            run = simulate(scene, check_memory=False)
            for name in ("ablation_depth", "depth_phase_explosion", "depth_evaporation"):
                values[name][i, k] = float(run[name]) * 1e6
            for name in ("peak_surface_temperature", "energy_balance_error"):
                values[name][i, k] = float(run[name])
            for name in ("depth_limited_by_box", "wall_time_s", "critical_temperature_K"):
                values[name][i, k] = float(run.attrs[name])
            for name, value in c8_observables(run, scene.laser.pulse_duration_ns).items():
                values[name][i, k] = value
            if progress:
                progress(i * shape[1] + k + 1, total, f"sample {sample} at {fluence:g} J/cm2: "
                         f"{values['ablation_depth'][i, k]:.4g} um")
    data = {name: (("sample", "fluence"), values[name], {"units": u, "long_name": ln})
            for name, (u, ln) in RUN_OUTPUTS.items()}
    coords = {"sample": ("sample", np.asarray(spec["samples"], dtype=np.int32),
                         {"long_name": "design row", "units": "1"}),
              "fluence": ("fluence", np.asarray(spec["fluences"], float),
                          {"units": "J/cm2", "long_name": "laser fluence"})}
    coords["spacing"] = ("fluence", np.asarray(spacings_um, float) * 1e-6,
                         {"units": "m", "long_name": "particle spacing of the runs (the nominal prediction's)"})
    attrs = {"title": f"sphablate uncertainty runs of {spec['condition']}, part {spec['index']}",
             "condition": spec["condition"], "params": params,
             **provenance_attrs("sphablate.study.uncertainty.run_job")}
    return xr.Dataset(data, coords=coords, attrs=attrs)


# --------------------------------------------------------------------------
# collection and analysis
# --------------------------------------------------------------------------


def _fluence_bands(fluences: list, n_bands: int) -> list[list[float]]:
    """The dataset's fluences split into ``n_bands`` contiguous groups of (nearly) equal size."""
    n_bands = max(1, min(int(n_bands), len(fluences)))
    return [list(part) for part in np.array_split(np.asarray(fluences, float), n_bands)]


BAND_NAMES = {1: ["all"], 2: ["low", "high"], 3: ["low", "mid", "high"]}


def collect_uncertainty(plan: UncertaintyPlan, parts: dict):
    """``uncertainty.nc`` from the jobs' part Datasets (job -> Dataset or path).

    Raises
    ------
    ValueError
        A part file made for other samples, fluences or inputs (a stale file).
    """
    import xarray as xr

    from sphablate.analysis.sensitivity import sobol_indices
    from sphablate.io import provenance_attrs

    datasets = [d for cond in plan.conditions.values() for d in cond.datasets]
    fluences = sorted({f for cond in plan.conditions.values() for f in cond.fluences})
    n_s, n_d, n_f = len(plan.design), len(datasets), len(fluences)
    cube = {name: np.full((n_s, n_d, n_f), np.nan) for name in RUN_OUTPUTS}
    spacing = np.full((n_d, n_f), np.nan)
    for job in plan.jobs:
        part = parts[job]
        part = xr.load_dataset(part) if isinstance(part, (str, Path)) else part
        if part.attrs.get("params") != job_params(plan, job):
            raise ValueError(f"{job.path('results/' + plan.study)}: made for other samples, fluences or inputs "
                             "(stale file?)")
        cond = plan.conditions[job.condition]
        rows = list(job.samples)
        for dataset in cond.datasets:
            j = datasets.index(dataset)
            for f in cond.dataset_fluences[dataset]:
                k, kk = fluences.index(f), cond.fluences.index(f)
                for name in RUN_OUTPUTS:
                    cube[name][rows, j, k] = part[name].values[:, kk]
                spacing[j, k] = float(part["spacing"].values[kk]) * 1e6
    dims = ("sample", "dataset", "fluence")
    data = {name: (dims, cube[name], {"units": u, "long_name": ln}) for name, (u, ln) in RUN_OUTPUTS.items()}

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
        cond = next(c for c in plan.conditions.values() if dataset in c.datasets)
        grid = cond.dataset_fluences[dataset]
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
                cond = next(c for c in plan.conditions.values() if dataset in c.datasets)
                values[1:, j] = [plan.values(cond.name, s)[inp.name] for s in range(1, n_s)]
                if not inp.mix:  # the nominal row's value: the scene's own (a mix fraction has none)
                    values[0, j] = _resolved_value(inp.key, cond.scene)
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
        "condition": ("dataset", [next(c.name for c in plan.conditions.values() if d in c.datasets) for d in datasets],
                      {"long_name": "simulated condition (datasets of one laser share their runs)"}),
        "pulse_duration_ns": ("dataset", [plan.cards[d].pulse_duration_ns for d in datasets],
                              {"units": "ns", "long_name": "pulse duration"}),
        "wavelength_nm": ("dataset", [plan.cards[d].wavelength_nm for d in datasets],
                          {"units": "nm", "long_name": "laser wavelength"}),
    }
    s = plan.section
    attrs = {
        "title": f"sphablate study {plan.study}: input uncertainty of the ablation depth",
        "study": plan.study,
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


def _units_of(key: str) -> str:
    for suffix, units in (("_K", "K"), ("_Ohm_m", "Ohm m"), ("_nm", "nm"), ("_um", "um"), ("_J_cm2", "J/cm2")):
        if key.endswith(suffix):
            return units
    return "1"


def claims_across_band(unc, settings: dict | None = None) -> dict:
    """The claim tests C5-C7 (:func:`sphablate.study.claims.claims`) and C8 (:func:`~sphablate.study.claims.check_c8`)
    on every band sample.

    Returns claim -> ``{"text", "agrees", "disagrees", "undecided", "undecided_because", "n",
    "share_agrees", "nominal"}`` (the counts over the band samples, the reasons of the undecided ones;
    ``nominal`` the verdict of the nominal row). C8's settings: ``dataset``, ``fluence_J_cm2``,
    ``min_depth_um`` (less removed: undecided) and ``min_rise_Tc`` (a surface peaking less than this
    above 0.8 Tc: undecided).
    """
    import xarray as xr

    from .claims import C8_DEFAULTS, claims

    rows = np.flatnonzero(unc["design"].values == BAND)
    picked = np.concatenate([[0], rows])
    variants = [f"s{int(s)}" for s in picked]
    cube = xr.Dataset(
        {name: (("dataset", "variant", "fluence"), unc[name].values[picked].transpose(1, 0, 2))
         for name in ("ablation_depth", "depth_phase_explosion", "depth_evaporation")},
        coords={"dataset": unc["dataset"].values, "variant": variants, "fluence": unc["fluence"].values,
                "pulse_duration_ns": ("dataset", unc["pulse_duration_ns"].values)})
    c8 = {**C8_DEFAULTS, **((settings or {}).get("C8") or {})}
    others = {k: v for k, v in (settings or {}).items() if k != "C8"}
    out: dict = {}
    for variant in variants:
        verdicts = claims(cube, {c: {**others.get(c, {}), "variant": variant} for c in ("C5", "C6", "C7")})
        verdicts["C8"] = _check_c8(unc, int(variant[1:]), c8)
        for claim, result in verdicts.items():
            entry = out.setdefault(claim, {"text": result.text, "agrees": 0, "disagrees": 0, "undecided": 0,
                                           "undecided_because": {}})
            if variant == "s0":
                entry["nominal"] = result.verdict
                continue
            entry[{True: "agrees", False: "disagrees", None: "undecided"}[result.agrees]] += 1
            if result.agrees is None:
                why = entry["undecided_because"]
                why[result.statement] = why.get(result.statement, 0) + 1
    for entry in out.values():
        entry["n"] = entry["agrees"] + entry["disagrees"] + entry["undecided"]
        entry["share_agrees"] = entry["agrees"] / entry["n"] if entry["n"] else math.nan
    return out


def _check_c8(unc, sample: int, settings: dict):
    """C8 (:func:`sphablate.study.claims.check_c8`) on the observables of one sample's run."""
    from .claims import check_c8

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
    """Inputs ranked by their total index on the fluence bands, averaged over the datasets and bands.

    Columns: ``input``, ``mean_total_index``, ``max_total_index`` (and where), ``mean_first_order``,
    ``rank`` (1: measure this first: fixing it removes the largest share of the depth's variance).
    """
    import pandas as pd

    st = unc["sobol_total_band"]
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
                     "max_total_index": float(np.nanmax(values)) if finite.any() else math.nan, "max_where": where,
                     "mean_first_order": float(np.nanmean(s1.values[..., i])) if finite.any() else math.nan,
                     "source": str(unc["input_source"].values[i])})
    table = pd.DataFrame(rows).sort_values("mean_total_index", ascending=False, na_position="last")
    table.insert(1, "rank", np.arange(1, len(table) + 1))
    return table.reset_index(drop=True)
