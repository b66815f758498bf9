"""Round spots and pulse trains: the fluence conventions, the crater (independent columns and 3D), the
energy audit over the crater, and trains of pulses."""

import math
import warnings

import numpy as np
import pytest

from sphablate.errors import SphablateWarning
from sphablate.physics.beam import fraction_inside_square, peak_fluence, relative_fluence
from sphablate.scene import Scene, SceneError
from sphablate.solver import simulate

#: a cheap scene: 0.5 ns at 1064 nm, 1D column or small box, coarse spacing
BASE = {"laser": {"wavelength_nm": 1064, "pulse_duration_ns": 0.5, "fluence_J_cm2": 8.0},
        "numerics": {"max_time_step_s": 5e-12}, "output": {"probe_depths_um": [0.0]}}


def scene(**updates):
    return Scene.from_dict(BASE).with_updates(updates)


def quiet(s):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SphablateWarning)
        return simulate(s)


# ------------------------------------------------------------------ conventions and scene checks

def test_fluence_conventions_and_pulse_energy():
    w = 10e-6
    assert peak_fluence("gaussian", 4e4, "peak", w) == 4e4
    assert peak_fluence("gaussian", 4e4, "average", w) == 8e4
    assert peak_fluence("top_hat", 4e4, "average", w) == 4e4
    energy = 5e-6
    # F0 = 2 E / (pi w^2): the integral of F0 exp(-2 r^2 / w^2) over the plane is E
    F0 = peak_fluence("gaussian", 0.0, radius=w, pulse_energy=energy)
    r = np.linspace(0.0, 6 * w, 20001)
    assert np.trapezoid(F0 * relative_fluence(r, "gaussian", w) * 2 * np.pi * r, r) == pytest.approx(energy, rel=1e-8)
    assert peak_fluence("top_hat", 0.0, radius=w, pulse_energy=energy) * math.pi * w**2 == pytest.approx(energy)
    s = Scene.from_dict({"laser": {"spatial_profile": "gaussian", "spot_radius_um": 10, "pulse_energy_uJ": 5}})
    assert s.peak_fluence_J_m2 == pytest.approx(F0)


def test_share_of_a_gaussian_inside_a_square():
    assert fraction_inside_square("gaussian", 1.0, 1.0, 1.0) == pytest.approx(math.erf(math.sqrt(2)) ** 2)
    assert fraction_inside_square("top_hat", 1.0, 2.0, 2.0) == pytest.approx(1.0, rel=1e-14)
    assert fraction_inside_square("top_hat", 1.0, 0.5, 0.5) == pytest.approx(1.0 / math.pi, rel=1e-14)
    # the strip |x| <= R / sqrt(2) holds 2 (x sqrt(R^2 - x^2) + R^2 asin(x / R)) at x = R / sqrt(2): 1 + pi / 2
    h = 1.0 / math.sqrt(2.0)
    assert fraction_inside_square("top_hat", 1.0, h, 2.0) == pytest.approx((1 + math.pi / 2) / math.pi, rel=1e-12)


@pytest.mark.parametrize("laser, domain, field", [
    ({"spatial_profile": "gaussian"}, {}, "laser.spot_radius_um"),
    ({"spot_radius_um": 3.0}, {}, "laser.spot_radius_um"),
    ({"pulse_energy_uJ": 3.0}, {}, "laser.pulse_energy_uJ"),
    ({"spatial_profile": "gaussian", "spot_radius_um": 3.0}, {"dimension": 2, "size_um": [4.8, 10.4]},
     "laser.spatial_profile"),
    ({"pulses": 3}, {}, "laser.repetition_rate_kHz"),
    ({"pulses": 3, "repetition_rate_kHz": 2e5}, {}, "laser.repetition_rate_kHz"),
    ({"pulses": 0}, {}, "laser.pulses"),
])
def test_bad_beam_settings_name_the_field(laser, domain, field):
    with pytest.raises(SceneError, match=field.replace(".", r"\.")):
        Scene.from_dict({"laser": laser, "domain": domain})


def test_the_validated_range_is_checked_on_the_peak_fluence():
    spot = {"spatial_profile": "gaussian", "spot_radius_um": 10.0}
    assert Scene.from_dict({"laser": {**spot, "fluence_J_cm2": 30.0, "fluence_convention": "average"}}) \
        .scope_warnings()[0].startswith("the peak fluence F0 = 60 J/cm2 is outside")
    assert Scene.from_dict({"laser": {**spot, "fluence_J_cm2": 30.0}}).scope_warnings() == []
    # 1 uJ on w = 10 um: F0 = 2 E / (pi w^2) = 0.64 J/cm2, inside, whatever fluence_J_cm2 says
    assert Scene.from_dict({"laser": {**spot, "fluence_J_cm2": 100.0, "pulse_energy_uJ": 1.0}}).scope_warnings() == []


def test_a_train_ends_after_its_last_pulse():
    s = Scene.from_dict({"laser": {"pulse_duration_ns": 10, "pulses": 3, "repetition_rate_kHz": 1e4}})
    assert s.end_time_s == pytest.approx(2 * 100e-9 + 10e-9)


# ------------------------------------------------------------------ craters

def test_a_very_wide_gaussian_is_the_flat_column_on_the_axis():
    """Columns model at w = 1 mm: its axis column is the flat 1D column, bitwise; the profile is flat."""
    flat = quiet(scene(**{"domain.dimension": 1, "domain.size_um": [10.4]}))
    wide = quiet(scene(**{"laser.spatial_profile": "gaussian", "laser.spot_radius_um": 1000.0}))
    assert wide.attrs["crater_model"] == "independent 1D columns"
    assert float(wide["ablation_depth"]) == float(flat["ablation_depth"])
    assert float(wide["crater_depth"][0]) == float(flat["ablation_depth"])
    assert np.all(np.diff(wide["crater_depth"].values) <= 0)  # deepest on the axis
    assert float(wide["crater_depth"][-1]) < float(wide["crater_depth"][0])


def test_a_very_wide_gaussian_in_3d_is_the_flat_box():
    """The same beam on the 3D box (no reduction): within the 1e-5 fluence change across the box."""
    box = {"domain.dimension": 3, "domain.size_um": [2.4, 2.4, 4.0], "domain.spacing_um": 0.4,
           "numerics.reduce": False}
    flat = quiet(scene(**box))
    wide = quiet(scene(**box, **{"laser.spatial_profile": "gaussian", "laser.spot_radius_um": 1000.0}))
    assert wide.attrs["crater_model"] == "3D"
    assert float(wide["ablation_depth"]) == pytest.approx(float(flat["ablation_depth"]), rel=1e-4)
    assert float(wide["crater_volume"]) == pytest.approx(float(flat["ablation_depth_mean"]) * 1.6e-6**2, rel=1e-3)


def test_the_crater_energy_audit_integrates_over_the_radius():
    s = scene(**{"laser.spatial_profile": "gaussian", "laser.spot_radius_um": 40.0, "numerics.crater_columns": 9})
    ds = quiet(s)
    assert abs(float(ds["crater_energy_balance_error"])) < 1e-10
    # the incident energy is the trapezoid rule of the beam over 0 ... 1.5 w, which approaches the analytic integral
    w, F0 = 40e-6, 8.0e4
    exact = 0.5 * math.pi * w**2 * F0 * (1 - math.exp(-2 * 1.5**2))
    assert float(ds["crater_incident_energy"]) == pytest.approx(exact, rel=0.03)
    r = ds["radius"].values
    assert np.allclose(ds["local_fluence"].values, 8.0 * np.exp(-2 * (r / w) ** 2), rtol=1e-12)
    d = ds["crater_depth"].values
    diameter = float(ds["crater_diameter"])
    assert 0 < diameter < 2 * r[-1]
    k = np.flatnonzero(d < 0.01e-6)[0]
    assert r[k - 1] <= diameter / 2 <= r[k]


def test_the_columns_model_holds_against_3d_on_a_small_spot():
    """w = 3 um, 0.5 ns, 20 J/cm2 peak: the crater as independent columns against the 3D box (quarter box of
    12.8 x 12.8 um at 0.2 um). Stated tolerance: axis depth within one spacing (at 0.5 ns the depth moves by
    whole layers, docs/solver.md), volume within 15 %, diameter within 5 % (measured: 1.2 vs 1.2 um,
    11.0 vs 9.7 um3, 5.43 vs 5.52 um)."""
    spot = {"laser.spatial_profile": "gaussian", "laser.spot_radius_um": 3.0, "laser.fluence_J_cm2": 20.0,
            "domain.size_um": [12.8, 12.8, 4.0], "domain.spacing_um": 0.2}
    columns = quiet(scene(**spot, **{"numerics.crater_model": "columns"}))
    box = quiet(scene(**spot, **{"numerics.crater_model": "3d"}))
    assert columns.attrs["crater_model"] == "independent 1D columns"
    assert box.attrs["crater_model"] == "3D"
    assert abs(float(box["ablation_depth"]) - float(columns["ablation_depth"])) <= 0.2e-6
    assert float(box["crater_volume"]) == pytest.approx(float(columns["crater_volume"]), rel=0.15)
    assert float(box["crater_diameter"]) == pytest.approx(float(columns["crater_diameter"]), rel=0.05)


def test_the_crater_model_choice_and_its_reason_are_recorded():
    wide = scene(**{"laser.spatial_profile": "gaussian", "laser.spot_radius_um": 40.0})
    small = scene(**{"laser.spatial_profile": "gaussian", "laser.spot_radius_um": 0.4,
                     "domain.size_um": [4.8, 4.8, 4.0], "domain.spacing_um": 0.4})
    assert "independent 1D columns" in quiet(wide).attrs["reduction"]
    ds = quiet(small)
    assert ds.attrs["crater_model"] == "3D" and "3D kept" in ds.attrs["reduction"]


# ------------------------------------------------------------------ pulse trains

TRAIN_COLUMN = {"domain.dimension": 1, "domain.size_um": [4.0], "domain.spacing_um": 0.2,
                "numerics.max_time_step_between_pulses_s": 1e-9}


def test_pulses_far_apart_each_remove_the_single_pulse_depth():
    """At 1 MHz the 4 um column returns to 300 K between pulses: each pulse removes what one pulse does."""
    single = quiet(scene(**TRAIN_COLUMN))
    train = quiet(scene(**TRAIN_COLUMN, **{"laser.pulses": 3, "laser.repetition_rate_kHz": 1000.0}))
    d1 = float(single["ablation_depth"])
    assert train["depth_after_pulse"].size == 3
    assert np.allclose(train["depth_per_pulse"].values, d1, rtol=0.02)
    assert np.all(train["surface_temperature_before_pulse"].values < 301.0)
    assert "act independently" in train.attrs["warnings"]
    assert abs(float(train["energy_balance_error"])) < 1e-10
    assert float(train["incident_energy"]) == pytest.approx(3 * 8.0e4, rel=1e-12)


def test_pulses_close_together_heat_each_other():
    """At 200 MHz (5 ns apart) the residual heat of a pulse raises the next one's depth."""
    single = quiet(scene(**TRAIN_COLUMN))
    train = quiet(scene(**TRAIN_COLUMN, **{"laser.pulses": 2, "laser.repetition_rate_kHz": 2e5}))
    assert float(train["surface_temperature_before_pulse"][1]) > 500.0
    assert float(train["depth_per_pulse"][1]) > float(single["ablation_depth"])
    assert abs(float(train["energy_balance_error"])) < 1e-10


def test_the_step_between_pulses_does_not_cross_a_pulse():
    """A large step cap between pulses changes nothing while a pulse is on: same depths within 1 %."""
    small = quiet(scene(**{**TRAIN_COLUMN, "numerics.max_time_step_between_pulses_s": 5e-12,
                           "numerics.dark_time_stepping": "explicit", "laser.pulses": 2,
                           "laser.repetition_rate_kHz": 1e5}))
    large = quiet(scene(**TRAIN_COLUMN, **{"numerics.dark_time_stepping": "explicit", "laser.pulses": 2,
                                           "laser.repetition_rate_kHz": 1e5}))
    assert large.attrs["n_steps"] < 0.6 * small.attrs["n_steps"]  # the dark time's steps: 10 us at 5 ps or 1 ns
    assert np.allclose(large["depth_after_pulse"], small["depth_after_pulse"], rtol=0.01)


# 1064 nm, 10 ns, 5 J/cm2 on a 20 um column at 0.1 um: the surface melts and a little evaporates each pulse
DARK_COLUMN = {"laser.wavelength_nm": 1064, "laser.pulse_duration_ns": 10.0, "laser.fluence_J_cm2": 5.0,
               "domain.dimension": 1, "domain.size_um": [20.0], "domain.spacing_um": 0.1}


def _train(pulses, rate_kHz, **numerics):
    return quiet(scene(**DARK_COLUMN, **{"laser.pulses": pulses, "laser.repetition_rate_kHz": rate_kHz,
                                         "numerics.end_time_ns": (pulses - 1) / rate_kHz * 1e6 + 10.0,
                                         **{f"numerics.{key}": value for key, value in numerics.items()}}))


def test_the_dark_time_of_a_common_repetition_rate_costs_little():
    """Two pulses 100 us apart (10 kHz) take under 3x the steps of one pulse (stepped explicitly at the in-pulse
    cap the gap alone would take 2e7 steps) and give each pulse the single pulse's depth within 1 %."""
    single = quiet(scene(**DARK_COLUMN))
    train = _train(2, 10.0)
    assert train.attrs["n_steps"] < 3 * single.attrs["n_steps"]
    assert np.allclose(train["depth_per_pulse"], float(single["ablation_depth"]), rtol=0.01)
    assert abs(float(train["energy_balance_error"])) < 1e-10
    assert float(train["surface_temperature_before_pulse"][1]) < 301.0


def test_implicit_dark_steps_agree_with_the_fully_stepped_train():
    """Three pulses 10 us apart (100 kHz), where the residual heat raises each pulse's depth: the implicit dark
    time against the explicit one at the stability limit of the heat equation (no cap between the pulses):
    depths within 1 %, the energy audit closed in both, 20x fewer steps."""
    implicit = _train(3, 100.0)
    explicit = _train(3, 100.0, dark_time_stepping="explicit")
    assert np.allclose(implicit["depth_after_pulse"], explicit["depth_after_pulse"], rtol=0.01)
    assert float(explicit["depth_per_pulse"][2]) > 1.02 * float(explicit["depth_per_pulse"][0])  # heat carried over
    assert implicit.attrs["n_steps"] * 20 < explicit.attrs["n_steps"]
    for ds in (implicit, explicit):
        assert abs(float(ds["energy_balance_error"])) < 1e-10


# ------------------------------------------------------------------ cards and the crater study

def _config():
    from pathlib import Path

    from sphablate.study.config import load_config

    repo = Path(__file__).resolve().parents[1]
    config = load_config("config/quick.yaml", root=repo)
    config["datasets_dir"] = str(repo / "data" / "experimental")
    return config, repo


def test_the_crater_study_runs_each_dataset_on_the_stated_spot():
    from sphablate.study.crater import CRATER_VARIANT, make_crater_plan

    config, repo = _config()
    plan = make_crater_plan(config, basedir=repo)
    assert {e["dataset"] for e in plan.entries} == set(config["crater"]["datasets"])
    assert len(plan.runs) == 2 * config["crater"]["fluences_per_dataset"]
    for run in plan.runs.values():
        laser, domain = run.scene["laser"], run.scene["domain"]
        assert run.variant == CRATER_VARIANT
        assert laser["spatial_profile"] == "gaussian" and laser["spot_radius_um"] == 40
        # the box 4 w wide (2 w from the axis to the sink layers) and as deep as the default scene's
        assert domain["dimension"] == 3 and domain["size_um"][0] >= 4 * 40 and domain["size_um"][-1] == 10.4


def test_a_card_may_state_its_beam_and_the_condition_says_so(tmp_path):
    import shutil
    from pathlib import Path

    import yaml

    from sphablate.datasets import DatasetError, load_card
    from sphablate.study.plan import condition_id, dataset_scene

    source = Path(__file__).resolve().parents[1] / "tests" / "data" / "synthetic"
    for path in source.iterdir():
        shutil.copy(path, tmp_path / path.name)
    card_path = next(tmp_path.glob("*.yaml"))
    doc = yaml.safe_load(card_path.read_text())
    doc["beam"] = {"spatial_profile": "gaussian", "spot_radius_um": 20, "pulses": 5, "repetition_rate_kHz": 100}
    card_path.write_text(yaml.safe_dump(doc))
    card = load_card(card_path)
    assert condition_id(card) == "515nm_10ns_gaussian20um_5x100kHz"
    _, scene = dataset_scene({"datasets": {}, "scene": {}}, card, card.id)
    assert scene["laser"]["pulses"] == 5 and scene["laser"]["spot_radius_um"] == 20
    doc["beam"] = {"spatial_profile": "gaussian"}
    card_path.write_text(yaml.safe_dump(doc))
    with pytest.raises(DatasetError, match=r"beam: laser\.spot_radius_um"):
        load_card(card_path)
