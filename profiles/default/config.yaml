# Workflow profile for local runs: Snakemake >= 8 reads this file for every run of this
# workflow (disable with --workflow-profile none). Command-line options override it.
# On a SLURM cluster use the SLURM profile instead of this one (it replaces it, see
# docs/cluster.md):  snakemake --workflow-profile profiles/slurm

# Executor: run the jobs as local processes (Snakemake's default executor).
executor: local
# Local cores used when --cores is not given (this machine has 2). Jobs run side by side as long
# as their threads fit; a simulate job takes threads = numba threads (config: threads).
cores: 2
# Re-run jobs whose output was left incomplete by an interrupted run, instead of stopping.
# (Runs are written atomically anyway: a killed `sphablate run` never leaves a .nc behind.)
rerun-incomplete: true
# Keep running independent runs when one fails; the failure is reported at the end.
keep-going: true
# Do not print each job's shell command: most jobs run a script or Python (Snakemake would print "Shell command:
# None" for each); the notebook jobs' commands are in workflow/rules/common.smk (NOTEBOOK_SHELL).
printshellcmds: false
# Only an input or output change, a params change (the resolved scene) or a changed script
# re-runs a job; a reformatted Snakefile or touched notebook does not redo finished runs.
rerun-triggers: [mtime, params, input, code]
# Wait this long for output files to appear on shared file systems (seconds).
latency-wait: 30
# Default resources of every job unless the rule sets its own. Locally they only limit jobs when
# --resources caps them (e.g. --resources mem_mb=8000); simulate sets runtime and mem_mb per
# run (sphablate.study.resources.job_requests) and cpus_per_task = its threads.
default-resources:
  # memory per job [MB]
  mem_mb: 1000
  # wall time per job [min]
  runtime: 30
