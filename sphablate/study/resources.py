"""What one run asks of the machine or the cluster: threads, memory, wall time (rule ``simulate``).

Estimated from the run's scene before it runs (the workflow's ``threads`` and ``resources`` of
``simulate``; the SLURM profile turns them into ``--cpus-per-task``, ``--mem``, ``--time``).
"""

from __future__ import annotations

import math

from sphablate.scene import Scene
from sphablate.solver.resources import (
    DIFFUSIVITY_BOUND,
    EXTRA_STEPS,
    SECONDS_PER_PARTICLE_STEP,
    box_particles,
    step_estimate,
)
from sphablate.solver.resources import simulated_particles as _simulated_particles

__all__ = ["DIFFUSIVITY_BOUND", "EXTRA_STEPS", "JOB_WRAPPER_MB", "PARTICLES_PER_THREAD", "job_requests",
           "repeated_runtime_min", "run_mem_mb", "run_particles", "run_runtime_min", "run_scenes", "run_steps",
           "run_threads", "simulated_particles"]

#: two Snakemake processes wrap each job on a cluster (batch script and job step) [MB]
JOB_WRAPPER_MB = 500
#: start-up, cache load, a first compilation of the kernels by numba_warmup.sh [s]
RUN_FIXED_SECONDS = 120
#: set-up and output of one run beyond its steps: scene, material, lattice, the result Dataset
#: (measured 0.04 s for a 1D column in the uncertainty study; generous) [s]
RUN_SETUP_SECONDS = 0.2


def _scene(scene) -> Scene:
    """A scene given as a nested dict (``Run.scene``) validated once, or a :class:`Scene` as it is."""
    return scene if isinstance(scene, Scene) else Scene.from_dict(scene)


def run_particles(scene) -> int:
    """Particles of a run's box (boundary layers included; :func:`sphablate.solver.resources.box_particles`):
    an upper bound of what it simulates. ``scene``: a :class:`Scene` or a run's nested dict (``Run.scene``), as
    in every function here."""
    return box_particles(_scene(scene))


#: simulated particles per numba thread below which a second thread does not pay in a study: at
#: --cores 2 two single-threaded runs side by side beat one run on two threads (measured, the paper
#: scene: 7,488-particle quarter box 1.36 s on 1 thread, 1.23 s on 2; 29,952-particle box 5.1 s
#: and 3.2 s; docs/solver.md), and a 2-thread run loses 3x when anything else wants a core
PARTICLES_PER_THREAD = 12000


def simulated_particles(scene) -> int:
    """Upper estimate of the particles a run simulates (:func:`sphablate.solver.resources.simulated_particles`)."""
    return _simulated_particles(_scene(scene))


def run_threads(scene, max_threads: dict, particles_per_thread: int = PARTICLES_PER_THREAD) -> int:
    """numba threads of one run: one per ``particles_per_thread`` simulated particles
    (:func:`simulated_particles`), at least 1, at most ``max_threads[dimension]`` (config ``threads``:
    ``{1: .., 2: .., 3: ..}``, 'auto' counting as 3D)."""
    scene = _scene(scene)
    dimension = scene.domain.dimension
    limit = int(max_threads.get(3 if dimension == "auto" else dimension, 1))
    return max(1, min(limit, _simulated_particles(scene) // max(1, int(particles_per_thread))))


def run_steps(scene) -> int:
    """Upper estimate of a run's time steps (:func:`sphablate.solver.resources.step_estimate`)."""
    return step_estimate(_scene(scene))


def run_scenes(run) -> list[Scene]:
    """The scenes a study run simulates (:class:`sphablate.study.plan.Run`): its scene for a reading; for a
    prediction the column at every spacing of its refinement down to ``numerics.finest_spacing_um``
    (:func:`sphablate.prediction.refinement_spacings`; an upper bound: the refinement stops where it converges)."""
    from sphablate.prediction import SPACINGS_UM, column_depth_um, prediction_scene, refinement_spacings

    from .plan import PREDICTION

    scene = Scene.from_dict(run.scene)
    if run.kind != PREDICTION:
        return [scene]
    depth = column_depth_um(prediction_scene(scene, SPACINGS_UM[0]))
    return [prediction_scene(scene, dx, depth) for dx in refinement_spacings(scene)]


def run_mem_mb(scene) -> int:
    """Memory [MB] to request for one run, rounded up to 100 MB.

    The solver's own estimate of the unreduced box (:func:`sphablate.solver.resources.memory_estimate`,
    the one the solver checks a run against) plus :data:`JOB_WRAPPER_MB`. The 3D paper box
    (29,952 particles) asks for 900 MB; measured peak RSS of ``sphablate run`` is ~240 MB.
    """
    from sphablate.solver.resources import estimate

    return int(math.ceil((estimate(_scene(scene))["memory_bytes"] / 1e6 + JOB_WRAPPER_MB) / 100) * 100)


def run_runtime_min(scene, threads: int = 1) -> int:
    """Wall-time limit [min] to request for one run: 1.5 x the estimate, at least 10 minutes.

    estimate = :data:`RUN_FIXED_SECONDS` + particles x steps x :data:`SECONDS_PER_PARTICLE_STEP`
    / threads, with steps from :func:`run_steps`. The 3D paper box at 35 ns asks for 15 minutes
    (measured: ~2 min on 2 threads).
    """
    return _limit_min(RUN_FIXED_SECONDS + _work_seconds(scene, threads))


def _work_seconds(scene, threads: int) -> float:
    """Estimated solver time [s] of a run: particles of its box x steps x :data:`SECONDS_PER_PARTICLE_STEP` /
    threads (the box, not the reduced lattice: a request must not fall short)."""
    scene = _scene(scene)
    return box_particles(scene) * step_estimate(scene) * SECONDS_PER_PARTICLE_STEP / max(1, int(threads))


def _limit_min(seconds: float) -> int:
    """1.5 x an estimate [s], in whole minutes, at least 10."""
    return max(10, int(math.ceil(1.5 * seconds / 60)))


def job_requests(run, max_threads: dict, particles_per_thread: int = PARTICLES_PER_THREAD) -> dict:
    """What the simulate job of a study run (:class:`sphablate.study.plan.Run`) asks for: ``threads`` (the most
    any of its scenes gets, :func:`run_threads`), ``runtime`` [min] (as :func:`run_runtime_min`, the start-up paid
    once for every scene of a prediction's refinement) and ``mem_mb`` (its largest scene's, :func:`run_mem_mb`: the
    scenes run one after the other). Each scene is validated once."""
    scenes = run_scenes(run)
    threads = max(run_threads(scene, max_threads, particles_per_thread) for scene in scenes)
    return {"threads": threads, "mem_mb": max(run_mem_mb(scene) for scene in scenes),
            "runtime": _limit_min(RUN_FIXED_SECONDS + sum(_work_seconds(scene, threads) for scene in scenes))}


def repeated_runtime_min(scenes, repeats: int, threads: int = 1) -> int:
    """Wall-time limit [min] of a job that runs each of ``scenes`` ``repeats`` times (one process; the
    uncertainty study's design rows): the start-up once, then per run its estimated solver time and
    :data:`RUN_SETUP_SECONDS`."""
    per_round = sum(_work_seconds(scene, threads) + RUN_SETUP_SECONDS for scene in scenes)
    return _limit_min(RUN_FIXED_SECONDS + int(repeats) * per_round)
