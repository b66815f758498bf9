"""A simulate_<batch> job: write each run's scene file, then run it in this one process: ``sphablate predict`` for a
prediction (a variant), ``sphablate run`` for a reading (sphablate.study.plan.Run.kind).

The numba kernels are compiled once per version of the sources before (numba_warmup.sh, under a
lock); every run writes its netCDF atomically, so an interrupted batch leaves only complete runs.
"""

import contextlib
import json
import os
import subprocess
import sys

os.environ["SPHABLATE_CACHE_DIR"] = snakemake.params.cache  # noqa: F821 (snakemake object), before sphablate

from sphablate import cli  # noqa: E402
from sphablate.io import write_text_atomic  # noqa: E402
from sphablate.scene import Scene  # noqa: E402

scenes = json.loads(snakemake.params.scenes)  # noqa: F821
with open(snakemake.log[0], "w") as log:  # noqa: F821
    warm = subprocess.run(["bash", snakemake.params.warmup, snakemake.params.cache], stdout=log,  # noqa: F821
                          stderr=subprocess.STDOUT)
    if warm.returncode:
        sys.exit(warm.returncode)
    command = "predict" if snakemake.params.kind == "prediction" else "run"  # noqa: F821
    for out, scene_file in zip(snakemake.output.runs, snakemake.output.scenes):  # noqa: F821
        tag = os.path.basename(out)[: -len(".nc")]
        write_text_atomic(Scene.from_dict(scenes[tag]).to_yaml(), scene_file)
        log.write(f"== sphablate {command} {scene_file} -o {out} --threads {snakemake.threads}\n")  # noqa: F821
        log.flush()
        with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
            code = cli.main([command, scene_file, "-o", out, "--threads", str(snakemake.threads)])  # noqa: F821
        if code:
            sys.exit(code)
