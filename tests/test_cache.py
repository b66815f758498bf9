"""The compiled kernels' cache key: the sources numba compiles, and nothing else."""

import ast
import os
import shutil
from pathlib import Path

from sphablate import _cache

PACKAGE = Path(_cache.__file__).parent


def _jitted(path) -> bool:
    """An independent reading (the syntax tree, not the key's regular expressions): a function decorated njit."""
    for node in ast.walk(ast.parse(path.read_text())):
        for decorator in getattr(node, "decorator_list", ()):
            target = decorator.func if isinstance(decorator, ast.Call) else decorator
            if getattr(target, "id", getattr(target, "attr", None)) == "njit":
                return True
    return False


def test_the_key_covers_every_jitted_module_and_what_it_imports():
    sources = {str(path) for path in _cache.kernel_sources()}
    for path in PACKAGE.rglob("*.py"):
        if _jitted(path):
            assert str(path.relative_to(PACKAGE)) in sources, path
        for node in ast.walk(ast.parse(path.read_text())) if str(path.relative_to(PACKAGE)) in sources else ():
            if isinstance(node, ast.ImportFrom) and node.level and node.module:  # what a kernel module imports
                target = path.parent.joinpath(*[".."] * (node.level - 1), *node.module.split("."))
                module = Path(os.path.normpath(target)).with_suffix(".py").relative_to(PACKAGE)
                if (PACKAGE / module).is_file():
                    assert str(module) in sources, (path, module)
    # what the kernels read: property laws, removal, constants, the particle states, the time loop
    for name in ("physics/thermo.py", "physics/constants.py", "solver/lattice.py", "solver/step.py",
                 "solver/diagnostics.py", "materials/material.py"):
        assert name in sources
    # what they do not: the runner, the study, the figures
    for name in ("solver/run.py", "solver/output.py", "prediction.py", "study/plan.py", "plotting/paper.py",
                 "cli.py"):
        assert name not in sources


def test_editing_a_figure_keeps_the_key_and_editing_a_kernel_changes_it(tmp_path):
    copy = tmp_path / "sphablate"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))

    def digest():
        return [(str(p), (copy / p).read_bytes()) for p in _cache.kernel_sources(copy)]

    before = digest()
    (copy / "plotting" / "paper.py").write_text((copy / "plotting" / "paper.py").read_text() + "\n# edited\n")
    (copy / "solver" / "run.py").write_text((copy / "solver" / "run.py").read_text() + "\n# edited\n")
    assert digest() == before
    (copy / "physics" / "thermo.py").write_text((copy / "physics" / "thermo.py").read_text() + "\n# edited\n")
    assert digest() != before
