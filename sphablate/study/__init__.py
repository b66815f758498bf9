"""The validation study, one module per sub-study.

- :mod:`.config` -- the study config read, merged and completed with the schema's defaults (``load_config``);
- :mod:`.plan` -- from a study config and dataset cards to runs: names, the scene chain, the run
  registry, the main study's plan (``snakemake``);
- :mod:`.collect` -- the depth cube ``depths.nc`` and ``metrics.csv``;
- :mod:`.resources` -- threads, memory and wall time of one run (rule ``simulate``);
- :mod:`.ablation` -- ``snakemake ablation_study``: variants, depth changes, sensitivity, claims;
- :mod:`.speed_accuracy` -- ``snakemake speed_accuracy``: depth against spacing and cost;
- :mod:`.stability` -- ``snakemake stability``: the corners of the parameter space.

Each ``workflow/rules/<sub-study>.smk`` calls one of them; generic maths (grid convergence,
error metrics) lives in :mod:`sphablate.analysis`. The names below are the package's public API
(``from sphablate.study import make_plan``).
"""

from .ablation import ablation_fluences, make_ablation_plan
from .collect import collect_depths, depth_cube, read_runs, study_metrics
from .config import load_config
from .plan import (
                   EVOLUTION,
                   FLUENCE_DECIMALS,
                   Plan,
                   Run,
                   RunSet,
                   StudyError,
                   condition_id,
                   dataset_scene,
                   fluence_grid,
                   fluence_tag,
                   make_plan,
                   parse_fluence_tag,
                   simulated_fluence,
)
from .resources import (
                   EXTRA_STEPS,
                   JOB_WRAPPER_MB,
                   PARTICLES_PER_THREAD,
                   run_mem_mb,
                   run_particles,
                   run_runtime_min,
                   run_steps,
                   run_threads,
                   simulated_particles,
)
from .speed_accuracy import make_speed_accuracy_plan, speed_accuracy_variant
from .stability import make_stability_plan

__all__ = [
    "EVOLUTION", "EXTRA_STEPS", "FLUENCE_DECIMALS", "JOB_WRAPPER_MB", "PARTICLES_PER_THREAD", "Plan", "Run",
    "RunSet", "StudyError", "ablation_fluences", "collect_depths", "condition_id", "dataset_scene", "depth_cube",
    "fluence_grid", "fluence_tag", "load_config", "make_ablation_plan", "make_plan", "make_speed_accuracy_plan",
    "make_stability_plan", "parse_fluence_tag", "read_runs", "run_mem_mb", "run_particles", "run_runtime_min",
    "run_steps", "run_threads", "simulated_fluence", "simulated_particles", "speed_accuracy_variant", "study_metrics",
]
