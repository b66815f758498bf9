"""The solver's face: :func:`simulate` chooses what a scene needs and runs it.

A flat beam on a ``dimension: auto`` box: the 1D column, kept where the box's cold sides cannot reach the axis,
else the 3D box (:func:`.reduction.auto_dimension`). A round spot (gaussian or top_hat) on a 3D or auto box: its
crater as independent 1D columns where lateral heat flow cannot matter (:func:`.reduction.crater_columns`,
:func:`.crater.simulate_columns`), else the 3D box with the crater read off its columns. Everything else: the
scene's lattice as given (:func:`.run.run_lattice`, after the reductions of :func:`.reduction.plan`).
"""

import warnings

from ..errors import SphablateWarning
from . import crater, reduction
from .run import run_lattice

__all__ = ["SIDE_EFFECT_NOTE", "simulate"]

#: the relative change of the axis depth by the cold sides of a ``dimension: auto`` box above which the run says so
SIDE_EFFECT_NOTE = 0.01


def simulate(scene, progress=None, check_memory=True):
    """Run a scene and return its results as an :class:`xarray.Dataset` (see :mod:`.output`).

    With ``check_memory`` a run whose estimated memory exceeds the machine's available memory is
    refused before any allocation (:func:`.resources.check_memory`, ResourceError).
    Warnings (:class:`~sphablate.errors.SphablateWarning`) are issued for a scene outside the
    range the model was validated over (before the run) and for a depth capped by the bottom of
    the box (after it); the output's ``warnings`` attribute lists them.
    """
    if scene.domain.dimension == "auto" and scene.laser.spatial_profile == "flat" and scene.numerics.reduce:
        return _simulate_auto(scene, progress, check_memory)
    return _simulate_box(scene, progress, check_memory)


def _simulate_auto(scene, progress, check_memory):
    """A flat beam on a ``dimension: auto`` box: the 1D column first; it is the answer where the box's cold sides
    cannot reach the axis (:func:`.reduction.auto_dimension`), else the 3D box, with a warning that says how much
    its sides moved the axis depth from the column's."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", SphablateWarning)
        column = _simulate_box(scene, progress, check_memory, auto=(1, "1D column"))
    dimension, reason = reduction.auto_dimension(scene.resolved()[0], float(column["peak_surface_temperature"]))
    if dimension == 1:
        for item in caught:
            warnings.warn(item.message, item.category, stacklevel=3)
        column.attrs["reduction"] = "; ".join([reason, *column.attrs["reduction"].split("; ")[1:]])
        return column
    ds = _simulate_box(scene, progress, check_memory, auto=(3, reason))
    box_um, column_um = float(ds["ablation_depth"]) * 1e6, float(column["ablation_depth"]) * 1e6
    change = (box_um - column_um) / column_um if column_um > 0 else 0.0
    if abs(change) > SIDE_EFFECT_NOTE:
        note = (f"the cold sides of this box reach the axis ({reason}): its axis depth {box_um:.3f} um is "
                f"{change:+.0%} from the {column_um:.3f} um of a 1D column without sides. This is the depth of "
                "this box, not of a flat spot wider than it; for that use domain.dimension 1 or `sphablate "
                "predict`")
        warnings.warn(note, SphablateWarning, stacklevel=3)
        ds.attrs["warnings"] = "\n".join(filter(None, [ds.attrs["warnings"], note]))
    ds.attrs["column_ablation_depth_um"] = column_um
    return ds


def _simulate_box(scene, progress, check_memory, auto=None):
    """:func:`simulate` of the scene's box (``auto``: what ``dimension: auto`` stands for, see
    :func:`.reduction.plan`), or of its crater."""
    round_spot = scene.laser.spatial_profile != "flat" and scene.domain.dimension in (3, "auto")
    model, crater_reason = scene.numerics.crater_model, ""
    if round_spot and model == "auto" and scene.numerics.reduce:
        columns_hold, crater_reason = reduction.crater_columns(scene.resolved()[0])
        if columns_hold:
            return crater.simulate_columns(scene, crater_reason, simulate, progress, check_memory)
    elif round_spot and model == "columns":
        return crater.simulate_columns(scene, "crater: independent 1D columns (numerics.crater_model)", simulate,
                                       progress, check_memory)
    elif round_spot:
        crater_reason = f"crater: 3D ({'numerics.crater_model' if model == '3d' else 'numerics.reduce: false'})"
    notes = scene.scope_warnings() + ([crater.in_box_note(scene.resolved()[0])] if round_spot else [])
    ds, run = run_lattice(scene, progress, check_memory, auto, notes)
    if round_spot:
        ds = ds.assign(crater.box_crater_variables(run))
        ds.attrs["crater_model"] = "3D"
        ds.attrs["reduction"] = "; ".join(filter(None, [ds.attrs["reduction"], crater_reason]))
    return ds
