"""Grid convergence formulas (sphablate.analysis.convergence) on synthetic sequences of known order, and
the speed_accuracy / stability planning (sphablate.study) without running the solver."""

import math

import numpy as np
import pytest

from sphablate.analysis import convergence as cv
from sphablate.study import StudyError, make_plan, make_speed_accuracy_plan, make_stability_plan
from sphablate.study.stability import check_stability_run


def _sequence(p, exact=1.0, c=0.7, spacings=(0.4, 0.2, 0.1)):
    return [exact + c * s ** p for s in spacings]


@pytest.mark.parametrize("p", [0.8, 1.0, 1.5, 2.0, 3.0])
def test_observed_order_and_richardson_recover_a_known_order(p):
    d = _sequence(p)
    assert cv.observed_order(*d) == pytest.approx(p, rel=1e-12)
    conv = cv.convergence((0.4, 0.2, 0.1), d)
    assert conv.status == "monotone"
    assert conv.extrapolated == pytest.approx(1.0, abs=1e-12)  # exact for a pure power law
    # GCI = Fs |d* - d3|
    assert conv.error == pytest.approx(cv.GCI_SAFETY_FACTOR * abs(conv.extrapolated - d[-1]), rel=1e-10)
    assert conv.reference_kind == "richardson"


def test_decreasing_sequences_and_other_ratios():
    d = [1.0 - 0.5 * s ** 2 for s in (0.9, 0.3, 0.1)]  # ratio 3, approached from below
    conv = cv.convergence((0.9, 0.3, 0.1), d)
    assert conv.ratio == pytest.approx(3.0)
    assert conv.order == pytest.approx(2.0)
    assert conv.extrapolated == pytest.approx(1.0)


def test_the_finest_constant_ratio_triple_is_used():
    spacings = (0.4, 0.3, 0.2, 0.1, 0.05)
    d = [2.0 + s for s in spacings]
    conv = cv.convergence(spacings, d)
    assert conv.spacings == (0.2, 0.1, 0.05)
    assert conv.order == pytest.approx(1.0)
    with pytest.raises(ValueError, match="constant refinement ratio"):
        cv.convergence((0.4, 0.3, 0.1), [1, 2, 3])
    with pytest.raises(ValueError, match="three spacings"):
        cv.convergence((0.4, 0.2), [1, 2])


def test_non_monotone_sequences_get_no_order():
    osc = cv.convergence((0.4, 0.2, 0.1), [1.0, 1.2, 1.1])
    assert osc.status == "oscillatory" and math.isnan(osc.order) and math.isnan(osc.extrapolated)
    assert osc.reference == 1.1 and osc.reference_kind == "finest"
    assert osc.error == pytest.approx(0.2)
    div = cv.convergence((0.4, 0.2, 0.1), [1.0, 1.1, 1.3])
    assert div.status == "divergent" and math.isnan(div.order)
    assert math.isnan(cv.observed_order(1.0, 1.2, 1.1))
    exact = cv.convergence((0.4, 0.2, 0.1), [0.0, 0.0, 0.0])
    assert exact.status == "exact" and exact.error == 0 and exact.reference == 0.0
    assert "not monotone" in osc.note and "order" in cv.convergence((0.4, 0.2, 0.1), _sequence(2)).note


@pytest.mark.parametrize("p", [0.08, 0.3, 4.0, 7.8])
def test_an_order_outside_the_asymptotic_range_is_not_extrapolated(p):
    d = _sequence(p)
    conv = cv.convergence((0.4, 0.2, 0.1), d)
    assert conv.status == "monotone" and conv.order == pytest.approx(p) and not conv.asymptotic
    assert conv.reference == d[-1] and conv.reference_kind == "finest"
    clipped = min(max(p, cv.ASYMPTOTIC_ORDERS[0]), cv.ASYMPTOTIC_ORDERS[1])
    assert conv.error == pytest.approx(cv.GCI_UNCONFIRMED_SAFETY_FACTOR * abs(d[-1] - d[-2]) / (2.0 ** clipped - 1))
    assert "not used" in conv.note


def test_the_515nm_sequence_that_extrapolated_to_a_negative_depth():
    # column depths [um] at 0.2 / 0.1 / 0.05 um, 515 nm, 10 ns, 26.4 J/cm2 (paper study, 2026-12-17):
    # p = 0.08, the Richardson depth -0.03 um; the reference is the finest depth, the error bar covers 0
    conv = cv.convergence((0.2, 0.1, 0.05), [0.7903777667798259, 0.745769350516943, 0.7035380337660709])
    assert conv.extrapolated < 0 < conv.reference == pytest.approx(0.70354, abs=1e-5)
    assert conv.reference - conv.error < 0.5


def test_pareto_front_and_recommendation():
    cost = np.array([1.0, 2.0, 3.0, 4.0, 2.5])
    err = np.array([0.10, 0.05, 0.05, 0.01, 0.20])
    assert cv.pareto_front(cost, err).tolist() == [True, True, False, True, False]
    depth = np.array([1.10, 1.05, 1.019, 1.001, 0.97])
    assert cv.recommend(depth, cost, 1.0, 0.02) == 2  # cheapest within 2 %: 3.0 (1.9 %) beats 4.0
    assert cv.recommend(depth, cost, 1.0, 0.0005) is None
    assert cv.recommend(depth, cost, math.nan) is None
    assert cv.recommend([0.0, 0.1], [5.0, 1.0], 0.0) == 0  # zero reference: exactly zero only


@pytest.fixture(scope="module")
def paper_config():
    from sphablate.study.config import load_config

    return load_config()


def test_speed_accuracy_plan_keeps_the_geometry_and_names_runs(paper_config):
    plan = make_plan(paper_config)
    sa = make_speed_accuracy_plan(paper_config, plan)
    assert len(sa.runs) == len(sa.entries) == 68
    for run in sa.runs.values():
        dom = run.scene["domain"]
        assert dom["size_um"] == [4.8, 4.8, 10.4]
        assert dom["boundary_layers"] * dom["spacing_um"] == pytest.approx(0.4)
        assert run.variant.startswith("sa_dx")
    assert not set(sa.runs) & set(plan.runs)
    unreduced = [e for e in sa.entries if not e["reduce"]]
    assert {e["spacing_um"] for e in unreduced} == {0.4, 0.2}
    bad = {**paper_config, "speed_accuracy": {**paper_config["speed_accuracy"], "spacings_um": [0.4, 0.3, 0.2]}}
    with pytest.raises(StudyError, match="0.3 um does not divide"):
        make_speed_accuracy_plan(bad, plan)


def test_stability_plan_snapshots_the_end_and_flags_zero_depth(paper_config):
    st = make_stability_plan(paper_config, make_plan(paper_config))
    assert len(st.runs) == 30
    for entry in st.entries:
        run = st.runs[entry["run"]]
        end = run.scene["numerics"]["end_time_ns"] or run.scene["laser"]["pulse_duration_ns"]
        assert run.scene["output"]["snapshot_times_ns"] == [pytest.approx(end)]
    zero = {e["sweep"] for e in st.entries if e["expect_zero_depth"]}
    assert zero == {"below_threshold_1d", "below_threshold_2d", "below_threshold_3d"}


def test_check_stability_run_on_a_tiny_run():
    from sphablate.scene import Scene
    from sphablate.solver import simulate

    scene = Scene.from_dict({"laser": {"fluence_J_cm2": 0.5}, "domain": {"dimension": 1, "size_um": [3.0]},
                             "output": {"snapshot_times_ns": [10.0]}})
    row = check_stability_run(simulate(scene), expect_zero_depth=True)
    assert row["finite"] and row["audit_ok"] and row["temperature_ok"] and row["zero_ok"]
    assert row["depth_um"] == 0.0 and row["max_T_target_K"] < row["Tc_K"]
    assert row["floor_steps"] == 2000
