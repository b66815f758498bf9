"""rule depths: gather the runs (predictions and readings) into results/<study>/depths.nc
(sphablate.study.collect.collect_depths)."""

from sphablate.io import write_netcdf_atomic
from sphablate.study.collect import collect_depths
from sphablate.study.plan import make_plan

plan = make_plan(snakemake.config)  # noqa: F821 (snakemake object)
root = f"results/{plan.study}"
depths = collect_depths(plan, {key: run.path(root) for key, run in plan.runs.items()})
write_netcdf_atomic(depths, snakemake.output[0])  # noqa: F821
with open(snakemake.log[0], "w") as log:  # noqa: F821
    log.write(f"{depths}\n")
