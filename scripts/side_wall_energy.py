"""Why the prediction has no side walls: the paper's 4.8 um box against a 1D column, energy by energy.

For each validation laser at the top of its fluence range, the paper's box (3D, 4.8 x 4.8 x 10.4 um at 0.2 um,
300 K side and bottom layers, the paper's ejection rule) and a 1D column of the same depth at the same spacing
with the same rule: the axis depth of each, and where the box's absorbed energy went (the 300 K boundary layers,
which the depth reduction keeps six diffusion lengths below the removal front, so what they take is taken by the
sides; the column's share, into the same bottom, says how little of it is the bottom's). Prints a Markdown
table (docs/solver.md, "The prediction") and writes it as CSV with --csv.

    python scripts/side_wall_energy.py [--csv out.csv]
"""

from __future__ import annotations

import argparse
import warnings

import pandas as pd

from sphablate.errors import SphablateWarning
from sphablate.scene import Scene
from sphablate.solver import simulate

SCENES = [(515, 10, 35.0), (515, 10, 7.5), (532, 10, 21.1), (1064, 35, 46.5), (1064, 35, 17.4), (1064, 0.5, 20.0)]
BOX = {"dimension": 3, "size_um": [4.8, 4.8, 10.4], "spacing_um": 0.2, "boundary_layers": 2}


def measure(wavelength, pulse, fluence) -> dict:
    base = Scene.from_dict({"laser": {"wavelength_nm": wavelength, "pulse_duration_ns": pulse,
                                      "fluence_J_cm2": fluence},
                            "numerics": {"phase_explosion_front": "particle", "max_time_step_s": 5e-11}})
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SphablateWarning)
        box = simulate(base.with_updates({"domain": BOX}))
        column = simulate(base.with_updates({"domain": {"dimension": 1, "size_um": [10.4]}}))
    absorbed = float(box["absorbed_energy"])
    return {"laser": f"{wavelength} nm, {pulse:g} ns, {fluence:g} J/cm2",
            "box depth (um)": float(box["ablation_depth"]) * 1e6,
            "column depth (um)": float(column["ablation_depth"]) * 1e6,
            "box / column": float(box["ablation_depth"]) / max(float(column["ablation_depth"]), 1e-30),
            "box: absorbed into the 300 K layers (%)": 100 * float(box["boundary_sink_energy"]) / absorbed,
            "column: into its 300 K bottom (%)": 100 * float(column["boundary_sink_energy"])
            / float(column["absorbed_energy"]),
            "box reduction": box.attrs["reduction"]}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--csv", help="also write the table as CSV")
    args = parser.parse_args(argv)
    table = pd.DataFrame([measure(*scene) for scene in SCENES])
    shown = table.drop(columns=["box reduction"])
    print("| " + " | ".join(shown.columns) + " |")
    print("|" + " --- |" * len(shown.columns))
    for row in shown.itertuples(index=False):
        print("| " + " | ".join(v if isinstance(v, str) else f"{v:.3g}" for v in row) + " |")
    if args.csv:
        table.to_csv(args.csv, index=False)


if __name__ == "__main__":
    main()
