"""The numba SPH solver: lattice, kernel, time loop, and :func:`simulate`."""

from .run import Run, SimulationError, simulate

__all__ = ["Run", "SimulationError", "simulate"]
