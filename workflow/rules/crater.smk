# Craters of a round spot per dataset (docs/solver.md, "Round spots"): config `crater:` ->
# results/<study>/craters.nc -> reports/<study>/crater.html (+ PNGs).
# A separate target, not in `all`:  snakemake --cores 2 crater
# Each run is one of the simulate jobs (simulate.smk): results/<study>/runs/<condition>/crater/<F-tag>.nc

CRATER_DIR = f"{REPORTS}/crater"
CRATER_PNGS = ["profiles", "volume"]


rule crater_collect:
    """Every crater run's profile on one radius grid, central depth, volume, diameter and model."""
    input:
        runs=list(collected_runs("crater").values()),
    output:
        f"{RESULTS}/craters.nc",
    log:
        f"{RESULTS}/logs/crater_collect.log",
    run:
        collect_runs("crater", input, output, log)


rule crater:
    """The crater report: crater sections and ablated volume and diameter against fluence, per dataset."""
    input:
        notebook="workflow/notebooks/crater.ipynb",
        craters=f"{RESULTS}/craters.nc",
    output:
        html=report(f"{REPORTS}/crater.html", caption="../report/crater.rst", category="Craters"),
        ipynb=f"{REPORTS}/notebooks/crater.ipynb",
        pngs=[
            report(f"{CRATER_DIR}/{name}.png", caption="../report/crater.rst", category="Craters")
            for name in CRATER_PNGS
        ],
    log:
        f"{RESULTS}/logs/figures/crater.log",
    conda:
        "../envs/sphablate.yaml"
    params:
        nb=lambda wc, input, output: json.dumps(
            {
                "craters_path": _abs(input.craters),
                "output_dir": _abs(CRATER_DIR),
            }
        ),
    shell:
        NOTEBOOK_SHELL
