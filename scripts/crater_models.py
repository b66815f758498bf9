"""The crater of a Gaussian spot as independent 1D columns against the 3D run, per dataset (docs/solver.md).

For each dataset's laser (the study config's scene and resolution step cap), at the middle of its
fluence range as the peak fluence and for each spot radius w, runs the crater both ways
(``numerics.crater_model: columns`` and ``3d``, the 3D box 4 w wide, quarter by symmetry) and prints
one JSON line per pair: what the automatic choice would be and why, the central depth, crater volume
and diameter of each model, their relative differences and wall times, and the column profile::

    python scripts/crater_models.py [--config config/quick.yaml] [--radius 3 --radius 10]
        [--spacing 0.2] [--dataset lutey2013_1064nm_0p5ns ...]

Not a test: a 3D run of a 10 um spot takes minutes.
"""

import argparse
import json
import math
import time
import warnings

from sphablate.datasets import load_cards
from sphablate.errors import SphablateWarning
from sphablate.scene import Scene
from sphablate.solver import simulate
from sphablate.study.config import load_config
from sphablate.study.plan import dataset_scene


def crater(scene: Scene, model: str) -> tuple[dict, float]:
    start = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SphablateWarning)
        ds = simulate(scene.with_updates({"numerics.crater_model": model}), check_memory=False)
    wall = time.perf_counter() - start
    return {"central_depth_um": float(ds["ablation_depth"]) * 1e6, "volume_um3": float(ds["crater_volume"]) * 1e18,
            "diameter_um": float(ds["crater_diameter"]) * 1e6, "wall_s": round(wall, 2),
            "profile_um": {f"{r * 1e6:.2f}": round(float(d) * 1e6, 4)
                           for r, d in zip(ds["radius"].values, ds["crater_depth"].values)},
            "reduction": ds.attrs["reduction"]}, wall


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--config", action="append", default=[], metavar="OVERLAY.yaml",
                        help="a config overlay merged over config/config.yaml, as snakemake --configfile (repeatable)")
    parser.add_argument("--radius", type=float, action="append", help="1/e^2 radius w [um] (default 3 and 10)")
    parser.add_argument("--spacing", type=float, default=0.2, help="particle spacing [um] (default 0.2)")
    parser.add_argument("--dataset", action="append", help="dataset id (default: one per laser condition)")
    args = parser.parse_args()
    config = load_config(*args.config)
    cards = load_cards()
    chosen = args.dataset or list({(c.wavelength_nm, c.pulse_duration_ns): i for i, c in cards.items()}.values())
    for dataset in chosen:
        card = cards[dataset]
        _, base = dataset_scene(config, card, dataset)
        fluence = 0.5 * sum(card.fluence_range)
        for w in args.radius or [3.0, 10.0]:
            dx = args.spacing
            side = round(2 * (math.ceil(2.0 * w / dx) + 2) * dx, 6)  # 2 w each side of the axis, plus 2 sink layers
            scene = Scene.from_dict(base).with_updates({
                "laser": {"fluence_J_cm2": fluence, "spatial_profile": "gaussian", "spot_radius_um": w},
                "domain": {"dimension": 3, "spacing_um": dx, "boundary_layers": 2,
                           "size_um": [side, side, base["domain"]["size_um"][-1]]}})
            auto = _auto_choice(scene)
            columns, _ = crater(scene, "columns")
            box, _ = crater(scene, "3d")
            rel = {key: (columns[key] - box[key]) / box[key] if box[key] else None
                   for key in ("central_depth_um", "volume_um3", "diameter_um")}
            print(json.dumps({"dataset": dataset, "peak_fluence_J_cm2": fluence, "w_um": w, "auto": auto,
                              "columns": columns, "3d": box, "columns_minus_3d_relative": rel}), flush=True)


def _auto_choice(scene: Scene) -> str:
    from sphablate.solver.reduction import crater_columns

    resolved = scene.resolved()[0]
    return crater_columns(resolved)[1]


if __name__ == "__main__":
    main()
