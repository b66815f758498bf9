"""Where numba keeps the compiled solver: a cache keyed by the package's source.

numba's own cache checks only the source file of each decorated function, so after
an edit to a kernel it calls (a property law, say) it would load stale machine code.
Keying the cache folder by a digest of the sources that hold or feed numba code
(``KERNEL_PACKAGES``) rules that out
and lets concurrent jobs of a workflow share one compile. An explicit
``NUMBA_CACHE_DIR`` is respected as given; ``SPHABLATE_CACHE_DIR`` moves the base
folder (default: ``$XDG_CACHE_HOME/sphablate`` or ``~/.cache/sphablate``).
"""

import hashlib
import os
import sys
from pathlib import Path

#: sub-packages whose sources are compiled by numba (edits elsewhere need no recompilation)
KERNEL_PACKAGES = ("physics", "solver", "materials")


def source_digest():
    """Short SHA-256 of the numba-compiled sources (sorted paths and contents)."""
    root = Path(__file__).parent
    digest = hashlib.sha256()
    for path in sorted(p for pkg in KERNEL_PACKAGES for p in (root / pkg).rglob("*.py")):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


#: set beside NUMBA_CACHE_DIR when sphablate chose it, so a child process (a workflow job with its own
#: SPHABLATE_CACHE_DIR) recomputes it instead of taking it for the user's choice
_OWN = "SPHABLATE_CHOSE_NUMBA_CACHE_DIR"


def configure_numba_cache():
    """Point numba's cache at a folder for this exact source, unless the user chose one.

    Sets the environment variable NUMBA_CACHE_DIR, which numba reads when it is imported, so
    importing sphablate does not import numba (the command line starts in a fraction of a
    second); if numba is already imported, its config is set directly.
    """
    chosen = os.environ.get("NUMBA_CACHE_DIR")
    if chosen and chosen != os.environ.get(_OWN):
        return chosen
    default = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "sphablate"
    base = os.environ.get("SPHABLATE_CACHE_DIR") or default
    folder = str(Path(base) / f"numba-{source_digest()}")
    os.environ["NUMBA_CACHE_DIR"] = os.environ[_OWN] = folder
    if "numba" in sys.modules:
        import numba.core.config

        numba.core.config.CACHE_DIR = folder
    return folder


#: measured first compilation of the solver's kernels on this project's 2-core machine (numba 0.68): 87 s of an
#: 90 s first `sphablate run` of a 1D scene from an empty cache, idle AMD EPYC, 2026-12-18 [s]
COMPILE_SECONDS = 90


def solver_is_compiled(folder=None):
    """True when the numba cache for this version of the sources holds the solver's time loop
    (a run then loads the kernels in about a second instead of compiling them)."""
    folder = Path(folder or configure_numba_cache())
    return any(folder.glob("solver_*/step.advance-*.nbi"))
