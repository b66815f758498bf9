"""The prediction (sphablate.prediction, `sphablate predict`): geometry, column depth, refinement, the held front,
and its agreement with the independent finite-volume solve of the same continuum problem."""

import json

import numpy as np
import pytest

from sphablate import cli
from sphablate.prediction import MAX_ORDER, check_refinement, column_depth_um, predict, prediction_scene
from sphablate.scene import Scene
from sphablate.solver import simulate
from sphablate.verification.finite_volume import solve_ablation


def _laser(wavelength, pulse, fluence, **extra):
    return Scene.from_dict({"laser": {"wavelength_nm": wavelength, "pulse_duration_ns": pulse,
                                      "fluence_J_cm2": fluence}, **extra})


def test_the_refinement_check_needs_an_established_order_and_a_bound_within_the_tolerance():
    dx = [0.2, 0.1, 0.05, 0.025]
    assert not check_refinement(dx[:2], [1.0, 1.0], 0.02).converged          # two spacings: no order
    assert check_refinement(dx[:3], [0.0, 0.0, 0.0], 0.02).converged         # nothing removed at any spacing
    assert check_refinement(dx[:3], [0.0026, 0.0035, 0.0040], 0.02).converged  # 4 nm of evaporation, within 2 nm
    assert not check_refinement(dx[:3], [0.0020, 0.0030, 0.0055], 0.02).converged  # 2.5 nm apart, growing
    assert not check_refinement(dx[:3], [1.2, 1.19, 1.17], 0.02).converged   # within 2 % but the difference grew
    assert not check_refinement(dx[:3], [1.3, 1.1, 1.0], 0.02).converged     # first order, 0.1 still to go
    # oscillating: no order; converged only within the tolerance, the spread its error
    oscillating = check_refinement(dx, [1.0096, 0.9157, 0.8161, 0.8432], 0.02)
    assert not oscillating.converged and oscillating.status == "oscillatory"
    settled = check_refinement(dx, [0.4531, 0.4435, 0.4504, 0.4478], 0.02)
    assert settled.converged and settled.error == pytest.approx(0.4504 - 0.4435)
    # an onset sequence that stops while still moving (1064 nm / 5 ns, 20 nm criterion, order ~0.4)
    slow = check_refinement([0.2, 0.1, 0.05, 0.025], [6.37, 6.04, 5.92, 5.83], 0.02, absolute=0.06)
    assert not slow.converged and slow.order < 0.5, slow


@pytest.mark.parametrize("order", [0.6, 1.0, 1.6, 2.5])
def test_the_refinement_error_bounds_the_distance_to_the_limit(order):
    """For depths d = d* + c dx^p, the bound covers |d_finest - d*| at every order, conservatively where the
    order is above the scheme's first order (not confirmed: safety factor 3)."""
    limit, dx = 2.0, [0.2, 0.1, 0.05]
    depths = [limit + 0.4 * x ** order for x in dx]
    check = check_refinement(dx, depths, 0.02)
    assert check.order == pytest.approx(order)
    assert check.error >= abs(depths[-1] - limit)
    if order > MAX_ORDER:
        assert check.error >= 3 * abs(depths[-1] - depths[-2]) - 1e-15


def test_flat_spot_is_a_column_deep_enough_and_the_round_spot_of_a_wide_beam_its_axis_column():
    flat = _laser(1064, 35, 46.5)
    assert prediction_scene(flat, 0.05).get("domain.dimension") == 1
    depth = column_depth_um(prediction_scene(flat, 0.2))
    assert depth % 0.4 == pytest.approx(0.0, abs=1e-9) or depth % 0.4 == pytest.approx(0.4, abs=1e-9)
    wide = _laser(1064, 35, 46.5, **{}).with_updates({"laser.spatial_profile": "gaussian", "laser.spot_radius_um": 5000,
                                                      "laser.fluence_J_cm2": 46.5})
    column = prediction_scene(wide, 0.05)
    assert column.get("laser.spatial_profile") == "flat"
    assert column.get("laser.fluence_J_cm2") == pytest.approx(46.5)
    # the average convention: the column gets the peak fluence F0 = 2 F_avg
    average = wide.with_updates({"laser.fluence_convention": "average", "laser.fluence_J_cm2": 10.0})
    assert prediction_scene(average, 0.05).get("laser.fluence_J_cm2") == pytest.approx(20.0)


def test_held_fronts_are_the_paper_rule_where_nothing_is_ejected():
    """515 nm / 10 ns / 7.5 J/cm2 (evaporation only): neither held front changes anything, bitwise."""
    base = _laser(515, 10, 7.5, domain={"dimension": 1, "size_um": [6.0], "spacing_um": 0.1, "boundary_layers": 4})
    paper = simulate(base.with_updates({"numerics.phase_explosion_front": "particle"}))
    for front in ("held", "held_conduction"):
        held = simulate(base.with_updates({"numerics.phase_explosion_front": front}))
        assert float(held["depth_phase_explosion"]) == 0.0
        for name in ("ablation_depth", "absorbed_energy", "peak_surface_temperature"):
            assert float(held[name]) == float(paper[name]), (front, name)


def _column_depths(wavelength, pulse, fluence, front, spacings, definition="window"):
    out = []
    for dx in spacings:
        scene = _laser(wavelength, pulse, fluence, numerics={"phase_explosion_front": front})
        scene = scene.with_updates({"laser.pulse_duration_definition": definition})
        out.append(float(simulate(prediction_scene(scene, dx))["ablation_depth"]) * 1e6)
    return out


@pytest.mark.slow
def test_held_fronts_converge_at_0p5ns_where_the_paper_rule_does_not():
    """1064 nm / 0.5 ns / 20 J/cm2 in 1D: held 2.412 / 2.362 / 2.336 um at 0.1 / 0.05 / 0.025 um (differences
    shrinking, the finest two 1.1 % apart); the paper's rule 1.30 / 1.51 / 2.13 um (the new surface particle
    after each ejection reflects like the solid). Measured in docs/solver.md, Convergence."""
    held, paper = (_column_depths(1064, 0.5, 20.0, front, (0.1, 0.05, 0.025)) for front in ("held", "particle"))
    assert check_refinement([0.1, 0.05, 0.025], held, 0.02).converged, held
    assert not check_refinement([0.1, 0.05, 0.025], paper, 0.02).converged, paper
    # the held front absorbs what the continuum absorbs; the paper's rule loses it at every ejection
    assert held[2] > 1.05 * paper[2]
    conducting = _column_depths(1064, 0.5, 20.0, "held_conduction", (0.0125,))
    assert conducting[0] == pytest.approx(held[2], rel=0.02)


@pytest.mark.slow
def test_the_conducting_front_ends_with_the_continuum_just_above_the_onset():
    """515 nm / 10 ns window / 35 J/cm2, just above this laser's onset: the front held while the net flux at 0.91 Tc
    is positive ends ~2 ns after the continuum's and lands 6.5 % deep at 0.05 um (2.261 against the reference's
    2.123 um, 8 nm cells), and its bias does not shrink (5.7 % at 0.025 um); the front that counts the conduction
    into the target is 2.2 % deep at 0.05 um (docs/solver.md)."""
    scene = _laser(515, 10, 35.0).with_updates({"laser.pulse_duration_definition": "window"})
    reference = solve_ablation(prediction_scene(scene, 0.2), cell_m=8e-9)["depth"] * 1e6
    conducting = _column_depths(515, 10, 35.0, "held_conduction", (0.05,))[0]
    held = _column_depths(515, 10, 35.0, "held", (0.05,))[0]
    assert conducting == pytest.approx(reference, rel=0.03)
    assert held > 1.05 * reference


def test_predict_reports_its_choices():
    p = predict(_laser(1064, 0.5, 10.0))
    assert p.geometry == "column" and p.converged
    assert p.spacings_um[:3] == [0.2, 0.1, 0.05] and p.spacing_um == p.spacings_um[-1]
    assert p.discretisation_error_um == pytest.approx(
        check_refinement(p.spacings_um, p.depths_um, 0.02).error)
    assert p.discretisation_error_um >= abs(p.depths_um[-1] - p.depths_um[-2])
    assert p.depth_um == pytest.approx(float(p.dataset["ablation_depth"]) * 1e6)
    assert any("1D column" in r for r in p.reasons) and any("converged" in r for r in p.reasons)
    assert p.dataset["refinement_depth"].attrs["units"] == "m"
    assert int(p.dataset["prediction_converged"]) == 1


def test_the_refinement_stops_at_the_finest_spacing_the_scene_allows():
    """numerics.finest_spacing_um: 1064 nm / 0.5 ns / 10 J/cm2 needs 0.00625 um; allowed 0.05 um it stops there and
    says it did not converge."""
    p = predict(_laser(1064, 0.5, 10.0, numerics={"finest_spacing_um": 0.05}))
    assert p.spacings_um == [0.2, 0.1, 0.05] and p.spacing_um == 0.05
    assert not p.converged and "not converged at 0.05 um" in p.reasons[-1]


def test_predict_cli_json(tmp_path, capsys):
    scene = tmp_path / "scene.yaml"
    scene.write_text("laser: {wavelength_nm: 1064, pulse_duration_ns: 0.5, fluence_J_cm2: 5.0}\n")
    out = tmp_path / "p.nc"
    assert cli.main(["predict", str(scene), "--json", "-o", str(out)]) == cli.EXIT_OK
    captured = capsys.readouterr()
    result = json.loads(captured.out)
    for key in ("depth_um", "discretisation_error_um", "geometry", "spacing_um", "converged"):
        assert key in result
    assert result["converged"] is True and result["geometry"] == "column"
    assert "geometry:" in captured.err and out.exists()


def test_predict_cli_bad_input(tmp_path, capsys):
    scene = tmp_path / "scene.yaml"
    scene.write_text("laser: {fluence_J_cm2: -3}\n")
    assert cli.main(["predict", str(scene)]) == cli.EXIT_BAD_INPUT
    assert "laser.fluence_J_cm2" in capsys.readouterr().err


#: the six scenes the prediction is held against the continuum reference with: (wavelength, pulse, fluence,
#: FV cell [nm]); the FV cells are fine enough that halving them moves the depth by < 0.5 %
#: (tests/test_finite_volume.py)
SIX = [(515, 10, 7.5, 16), (515, 10, 25, 16), (532, 10, 15, 16), (1064, 35, 46.5, 16), (1064, 0.5, 10, 4),
       (1064, 0.5, 20, 4)]


@pytest.mark.slow
@pytest.mark.parametrize("wavelength,pulse,fluence,cell_nm", SIX)
def test_prediction_agrees_with_the_continuum_reference(wavelength, pulse, fluence, cell_nm):
    """The prediction (converged) within 3 % of the finite-volume solve of the same 1D problem with removal.

    Measured (docs/solver.md, The prediction against the continuum): see the table there."""
    scene = _laser(wavelength, pulse, fluence)
    p = predict(scene)
    assert p.converged, p.reasons
    reference = solve_ablation(prediction_scene(scene, 0.2), cell_m=cell_nm * 1e-9)
    assert abs(reference["energy_balance_error"]) < 1e-9 * reference["absorbed"]
    assert p.depth_um == pytest.approx(reference["depth"] * 1e6, rel=0.03), (p.depths_um, reference["depth"])
    assert np.isfinite(p.discretisation_error_um)


#: a subset of the model-form net (benchmarks/bench_model_form.py, docs/solver.md "The model-form net"): (wavelength,
#: FWHM [ns], peak fluence [J/cm2], reference cell [nm]) just above each laser's onset, where the physics changes regime
NET_SUBSET = [(1064, 0.5, 8.786, 4), (532, 10, 46.1834, 8)]


@pytest.mark.slow
@pytest.mark.parametrize("wavelength,pulse,fluence,cell_nm", NET_SUBSET)
def test_the_prediction_holds_just_above_the_onset(wavelength, pulse, fluence, cell_nm):
    """Within max(3 %, its discretisation error, 2 nm) of the continuum reference, the experiment's pulse (FWHM)."""
    scene = _laser(wavelength, pulse, fluence).with_updates({"laser.pulse_duration_definition": "fwhm"})
    p = predict(scene)
    reference = solve_ablation(prediction_scene(scene, 0.2), cell_m=cell_nm * 1e-9)
    assert reference["depth_phase_explosion"] > 0  # above the reference's onset
    gap = abs(p.depth_um - reference["depth"] * 1e6)
    assert gap <= max(0.03 * reference["depth"] * 1e6, p.discretisation_error_um, 2e-3), (p.depths_um, p.reasons)


def test_the_study_runner_is_predict_simulate_and_the_fixed_spacing_column():
    """run_study_scene: a prediction is predict's Dataset, a reading the scene as given, a prediction at a given
    spacing the prediction's column at it (the uncertainty band's samples)."""
    from sphablate.prediction import run_study_scene

    scene = Scene.from_dict({"laser": {"wavelength_nm": 1064, "pulse_duration_ns": 0.5, "fluence_J_cm2": 10.0},
                             "domain": {"dimension": 1, "size_um": [6.0]}})
    predicted = float(predict(scene).dataset["ablation_depth"])
    assert float(run_study_scene(scene, "prediction")["ablation_depth"]) == predicted
    assert float(run_study_scene(scene, "reading")["ablation_depth"]) == float(simulate(scene)["ablation_depth"])
    column = run_study_scene(scene, "prediction", 0.05)
    assert float(column["ablation_depth"]) == float(simulate(prediction_scene(scene, 0.05))["ablation_depth"])
    with pytest.raises(ValueError, match="'prediction' or 'reading'"):
        run_study_scene(scene, "box")
