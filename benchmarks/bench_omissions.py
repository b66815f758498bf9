"""Benchmark what plume shielding and roughness cost: solver wall time with each against the paper's model.

Runs, side by side in one process (compile excluded: each 1D scene once to warm, then timed,
median of --repeats; the 3D box once), the paper's 1D column (0.2 um) at 515 nm / 10 ns /
35 J/cm2 and 1064 nm / 35 ns / 46.5 J/cm2, and the paper's unreduced 3D box (29,952 particles)
at 515 nm / 10 ns / 35 J/cm2, each as the paper's model, with ``physics.plume_shielding`` and
with ``physics.surface_roughness_um: 0.7``; prints wall times, step counts and depths as JSON.

Usage::

    python benchmarks/bench_omissions.py [--repeats 3] [--no-3d]

State the machine with the figures and run it on an otherwise idle machine. Not a test.
"""

import argparse
import json
import platform
import statistics
import time

from sphablate.scene import Scene
from sphablate.solver import simulate

CASES = {
    "1d_515nm_10ns_35Jcm2": {"laser": {"wavelength_nm": 515, "pulse_duration_ns": 10, "fluence_J_cm2": 35},
                             "domain": {"dimension": 1, "size_um": [10.4]}},
    "1d_1064nm_35ns_46.5Jcm2": {"laser": {"wavelength_nm": 1064, "pulse_duration_ns": 35, "fluence_J_cm2": 46.5},
                                "domain": {"dimension": 1, "size_um": [10.4]}},
    "3d_box_515nm_10ns_35Jcm2": {"laser": {"wavelength_nm": 515, "pulse_duration_ns": 10, "fluence_J_cm2": 35},
                                 "numerics": {"reduce": False}},
}
VARIANTS = {"paper": {}, "plume_shielding": {"plume_shielding": True}, "rough_surface": {"surface_roughness_um": 0.7}}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--no-3d", action="store_true", help="skip the 3D box (minutes per run)")
    args = parser.parse_args()
    out = {"machine": {"processor": platform.processor() or platform.machine(), "python": platform.python_version()},
           "repeats": args.repeats, "cases": {}}
    for case, scene in CASES.items():
        if args.no_3d and case.startswith("3d"):
            continue
        for variant, physics in VARIANTS.items():
            sc = Scene.from_dict({**scene, "physics": physics})
            if case.startswith("1d"):
                simulate(sc)  # warm (compile or load the kernels; the 3D box runs once, with the 1D's kernels)
            walls, ds = [], None
            for _ in range(args.repeats if case.startswith("1d") else 1):
                start = time.perf_counter()
                ds = simulate(sc)
                walls.append(time.perf_counter() - start)
            out["cases"][f"{case}/{variant}"] = {"wall_s": statistics.median(walls),
                                                 "n_steps": int(ds.attrs["n_steps"]),
                                                 "ablation_depth_um": float(ds["ablation_depth"]) * 1e6}
            print(case, variant, out["cases"][f"{case}/{variant}"], flush=True)
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
