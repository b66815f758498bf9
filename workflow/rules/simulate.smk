# The SPH runs: one job per run (rule simulate, wildcards condition/variant/tag: the run's key), which writes its
# scene file and its netCDF with the study's one runner (sphablate.prediction.run_study_scene, which the uncertainty
# jobs use too): a prediction for a variant (what `sphablate predict` gives), the scene as given for a reading (what
# `sphablate run` gives). A run's identity is its key and its scene (params.scene) and nothing else: a dataset or fluence added
# beside it adds jobs and re-runs none. On a cluster, `--groups simulate=runs --group-components runs=N` submits N
# runs per job (docs/cluster.md).


rule simulate:
    output:
        run=f"{RESULTS}/runs/{{condition}}/{{variant}}/{{tag}}.nc",
        scene=f"{RESULTS}/scenes/{{condition}}/{{variant}}/{{tag}}.yaml",
    log:
        f"{RESULTS}/logs/runs/{{condition}}/{{variant}}/{{tag}}.log",
    benchmark:
        f"{RESULTS}/benchmarks/runs/{{condition}}/{{variant}}/{{tag}}.tsv"
    wildcard_constraints:
        condition=r"[A-Za-z0-9_]+",
        variant=r"[A-Za-z0-9][A-Za-z0-9_-]*",
        tag=r"F\d+p\d+",
    # one retry, in case a run still lost a race writing the shared numba cache
    retries: 1
    conda:
        "../envs/sphablate.yaml"
    threads: run_request("threads")
    # requested from the scheduler on a cluster (profiles/slurm, docs/cluster.md): runtime and memory estimated
    # from the scene, one CPU per numba thread
    resources:
        runtime=run_request("runtime"),
        mem_mb=run_request("mem_mb"),
        cpus_per_task=run_request("threads"),
    params:
        # the resolved scene: a change of config or card changes it and re-runs the run
        scene=lambda wildcards: json.dumps(study_run(wildcards).scene, sort_keys=True),
        # prediction (a variant) or reading (run as given)
        kind=lambda wildcards: study_run(wildcards).kind,
        cache=NUMBA_CACHE,
        # compiles the kernels once per version of the sources (see the script)
        warmup="workflow/scripts/numba_warmup.sh",
    script:
        "../scripts/simulate.py"
