"""The regression net: run the scenes of tests/regression/scenes.yaml and compare with reference.csv.

    python scripts/regression_reference.py            # run, compare, print the differences (exit 1 if any)
    python scripts/regression_reference.py --update   # run, print old and new side by side, rewrite reference.csv
    python scripts/regression_reference.py --set numerics.phase_explosion_front=particle
                                                      # compare every scene with one key overridden

tests/test_regression.py runs the same comparison. Regenerate the reference only on purpose (a
change that is meant to move results), and quote the printed differences in the change's note.
"""

import argparse
import math
import sys
import warnings
from pathlib import Path

import pandas as pd
import yaml

FOLDER = Path(__file__).resolve().parents[1] / "tests" / "regression"
SCENES, REFERENCE = FOLDER / "scenes.yaml", FOLDER / "reference.csv"
#: summary column -> relative tolerance (the solver is deterministic to round-off; 1e-9 leaves room
#: for a different compiler's instruction order, and catches any change of the physics or numerics)
TOLERANCES = {"ablation_depth_um": 1e-9, "depth_phase_explosion_um": 1e-9, "depth_evaporation_um": 1e-9,
              "peak_surface_temperature_K": 1e-9, "absorbed_energy_J_m2": 1e-9, "n_steps": 0.0}
#: absolute floor of a depth difference [um] (a depth of exactly 0 has no relative tolerance)
DEPTH_FLOOR_UM = 1e-12


def run_cases(names=None, updates=None):
    """One row of summaries per scene (DataFrame indexed by name), each scene with ``updates`` (dotted keys)
    applied."""
    from sphablate.scene import Scene
    from sphablate.solver import simulate

    cases = yaml.safe_load(SCENES.read_text())
    rows = {}
    for name, overrides in cases.items():
        if names and name not in names:
            continue
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ds = simulate(Scene.from_dict(overrides).with_updates(updates or {}))
        rows[name] = {"ablation_depth_um": float(ds["ablation_depth"]) * 1e6,
                      "depth_phase_explosion_um": float(ds["depth_phase_explosion"]) * 1e6,
                      "depth_evaporation_um": float(ds["depth_evaporation"]) * 1e6,
                      "peak_surface_temperature_K": float(ds["peak_surface_temperature"]),
                      "absorbed_energy_J_m2": float(ds["absorbed_energy"]),
                      "n_steps": int(ds.attrs["n_steps"])}
    return pd.DataFrame.from_dict(rows, orient="index")


def differences(new, old):
    """Rows (scene, quantity, reference, new, relative change) that exceed :data:`TOLERANCES`."""
    rows = []
    for name in sorted(set(new.index) | set(old.index)):
        if name not in old.index or name not in new.index:
            rows.append((name, "(scene)", "present" if name in old.index else "absent",
                         "present" if name in new.index else "absent", math.nan))
            continue
        for column, rtol in TOLERANCES.items():
            a, b = float(old.loc[name, column]), float(new.loc[name, column])
            floor = DEPTH_FLOOR_UM if column.endswith("_um") else 0.0
            if abs(b - a) > rtol * max(abs(a), abs(b)) + floor:
                rows.append((name, column, a, b, (b - a) / abs(a) if a else math.inf))
    return pd.DataFrame(rows, columns=["scene", "quantity", "reference", "new", "relative_change"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--update", action="store_true", help="rewrite tests/regression/reference.csv")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="override a scene key in every scene (value read as YAML; repeatable); not with --update")
    args = parser.parse_args()
    if args.set and args.update:
        parser.error("--set compares only: the reference holds the scenes as written")
    updates = {}
    for text in args.set:
        key, sep, value = text.partition("=")
        if not sep:
            parser.error(f"--set {text!r}: expected KEY=VALUE")
        updates[key] = yaml.safe_load(value)
    new = run_cases(updates=updates)
    old = pd.read_csv(REFERENCE, index_col=0) if REFERENCE.exists() else pd.DataFrame(columns=new.columns)
    diff = differences(new, old)
    with pd.option_context("display.width", 200, "display.max_rows", None, "display.float_format", "{:.10g}".format):
        print(diff.to_string(index=False) if len(diff) else "no differences beyond the tolerances")
    if args.update:
        new.to_csv(REFERENCE, float_format="%.17g")
        print(f"wrote {REFERENCE}")
        return 0
    return 1 if len(diff) else 0


if __name__ == "__main__":
    sys.exit(main())
