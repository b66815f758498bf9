"""The model's onset fluence: the lowest peak fluence at which the prediction shows phase explosion, or a crater as
deep as an experiment detects, converged over the spacings of the prediction.

The onset is sought in the prediction's geometry (:mod:`sphablate.prediction`: a 1D column at the peak fluence F0 for
a flat spot or where the crater's axis column holds) by a **geometric bisection** of the peak fluence: the bracket
[highest fluence without, lowest fluence with] is halved in log F until ``high / low <= 1 + relative_resolution``
(1 % by default), and the onset at that spacing is the bracket's geometric centre. The bisection is repeated at each
spacing of :data:`~sphablate.prediction.SPACINGS_UM`, each starting from the previous bracket widened by
:data:`WIDEN` (and widened again, by factors of two within the search range, until it brackets), until the onsets
pass the prediction's own check (:func:`sphablate.prediction.check_refinement`: an observed order of at
least 0.5 over the finest three and a grid-convergence bound within ``numerics.depth_tolerance`` of the finest onset,
or the finest three within the bisection's resolution). The onset's discretisation error is that bound, its
resolution the final bracket.

The criterion:

- ``phase_explosion_onset``: the run removes anything by phase explosion (``depth_phase_explosion > 0``: a surface
  particle reached 0.91 Tc, Sec. 2.4 of Zhong, Kulasegaram & Brousseau, J. Manuf. Processes 2024);
- ``ablation_threshold``: the run's ablation depth reaches ``detection_depth_um``, the shallowest crater the
  experiment's method detects (evaporation removes some material at every fluence, so "any depth" has no onset).

Both are monotonic in fluence for one pulse (more energy, hotter surface, deeper crater); the bisection assumes so and
checks the ends of every bracket it starts from.

Examples
--------
>>> from sphablate import Scene
>>> scene = Scene.from_dict({"laser": {"wavelength_nm": 1064, "pulse_duration_ns": 5},
...                          "numerics": {"max_time_step_s": 5e-11}})
>>> onset = find_onset(scene, "phase_explosion_onset")                                     # doctest: +SKIP
>>> onset.status, round(onset.fluence_J_cm2, 1), onset.spacing_um                          # doctest: +SKIP
('found', 18.6, 0.05)
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

from sphablate.schema import InputError

__all__ = ["ABLATION_THRESHOLD", "ABOVE_RANGE", "BELOW_RANGE", "FOUND", "Onset", "PHASE_EXPLOSION_ONSET", "QUANTITIES",
           "WIDEN", "find_onset"]

#: what an onset is of: phase explosion starting, or a crater as deep as a detection depth
PHASE_EXPLOSION_ONSET, ABLATION_THRESHOLD = "phase_explosion_onset", "ablation_threshold"
QUANTITIES = (PHASE_EXPLOSION_ONSET, ABLATION_THRESHOLD)

#: statuses of an onset: found inside the search range, or every fluence of the range above (or below) it
FOUND, ABOVE_RANGE, BELOW_RANGE = "found", "above search range", "below search range"
#: factor each side of the previous spacing's bracket the next spacing's bisection starts from
WIDEN = 1.1


@dataclass
class Onset:
    """The model's onset of one scene (fluences are peak fluences in J/cm2, lengths in um).

    ``fluence_J_cm2`` is the finest spacing's onset (NaN unless ``status`` is :data:`FOUND`), ``bracket_J_cm2`` its
    final bracket (highest fluence without, lowest with), ``discretisation_error_J_cm2`` the error of
    :func:`sphablate.prediction.check_refinement` on the finest onsets (the last difference with two, NaN with one),
    ``spacings_um`` and ``onsets_J_cm2`` the refinement,
    ``n_runs`` the runs it took and ``reasons`` its decisions in words.
    """

    quantity: str
    fluence_J_cm2: float
    bracket_J_cm2: tuple
    discretisation_error_J_cm2: float
    spacing_um: float
    converged: bool
    status: str
    spacings_um: list = field(default_factory=list)
    onsets_J_cm2: list = field(default_factory=list)
    n_runs: int = 0
    reasons: list = field(default_factory=list)


def _criterion(quantity: str, detection_depth_um: float | None):
    """(the predicate of a run's Dataset, its description)."""
    if quantity == PHASE_EXPLOSION_ONSET:
        if detection_depth_um is not None:
            raise InputError("detection_depth_um is for ablation_threshold; phase explosion's onset has none")
        return (lambda ds: float(ds["depth_phase_explosion"]) > 0.0), "phase explosion removes material"
    if quantity == ABLATION_THRESHOLD:
        if detection_depth_um is None or not detection_depth_um > 0:
            raise InputError(f"detection_depth_um = {detection_depth_um!r}: ablation_threshold needs the shallowest "
                             "detected crater depth, a positive number of um")
        return ((lambda ds: float(ds["ablation_depth"]) * 1e6 >= detection_depth_um),
                f"the ablation depth reaches {detection_depth_um * 1e3:g} nm")
    raise InputError(f"quantity = {quantity!r}: one of {', '.join(QUANTITIES)}")


def find_onset(scene, quantity: str, detection_depth_um: float | None = None,
               search_range: tuple[float, float] = (0.5, 46.5), relative_resolution: float = 0.01,
               spacings_um=None, progress=None, log=None) -> Onset:
    """The onset of ``quantity`` for ``scene`` (see the module docstring).

    Parameters
    ----------
    scene : sphablate.scene.Scene
        Laser (its fluence is replaced), material, physics and numerics; its domain is the prediction's.
    quantity : str
        ``phase_explosion_onset`` or ``ablation_threshold``.
    detection_depth_um : float, optional
        ``ablation_threshold``: the depth [um] a crater must reach to count.
    search_range : (float, float)
        [low, high] peak fluence [J/cm2] the onset is sought in.
    relative_resolution : float
        The bisection stops when the bracket's high / low is at most 1 + this.
    spacings_um : sequence of float, optional
        The refinement, coarsest first (default: the prediction's, :data:`~sphablate.prediction.SPACINGS_UM`).
    progress : callable, optional
        Passed to each run (:func:`sphablate.solver.simulate`).
    log : callable, optional
        Called with one line of text per decision and per bisection.

    Raises
    ------
    InputError
        A geometry other than a column (a 3D crater's onset would cost hundreds of 3D runs), an unknown quantity or
        a detection depth that does not belong to it, a search range or resolution out of bounds.
    """
    # the prediction (and numpy) only when an onset is sought: the command line reads QUANTITIES at start-up
    from sphablate.prediction import SPACINGS_UM, _geometry, check_refinement, refinement_spacings, simulate_column

    say = log or (lambda text: None)
    spacings_um = refinement_spacings(scene, SPACINGS_UM if spacings_um is None else spacings_um)
    shows, what = _criterion(quantity, detection_depth_um)
    low, high = (float(f) for f in search_range)
    if not 0 < low < high:
        raise InputError(f"search_range = {list(search_range)}: [low, high] with 0 < low < high J/cm2")
    if not 0 < relative_resolution < 1:
        raise InputError(f"relative_resolution = {relative_resolution!r}: a number in (0, 1), e.g. 0.01 for 1 %")
    geometry, why = _geometry(scene)
    if geometry != "column":
        raise InputError(f"{why}: onsets are found in a column only; give a flat spot or a spot wide enough for "
                         "its axis column to hold")
    reasons = [why, f"criterion: {what}; bisection in log F to {relative_resolution:.0%} in [{low:g}, {high:g}] "
                    "J/cm2 peak fluence"]
    for line in reasons:
        say(line)
    seen: dict = {}

    def reached(fluence: float, dx: float) -> bool:
        if (fluence, dx) not in seen:
            run_scene = scene.with_updates({"laser.fluence_J_cm2": fluence})
            seen[fluence, dx] = shows(simulate_column(run_scene, dx, progress))
        return seen[fluence, dx]

    result = Onset(quantity, math.nan, (math.nan, math.nan), math.nan, math.nan, False, FOUND, reasons=reasons)
    tolerance = scene.numerics.depth_tolerance
    bracket = (low, high)
    for dx in spacings_um:
        start, runs = time.perf_counter(), len(seen)
        bracket, status = _bracket(reached, bracket, dx, low, high)
        if status != FOUND:
            result.status = status
            reasons.append(f"spacing {dx:g} um: {what} at no fluence of [{low:g}, {high:g}] J/cm2" if
                           status == ABOVE_RANGE else f"spacing {dx:g} um: {what} already at {low:g} J/cm2")
            say(reasons[-1])
            break
        a, b = bracket
        while b / a > 1 + relative_resolution:
            middle = math.sqrt(a * b)
            a, b = (a, middle) if reached(middle, dx) else (middle, b)
        result.bracket_J_cm2 = bracket = (a, b)
        result.spacings_um.append(dx)
        result.onsets_J_cm2.append(math.sqrt(a * b))
        say(f"spacing {dx:g} um: onset in [{a:.4g}, {b:.4g}] J/cm2 ({len(seen) - runs} runs, "
            f"{time.perf_counter() - start:.1f} s)")
        absolute = relative_resolution * max(result.onsets_J_cm2)
        check = check_refinement(result.spacings_um, result.onsets_J_cm2, tolerance, absolute)
        if check.converged:
            break
        bracket = (max(low, a / WIDEN), min(high, b * WIDEN))
    result.n_runs = len(seen)
    if result.status == FOUND and result.onsets_J_cm2:
        onsets = result.onsets_J_cm2
        result.fluence_J_cm2, result.spacing_um = onsets[-1], result.spacings_um[-1]
        result.converged, result.discretisation_error_J_cm2 = check.converged, check.error
        reasons.append(
            (f"converged: discretisation error {check.error:.3g} J/cm2 ({check.reason})" if check.converged else
             f"not converged by {result.spacing_um:g} um: the onsets are {', '.join(f'{f:.4g}' for f in onsets)} "
             f"J/cm2 ({check.reason})") + f" ({result.n_runs} runs)")
        say(reasons[-1])
    return result


def _bracket(reached, bracket, dx, low, high):
    """((a, b), status): a bracket at spacing ``dx`` with no onset at a and an onset at b, from ``bracket`` widened by
    factors of two within [low, high] until it holds; or the status that says the range holds no onset."""
    a, b = bracket
    while reached(a, dx):
        if a <= low:
            return (a, b), BELOW_RANGE
        b, a = a, max(low, a / 2)
    while not reached(b, dx):
        if b >= high:
            return (a, b), ABOVE_RANGE
        a, b = b, min(high, b * 2)
    return (a, b), FOUND
