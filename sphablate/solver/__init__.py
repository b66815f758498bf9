"""The numba SPH solver: lattice, kernel, time loop (:mod:`.run`), and :func:`simulate` (:mod:`.dispatch`).

``Run`` and ``simulate`` are loaded on first use, so that ``sphablate.solver.lattice`` and
``sphablate.solver.resources`` (numpy only) can be imported without numba.
"""

from ..errors import SimulationError

__all__ = ["Run", "SimulationError", "simulate"]


def __getattr__(name):
    if name == "Run":
        from .run import Run

        return Run
    if name == "simulate":
        from .dispatch import simulate

        return simulate
    raise AttributeError(f"module 'sphablate.solver' has no attribute {name!r}")
