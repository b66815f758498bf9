"""The run's netCDF: every contract variable, CF attributes, provenance, snapshots."""

import numpy as np
import xarray as xr

from sphablate.io import write_netcdf_atomic
from sphablate.scene import Scene
from sphablate.solver import simulate
from sphablate.solver.lattice import EJECTED

SCALARS = ["ablation_depth", "ablation_depth_mean", "depth_phase_explosion", "depth_evaporation",
           "peak_surface_temperature", "absorbed_energy", "energy_balance_error"]
ON_TIME = ["depth", "surface_temperature", "reflectivity", "intensity"]
SNAPSHOT = ["x", "y", "z", "temperature", "state", "mass_fraction"]
ATTRS = ["scene", "sphablate_version", "git_commit", "n_particles", "n_neighbour_pairs", "n_steps", "wall_time_s",
         "threads", "h_over_dx"]


def _short_pulse_scene():
    return Scene.from_dict({
        "material": "aluminium_zhong2024_calibrated",
        "laser": {"wavelength_nm": 1064.0, "pulse_duration_ns": 0.5, "fluence_J_cm2": 20.0},
        "domain": {"dimension": 2, "size_um": [1.6, 2.4], "spacing_um": 0.2},
        "output": {"snapshot_times_ns": [0.25, 0.5], "probe_depths_um": [0.0, 0.4]},
    })


def test_output_has_the_contract_variables_with_units(tmp_path):
    scene = _short_pulse_scene()
    ds = simulate(scene)
    for name in SCALARS:
        assert ds[name].dims == ()
    for name in ON_TIME:
        assert ds[name].dims == ("time",)
    assert ds["temperature_probe"].dims == ("time", "probe_depth")
    for name in SNAPSHOT:
        assert ds[name].dims == ("snapshot_time", "particle")
    for name in list(ds.data_vars) + list(ds.coords):
        assert ds[name].attrs.get("units") and ds[name].attrs.get("long_name"), name
    for key in ATTRS:
        assert key in ds.attrs, key
    assert Scene.from_dict(__import__("yaml").safe_load(ds.attrs["scene"])) == scene  # the run can be repeated
    path = tmp_path / "run.nc"
    write_netcdf_atomic(ds, path)
    back = xr.load_dataset(path)
    assert float(back["ablation_depth"]) == float(ds["ablation_depth"])
    assert back["ablation_depth"].attrs["units"] == "m"


def test_snapshots_show_ejected_particles_flying_off():
    ds = simulate(_short_pulse_scene())
    last = ds.isel(snapshot_time=-1)
    ejected = last["state"].values == EJECTED
    assert ejected.any()
    z0 = ds.isel(snapshot_time=0)["z"].values
    never_moved = (ds.isel(snapshot_time=0)["state"].values != EJECTED) & ejected
    assert np.all(last["z"].values[never_moved] > z0[never_moved])  # in flight, moving up
    mass = last["mass_fraction"].values[ejected]
    assert np.all((mass > 0.9) & (mass <= 1.0))  # ejected whole, less what evaporated before
    first = ds.isel(snapshot_time=0)
    assert (first["state"].values == EJECTED).sum() <= ejected.sum()
