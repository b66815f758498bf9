"""Scene files: the complete description of one ablation simulation.

A scene is a nested YAML mapping. Every key, its default and a one-line doc live in :data:`SPEC`
(:mod:`.spec`); the checks across keys in :mod:`.checks`; :class:`Scene` (:mod:`.scene`) is the validated
scene, read through resolved, typed views.

Examples
--------
>>> scene = Scene.from_dict({"laser": {"fluence_J_cm2": 12.9}})
>>> scene.laser.fluence_J_cm2
12.9
>>> scene.with_updates({"domain.dimension": 1, "domain.size_um": [10.4]}).lattice_shape
(1, 1, 52)
>>> Scene.from_dict({"domain": {"spacing_um": "auto"}}).domain.spacing_um   # never "auto"
0.1
"""

from sphablate.schema import json_schema, load_yaml

from .checks import SceneError
from .scene import Scene, Section
from .spec import AUTO_ERROR_COEFFICIENT, AUTO_SPACINGS_UM, REFERENCE_SPACING_UM, SPEC, VALIDATED_RANGES

__all__ = ["AUTO_ERROR_COEFFICIENT", "AUTO_SPACINGS_UM", "REFERENCE_SPACING_UM", "SPEC", "VALIDATED_RANGES", "Scene",
           "SceneError", "Section", "load_yaml", "scene_json_schema"]


def scene_json_schema() -> dict:
    """The scene spec as a JSON Schema (draft 2020-12) for editors and the workflow's config schema
    (``sphablate scene --json-schema``)."""
    return json_schema(SPEC, title="sphablate scene")
