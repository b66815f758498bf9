"""The uncertainty study: the sampling and index machinery on an analytic function, the inputs as data,
the plan of the shipped configs, a band that collapses to the deterministic run, and the scores."""

import copy
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphablate import materials
from sphablate.analysis.metrics import band_scores
from sphablate.analysis.sensitivity import band_design, crps_ensemble, saltelli_design, sobol_indices
from sphablate.prediction import prediction_scene
from sphablate.scene import Scene
from sphablate.solver import simulate
from sphablate.study import StudyError
from sphablate.study import uncertainty as uq
from sphablate.study.config import load_config

REPO = Path(__file__).resolve().parents[1]


def _config(quick=True):
    return load_config(*(["config/quick.yaml"] if quick else []), root=REPO)


# --------------------------------------------------------------------------
# the machinery on the Ishigami function
# --------------------------------------------------------------------------


def ishigami(x, a=7.0, b=0.1):
    """Ishigami & Homma (1990) on [-pi, pi]^3."""
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def ishigami_indices(a=7.0, b=0.1):
    """The analytic first-order and total indices of the Ishigami function."""
    v1 = 0.5 * (1 + b * np.pi**4 / 5) ** 2
    v2 = a**2 / 8
    v13 = b**2 * np.pi**8 * (1 / 18 - 1 / 50)
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v


def test_sobol_indices_of_the_ishigami_function_within_their_confidence_intervals():
    design = saltelli_design(3, 1024, seed=3)
    result = sobol_indices(ishigami(-np.pi + 2 * np.pi * design), 3, seed=5)
    s1, st = ishigami_indices()
    assert np.all(np.abs(result["S1"] - s1) <= result["S1_conf"])
    assert np.all(np.abs(result["ST"] - st) <= result["ST_conf"])
    assert np.all(result["ST_conf"] < 0.1)  # and the intervals are informative


def test_a_constant_output_has_no_indices():
    result = sobol_indices(np.ones(5 * 8), 3, seed=1)
    assert all(np.isnan(v).all() for v in result.values())


def test_designs_are_on_the_unit_cube_and_powers_of_two():
    band = band_design(5, 128, seed=1)
    assert band.shape == (128, 5) and band.min() >= 0 and band.max() < 1
    # a low-discrepancy design: every input's 128 values fall one per 1/128 interval (scrambled Sobol')
    assert all(len(np.unique(np.floor(band[:, i] * 128))) == 128 for i in range(5))
    assert saltelli_design(5, 16, seed=1).shape == (16 * 7, 5)
    with pytest.raises(ValueError, match="power of 2"):
        band_design(5, 100, seed=1)


def test_crps_matches_its_definition():
    rng = np.random.default_rng(4)
    members = rng.normal(size=40)
    y = 0.3
    direct = np.mean(np.abs(members - y)) - 0.5 * np.mean(np.abs(members[:, None] - members[None, :]))
    assert crps_ensemble(members, y) == pytest.approx(direct, rel=1e-12)
    assert crps_ensemble(np.full(8, 2.0), 2.0) == pytest.approx(0.0)


# --------------------------------------------------------------------------
# inputs as data
# --------------------------------------------------------------------------


@pytest.mark.parametrize("spec, message", [
    ({"key": "laser.solid_reflectivity", "distribution": {"name": "beta", "a": 1}, "source": "x"},
     "distribution.name = 'beta': must be one of"),
    ({"key": "laser.solid_reflectivity", "distribution": {"name": "uniform", "lower": 0.8}, "source": "x"},
     "uniform takes lower, upper, got lower"),
    ({"key": "laser.solid_reflectivity", "distribution": {"name": "uniform", "lower": 0.9, "upper": 0.8},
      "source": "x"}, "lower = 0.9 > upper = 0.8"),
    ({"distribution": {"name": "uniform", "lower": 0, "upper": 1}, "source": "x"}, "either key"),
    ({"key": "laser.solid_reflectivity", "distribution": {"name": "uniform", "lower": 0.8, "upper": 0.9}},
     "source: missing"),
    ({"key": "a.b", "distribution": {"name": "normal", "mean": 1, "sd": 0}, "source": "x"}, "sd = 0: must be > 0"),
])
def test_bad_inputs_are_refused_naming_the_field(spec, message):
    with pytest.raises(StudyError, match="uncertainty.inputs.thing") as err:
        uq.parse_inputs({"thing": spec})
    assert message in str(err.value)


def test_input_values_follow_their_distributions():
    reflectivity, optics, tc = uq.parse_inputs({   # in the order of their names
        "tc": {"key": "material_parameters.critical_temperature_K", "source": "s",
               "distribution": {"name": "truncnorm", "mean": 6700, "sd": 400, "lower": 5900, "upper": 7500}},
        "optics": {"key": "material_parameters.optics_above_onset", "source": "s",
                   "distribution": {"name": "categorical", "values": ["a", "b", "c"]}},
        "R": {"key": "laser.solid_reflectivity", "source": "s",
              "distribution": {"name": "uniform", "lower": 0.8, "upper": "material"}},
    })
    assert tc.value(0.5, {}) == pytest.approx(6700)
    assert tc.value(0.0, {}) == pytest.approx(5900) and tc.value(1.0, {}) == pytest.approx(7500, rel=1e-6)
    assert [optics.value(u, {}) for u in (0.0, 0.34, 0.99)] == ["a", "b", "c"]
    al = materials.load("aluminium")
    for wavelength in (515, 1064):  # 'material': the material's own solid reflectivity at each wavelength
        scene = Scene.from_dict({"laser": {"wavelength_nm": wavelength}}).data
        assert reflectivity.value(1.0, scene) == pytest.approx(float(al.solid_reflectivity(wavelength * 1e-9)),
                                                               rel=1e-9)
        assert reflectivity.value(0.0, scene) == pytest.approx(0.8)


def test_a_vapour_pressure_mix_is_log_uniform_between_the_two_constants():
    config = _config(quick=False)
    (mix,) = uq.parse_inputs({"vp": config["uncertainty"]["inputs"]["vapour_pressure"]})
    handbook = materials.load("aluminium", overrides={"vapour_pressure_constants": "handbook"})
    paper = materials.load("aluminium", overrides={"vapour_pressure_constants": "paper"})
    T = np.array([2000.0, 3000.0, 5000.0])
    for u in (0.0, 0.25, 1.0):
        overrides = {k.split(".")[1]: v for k, v in mix.overrides(mix.value(u, {})).items()}
        mixed = materials.load("aluminium", overrides=overrides)
        expected = (1 - u) * np.log(handbook.vapour_pressure(T)) + u * np.log(paper.vapour_pressure(T))
        assert np.allclose(np.log(mixed.vapour_pressure(T)), expected, rtol=1e-9)


# --------------------------------------------------------------------------
# the plan
# --------------------------------------------------------------------------


def test_the_paper_plan_has_128_band_samples_per_dataset_at_the_nominal_predictions():
    config = _config(quick=False)
    plan = uq.make_uncertainty_plan(config, basedir=REPO)
    n_inputs = len(config["uncertainty"]["inputs"])
    assert (plan.design == "band").sum() == 128
    assert (plan.design == "saltelli").sum() == config["uncertainty"]["sobol_base_samples"] * (n_inputs + 2)
    for cond in plan.conditions.values():
        # every fluence's nominal is the study's full prediction, a run of the plan (shared with the main study)
        assert [plan.runs[key].kind for key in cond.predictions] == ["prediction"] * len(cond.fluences)
        assert all(plan.runs[key].variant == "full" for key in cond.predictions)
        for fluence in cond.fluences:
            rows = sorted(s for job in plan.jobs if (job.condition, job.fluence) == (cond.name, fluence)
                          for s in job.samples)
            assert rows == list(range(len(plan.design)))  # every design row once per (condition, fluence)
    assert {12.9, 17.4} <= set(plan.conditions["1064nm_35ns"].fluences)


def test_the_design_does_not_depend_on_the_order_of_the_inputs_in_the_config():
    config = _config()
    plan = uq.make_uncertainty_plan(config, basedir=REPO)
    config["uncertainty"]["inputs"] = dict(reversed(config["uncertainty"]["inputs"].items()))
    reordered = uq.make_uncertainty_plan(config, basedir=REPO)
    assert [i.name for i in plan.inputs] == sorted(i.name for i in plan.inputs)
    assert [uq.job_params(plan, job) for job in plan.jobs] == [uq.job_params(reordered, j) for j in reordered.jobs]


def test_a_range_the_solver_refuses_is_caught_at_planning():
    config = _config()
    config["uncertainty"]["inputs"]["critical_temperature"]["distribution"].update(lower=2000, mean=2500)
    with pytest.raises(StudyError, match="uncertainty.inputs.critical_temperature = 2000"):
        uq.make_uncertainty_plan(config, basedir=REPO)


def _tiny_config(inputs):
    config = _config()
    config["uncertainty"].update(band_samples=4, sobol_base_samples=2, fluence_points=1, extra_fluences={},
                                 datasets=["lutey2013_1064nm_0p5ns"], inputs=inputs)
    config["fluence_points"] = 1
    return config


#: the spacing the tiny plans run their samples at (the nominal prediction's, given here)
SPACING_UM = 0.05


def test_the_band_of_one_fixed_input_collapses_to_the_deterministic_run():
    config = _tiny_config({"tc": {"key": "material_parameters.critical_temperature_K", "source": "a point",
                                  "distribution": {"name": "uniform", "lower": 6700, "upper": 6700}}})
    plan = uq.make_uncertainty_plan(config, basedir=REPO)
    (job,) = plan.jobs
    unc = uq.collect_uncertainty(plan, {job: uq.run_job(uq.job_params(plan, job), [SPACING_UM])})
    cond = plan.conditions[job.condition]
    fluence = cond.fluences[0]
    nominal = Scene.from_dict({**copy.deepcopy(cond.scene), "laser": {**cond.scene["laser"], "fluence_J_cm2": fluence}})
    deterministic = simulate(prediction_scene(nominal, SPACING_UM), check_memory=False)
    assert float(unc["spacing"].sel(dataset="lutey2013_1064nm_0p5ns", fluence=fluence)) == pytest.approx(SPACING_UM)
    depth = unc["ablation_depth"].sel(dataset="lutey2013_1064nm_0p5ns", fluence=fluence).values
    assert depth[0] == pytest.approx(float(deterministic["ablation_depth"]) * 1e6, rel=1e-12)
    assert np.all(depth == depth[0]) and depth[0] > 0
    q = unc["ablation_depth_quantile"].sel(dataset="lutey2013_1064nm_0p5ns", fluence=fluence).values
    assert np.all(q == depth[0])
    assert np.isnan(unc["sobol_total"].values).all()  # nothing varies: no index


def test_the_band_of_another_variant_carries_its_overrides_and_is_drawn_and_scored_on_it_alone():
    from sphablate.analysis.metrics import band_variant

    q = {"Q": {"key": "material_parameters.electron_neutral_absorption_cross_section_m5", "source": "two decades",
               "distribution": {"name": "loguniform", "lower": 1e-47, "upper": 1e-45}}}
    config = _tiny_config(q)
    config["uncertainty"]["variant"] = "plume_shielding"
    plan = uq.make_uncertainty_plan(config, basedir=REPO)
    assert plan.variant == "plume_shielding"
    assert {plan.runs[key].variant for key in plan.runs} == {"plume_shielding"}   # the nominal predictions
    (job,) = plan.jobs
    (cond,) = plan.conditions.values()
    for sample in job.samples:   # shielding on in every sample, Q log-uniform over two decades
        scene = uq.sample_scene(plan, job, sample)
        assert scene["physics"]["plume_shielding"] is True
        value = scene.get("material_parameters", {}).get("electron_neutral_absorption_cross_section_m5")
        assert value is None if sample == 0 else 1e-47 <= value <= 1e-45
    unc = uq.collect_uncertainty(plan, {job: uq.run_job(uq.job_params(plan, job), [SPACING_UM])})
    assert unc.attrs["variant"] == "plume_shielding" and band_variant(unc) == "plume_shielding"
    config["uncertainty"]["variant"] = "no_such_variant"
    with pytest.raises(StudyError, match="uncertainty.variant = 'no_such_variant': one of the config's variants"):
        uq.make_uncertainty_plan(config, basedir=REPO)


def test_a_varied_input_spreads_the_band_and_a_stale_part_is_refused():
    config = _tiny_config({"R": {"key": "laser.solid_reflectivity", "source": "a bound",
                                 "distribution": {"name": "uniform", "lower": 0.6, "upper": "material"}}})
    plan = uq.make_uncertainty_plan(config, basedir=REPO)
    (job,) = plan.jobs
    part = uq.run_job(uq.job_params(plan, job), [SPACING_UM])
    unc = uq.collect_uncertainty(plan, {job: part})
    q = unc["ablation_depth_quantile"].sel(dataset="lutey2013_1064nm_0p5ns").values
    assert q[2, -1] > q[0, -1]  # lower reflectivity, more absorbed: the band has a width
    values = unc["input_R"].sel(dataset="lutey2013_1064nm_0p5ns").values
    ideal = float(materials.load("aluminium").solid_reflectivity(1064e-9))
    assert np.all((values[1:] >= 0.6) & (values[1:] <= ideal)) and values[0] == pytest.approx(ideal)
    stale = part.copy()
    stale.attrs["params"] = "{}"
    with pytest.raises(ValueError, match="stale"):
        uq.collect_uncertainty(plan, {job: stale})


# --------------------------------------------------------------------------
# scores and claims on a SYNTHETIC uncertainty file (made-up numbers, not model output)
# --------------------------------------------------------------------------


def _synthetic(depth_by_sample):
    depth = np.asarray(depth_by_sample, float)[:, None, :]  # (sample, dataset, fluence)
    design = np.array(["nominal"] + ["band"] * (depth.shape[0] - 1))
    q = np.quantile(depth[design == "band"], uq.QUANTILES, axis=0)
    return xr.Dataset(
        {"ablation_depth": (("sample", "dataset", "fluence"), depth),
         "depth_phase_explosion": (("sample", "dataset", "fluence"), 0 * depth),
         "depth_evaporation": (("sample", "dataset", "fluence"), depth),
         # C8: 40 % of the depth by the pulse peak; 0.7 -> 0.8 Tc in 1 ns, 0.8 -> 0.91 Tc in 2.2 ns (ratio 0.5)
         "depth_at_pulse_peak": (("sample", "dataset", "fluence"), 0.4 * depth),
         "time_to_0p7_Tc": (("sample", "dataset", "fluence"), 3e-9 + 0 * depth),
         "time_to_0p8_Tc": (("sample", "dataset", "fluence"), 4e-9 + 0 * depth),
         "time_to_0p91_Tc": (("sample", "dataset", "fluence"), 6.2e-9 + 0 * depth),
         "time_of_peak_temperature": (("sample", "dataset", "fluence"), 7e-9 + 0 * depth),
         "peak_surface_temperature": (("sample", "dataset", "fluence"), 6500 + 0 * depth),
         "critical_temperature_K": (("sample", "dataset", "fluence"), 6700 + 0 * depth),
         "ablation_depth_quantile": (("quantile", "dataset", "fluence"), q)},
        coords={"sample": np.arange(depth.shape[0]), "design": ("sample", design), "dataset": ["d"],
                "fluence": [1.0, 2.0], "quantile": list(uq.QUANTILES), "pulse_duration_ns": ("dataset", [10.0]),
                "pulse_window_ns": ("dataset", [10.0])})


def test_band_scores_count_points_inside_and_score_the_ensemble():
    unc = _synthetic([[0.0, 0.0]] + [[x, 2 * x] for x in np.linspace(1, 2, 21)])
    scores = band_scores(unc, "d", [1.0, 2.0, 5.0], [1.5, 10.0, 1.0])  # 5 J/cm2 was not run: left out
    assert scores["n_band_points"] == 2 and scores["band_coverage"] == 0.5
    members = np.linspace(1, 2, 21)
    expected = 0.5 * (crps_ensemble(members, 1.5) + crps_ensemble(2 * members, 10.0))
    assert scores["crps_um"] == pytest.approx(expected)
    assert math.isnan(band_scores(unc, "other", [1.0], [1.0])["band_coverage"])


def test_claims_are_counted_over_the_band_samples():
    unc = _synthetic([[0.0, 0.1]] * 5).assign_coords(dataset=["lutey2013_515nm_10ns_single"], fluence=[5.0, 7.5])
    result = uq.claims_across_band(unc)
    assert set(result) == {"C5", "C6", "C7", "C8"}
    for entry in result.values():
        assert entry["n"] == 4 and entry["agrees"] + entry["disagrees"] + entry["undecided"] == 4
    assert result["C8"]["agrees"] == 4 and result["C8"]["nominal"] == "agrees"  # 0.6 after the peak, ratio 0.5
    cooler = unc.copy(deep=True)
    cooler["peak_surface_temperature"][:] = 0.81 * 6700  # peaks 0.01 Tc above 0.8 Tc: cannot tell
    assert uq.claims_across_band(cooler)["C8"]["undecided"] == 4
    assert result["C5"]["undecided"] == 4  # no 35 ns dataset
    # one reason counted four times, not four reasons naming their samples
    assert list(result["C7"]["undecided_because"].values()) == [4]
    assert not re.search(r"\bs\d+\b", next(iter(result["C7"]["undecided_because"])))


def test_a_fluence_added_beside_a_job_leaves_the_job_as_it_was():
    """A part is its (condition, fluence, samples): a new fluence (a digitised point, a new card) adds parts and
    changes neither the params nor the path of any other, so Snakemake re-runs none of them."""
    config = _config()
    before = uq.make_uncertainty_plan(config, basedir=REPO)
    config["uncertainty"]["extra_fluences"]["lutey2013_1064nm_0p5ns"].append(7.0)
    after = uq.make_uncertainty_plan(config, basedir=REPO)
    old = {job.path("r"): uq.job_params(before, job) for job in before.jobs}
    new = {job.path("r"): uq.job_params(after, job) for job in after.jobs}
    assert set(old) < set(new) and all(new[path] == params for path, params in old.items())
    assert {path for path in set(new) - set(old)} == {j.path("r") for j in after.jobs if j.fluence == 7.0}


def test_an_overlay_changes_a_distribution_kind_by_nulling_the_old_parameters():
    """Overlays merge key by key, so {name: uniform} over a truncnorm keeps mean and sd: null removes them."""
    from sphablate.study.config import merge_config

    config = _config()
    merge_config(config, {"uncertainty": {"inputs": {"critical_temperature": {"distribution": {
        "name": "uniform", "lower": 6000, "upper": 7400}}}}})
    with pytest.raises(StudyError, match="mean: null, sd: null"):
        uq.make_uncertainty_plan(config, basedir=REPO)
    merge_config(config, {"uncertainty": {"inputs": {"critical_temperature": {"distribution": {
        "mean": None, "sd": None}}}}})
    plan = uq.make_uncertainty_plan(config, basedir=REPO)
    (tc,) = [i for i in plan.inputs if i.name == "critical_temperature"]
    assert tc.distribution == {"name": "uniform", "lower": 6000, "upper": 7400}


def test_the_ranking_carries_the_interval_of_its_mean_and_whether_the_order_is_resolved():
    """Three inputs on two datasets x two fluence bands: ranked by the mean total index, the interval the mean of the
    bands' half-widths, ``above_next`` True only where the two intervals do not overlap (a NaN band is skipped)."""
    st = np.array([[[0.9, 0.5, 0.1], [0.7, 0.4, 0.1]],
                   [[0.8, 0.6, np.nan], [0.6, 0.5, 0.1]]])   # dataset, fluence_band, input
    conf = np.array([[[0.1, 0.1, 0.05], [0.1, 0.1, 0.05]],
                     [[0.1, 0.1, 0.05], [0.1, 0.1, 0.05]]])
    dims = ("dataset", "fluence_band", "input")
    unc = xr.Dataset({"sobol_total_band": (dims, st), "sobol_total_band_conf": (dims, conf),
                      "sobol_first_order_band": (dims, st / 2),
                      "input_source": ("input", ["a source", "b source", "c source"])},
                     coords={"input": ["c", "a", "b"], "dataset": ["d1", "d2"], "fluence_band": ["low", "high"]})
    table = uq.input_ranking(unc)
    assert list(table["input"]) == ["c", "a", "b"] and list(table["rank"]) == [1, 2, 3]
    assert table["mean_total_index"].tolist() == pytest.approx([0.75, 0.5, 0.1])
    assert table["mean_total_index_conf"].tolist() == pytest.approx([0.1, 0.1, 0.05])
    # c: 0.65-0.85 against a: 0.4-0.6 -> resolved; a: 0.4-0.6 against b: 0.05-0.15 -> resolved; the last: False
    assert table["above_next"].tolist() == [True, True, False]
    conf[..., 1] = 0.3   # a: 0.2-0.8 now overlaps c, still above b
    table = uq.input_ranking(unc.assign(sobol_total_band_conf=(dims, conf)))
    assert table["above_next"].tolist() == [False, True, False]


# --------------------------------------------------------------------------
# a reference variant's paired runs and C9 across the band
# --------------------------------------------------------------------------


def _paired_config(dataset="lutey2013_515nm_10ns_single"):
    config = _tiny_config({"Q": {"key": "material_parameters.electron_neutral_absorption_cross_section_m5",
                                 "source": "two decades",
                                 "distribution": {"name": "loguniform", "lower": 1e-47, "upper": 1e-45}}})
    config["uncertainty"].update(datasets=[dataset], variant="plume_shielding", reference_variant="full")
    return config


def test_a_reference_variant_runs_the_nominal_and_band_rows_paired_with_the_same_inputs():
    plan = uq.make_uncertainty_plan(_paired_config(), basedir=REPO)
    band = [job for job in plan.jobs if not job.reference]
    paired = [job for job in plan.jobs if job.reference]
    assert [job.reference for job in paired] == ["full"] and len(band) == 1
    assert paired[0].samples == tuple(range(1 + 4)) and len(band[0].samples) == 1 + 4 + 2 * 3   # no Saltelli row
    assert paired[0].name != band[0].name and paired[0].path("r") != band[0].path("r")
    assert plan.n_runs == 5 + 11
    assert plan.runs[next(iter(plan.reference_conditions.values())).predictions[0]].variant == "full"
    assert plan.prediction_path(paired[0], "r") != plan.prediction_path(band[0], "r")
    for sample in paired[0].samples:   # the band's input values, without the band's shielding
        mine, theirs = uq.sample_scene(plan, paired[0], sample), uq.sample_scene(plan, band[0], sample)
        assert mine["physics"]["plume_shielding"] is False and theirs["physics"]["plume_shielding"] is True
        assert mine.get("material_parameters") == theirs.get("material_parameters")
    config = _paired_config()
    config["uncertainty"]["reference_variant"] = "plume_shielding"
    with pytest.raises(StudyError, match="uncertainty.reference_variant = 'plume_shielding': the band's own"):
        uq.make_uncertainty_plan(config, basedir=REPO)
    config["uncertainty"]["reference_variant"] = "nope"
    with pytest.raises(StudyError, match="uncertainty.reference_variant = 'nope': one of the config's variants"):
        uq.make_uncertainty_plan(config, basedir=REPO)


def test_the_paired_runs_are_the_reference_model_and_c9_is_counted_on_them():
    """The reference rows are the reference variant's own deterministic run at the nominal row; C9's part is the one
    the band's variant adds on the dataset C9 names (shielding on Fig. 7's), scored at that dataset's highest
    fluence."""
    plan = uq.make_uncertainty_plan(_paired_config(), basedir=REPO)
    parts = {job: uq.run_job(uq.job_params(plan, job), [SPACING_UM]) for job in plan.jobs}
    predictions = {key: xr.Dataset({"discretisation_error": 1e-9}) for key in plan.runs}
    with pytest.raises(ValueError, match="reference_variant = 'full': the nominal predictions' files"):
        uq.collect_uncertainty(plan, parts)
    unc = uq.collect_uncertainty(plan, parts, predictions)
    (cond,) = plan.reference_conditions.values()
    fluence = cond.fluences[0]
    reference = unc["ablation_depth_reference"].sel(dataset="lutey2013_515nm_10ns_single", fluence=fluence).values
    nominal = Scene.from_dict({**copy.deepcopy(cond.scene), "laser": {**cond.scene["laser"], "fluence_J_cm2": fluence}})
    deterministic = simulate(prediction_scene(nominal, SPACING_UM), check_memory=False)
    assert reference[0] == pytest.approx(float(deterministic["ablation_depth"]) * 1e6, rel=1e-12)
    assert np.isfinite(reference[:5]).all() and np.isnan(reference[5:]).all()
    assert float(unc["discretisation_error_reference"].max()) == pytest.approx(1e-3)
    assert json.loads(unc.attrs["c9_statements"]) == {
        "plume_shielding": {"dataset": "lutey2013_515nm_10ns_single", "end": "highest", "fluence_J_cm2": fluence,
                            "sign": -1, "added": ["plume_shielding"]}}
    claims = uq.claims_across_band(unc)
    part = claims["C9 (plume_shielding)"]
    assert part["fluence_J_cm2"] == fluence and part["n"] == 4 and part["tolerance_um"] == pytest.approx(2e-3)
    # the plume only takes light away: the shielded depth is never deeper, and lower where Q is large
    change = (unc["ablation_depth"] - unc["ablation_depth_reference"]).values[1:5, 0, 0]
    assert np.all(change <= 0) and part["disagrees"] == 0 and part["agrees"] >= 1
    assert part["agrees"] == int(np.sum(change < -2e-3))
    assert claims["C9"]["agrees"] == part["agrees"] and claims["C9"]["disagrees"] == part["disagrees"]


def test_a_reference_leaves_the_band_jobs_as_they_were():
    """Adding reference_variant adds the paired jobs and changes no band job's name, path, params or prediction, so
    Snakemake re-runs none of the band's parts."""
    def band(plan):
        return {(j.name, j.path("r"), uq.job_params(plan, j), plan.prediction_path(j, "r"))
                for j in plan.jobs if not j.reference}

    config = _paired_config()
    paired = uq.make_uncertainty_plan(config, basedir=REPO)
    config["uncertainty"]["reference_variant"] = None
    alone = uq.make_uncertainty_plan(config, basedir=REPO)
    assert band(paired) == band(alone) and len(paired.jobs) > len(alone.jobs) == len(band(alone))
    assert not alone.reference and alone.c9_statements == {}


def test_a_reference_that_cannot_test_c9_or_that_an_input_would_undo_is_refused():
    config = _paired_config(dataset="lutey2013_1064nm_0p5ns")   # C9 names Fig. 7's and Fig. 10's datasets only
    with pytest.raises(StudyError, match="reference_variant = 'full': plume_shielding adds none of the omissions"):
        uq.make_uncertainty_plan(config, basedir=REPO)
    config = _paired_config()
    config["uncertainty"]["variant"] = "shielded_rough"
    config["uncertainty"]["inputs"]["Ra"] = {"key": "physics.surface_roughness_um", "source": "a test",
                                             "distribution": {"name": "uniform", "lower": 0.3, "upper": 1.0}}
    with pytest.raises(StudyError, match="uncertainty.inputs.Ra: sets physics.surface_roughness_um, which variant "
                                         "shielded_rough sets"):
        uq.make_uncertainty_plan(config, basedir=REPO)


def _synthetic_pairs(change_fig7, change_fig10, error_um=0.01):
    """A band of 4 rows (nominal first) on C9's two datasets at two fluences each, with reference depths 1 um and the
    band's depths 1 um + change at the end C9 names."""
    datasets, fluences = ["lutey2013_515nm_10ns_single", "colina2011_1064nm_35ns"], [5.0, 35.0]
    reference = np.ones((4, 2, 2))
    depth = reference.copy()
    depth[:, 0, 1] += change_fig7    # the highest fluence of Fig. 7's
    depth[:, 1, 0] += change_fig10   # the lowest of Fig. 10's
    dims = ("sample", "dataset", "fluence")
    added = ["plume_shielding", "rough_surface"]
    statements = {"plume_shielding": {"dataset": datasets[0], "end": "highest", "sign": -1, "added": added},
                  "rough_surface": {"dataset": datasets[1], "end": "lowest", "sign": 1, "added": added}}
    statements["plume_shielding"]["fluence_J_cm2"], statements["rough_surface"]["fluence_J_cm2"] = 35.0, 5.0
    return xr.Dataset(
        {"ablation_depth": (dims, depth), "ablation_depth_reference": (dims, reference),
         "discretisation_error_nominal": (("dataset", "fluence"), np.full((2, 2), error_um)),
         "discretisation_error_reference": (("dataset", "fluence"), np.full((2, 2), error_um))},
        coords={"dataset": datasets, "fluence": fluences},
        attrs={"variant": "shielded_rough", "reference_variant": "full", "c9_statements": json.dumps(statements)})


def test_c9_across_the_band_agrees_beyond_the_discretisation_errors_only():
    from sphablate.study.uncertainty.collect import _c9_across_band

    # rows: nominal, toward both, away at Fig. 7, within the errors (0.02 um) at Fig. 10
    unc = _synthetic_pairs([-0.3, -0.2, 0.1, -0.2], [0.05, 0.3, 0.3, 0.015])
    result = _c9_across_band(unc, np.arange(4))
    fig7, fig10, both = result["C9 (plume_shielding)"], result["C9 (rough_surface)"], result["C9"]
    assert (fig7["agrees"], fig7["disagrees"], fig7["undecided"]) == (2, 1, 0) and fig7["nominal"] == "agrees"
    assert fig7["fluence_J_cm2"] == 35.0 and fig10["fluence_J_cm2"] == 5.0 and fig7["tolerance_um"] == 0.02
    assert (fig10["agrees"], fig10["disagrees"], fig10["undecided"]) == (2, 0, 1)
    assert fig10["undecided_because"] == {"the change is within the predictions' discretisation errors": 1}
    assert (both["agrees"], both["disagrees"], both["undecided"]) == (1, 1, 1) and both["nominal"] == "agrees"
    assert fig7["change_um"]["median"] == pytest.approx(-0.2)
    assert "adds plume_shielding and rough_surface to full" in fig7["text"]
    assert _c9_across_band(unc.drop_vars("ablation_depth_reference"), np.arange(4)) == {}
    # a missing run and an unknown error decide nothing; the change's quantiles are of the runs there are
    unc["ablation_depth"][1, 0, 1] = np.nan
    unc["discretisation_error_reference"][1, 0] = np.nan
    result = _c9_across_band(unc, np.arange(4))
    fig7, fig10 = result["C9 (plume_shielding)"], result["C9 (rough_surface)"]
    assert (fig7["agrees"], fig7["disagrees"], fig7["undecided"]) == (1, 1, 1)
    assert fig7["undecided_because"] == {"a run of the pair is missing": 1}
    assert fig7["change_um"]["median"] == pytest.approx(-0.05)
    assert fig10["undecided"] == 3 and fig10["tolerance_um"] is None and fig10["nominal"] == "undecided"
    assert json.dumps(result, allow_nan=False)   # claims.json stays valid JSON


def test_the_nominal_row_records_the_value_the_model_takes_for_a_null_key():
    from sphablate.study.uncertainty.inputs import resolved_value

    rough = Scene.from_dict({"physics": {"surface_roughness_um": 0.7}}).data
    smooth = Scene.from_dict({}).data
    assert resolved_value("physics.roughness_spacing_um", rough) == pytest.approx(5.6)   # 8 Ra: 45-degree facets
    assert resolved_value("physics.roughness_spacing_um", smooth) is None
    assert resolved_value("material_parameters.droplet_radius_nm", rough) is None   # the Rayleigh limit
    assert resolved_value("laser.solid_reflectivity", smooth) == pytest.approx(Scene.from_dict({}).solid_reflectivity())


def test_a_job_counts_its_runs_warnings_into_the_part_and_reports_each_once():
    """An input the scene ignores (a profile spacing on a smooth surface) warns in each run: the part counts them,
    the progress log shows each text once, nothing is printed per run."""
    config = _tiny_config({"RSm": {"key": "physics.roughness_spacing_um", "source": "a test",
                                   "distribution": {"name": "uniform", "lower": 6.0, "upper": 6.0}}})
    plan = uq.make_uncertainty_plan(config, basedir=REPO)
    (job,) = plan.jobs
    lines = []
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error")   # a warning escaping the job fails the test
        part = uq.run_job(uq.job_params(plan, job), [SPACING_UM], lambda done, total, text: lines.append(text))
    rows = len(job.samples) - 1   # every row but the nominal sets the spacing
    assert part.attrs["warnings"] == f"{rows} run(s): physics.roughness_spacing_um = 6 um is ignored: " \
                                     "physics.surface_roughness_um = 0 (a smooth surface)"
    assert sum("warning: physics.roughness_spacing_um" in line for line in lines) == 1
