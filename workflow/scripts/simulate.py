"""A simulate job: write the run's scene file, then run it in this process with the study's one runner
(sphablate.prediction.run_study_scene: a prediction refined until converged for a variant, the scene as given for a
reading; sphablate.study.plan.Run.kind) and write its netCDF.

The numba kernels are compiled once per version of the sources before (numba_warmup.sh, under a lock); the run
writes its netCDF atomically, so an interrupted job leaves nothing that looks complete.
"""

import contextlib
import json
import os
import subprocess
import sys

os.environ["SPHABLATE_CACHE_DIR"] = snakemake.params.cache  # noqa: F821 (snakemake object), before sphablate

import numba  # noqa: E402

from sphablate.cli import Progress  # noqa: E402
from sphablate.io import write_netcdf_atomic, write_text_atomic  # noqa: E402
from sphablate.prediction import run_study_scene  # noqa: E402
from sphablate.scene import Scene  # noqa: E402
from sphablate.solver.resources import estimate_line  # noqa: E402

out, scene_file = snakemake.output.run, snakemake.output.scene  # noqa: F821
kind, threads = snakemake.params.kind, snakemake.threads  # noqa: F821
scene = Scene.from_dict(json.loads(snakemake.params.scene))  # noqa: F821
with open(snakemake.log[0], "w") as log:  # noqa: F821
    warm = subprocess.run(["bash", snakemake.params.warmup, snakemake.params.cache], stdout=log,  # noqa: F821
                          stderr=subprocess.STDOUT)
    if warm.returncode:
        sys.exit(warm.returncode)
    write_text_atomic(scene.to_yaml(), scene_file)
    numba.set_num_threads(max(1, min(threads, numba.config.NUMBA_NUM_THREADS)))
    log.write(f"== {kind} of {scene_file} -> {out}, {numba.get_num_threads()} thread(s)\n")
    if kind == "reading":  # a prediction chooses its own geometry and says so
        log.write(f"{estimate_line(scene.resolved()[0])} (upper estimates)\n")
    log.flush()
    progress = Progress(log)
    with contextlib.redirect_stderr(log):  # the solver's warnings go to the log
        ds = run_study_scene(scene, kind, progress=progress, log=lambda text: print(text, file=log, flush=True))
    progress.close()
    write_netcdf_atomic(ds, out)
    log.write(f"wrote {out}: ablation depth {float(ds['ablation_depth']) * 1e6:.4f} um, {ds.attrs['n_steps']} steps, "
              f"wall time {ds.attrs['wall_time_s']:.1f} s\n")
