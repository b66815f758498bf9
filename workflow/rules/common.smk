# Config validation, the study plan and helpers shared by the rules.

import json
import os

from snakemake.utils import validate

from sphablate.study import EVOLUTION, make_plan


validate(config, schema="../schemas/config.schema.yaml")

# The study expanded into runs (sphablate.study.make_plan reads the dataset cards and points).
PLAN = make_plan(config)
STUDY = PLAN.study
RESULTS = f"results/{STUDY}"
REPORTS = f"reports/{STUDY}"
# One numba cache for every job, so compilation is paid once (absolute: jobs may run elsewhere).
NUMBA_CACHE = os.path.abspath(config.get("numba_cache_dir", ".numba_cache"))
_THREADS = {"1d": 1, "2d": 2, "3d": 2, **(config.get("threads") or {})}
THREADS = {int(key[0]): value for key, value in _THREADS.items()}


OPTICS_FIGURES = {
    "fig03_reflectivity": "reflectivity",
    "fig04_absorption_coefficient": "absorption_coefficient",
}
EVOLUTION_FIGURES = {
    "fig05_temperature_history": "temperature_history",
    "fig06_snapshots": "snapshots",
}
DEPTH_FIGURES = {f"{fig['name']}_depth_vs_fluence": fig for fig in PLAN.depth_figures}



def run_of(wildcards):
    """The sphablate.study.Run behind a run's wildcards."""
    return PLAN.runs[(wildcards.condition, wildcards.variant, wildcards.tag)]


def run_dimension(wildcards):
    """A run's domain dimension, 3 for 'auto' (the solver may reduce it; plan for the box)."""
    dimension = run_of(wildcards).dimension
    return 3 if dimension == "auto" else dimension


def run_threads(wildcards):
    """numba threads of a run, by its domain dimension (config: threads)."""
    return THREADS.get(run_dimension(wildcards), 1)


def run_runtime_min(wildcards):
    """A generous runtime estimate [min] for cluster executors (3D paper scenes ~1-4 min)."""
    run = run_of(wildcards)
    pulse = run.scene["laser"]["pulse_duration_ns"]
    return int(10 + (20 if run_dimension(wildcards) == 3 else 2) * max(pulse, 10) / 10)


def all_figures():
    names = [*OPTICS_FIGURES, *EVOLUTION_FIGURES, *DEPTH_FIGURES]
    return names


def all_outputs():
    """Default targets (the all rule): every run, the tables, and every figure (PNG + HTML)."""
    return [
        *PLAN.run_paths(RESULTS),
        f"{RESULTS}/depths.nc",
        f"{RESULTS}/optics.nc",
        f"{RESULTS}/metrics.csv",
        *[f"{REPORTS}/{name}.png" for name in all_figures()],
        *[f"{REPORTS}/{name}.html" for name in all_figures()],
    ]


def _abs(path):
    return os.path.abspath(path)


# papermill runs the notebook with the JSON parameters, nbconvert renders it to HTML.
NOTEBOOK_SHELL = (
    "papermill {input.notebook} {output.ipynb} -k python3 --no-progress-bar "
    "-y {params.nb:q} > {log} 2>&1 && "
    "jupyter nbconvert --to html {output.ipynb} "
    "--output-dir $(dirname {output.html}) --output $(basename {output.html} .html) >> {log} 2>&1"
)
