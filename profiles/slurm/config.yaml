# Workflow profile for a SLURM cluster (snakemake-executor-plugin-slurm; pip install -e ".[slurm]"):
#
#   snakemake --workflow-profile profiles/slurm                            # paper study
#   snakemake --workflow-profile profiles/slurm --configfile config/quick.yaml
#
# Run it from the working directory (the repository clone) on a login node; it must be on a file
# system that the compute nodes mount at the same path (results/, .snakemake/ and the numba
# cache live there). --workflow-profile replaces profiles/default, so every entry a
# cluster run needs is restated here. To adapt it to a site, copy this folder (or edit it) and
# set slurm_partition and, where the site wants one, slurm_account; see docs/cluster.md.
# Tested against a real single-node SLURM 22.05 without accounting (tests/test_slurm.py).

# Executor: submit each job with sbatch (this workflow declares no local rules).
executor: slurm
# At most this many jobs queued or running at once (the paper study has 150 jobs: 89 simulate jobs, one per run,
# 48 uncertainty parts and 13 collection and figure jobs; sphablate study summary counts them).
jobs: 50
# Cores for local rules on the login node (none in this workflow).
local-cores: 1
# Re-run jobs whose output was left incomplete by an interrupted run, instead of stopping.
rerun-incomplete: true
# Keep running independent runs when one fails; the failure is reported at the end.
keep-going: true
# Do not print each job's shell command: most jobs run a script or Python (Snakemake would print "Shell command:
# None" for each).
printshellcmds: false
# Only an input or output change, a params change or a changed script re-runs a job.
rerun-triggers: [mtime, params, input, code]
# Shared file systems show a compute node's output late: wait this long for it [s].
latency-wait: 60

# Resources of every job unless the rule sets its own. simulate sets runtime and mem_mb from its
# scene (particles, simulated time, snapshots; sphablate.study.run_runtime_min / run_mem_mb) and
# cpus_per_task = its threads = the numba threads of `sphablate run --threads`.
default-resources:
  # sbatch -p: the partition (queue). Set your site's; "main" is the test cluster's.
  slurm_partition: "main"
  # sbatch -A: the account to charge. Uncomment where the site requires one (it is checked with
  # sacctmgr, so only on clusters with slurmdbd); without it the plugin submits without -A.
  # slurm_account: "my_project"
  # sbatch -t: wall time per job [min]; the collection and figure jobs take well under a minute.
  runtime: 30
  # sbatch --mem: memory per job [MB] (a notebook job with its two Snakemake wrappers: ~1 GB).
  mem_mb: 2000
  # sbatch --cpus-per-task: CPUs per job. The non-simulate rules are single-threaded.
  cpus_per_task: 1

# How the plugin learns that a job ended. "squeue" asks slurmctld (`squeue --states=all`) and
# works with or without an accounting database, as long as finished jobs stay listed for
# MinJobAge >= 300 s (SLURM's default; the plugin polls at most every 180 s). "sacct" (the
# plugin's default whenever the sacct program is installed) needs slurmdbd: without it every
# query fails and the plugin drops the job, so Snakemake waits for ever.
slurm-status-command: squeue
# First status check this long after a submission [s] (plugin default 40); then +10 s per
# check that sees no job finish, up to 180 s, back to this after one finishes.
slurm-init-seconds-before-status-checks: 10
# sbatch logs go to .snakemake/slurm_logs/rule_<rule>/<jobid>.log (kept for failed jobs only).
slurm-keep-successful-logs: false
