"""The runs of one uncertainty job: its design rows at its fluence, each the prediction's column at the spacing the
nominal prediction converged at (:func:`sphablate.prediction.run_study_scene`), into one part file."""

from __future__ import annotations

import json
import math
from collections import Counter

import numpy as np

from .plan import run_scene

#: per-run values of a part file -> (units, long name); depths in um
RUN_OUTPUTS = {
    "ablation_depth": ("um", "ablation depth on the beam axis at the end of the run"),
    "depth_phase_explosion": ("um", "part of the depth removed by phase explosion"),
    "depth_evaporation": ("um", "part of the depth removed by evaporation"),
    "peak_surface_temperature": ("K", "highest surface temperature on the beam axis"),
    "energy_balance_error": ("1", "relative error of the run's energy audit"),
    "depth_limited_by_box": ("1", "1: the removal front reached the bottom of the box"),
    "critical_temperature_K": ("K", "critical temperature of the run's material"),
    "depth_at_pulse_peak": ("um", "ablation depth on the beam axis at the pulse peak (tau / 2; C8)"),
    "time_to_0p7_Tc": ("s", "first time the axis surface reaches 0.7 Tc (NaN: never; C8)"),
    "time_to_0p8_Tc": ("s", "first time the axis surface reaches 0.8 Tc (NaN: never; C8)"),
    "time_to_0p91_Tc": ("s", "first time the axis surface reaches 0.91 Tc (NaN: never; C8)"),
    "time_of_peak_temperature": ("s", "time of the highest axis surface temperature (C8)"),
    "wall_time_s": ("s", "solver wall time of the run"),
}



def c8_observables(run, pulse_window_s: float) -> dict:
    """What the C8 test needs from a run Dataset of a pulse whose Eq. 12 window is ``pulse_window_s`` [s]: the
    depth at the pulse peak (half the window) and when the axis surface first reaches 0.7, 0.8 and 0.91 Tc and its
    peak (NaN: never)."""
    t = run["time"].values
    peak = 0.5 * pulse_window_s
    tc = float(run.attrs["critical_temperature_K"])
    temperature = run["surface_temperature"].values

    def first(level):
        above = np.flatnonzero(temperature >= level * tc)
        return float(t[above[0]]) if len(above) else math.nan

    return {"depth_at_pulse_peak": float(np.interp(peak, t, run["depth"].values)) * 1e6,
            "time_to_0p7_Tc": first(0.7), "time_to_0p8_Tc": first(0.8), "time_to_0p91_Tc": first(0.91),
            "time_of_peak_temperature": float(t[int(np.argmax(temperature))])}


def run_job(params: str, spacings_um, progress=None):
    """Simulate every fluence of a job's design rows; the part Dataset on (sample, fluence).

    ``params`` is the job's :func:`job_params`; ``spacings_um`` the spacing the nominal prediction converged at, per
    fluence (each run: :func:`sphablate.prediction.prediction_scene` of the sample's scene at it);
    ``progress(done, total, text)`` is called after each run, with a warning's text the first time it is raised.
    The solver's warnings (one per run, e.g. an input the scene ignores) are counted into the part's attribute
    ``warnings``, not repeated once per run.
    """
    import warnings

    import xarray as xr

    from sphablate.io import provenance_attrs
    from sphablate.prediction import run_study_scene
    from sphablate.scene import Scene

    spec = json.loads(params)
    shape = (len(spec["samples"]), len(spec["fluences"]))
    values = {name: np.full(shape, np.nan) for name in RUN_OUTPUTS}
    total = shape[0] * shape[1]
    raised: Counter = Counter()   # warning text -> runs that raised it
    for i, (sample, overrides) in enumerate(zip(spec["samples"], spec["overrides"])):
        for k, fluence in enumerate(spec["fluences"]):
            scene = Scene.from_dict(run_scene(spec["scene"], overrides, fluence))
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                run = run_study_scene(scene, "prediction", spacings_um[k])
            texts = list(dict.fromkeys(str(w.message) for w in caught))   # once per run, in order
            new = [text for text in texts if text not in raised]
            raised.update(Counter(texts))
            for name in ("ablation_depth", "depth_phase_explosion", "depth_evaporation"):
                values[name][i, k] = float(run[name]) * 1e6
            for name in ("peak_surface_temperature", "energy_balance_error"):
                values[name][i, k] = float(run[name])
            for name in ("depth_limited_by_box", "wall_time_s", "critical_temperature_K"):
                values[name][i, k] = float(run.attrs[name])
            for name, value in c8_observables(run, scene.pulse_window_s).items():
                values[name][i, k] = value
            if progress:
                progress(i * shape[1] + k + 1, total, f"sample {sample} at {fluence:g} J/cm2: "
                         f"{values['ablation_depth'][i, k]:.4g} um" + "".join(f"; warning: {w}" for w in new))
    data = {name: (("sample", "fluence"), values[name], {"units": u, "long_name": ln})
            for name, (u, ln) in RUN_OUTPUTS.items()}
    coords = {"sample": ("sample", np.asarray(spec["samples"], dtype=np.int32),
                         {"long_name": "design row", "units": "1"}),
              "fluence": ("fluence", np.asarray(spec["fluences"], float),
                          {"units": "J/cm2", "long_name": "laser fluence"})}
    coords["spacing"] = ("fluence", np.asarray(spacings_um, float) * 1e-6,
                         {"units": "m", "long_name": "particle spacing of the runs (the nominal prediction's)"})
    attrs = {"title": f"sphablate uncertainty runs of {spec['condition']}, part {spec['index']}",
             "condition": spec["condition"], "params": params,
             "warnings": "\n".join(f"{n} run(s): {text}" for text, n in raised.items()),
             **provenance_attrs("sphablate.study.uncertainty.run_job")}
    return xr.Dataset(data, coords=coords, attrs=attrs)
