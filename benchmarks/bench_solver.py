"""Benchmark the SPH solver on the paper's lattice and print the figures as JSON.

Measures, on the 29,952-particle lattice of the paper (4.8 x 4.8 x 10.4 um at 0.2 um):
- one conduction sweep over the whole lattice (ms per step, unique neighbour-pair
  updates per second; median of --repeats) and one property update;
- the whole step (advance) per step on a heated lattice;
- the wall time of a full run of the 10 ns / 515 nm / 7.5 J/cm2 scene, unreduced (the whole
  box) and with the default reductions (a quarter box), compile excluded (each run repeated warm).

Usage::

    python benchmarks/bench_solver.py [--threads 1 2] [--repeats 20] [--no-full-run]

State the machine with the figures (``nproc``, CPU model); these are not tests.
"""

import argparse
import json
import platform
import statistics
import time

import numba
import numpy as np

from sphablate.scene import Scene
from sphablate.solver import Run, simulate
from sphablate.solver.step import conduction, update_properties


def _median_time(fn, repeats):
    fn()
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def sweep_figures(run, repeats):
    """Median ms of one full-lattice conduction sweep and property update, and pair updates/s."""
    nz = run.lattice.shape[2]
    T, k, V, cp, power, cond, sink = run.work
    pairs = run.lattice.n_neighbour_pairs
    t_cond = _median_time(lambda: conduction(run.offsets, run.G, run.xmap, run.ymap, run.state, T, k, V, run.is_boundary, run.cfg, nz,
                                             power, cond, sink), repeats)
    t_prop = _median_time(lambda: update_properties(run.h, run.state, run.mfrac, run.material.params, run.cfg, nz,
                                                    T, k, V, cp), repeats)
    return {"conduction_ms": t_cond * 1e3, "unique_pair_updates_per_s": pairs / t_cond,
            "property_update_ms": t_prop * 1e3, "n_unique_pairs": pairs}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="numba thread counts to measure")
    parser.add_argument("--repeats", type=int, default=20, help="repetitions per timing (median reported)")
    parser.add_argument("--no-full-run", action="store_true", help="skip the full 10 ns run")
    args = parser.parse_args(argv)
    reduced = Scene.defaults()
    scene = reduced.with_updates({"numerics.reduce": False})
    result = {"machine": {"processor": platform.processor() or platform.machine(), "cpus": numba.config.NUMBA_NUM_THREADS,
                          "python": platform.python_version(), "numba": numba.__version__},
              "scene": "defaults (10 ns, 515 nm, 7.5 J/cm2, 3D 0.2 um, h/dx 1.5)", "by_threads": {}}
    for threads in args.threads:
        numba.set_num_threads(threads)
        run = Run(scene)
        run.h[:] = np.where(run.state == 0, run.material.enthalpy(1200.0), 0.0)  # every particle works
        entry = sweep_figures(run, args.repeats)
        if not args.no_full_run:
            for label, run_scene in (("unreduced", scene), ("reduced", reduced)):
                simulate(run_scene)  # compile and warm the cache
                start = time.perf_counter()
                ds = simulate(run_scene)
                wall = time.perf_counter() - start
                entry[f"full_run_{label}"] = {
                    "wall_s": wall, "steps": int(ds.attrs["n_steps"]), "ms_per_step": wall / ds.attrs["n_steps"] * 1e3,
                    "particles": int(ds.attrs["n_particles"]), "threads": int(ds.attrs["threads"]),
                    "ablation_depth_um": float(ds["ablation_depth"]) * 1e6}
        result["by_threads"][str(threads)] = entry
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
