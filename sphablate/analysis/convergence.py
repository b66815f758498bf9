"""Grid convergence and Richardson extrapolation of a sequence of spacings; Pareto fronts.

Formulas (three spacings dx1 > dx2 > dx3 with a constant refinement ratio r = dx1/dx2 = dx2/dx3
and depths d1, d2, d3; Roache 1998, Celik et al. 2008, J. Fluids Eng. 130 078001):

- observed order ``p = log(|d1 - d2| / |d2 - d3|) / log(r)`` (:func:`observed_order`), defined
  only for **monotone** convergence: the two differences have the same sign and shrink;
- Richardson-extrapolated depth ``d* = d3 + (d3 - d2) / (r**p - 1)`` (:func:`richardson`);
- error estimate of the finest depth, the grid convergence index
  ``GCI = Fs |d3 - d2| / (r**p - 1)`` with safety factor Fs = 1.25 (three grids), in the unit of
  the depths (= Fs |d* - d3|).

A sequence that is not monotone gets no order and no extrapolation (NaN); its status says why
(``oscillatory``: the differences change sign; ``divergent``: they do not shrink; ``exact``:
d1 = d2 = d3, e.g. zero depth below threshold) and the error estimate falls back to the spread
max(d) - min(d) of the three depths, never to an invented order.

A monotone sequence whose observed order lies outside :data:`ASYMPTOTIC_ORDERS` is not in the
asymptotic range (e.g. a depth that counts whole particle layers): its Richardson value is kept
for inspection but is not the reference (with p = 0.08, ``1/(r**p - 1)`` = 17 turns a 0.04 um
difference into a 0.7 um correction, a negative depth seen at 515 nm). The reference is then the
finest value and the error Roache's conservative GCI for an order that three grids do not
confirm: ``3 |d3 - d2| / (r**pb - 1)`` with pb = p clipped to the asymptotic range (Roache 1998,
Verification and Validation in Computational Science and Engineering, Hermosa, Sec. 5.9: Fs = 3).

Generic maths, used by the speed/accuracy sweep (:mod:`sphablate.study.speed_accuracy`); the
prediction's own convergence check is :func:`sphablate.prediction.predict`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["ASYMPTOTIC_ORDERS", "GCI_SAFETY_FACTOR", "GCI_UNCONFIRMED_SAFETY_FACTOR", "Convergence",
           "convergence", "gci", "observed_order", "pareto_front", "recommend", "richardson"]

#: Roache's safety factor of the grid convergence index for a three-grid study
GCI_SAFETY_FACTOR = 1.25
#: Roache's safety factor where the observed order is not confirmed (two grids, or p not asymptotic)
GCI_UNCONFIRMED_SAFETY_FACTOR = 3.0
#: observed orders taken as asymptotic: the conduction scheme is ~first to second order in dx
#: (docs/solver.md: 0.8-1 against the analytic 1D solution); far outside, the sequence is not
#: yet in its asymptotic range and the Richardson value is flagged as unreliable
ASYMPTOTIC_ORDERS = (0.5, 3.0)


def observed_order(d1: float, d2: float, d3: float, ratio: float = 2.0) -> float:
    """Observed order of convergence of a coarse-medium-fine sequence (NaN unless monotone).

    Parameters
    ----------
    d1, d2, d3 : float
        The quantity at spacings dx, dx/r, dx/r**2 (coarse to fine).
    ratio : float
        Constant refinement ratio r > 1.

    Returns
    -------
    float
        ``log(|d1 - d2| / |d2 - d3|) / log(r)``; NaN when the differences change sign,
        do not shrink, or are zero (see :func:`convergence` for the reason).

    >>> round(observed_order(1.0 + 0.4**2, 1.0 + 0.2**2, 1.0 + 0.1**2), 12)
    2.0
    """
    status = _status(d1, d2, d3)
    if status != "monotone":
        return math.nan
    return math.log(abs(d1 - d2) / abs(d2 - d3)) / math.log(ratio)



def richardson(d2: float, d3: float, order: float, ratio: float = 2.0) -> float:
    """Richardson-extrapolated value ``d3 + (d3 - d2) / (r**p - 1)`` (NaN for a NaN order).

    >>> richardson(1.04, 1.01, 2.0)
    1.0
    """
    if not math.isfinite(order) or order <= 0:
        return math.nan
    return d3 + (d3 - d2) / (ratio ** order - 1.0)



def gci(d2: float, d3: float, order: float, ratio: float = 2.0, safety: float = GCI_SAFETY_FACTOR) -> float:
    """Grid convergence index of the finest value, absolute: ``Fs |d3 - d2| / (r**p - 1)``."""
    if not math.isfinite(order) or order <= 0:
        return math.nan
    return safety * abs(d3 - d2) / (ratio ** order - 1.0)



def _status(d1, d2, d3, rtol=1e-12):
    e12, e23 = d1 - d2, d2 - d3
    scale = max(abs(d1), abs(d2), abs(d3), 1e-300)
    if abs(e12) <= rtol * scale and abs(e23) <= rtol * scale:
        return "exact"
    if e12 * e23 <= 0:
        return "oscillatory"
    if abs(e23) >= abs(e12):
        return "divergent"
    return "monotone"



@dataclass(frozen=True)
class Convergence:
    """The convergence of one coarse-medium-fine sequence.

    Attributes
    ----------
    spacings, values : tuple of float
        The three spacings (coarse to fine) and their values.
    ratio : float
        Refinement ratio.
    status : str
        ``monotone``, ``oscillatory``, ``divergent`` or ``exact``.
    order : float
        Observed order (NaN unless monotone).
    extrapolated : float
        Richardson value (NaN unless monotone; equal to the values if exact).
    error : float
        Error estimate of the reference: the GCI (Fs 1.25) when monotone with an asymptotic
        order, the GCI with Fs 3 at the clipped order when monotone with an order outside
        :data:`ASYMPTOTIC_ORDERS`, 0 when exact, otherwise the spread of the three values.
    reference : float
        The best estimate of the converged value: ``extrapolated`` when the order is
        asymptotic, else the finest value (``reference_kind`` says which).
    reference_kind : str
    """

    spacings: tuple
    values: tuple
    ratio: float
    status: str
    order: float
    extrapolated: float
    error: float
    reference: float
    reference_kind: str

    @property
    def asymptotic(self) -> bool:
        """Monotone with an order in :data:`ASYMPTOTIC_ORDERS` (the scheme is first/second order)."""
        return self.status == "monotone" and ASYMPTOTIC_ORDERS[0] <= self.order <= ASYMPTOTIC_ORDERS[1]

    @property
    def status_detail(self) -> str:
        """``status``, with a monotone sequence outside :data:`ASYMPTOTIC_ORDERS` as ``monotone_non_asymptotic``."""
        return "monotone_non_asymptotic" if self.status == "monotone" and not self.asymptotic else self.status

    @property
    def note(self) -> str:
        if self.status == "monotone" and self.asymptotic:
            return (f"monotone convergence, observed order {self.order:.2f}; Richardson depth "
                    f"{self.extrapolated:.4g} +/- {self.error:.2g} (GCI, Fs = {GCI_SAFETY_FACTOR})")
        if self.status == "monotone":
            return (
                f"monotone convergence, observed order {self.order:.2f} outside {ASYMPTOTIC_ORDERS[0]:g}-"
                f"{ASYMPTOTIC_ORDERS[1]:g}: the spacings are not in the asymptotic range (e.g. depth quantised by "
                f"whole particles), the Richardson depth {self.extrapolated:.4g} is not used; reference = the finest "
                f"value {self.values[-1]:.4g} +/- {self.error:.2g} (GCI, Fs = {GCI_UNCONFIRMED_SAFETY_FACTOR:g}, "
                "order clipped to the asymptotic range)"
            )
        if self.status == "exact":
            return "identical at every spacing (exact): no order, no extrapolation needed"
        return (f"{self.status} (not monotone): no observed order and no extrapolation; reference = the "
                f"finest value {self.values[-1]:.4g}, uncertainty = the spread {self.error:.2g}")



def convergence(spacings, values, rtol: float = 1e-6) -> Convergence:
    """Convergence of the three finest spacings that share a constant refinement ratio.

    Parameters
    ----------
    spacings, values : sequence of float
        Spacings (any order, at least three) and the quantity at each.
    rtol : float
        Tolerance on the equality of the two refinement ratios.

    Raises
    ------
    ValueError
        Fewer than three spacings, or no three consecutive ones with a constant ratio.
    """
    pairs = sorted(zip((float(s) for s in spacings), (float(v) for v in values)), reverse=True)
    if len(pairs) < 3:
        raise ValueError(f"convergence needs three spacings, got {len(pairs)}")
    for i in range(len(pairs) - 3, -1, -1):  # the finest constant-ratio triple
        (s1, d1), (s2, d2), (s3, d3) = pairs[i:i + 3]
        r1, r2 = s1 / s2, s2 / s3
        if abs(r1 - r2) <= rtol * r1 and r1 > 1:
            break
    else:
        raise ValueError(f"no three spacings with a constant refinement ratio in {[p[0] for p in pairs]}")
    status = _status(d1, d2, d3)
    if status == "monotone":
        p = observed_order(d1, d2, d3, r1)
        ext = richardson(d2, d3, p, r1)
        low, high = ASYMPTOTIC_ORDERS
        if low <= p <= high:
            return Convergence((s1, s2, s3), (d1, d2, d3), r1, status, p, ext, gci(d2, d3, p, r1), ext, "richardson")
        error = gci(d2, d3, min(max(p, low), high), r1, safety=GCI_UNCONFIRMED_SAFETY_FACTOR)
        return Convergence((s1, s2, s3), (d1, d2, d3), r1, status, p, ext, error, d3, "finest")
    if status == "exact":
        return Convergence((s1, s2, s3), (d1, d2, d3), r1, status, math.nan, d3, 0.0, d3, "exact")
    spread = max(d1, d2, d3) - min(d1, d2, d3)
    return Convergence((s1, s2, s3), (d1, d2, d3), r1, status, math.nan, math.nan, spread, d3, "finest")



def pareto_front(cost, error) -> np.ndarray:
    """Boolean mask of the points no other point beats in both cost and error (ties kept)."""
    cost, error = np.asarray(cost, float), np.asarray(error, float)
    keep = np.isfinite(cost) & np.isfinite(error)
    front = np.zeros(cost.size, bool)
    for i in np.flatnonzero(keep):
        better = keep & (cost <= cost[i]) & (error <= error[i]) & ((cost < cost[i]) | (error < error[i]))
        front[i] = not better.any()
    return front



def recommend(depth, cost, reference, tolerance: float = 0.02):
    """Index of the cheapest point within ``tolerance`` (relative) of ``reference``, or None.

    A zero reference (no removal) accepts exactly zero depths only.
    """
    depth, cost = np.asarray(depth, float), np.asarray(cost, float)
    if not math.isfinite(reference):
        return None
    within = np.abs(depth - reference) <= tolerance * abs(reference)
    within &= np.isfinite(cost)
    if not within.any():
        return None
    idx = np.flatnonzero(within)
    return int(idx[np.argmin(cost[idx])])
