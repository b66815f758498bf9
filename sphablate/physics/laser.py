"""Temporal pulse profile, Eq. 12 (Zhong et al. 2024, after their ref. [21]).

    I(t) = I_max (t / t_max)^7 exp(7 (1 - t / t_max)),   0 <= t <= tau,  t_max = tau / 2

and I = 0 outside the window tau.

The kernels below take the window tau; what a stated pulse duration means (its FWHM or the window) is
:mod:`sphablate.physics.pulse_duration`. I_max is set so that the integral over the window
equals the fluence F (docs/physics_notes.md Sec. 2, check value C4):

    int_0^tau I dt = I_max t_max G(2),   G(x) = int_0^x s^7 e^{7(1-s)} ds = e^7 P(8, 7x) 7! / 7^8

with P the regularised lower incomplete gamma function, which for the integer
order 8 is 1 - e^{-y} sum_{k=0}^{7} y^k / k!. G(2) = 0.92842, so
I_max = F / (0.92842 t_max) = 2.154 F / tau. The solver deposits the exact
energy of each step, F_step = I_max t_max (G(x_1) - G(x_0)), so the fluence
delivered equals F whatever the time steps.

Pulse trains (``laser.pulses`` N, ``laser.repetition_rate_kHz`` f): pulse k (k = 0 ... N - 1) is
the single pulse shifted by k / f; the windows do not overlap (the scene requires 1 / f > tau), and
each step receives the exact sum of the pulses' integrals over it.
"""

import math

from numba import njit

_ORDER = 7

@njit(cache=True)
def _profile_integral(x):
    """G(x) = int_0^x s^7 exp(7 (1 - s)) ds for 0 <= x (closed form)."""
    y = _ORDER * x
    term = 1.0
    partial = 1.0
    for k in range(1, _ORDER + 1):
        term *= y / k
        partial += term
    factorial = 1.0
    for k in range(2, _ORDER + 1):
        factorial *= k
    return math.exp(_ORDER) * factorial / _ORDER ** (_ORDER + 1) * (1.0 - math.exp(-y) * partial)


@njit(cache=True)
def peak_intensity(fluence, duration):
    """I_max [W/m2] of the Eq. 12 pulse of fluence F [J/m2] and duration tau [s]."""
    return fluence / (0.5 * duration * _profile_integral(2.0))


@njit(cache=True)
def intensity(t, fluence, duration):
    """Incident intensity I(t) [W/m2] at time t [s] (before reflection)."""
    if t <= 0.0 or t >= duration:
        return 0.0
    x = t / (0.5 * duration)
    return peak_intensity(fluence, duration) * x**_ORDER * math.exp(_ORDER * (1.0 - x))


@njit(cache=True)
def fluence_between(t0, t1, fluence, duration):
    """Incident energy per area [J/m2] delivered between t0 and t1 [s] (exact integral)."""
    t_max = 0.5 * duration
    x0 = min(max(t0, 0.0), duration) / t_max
    x1 = min(max(t1, 0.0), duration) / t_max
    return peak_intensity(fluence, duration) * t_max * (_profile_integral(x1) - _profile_integral(x0))


@njit(cache=True)
def train_intensity(t, fluence, duration, pulses, period):
    """Incident intensity [W/m2] of a train of ``pulses`` pulses every ``period`` [s] at time t [s]."""
    if pulses == 1:
        return intensity(t, fluence, duration)
    k = min(max(int(math.floor(t / period)), 0), pulses - 1)
    return intensity(t - k * period, fluence, duration)


@njit(cache=True)
def train_fluence_between(t0, t1, fluence, duration, pulses, period):
    """Incident energy per area [J/m2] of the train between t0 and t1 [s] (exact: the sum of the pulses' integrals)."""
    if pulses == 1:
        return fluence_between(t0, t1, fluence, duration)
    first = min(max(int(math.floor(t0 / period)), 0), pulses - 1)
    last = min(max(int(math.floor(t1 / period)), 0), pulses - 1)
    total = 0.0
    for k in range(first, last + 1):
        total += fluence_between(t0 - k * period, t1 - k * period, fluence, duration)
    return total


@njit(cache=True)
def time_to_next_pulse(t, duration, pulses, period):
    """0 while a pulse of the train is on at t [s]; else the time [s] until the next pulse starts (inf after
    the last)."""
    if t < 0.0:
        return -t
    k = min(int(math.floor(t / period)), pulses - 1) if pulses > 1 else 0
    start = k * period if k > 0 else 0.0
    if t - start < duration:
        return 0.0
    return (k + 1) * period - t if k + 1 < pulses else math.inf
