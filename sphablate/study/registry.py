"""The sub-studies of a study, in one place: each is a function from the config (and the main study's plan) to its
plan, or None when the config has no section for it. The workflow (``workflow/rules/common.smk``), its simulate
jobs and ``sphablate study summary`` all build the plans here, so a new sub-study is registered once.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from sphablate.io import load_dataset

from . import ablation, speed_accuracy, stability, uncertainty
from .ablation import collect_ablation, make_ablation_plan
from .collect import collect_depths
from .crater import collect_craters, make_crater_plan
from .plan import make_plan, study_runs
from .speed_accuracy import collect_speed_accuracy, make_speed_accuracy_plan
from .stability import make_stability_plan, stability_table
from .uncertainty import make_uncertainty_plan

__all__ = ["COLLECTORS", "MAIN", "REPORT_TABLES", "SUB_STUDIES", "all_runs", "make_plans"]

#: the main study's name among the plans (the default target: runs, depths.nc, metrics.csv, Figs 3-10)
MAIN = "main"
#: sub-study name -> the function that plans it, in the order that decides who owns a shared run (the first plan
#: that has it: the main study, then these)
SUB_STUDIES = {
    "ablation": make_ablation_plan,
    "uncertainty": make_uncertainty_plan,
    "speed_accuracy": make_speed_accuracy_plan,
    "stability": make_stability_plan,
    "crater": make_crater_plan,
}


#: plan name -> its collection: (plan, run key -> netCDF path, config) -> the Dataset or table of its collect rule
#: (``workflow/rules/common.smk``, ``collect_runs``); the uncertainty study collects its part files instead
COLLECTORS = {
    MAIN: lambda plan, run_files, config: collect_depths(plan, run_files),
    "ablation": collect_ablation,
    "speed_accuracy": lambda plan, run_files, config: collect_speed_accuracy(plan, run_files),
    "stability": lambda plan, run_files, config: stability_table(plan, run_files,
                                                                 config["stability"]["energy_tolerance"]),
    "crater": lambda plan, run_files, config: collect_craters(plan, run_files),
}

#: report name -> its tables: (the path of its collection, config) -> file name -> table (the ``<name>_tables`` jobs
#: write them with :func:`sphablate.io.write_tables`; the report notebooks only show them)
REPORT_TABLES = {
    "ablation": lambda path, config: ablation.report_tables(
        load_dataset(path), config["ablation"].get("sensitivity") or {}, config["ablation"].get("claims") or {}),
    "uncertainty": lambda path, config: uncertainty.report_tables(
        load_dataset(path), config["uncertainty"].get("claims") or {}),
    "speed_accuracy": lambda path, config: speed_accuracy.report_tables(load_dataset(path)),
    "stability": lambda path, config: stability.report_tables(pd.read_csv(path)),
}


def make_plans(config: dict, basedir: str | Path = ".") -> dict:
    """Name -> plan of the main study (:data:`MAIN`) and of every sub-study (None where the config has no section),
    from a complete config (:func:`sphablate.study.config.load_config`)."""
    main = make_plan(config, basedir)
    plans: dict = {MAIN: main}
    for name, make in SUB_STUDIES.items():
        plans[name] = make(config, main, basedir)
    return plans


def all_runs(plans: dict) -> dict:
    """Run key -> run of every plan, each once, the main study's first (:func:`sphablate.study.plan.study_runs`):
    the simulate jobs."""
    return study_runs([plans[MAIN], *(plans[name] for name in SUB_STUDIES)])

