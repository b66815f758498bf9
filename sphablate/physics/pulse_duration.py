"""What a stated pulse duration means: the FWHM of the Eq. 12 profile, or its window (Zhong et al. 2024, Eq. 12).

Eq. 12, I(t) = I_max x^7 exp(7 (1 - x)) with x = t / t_max on the window 0 <= t <= tau, t_max = tau / 2
(:mod:`sphablate.physics.laser`). A laser's pulse duration is by convention its full width at half maximum. The
profile's half maximum, x^7 exp(7 (1 - x)) = 1/2, lies at x1 = 0.6184 and x2 = 1.5133, so its FWHM is
(x2 - x1) t_max = 0.44747 tau (:data:`FWHM_PER_WINDOW`). The paper took the stated duration as the window: its own
peak intensities (0.5 ns, 5 J/cm2 -> 21.5 GW/cm2; 35 ns, 17.4 J/cm2 -> 1.07 GW/cm2: check value C4) are
2.154 F / tau with tau the stated duration. ``window`` is that reading; ``fwhm`` takes the stated duration as the
profile's FWHM, so the window is the duration / 0.44747 (:func:`pulse_window_s`) and the peak intensity
0.964 F / FWHM.

Plain Python (no numba): the scene reads it when it is validated.
"""

import math

__all__ = ["FWHM_PER_WINDOW", "PULSE_DURATION_DEFINITIONS", "pulse_window_s"]

_ORDER = 7  # the exponent of Eq. 12

#: what ``laser.pulse_duration_ns`` is: the FWHM of the Eq. 12 profile, or its window (the paper's reading)
PULSE_DURATION_DEFINITIONS = ("fwhm", "window")


def _half_maximum(low: float, high: float) -> float:
    """The x in [low, high] with x^7 exp(7 (1 - x)) = 1/2 (bisection to round-off on the log of the profile)."""
    def excess(x):
        return _ORDER * (math.log(x) + 1.0 - x) + math.log(2.0)
    rising = excess(high) > excess(low)
    for _ in range(200):
        middle = 0.5 * (low + high)
        if (excess(middle) > 0.0) == rising:
            high = middle
        else:
            low = middle
    return 0.5 * (low + high)


#: FWHM of the Eq. 12 profile over its window tau (t_max = tau / 2): (x2 - x1) / 2 = 0.44747
FWHM_PER_WINDOW = 0.5 * (_half_maximum(1.0, 2.0) - _half_maximum(1e-6, 1.0))


def pulse_window_s(duration_ns: float, definition: str) -> float:
    """The Eq. 12 window tau [s] of a pulse of stated duration [ns]: the duration itself (``window``, the paper's
    reading) or the duration / :data:`FWHM_PER_WINDOW` (``fwhm``: the stated duration is the profile's FWHM).

    >>> round(pulse_window_s(10.0, "fwhm") * 1e9, 3), pulse_window_s(10.0, "window") * 1e9
    (22.348, 10.0)
    """
    if definition == "window":
        return duration_ns * 1e-9
    if definition == "fwhm":
        return duration_ns * 1e-9 / FWHM_PER_WINDOW
    raise ValueError(f"pulse duration definition {definition!r}: one of {', '.join(PULSE_DURATION_DEFINITIONS)}")


