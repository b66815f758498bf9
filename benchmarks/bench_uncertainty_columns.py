"""Time the uncertainty study's column runs as its jobs run them (``sphablate.study.uncertainty.run_job``).

Takes every eighth part of the paper config's uncertainty design (six parts: 35 ns at 9 and 27.75 J/cm2, 10 ns at
11.8 and 12.5 J/cm2, 0.5 ns at 0.5 and 15.125 J/cm2), finds the spacing each part's nominal prediction converges at
(``sphablate.prediction.predict``, not timed), then runs the first ``--samples`` design rows of each part at it in
this process (warm numba cache) and prints per part the seconds per run and in all the mean, as JSON; ``--depths F``
writes the depths, to compare two versions of the code (run the script with ``PYTHONPATH`` at each). Usage::

    python benchmarks/bench_uncertainty_columns.py [--samples 10] [--depths depths.json]

State the machine with the figures. Not a test.
"""

import argparse
import json
import sys
import time
import warnings
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=10, help="design rows per part (default 10)")
    parser.add_argument("--depths", help="write the runs' depths [um] to this JSON file")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    from sphablate.prediction import predict
    from sphablate.scene import Scene
    from sphablate.study.config import load_config
    from sphablate.study.uncertainty import run_job
    from sphablate.study.uncertainty.plan import job_params, make_uncertainty_plan, run_scene

    plan = make_uncertainty_plan(load_config(root=REPO), basedir=REPO)
    total, runs, depths = 0.0, 0, {}
    for job in plan.jobs[::8]:
        spec = json.loads(job_params(plan, job))
        spacing = predict(Scene.from_dict(run_scene(spec["scene"], {}, job.fluence))).spacing_um
        spec["samples"], spec["overrides"] = spec["samples"][:args.samples], spec["overrides"][:args.samples]
        started = time.perf_counter()
        part = run_job(json.dumps(spec), [spacing])
        seconds = time.perf_counter() - started
        total, runs = total + seconds, runs + len(spec["samples"])
        depths[job.name] = part["ablation_depth"].values.ravel().tolist()
        print(json.dumps({"part": job.name, "spacing_um": spacing, "seconds_per_run": seconds / len(spec["samples"])}),
              file=sys.stderr, flush=True)
    print(json.dumps({"runs": runs, "seconds": round(total, 2), "seconds_per_run": round(total / runs, 4)}))
    if args.depths:
        Path(args.depths).write_text(json.dumps(depths))


if __name__ == "__main__":
    main()
