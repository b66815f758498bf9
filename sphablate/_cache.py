"""Where numba keeps the compiled solver: a cache keyed by the package's source.

numba's own cache checks only the source file of each decorated function, so after
an edit to a kernel it calls (a property law, say) it would load stale machine code.
Keying the cache folder by a digest of the sources that hold or feed numba code
(:func:`kernel_sources`) rules that out
and lets concurrent jobs of a workflow share one compile. An explicit
``NUMBA_CACHE_DIR`` is respected as given; ``SPHABLATE_CACHE_DIR`` moves the base
folder (default: ``$XDG_CACHE_HOME/sphablate`` or ``~/.cache/sphablate``).
"""

import ast
import hashlib
import os
import sys
from pathlib import Path

def _jitted(tree) -> bool:
    """True when a module's syntax tree decorates a function with numba's ``njit`` (bare or called)."""
    for node in ast.walk(tree):
        for decorator in getattr(node, "decorator_list", ()):
            target = decorator.func if isinstance(decorator, ast.Call) else decorator
            if getattr(target, "id", getattr(target, "attr", None)) == "njit":
                return True
    return False


def _imported(path, node, modules):
    """The package's modules (paths relative to its folder) an ``import from`` statement in ``path`` reads."""
    if node.level:
        base = path.parent.joinpath(*[".."] * (node.level - 1), *(node.module or "").split("."))
    elif (node.module or "").startswith("sphablate."):
        base = Path(*node.module.split(".")[1:])
    else:
        return []
    base = Path(os.path.normpath(base))
    found = [base.with_suffix(".py")] if node.module else []
    found += [base / f"{alias.name}.py" for alias in node.names]
    return [module for module in found if module in modules]


def kernel_sources(root=None):
    """The package's files numba compiles or takes constants from: every module with an ``@njit`` function and
    every module of the package they import from (transitively), as paths relative to ``root`` (default: the
    package folder). An edit anywhere else (the runner, the study, a figure) keeps the compiled kernels."""
    root = Path(root or Path(__file__).parent)
    trees = {path.relative_to(root): ast.parse(path.read_text()) for path in root.rglob("*.py")}
    todo = [path for path, tree in trees.items() if _jitted(tree)]
    seen = set()
    while todo:
        path = todo.pop()
        if path not in seen:
            seen.add(path)
            todo += [module for node in ast.walk(trees[path]) if isinstance(node, ast.ImportFrom)
                     for module in _imported(path, node, trees)]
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


#: measured first compilation of the solver's kernels on this project's 2-core machine (numba 0.68): 87 s of an
#: 90 s first `sphablate run` of a 1D scene from an empty cache, idle AMD EPYC, 2026-12-18 [s]
COMPILE_SECONDS = 90


def solver_is_compiled(folder=None):
    """True when the numba cache for this version of the sources holds the solver's time loop
    (a run then loads the kernels in about a second instead of compiling them)."""
    folder = Path(folder or configure_numba_cache())
    return any(folder.glob("solver_*/step.advance-*.nbi"))
