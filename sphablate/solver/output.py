"""The self-describing result of one run: an xarray Dataset with CF-style attributes.

Every variable, its dimensions, units, long name and when it is there, is declared in :data:`VARIABLES` (and the
energy audit's terms in :data:`AUDIT_TERMS`). Scalars: ablation_depth (beam axis), ablation_depth_mean
(irradiated area), depth_phase_explosion (by mass), depth_evaporation, depth_phase_explosion_layers (whole ejected
layers), peak_surface_temperature, the audit terms, energy_balance_error. On ``time``: depth, surface_temperature,
reflectivity, intensity; temperature_probe on (time, probe_depth). With plume shielding: plume_transmission,
plume_temperature and plume_vapour_share on ``time``, shielding_onset_time and shielding_onset_intensity. On
(snapshot_time, particle) when snapshots were asked for: x, y, z, temperature, state, mass_fraction. For a pulse
train, on ``pulse``. Attributes: the full scene (YAML), package version, git commit, lattice and run statistics.

The energy audit [J m-2 of irradiated area] closes as

    absorbed - surface_loss - evaporation_latent
        = enthalpy_change + evaporation_sensible + ejected_enthalpy + boundary_sink

and ``energy_balance_error`` is (left - right) / absorbed. The light splits as
incident = reflected + plume absorbed + absorbed (the plume term 0 without shielding).
"""

import numpy as np
import xarray as xr

from ..io import provenance_attrs
from .diagnostics import HISTORY_FIELDS
from .lattice import ACTIVE, BOUNDARY, EJECTED, EVAPORATED


def _var(dims, values, units, long_name, **extra):
    return xr.Variable(dims, np.asarray(values), {"units": units, "long_name": long_name, **extra})


#: Every variable of a run's Dataset: name -> (dimensions, units, long name, when it is there: always, with
#: ``physics.plume_shielding``, with snapshots (``output.snapshot_times_ns``), for a pulse train
#: (``laser.pulses`` > 1)). The energy audit's terms are in :data:`AUDIT_TERMS`; a crater's in
#: :mod:`.crater`.
VARIABLES = {
    "ablation_depth": ((), "m", "ablation depth on the beam axis at the end of the run", "always"),
    "ablation_depth_mean": ((), "m", "ablation depth averaged over the irradiated area", "always"),
    "depth_phase_explosion": ((), "m", "part of the axis depth removed by phase explosion (the mass the ejected "
                                       "particles still had)", "always"),
    "depth_evaporation": ((), "m", "part of the axis depth removed by evaporation", "always"),
    "depth_phase_explosion_layers": ((), "m", "spacing times the number of particles ejected on the axis (the "
                                              "paper's count of whole layers)", "always"),
    "peak_surface_temperature": ((), "K", "highest surface temperature on the beam axis (every step)", "always"),
    "energy_balance_error": ((), "1", "relative error of the energy audit", "always"),
    "depth": (("time",), "m", "ablation depth on the beam axis", "always"),
    "surface_temperature": (("time",), "K", "temperature of the surface particle on the beam axis", "always"),
    "reflectivity": (("time",), "1", "reflectivity of the surface particle on the beam axis", "always"),
    "intensity": (("time",), "W m-2", "incident laser intensity (before reflection)", "always"),
    "temperature_probe": (("time", "probe_depth"), "K", "temperature on the beam axis at a fixed initial depth",
                          "always"),
    "plume_transmission": (("time",), "1", "transmission of the plume above the surface on the beam axis, exp(-tau) "
                                           "of its vapour and droplets", "plume_shielding"),
    "plume_temperature": (("time",), "K", "temperature of the vapour above the surface on the beam axis (0 while "
                                          "there is none)", "plume_shielding"),
    "plume_vapour_share": (("time",), "1", "the vapour's part of the optical depth of the plume on the beam axis, "
                                           "tau_v / tau (the rest: droplets)", "plume_shielding"),
    "shielding_onset_time": ((), "s", "time shielding begins: the first history time the transmission on the beam "
                                      "axis is below {onset:g} (NaN: never)", "plume_shielding"),
    "shielding_onset_intensity": ((), "W m-2", "incident intensity when shielding begins: the first history time "
                                               "the transmission on the beam axis is below {onset:g} (NaN: never)",
                                  "plume_shielding"),
    "x": (("snapshot_time", "particle"), "m", "particle x position", "snapshots"),
    "y": (("snapshot_time", "particle"), "m", "particle y position", "snapshots"),
    "z": (("snapshot_time", "particle"), "m", "particle z position (0 at the initial surface, up is positive)",
          "snapshots"),
    "temperature": (("snapshot_time", "particle"), "K", "particle temperature", "snapshots"),
    "mass_fraction": (("snapshot_time", "particle"), "1", "remaining mass over initial mass", "snapshots"),
    "state": (("snapshot_time", "particle"), "1", "particle state", "snapshots"),
    "depth_after_pulse": (("pulse",), "m", "ablation depth on the beam axis at the end of the pulse", "train"),
    "depth_per_pulse": (("pulse",), "m", "depth removed on the beam axis by the pulse", "train"),
    "surface_temperature_before_pulse": (("pulse",), "K", "temperature of the axis surface when the pulse starts",
                                         "train"),
    "mean_depth_per_pulse": ((), "m", "axis depth after the last pulse over the number of pulses", "train"),
}
#: the energy audit's terms [J m-2 of irradiated area] (:func:`energy_audit`), each a scalar of every run
AUDIT_TERMS = ("incident_energy", "reflected_energy", "plume_absorbed_energy", "absorbed_energy",
               "surface_loss_energy", "evaporation_latent_energy", "evaporation_sensible_energy", "ejected_enthalpy",
               "boundary_sink_energy", "enthalpy_change")


def _declared(name, values, **extra):
    """The variable ``name`` of :data:`VARIABLES` holding ``values`` (``extra``: more attributes, and the values of
    the placeholders in its long name)."""
    dims, units, long_name, _ = VARIABLES[name]
    fields = {key: extra.pop(key) for key in list(extra) if "{" + key in long_name}
    return _var(dims, values, units, long_name.format(**fields), **extra)


def balance_sides(terms):
    """(absorbed - surface loss - evaporation latent, enthalpy change + evaporated sensible + ejected + sink)
    of audit terms by name (floats, or a run's Dataset)."""
    left = terms["absorbed_energy"] - terms["surface_loss_energy"] - terms["evaporation_latent_energy"]
    right = (terms["enthalpy_change"] + terms["evaporation_sensible_energy"] + terms["ejected_enthalpy"]
             + terms["boundary_sink_energy"])
    return left, right


def energy_audit(run):
    """The audit terms [J m-2 of irradiated area] and the relative balance error."""
    area = run.lattice.irradiated_columns.size * run.lattice.column_area
    a = run.audit
    terms = dict(zip(AUDIT_TERMS, (a.incident / area, a.reflected / area, a.plume / area, a.absorbed / area,
                                   a.loss / area, a.evaporation_latent / area, a.evaporation_sensible / area,
                                   a.ejected / area, a.sink / area, run.enthalpy_inventory() / area)))
    left, right = balance_sides(terms)
    scale = max(abs(terms["absorbed_energy"]), abs(left), abs(right), 1e-300)
    return terms, (left - right) / scale


#: the axis plume's transmission below which shielding counts as begun [1]
SHIELDING_ONSET_TRANSMISSION = 0.99


def shielding_variables(hist_t, history):
    """The axis plume's transmission, vapour temperature and vapour share on ``time``, and when shielding begins:
    the first history time its transmission is below SHIELDING_ONSET_TRANSMISSION, and the incident intensity
    then (NaN if never)."""
    Tr = np.asarray(history["plume_transmission"])
    below = np.flatnonzero(Tr < SHIELDING_ONSET_TRANSMISSION)
    first = below[0] if below.size else None
    onset_t = np.nan if first is None else hist_t[first]
    onset_I = np.nan if first is None else history["intensity"][first]
    onset = SHIELDING_ONSET_TRANSMISSION
    return {
        "plume_transmission": _declared("plume_transmission", Tr),
        "plume_temperature": _declared("plume_temperature", history["plume_temperature"]),
        "plume_vapour_share": _declared("plume_vapour_share", history["plume_vapour_share"]),
        "shielding_onset_time": _declared("shielding_onset_time", onset_t, onset=onset),
        "shielding_onset_intensity": _declared("shielding_onset_intensity", onset_I, onset=onset),
    }


def build_dataset(run, history, probes, snap_t, snapshots, provenance):
    """Assemble the Dataset of a finished :class:`~sphablate.solver.run.Run` from its ``history`` (rows of
    :func:`.diagnostics.history_row`), probe depths [m], snapshot times [s] and snapshots."""
    named = dict(zip(HISTORY_FIELDS, history.T))
    hist_t = named["time"]
    total, pe, evap, pe_layers = run.column_depths()
    mean_total = run.column_depths(run.lattice.irradiated_columns)[0]
    terms, error = energy_audit(run)
    values = {
        "ablation_depth": total.mean(), "ablation_depth_mean": mean_total.mean(), "depth_phase_explosion": pe.mean(),
        "depth_evaporation": evap.mean(), "depth_phase_explosion_layers": pe_layers.mean(),
        "peak_surface_temperature": run.peak_surface_temperature(), "energy_balance_error": error,
        "depth": named["depth"], "surface_temperature": named["surface_temperature"],
        "reflectivity": named["reflectivity"], "intensity": named["intensity"],
        "temperature_probe": history[:, len(HISTORY_FIELDS):],
    }
    data = {name: _declared(name, value) for name, value in values.items()}
    for name, value in terms.items():
        data[name] = _var((), value, "J m-2", name.replace("_", " ") + " per irradiated area (energy audit)")
    if run.cfg.plume_shielding:
        data.update(shielding_variables(hist_t, named))
    coords = {
        # elapsed time since the pulse starts: no CF standard_name/axis, which would demand a reference date
        "time": _var(("time",), hist_t, "s", "simulated time since the start of the pulse: the end of the first "
                     "step at or after each history time (output.history_interval_ns), so recording does not "
                     "shorten a step; snapshot times and the end exactly"),
        "probe_depth": _var(("probe_depth",), probes, "m", "initial depth below the surface", axis="Z",
                            positive="down"),
    }
    if snapshots:
        coords["snapshot_time"] = _var(("snapshot_time",), snap_t, "s",
                                       "time of the particle snapshot since the start of the pulse")
        coords["particle"] = _var(("particle",), np.arange(run.lattice.n_particles, dtype=np.int32), "1",
                                  "particle number")
        for name in ("x", "y", "z", "temperature", "mass_fraction"):
            data[name] = _declared(name, np.stack([s[name] for s in snapshots]))
        data["state"] = _declared("state", np.stack([s["state"] for s in snapshots]).astype(np.int8),
                                  flag_values=np.array([ACTIVE, BOUNDARY, EJECTED, EVAPORATED], np.int8),
                                  flag_meanings="active boundary ejected evaporated")
    lat = run.lattice
    attrs = {
        "title": "sphablate SPH laser-ablation run",
        "scene": run.requested_scene.to_yaml(),
        "spacing_um_simulated": run.lattice.spacing * 1e6,
        "spacing_choice": run.spacing_choice or "given (domain.spacing_um)",
        "material": run.material.name,
        "critical_temperature_K": run.material.critical_temperature,
        "solid_reflectivity": run.solid_reflectivity,
        "n_particles": lat.n_particles,
        "n_neighbour_pairs": lat.n_neighbour_pairs,
        "dimension_simulated": lat.dimension,
        "reduction": run.reduction.summary,
        "n_steps": run.n_steps,
        "n_steps_with_conductance": int(run.clock.conductance_steps),  # steps on which the diffusion limit could bind
        "depth_limited_by_box": int(run.depth_limited_by_box),
        "h_over_dx": lat.h_over_dx,
        "laplacian_moment": lat.laplacian_moment,
        "depth_definition": "initial surface to current surface on the beam axis: spacing per removed particle "
                            "plus spacing x (1 - mass fraction) of the partially evaporated surface particle",
        **provenance_attrs("simulated by sphablate.solver.simulate (the scene is in the attribute 'scene')"),
        **provenance,
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def train_variables(ds, scene):
    """The pulse-train variables on ``pulse``: the axis depth after each pulse (at its end), the depth each
    pulse removed, the axis surface temperature when each pulse starts (the residual heat of the ones
    before; the first starts at 300 K), and the mean depth per pulse. Pulses that end after the run are left out."""
    t = ds["time"].values
    windows = scene.pulse_windows_s

    def at(values, time):  # the history holds each pulse's start and end exactly (run.pulse_marks)
        return float(values[np.argmin(np.abs(t - time))])

    after = np.array([at(ds["depth"].values, end) for _, end in windows])
    before = np.array([at(ds["surface_temperature"].values, start) for start, _ in windows])
    return {
        "pulse": _var(("pulse",), np.arange(1, len(windows) + 1, dtype=np.int32), "1", "pulse number"),
        "depth_after_pulse": _declared("depth_after_pulse", after),
        "depth_per_pulse": _declared("depth_per_pulse", np.diff(after, prepend=0.0)),
        "surface_temperature_before_pulse": _declared("surface_temperature_before_pulse", before),
        "mean_depth_per_pulse": _declared("mean_depth_per_pulse", after[-1] / len(after)),
    }
