"""Pulse trains: the cost of the dark time between pulses, implicit (the default) against explicit stepping.

1064 nm, 10 ns, 5 J/cm2 on a 20 um 1D column at 0.1 um, in one process (warm numba cache): one pulse, two pulses at
10 kHz, 100 pulses at 100 kHz (numerics.dark_time_stepping: implicit), and with ``--explicit`` the same trains
stepped explicitly at the heat equation's stability limit (max_time_step_between_pulses_s null), with
``--fully-stepped`` ten pulses at 100 kHz both ways and explicitly at the in-pulse cap of 5e-12 s (~7 min). Prints
one JSON line per case: wall time (the run's solver time), steps, depths. Usage::

    python benchmarks/bench_trains.py [--explicit] [--fully-stepped]

State the machine with the figures. Not a test.
"""

import argparse
import json
import warnings

from sphablate import Scene, simulate
from sphablate.errors import SphablateWarning

COLUMN = {"laser": {"wavelength_nm": 1064, "pulse_duration_ns": 10.0, "fluence_J_cm2": 5.0},
          "domain": {"dimension": 1, "size_um": [20.0], "spacing_um": 0.1}}


def case(pulses, rate_kHz=None, **numerics):
    data = {**COLUMN, "laser": {**COLUMN["laser"], "pulses": pulses, "repetition_rate_kHz": rate_kHz},
            "numerics": dict(numerics)}
    if pulses > 1:
        data["numerics"]["end_time_ns"] = (pulses - 1) / rate_kHz * 1e6 + 10.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SphablateWarning)
        ds = simulate(Scene.from_dict(data))
    row = {"pulses": pulses, "rate_kHz": rate_kHz, **numerics, "wall_time_s": round(ds.attrs["wall_time_s"], 3),
           "steps": int(ds.attrs["n_steps"]), "depth_nm": float(ds["ablation_depth"]) * 1e9,
           "energy_balance_error": float(ds["energy_balance_error"])}
    if pulses > 1:
        row["surface_temperature_before_pulse_K"] = [round(float(t), 3) for t in
                                                     ds["surface_temperature_before_pulse"].values[:3]]
    print(json.dumps(row), flush=True)
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--explicit", action="store_true", help="also the explicit trains at the stability limit")
    parser.add_argument("--fully-stepped", action="store_true", help="also ten pulses fully stepped (~7 min)")
    args = parser.parse_args()
    case(1)  # loads the kernels
    one = case(1)
    two = case(2, 10.0)
    print(json.dumps({"two_pulses_at_10_kHz_over_one": {"steps": round(two["steps"] / one["steps"], 2),
                                                        "time": round(two["wall_time_s"] / one["wall_time_s"], 2)}}))
    case(100, 100.0)
    if args.explicit:
        case(2, 10.0, dark_time_stepping="explicit")
    if args.fully_stepped:
        implicit = case(10, 100.0)
        for cap in (None, 5e-12):
            full = case(10, 100.0, dark_time_stepping="explicit", max_time_step_between_pulses_s=cap)
            print(json.dumps({"ten_pulses_implicit_over_explicit_depth": implicit["depth_nm"] / full["depth_nm"],
                              "explicit_cap_s": cap}))


if __name__ == "__main__":
    main()
