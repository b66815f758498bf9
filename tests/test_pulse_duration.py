"""What a stated pulse duration means (sphablate.physics.pulse_duration): the Eq. 12 window (the paper's reading) or
the profile's FWHM (the dataset cards'), checked on the profile itself and on a run's recorded intensity."""

import math

import numpy as np
import pytest

from sphablate.physics.laser import intensity, peak_intensity
from sphablate.physics.pulse_duration import FWHM_PER_WINDOW, pulse_window_s
from sphablate.scene import Scene
from sphablate.solver import simulate


def _fwhm(t, values):
    """Width [unit of t] at half the maximum of a sampled single-peaked profile (linear interpolation)."""
    half = 0.5 * values.max()
    above = np.flatnonzero(values >= half)
    i, j = above[0], above[-1]
    rise = np.interp(half, [values[i - 1], values[i]], [t[i - 1], t[i]])
    fall = np.interp(half, [values[j + 1], values[j]], [t[j + 1], t[j]])
    return fall - rise


def test_the_profile_is_0p44747_of_its_window_wide_at_half_maximum():
    t = np.linspace(0.0, 1.0, 200_001)  # a window of 1 s
    values = np.array([intensity(x, 1.0, 1.0) for x in t])
    assert _fwhm(t, values) == pytest.approx(FWHM_PER_WINDOW, abs=1e-6)
    assert FWHM_PER_WINDOW == pytest.approx(0.44747, abs=1e-5)


def test_the_readings_give_the_papers_peak_or_the_fwhms():
    # the window: C4's 21.5 GW/cm2 at 0.5 ns / 5 J/cm2; the FWHM: a 2.235x longer window, 0.964 F / FWHM
    assert peak_intensity(5e4, pulse_window_s(0.5, "window")) * 1e-13 == pytest.approx(21.5, rel=2e-3)
    assert peak_intensity(5e4, pulse_window_s(0.5, "fwhm")) * 1e-13 == pytest.approx(0.9640 * 10, rel=1e-3)
    with pytest.raises(ValueError, match="fwhm, window"):
        pulse_window_s(1.0, "gaussian")


@pytest.mark.parametrize("definition", ["window", "fwhm"])
def test_a_run_delivers_the_stated_duration_as_read(definition):
    """The intensity a run records has the stated duration as its window, or as its FWHM; the fluence is the same."""
    scene = Scene.from_dict({"laser": {"wavelength_nm": 1064, "pulse_duration_ns": 2.0, "fluence_J_cm2": 0.5,
                                       "pulse_duration_definition": definition},
                             "domain": {"dimension": 1, "size_um": [4.0]}, "output": {"history_interval_ns": 0.002}})
    run = simulate(scene)
    t, values = run["time"].values, run["intensity"].values
    assert t[-1] == pytest.approx(scene.pulse_window_s)
    assert float(run["incident_energy"]) == pytest.approx(0.5e4, rel=1e-9)
    width_ns = _fwhm(t, values) * 1e9
    if definition == "fwhm":
        assert width_ns == pytest.approx(2.0, rel=2e-3)
    else:
        assert width_ns == pytest.approx(2.0 * FWHM_PER_WINDOW, rel=2e-3)
        assert scene.pulse_window_s == pytest.approx(2e-9)
    assert math.isclose(scene.end_time_s, scene.pulse_window_s)
