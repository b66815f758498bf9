"""Errors shared across the package (importable without loading the numba solver)."""


class SimulationError(RuntimeError):
    """A run produced non-finite values; the message names the particle and its state."""
