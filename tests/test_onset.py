"""The model's onset fluence (sphablate.onset): a bisection whose final bracket is what the solver says at its ends,
its statuses outside the search range, and named errors."""

import math

import pytest

from sphablate.onset import ABOVE_RANGE, BELOW_RANGE, FOUND, find_onset
from sphablate.prediction import SPACINGS_UM, check_refinement, simulate_column
from sphablate.scene import Scene
from sphablate.schema import InputError

COARSE = (0.2, 0.1, 0.05)
SCENE = Scene.from_dict({"laser": {"wavelength_nm": 1064, "pulse_duration_ns": 5},
                         "numerics": {"max_time_step_s": 5e-11}})


def test_ablation_threshold_bracket_holds_at_its_ends_and_settles():
    onset = find_onset(SCENE, "ablation_threshold", detection_depth_um=0.02, search_range=(0.5, 46.5),
                       relative_resolution=0.02)
    assert onset.status == FOUND and onset.converged
    low, high = onset.bracket_J_cm2
    assert high / low <= 1.02 and onset.fluence_J_cm2 == pytest.approx(math.sqrt(low * high))
    assert onset.spacings_um == list(SPACINGS_UM[:len(onset.onsets_J_cm2)]) and len(onset.onsets_J_cm2) >= 3
    check = check_refinement(onset.spacings_um, onset.onsets_J_cm2, SCENE.numerics.depth_tolerance,
                             0.02 * max(onset.onsets_J_cm2))
    assert onset.discretisation_error_J_cm2 == pytest.approx(check.error)
    assert onset.discretisation_error_J_cm2 >= abs(onset.onsets_J_cm2[-1] - onset.onsets_J_cm2[-2])
    for fluence, deep_enough in ((low, False), (high, True)):
        run = simulate_column(SCENE.with_updates({"laser.fluence_J_cm2": fluence}), onset.spacing_um)
        assert (float(run["ablation_depth"]) * 1e6 >= 0.02) == deep_enough, fluence


def test_no_onset_inside_the_range_says_which_side():
    above = find_onset(SCENE, "phase_explosion_onset", search_range=(0.5, 2.0), spacings_um=COARSE)
    assert above.status == ABOVE_RANGE and math.isnan(above.fluence_J_cm2) and above.n_runs == 2
    below = find_onset(SCENE, "ablation_threshold", detection_depth_um=0.02, search_range=(40.0, 46.5),
                       spacings_um=COARSE)
    assert below.status == BELOW_RANGE and math.isnan(below.fluence_J_cm2)


@pytest.mark.parametrize("kwargs, message", [
    ({"quantity": "melting"}, "quantity = 'melting': one of phase_explosion_onset, ablation_threshold"),
    ({"quantity": "ablation_threshold"}, "detection_depth_um = None: ablation_threshold needs"),
    ({"quantity": "phase_explosion_onset", "detection_depth_um": 0.02}, "detection_depth_um is for"),
    ({"quantity": "phase_explosion_onset", "search_range": (5.0, 2.0)}, "search_range = [5.0, 2.0]"),
    ({"quantity": "phase_explosion_onset", "relative_resolution": 0.0}, "relative_resolution = 0.0"),
])
def test_bad_requests_are_named(kwargs, message):
    with pytest.raises(InputError) as err:
        find_onset(SCENE, **kwargs)
    assert message in str(err.value)


def test_a_3d_crater_is_refused():
    small_spot = SCENE.with_updates({"laser": {"spatial_profile": "gaussian", "spot_radius_um": 1.0}})
    with pytest.raises(InputError, match="onsets are found in a column only"):
        find_onset(small_spot, "phase_explosion_onset")


def test_cli_onset_prints_the_converged_onset_and_refuses_a_missing_detection_depth(tmp_path, capsys):
    import json

    from sphablate import cli

    scene = tmp_path / "scene.yaml"
    scene.write_text("laser: {wavelength_nm: 1064, pulse_duration_ns: 5}\nnumerics: {max_time_step_s: 5.0e-11}\n")
    assert cli.main(["onset", str(scene), "--resolution", "0.05", "--json"]) == cli.EXIT_OK
    captured = capsys.readouterr()
    onset = json.loads(captured.out)
    assert onset["status"] == FOUND and onset["quantity"] == "phase_explosion_onset"
    low, high = onset["bracket_J_cm2"]
    assert low < onset["fluence_J_cm2"] < high <= 1.05 * low
    assert "spacing 0.2 um: onset in" in captured.err
    assert cli.main(["onset", str(scene), "--quantity", "ablation_threshold"]) == cli.EXIT_BAD_INPUT
    assert "--detection-depth-nm = None: give it with --quantity ablation_threshold" in capsys.readouterr().err
