# The ablation study (docs/ablation.md): every variant of config `ablation:` on its
# datasets -> results/<study>/ablation/depths.nc -> reports/<study>/ablation_study.html.
# A separate target, not in `all`:  snakemake --cores 2 ablation_study
# Runs are simulate jobs (simulate.smk) with the main study's paths; identical scenes share a run.

ABLATION_DIR = f"{REPORTS}/ablation_study"
ABLATION_PNGS = ["depth_vs_fluence", "relative_change", "sensitivity"]
ABLATION_TABLES = [
    "relative_change.csv",
    "sensitivity.csv",
    "sensitivity_overall.csv",
    "mechanisms.csv",
    "onsets.csv",
    "omissions.csv",
    "scorecard.csv",
    "claims.json",
]


rule ablation_depths:
    """Collect the ablation runs into one netCDF cube on (dataset, variant, fluence)."""
    input:
        runs=list(collected_runs("ablation", entries_only=True).values()),
        cards=ABLATION.card_files() if ABLATION else [],
        points=ABLATION.points_files() if ABLATION else [],
    output:
        f"{RESULTS}/ablation/depths.nc",
    log:
        f"{RESULTS}/logs/ablation_depths.log",
    run:
        collect_runs("ablation", input, output, log, entries_only=True)


rule ablation_tables:
    """The report's tables: depth changes, sensitivity ranking, the claims C5-C7 and their scorecard, C9's omissions."""
    input:
        depths=f"{RESULTS}/ablation/depths.nc",
    output:
        [f"{ABLATION_DIR}/{name}" for name in ABLATION_TABLES],
    log:
        f"{RESULTS}/logs/ablation_tables.log",
    run:
        write_report_tables("ablation", input, output, log)


rule ablation_study:
    """The ablation-study report: depth per variant, changes vs full, sensitivity ranking, C5-C7."""
    input:
        notebook="workflow/notebooks/ablation_study.ipynb",
        depths=f"{RESULTS}/ablation/depths.nc",
        tables=[f"{ABLATION_DIR}/{name}" for name in ABLATION_TABLES],
    output:
        html=report(
            f"{REPORTS}/ablation_study.html",
            caption="../report/ablation.rst",
            category="Ablation study",
        ),
        ipynb=f"{REPORTS}/notebooks/ablation_study.ipynb",
        pngs=[
            report(f"{ABLATION_DIR}/{name}.png", caption="../report/ablation.rst", category="Ablation study")
            for name in ABLATION_PNGS
        ],
    log:
        f"{RESULTS}/logs/figures/ablation_study.log",
    conda:
        "../envs/sphablate.yaml"
    params:
        nb=lambda wc, input, output: json.dumps(
            {
                "depths_path": _abs(input.depths),
                "sensitivity": ablation_section().get("sensitivity") or {},
                "output_dir": _abs(ABLATION_DIR),
            }
        ),
    shell:
        NOTEBOOK_SHELL
