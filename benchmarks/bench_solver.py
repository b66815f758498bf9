"""Benchmark the SPH solver on the paper's lattice and print the figures as JSON.

Measures, at each thread count, on the 29,952-particle lattice of the paper
(4.8 x 4.8 x 10.4 um at 0.2 um, h/dx 1.5, 1,237,580 unique neighbour pairs):

- one conduction sweep over the whole heated lattice (ms, unique neighbour-pair
  updates per second; median of --repeats), as the runs use it (power only) and with
  the conductance sums (the steps on which the diffusion limit could bind), and one
  property update;
- the wall time of whole runs (compile excluded: each run once to warm, then timed)
  of 10 ns / 515 nm / 7.5 J/cm2 and 35 ns / 1064 nm / 46.5 J/cm2, unreduced (the whole
  box) and with the default reductions;
- a whole 1D column run as the uncertainty study runs it (10 ns / 515 nm / 7.5 J/cm2, the
  study's step cap 5e-11 s; median of --repeats) with the default history (end / 500) and with
  20 history points, and from the two the cost of one history record.

Usage::

    python benchmarks/bench_solver.py [--threads 1 2] [--repeats 50] [--no-full-run]

State the machine with the figures (``nproc``, CPU model) and run it on an otherwise
idle machine: numba's threads slow down badly when the cores are shared. Not a test.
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
from sphablate.solver import threads as thread_choice
from sphablate.solver.step import update_properties
from sphablate.solver.sweep import conduction

RUNS = {
    "10ns_515nm_7.5Jcm2": {},
    "35ns_1064nm_46.5Jcm2": {"laser.pulse_duration_ns": 35.0, "laser.wavelength_nm": 1064.0,
                             "laser.fluence_J_cm2": 46.5},
}


def _median_time(fn, repeats):
    fn()
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def sweep_figures(run, repeats):
    """Median ms of one whole-lattice conduction sweep (without/with conductances) and property update."""
    nz = run.lattice.shape[2]
    pairs = run.lattice.n_neighbour_pairs
    figures = {"n_unique_pairs": pairs}
    for label, with_conductance in (("power_only", False), ("with_conductance", True)):
        t = _median_time(lambda flag=with_conductance: conduction(run.sweep, nz, flag, run.padded,
                                                                  numba.get_num_threads() == 1), repeats)
        figures[f"conduction_{label}_ms"] = t * 1e3
        figures[f"conduction_{label}_unique_pair_updates_per_s"] = pairs / t
    cfg = run.cfg._replace(serial=numba.get_num_threads() == 1)
    t = _median_time(lambda: update_properties(cfg, run.material.params, nz, run.particles, run.fields, run.sweep,
                                               run.padded), repeats)
    figures["property_update_ms"] = t * 1e3
    return figures


def run_figures(scene):
    simulate(scene)  # compile and warm the cache
    start = time.perf_counter()
    ds = simulate(scene)
    wall = time.perf_counter() - start
    return {"wall_s": wall, "steps": int(ds.attrs["n_steps"]),
            "steps_with_conductance": int(ds.attrs["n_steps_with_conductance"]),
            "ms_per_step": wall / ds.attrs["n_steps"] * 1e3, "particles": int(ds.attrs["n_particles"]),
            "threads": int(ds.attrs["threads"]), "reduction": ds.attrs["reduction"],
            "ablation_depth_um": float(ds["ablation_depth"]) * 1e6}


#: the uncertainty study's runs: a 1D column of the paper box at the study's step cap
COLUMN = {"domain.dimension": 1, "domain.size_um": [10.4], "numerics.max_time_step_s": 5e-11}


def column_figures(repeats):
    """Median s of a whole 1D column run with the default history and with 20 records; s per record."""
    figures = {}
    for label, interval in (("default_history", None), ("history_20", 0.5)):
        scene = Scene.defaults().with_updates({**COLUMN, "output.history_interval_ns": interval})
        records = simulate(scene)["time"].size
        figures[f"column_run_{label}_s"] = _median_time(lambda s=scene: simulate(s), repeats)
        figures[f"column_run_{label}_records"] = records
    extra = figures["column_run_default_history_records"] - figures["column_run_history_20_records"]
    figures["history_record_ms"] = (figures["column_run_default_history_s"]
                                    - figures["column_run_history_20_s"]) / extra * 1e3
    return figures


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="numba thread counts to measure")
    parser.add_argument("--repeats", type=int, default=50, help="repetitions per sweep timing (median reported)")
    parser.add_argument("--no-full-run", action="store_true", help="skip the whole runs")
    args = parser.parse_args(argv)
    result = {
        "machine": {
            "processor": platform.processor() or platform.machine(),
            "cpus": numba.config.NUMBA_NUM_THREADS,
            "python": platform.python_version(),
            "numba": numba.__version__,
        },
        "lattice": "paper box 4.8 x 4.8 x 10.4 um, 0.2 um, h/dx 1.5, 3D, unreduced",
        "by_threads": {},
    }
    for threads in args.threads:
        numba.set_num_threads(threads)
        thread_choice.set_thread_choice(threads)  # exactly this count (the default would choose for itself)
        run = Run(Scene.defaults().with_updates({"numerics.reduce": False}))
        ps = run.particles
        ps.h[:] = np.where(ps.state == 0, run.material.enthalpy(1200.0), 0.0)  # every particle works
        nz = run.lattice.shape[2]
        update_properties(run.cfg, run.material.params, nz, run.particles, run.fields, run.sweep, run.padded)
        entry = sweep_figures(run, args.repeats)
        if not args.no_full_run:
            for name, updates in RUNS.items():
                reduced = Scene.defaults().with_updates(updates)
                for label, scene in (("unreduced", reduced.with_updates({"numerics.reduce": False})),
                                     ("reduced", reduced)):
                    entry[f"run_{name}_{label}"] = run_figures(scene)
        result["by_threads"][str(threads)] = entry
    result["column_run"] = column_figures(max(5, args.repeats // 5))
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
