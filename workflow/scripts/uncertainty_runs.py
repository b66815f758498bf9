"""An uncertainty_<condition>_<k> job: every fluence of its design rows in this one process -> one part file, each run
at the spacing its fluence's nominal prediction converged at.

The rule's params.design (sphablate.study.uncertainty.job_params) holds the nominal scene, the fluences and
each design row's overrides.

The numba kernels are compiled once per version of the sources before (numba_warmup.sh, under a
lock); the part file is written atomically, so an interrupted job leaves nothing that looks complete.
"""

import os
import subprocess
import sys
import time

os.environ["SPHABLATE_CACHE_DIR"] = snakemake.params.cache  # noqa: F821 (snakemake object), before sphablate

import xarray as xr  # noqa: E402

from sphablate.io import write_netcdf_atomic  # noqa: E402
from sphablate.study.uncertainty import run_job  # noqa: E402

with open(snakemake.log[0], "w") as log:  # noqa: F821
    warm = subprocess.run(["bash", snakemake.params.warmup, snakemake.params.cache], stdout=log,  # noqa: F821
                          stderr=subprocess.STDOUT)
    if warm.returncode:
        sys.exit(warm.returncode)
    started = time.perf_counter()

    def progress(done, total, text):
        log.write(f"[{done}/{total}, {time.perf_counter() - started:.0f} s] {text}\n")
        log.flush()

    # the params hold the job's scenes (sphablate.study.uncertainty.job_params): no planning here; the spacing of each
    # fluence is the one its nominal prediction (an input, in the order of the fluences) converged at
    spacings = []
    for path in snakemake.input.predictions:  # noqa: F821
        with xr.open_dataset(path) as prediction:
            spacings.append(float(prediction.attrs["prediction_spacing_um"]))
    write_netcdf_atomic(run_job(snakemake.params.design, spacings, progress), snakemake.output[0])  # noqa: F821
