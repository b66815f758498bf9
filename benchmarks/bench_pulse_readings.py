"""The prediction under both readings of a stated pulse duration: the Eq. 12 window (the paper's) and its FWHM (the
dataset cards'), at fluences below and above each laser's phase-explosion onset.

Usage::

    python benchmarks/bench_pulse_readings.py

Prints per scene the converged depth, its discretisation error, the phase-explosion part and the relative change;
the table of docs/solver.md ("The pulse of the experiment"). Not a test.
"""

import time
import warnings

from sphablate.prediction import predict
from sphablate.scene import Scene

#: (wavelength nm, stated duration ns, peak fluence J/cm2)
SCENES = [(515, 10, 15), (515, 10, 30), (532, 10, 15), (1064, 35, 30), (1064, 35, 46.5), (1064, 0.5, 5),
          (1064, 0.5, 10)]


def main():
    warnings.filterwarnings("ignore", message=".*outside.*")
    for wavelength, pulse, fluence in SCENES:
        depths = {}
        for definition in ("window", "fwhm"):
            start = time.perf_counter()
            p = predict(Scene.from_dict({"laser": {"wavelength_nm": wavelength, "pulse_duration_ns": pulse,
                                                   "fluence_J_cm2": fluence,
                                                   "pulse_duration_definition": definition}}))
            depths[definition] = p.depth_um
            print(f"{wavelength} nm, {pulse:g} ns, {fluence:g} J/cm2, {definition}: {p.depth_um:.4f} +/- "
                  f"{p.discretisation_error_um:.4f} um (phase explosion {p.to_dict()['depth_phase_explosion_um']:.4f}"
                  f" um), converged {p.converged} at {p.spacing_um:g} um ({time.perf_counter() - start:.0f} s)",
                  flush=True)
        print(f"    fwhm / window - 1 = {depths['fwhm'] / depths['window'] - 1:+.1%}", flush=True)


if __name__ == "__main__":
    main()
