"""Surface roughness (physics.surface_roughness_um): the V-groove double-reflection fraction, the smooth
limit, and the scene's checks of the profile."""

import math

import numpy as np
import pytest

from sphablate.physics import roughness
from sphablate.scene import SceneError
from sphablate.solver import simulate


def _ray_trace_double_fraction(theta_deg, rays=20001):
    """Normal rays on the right facet of a V-groove of slope theta, traced to the facing facet: the
    fraction that meets it below the rim (an independent check of 4 sin^2 theta - 1)."""
    t = math.radians(theta_deg)
    L = 1.0
    x = (np.arange(rays) + 0.5) / rays * L
    start = np.stack([x, x * math.tan(t)], axis=1)
    d = np.array([-math.sin(2 * t), math.cos(2 * t)])  # direction after the first reflection
    # the left facet: y = -X tan(theta), -L <= X <= 0; solve start + s d on it
    denom = d[1] + d[0] * math.tan(t)
    s = -(start[:, 1] + start[:, 0] * math.tan(t)) / denom
    X = start[:, 0] + s * d[0]
    hit = (s > 0) & (X >= -L) & (X <= 0)
    return hit.mean()


@pytest.mark.parametrize("theta", [10.0, 29.0, 31.0, 35.0, 40.0, 44.9])
def test_double_reflection_fraction_matches_a_ray_trace(theta):
    assert roughness.double_reflection_fraction(theta) == pytest.approx(_ray_trace_double_fraction(theta), abs=2e-4)


def test_effective_reflectivity_limits():
    R = 0.9
    assert roughness.rough_reflectivity(R, 0.0) == R
    assert roughness.rough_reflectivity(R, 1.0) == pytest.approx(R * R)
    assert roughness.facet_slope_deg(0.7, 5.6) == pytest.approx(45.0)
    with pytest.raises(ValueError, match="0-45 degrees"):
        roughness.double_reflection_fraction(50.0)


def _scene(make_scene, **physics):
    return make_scene(laser={"wavelength_nm": 1064, "pulse_duration_ns": 35, "fluence_J_cm2": 12.0},
                      domain={"dimension": 1, "size_um": [6.0], "spacing_um": 0.2}, physics=physics)


def test_shallow_roughness_changes_nothing_and_steep_raises_the_depth(make_scene):
    """Facets below 30 degrees reflect each ray once (identical run); 45-degree facets absorb 1 - R^2."""
    smooth = simulate(_scene(make_scene))
    shallow = simulate(_scene(make_scene, surface_roughness_um=0.5, roughness_spacing_um=8.0))  # 26.6 deg
    steep = simulate(_scene(make_scene, surface_roughness_um=0.7))
    np.testing.assert_array_equal(shallow["surface_temperature"].values, smooth["surface_temperature"].values)
    R0 = float(smooth["reflectivity"][0])
    assert float(steep["reflectivity"][0]) == pytest.approx(R0 * R0)
    assert float(steep["ablation_depth"]) > float(smooth["ablation_depth"])
    assert abs(float(steep["energy_balance_error"])) < 1e-10


@pytest.mark.parametrize("physics, field", [
    ({"surface_roughness_um": -0.1}, "physics.surface_roughness_um"),
    ({"surface_roughness_um": 0.7, "roughness_spacing_um": 2.0}, "physics.roughness_spacing_um"),
    ({"roughness_spacing_um": 0.0}, "physics.roughness_spacing_um"),
])
def test_bad_roughness_is_refused_naming_the_field(make_scene, physics, field):
    with pytest.raises(SceneError, match=field.replace(".", r"\.")):
        _scene(make_scene, **physics)


def test_roughness_finer_than_the_wavelength_is_warned(make_scene):
    """Geometric optics needs asperities larger than the wavelength: RSm < 2 lambda is flagged."""
    fine = _scene(make_scene, surface_roughness_um=0.1)  # RSm = 8 Ra = 0.8 um < 2 x 1.064 um
    assert any("geometric optics" in note for note in fine.scope_warnings())
    assert not any("geometric optics" in note for note in _scene(make_scene, surface_roughness_um=0.7).scope_warnings())
