# The SPH runs: one job per batch of runs (sphablate.study.plan.batches), each a single process
# that writes one scene file and one netCDF per run (a prediction of a variant, or a reading run as given) (so Python, numba and the cached kernels
# start once per batch, not once per run). A batch holds runs of one (condition, variant);
# the runs of a (condition, variant) are spread over `run_batches` batches by a hash of their
# fluence tag, so a new fluence re-runs its own batch only. Rules are named simulate_<batch>.

for _batch in BATCHES:

    rule:
        name:
            f"simulate_{_batch.name}"
        output:
            runs=[run.path(RESULTS) for run in _batch.runs],
            scenes=[run.scene_path(RESULTS) for run in _batch.runs],
        log:
            f"{RESULTS}/logs/runs/{_batch.condition}/{_batch.variant}/batch{_batch.index}.log",
        benchmark:
            f"{RESULTS}/benchmarks/{_batch.condition}/{_batch.variant}/batch{_batch.index}.tsv"
        # one retry, in case a run still lost a race writing the shared numba cache
        retries: 1
        conda:
            "../envs/sphablate.yaml"
        threads: batch_resource(_batch.name, "threads")
        # requested from the scheduler on a cluster (profiles/slurm, docs/cluster.md): runtime and
        # memory estimated from the scenes, one CPU per numba thread
        resources:
            runtime=batch_resource(_batch.name, "runtime"),
            mem_mb=batch_resource(_batch.name, "mem_mb"),
            cpus_per_task=batch_resource(_batch.name, "threads"),
        params:
            # the resolved scenes: a change of config or card changes them and re-runs the batch
            scenes=json.dumps({run.tag: run.scene for run in _batch.runs}, sort_keys=True),
            # sphablate predict (a variant) or sphablate run (a reading): one kind per batch
            kind=_batch.runs[0].kind,
            cache=NUMBA_CACHE,
            # compiles the kernels once per version of the sources, under a lock (see the script)
            warmup="workflow/scripts/numba_warmup.sh",
        script:
            "../scripts/simulate.py"
