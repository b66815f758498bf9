"""sphablate.study.ablation on SYNTHETIC depth cubes (numbers made up for the tests, not model output),
and the ablation study's expansion (sphablate.study.make_ablation_plan) of the shipped configs."""

import copy
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from sphablate.study import StudyError, ablation, make_ablation_plan, make_plan
from sphablate.study import claims as paper_claims

REPO = Path(__file__).resolve().parents[1]


def cube(datasets, variants, fluences, depth, pe=None, ev=None, tau=None, runs=None):
    """A depths cube like results/<study>/ablation/depths.nc from arrays on (dataset, variant, fluence)."""
    depth = np.asarray(depth, dtype=float)
    pe = np.zeros_like(depth) if pe is None else np.asarray(pe, dtype=float)
    ev = depth - pe if ev is None else np.asarray(ev, dtype=float)
    dims = ("dataset", "variant", "fluence")
    data = {"ablation_depth": (dims, depth), "depth_phase_explosion": (dims, pe), "depth_evaporation": (dims, ev)}
    if runs is not None:
        data["run"] = (dims, np.asarray(runs, dtype=str))
    coords = {"dataset": datasets, "variant": variants, "fluence": np.asarray(fluences, dtype=float),
              "pulse_duration_ns": ("dataset", tau or [10.0] * len(datasets)),
              "pulse_window_ns": ("dataset", tau or [10.0] * len(datasets)),  # the durations as the window
              "wavelength_nm": ("dataset", [1064.0] * len(datasets))}
    return xr.Dataset(data, coords=coords, attrs={"study": "synthetic"})


# --------------------------------------------------------------------------
# intensity, changes, sensitivity
# --------------------------------------------------------------------------


def test_intensity_is_the_papers():
    # docs/physics_notes.md Sec. 2 / C4: 21.5 and 86.2 GW/cm2 at 0.5 ns; 0.79 and 1.07 GW/cm2 at 35 ns
    got = paper_claims.intensity_GW_cm2([5, 20, 12.9, 17.4], [0.5, 0.5, 35, 35])
    assert np.allclose(got, [21.5, 86.2, 0.79, 1.07], rtol=0.006, atol=0)


def test_depth_changes():
    c = cube(["a"], ["full", "x"], [1, 2, 3], [[[0.0, 1.0, 2.0], [0.5, 1.5, np.nan]]])
    table = ablation.depth_changes(c).set_index(["variant", "fluence_J_cm2"])
    assert len(table) == 5  # the NaN (not simulated) cell is left out
    assert table.loc[("x", 2.0), "change_um"] == pytest.approx(0.5)
    assert table.loc[("x", 2.0), "change_percent"] == pytest.approx(50.0)
    assert table.loc[("x", 1.0), "change_um"] == pytest.approx(0.5)
    assert np.isnan(table.loc[("x", 1.0), "change_percent"])  # full removes nothing: % undefined
    assert table.loc[("full", 3.0), "change_um"] == 0.0


def test_omission_effects_name_the_direction_c9_asks_for():
    datasets = ["lutey2013_515nm_10ns_single", "colina2011_1064nm_35ns"]
    full = [[1.0, 2.0, 4.0], [0.2, 1.0, 2.0]]
    shielded = [[0.9, 1.5, 3.0], [0.2, 0.8, 1.0]]  # lower at the high end: toward C9 on Fig. 7's set
    rough = [[1.1, 2.0, 4.0], [0.1, 1.2, 2.1]]  # lower at 35 ns's low end: away from C9 on Fig. 10's set
    c = cube(datasets, ["full", "plume_shielding", "rough_surface"], [5.0, 20.0, 35.0],
             [[full[i], shielded[i], rough[i]] for i in range(2)])
    table = ablation.omission_effects(c).set_index(["variant", "dataset"])
    assert table.loc[("plume_shielding", datasets[0]), "c9"] == "toward"
    assert table.loc[("plume_shielding", datasets[0]), "highest_change_um"] == pytest.approx(-1.0)
    assert table.loc[("plume_shielding", datasets[1]), "c9"] == "no statement"
    assert table.loc[("rough_surface", datasets[1]), "c9"] == "away"
    assert table.loc[("rough_surface", datasets[1]), "lowest_change_percent"] == pytest.approx(-50.0)
    assert table.loc[("rough_surface", datasets[0]), "lowest_fluence_J_cm2"] == 5.0



def test_omission_effects_score_the_variants_that_bound_an_omission_against_its_statement():
    datasets = ["lutey2013_515nm_10ns_single"]
    full, shielded, weak, strong = [1.0, 2.0, 4.0], [0.9, 1.5, 3.0], [1.0, 2.0, 4.5], [0.8, 1.2, 2.0]
    c = cube(datasets, ["full", "plume_shielding", "plume_absorption_low", "plume_absorption_high"],
             [5.0, 20.0, 35.0], [[full, shielded, weak, strong]])
    table = ablation.omission_effects(c).set_index("variant")
    assert set(table["omission"]) == {"plume_shielding"}   # the bounds are rows of the omission they bound
    assert list(table.index) == ["plume_shielding", "plume_absorption_low", "plume_absorption_high"]
    assert table.loc["plume_absorption_low", "c9"] == "away"      # a weaker plume: deeper at 35 J/cm2
    assert table.loc["plume_absorption_high", "c9"] == "toward"
    assert table.loc["plume_absorption_high", "highest_change_um"] == pytest.approx(-2.0)
    assert list(ablation.omission_effects(c, bounds={})["variant"]) == ["plume_shielding"]


def test_sensitivity_ranks_by_spread():
    full = [1.0, 2.0]
    c = cube(["a"], ["full", "t1", "t2", "r1", "v1"], [1, 2],
             [[full, [0.5, 1.0], [1.5, 3.0], [1.1, 2.2], full]])
    groups = {"tc": ["t1", "full", "t2"], "refl": ["full", "r1"], "vp": ["full", "v1"]}
    table = ablation.sensitivity(c, groups).set_index("input")
    # tc: spreads 1.0 and 2.0 -> mean 1.5 um, 100 % of the mean full depth 1.5 um
    assert table.loc["tc", "effect_um"] == pytest.approx(1.5)
    assert table.loc["tc", "effect_percent"] == pytest.approx(100.0)
    assert table.loc["tc", "max_spread_fluence_J_cm2"] == 2.0
    assert table.loc["refl", "effect_um"] == pytest.approx(0.15)
    assert table.loc["vp", "effect_um"] == 0.0
    assert list(table.sort_values("rank").index) == ["tc", "refl", "vp"]
    overall = ablation.overall_ranking(ablation.sensitivity(c, groups))
    assert list(overall.index[:2]) == ["tc", "refl"]
    with pytest.raises(KeyError, match="nope"):
        ablation.sensitivity(c, {"bad": ["full", "nope"]})
    with pytest.raises(ValueError):
        ablation.sensitivity(c, {"one": ["full"]})


def test_overall_ranking_averages_relative_effects():
    # dataset b is 10x deeper; relative effects make the datasets comparable
    c = cube(["a", "b"], ["full", "p", "q"], [1],
             [[[1.0], [1.2], [1.0]], [[10.0], [10.0], [15.0]]])
    table = ablation.sensitivity(c, {"P": ["full", "p"], "Q": ["full", "q"]})
    overall = ablation.overall_ranking(table)
    assert overall.loc["P", "mean_effect_percent"] == pytest.approx(10.0)   # (20 + 0) / 2
    assert overall.loc["Q", "mean_effect_percent"] == pytest.approx(25.0)   # (0 + 50) / 2
    assert overall.index[0] == "Q" and overall.loc["Q", "max_effect_dataset"] == "b"


def test_shared_with():
    runs = [[["r/full/F1", "r/full/F2"], ["r/full/F1", "r/full/F2"], ["r/x/F1", "r/x/F2"]]]
    c = cube(["a"], ["full", "same", "x"], [1, 2], np.ones((1, 3, 2)), runs=runs)
    assert ablation.shared_with(c) == {"same": "full"}


# --------------------------------------------------------------------------
# claims
# --------------------------------------------------------------------------


def test_onset():
    o = paper_claims.onset([9, 12.9, 17.4, 27.75], [0, 0, 0.2, 0.6])
    assert o["status"] == "within" and (o["lower"], o["upper"]) == (12.9, 17.4)
    assert o["estimate"] == pytest.approx(15.15) and o["resolution"] == pytest.approx(2.25)
    assert paper_claims.onset([9, 20], [0, 0])["status"] == "not_reached"
    assert paper_claims.onset([9, 20], [0.1, 0.3])["status"] == "below_range"
    assert paper_claims.onset([], [])["status"] == "no_runs"
    # unsorted input and NaNs
    assert paper_claims.onset([17.4, np.nan, 9], [0.2, 1.0, 0.0])["upper"] == 17.4


def _c5_cube(pe):
    fluences = [9.0, 12.9, 17.4, 27.75, 46.5]
    depth = np.asarray(pe) + 0.05
    return cube(["colina2011_1064nm_35ns"], ["full"], fluences, [[depth]], pe=[[pe]], tau=[35.0])


def test_c5_agrees_when_onset_is_between_12p9_and_17p4():
    result = paper_claims.check_c5(_c5_cube([0, 0, 0.2, 0.5, 1.0]))
    assert result.agrees is True
    assert "between 12.9 and 17.4 J/cm2" in result.statement and "0.2 um" in result.statement
    assert result.numbers["onset"]["resolution"] == pytest.approx(2.25)


def test_c5_disagrees_with_a_late_onset_and_says_where():
    result = paper_claims.check_c5(_c5_cube([0, 0, 0, 0.4, 1.0]))
    assert result.agrees is False and result.verdict == "DISAGREES"
    assert "between 17.4 and 27.8 J/cm2" in result.statement
    never = paper_claims.check_c5(_c5_cube([0, 0, 0, 0, 0]))
    assert never.agrees is False and "none at any simulated fluence (up to 46.5 J/cm2)" in never.statement
    early = paper_claims.check_c5(_c5_cube([0.2, 0.3, 0.4, 0.5, 1.0]))
    assert early.agrees is False and "already" in early.statement


def test_c5_undecided_without_the_dataset():
    c = cube(["other"], ["full"], [1.0], [[[0.0]]])
    assert paper_claims.check_c5(c).agrees is None


def _c6_cube(pe_share):
    """35 ns runs at 0.5-2.9 GW/cm2 with a given phase-explosion share of a 1 um depth."""
    fluences = np.array([9.0, 12.9, 17.4, 27.75, 46.5])  # 0.55, 0.79, 1.07, 1.71, 2.86 GW/cm2
    share = np.asarray(pe_share, dtype=float)
    return cube(["d"], ["full"], fluences, [[np.ones(5)]], pe=[[share]], tau=[35.0])


def test_c6_agrees_with_a_crossover_near_1_GW_cm2():
    result = paper_claims.check_c6(_c6_cube([0.0, 0.2, 0.6, 0.8, 0.9]))
    assert result.agrees is True
    n = result.numbers
    assert (n["n_runs_below"], n["n_evaporation_dominated_below"]) == (2, 2)
    assert (n["n_runs_above"], n["n_phase_explosion_dominated_above"]) == (3, 3)
    assert n["crossover_GW_cm2"]["phase_explosion_from"] == pytest.approx(1.07, abs=0.01)
    assert n["crossover_GW_cm2"]["evaporation_up_to"] == pytest.approx(0.79, abs=0.01)


def test_c6_disagrees_when_evaporation_dominates_above():
    result = paper_claims.check_c6(_c6_cube([0.0, 0.0, 0.1, 0.2, 0.3]))
    assert result.agrees is False
    assert "evaporation still dominates 3 of 3 runs above it" in result.statement
    falling = paper_claims.check_c6(_c6_cube([0.0, 0.0, 0.9, 0.6, 0.55]))
    assert falling.agrees is False and falling.numbers["pe_share_falls_in"] == ["d"]


def test_linear_fit():
    fit = paper_claims.linear_fit([1, 2, 3, 4], [3, 5, 7, 9])
    assert fit["slope"] == pytest.approx(2) and fit["intercept"] == pytest.approx(1)
    assert fit["r2"] == pytest.approx(1) and fit["n"] == 4
    curved = paper_claims.linear_fit([1, 2, 3, 4, 5], [1, 4, 9, 16, 25])
    assert curved["r2"] == pytest.approx(0.96257, abs=1e-5)  # 1 - SS_res/SS_tot = 1 - 14/374
    assert np.isnan(paper_claims.linear_fit([1], [1])["slope"])


def _c7_cube(depth_of_intensity, fluences=(0.5, 5.0, 10.0, 15.0, 20.0)):
    fluences = np.asarray(fluences)
    intensity = paper_claims.intensity_GW_cm2(fluences, 0.5)
    return cube(["lutey2013_1064nm_0p5ns"], ["full"], fluences, [[depth_of_intensity(intensity)]], tau=[0.5])


def test_c7_linear_and_not():
    # 0.5 J/cm2 lies outside 5-20 J/cm2 and is left out of the fit (its depth breaks the line)
    linear = paper_claims.check_c7(_c7_cube(lambda i: np.where(i < 10, 0.0, 0.02 * i + 0.1)))
    assert linear.agrees is True and linear.numbers["n"] == 4
    assert linear.numbers["slope"] == pytest.approx(0.02)
    assert "R^2 = 1.0000" in linear.statement
    sqrt = paper_claims.check_c7(_c7_cube(lambda i: np.sqrt(np.maximum(i - 20.0, 0.0))))
    assert sqrt.agrees is False and "DISAGREES" in sqrt.statement
    two = paper_claims.check_c7(_c7_cube(lambda i: 0.01 * i, fluences=(0.5, 10.0, 20.0)))
    assert two.agrees is None


def test_claims_settings():
    c = _c5_cube([0, 0, 0.2, 0.5, 1.0])
    results = paper_claims.claims(c, {"C5": {"claim_fluences_J_cm2": [9.0, 12.9]}})
    assert set(results) == {"C5", "C6", "C7"}
    assert results["C5"].agrees is False  # onset at 17.4 is not within the overridden 9-12.9
    assert results["C7"].agrees is None   # the C7 dataset is not in this cube
    assert results["C5"].to_dict()["verdict"] == "DISAGREES"
    with pytest.raises(KeyError, match="C9"):
        paper_claims.claims(c, {"C9": {}})
    with pytest.raises(KeyError, match="bogus"):
        paper_claims.claims(c, {"C5": {"bogus": 1}})


# --------------------------------------------------------------------------
# the expansion of the shipped configs
# --------------------------------------------------------------------------


def _config(name):
    from sphablate.study.config import load_config

    return load_config(*(["config/quick.yaml"] if name == "quick" else []), root=REPO)


@pytest.mark.parametrize("name", ["paper", "quick"])
def test_ablation_plan_shares_runs(name):
    config = _config(name)
    plan = make_plan(config, REPO)
    abl = make_ablation_plan(config, plan, REPO)
    section = config["ablation"]
    assert abl.variants[0] == "full" and set(abl.variants) == set(section["variants"])
    assert list(abl.cards) == section["datasets"]
    # the main study's full / no_evaporation runs are reused, not re-named
    shared = [key for key in abl.runs if key in plan.runs]
    assert any(key[1] == "no_evaporation" for key in shared) and any(key[1] == "full" for key in shared)
    for key in shared:
        assert abl.runs[key].scene == plan.runs[key].scene
    # a variant equal to the material's own value shares the full model's run
    by_variant = {}
    for entry in abl.entries:
        by_variant.setdefault(entry["variant"], set()).add(entry["run"][1])
    for same in ("Tc_6700", "ideal_reflectivity", "paper_vapour_pressure", "optics_dielectric_transition"):
        assert by_variant[same] == {"full"}, same
    assert by_variant["Tc_7500"] == {"Tc_7500"}
    # C5 and C7 fluences are in the grid
    fluences = {(e["dataset"], e["fluence"]) for e in abl.entries}
    assert ("colina2011_1064nm_35ns", 12.9) in fluences and ("colina2011_1064nm_35ns", 17.4) in fluences
    assert ("lutey2013_1064nm_0p5ns", 5.0) in fluences
    # the ablation is not in the main study
    assert not any(key[1] == "Tc_7500" for key in plan.runs)
    # every ablation run's scene has the override, and only that
    tc = next(r for k, r in abl.runs.items() if k[1] == "Tc_7500")
    assert tc.scene["material_parameters"] == {"critical_temperature_K": 7500}


def test_quick_ablation_is_cheap():
    abl = make_ablation_plan(_config("quick"), basedir=REPO)
    # predictions (1D columns) but the paper's box, the one reading
    assert {run.kind for run in abl.runs.values() if run.variant != "paper_box"} == {"prediction"}
    assert {run.kind for run in abl.runs.values() if run.variant == "paper_box"} == {"reading"}
    # 27 distinct variants (the paper box and predictions, 1D columns of about a second) at 4-5 fluences of two lasers
    assert len(abl.runs) <= 250


def test_ablation_plan_errors():
    config = _config("quick")
    assert make_ablation_plan({**config, "ablation": None}, basedir=REPO) is None
    config["ablation"]["sensitivity"] = {}
    bad = copy.deepcopy(config)
    bad["ablation"]["variants"] = ["full", "nope"]
    with pytest.raises(StudyError, match="nope"):
        make_ablation_plan(bad, basedir=REPO)
    bad = copy.deepcopy(config)
    bad["ablation"]["variants"] = ["no_evaporation"]
    with pytest.raises(StudyError, match="full"):
        make_ablation_plan(bad, basedir=REPO)
    bad = copy.deepcopy(config)
    bad["variants"]["weird"] = {"material_parameters": {"critical_temperature_K": -5}}
    bad["ablation"]["variants"] = ["full", "weird"]
    with pytest.raises(StudyError, match="critical_temperature_K"):
        make_ablation_plan(bad, basedir=REPO)
    bad = copy.deepcopy(config)
    bad["ablation"]["sensitivity"] = {"x": ["full", "Tc_9999"]}
    with pytest.raises(StudyError, match="Tc_9999"):
        make_ablation_plan(bad, basedir=REPO)
