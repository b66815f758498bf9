"""sphablate: an SPH model of nanosecond pulsed laser ablation of aluminium (Zhong et al. 2024)."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sphablate")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"
