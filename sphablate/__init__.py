"""sphablate: an SPH model of nanosecond pulsed laser ablation of aluminium (Zhong et al. 2024).

>>> from sphablate import Scene, simulate
>>> ds = simulate(Scene.from_dict({"domain": {"dimension": 1, "size_um": [6.0]}}))  # or Scene.from_yaml(path)
>>> round(float(ds["ablation_depth"]) * 1e6, 3)   # um: 515 nm, 10 ns, 7.5 J/cm2 (the default scene) in 1D
0.048
"""

from ._cache import configure_numba_cache
from ._version import __version__

__all__ = ["NUMBA_CACHE_DIR", "Scene", "__version__", "simulate"]

NUMBA_CACHE_DIR = configure_numba_cache()


def __getattr__(name):
    """Lazy top-level API: ``Scene`` and ``simulate`` without importing the solver at package import."""
    if name == "Scene":
        from .scene import Scene

        return Scene
    if name == "simulate":
        from .solver import simulate

        return simulate
    raise AttributeError(f"module 'sphablate' has no attribute {name!r}")
