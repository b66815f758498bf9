"""The model-form net: the prediction against the continuum reference where the physics changes regime.

For each laser (the five datasets' and 1064 nm / 5 ns, each duration the pulse's FWHM as the cards read it), the
continuum reference's own phase-explosion onset F_pe is
found first (:func:`sphablate.verification.finite_volume.solve_ablation` at twice the cell size, a bisection in
log F to 2 %); the net is
then ten peak fluences: three with evaporation only (0.4, 0.7, 0.9 F_pe), four in the first 30 % above the onset
(1.02, 1.1, 1.2, 1.3 F_pe) and three up to the top of the laser's range or ``--upper`` F_pe (3), the higher.
At each, the prediction (:func:`sphablate.prediction.predict`, the scene's defaults) and the reference at ``--cell-nm``
cells (half of it for a crater shallower than 0.4 um), and whether the prediction is within max(3 %, its
discretisation error, 2 nm) of the reference.

Usage::

    python benchmarks/bench_model_form.py [--lasers 515/10 1064/0.5 ...] [--set KEY=VALUE ...] [--out net.csv]
    python benchmarks/bench_model_form.py --out net.csv --table     # the rows as docs/solver.md's table

Rows are appended to ``--out`` as they finish (a CSV pandas reads); the table of docs/solver.md is its summary.
Run it on an otherwise idle machine and state the machine with the figures. Not a test
(``tests/test_prediction.py`` holds a subset).
"""

import argparse
import csv
import math
import os
import platform
import sys
import time

from sphablate.prediction import ABSOLUTE_TOLERANCE_UM, predict, prediction_scene
from sphablate.scene import Scene
from sphablate.verification.finite_volume import solve_ablation

#: (wavelength nm, pulse duration ns, top of the fluence range J/cm2): the datasets' lasers and 1064 nm / 5 ns
LASERS = {"1064/0.5": (1064, 0.5, 20.0), "532/10": (532, 10, 21.1), "515/10": (515, 10, 35.0),
          "1064/5": (1064, 5, 46.5), "1064/35": (1064, 35, 46.5)}
#: the net's fluences as multiples of the reference's onset (evaporation only, the first 30 % above)
BELOW, ABOVE = (0.4, 0.7, 0.9), (1.02, 1.1, 1.2, 1.3)
#: depths [um] below which the reference is solved again at half the cell (its front moves a cell at a time)
SHALLOW_UM = 0.4
#: the relative agreement the net asks for (or the discretisation error, or ABSOLUTE_TOLERANCE_UM)
RELATIVE = 0.03


def reference(scene, fluence, cell_nm):
    """The continuum reference's result at a peak fluence [J/cm2]."""
    at = scene.with_updates({"laser.fluence_J_cm2": fluence})
    return solve_ablation(prediction_scene(at, 0.2), cell_m=cell_nm * 1e-9)


def reference_onset(scene, cell_nm, top, resolution=0.02, most=400.0):
    """The reference's phase-explosion onset [J/cm2]: the geometric centre of its final bracket, sought from
    [top / 8, top] (top the laser's range), doubled while no phase explosion shows, up to ``most``; NaN above it."""
    def shows(f):
        return reference(scene, f, cell_nm)["depth_phase_explosion"] > 0
    low, high = top / 8, top
    while not shows(high):
        if high >= most:
            return math.nan
        low, high = high, min(most, 2 * high)
    while shows(low):
        low /= 2
    while high / low > 1 + resolution:
        middle = math.sqrt(low * high)
        low, high = (low, middle) if shows(middle) else (middle, high)
    return math.sqrt(low * high)


def net_fluences(onset, top, upper=3.0):
    """The ten fluences of one laser [J/cm2]: the last at the top of its range or ``upper`` times the onset."""
    last = max(top, upper * onset)
    first = ABOVE[-1] * onset
    upper = [first * (last / first) ** (k / 3) for k in (1, 2, 3)]
    return [round(f * onset, 4) for f in BELOW + ABOVE] + [round(f, 4) for f in upper]


def markdown(path):
    """The net's rows (a CSV this script wrote) as the markdown table of docs/solver.md."""
    import pandas as pd

    rows = pd.read_csv(path)
    lines = ["| laser | F (J/cm2) | F / F_pe | reference (um) | its phase explosion (um) | prediction (um) | "
             "error (um) | converged at (um) | difference | within |", "| --- " * 10 + "|"]
    for r in rows.itertuples():
        lines.append(f"| {r.laser} | {r.fluence_J_cm2:g} | {r.fluence_J_cm2 / r.onset_reference_J_cm2:.2f} | "
                     f"{r.reference_depth_um:.4f} | {r.reference_pe_um:.4f} | {r.depth_um:.4f} | "
                     f"{r.discretisation_error_um:.4f} | {r.spacing_um:g}{'' if r.converged else ' (not converged)'} | "
                     f"{r.difference:+.1%} | {'yes' if r.within else 'NO'} |")
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--lasers", nargs="+", default=list(LASERS), choices=list(LASERS))
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="a scene override for the prediction and the reference (e.g. "
                             "numerics.phase_explosion_front=held)")
    parser.add_argument("--cell-nm", type=float, default=8.0,
                        help="the reference's cell size [nm] (halved for a crater shallower than 0.4 um)")
    parser.add_argument("--out", default="model_form_net.csv")
    parser.add_argument("--upper", type=float, default=3.0,
                        help="the last fluence: the top of the laser's range or this many onsets, the higher")
    parser.add_argument("--table", action="store_true", help="print the rows of --out as a markdown table and stop")
    args = parser.parse_args()
    if args.table:
        print(markdown(args.out))
        return
    overrides = {}
    for item in args.set:
        key, _, value = item.partition("=")
        overrides[key] = float(value) if value.replace(".", "", 1).replace("e-", "", 1).isdigit() else value
    fields = ["laser", "fluence_J_cm2", "onset_reference_J_cm2", "reference_cell_nm", "reference_depth_um",
              "reference_pe_um",
              "depth_um", "discretisation_error_um", "converged", "spacing_um", "depths_um", "difference",
              "within", "predict_wall_s", "reference_wall_s", "settings"]
    new = not os.path.exists(args.out)
    print(f"# {platform.processor() or platform.machine()}, python {platform.python_version()}, "
          f"{' '.join(sys.argv[1:])}", flush=True)
    with open(args.out, "a", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=fields)
        if new:
            writer.writeheader()
        for name in args.lasers:
            wavelength, pulse, top = LASERS[name]
            scene = Scene.from_dict({"laser": {"wavelength_nm": wavelength, "pulse_duration_ns": pulse,
                                               "pulse_duration_definition": "fwhm", "fluence_J_cm2": 1.0}})
            scene = scene.with_updates(overrides)
            start = time.perf_counter()
            onset = reference_onset(scene, 2 * args.cell_nm, top)  # the bracket's ends only: coarser cells
            print(f"{name}: reference onset {onset:.4g} J/cm2 ({time.perf_counter() - start:.0f} s)", flush=True)
            for fluence in net_fluences(onset, top, args.upper):
                start = time.perf_counter()
                cell = args.cell_nm
                ref = reference(scene, fluence, cell)
                if ref["depth"] < SHALLOW_UM * 1e-6:  # a shallow crater: the front resolved to a finer cell
                    cell = cell / 2
                    ref = reference(scene, fluence, cell)
                ref_wall = time.perf_counter() - start
                start = time.perf_counter()
                p = predict(scene.with_updates({"laser.fluence_J_cm2": fluence}))
                wall = time.perf_counter() - start
                ref_um = ref["depth"] * 1e6
                gap = p.depth_um - ref_um
                allowed = max(RELATIVE * ref_um, p.discretisation_error_um, ABSOLUTE_TOLERANCE_UM)
                row = dict(laser=name, fluence_J_cm2=fluence, onset_reference_J_cm2=round(onset, 4),
                           reference_cell_nm=cell,
                           reference_depth_um=round(ref_um, 5), reference_pe_um=round(ref["depth_phase_explosion"]
                                                                                       * 1e6, 5),
                           depth_um=round(p.depth_um, 5), discretisation_error_um=round(p.discretisation_error_um, 5),
                           converged=p.converged, spacing_um=p.spacing_um,
                           depths_um=" ".join(f"{d:.4f}" for d in p.depths_um),
                           difference=round(gap / ref_um, 5) if ref_um > 0 else math.nan,
                           within=abs(gap) <= allowed, predict_wall_s=round(wall, 1),
                           reference_wall_s=round(ref_wall, 1),
                           settings=" ".join(args.set))
                writer.writerow(row)
                handle.flush()
                print(" ".join(f"{k}={row[k]}" for k in fields[:14]), flush=True)


if __name__ == "__main__":
    main()
