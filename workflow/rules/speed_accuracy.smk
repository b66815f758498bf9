# The speed/accuracy trade (docs/speed_accuracy.md): config `speed_accuracy:` ->
# results/<study>/speed_accuracy.nc -> reports/<study>/speed_accuracy.html (+ PNGs, CSV).
# A separate target, not in `all`:  snakemake --cores 2 speed_accuracy
# Each sweep point is one simulate job (simulate.smk):
# results/<study>/runs/<condition>/sa_dx<dx>_h<h/dx>_dt<max dt>_r<reduce>/<F-tag>.nc

SPEED_ACCURACY_DIR = f"{REPORTS}/speed_accuracy"
SPEED_ACCURACY_PNGS = ["convergence", "pareto"]


rule speed_accuracy_collect:
    """Depth, wall time, steps of every sweep point; convergence order, Richardson depth, recommendation."""
    input:
        runs=list(collected_runs("speed_accuracy").values()),
    output:
        f"{RESULTS}/speed_accuracy.nc",
    log:
        f"{RESULTS}/logs/speed_accuracy_collect.log",
    run:
        collect_runs("speed_accuracy", input, output, log)


rule speed_accuracy_tables:
    """The report's table: the recommended setting per scene."""
    input:
        results=f"{RESULTS}/speed_accuracy.nc",
    output:
        f"{SPEED_ACCURACY_DIR}/recommendation.csv",
    log:
        f"{RESULTS}/logs/speed_accuracy_tables.log",
    run:
        write_report_tables("speed_accuracy", input, output, log)


rule speed_accuracy:
    """The speed/accuracy report: depth vs spacing with Richardson, Pareto plot, recommendation."""
    input:
        notebook="workflow/notebooks/speed_accuracy.ipynb",
        results=f"{RESULTS}/speed_accuracy.nc",
        table=f"{SPEED_ACCURACY_DIR}/recommendation.csv",
    output:
        html=report(
            f"{REPORTS}/speed_accuracy.html",
            caption="../report/speed_accuracy.rst",
            category="Speed and accuracy",
        ),
        ipynb=f"{REPORTS}/notebooks/speed_accuracy.ipynb",
        pngs=[
            report(
                f"{SPEED_ACCURACY_DIR}/{name}.png",
                caption="../report/speed_accuracy.rst",
                category="Speed and accuracy",
            )
            for name in SPEED_ACCURACY_PNGS
        ],
    log:
        f"{RESULTS}/logs/figures/speed_accuracy.log",
    conda:
        "../envs/sphablate.yaml"
    params:
        nb=lambda wc, input, output: json.dumps(
            {
                "results_path": _abs(input.results),
                "output_dir": _abs(SPEED_ACCURACY_DIR),
            }
        ),
    shell:
        NOTEBOOK_SHELL
