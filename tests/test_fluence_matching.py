"""One rule maps a measured fluence to its run, on both sides (planner and metrics).

A measured point is simulated at :func:`sphablate.study.simulated_fluence` of its fluence; the
depth cube records that run's fluence for the point (``measured_run_fluence``) and the metrics
look the run up by the recorded value. Over random digitised fluences (any number of decimals)
every point must find its run: a matcher that re-derived the fluence with its own tolerance
failed for about 1 in 80 four-decimal fluences (15.0145 J/cm2, say).
"""

import shutil
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from sphablate.analysis.metrics import OK, metrics_table
from sphablate.study import depth_cube, fluence_tag, make_plan, simulated_fluence
from sphablate.study.config import load_config

REPO = Path(__file__).resolve().parents[1]
SYNTHETIC_ID = "synthetic_test_515nm_10ns"


def _plan(tmp_path, fluences):
    data = tmp_path / "data"
    shutil.rmtree(data, ignore_errors=True)
    data.mkdir(parents=True)
    card = (REPO / "tests/data/synthetic" / f"{SYNTHETIC_ID}.yaml").read_text()
    (data / f"{SYNTHETIC_ID}.yaml").write_text(card)
    rows = "".join(f"{f!r},0.1,,SYNTHETIC (not measured)\n" for f in fluences)
    (data / f"{SYNTHETIC_ID}.csv").write_text("fluence_J_cm2,depth_um,depth_err_um,note\n" + rows)
    config = load_config("config/quick.yaml", root=REPO)
    config.update(datasets_dir=str(data), datasets={"select": [SYNTHETIC_ID]}, depth_figures=[])
    return make_plan(config, "/")


def test_the_reported_fluence_maps_to_its_run(tmp_path):
    assert simulated_fluence(15.0145) == 15.014 and fluence_tag(15.0145) == "F15p014"
    plan = _plan(tmp_path, [7.0, 15.0145])
    cube = depth_cube(plan, {key: _values() for key in plan.runs})
    assert set(cube["measured_run_fluence"].values[0]) == {7.0, 15.014}
    assert (metrics_table(cube, plan.pairs)["status"] == OK).all()


def _values():
    return {"ablation_depth": 1e-7, "depth_phase_explosion": 0.0, "depth_evaporation": 1e-7,
            "peak_surface_temperature": 3000.0, "energy_balance_error": 0.0, "wall_time_s": 1.0, "n_steps": 10.0,
            "depth_limited_by_box": 0.0}


fluence = st.floats(min_value=5.5, max_value=9.5, allow_nan=False, allow_infinity=False)
four_decimals = st.integers(min_value=55000, max_value=95000).map(lambda n: n / 1e4)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.one_of(fluence, four_decimals), min_size=1, max_size=6, unique_by=simulated_fluence))
def test_every_measured_point_finds_its_run(tmp_path_factory, fluences):
    plan = _plan(tmp_path_factory.mktemp("fluences"), fluences)
    run_fluences = {run.fluence for run in plan.runs.values() if run.variant == "full"}
    assert {simulated_fluence(f) for f in fluences} <= run_fluences
    cube = depth_cube(plan, {key: _values() for key in plan.runs})
    recorded = cube["measured_run_fluence"].values[0]
    assert np.isfinite(recorded[: len(fluences)]).all()
    assert (metrics_table(cube, plan.pairs)["status"] == OK).all()
