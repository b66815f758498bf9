"""The model's prediction for an experiment: the crater-centre depth, converged, with its discretisation error.

One definition, used by ``sphablate predict``, the workflow's depth curves (Figs 7-10), the metrics and the
uncertainty band:

- **geometry** from the beam. A flat spot (the paper's patch of a beam tens of um wide) has no cold wall
  within reach of the crater centre: a 1D column. A gaussian or top_hat spot: the crater model of
  :func:`sphablate.solver.reduction.crater_columns`; where independent 1D columns hold, the centre is the
  axis column, a 1D column at the peak fluence F0; else the 3D crater of the scene's box.
- **column depth**: the recession bound plus six diffusion lengths of the material, then the 300 K sink
  (:func:`column_depth_um`), so that the sink cannot reach the removal front (a run that still reaches it is
  repeated twice as deep).
- **spacing**: the column is run at 0.2, 0.1, 0.05, ... um (:data:`SPACINGS_UM`, sinks 0.4 um thick) until
  :func:`check_refinement` passes on the finest three depths: an observed order of at least :data:`MIN_ORDER` and
  a grid-convergence bound within ``numerics.depth_tolerance`` (2 %) of the finest depth (or within
  :data:`ABSOLUTE_TOLERANCE_UM`, 2 nm). The prediction is the finest depth, its discretisation error that bound
  (the grid convergence index, order clipped to [:data:`MIN_ORDER`, :data:`MAX_ORDER`]), ``converged`` whether
  the check passed by the finest spacing allowed; a sequence whose order cannot be established (not monotone, or
  order below :data:`MIN_ORDER`) is not converged.

The 3D crater (a spot so small that lateral heat flow reaches its centre) is refined only while the lattice
stays under :data:`MAX_3D_PARTICLES`.

Examples
--------
>>> from sphablate import Scene
>>> p = predict(Scene.from_dict({"laser": {"fluence_J_cm2": 2.0}}))   # 515 nm, 10 ns, 2 J/cm2
>>> p.geometry, p.converged
('column', True)
"""

from __future__ import annotations

import math
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from sphablate.errors import SphablateWarning
from sphablate.scene.spec import PREDICTION_SPACINGS_UM

__all__ = ["MAX_ORDER", "MIN_ORDER", "Prediction", "RefinementCheck", "SPACINGS_UM", "check_refinement",
           "column_depth_um", "predict", "prediction_scene", "refinement_spacings", "run_study_scene",
           "simulate_column"]

#: spacings [um] of the refinement, coarsest first (each halves the last; 0.4 um sinks divide by each), down to the
#: scene's ``numerics.finest_spacing_um`` (:func:`refinement_spacings`)
SPACINGS_UM = PREDICTION_SPACINGS_UM
#: thickness [um] of the 300 K sink layers at the bottom of a column, at every spacing
SINK_UM = 0.4
#: depth differences [um] below this count as converged whatever the relative tolerance: 2 nm, eight atomic layers of
#: aluminium, a third of the finest spacing and below what a crater-depth measurement resolves (the 4 nm evaporated
#: by 35 ns at 9 J/cm2 need not agree to 2 %, 0.08 nm)
ABSOLUTE_TOLERANCE_UM = 2e-3
#: most particles of a 3D crater lattice the refinement goes to
MAX_3D_PARTICLES = 2_000_000


@dataclass
class Prediction:
    """The prediction for one scene (lengths in um)."""

    depth_um: float
    discretisation_error_um: float
    geometry: str
    spacing_um: float
    converged: bool
    column_depth_um: float
    spacings_um: list
    depths_um: list
    reasons: list
    dataset: object = field(repr=False, default=None)

    def to_dict(self) -> dict:
        """The prediction as plain types (``sphablate predict --json``)."""
        ds = self.dataset
        return {"depth_um": self.depth_um, "discretisation_error_um": self.discretisation_error_um,
                "geometry": self.geometry, "spacing_um": self.spacing_um, "converged": self.converged,
                "column_depth_um": self.column_depth_um,
                "depth_phase_explosion_um": float(ds["depth_phase_explosion"]) * 1e6,
                "depth_evaporation_um": float(ds["depth_evaporation"]) * 1e6,
                "spacings_um": self.spacings_um, "depths_um": self.depths_um, "reasons": self.reasons}


def column_depth_um(scene) -> float:
    """Depth [um] of the prediction's column: the recession bound plus
    :data:`~sphablate.solver.reduction.DEPTH_REACH` diffusion lengths, the kernel reach at 0.2 um and the
    sink, rounded up to a multiple of 0.4 um (so every spacing of :data:`SPACINGS_UM` divides it)."""
    from sphablate.solver import reduction

    recession = reduction.max_recession(scene) * 1e6
    reach = math.sqrt(reduction.max_diffusivity(scene.material()) * scene.end_time_s) * 1e6
    probes = max(scene.output.probe_depths_um, default=0.0)
    need = max(recession + reduction.DEPTH_REACH * reach, probes + 0.2) + math.ceil(
        2 * scene.domain.smoothing_length_ratio) * 0.2 + SINK_UM
    return math.ceil(need / SINK_UM - 1e-9) * SINK_UM


def _geometry(scene) -> tuple[str, str]:
    """(geometry, reason) of a scene's prediction: ``column`` or ``3d_crater``."""
    from sphablate.solver import reduction

    profile = scene.laser.spatial_profile
    if profile == "flat":
        return "column", ("geometry: a 1D column, the centre of a flat spot wider than any lateral heat flow "
                          "(no cold side wall reaches it)")
    holds, why = reduction.crater_columns(scene.resolved()[0])
    if holds:
        return "column", f"geometry: the crater's axis column at the peak fluence F0 ({why})"
    return "3d_crater", f"geometry: the 3D crater of the scene's box ({why})"


def prediction_scene(scene, spacing_um: float, depth_um: float | None = None, geometry: str = "column"):
    """The scene run at one spacing of the refinement: a flat 1D column at the peak fluence F0 as deep as
    ``depth_um`` (default :func:`column_depth_um`) with 0.4 um sinks, or for ``3d_crater`` the scene's box at the
    spacing (its sinks at their thickness)."""
    if geometry == "3d_crater":
        sink = scene.domain.boundary_layers * scene.domain.spacing_um
        return scene.with_updates({"domain.dimension": 3, "domain.spacing_um": spacing_um,
                                   "domain.boundary_layers": max(1, round(sink / spacing_um)),
                                   "numerics.crater_model": "3d"})
    column = scene.with_updates({
        "laser": {"spatial_profile": "flat", "spot_radius_um": None, "pulse_energy_uJ": None,
                  "fluence_convention": "peak", "fluence_J_cm2": scene.peak_fluence_J_m2 * 1e-4},
        "domain": {"dimension": 1, "spacing_um": 0.2, "boundary_layers": round(SINK_UM / 0.2), "size_um": [8.0]},
    })
    depth = column_depth_um(column) if depth_um is None else depth_um
    return column.with_updates({"domain": {"size_um": [depth], "spacing_um": spacing_um,
                                           "boundary_layers": round(SINK_UM / spacing_um)}})


@dataclass(frozen=True)
class RefinementCheck:
    """The convergence check of a refinement (``values`` at spacings halving each time), in the unit of the values.

    ``error`` bounds the finest value's distance from the converged one where the sequence's order is established:
    the grid convergence index of the finest three, Fs |v3 - v2| / (2^p - 1) (Roache 1998; Celik et al. 2008, J.
    Fluids Eng. 130 078001), with the observed order p clipped to [:data:`MIN_ORDER`, :data:`MAX_ORDER`] and Fs =
    1.25 where the order is confirmed, inside that range (:data:`~sphablate.analysis.convergence.GCI_SAFETY_FACTOR`),
    3 where it is not (Roache's factor for an unconfirmed order: an order above the scheme's says the spacings are
    not yet asymptotic; 515 nm / 10 ns / 35 J/cm2 went 2.2217, 2.1690, 2.1525 um at 0.1, 0.05, 0.025 um, order
    1.67, and lies 0.030 um from the continuum's 2.1228, 1.8 times the 1.25 bound); the
    spread of the finest three where the sequence is not monotone (no order, no bound: an estimate); 0 where the
    three are equal. ``converged``: three spacings at least, and either the order is established (monotone, p >=
    :data:`MIN_ORDER`) with ``error`` within the tolerance (``tolerance`` of the finest value, or ``absolute``), or
    the finest three oscillate within it (whole-particle removal at 0.5 ns: 0.4531, 0.4435, 0.4504, 0.4478 um; the
    spread is then the error, an estimate), or they agree within ``absolute`` (the error then the larger of the
    GCI and their spread). A monotone sequence slower than :data:`MIN_ORDER` or a diverging one is not converged.
    """

    converged: bool
    error: float
    order: float
    status: str
    reason: str


#: the lowest observed order that establishes convergence: below it two differences say too little about the rest
#: (the differences 0.12, 0.09 of an order 0.4 sequence leave 0.3 to go, more than three times the last)
MIN_ORDER = 0.5
#: the highest order the error bound credits: the removal front moves by whole particles, so the depth converges at
#: first order (the temperatures at second); a higher observed order is not confirmed (the safety factor is 3)
MAX_ORDER = 1.0


def refinement_spacings(scene, spacings_um=SPACINGS_UM) -> list:
    """The spacings [um] of ``spacings_um`` a scene's refinement runs: down to its ``numerics.finest_spacing_um``."""
    finest = scene.numerics.finest_spacing_um
    return [dx for dx in spacings_um if dx >= finest * (1 - 1e-9)]


def check_refinement(spacings: list, values: list, tolerance: float,
                     absolute: float = ABSOLUTE_TOLERANCE_UM) -> RefinementCheck:
    """:class:`RefinementCheck` of ``values`` (depths [um], or onsets) at ``spacings`` (coarsest first, each half the
    last), judged on the finest three.

    >>> check = check_refinement([0.2, 0.1, 0.05], [1.2, 1.1, 1.05], 0.02)   # order 1: 0.05 left to go
    >>> check.converged, round(check.order, 6), round(check.error, 6)
    (False, 1.0, 0.0625)
    >>> check_refinement([0.4, 0.2, 0.1, 0.05], [1.3, 1.04, 1.02, 1.01], 0.02).converged   # order 1: 0.0125
    True
    >>> check_refinement([0.2, 0.1, 0.05], [1.1, 1.02, 1.01], 0.02).converged   # order 3: not confirmed, 3 x 0.01
    False
    """
    from sphablate.analysis.convergence import GCI_SAFETY_FACTOR, GCI_UNCONFIRMED_SAFETY_FACTOR, convergence, gci

    if len(values) < 3:
        error = abs(values[-1] - values[-2]) if len(values) == 2 else math.nan
        return RefinementCheck(False, error, math.nan, "too few", f"{len(values)} spacing(s): three are needed")
    c = convergence(spacings[-3:], values[-3:])
    _, v2, v3 = c.values
    spread = max(c.values) - min(c.values)
    allowed = max(tolerance * abs(v3), absolute)
    if c.status == "exact":
        return RefinementCheck(True, 0.0, math.nan, c.status, "the finest three are equal")
    if c.status == "monotone":
        confirmed = MIN_ORDER <= c.order <= MAX_ORDER
        safety = GCI_SAFETY_FACTOR if confirmed else GCI_UNCONFIRMED_SAFETY_FACTOR
        error = gci(v2, v3, min(max(c.order, MIN_ORDER), MAX_ORDER), c.ratio, safety)
        if c.order >= MIN_ORDER and error <= allowed:
            return RefinementCheck(True, error, c.order, c.status,
                                   f"observed order {c.order:.2f}: the bound {error:.3g} is within {allowed:.3g}")
        if spread < absolute:
            return RefinementCheck(True, max(error, spread), c.order, c.status,
                                   f"the finest three within {absolute:g} (observed order {c.order:.2f})")
        why = (f"observed order {c.order:.2f} below {MIN_ORDER:g}: not established" if c.order < MIN_ORDER else
               f"observed order {c.order:.2f}: the bound {error:.3g} exceeds {allowed:.3g}")
        return RefinementCheck(False, error, c.order, c.status, why)
    if spread < absolute or (c.status == "oscillatory" and spread <= allowed):
        return RefinementCheck(True, spread, math.nan, c.status,
                               f"{c.status}: the finest three within {spread:.3g} (allowed {allowed:.3g}), their "
                               "spread the error (an estimate: an oscillation has no order to bound it by)")
    return RefinementCheck(False, spread, math.nan, c.status,
                           f"{c.status}: no observed order, the finest three spread over {spread:.3g}")


def predict(scene, progress=None, spacings_um=SPACINGS_UM, log=None):
    """The prediction of ``scene`` (see the module docstring).

    Parameters
    ----------
    scene : sphablate.scene.Scene
        Laser, material, physics and numerics of the experiment; its domain is replaced (the geometry, the
        column depth and the spacing are the prediction's).
    progress : callable, optional
        Passed to each run (:func:`sphablate.solver.simulate`).
    spacings_um : sequence of float
        The refinement, coarsest first.
    log : callable, optional
        Called with one line of text per decision and per run.

    Returns
    -------
    Prediction
        With ``dataset`` the finest run's Dataset, which also carries the refinement (``refinement_spacing``,
        ``refinement_depth``) and the prediction's scalars (:func:`_annotate`).
    """
    say = log or (lambda text: None)
    spacings_um = refinement_spacings(scene, spacings_um)
    geometry, why = _geometry(scene)
    reasons = [why]
    say(why)
    tolerance = scene.numerics.depth_tolerance
    depth = column_depth_um(prediction_scene(scene, spacings_um[0])) if geometry == "column" else \
        scene.domain.size_um[-1]
    if geometry == "column":
        reasons.append(f"column depth: {depth:g} um (recession bound plus six diffusion lengths, then a "
                       f"{SINK_UM:g} um sink at 300 K)")
        say(reasons[-1])
    while True:
        done, depths, ds, reached = _refine(scene, geometry, depth, spacings_um, tolerance, progress, say, reasons)
        if not reached:
            break
        depth *= 2
        reasons.append(f"the removal front reached the sink: the column is made {depth:g} um deep and refined again")
        say(reasons[-1])
    check = check_refinement(done, depths, tolerance)
    converged, error = check.converged, check.error
    share = f"{error / depths[-1]:.1%} of the depth" if depths[-1] > 0 else "nothing removed"
    verdict = (f"{'converged' if converged else 'not converged'} at {done[-1]:g} um: depth {depths[-1]:.4f} um, "
               f"discretisation error {error:.3g} um ({share}; tolerance {tolerance:g} or "
               f"{ABSOLUTE_TOLERANCE_UM * 1e3:g} nm): {check.reason}")
    reasons.append(verdict)
    say(verdict)
    result = Prediction(depths[-1], error, geometry, done[-1], converged, depth, done, depths, reasons)
    result.dataset = _annotate(ds, result, scene)
    return result


def _simulate_quietly(run_scene, progress=None, check_memory=True):
    """The run of one refinement step, without the solver's warning that the removal front reached the sink (the
    refinement checks ``depth_limited_by_box`` itself and deepens the column)."""
    from sphablate.solver import simulate

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=".*removal front reached the bottom.*", category=SphablateWarning)
        return simulate(run_scene, progress=progress, check_memory=check_memory)


def simulate_column(scene, spacing_um: float, progress=None):
    """The Dataset of ``scene``'s prediction column at one spacing (:func:`prediction_scene`), made twice as deep
    until its removal front stays above the sink."""
    run_scene = prediction_scene(scene, spacing_um)
    while True:
        ds = _simulate_quietly(run_scene, progress, check_memory=False)
        if not ds.attrs["depth_limited_by_box"]:
            return ds
        run_scene = prediction_scene(scene, spacing_um, 2 * run_scene.domain.size_um[-1])


def _refine(scene, geometry, depth, spacings_um, tolerance, progress, say, reasons):
    """Run the scene at each spacing until :func:`check_refinement` passes: (spacings, depths [um], the finest run's
    Dataset, whether a column's removal front reached its sink)."""
    done, depths, ds = [], [], None
    for dx in spacings_um:
        run_scene = prediction_scene(scene, dx, depth, geometry)
        if geometry == "3d_crater" and np.prod(run_scene.lattice_shape) > MAX_3D_PARTICLES:
            reasons.append(f"3D crater: {dx:g} um would need {np.prod(run_scene.lattice_shape):,} particles "
                           f"(> {MAX_3D_PARTICLES:,}); refinement stops")
            say(reasons[-1])
            break
        start = time.perf_counter()
        ds = _simulate_quietly(run_scene, progress)
        if geometry == "column" and ds.attrs["depth_limited_by_box"]:
            return done, depths, ds, True
        done.append(dx)
        depths.append(float(ds["ablation_depth"]) * 1e6)
        say(f"spacing {dx:g} um: depth {depths[-1]:.4f} um ({ds.attrs['n_steps']} steps, "
            f"{time.perf_counter() - start:.1f} s)")
        if check_refinement(done, depths, tolerance).converged:
            break
    return done, depths, ds, False


def _annotate(ds, p: Prediction, scene):
    """The finest run's Dataset with the refinement on ``refinement`` and the prediction as variables and
    attributes (CF: units, long_name)."""
    from sphablate.solver.output import _var

    ds = ds.assign_coords(refinement=np.arange(len(p.spacings_um)))
    ds["refinement"].attrs.update(long_name="refinement step of the prediction (0: coarsest spacing)", units="1")
    ds = ds.assign(
        refinement_spacing=_var(("refinement",), np.asarray(p.spacings_um) * 1e-6, "m",
                                "particle spacing of each refinement step of the prediction"),
        refinement_depth=_var(("refinement",), np.asarray(p.depths_um) * 1e-6, "m",
                              "ablation depth at each refinement step of the prediction"),
        discretisation_error=_var((), p.discretisation_error_um * 1e-6, "m",
                                  "discretisation error of the prediction: grid convergence index of the finest "
                                  "three spacings (sphablate.prediction.check_refinement)"),
        prediction_converged=_var((), np.int8(p.converged), "1",
                                  "1 when the refinement's order is established and its error within "
                                  "numerics.depth_tolerance"),
    )
    ds.attrs.update(prediction_geometry=p.geometry, prediction_spacing_um=p.spacing_um,
                    prediction_column_depth_um=p.column_depth_um, prediction_reasons="\n".join(p.reasons),
                    prediction_scene=scene.to_yaml())
    return ds


def run_study_scene(scene, kind: str, spacing_um: float | None = None, progress=None, log=None):
    """The one runner of the study's runs (the workflow's simulate jobs and the uncertainty jobs): the Dataset of
    ``scene`` as the study runs it.

    ``kind`` ``"prediction"``: :func:`predict` (refined until converged, its Dataset), or with ``spacing_um`` [um] the
    prediction's geometry at that spacing only (the uncertainty band's samples, at the spacing their nominal
    prediction converged at); ``"reading"``: the scene as given (:func:`sphablate.solver.simulate`). ``progress``
    goes to the solver, ``log`` gets the prediction's decisions.
    """
    from sphablate.solver import simulate

    if kind == "reading":
        return simulate(scene, progress=progress)
    if kind != "prediction":
        raise ValueError(f"kind = {kind!r}: 'prediction' or 'reading'")
    if spacing_um is None:
        return predict(scene, progress=progress, log=log).dataset
    return simulate(prediction_scene(scene, spacing_um), progress=progress, check_memory=False)
