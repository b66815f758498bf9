"""The run's netCDF: every contract variable, CF attributes, provenance, snapshots."""

import numpy as np
import pytest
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
        "domain": {"dimension": 2, "size_um": [1.6, 4.0], "spacing_um": 0.2},  # deep enough: not capped by the box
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


def _column(**updates):
    scene = {"laser": {"wavelength_nm": 515, "pulse_duration_ns": 10, "fluence_J_cm2": 7.5},
             "domain": {"dimension": 1, "size_um": [6.0], "spacing_um": 0.2}}
    return Scene.from_dict(scene).with_updates(updates)


def test_any_accepted_output_time_works():
    """Snapshot times off the history grid, repeated, at 0 and at the end: one snapshot per distinct time."""
    ds = simulate(_column(**{"output.snapshot_times_ns": [0.3, 0.3, 0.0, 10.0, 4.1234567]}))
    np.testing.assert_allclose(ds["snapshot_time"].values, [0.0, 0.3e-9, 4.1234567e-9, 10e-9], rtol=1e-15)
    assert ds.sizes["time"] == 501 and ds["time"].values[-1] == 10e-9
    assert ds["temperature_probe"].shape == (501, 5)
    # snapshots are reached exactly; the history records next to them are at their exact times too
    for t in ds["snapshot_time"].values[[0, 1, 3]]:
        assert np.isclose(ds["time"].values, t, rtol=1e-12, atol=0).any(), t
    np.testing.assert_array_equal(np.diff(ds["time"].values) > 0, True)


def test_a_depth_capped_by_the_box_is_flagged_and_warned():
    import pytest

    from sphablate.errors import SphablateWarning

    with pytest.warns(SphablateWarning, match="lower bound set by the box"):
        capped = simulate(_column(**{"laser.fluence_J_cm2": 200.0, "domain.size_um": [4.0]}))
    assert capped.attrs["depth_limited_by_box"] == 1
    assert "lower bound" in capped.attrs["warnings"]
    free = simulate(_column())
    assert free.attrs["depth_limited_by_box"] == 0 and free.attrs["warnings"] == ""


def test_peak_surface_temperature_is_the_maximum_over_every_step():
    """With phase explosion the surface reached 0.91 T_c, whatever the history sampling shows."""
    scene = _column(**{"laser.wavelength_nm": 1064, "laser.pulse_duration_ns": 0.5, "laser.fluence_J_cm2": 10.0,
                       "output.history_interval_ns": 0.1})
    ds = simulate(scene)
    assert float(ds["depth_phase_explosion"]) > 0
    assert float(ds["peak_surface_temperature"]) >= 0.91 * ds.attrs["critical_temperature_K"]
    assert float(ds["peak_surface_temperature"]) >= float(ds["surface_temperature"].max())


def test_recorded_depths_and_probes_follow_their_definitions():
    """The compiled diagnostics against the definitions written out in NumPy: depth = dx per removed
    particle + dx (1 - f) of the surface particle, its phase-explosion part dx sum f of the ejected
    ones; probe temperatures the axis mean of the layer."""
    from sphablate.solver import diagnostics
    from sphablate.solver.lattice import ACTIVE, EVAPORATED

    rng = np.random.default_rng(7)
    nz, n_cols, dx = 12, 5, 0.2e-6
    top = np.array([0, 3, 7, 12, 5])
    state = np.full(n_cols * nz, ACTIVE, dtype=np.int8)
    mfrac = rng.uniform(0.2, 1.0, n_cols * nz)
    for c, t in enumerate(top):
        state[c * nz:c * nz + t] = rng.choice([EJECTED, EVAPORATED], size=t)
    cols = np.array([4, 1, 3], dtype=np.int64)
    total, pe, evap, layers = diagnostics.column_depths(cols, dx, nz, state, mfrac, top)
    for a, c in enumerate(cols):
        s, f = state[c * nz:(c + 1) * nz], mfrac[c * nz:(c + 1) * nz]
        partial = 1.0 - f[top[c]] if top[c] < nz else 0.0
        assert total[a] == pytest.approx(dx * (np.count_nonzero(s != ACTIVE) + partial), rel=1e-14)
        assert pe[a] == pytest.approx(dx * f[s == EJECTED].sum(), rel=1e-14)
        assert evap[a] == pytest.approx(total[a] - pe[a], rel=1e-14)
        assert layers[a] == pytest.approx(dx * np.count_nonzero(s == EJECTED), rel=1e-14)
    T = rng.uniform(300.0, 3000.0, n_cols * nz)
    probe_layers = np.array([0, 4, 11], dtype=np.int64)
    expected = T.reshape(n_cols, nz)[cols][:, probe_layers].mean(axis=0)
    assert np.allclose(diagnostics.probe_temperatures(cols, probe_layers, nz, T), expected, rtol=1e-14, atol=0)


def test_a_complete_write_removes_what_a_killed_write_left(tmp_path):
    """A SIGKILLed writer leaves its <name>.<hex>.part; the next complete write of that file removes it,
    and leaves other files' temporaries alone."""
    path = tmp_path / "out.nc"
    stale = tmp_path / "out.nc.0123abcd.part"
    other = tmp_path / "other.nc.0123abcd.part"
    stale.write_bytes(b"half a file")
    other.write_bytes(b"another writer")
    write_netcdf_atomic(xr.Dataset({"x": ("t", np.arange(3.0))}), path)
    assert path.exists() and not stale.exists() and other.exists()


def test_every_variable_of_a_run_is_declared_with_when_it_is_there():
    """solver.output.VARIABLES names every data variable, its units and long name, and the switch it comes with."""
    from sphablate.solver.output import AUDIT_TERMS, VARIABLES

    def declared(*when):
        return {name for name, (*_, w) in VARIABLES.items() if w in ("always", *when)} | set(AUDIT_TERMS)

    base = {"laser": {"pulse_duration_ns": 0.5, "fluence_J_cm2": 5.0}, "domain": {"dimension": 1, "size_um": [4.0]}}
    plain = simulate(Scene.from_dict(base))
    assert set(plain.data_vars) == declared()
    shielded = simulate(Scene.from_dict(base).with_updates({"physics.plume_shielding": True,
                                                            "output.snapshot_times_ns": [0.5]}))
    assert set(shielded.data_vars) == declared("plume_shielding", "snapshots")
    train = simulate(Scene.from_dict(base).with_updates({"laser.pulses": 2, "laser.repetition_rate_kHz": 1e5}))
    assert set(train.data_vars) == declared("train")
    for ds in (plain, shielded, train):
        for name, variable in ds.data_vars.items():
            if name in VARIABLES:
                assert variable.attrs["units"] == VARIABLES[name][1] and variable.dims == VARIABLES[name][0], name
