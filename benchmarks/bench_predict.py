"""Benchmark the prediction: the cost of `sphablate predict` per point and its distance from the continuum reference.

For the six scenes the prediction is held against (tests/test_prediction.py), the prediction (the refinement
from 0.2 um until converged, in one process after a warm-up run, so the compile is excluded) and the
finite-volume solve of the same 1D problem with removal (sphablate.verification.finite_volume, at the cell size the
test uses); prints per scene the spacings and depths of the refinement, the predicted depth, its
discretisation error, its wall time, the reference depth and the relative difference, as JSON.

Usage::

    python benchmarks/bench_predict.py [--no-reference]

State the machine with the figures and run it on an otherwise idle machine. Not a test.
"""

import argparse
import json
import platform
import time

from sphablate.prediction import predict, prediction_scene
from sphablate.scene import Scene
from sphablate.verification.finite_volume import solve_ablation

#: (wavelength nm, pulse ns, fluence J/cm2, finite-volume cell nm)
SCENES = [(515, 10, 7.5, 16), (515, 10, 25, 16), (532, 10, 15, 16), (1064, 35, 46.5, 16), (1064, 0.5, 10, 4),
          (1064, 0.5, 20, 4)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--no-reference", action="store_true", help="skip the finite-volume reference")
    args = parser.parse_args()
    predict(Scene.from_dict({"laser": {"fluence_J_cm2": 1.0}}))  # compile / load the kernels
    rows = []
    for wavelength, pulse, fluence, cell in SCENES:
        scene = Scene.from_dict({"laser": {"wavelength_nm": wavelength, "pulse_duration_ns": pulse,
                                           "fluence_J_cm2": fluence}})
        start = time.perf_counter()
        p = predict(scene)
        row = {"scene": f"{wavelength} nm, {pulse:g} ns, {fluence:g} J/cm2",
               "predict_wall_s": time.perf_counter() - start,
               "spacings_um": p.spacings_um, "depths_um": [round(d, 5) for d in p.depths_um],
               "depth_um": p.depth_um, "discretisation_error_um": p.discretisation_error_um,
               "spacing_um": p.spacing_um, "converged": p.converged, "column_depth_um": p.column_depth_um}
        if not args.no_reference:
            start = time.perf_counter()
            reference = solve_ablation(prediction_scene(scene, 0.2), cell_m=cell * 1e-9)
            row.update(reference_depth_um=reference["depth"] * 1e6, reference_cell_nm=cell,
                       reference_wall_s=time.perf_counter() - start,
                       difference=(p.depth_um - reference["depth"] * 1e6) / (reference["depth"] * 1e6))
        rows.append(row)
        print(json.dumps(row), flush=True)
    print(json.dumps({"machine": platform.processor() or platform.machine(), "python": platform.python_version(),
                      "max_predict_wall_s": max(r["predict_wall_s"] for r in rows)}))


if __name__ == "__main__":
    main()
