"""Where numba keeps the compiled solver: a cache keyed by the package's source.

numba's own cache checks only the source file of each decorated function, so after
an edit to a kernel it calls (a property law, say) it would load stale machine code.
Keying the cache folder by a digest of the sources that hold or feed numba code
(:func:`kernel_sources`) rules that out
and lets concurrent jobs of a workflow share one compile. An explicit
``NUMBA_CACHE_DIR`` is respected as given; ``SPHABLATE_CACHE_DIR`` moves the base
folder (default: ``$XDG_CACHE_HOME/sphablate`` or ``~/.cache/sphablate``).
"""

import hashlib
import os
import re
import sys
from pathlib import Path

#: a function decorated with numba's njit (bare or called)
_JITTED = re.compile(r"^\s*@njit\b", re.MULTILINE)
#: a ``from X import a, b`` statement (parenthesised over several lines or not): dots, module, names
_IMPORT_FROM = re.compile(r"^\s*from\s+(\.*)([\w.]*)\s+import\s+(\([^)]*\)|[^\n]+)", re.MULTILINE)


def _imported(path, dots, module, names, modules):
    """The package's modules (paths relative to its folder) that ``from <dots><module> import <names>`` in
    ``path`` reads."""
    if dots:
        base = path.parent.joinpath(*[".."] * (len(dots) - 1), *module.split(".") if module else ())
    elif module.startswith("sphablate."):
        base = Path(*module.split(".")[1:])
    else:
        return []
    base = Path(os.path.normpath(base))
    found = [base.with_suffix(".py")] if module else []
    found += [base / f"{name.split(' as ')[0].strip()}.py" for name in names.strip("()").split(",") if name.strip()]
    return [m for m in found if m in modules]


def kernel_sources(root=None):
    """The package's files numba compiles or takes constants from: every module with an ``@njit`` function and
    every module of the package they import from (transitively), as paths relative to ``root`` (default: the
    package folder). An edit anywhere else (the runner, the study, a figure) keeps the compiled kernels. Read with
    regular expressions, not parsed (every ``import sphablate`` computes it: ~10 ms, not the ~200 ms of ``ast``)."""
    root = Path(root or Path(__file__).parent)
    texts = {path.relative_to(root): path.read_text() for path in root.rglob("*.py")}
    todo = [path for path, text in texts.items() if _JITTED.search(text)]
    seen = set()
    while todo:
        path = todo.pop()
        if path not in seen:
            seen.add(path)
            todo += [m for dots, module, names in _IMPORT_FROM.findall(texts[path])
                     for m in _imported(path, dots, module, names, texts)]
    return sorted(seen)


def source_digest():
    """Short SHA-256 of the numba-compiled sources (:func:`kernel_sources`: sorted paths and contents)."""
    root = Path(__file__).parent
    digest = hashlib.sha256()
    for path in kernel_sources(root):
        digest.update(str(path).encode())
        digest.update((root / path).read_bytes())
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


#: measured first compilation of the solver's kernels on this project's 2-core machine (numba 0.68): 105 s of the
#: first `sphablate run` of a 1D scene from an empty cache, idle AMD EPYC KVM, 2026-12-18 (114-115 s before the time
#: loop's small stages were inlined, 93 s with only the smallest inlined) [s]
COMPILE_SECONDS = 105


def solver_is_compiled(folder=None):
    """True when the numba cache for this version of the sources holds the solver's time loop
    (a run then loads the kernels in about a second instead of compiling them)."""
    folder = Path(folder or configure_numba_cache())
    return any(folder.glob("solver_*/step.advance-*.nbi"))
