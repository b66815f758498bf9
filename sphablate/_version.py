"""The package's version (the installed distribution's), importable by any module without side effects."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("sphablate")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.0.0+unknown"
