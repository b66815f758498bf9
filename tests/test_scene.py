"""Scene format: defaults, YAML round trip, validation rules, updates, derived values."""

import math

import pytest
import yaml

from sphablate.scene import Scene, SceneError, load_yaml


@pytest.fixture(scope="module")
def defaults():
    return Scene.defaults()


def rejects(updates, *fragments):
    """Assert that the default scene with ``updates`` is refused with all ``fragments`` in the message."""
    with pytest.raises(SceneError) as info:
        Scene.from_dict({}).with_updates(updates)
    message = str(info.value)
    for fragment in fragments:
        assert fragment in message, f"{fragment!r} not in {message!r}"
    return info.value


# --- defaults and YAML ---------------------------------------------------------------------


def test_defaults_values(defaults):
    assert defaults.get("material") == "aluminium"
    assert defaults.get("laser.fluence_J_cm2") == 7.5
    assert defaults.get("domain.size_um") == [4.8, 4.8, 10.4]
    assert defaults.get("numerics.end_time_ns") is None
    assert defaults.get("output.snapshot_times_ns") == []


def test_to_yaml_round_trips(defaults, tmp_path):
    path = tmp_path / "scene.yaml"
    path.write_text(defaults.to_yaml())
    assert Scene.from_yaml(path) == defaults
    changed = defaults.with_updates({"laser.fluence_J_cm2": 12.9, "numerics.end_time_ns": 20,
                                     "material_parameters": {"critical_temperature_K": 7500}})
    path.write_text(changed.to_yaml())
    assert Scene.from_yaml(path) == changed != defaults


def test_to_yaml_comments_every_key(defaults):
    lines = [line for line in defaults.to_yaml().splitlines() if not line.startswith("#")]
    leaves = [line for line in lines if not line.rstrip().endswith(":")]
    assert all("  # " in line for line in leaves)
    assert any(line.startswith("  fluence_J_cm2: 7.5 ") and "J/cm2" in line for line in leaves)


def test_data_is_plain_and_a_copy(defaults):
    data = defaults.data
    data["laser"]["fluence_J_cm2"] = 99.0
    assert defaults.get("laser.fluence_J_cm2") == 7.5
    assert yaml.safe_load(yaml.safe_dump(defaults.data)) == defaults.data


def test_partial_dict_merges_over_defaults(defaults):
    scene = Scene.from_dict({"laser": {"wavelength_nm": 1064}})
    assert scene.get("laser.wavelength_nm") == 1064
    assert scene.get("laser.fluence_J_cm2") == defaults.get("laser.fluence_J_cm2")


def test_int_accepted_for_float(defaults):
    assert defaults.with_updates({"laser.fluence_J_cm2": 8}).get("laser.fluence_J_cm2") == 8.0


def test_exponent_floats_are_numbers(tmp_path):
    assert load_yaml("1e-12") == 1e-12
    path = tmp_path / "scene.yaml"
    path.write_text("numerics:\n  max_time_step_s: 1e-12\n")
    assert Scene.from_yaml(path).get("numerics.max_time_step_s") == 1e-12


@pytest.mark.parametrize("text", ["laser: [1, 2\n", "- 1\n- 2\n", ""])
def test_bad_yaml_file_names_the_file(tmp_path, text):
    path = tmp_path / "broken.yaml"
    path.write_text(text)
    with pytest.raises(SceneError, match="broken.yaml"):
        Scene.from_yaml(path)


def test_missing_file(tmp_path):
    with pytest.raises(FileNotFoundError):
        Scene.from_yaml(tmp_path / "absent.yaml")


# --- with_updates and get --------------------------------------------------------------


def test_with_updates_dotted_and_nested(defaults):
    scene = defaults.with_updates({"laser.fluence_J_cm2": 12.9,
                                   "laser": {"wavelength_nm": 1064},
                                   "physics": {"evaporation": False}})
    assert scene.get("laser.fluence_J_cm2") == 12.9
    assert scene.get("laser.wavelength_nm") == 1064
    assert scene.get("laser.pulse_duration_ns") == 10  # untouched sibling
    assert scene.get("physics.evaporation") is False
    assert defaults.get("laser.fluence_J_cm2") == 7.5  # original unchanged


def test_with_updates_validates(defaults):
    with pytest.raises(SceneError, match="laser.fluence_J_cm2"):
        defaults.with_updates({"laser": {"fluence_J_cm2": -1}})


def test_get_unknown_key(defaults):
    with pytest.raises(KeyError):
        defaults.get("laser.nope")


def test_equality(defaults):
    assert Scene.from_dict({}) == defaults
    assert defaults.with_updates({"laser.fluence_J_cm2": 1}) != defaults
    assert defaults != defaults.data


# --- validation --------------------------------------------------------------------------


@pytest.mark.parametrize("updates, fragments", [
    ({"laser.fluence_J_cm2": -1}, ["laser.fluence_J_cm2 = -1: must be >= 0 and <= 10000 (J/cm2)"]),
    ({"laser.wavelength_nm": 150}, ["laser.wavelength_nm = 150", ">= 200", "<= 2000"]),
    ({"laser.wavelength_nm": 2500}, ["laser.wavelength_nm = 2500", "<= 2000"]),
    ({"laser.pulse_duration_ns": 0}, ["laser.pulse_duration_ns = 0", "> 0 and <= 1e+06 (ns)"]),
    ({"laser.temporal_profile": "gauss"}, ["laser.temporal_profile = \"gauss\"", "zhong2024"]),
    ({"laser.spatial_profile": "airy"}, ["laser.spatial_profile = \"airy\"", "flat", "gaussian", "top_hat"]),
    ({"laser.solid_reflectivity": 1.0}, ["laser.solid_reflectivity = 1.0", "< 1"]),
    ({"laser.solid_reflectivity": -0.1}, ["laser.solid_reflectivity = -0.1", ">= 0"]),
    ({"domain.dimension": 4}, ["domain.dimension = 4", "one of 1, 2, 3"]),
    ({"domain.spacing_um": 0}, ["domain.spacing_um = 0", "> 0 (um)"]),
    ({"domain.boundary_layers": -1}, ["domain.boundary_layers = -1", ">= 0"]),
    ({"domain.boundary_layers": 1.5}, ["domain.boundary_layers = 1.5", "an integer"]),
    ({"domain.smoothing_length_ratio": 1.0}, ["domain.smoothing_length_ratio = 1.0", "> 1"]),
    ({"domain.smoothing_length_ratio": 2.6}, ["domain.smoothing_length_ratio = 2.6", "<= 2.5"]),
    ({"physics.density_in_conduction": "mass"}, ["physics.density_in_conduction = \"mass\"",
                                                 "temperature", "lattice"]),
    ({"numerics.max_time_step_s": 0}, ["numerics.max_time_step_s = 0", "> 0 (s)"]),
    ({"numerics.max_temperature_change_K": -5}, ["numerics.max_temperature_change_K = -5"]),
    ({"numerics.max_mass_loss_fraction": 1.5}, ["numerics.max_mass_loss_fraction = 1.5", "<= 1"]),
    ({"numerics.max_mass_loss_fraction": 0}, ["numerics.max_mass_loss_fraction = 0", "> 0"]),
    ({"numerics.end_time_ns": 0}, ["numerics.end_time_ns = 0", "> 0 (ns)"]),
    ({"numerics.surface_detection": "sph"}, ["numerics.surface_detection = \"sph\"", "voxel"]),
    ({"output.probe_depths_um": [-0.2]}, ["output.probe_depths_um = [-0.2]", ">= 0"]),
    ({"output.snapshot_times_ns": [-1]}, ["output.snapshot_times_ns = [-1]", ">= 0"]),
    ({"output.history_interval_ns": 0}, ["output.history_interval_ns = 0", "> 0"]),
])
def test_out_of_range(updates, fragments):
    rejects(updates, *fragments)


@pytest.mark.parametrize("updates, fragments", [
    ({"laser.fluence_J_cm2": True}, ["laser.fluence_J_cm2 = true", "a number"]),
    ({"laser.fluence_J_cm2": "7.5"}, ["laser.fluence_J_cm2 = \"7.5\"", "a number"]),
    ({"laser.fluence_J_cm2": float("nan")}, ["laser.fluence_J_cm2", "a number"]),
    ({"domain.dimension": True}, ["domain.dimension = true", "one of 1, 2, 3"]),
    ({"domain.boundary_layers": False}, ["domain.boundary_layers = false", "an integer"]),
    ({"physics.evaporation": "yes"}, ["physics.evaporation = \"yes\"", "true or false"]),
    ({"physics.heat_loss": 1}, ["physics.heat_loss = 1", "true or false"]),
    ({"domain.size_um": "4.8"}, ["domain.size_um = \"4.8\"", "list of numbers"]),
    ({"output.probe_depths_um": 0.2}, ["output.probe_depths_um = 0.2", "list of numbers"]),
    ({"material": 3}, ["material = 3", "string"]),
    ({"material_parameters": [1]}, ["material_parameters = [1]", "mapping"]),
    ({"laser": 5}, ["laser = 5", "mapping"]),
])
def test_wrong_type(updates, fragments):
    rejects(updates, *fragments)


def test_unknown_key_suggests_spelling():
    rejects({"laser.fluense_J_cm2": 12.9},
            "laser.fluense_J_cm2 = 12.9", "unknown key", "did you mean laser.fluence_J_cm2?")
    rejects({"phisics": {}}, "phisics", "did you mean physics?")


def test_unknown_key_without_close_match_lists_allowed():
    rejects({"numerics.zzz": 1}, "numerics.zzz = 1", "unknown key", "numerics.end_time_ns")


def test_all_errors_reported_together():
    error = rejects({"laser.fluence_J_cm2": -1, "domain.spacing_um": -0.2, "output.bogus": 1},
                    "laser.fluence_J_cm2", "domain.spacing_um", "output.bogus")
    assert len(error.errors) == 3
    assert str(error).count("\n") == 2


@pytest.mark.parametrize("dimension, size, axes", [
    (1, [4.8, 10.4], "a 1D scene takes size_um: [depth]"),
    (2, [10.4], "a 2D scene takes size_um: [x, depth]"),
    (3, [4.8, 10.4], "a 3D scene takes size_um: [x, y, depth]"),
])
def test_size_length_must_match_dimension(dimension, size, axes):
    rejects({"domain.dimension": dimension, "domain.size_um": size}, "domain.size_um", axes)


def test_spacing_larger_than_box_side():
    rejects({"domain.spacing_um": 6.0}, "domain.spacing_um = 6.0", "4.8 um")


def test_size_not_multiple_of_spacing():
    rejects({"domain.size_um": [4.8, 4.8, 10.3]}, "domain.size_um = [4.8, 4.8, 10.3]",
            "multiple of domain.spacing_um", "10.3")


def test_size_multiple_within_tolerance():
    scene = Scene.from_dict({"domain": {"size_um": [0.6, 0.6, 0.9], "spacing_um": 0.1,
                                        "boundary_layers": 1},
                             "output": {"probe_depths_um": [0.0]}})
    assert scene.lattice_shape == (6, 6, 9)


@pytest.mark.parametrize("dimension, size, layers, ok", [
    (3, [1.0, 1.0, 10.4], 2, True),    # 5 - 4 = 1 lateral interior particle
    (3, [0.8, 4.8, 10.4], 2, False),   # 4 - 4 = 0
    (2, [0.8, 10.4], 2, False),
    (1, [0.6], 2, True),               # depth 3 - 2 = 1
    (1, [0.4], 2, False),              # depth 2 - 2 = 0
])
def test_interior_particles_after_boundary_layers(dimension, size, layers, ok):
    updates = {"domain": {"dimension": dimension, "size_um": size, "boundary_layers": layers},
               "output.probe_depths_um": [0.0]}
    if ok:
        Scene.from_dict({}).with_updates(updates)
    else:
        rejects(updates, f"domain.boundary_layers = {layers}", "no interior particle")


def test_probe_depth_beyond_box():
    rejects({"output.probe_depths_um": [0.0, 10.4]}, "output.probe_depths_um", "10.4", "< the box depth")


def test_snapshot_after_end_time():
    # the end of the pulse's window: 10 ns as the window (the default), or a 10 ns FWHM's 22.35 ns window
    rejects({"output.snapshot_times_ns": [5, 12]}, "output.snapshot_times_ns", "<= the end time 10 ns")
    rejects({"laser.pulse_duration_definition": "fwhm", "output.snapshot_times_ns": [5, 30]},
            "output.snapshot_times_ns", "<= the end time 22.3478 ns")
    scene = Scene.from_dict({"numerics": {"end_time_ns": 20}, "output": {"snapshot_times_ns": [12]}})
    assert scene.get("output.snapshot_times_ns") == [12.0]


def test_unknown_material():
    rejects({"material": "unobtainium"}, "material", "unobtainium")


def test_bad_material_parameter():
    rejects({"material_parameters": {"critical_temperture_K": 7500}},
            "material_parameters", "critical_temperture_K")


def test_good_material_parameter(defaults):
    scene = defaults.with_updates({"material_parameters": {"critical_temperature_K": 7500}})
    assert scene.get("material_parameters") == {"critical_temperature_K": 7500}


def test_not_a_mapping():
    with pytest.raises(SceneError, match="mapping"):
        Scene.from_dict([1, 2])


# --- derived values ----------------------------------------------------------------------


@pytest.mark.parametrize("domain, shape", [
    ({}, (24, 24, 52)),
    ({"dimension": 2, "size_um": [4.8, 10.4]}, (24, 1, 52)),
    ({"dimension": 1, "size_um": [10.4]}, (1, 1, 52)),
    ({"dimension": 3, "size_um": [2.5, 3.0, 4.0], "spacing_um": 0.5}, (5, 6, 8)),
])
def test_lattice_shape(domain, shape):
    assert Scene.from_dict({"domain": domain}).lattice_shape == shape


def test_end_time_and_intervals(defaults):
    from sphablate.physics.pulse_duration import FWHM_PER_WINDOW

    # the default 10 ns is the Eq. 12 window (the paper's reading); as a FWHM the run ends with its window,
    # 10 ns / 0.44747
    assert math.isclose(defaults.end_time_s, 10e-9)
    assert math.isclose(defaults.with_updates({"laser.pulse_duration_definition": "fwhm"}).end_time_s,
                        10e-9 / FWHM_PER_WINDOW)
    assert math.isclose(defaults.history_interval_s, 10e-9 / 500)
    assert math.isclose(defaults.spacing_m, 0.2e-6)
    scene = defaults.with_updates({"numerics.end_time_ns": 30, "output.history_interval_ns": 0.5})
    assert math.isclose(scene.end_time_s, 30e-9)
    assert math.isclose(scene.history_interval_s, 0.5e-9)
    assert math.isclose(defaults.with_updates({"numerics.end_time_ns": 30}).history_interval_s,
                        30e-9 / 500)


@pytest.mark.parametrize("pulse_ns, tolerance, spacing", [(35, 0.02, 0.2), (10, 0.02, 0.1), (0.5, 0.02, 0.025),
                                                          (10, 0.05, 0.2)])
def test_auto_spacing_is_the_coarsest_the_tolerance_allows(pulse_ns, tolerance, spacing):
    from sphablate.scene import AUTO_ERROR_COEFFICIENT

    scene = Scene.from_dict({"laser": {"pulse_duration_ns": pulse_ns}, "domain": {"spacing_um": "auto"},
                             "numerics": {"depth_tolerance": tolerance}})
    resolved, reason = scene.resolved()
    assert resolved.get("domain.spacing_um") == spacing and "spacing auto" in reason
    assert resolved.get("domain.boundary_layers") * spacing == pytest.approx(2 * 0.2)  # the sinks keep 0.4 um
    assert scene.lattice_shape == resolved.lattice_shape
    length_um = float(reason.split("= sqrt(a tau) = ")[1].split(" um")[0])
    assert AUTO_ERROR_COEFFICIENT * spacing / length_um <= tolerance * 1.001  # meets the tolerance ...
    if spacing < 0.4:  # ... and the next coarser spacing would not
        assert AUTO_ERROR_COEFFICIENT * 2 * spacing / length_um > tolerance


def test_auto_spacing_is_recorded_by_the_run():
    from sphablate.solver import simulate

    scene = Scene.from_dict({"laser": {"pulse_duration_ns": 35, "wavelength_nm": 1064, "fluence_J_cm2": 9},
                             "domain": {"dimension": 1, "size_um": [6.0], "spacing_um": "auto"}})
    ds = simulate(scene)
    assert ds.attrs["spacing_um_simulated"] == pytest.approx(0.2)
    assert ds.attrs["spacing_choice"].startswith("spacing auto: 0.2 um")
    assert Scene.from_dict(__import__("yaml").safe_load(ds.attrs["scene"])) == scene  # as given, repeatable


@pytest.mark.parametrize("updates, note", [
    ({"laser": {"repetition_rate_kHz": 10.0}}, "laser.repetition_rate_kHz = 10 kHz is ignored: laser.pulses = 1"),
    ({"physics": {"roughness_spacing_um": 6.67}}, "physics.roughness_spacing_um = 6.67 um is ignored"),
])
def test_a_key_set_but_ignored_is_noted(updates, note):
    assert any(w.startswith(note) for w in Scene.from_dict(updates).scope_warnings())
    assert not any("ignored" in w for w in Scene.defaults().scope_warnings())


# --- typed views -------------------------------------------------------------------------


def test_views_read_every_key_of_their_section(defaults):
    for section in ("laser", "physics", "numerics", "output"):
        for key, value in defaults.data[section].items():
            got = getattr(getattr(defaults, section), key)
            assert (list(got) if isinstance(got, tuple) else got) == value, f"{section}.{key}"


def test_domain_view_is_resolved_never_auto():
    scene = Scene.from_dict({"domain": {"spacing_um": "auto"}})
    resolved = scene.resolved()[0]
    assert scene.get("domain.spacing_um") == "auto"  # as given
    assert scene.domain.spacing_um == resolved.get("domain.spacing_um") != "auto"
    assert scene.domain.boundary_layers == resolved.get("domain.boundary_layers")
    assert scene.spacing_m == pytest.approx(scene.domain.spacing_um * 1e-6)


def test_views_refuse_unknown_names_and_assignment(defaults):
    with pytest.raises(AttributeError, match="did you mean laser.fluence_J_cm2"):
        _ = defaults.laser.fluense_J_cm2
    with pytest.raises(AttributeError, match="with_updates"):
        defaults.laser.fluence_J_cm2 = 1.0
    assert defaults.domain.size_um == (4.8, 4.8, 10.4)  # lists come as tuples: a view cannot be changed


def test_solid_reflectivity_is_the_given_value_else_the_materials(defaults):
    material = defaults.material()
    assert defaults.solid_reflectivity() == pytest.approx(float(material.solid_reflectivity(515e-9)))
    assert defaults.with_updates({"laser.solid_reflectivity": 0.8}).solid_reflectivity() == 0.8


def test_material_carries_overrides_and_physics_switches(defaults):
    scene = defaults.with_updates({"material_parameters": {"critical_temperature_K": 7500},
                                   "physics.dielectric_transition": False})
    material = scene.material()
    assert material.critical_temperature == 7500
    assert not material.params.dielectric_switch
    assert scene.material() is material  # loaded once per scene


def test_no_package_module_indexes_scene_data():
    """Values are read through the views; ``scene.data`` is for writing a scene out."""
    import re
    from pathlib import Path

    import sphablate

    root = Path(sphablate.__file__).parent
    pattern = re.compile(r"\bscene\.data\[")
    offenders = [str(p.relative_to(root)) for p in root.rglob("*.py") if pattern.search(p.read_text())]
    assert offenders == []


# --- JSON Schema -------------------------------------------------------------------------


@pytest.fixture(scope="module")
def validator():
    jsonschema = pytest.importorskip("jsonschema")
    from sphablate.scene import scene_json_schema

    schema = scene_json_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def test_json_schema_accepts_the_defaults_and_the_regression_scenes(validator, defaults):
    from pathlib import Path

    assert list(validator.iter_errors(defaults.data)) == []
    scenes = load_yaml((Path(__file__).parent / "regression" / "scenes.yaml").read_text())
    for name, entry in scenes.items():
        scene = Scene.from_dict(entry)
        assert list(validator.iter_errors(scene.data)) == [], name


@pytest.mark.parametrize("updates", [
    {"laser": {"fluence_J_cm2": -1.0}}, {"laser": {"pulses": 1.5}}, {"laser": {"spatial_profile": "round"}},
    {"physics": {"evaporation": 1}}, {"domain": {"spacing_um": "fine"}}, {"laser": {"fluense_J_cm2": 1.0}},
    {"material": " "}, {"output": {"probe_depths_um": [-0.1]}}, {"numerics": {"max_mass_loss_fraction": 1.5}},
])
def test_json_schema_refuses_what_the_scene_refuses(validator, updates):
    with pytest.raises(SceneError):
        Scene.from_dict(updates)
    assert list(validator.iter_errors(updates)) != []
