"""What one run costs, known before any work: its particles, steps, time and memory from its scene
(:func:`estimate`, printed by ``sphablate run`` and ``scene --check`` before any work), and the memory checked
against the machine before any allocation (:func:`check_memory`)."""

import math
import os

from ..errors import ResourceError

# Measured peak RSS of `sphablate run` (0.5 ns, whole box, /usr/bin/time -f %M): 234 MB for a
# 1D column of 5 particles, 259 MB for 187,200 particles, 341 MB for 748,800: ~85 bytes per
# particle beyond the padded arrays. The constants below are generous (about 1.5x).

#: resident memory of a run before its lattice: interpreter, numpy, xarray, numba, kernels [bytes]
BASELINE_BYTES = 300e6
#: per simulated particle: state, enthalpy, work and lattice arrays, output temporaries [bytes]
BYTES_PER_PARTICLE = 200
#: per cell of the padded sweep arrays (T, k, V k, P, C, Q, D) [bytes]
BYTES_PER_PADDED_CELL = 7 * 8
#: per particle and snapshot: 6 float64 fields, ~3 copies (solver, dataset, netCDF write) [bytes]
BYTES_PER_PARTICLE_SNAPSHOT = 6 * 8 * 3


def memory_estimate(n_particles, n_padded, n_snapshots=0):
    """Peak resident memory [bytes] of a run of ``n_particles`` simulated particles whose sweep
    pads them to ``n_padded`` cells, with ``n_snapshots`` full snapshots."""
    return (BASELINE_BYTES + n_particles * BYTES_PER_PARTICLE + n_padded * BYTES_PER_PADDED_CELL
            + n_particles * n_snapshots * BYTES_PER_PARTICLE_SNAPSHOT)


def available_memory():
    """Memory [bytes] available to a new process: MemAvailable of /proc/meminfo, else the physical memory."""
    try:
        with open("/proc/meminfo", encoding="ascii") as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def check_memory(n_particles, n_padded, n_snapshots=0):
    """Raise ResourceError when :func:`memory_estimate` exceeds :func:`available_memory`."""
    need, have = memory_estimate(n_particles, n_padded, n_snapshots), available_memory()
    if need > have:
        raise ResourceError(
            f"the run needs about {need / 1e9:.3g} GB ({n_particles:,} simulated particles, {n_snapshots} "
            f"snapshots), more than the {have / 1e9:.3g} GB this machine has available: use a smaller "
            "domain.size_um or a larger domain.spacing_um, or override the check (sphablate run "
            "--ignore-memory-limit; simulate(scene, check_memory=False))")


#: wall time per particle and step on one thread, generous (measured 0.4-1.8 us) [s]
SECONDS_PER_PARTICLE_STEP = 2.0e-6
#: steps beyond end time / max time step: temperature- and mass-limited steps (seen: <= 1600)
EXTRA_STEPS = 2000
#: thermal diffusivity [m2/s] above the metal's largest (aluminium: 9.7e-5 m2/s at 300 K), for the diffusion limit
#: of the step at fine spacings
DIFFUSIVITY_BOUND = 1.0e-4


def box_particles(scene) -> int:
    """Particles of a scene's box (boundary layers included): an upper bound of what it simulates."""
    nx, ny, nz = scene.lattice_shape
    return int(nx * ny * nz)


def simulated_particles(scene) -> int:
    """Upper estimate of the particles a run simulates: its box, halved (2D) or quartered (3D) by the mirror symmetry
    of the default reductions (``numerics.reduce``)."""
    n = box_particles(scene)
    if scene.numerics.reduce:
        n //= {1: 1, 2: 2, 3: 4, "auto": 4}[scene.domain.dimension]
    return max(int(n), 1)


def step_estimate(scene) -> int:
    """Upper estimate of a run's time steps: the larger of twice end time / max step and end time over the explicit
    diffusion limit 0.3 dx^2 / :data:`DIFFUSIVITY_BOUND` (which binds at fine spacings), plus :data:`EXTRA_STEPS`."""
    diffusion_dt = 0.3 * scene.spacing_m**2 / DIFFUSIVITY_BOUND
    steps = max(2 * scene.end_time_s / scene.numerics.max_time_step_s, scene.end_time_s / diffusion_dt)
    return int(math.ceil(round(steps, 6))) + EXTRA_STEPS


def estimate(scene) -> dict:
    """What a scene's run costs, before any work (upper estimates): ``particles`` of its box, ``simulated`` after the
    mirror reductions, ``steps``, ``seconds`` on one thread (particles x steps x :data:`SECONDS_PER_PARTICLE_STEP`)
    and ``memory_bytes`` (:func:`memory_estimate` of the unreduced box)."""
    from .lattice import Lattice

    simulated, steps = simulated_particles(scene), step_estimate(scene)
    dimension = scene.domain.dimension
    lattice = Lattice(scene.lattice_shape, scene.spacing_m, 3 if dimension == "auto" else dimension,
                      scene.domain.boundary_layers, scene.domain.smoothing_length_ratio)
    return {"particles": box_particles(scene), "simulated": simulated, "steps": steps,
            "seconds": simulated * steps * SECONDS_PER_PARTICLE_STEP,
            "memory_bytes": memory_estimate(lattice.n_particles, lattice.padded_layout[4],
                                            len(scene.output.snapshot_times_ns))}


def estimate_line(scene) -> str:
    """:func:`estimate` in words, e.g. ``3D box 4.8 x 4.8 x 10.4 um at 0.2 um: 29,952 particles (7,488 simulated),
    up to 6,000 steps, up to 1.5 min on one thread, about 0.35 GB``."""
    e = estimate(scene)
    size = " x ".join(f"{side:g}" for side in scene.domain.size_um)
    minutes = e["seconds"] / 60
    if e["seconds"] < 1:
        time = "under 1 s"
    else:
        time = f"{e['seconds']:.0f} s" if minutes < 2 else (f"{minutes:.0f} min" if minutes < 120 else
                                                             f"{minutes / 60:.1f} h")
    simulated = f" ({e['simulated']:,} simulated)" if e["simulated"] != e["particles"] else ""
    return (f"{scene.domain.dimension}{'' if scene.domain.dimension == 'auto' else 'D'} box {size} um at "
            f"{scene.domain.spacing_um:g} um: {e['particles']:,} particles{simulated}, up to {e['steps']:,} steps, "
            f"up to {time} on one thread, about {e['memory_bytes'] / 1e9:.2g} GB")
