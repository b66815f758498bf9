"""The study expansion (sphablate.study) and the Snakemake workflow.

The end-to-end test copies the workflow to a temporary directory, adds a
clearly labelled SYNTHETIC dataset (tests/data/synthetic/) as one card plus one
CSV, runs Snakemake up to depths.nc and metrics.csv on cheap 1D scenes and
checks the metrics against values computed by hand from the synthetic points.
"""

import copy
import math
import re
import shutil
import subprocess
from pathlib import Path

import pandas as pd
import pytest
import xarray as xr
import yaml

from sphablate import datasets
from sphablate.io import load_dataset
from sphablate.prediction import simulate_column
from sphablate.scene import Scene, load_yaml
from sphablate.study import EVOLUTION, StudyError, condition_id, fluence_grid, fluence_tag, make_plan, parse_fluence_tag
from sphablate.study.config import load_config
from sphablate.study.summary import is_uncertainty_part
from sphablate.study.uncertainty import make_uncertainty_plan

REPO = Path(__file__).resolve().parents[1]
SYNTHETIC = REPO / "tests" / "data" / "synthetic"
SYNTHETIC_ID = "synthetic_test_515nm_10ns"
THRESHOLDS = REPO / "tests" / "data" / "synthetic_thresholds"


def paper_config():
    return load_config(root=REPO)


def quick_config():
    """config/quick.yaml merged over config/config.yaml, as Snakemake merges a --configfile."""
    return load_config("config/quick.yaml", root=REPO)


# --------------------------------------------------------------------------
# names and grids
# --------------------------------------------------------------------------


@pytest.mark.parametrize("fluence, tag", [(12.9, "F12p900"), (0.5, "F0p500"), (46.5, "F46p500"),
                                          (14.3571428, "F14p357")])
def test_fluence_tag(fluence, tag):
    assert fluence_tag(fluence) == tag
    assert parse_fluence_tag(tag) == round(fluence, 3)


@pytest.mark.parametrize("bad", ["F12.9", "12p900", "F12p9", "F-1p000"])
def test_bad_fluence_tag(bad):
    with pytest.raises(StudyError):
        parse_fluence_tag(bad)


def test_fluence_grid_adds_measured_fluences():
    card = datasets.load_card(REPO / "data/experimental/colina2011_1064nm_35ns.yaml")
    assert fluence_grid(card, 3) == [9.0, 27.75, 46.5]
    assert fluence_grid(card, 3, [12.9, 17.4, 27.75]) == [9.0, 12.9, 17.4, 27.75, 46.5]
    assert fluence_grid(card, 3, [12.9], include_measured=False) == [9.0, 27.75, 46.5]
    assert fluence_grid(card, 1) == [27.75]
    assert len(fluence_grid(card, 8)) == 8


def test_condition_names():
    cards = datasets.load_cards(REPO / "data/experimental")
    assert condition_id(cards["lutey2013_1064nm_0p5ns"]) == "1064nm_0p5ns"
    assert condition_id(cards["lutey2013_515nm_10ns_single"]) == \
        condition_id(cards["lutey2013_515nm_10ns_multi"]) == "515nm_10ns"
    assert condition_id(cards["colina2011_532nm_10ns"], {"laser": {"x": 1}}) == \
        "532nm_10ns_colina2011_532nm_10ns"


# --------------------------------------------------------------------------
# the plan
# --------------------------------------------------------------------------


def test_paper_plan():
    plan = make_plan(paper_config(), REPO)
    assert plan.study == "paper"
    assert sorted(plan.cards) == sorted(p.stem for p in datasets.card_paths(REPO / "data/experimental"))
    # 5 datasets, 8 fluences each; the full prediction and the paper box on every dataset, no_evaporation for
    # 35 ns; Lutey 515 nm single and multi share their runs (4 conditions)
    assert len(plan.entries) == 5 * 8 * 2 + 8
    assert len(plan.runs) == 4 * 8 * 2 + 8 + 1
    variants = {(d, v) for d, v in plan.pairs}
    assert ("colina2011_1064nm_35ns", "no_evaporation") in variants
    assert sum(v == "no_evaporation" for _, v in variants) == 1
    for run in plan.runs.values():
        pulse = run.scene["laser"]["pulse_duration_definition"]
        if run.variant == EVOLUTION:  # Figs 5-6: the whole box, the paper's pulse
            assert (run.kind, run.scene["domain"]["dimension"], pulse) == ("reading", 3, "window")
        elif run.variant == "paper_box":  # the paper's literal reading, as given: its box, rule and pulse
            domain = run.scene["domain"]
            assert run.kind == "reading" and pulse == "window"
            assert (domain["dimension"], domain["size_um"], domain["spacing_um"]) == (3, [4.8, 4.8, 10.4], 0.2)
            assert run.scene["numerics"]["phase_explosion_front"] == "particle"
        else:  # a prediction: its geometry and spacing are its own, its pulse the card's (each duration a FWHM)
            assert run.kind == "prediction" and run.scene["numerics"]["phase_explosion_front"] == "held_conduction"
            assert pulse == "fwhm"
    scene = plan.runs[("1064nm_35ns", "no_evaporation", "F46p500")].scene
    assert scene["physics"]["evaporation"] is False
    assert (scene["laser"]["wavelength_nm"], scene["laser"]["pulse_duration_ns"],
            scene["laser"]["fluence_J_cm2"]) == (1064, 35, 46.5)
    evo = plan.evolution
    assert (evo.variant, evo.tag) == (EVOLUTION, "F7p500")
    assert evo.scene["numerics"]["reduce"] is False
    assert evo.scene["output"]["snapshot_times_ns"] == [4, 5, 6, 8, 10]
    assert evo.scene["output"]["probe_depths_um"][-1] == 0.8
    assert [f["name"] for f in plan.depth_figures] == ["fig07", "fig08", "fig09", "fig10"]


def test_quick_plan_is_small():
    plan = make_plan(quick_config(), REPO)
    assert len(plan.runs) <= 40
    assert plan.evolution.scene["domain"]["size_um"] == [2.4, 2.4, 4.0]


def test_solid_reflectivity_override_gets_its_own_condition(tmp_path):
    data = tmp_path / "data"
    shutil.copytree(REPO / "data/experimental", data)
    card = data / "lutey2013_515nm_10ns_multi.yaml"
    card.write_text(card.read_text().replace("solid_reflectivity: null", "solid_reflectivity: 0.8"))
    config = paper_config()
    config["datasets_dir"] = str(data)
    plan = make_plan(config, "/")
    keys = {e["run"][0] for e in plan.entries if e["dataset"] == "lutey2013_515nm_10ns_multi"}
    assert keys == {"515nm_10ns_R0p800"}
    run = next(r for r in plan.runs.values() if r.condition == "515nm_10ns_R0p800")
    assert run.scene["laser"]["solid_reflectivity"] == 0.8


@pytest.mark.parametrize("change, message", [
    (lambda c: c["datasets"]["options"].update({"nope": {}}), "no card for nope"),
    (lambda c: c["datasets"].update({"select": ["nope"]}), "no card for nope"),
    (lambda c: c["datasets"]["options"]["colina2011_1064nm_35ns"].update({"variants": ["x"]}),
     "unknown variant or reading 'x'"),
    (lambda c: c["readings"]["paper_box"]["domain"].update({"spacing_um": 0.7}), "invalid scene"),
    (lambda c: c["readings"].update({"full": {}}), "in both variants and readings"),
    (lambda c: c["variants"].update({EVOLUTION: {}}), "reserved"),
    (lambda c: c["depth_figures"][0]["datasets"].append("nope"), "not in the study"),
    # keys the study sets per run are refused, not silently replaced
    (lambda c: c["scene"].update({"laser": {"fluence_J_cm2": -1}}), r"scene.laser.fluence_J_cm2 = -1: set per run"),
    (lambda c: c["scene"].update({"laser.wavelength_nm": 355}), r"scene.laser.wavelength_nm = 355: set per run"),
    (lambda c: c["variants"].update({"hot": {"laser": {"fluence_J_cm2": 99}}}), r"variants.hot.laser.fluence_J_cm2"),
])
def test_plan_errors(change, message):
    config = copy.deepcopy(paper_config())
    change(config)
    with pytest.raises(StudyError, match=message):
        make_plan(config, REPO)


# --------------------------------------------------------------------------
# Snakemake
# --------------------------------------------------------------------------


def snakemake(*args, cwd=REPO, timeout=900):
    return subprocess.run(["snakemake", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def job_counts(text):
    """{rule: count} from Snakemake's job stats table."""
    counts = {}
    for line in text.splitlines():
        match = re.match(r"^(\w+)\s+(\d+)$", line.strip())
        if match:
            counts[match.group(1)] = int(match.group(2))
    return counts


def test_dry_run_of_the_paper_study_lists_every_job(tmp_path):
    # a copy, so that results present in the repository do not shorten the list
    work = copy_workflow(tmp_path)
    out = snakemake("-n", "--cores", "2", cwd=work)
    assert out.returncode == 0, out.stderr + out.stdout
    assert "Shell command: None" not in out.stdout + out.stderr  # the profiles print no shell command of scripts
    counts = job_counts(out.stdout)
    # the 73 runs (40 predictions, 32 paper-box readings, the evolution run) and the uncertainty study's nominal
    # predictions at its own fluences, one simulate job each; the uncertainty study's jobs; then the tables and figures
    config = paper_config()
    plan = make_plan(config, REPO)
    uncertainty = make_uncertainty_plan(config, plan, REPO)
    assert len(plan.runs) == 73
    assert counts["simulate"] == len(set(plan.runs) | set(uncertainty.runs))
    parts = {rule: n for rule, n in counts.items() if is_uncertainty_part(rule)}
    assert parts == {f"uncertainty_{job.name}": 1 for job in uncertainty.jobs}
    assert counts["depth_figure"] == 4 and counts["optics_figure"] == 2 and counts["evolution_figure"] == 2
    assert counts["depths"] == counts["metrics"] == counts["optics"] == counts["all"] == 1
    assert counts["uncertainty_collect"] == 1


def copy_workflow(tmp_path):
    work = tmp_path / "work"
    work.mkdir()
    for name in ("Snakefile", "workflow", "profiles", "config", "data"):
        source = REPO / name
        (shutil.copytree if source.is_dir() else shutil.copy)(source, work / name)
    return work


def test_every_job_of_the_default_target_has_its_own_log_and_benchmark(tmp_path):
    """Jobs that run at once never share a log or a benchmark file (the uncertainty parts of one laser did)."""
    work = copy_workflow(tmp_path)
    out = snakemake("-n", "--forceall", "--cores", "2", "--configfile", "config/quick.yaml", cwd=work)
    assert out.returncode == 0, out.stderr[-3000:]
    for field in ("log", "benchmark"):
        paths = re.findall(rf"^\s+{field}: (\S+)$", out.stdout, flags=re.MULTILINE)
        assert any("uncertainty" in path for path in paths), field
        assert len(paths) == len(set(paths)), sorted(p for p in paths if paths.count(p) > 1)[:4]


def test_the_omissions_band_lists_its_paired_jobs_each_with_its_own_log(tmp_path):
    """config/omissions_band.yaml pairs its band with full: one rule per paired job, beside the band's, and no two
    jobs share a log or a benchmark."""
    work = copy_workflow(tmp_path)
    out = snakemake("-n", "--forceall", "--cores", "2", "uncertainty", "--configfile", "config/omissions_band.yaml",
                    cwd=work)
    assert out.returncode == 0, out.stderr[-3000:]
    plan = make_uncertainty_plan(load_config("config/omissions_band.yaml", root=REPO), basedir=REPO)
    parts = {rule for rule in job_counts(out.stdout) if is_uncertainty_part(rule)}
    assert parts == {f"uncertainty_{job.name}" for job in plan.jobs}
    assert {job.reference for job in plan.jobs} == {"", "full"}
    for field in ("log", "benchmark"):
        paths = re.findall(rf"^\s+{field}: (\S+)$", out.stdout, flags=re.MULTILINE)
        assert len(paths) == len(set(paths)), sorted(p for p in paths if paths.count(p) > 1)[:4]


def test_dry_run_picks_up_a_new_card(tmp_path):
    work = copy_workflow(tmp_path)
    for path in SYNTHETIC.iterdir():
        shutil.copy(path, work / "data" / "experimental" / path.name)
    out = snakemake("-n", "--cores", "2", cwd=work)
    assert out.returncode == 0, out.stderr + out.stdout
    # the synthetic card (515 nm, 10 ns, 6-9 J/cm2) joins the 515nm_10ns condition with
    # 8 fluences of its own (its measured 6 and 9 J/cm2 are the ends of its grid): new runs of
    # 515nm_10ns/full and /paper_box (and new uncertainty parts at those fluences), every other run as it was
    counts = job_counts(out.stdout)
    config = paper_config()
    plan = make_plan(config, work)
    uncertainty = make_uncertainty_plan(config, plan, work)
    assert counts["simulate"] == len(set(plan.runs) | set(uncertainty.runs))
    before = make_plan(config, REPO)
    assert all(plan.runs[key].scene == run.scene for key, run in before.runs.items())  # a run's identity is its own
    grown = {key[:2] for key in plan.runs} - {key[:2] for key in before.runs}
    assert not grown  # no new (condition, variant): the card's laser is one the study already runs
    assert {key[:2] for key in set(plan.runs) - set(before.runs)} == {("515nm_10ns", "full"),
                                                                      ("515nm_10ns", "paper_box")}



@pytest.mark.slow
def test_synthetic_threshold_cards_reach_onsets_figure_and_metrics(tmp_path):
    work = copy_workflow(tmp_path)
    data = work / "data" / "experimental"
    for path in [*SYNTHETIC.iterdir(), *THRESHOLDS.iterdir()]:  # cards beside the depth cards, no code change
        shutil.copy(path, data / path.name)
    config = quick_config()
    config.update(study="synthetic", fluence_points=2, numba_cache_dir=str(REPO / ".numba_cache"))
    config["datasets"] = {"select": [SYNTHETIC_ID]}
    config["readings"] = {}
    config["uncertainty"] = None
    config["depth_figures"] = [{"name": "fig99", "datasets": [SYNTHETIC_ID], "title": "synthetic"}]
    config["thresholds"] = {"datasets": ["synthetic_onset_1064nm_5ns"], "relative_resolution": 0.05}
    (work / "config" / "synthetic.yaml").write_text(yaml.safe_dump(config))
    targets = ["results/synthetic/metrics.csv", "reports/synthetic/thresholds.html"]
    assert "thresholds/onsets.png" in snakemake("-n", "--cores", "2", "--configfile", "config/synthetic.yaml",
                                                cwd=work).stdout   # in the default target once a card exists
    out = snakemake(*targets, "--cores", "2", "--configfile", "config/synthetic.yaml", cwd=work)
    assert out.returncode == 0, out.stderr[-3000:]
    assert (work / "reports" / "synthetic" / "thresholds" / "onsets.png").stat().st_size > 10_000

    onset = load_dataset(work / "results" / "synthetic" / "thresholds" / "synthetic_onset_1064nm_5ns.nc")
    assert onset.attrs["status"] == "found" and onset.attrs["synthetic"] == 1
    low, high = float(onset["onset_model_low"]), float(onset["onset_model_high"])
    assert high / low <= 1.05 and low < float(onset["onset_model"]) < high
    assert onset["onset_model"].attrs["units"] == "J/cm2" and onset["onset_spacing"].attrs["units"] == "m"
    # the bracket is what the solver says at the finest spacing: phase explosion at high, none at low
    scene = Scene.from_dict(load_yaml(onset.attrs["scene"]))
    dx = float(onset["onset_spacing"]) * 1e6
    for fluence, explodes in ((low, False), (high, True)):
        run = simulate_column(scene.with_updates({"laser.fluence_J_cm2": fluence}), dx)
        assert (float(run["depth_phase_explosion"]) > 0) == explodes, fluence

    metrics = pd.read_csv(work / targets[0]).set_index("dataset")
    row = metrics.loc["synthetic_onset_1064nm_5ns"]
    assert row["quantity"] == "phase_explosion_onset" and row["status"] == "ok (synthetic card)"
    assert row["onset_model_J_cm2"] == pytest.approx(float(onset["onset_model"]), rel=1e-5)
    assert row["onset_bias_J_cm2"] == pytest.approx(float(onset["onset_model"]) - 10.0, rel=1e-5)
    assert row["onset_inside_measured"] == float(9.0 <= float(onset["onset_model"]) <= 11.0)
    assert metrics.loc[[SYNTHETIC_ID], "onset_model_J_cm2"].isna().all()   # the depth rows have no onset
    collected = load_dataset(work / "results" / "synthetic" / "thresholds.nc")
    assert list(collected["dataset"].values) == ["synthetic_onset_1064nm_5ns"]
    assert collected["onset_model"].attrs["units"] == "J/cm2"


@pytest.mark.slow
def test_synthetic_dataset_reaches_depths_and_metrics(tmp_path):
    work = copy_workflow(tmp_path)
    for path in SYNTHETIC.iterdir():          # one card plus one CSV, no code change
        shutil.copy(path, work / "data" / "experimental" / path.name)
    config = quick_config()
    config.update(study="synthetic", fluence_points=2, numba_cache_dir=str(REPO / ".numba_cache"))
    config["datasets"] = {"select": [SYNTHETIC_ID]}
    config["readings"] = {}
    config["uncertainty"] = None  # the band is not what this test is about (and it costs minutes)
    config["depth_figures"] = [{"name": "fig99", "datasets": [SYNTHETIC_ID], "title": "synthetic"}]
    (work / "config" / "synthetic.yaml").write_text(yaml.safe_dump(config))
    targets = ["results/synthetic/depths.nc", "results/synthetic/metrics.csv"]
    # (targets first: --configfile takes several values)
    out = snakemake(*targets, "--cores", "2", "--configfile", "config/synthetic.yaml", cwd=work)
    assert out.returncode == 0, out.stderr[-3000:]

    depths = load_dataset(work / targets[0])
    assert list(depths["dataset"].values) == [SYNTHETIC_ID]
    assert str(depths["points_status"].sel(dataset=SYNTHETIC_ID).values) == "synthetic"
    assert depths["measured_depth"].sel(dataset=SYNTHETIC_ID).values.tolist() == [0.05, 0.30]
    sim = depths["ablation_depth"].sel(dataset=SYNTHETIC_ID, variant="full")
    assert sim["fluence"].values.tolist() == [6.0, 9.0]
    # the cube holds exactly what the run files say (m -> um)
    for fluence, tag in ((6.0, "F6p000"), (9.0, "F9p000")):
        with xr.open_dataset(work / f"results/synthetic/runs/515nm_10ns/full/{tag}.nc") as run:
            assert float(sim.sel(fluence=fluence)) == pytest.approx(float(run["ablation_depth"]) * 1e6)

    # metrics by hand from the synthetic points (0.05 um at 6 J/cm2, 0.30 um at 9 J/cm2)
    s6, s9 = float(sim.sel(fluence=6.0)), float(sim.sel(fluence=9.0))
    e6, e9 = s6 - 0.05, s9 - 0.30
    row = pd.read_csv(work / targets[1]).set_index(["dataset", "variant"]).loc[(SYNTHETIC_ID, "full")]
    assert row["n_points"] == 2
    assert float(row["rmse_um"]) == pytest.approx(math.sqrt((e6**2 + e9**2) / 2), rel=1e-5)
    assert float(row["mae_um"]) == pytest.approx((abs(e6) + abs(e9)) / 2, rel=1e-5)
    assert float(row["mean_bias_um"]) == pytest.approx((e6 + e9) / 2, rel=1e-5, abs=1e-9)
    assert float(row["mape_percent"]) == pytest.approx(50 * (abs(e6) / 0.05 + abs(e9) / 0.30), rel=1e-5)
    assert float(row["max_abs_error_um"]) == pytest.approx(max(abs(e6), abs(e9)), rel=1e-5)

    # re-running is a no-op
    again = snakemake(*targets, "-n", "--cores", "2", "--configfile", "config/synthetic.yaml", cwd=work)
    assert again.returncode == 0 and "Nothing to be done" in again.stdout + again.stderr

    # a second card at the same laser adds its own runs and rewrites no finished one (a run's identity is its own)
    runs = work / "results" / "synthetic" / "runs"
    finished = {path: path.stat().st_mtime_ns for path in runs.rglob("*.nc")}
    second = f"{SYNTHETIC_ID}_b"
    card = (SYNTHETIC / f"{SYNTHETIC_ID}.yaml").read_text().replace(SYNTHETIC_ID, second)
    (work / "data" / "experimental" / f"{second}.yaml").write_text(
        card.replace("fluence_range_J_cm2: [6.0, 9.0]", "fluence_range_J_cm2: [7.0, 8.0]"))
    (work / "data" / "experimental" / f"{second}.csv").write_text(
        "fluence_J_cm2,depth_um,depth_err_um,note\n7.0,0.1,,SYNTHETIC (not measured)\n")
    config["datasets"] = {"select": [SYNTHETIC_ID, second]}
    (work / "config" / "synthetic.yaml").write_text(yaml.safe_dump(config))
    grown = snakemake(*targets, "--cores", "2", "--configfile", "config/synthetic.yaml", cwd=work)
    assert grown.returncode == 0, grown.stderr[-3000:]
    now = {path: path.stat().st_mtime_ns for path in runs.rglob("*.nc")}
    assert {path for path in finished if now[path] != finished[path]} == set()
    assert {path.name for path in set(now) - set(finished)} == {"F7p000.nc", "F8p000.nc"}
    assert second in load_dataset(work / targets[0])["dataset"].values


def test_a_schema_error_names_its_key_path():
    from sphablate.study.config import complete_config
    from sphablate.study.plan import StudyError

    config = quick_config()
    config["ablation"]["extra_fluences"] = {"colina2011_1064nm_35ns": [-1.0]}
    config["fluence_points"] = "eight"
    with pytest.raises(StudyError) as error:
        complete_config(config, REPO)
    lines = str(error.value).splitlines()
    assert any(line.startswith("config ablation.extra_fluences.colina2011_1064nm_35ns[0] = -1.0: ") for line in lines)
    assert any(line.startswith('config fluence_points = "eight": ') for line in lines), lines
    complete_config(quick_config(), REPO)  # the shipped configs pass
    complete_config(paper_config(), REPO)


def _restated(overlay: dict, base: dict, path: str = "") -> list[str]:
    """Dotted keys of ``overlay`` whose value equals what merging it over ``base`` would keep anyway."""
    same = []
    for key, value in overlay.items():
        where = f"{path}.{key}" if path else str(key)
        if key not in base:
            continue
        if isinstance(value, dict) and isinstance(base[key], dict) and value:
            same += _restated(value, base[key], where)
        elif value == base[key]:
            same.append(where)
    return same


@pytest.mark.parametrize("overlay", sorted(p.name for p in (REPO / "config").glob("*.yaml") if p.name != "config.yaml"))
def test_an_overlay_config_holds_only_its_differences(overlay):
    """An overlay restates no value of config/config.yaml: a changed default then reaches every study."""
    base = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    assert _restated(yaml.safe_load((REPO / "config" / overlay).read_text()), base) == []


def _contains(big, small) -> bool:
    """Whether ``big`` holds every key and value of ``small`` (mappings compared key by key)."""
    if isinstance(small, dict):
        return isinstance(big, dict) and all(key in big and _contains(big[key], value) for key, value in small.items())
    return big == small


def test_load_config_merges_as_snakemake_and_fills_the_schema_defaults():
    from snakemake.utils import update_config

    expected = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    update_config(expected, yaml.safe_load((REPO / "config" / "quick.yaml").read_text()))
    config = quick_config()
    assert _contains(config, expected)
    assert config["uncertainty"]["band_samples"] == 16 and config["uncertainty"]["conf_level"] == 0.95  # defaulted
    assert config["crater"]["fluence_convention"] == "peak" and config["particles_per_thread"] == 12000
    assert not _contains(config, {"crater": {"radii": 31}})  # the overlay's own value, not the default


def test_every_report_caption_reads_config_keys_that_exist():
    """A caption's ``snakemake.config[...]`` chain names keys of the completed config (a missing one renders as
    nothing in the report, silently)."""
    config = paper_config()
    chains = [(rst.name, match) for rst in sorted((REPO / "workflow" / "report").glob("*.rst"))
              for match in re.findall(r"snakemake\.config((?:\[\"[^\"]+\"\])+)", rst.read_text())]
    assert chains
    for name, chain in chains:
        value = config
        for key in re.findall(r"\[\"([^\"]+)\"\]", chain):
            assert isinstance(value, dict) and key in value, f"{name}: snakemake.config{chain}: no key {key!r}"
            value = value[key]
