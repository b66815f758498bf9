# Stability at the corners of the parameter space (docs/speed_accuracy.md): config
# `stability:` -> results/<study>/stability.csv -> reports/<study>/stability.html (+ PNGs).
# A separate target, not in `all`:  snakemake --cores 2 stability
# Each run is one of the simulate jobs (simulate.smk): results/<study>/runs/<sweep>/stability/<F-tag>.nc

STABILITY_DIR = f"{REPORTS}/stability"
STABILITY_PNGS = ["checks", "cost"]


rule stability_table:
    """One row per run: steps, wall time, audit error, max T in the target vs Tc, NaN and monotone checks."""
    input:
        runs=list(collected_runs("stability").values()),
    output:
        report(f"{RESULTS}/stability.csv", caption="../report/stability.rst", category="Stability"),
    log:
        f"{RESULTS}/logs/stability_table.log",
    run:
        collect_runs("stability", input, output, log)


rule stability_tables:
    """The report's table: the explicit conduction's cost against spacing, with and without the transition."""
    input:
        table=f"{RESULTS}/stability.csv",
    output:
        f"{STABILITY_DIR}/cost.csv",
    log:
        f"{RESULTS}/logs/stability_tables.log",
    run:
        write_report_tables("stability", input, output, log)


rule stability:
    """The stability report: every check per run and sweep, and the explicit-conduction cost."""
    input:
        notebook="workflow/notebooks/stability.ipynb",
        table=f"{RESULTS}/stability.csv",
        cost=f"{STABILITY_DIR}/cost.csv",
    output:
        html=report(
            f"{REPORTS}/stability.html",
            caption="../report/stability.rst",
            category="Stability",
        ),
        ipynb=f"{REPORTS}/notebooks/stability.ipynb",
        pngs=[
            report(f"{STABILITY_DIR}/{name}.png", caption="../report/stability.rst", category="Stability")
            for name in STABILITY_PNGS
        ],
    log:
        f"{RESULTS}/logs/figures/stability.log",
    conda:
        "../envs/sphablate.yaml"
    params:
        nb=lambda wc, input, output: json.dumps(
            {
                "table_path": _abs(input.table),
                "output_dir": _abs(STABILITY_DIR),
            }
        ),
    shell:
        NOTEBOOK_SHELL
