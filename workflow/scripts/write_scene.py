"""Write one run's scene file (rule scene): the complete scene, validated, as commented YAML."""

import json
from pathlib import Path

from sphablate.scene import Scene

scene = Scene.from_dict(json.loads(snakemake.params.scene))  # noqa: F821 (snakemake object)
out = Path(snakemake.output[0])  # noqa: F821
out.parent.mkdir(parents=True, exist_ok=True)
part = out.with_name(out.name + ".part")
part.write_text(scene.to_yaml(), encoding="utf-8")
part.replace(out)
Path(snakemake.log[0]).write_text(f"wrote {out}: {scene!r}\n")  # noqa: F821
