"""Solver wall time of 3D runs at 1 thread, 2 threads and the default thread choice (``auto``), on an idle machine
and with competing work.

Each case is one `sphablate run` process (warm numba cache) of the paper scene (515 nm, 10 ns, 7.5 J/cm2) in the
quarter box of the default reductions and in the whole box (``numerics.reduce: false``), timed by the run's own
`wall_time_s` attribute; `--busy N` other processes spin on the CPU meanwhile. The fixed counts are asked for with
`--threads N`; the default measures 1 and numba's count on the run's own steps as it goes
(``sphablate.solver.threads``). Prints JSON (medians of `--repeat` runs) and, per box and load, the default's time
over the best fixed count's. Usage::

    python benchmarks/bench_threads_under_load.py [--busy 1] [--repeat 3]

State the machine with the figures. Not a test.
"""

import argparse
import json
import multiprocessing
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import xarray as xr

SCENE = "laser: {wavelength_nm: 515, pulse_duration_ns: 10, fluence_J_cm2: 7.5}\n"
BOXES = {"quarter box (default reductions)": SCENE,
         "whole box (numerics.reduce: false)": SCENE + "numerics: {reduce: false}\n"}
CASES = [("1 thread", ["--threads", "1"]), ("2 threads", ["--threads", "2"]), ("default (auto)", [])]


def _spin():
    while True:
        pass


def one_run(folder, box, flags):
    scene = Path(folder) / f"{box}.yaml"
    out = Path(folder) / "run.nc"
    subprocess.run(["sphablate", "run", str(scene), "-o", str(out), "--quiet", *flags], check=True)
    with xr.open_dataset(out) as ds:
        return float(ds.attrs["wall_time_s"]), int(ds.attrs["n_steps"]), int(ds.attrs["threads"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--busy", type=int, default=1, help="competing busy processes (default 1)")
    parser.add_argument("--repeat", type=int, default=3, help="runs per case (default 3; the median is reported)")
    args = parser.parse_args()
    results = {"machine": f"{os.cpu_count()} CPUs", "scene": SCENE.strip(), "cases": [], "default_over_best": []}
    with tempfile.TemporaryDirectory() as folder:
        for number, text in enumerate(BOXES.values()):
            (Path(folder) / f"box{number}.yaml").write_text(text)
        one_run(folder, "box0", ["--threads", "1"])  # warm the numba cache
        for load in (0, args.busy):
            spinners = [multiprocessing.Process(target=_spin, daemon=True) for _ in range(load)]
            for proc in spinners:
                proc.start()
            try:
                for number, box in enumerate(BOXES):
                    medians = {}
                    for label, flags in CASES:
                        runs = [one_run(folder, f"box{number}", flags) for _ in range(args.repeat)]
                        medians[label] = statistics.median(t for t, _, _ in runs)
                        row = {"box": box, "case": label, "busy_processes": load, "median_s": medians[label],
                               "runs_s": [round(t, 3) for t, _, _ in runs],
                               "threads_most_used": [n for _, _, n in runs]}
                        results["cases"].append(row)
                        print(json.dumps(row), file=sys.stderr, flush=True)
                    best = min(medians["1 thread"], medians["2 threads"])
                    results["default_over_best"].append({"box": box, "busy_processes": load,
                                                         "ratio": round(medians["default (auto)"] / best, 3)})
            finally:
                for proc in spinners:
                    proc.terminate()
    print(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
