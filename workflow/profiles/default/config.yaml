# Workflow profile: Snakemake >= 8 reads this file for every run of this workflow
# (disable with --workflow-profile none). Command-line options override it.
# For a cluster, pass an executor profile as well, e.g. --profile profiles/slurm (docs/workflow.md).

# Local cores used when --cores is not given (this machine has 2).
cores: 2
# Re-run jobs whose output was left incomplete by an interrupted run, instead of stopping.
# (Runs are written atomically anyway: a killed `sphablate run` never leaves a .nc behind.)
rerun-incomplete: true
# Keep running independent runs when one fails; the failure is reported at the end.
keep-going: true
# Print the shell command of each job (it is also in the job's log file).
printshellcmds: true
# Only an input or output change, a params change (the resolved scene) or a changed script
# re-runs a job; a reformatted Snakefile or touched notebook does not redo finished runs.
rerun-triggers: [mtime, params, input, code]
# Wait this long for output files to appear on shared file systems (seconds).
latency-wait: 30
# Default resources of every job unless the rule sets its own (simulate sets runtime per scene).
default-resources:
  mem_mb: 1000
  runtime: 30
