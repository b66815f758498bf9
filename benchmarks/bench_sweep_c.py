"""Benchmark the numba conduction sweep against a hand-written, vectorised C stencil and print JSON.

Both sweep the padded arrays of the paper's lattice (29,952 particles, 4.8 x 4.8 x 10.4 um at
0.2 um, h/dx 1.5, 3D, unreduced; the run built as in bench_solver.py) filled with a non-trivial
temperature field (a depth-dependent profile plus noise). The C function is
:func:`sphablate.solver.sweep.conduction` written out in C: the same flat arrays, the same
arithmetic in the same order (per layer and kept offset one contiguous loop, ``restrict``
pointers and ``#pragma omp simd`` for the vectoriser), the even then the odd blocks of ``reach``
layers under ``#pragma omp parallel for``. It is compiled here with ``cc -O3 -march=native
-fopenmp -shared -fPIC -ffp-contract=off`` (no -ffast-math; no fused multiply-adds, which numba
does not emit either, so the two agree bitwise) and loaded with ctypes.

For each thread count (numba.set_num_threads and omp_set_num_threads) and with and without the
conductance sums it checks that C's P (and C) equal numba's to round-off (it fails loudly if the
largest difference exceeds 1e-10 of the largest |value|) and times both on the very same arrays,
alternating numba and C call by call: median ms of --repeats calls from Python each (call
overheads included), and the ratio C / numba (>= 1 means numba is at least as fast as C).

Usage::

    python benchmarks/bench_sweep_c.py [--threads 1 2] [--repeats 50]

State the machine with the figures (printed in the JSON) and run it on an otherwise idle machine:
numba's and OpenMP's threads slow down badly when the cores are shared. Not a test.
"""

import argparse
import ctypes
import json
import os
import platform
import shlex
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

from sphablate.scene import Scene
from sphablate.solver import Run
from sphablate.solver.lattice import ACTIVE
from sphablate.solver.step import update_properties
from sphablate.solver.sweep import conduction

CFLAGS = ["-O3", "-march=native", "-fopenmp", "-shared", "-fPIC", "-ffp-contract=off"]
TOLERANCE = 1e-10  # largest |C - numba| allowed, relative to the largest |value|

C_SOURCE = r"""
#include <stdint.h>
#include <omp.h>

void sweep_set_threads(int threads) { omp_set_num_threads(threads); }
int sweep_max_threads(void) { return omp_get_max_threads(); }

/* one kept offset over one layer: pairs (i, j = i + d) for t < n, power only */
static inline void pairs_power(int64_t n, double g,
                               const double *restrict Ti, const double *restrict ki, const double *restrict Vi,
                               const double *restrict Tj, const double *restrict kj, const double *restrict Vj,
                               double *restrict Pi, double *restrict Qj)
{
    #pragma omp simd
    for (int64_t t = 0; t < n; t++) {
        double f = g * (Vi[t] * Vj[t]) / (ki[t] + kj[t]) * (Tj[t] - Ti[t]);
        Pi[t] += f;
        Qj[t] -= f;
    }
}

/* the same with the conductance sums */
static inline void pairs_conductance(int64_t n, double g,
                                     const double *restrict Ti, const double *restrict ki,
                                     const double *restrict Vi, const double *restrict Tj,
                                     const double *restrict kj, const double *restrict Vj,
                                     double *restrict Pi, double *restrict Qj,
                                     double *restrict Ci, double *restrict Dj)
{
    #pragma omp simd
    for (int64_t t = 0; t < n; t++) {
        double c = g * (Vi[t] * Vj[t]) / (ki[t] + kj[t]);
        double f = c * (Tj[t] - Ti[t]);
        Pi[t] += f;
        Qj[t] -= f;
        Ci[t] += c;
        Dj[t] += c;
    }
}

void conduction(const double *restrict T, const double *restrict k, const double *restrict Vk,
                double *restrict P, double *restrict Q, double *restrict C, double *restrict D,
                const int64_t *restrict shifts, const double *restrict weights, int64_t n_shifts,
                int64_t layer, int64_t span, int64_t reach, int64_t depth, int with_conductance)
{
    const int64_t L = layer, block = reach;
    const int64_t stop = (depth + block + 1) * L;
    if (with_conductance) {
        #pragma omp parallel for simd schedule(static)
        for (int64_t a = 0; a < stop; a++) { P[a] = 0.0; Q[a] = 0.0; C[a] = 0.0; D[a] = 0.0; }
    } else {
        #pragma omp parallel for simd schedule(static)
        for (int64_t a = 0; a < stop; a++) { P[a] = 0.0; Q[a] = 0.0; }
    }
    const int64_t n_blocks = (depth + block - 1) / block;
    for (int64_t phase = 0; phase < 2; phase++) {
        const int64_t blocks = (n_blocks - phase + 1) / 2;
        #pragma omp parallel for schedule(static)
        for (int64_t b = 0; b < blocks; b++) {
            const int64_t first = (2 * b + phase) * block;
            const int64_t last = first + block < depth ? first + block : depth;
            for (int64_t la = first; la < last; la++) {
                const int64_t s = la * L;
                for (int64_t o = 0; o < n_shifts; o++) {
                    const int64_t d = shifts[o];
                    const double g = weights[o];
                    if (with_conductance)
                        pairs_conductance(span, g, T + s, k + s, Vk + s, T + s + d, k + s + d, Vk + s + d,
                                          P + s, Q + s + d, C + s, D + s + d);
                    else
                        pairs_power(span, g, T + s, k + s, Vk + s, T + s + d, k + s + d, Vk + s + d,
                                    P + s, Q + s + d);
                }
            }
        }
    }
    if (with_conductance) {
        #pragma omp parallel for simd schedule(static)
        for (int64_t a = 0; a < stop; a++) { P[a] += Q[a]; C[a] += D[a]; }
    } else {
        #pragma omp parallel for simd schedule(static)
        for (int64_t a = 0; a < stop; a++) P[a] += Q[a];
    }
}
"""


def _compiler():
    """The C compiler to use ($CC, else cc, else gcc), or None."""
    for name in (os.environ.get("CC"), "cc", "gcc"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def _first_line(cmd):
    try:
        out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return out.splitlines()[0].strip() if out else None


def _cpu_model():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def build_library(compiler, folder):
    """Compile C_SOURCE into a shared library in ``folder`` and load it."""
    source = Path(folder) / "sweep_c.c"
    library = Path(folder) / "libsweep_c.so"
    source.write_text(C_SOURCE)
    proc = subprocess.run([compiler, *CFLAGS, str(source), "-o", str(library)], capture_output=True, text=True)
    if proc.returncode != 0:
        sys.exit(f"bench_sweep_c: compiling the C stencil failed ({compiler} {' '.join(CFLAGS)}):\n{proc.stderr}")
    lib = np.ctypeslib.load_library(library.name, str(folder))
    ptr, i64 = ctypes.c_void_p, ctypes.c_int64
    lib.conduction.argtypes = [ptr] * 9 + [i64] * 5 + [ctypes.c_int]
    lib.conduction.restype = None
    lib.sweep_set_threads.argtypes = [ctypes.c_int]
    lib.sweep_set_threads.restype = None
    lib.sweep_max_threads.argtypes = []
    lib.sweep_max_threads.restype = ctypes.c_int
    return lib


def paper_run(seed=0):
    """The unreduced paper lattice with a depth-dependent, noisy temperature field loaded into the padded arrays."""
    run = Run(Scene.defaults().with_updates({"numerics.reduce": False}))
    ps = run.particles
    nz = run.lattice.shape[2]
    depth = (np.arange(ps.state.size) % nz) * run.cfg.spacing  # particles are numbered with z fastest
    rng = np.random.default_rng(seed)
    T = 300.0 + 2700.0 * np.exp(-depth / 1e-6) + 200.0 * rng.random(ps.state.size)
    ps.h[:] = np.where(ps.state == ACTIVE, run.material.enthalpy(T), 0.0)  # boundary particles stay at 300 K
    update_properties(run.cfg, run.material.params, nz, run.particles, run.fields, run.sweep, run.padded)
    return run


def numba_sweep(run, with_conductance):
    """A no-argument function calling the numba sweep on run.padded, as bench_solver.py times it."""
    sp, pd, nz = run.sweep, run.padded, run.lattice.shape[2]
    return lambda: conduction(sp, nz, with_conductance, pd, numba.get_num_threads() == 1)


def c_sweep(lib, run, with_conductance):
    """A no-argument function calling the C sweep on run.padded (pointers bound once)."""
    sp, pd = run.sweep, run.padded
    arrays = [pd.T, pd.k, pd.Vk, pd.P, pd.Q, pd.C, pd.D, sp.shifts, sp.weights]
    for a, dtype in zip(arrays, [np.float64] * 7 + [np.int64, np.float64]):
        if a.dtype != dtype or not a.flags.c_contiguous:
            raise TypeError(f"unexpected array {a.dtype} (contiguous: {a.flags.c_contiguous}), wanted {dtype}")
    args = [ctypes.c_void_p(a.ctypes.data) for a in arrays]
    args += [ctypes.c_int64(v) for v in (sp.shifts.size, sp.layer, sp.span, sp.reach, run.lattice.shape[2])]
    args.append(ctypes.c_int(int(with_conductance)))
    return lambda: lib.conduction(*args)


def agreement(run, numba_fn, c_fn, with_conductance):
    """Largest |C - numba| of P (and C) relative to the largest |value|, and whether they are bitwise equal."""
    pd, sp = run.padded, run.sweep
    stop = (run.lattice.shape[2] + sp.reach + 1) * sp.layer  # the cells both sweeps write
    names = ["P", "C"] if with_conductance else ["P"]
    numba_fn()
    ref = {n: getattr(pd, n)[:stop].copy() for n in names}
    for n in names:
        getattr(pd, n)[:stop] = np.nan  # so nothing of numba's result survives into C's
    c_fn()
    out = {}
    for n in names:
        a, b = ref[n], getattr(pd, n)[:stop]
        diff = float(np.max(np.abs(a - b)) / np.max(np.abs(a)))
        out[f"{n}_max_rel_diff"] = diff
        out[f"{n}_bitwise_equal"] = bool(np.array_equal(a, b))
        out[f"{n}_allclose_rtol_1e-12"] = bool(np.allclose(b, a, rtol=1e-12, atol=1e-12 * np.max(np.abs(a))))
        if not diff <= TOLERANCE:
            sys.exit(f"bench_sweep_c: C and numba disagree: max |C - numba| / max |{n}| = {diff:.3e} > {TOLERANCE}")
    return out


def median_times(fns, repeats):
    """Median s per call of each function, calling them in turn (each once to warm first)."""
    for fn in fns:
        fn()
    samples = [[] for _ in fns]
    for _ in range(repeats):
        for fn, out in zip(fns, samples):
            start = time.perf_counter()
            fn()
            out.append(time.perf_counter() - start)
    return [statistics.median(s) for s in samples]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2], help="thread counts to measure")
    parser.add_argument("--repeats", type=int, default=50, help="calls per timing (median reported)")
    args = parser.parse_args(argv)
    compiler = _compiler()
    if compiler is None:
        print("bench_sweep_c: no C compiler found (set CC or install cc/gcc); cannot build the C stencil.",
              file=sys.stderr)
        sys.exit(1)
    with tempfile.TemporaryDirectory() as folder:
        lib = build_library(compiler, folder)
        run = paper_run()
        pairs = run.lattice.n_neighbour_pairs
        result = {
            "command": shlex.join(["python", *sys.argv]),
            "machine": {
                "platform": platform.platform(),
                "cpu_model": _cpu_model(),
                "nproc": len(os.sched_getaffinity(0)),
                "cpus": os.cpu_count(),
                "load_average_at_start": [round(x, 2) for x in os.getloadavg()],
                "python": platform.python_version(),
                "numpy": np.__version__,
                "numba": numba.__version__,
                "compiler": _first_line([compiler, "--version"]),
                "cflags": " ".join(CFLAGS),
            },
            "lattice": "paper box 4.8 x 4.8 x 10.4 um, 0.2 um, h/dx 1.5, 3D, unreduced",
            "n_particles": int(run.particles.state.size),
            "n_unique_pairs": int(pairs),
            "repeats": args.repeats,
            "results": [],
        }
        for threads in args.threads:
            numba.set_num_threads(threads)
            lib.sweep_set_threads(threads)
            for with_conductance in (False, True):
                numba_fn = numba_sweep(run, with_conductance)
                c_fn = c_sweep(lib, run, with_conductance)
                agree = agreement(run, numba_fn, c_fn, with_conductance)
                t_numba, t_c = median_times([numba_fn, c_fn], args.repeats)
                result["results"].append({
                    "threads": threads,
                    "omp_max_threads": int(lib.sweep_max_threads()),
                    "numba_threads": int(numba.get_num_threads()),
                    "with_conductance": with_conductance,
                    "numba_ms": t_numba * 1e3,
                    "c_ms": t_c * 1e3,
                    "ratio_c_over_numba": t_c / t_numba,
                    "numba_unique_pair_updates_per_s": pairs / t_numba,
                    "c_unique_pair_updates_per_s": pairs / t_c,
                    "agreement": agree,
                })
        result["machine"]["numba_threading_layer"] = numba.threading_layer()
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
