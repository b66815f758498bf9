"""Write one run's scene file (rule scene): the complete scene, validated, as commented YAML."""

import json

from sphablate.io import write_text_atomic
from sphablate.scene import Scene

scene = Scene.from_dict(json.loads(snakemake.params.scene))  # noqa: F821 (snakemake object)
write_text_atomic(scene.to_yaml(), snakemake.output[0])  # noqa: F821
write_text_atomic(f"wrote {snakemake.output[0]}: {scene!r}\n", snakemake.log[0])  # noqa: F821
