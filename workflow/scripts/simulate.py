"""A simulate job: write the run's scene file, then run it in this process: ``sphablate predict`` for a prediction (a
variant), ``sphablate run`` for a reading (sphablate.study.plan.Run.kind).

The numba kernels are compiled once per version of the sources before (numba_warmup.sh, under a lock); the run
writes its netCDF atomically, so an interrupted job leaves nothing that looks complete.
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

out, scene_file = snakemake.output.run, snakemake.output.scene  # noqa: F821
with open(snakemake.log[0], "w") as log:  # noqa: F821
    warm = subprocess.run(["bash", snakemake.params.warmup, snakemake.params.cache], stdout=log,  # noqa: F821
                          stderr=subprocess.STDOUT)
    if warm.returncode:
        sys.exit(warm.returncode)
    command = "predict" if snakemake.params.kind == "prediction" else "run"  # noqa: F821
    write_text_atomic(Scene.from_dict(json.loads(snakemake.params.scene)).to_yaml(), scene_file)  # noqa: F821
    log.write(f"== sphablate {command} {scene_file} -o {out} --threads {snakemake.threads}\n")  # noqa: F821
    log.flush()
    with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
        code = cli.main([command, scene_file, "-o", out, "--threads", str(snakemake.threads)])  # noqa: F821
    if code:
        sys.exit(code)
