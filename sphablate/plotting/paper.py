"""Figs 3-10 of Zhong et al. (2024) from the study's files: optics, the evolution run, depth vs fluence.

- :func:`optics_figure` -- Fig. 3 (reflectivity) and Fig. 4 (absorption coefficient) vs T;
- :func:`temperature_history_figure` -- Fig. 5, probe temperatures on the beam axis vs time;
- :func:`snapshot_figure` -- Fig. 6, 3D cut-away and side views of the particles;
- :func:`depth_figure` -- Figs 7-10, ablation depth vs fluence with the measured points,
  or a visible note when a dataset has none.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from sphablate.analysis.metrics import band_variant  # noqa: E402

from .common import STYLE, _temperature_marks  # noqa: E402

__all__ = ["NO_POINTS_NOTE", "depth_figure", "load_spacing", "optics_figure", "snapshot_figure",
           "temperature_history_figure"]

NO_POINTS_NOTE = "no measured points (awaiting digitisation)"
_WAVELENGTH_COLOURS = {515: "tab:green", 532: "tab:blue", 1064: "tab:red"}
_WAVELENGTH_STYLES = {515: "-", 532: "--", 1064: "-"}
#: marker of the measured points by pulse mode (as in Zhong et al. 2024, Fig. 7)
_POINT_MARKERS = {"single": "^", "multi": "s"}
_VARIANT_STYLES = {"full": dict(color="tab:blue", marker="o", ls="-"),
                   "no_evaporation": dict(color="tab:green", marker="s", ls="--")}
_EXTRA_COLOURS = ["tab:purple", "tab:brown", "tab:pink", "tab:cyan", "tab:gray"]


def optics_figure(optics: xr.Dataset, quantity: str = "reflectivity"):
    """Fig. 3 (``quantity="reflectivity"``) or Fig. 4 (``"absorption_coefficient"``).

    Parameters
    ----------
    optics : xarray.Dataset
        ``optics.nc`` (:func:`sphablate.materials.tables.optics_table`): the
        quantity on (wavelength [m], temperature [K]).
    quantity : str
        ``reflectivity`` or ``absorption_coefficient`` (drawn on a log axis).
    """
    if quantity not in ("reflectivity", "absorption_coefficient"):
        raise ValueError(f"quantity {quantity!r}: reflectivity or absorption_coefficient")
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for wl in optics["wavelength"].values:
            nm = int(round(float(wl) * 1e9))
            series = optics[quantity].sel(wavelength=wl)
            ax.plot(optics["temperature"], series, color=_WAVELENGTH_COLOURS.get(nm), lw=1.6,
                    ls=_WAVELENGTH_STYLES.get(nm, "-"),
                    label=f"{nm} nm")
        _temperature_marks(ax, optics.attrs)
        ax.set_xlabel("Temperature (K)")
        material = optics.attrs.get("material", "")
        if quantity == "reflectivity":
            ax.set_ylabel("Reflectivity (-)")
            ax.set_ylim(0, 1)
            ax.set_title(f"Fig. 3: reflectivity of {material} vs temperature")
        else:
            ax.set_yscale("log")
            ax.set_ylabel(r"Absorption coefficient (m$^{-1}$)")
            ax.set_title(f"Fig. 4: absorption coefficient of {material} vs temperature")
        ax.set_xlim(float(optics["temperature"].min()), float(optics["temperature"].max()) * 1.01)
        ax.legend(title="wavelength", loc="best")
        note = f"solid reflectivity: {optics.attrs.get('solid_reflectivity', '?')}; " \
               f"above 0.8 Tc: {optics.attrs.get('optics_above_onset', '?')}"
        fig.text(0.01, -0.02, note, fontsize=7.5, color="0.35", ha="left", va="top")
    return fig


def _laser_label(run: xr.Dataset) -> str:
    from sphablate.scene import load_yaml

    laser = load_yaml(run.attrs["scene"])["laser"]
    dims = load_yaml(run.attrs["scene"])["domain"]
    return (f"{laser['wavelength_nm']:g} nm, {laser['pulse_duration_ns']:g} ns, "
            f"{laser['fluence_J_cm2']:g} J/cm$^2$; {dims['dimension']}D, dx = {dims['spacing_um']:g} um")


def temperature_history_figure(run: xr.Dataset):
    """Fig. 5: temperature on the beam axis from the surface to the deepest probe, vs time.

    Parameters
    ----------
    run : xarray.Dataset
        A run file with ``temperature_probe`` (time, probe_depth) and ``intensity`` (time).
    """
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(6.8, 4.4))
        t_ns = run["time"].values * 1e9
        depths = run["probe_depth"].values
        colours = plt.cm.viridis(np.linspace(0, 0.9, len(depths)))
        for d, c in zip(depths, colours):
            ax.plot(t_ns, run["temperature_probe"].sel(probe_depth=d), color=c, lw=1.4,
                    label=f"{d * 1e6:.1f} um")
        Tc = float(run.attrs.get("critical_temperature_K", np.nan))
        for frac, label in ((0.8, r"$0.8\,T_c$"), (0.91, r"$0.91\,T_c$")):
            if np.isfinite(Tc):
                ax.axhline(frac * Tc, color="0.4", lw=0.8, ls=":")
                ax.annotate(label, (0.01, frac * Tc), xycoords=("axes fraction", "data"),
                            va="bottom", fontsize=8, color="0.3")
        ax.set_xlabel("Time (ns)")
        ax.set_ylabel("Temperature (K)")
        ax.set_xlim(t_ns[0], t_ns[-1])
        ax.set_ylim(bottom=0)
        ax2 = ax.twinx()
        ax2.fill_between(t_ns, run["intensity"].values * 1e-13, color="0.6", alpha=0.18, lw=0)
        ax2.set_ylabel(r"Incident intensity (GW/cm$^2$)", color="0.45")
        ax2.tick_params(axis="y", colors="0.45")
        ax2.set_ylim(bottom=0)
        ax2.grid(False)
        ax.set_zorder(ax2.get_zorder() + 1)
        ax.patch.set_visible(False)
        ax.legend(title="initial depth", loc="upper left", bbox_to_anchor=(0.0, 0.84))
        ax.set_title("Fig. 5: temperature on the beam axis\n" + _laser_label(run))
        fig.text(0.01, -0.02, "A probe follows a fixed particle layer; once the layer is removed "
                 "its line shows the last temperature it had in the target.",
                 fontsize=7.5, color="0.35", ha="left", va="top")
    return fig


def snapshot_figure(run: xr.Dataset, max_temperature: float | None = None):
    """Fig. 6: 3D cut-away views (top) and side views (bottom) at each snapshot time.

    Particles are coloured by temperature; ejected particles are drawn in
    flight, evaporated ones are not drawn, boundary (300 K sink) particles are
    grey. The 3D view shows the half y <= y_centre so the cut face shows the
    heated layer; the side view is the x-z slice through the beam axis.

    Parameters
    ----------
    run : xarray.Dataset
        A run file with snapshots (x, y, z, temperature, state on (snapshot_time, particle)).
    max_temperature : float, optional
        Top of the colour scale [K] (default: the highest snapshot temperature).
    """
    if "snapshot_time" not in run.dims or run.sizes["snapshot_time"] == 0:
        raise ValueError("the run has no snapshots (output.snapshot_times_ns)")
    times = run["snapshot_time"].values
    n = len(times)
    um = 1e6
    T_all = run["temperature"].values
    state_all = run["state"].values
    vmax = max_temperature or float(np.nanmax(np.where(state_all != 3, T_all, np.nan)))
    norm = matplotlib.colors.Normalize(vmin=300.0, vmax=vmax)
    cmap = plt.cm.inferno
    x0, y0 = run["x"].values[0] * 1e6, run["y"].values[0] * 1e6
    yc = 0.5 * (y0.min() + y0.max())
    dx = float(load_spacing(run))
    with plt.rc_context(STYLE):
        fig = plt.figure(figsize=(3.0 * n + 1.0, 6.6))
        grid = fig.add_gridspec(2, n + 1, width_ratios=[1] * n + [0.06], height_ratios=[1.15, 1])
        for i, t in enumerate(times):
            x, y, z = (run[v].values[i] * um for v in ("x", "y", "z"))
            T, state = T_all[i], state_all[i]
            shown = state != 3
            colours = np.where(state[:, None] == 1, np.array([0.75, 0.75, 0.75, 1.0]), cmap(norm(T)))
            ax3 = fig.add_subplot(grid[0, i], projection="3d")
            cut = shown & (y <= yc + 1e-9)
            size = 6.0 if cut.sum() < 6000 else 2.0
            ax3.scatter(x[cut], y[cut], z[cut], c=colours[cut], s=size, depthshade=False, linewidths=0)
            ax3.set_title(f"t = {t * 1e9:g} ns", fontsize=10)
            ax3.set_xlabel("x (um)", fontsize=7, labelpad=-6)
            ax3.set_ylabel("y (um)", fontsize=7, labelpad=-6)
            ax3.set_zlabel("z (um)", fontsize=7, labelpad=-6)
            ax3.tick_params(labelsize=6, pad=-2)
            ax3.view_init(elev=20, azim=55)
            ax3.set_box_aspect((max(np.ptp(x0), dx * um), max(np.ptp(y0), dx * um), max(np.ptp(z[shown]), dx * um)))
            ax2 = fig.add_subplot(grid[1, i])
            side = shown & (np.abs(y - yc) <= 0.5 * dx * um + 1e-9)
            ax2.scatter(x[side], z[side], c=colours[side], s=9 if side.sum() < 3000 else 3,
                        marker="s", linewidths=0)
            ax2.set_aspect("equal", adjustable="datalim")
            ax2.set_xlabel("x (um)")
            if i == 0:
                ax2.set_ylabel("z (um, 0 = initial surface)")
            ax2.axhline(0.0, color="tab:cyan", lw=0.6, ls="--")
            n_ej = int((state == 2).sum())
            n_ev = int((state == 3).sum())
            ax2.set_title(f"side view: {n_ej} ejected, {n_ev} evaporated", fontsize=8)
        cax = fig.add_subplot(grid[:, n])
        fig.colorbar(matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap), cax=cax, label="Temperature (K)")
        fig.suptitle("Fig. 6: simulated ablation, 3D cut-away (y <= centre) and side view (x-z slice "
                     "through the beam axis)\n" + _laser_label(run) + "; grey: 300 K boundary layers",
                     fontsize=11)
    return fig


def load_spacing(run: xr.Dataset) -> float:
    """Particle spacing [m] a run simulated (its ``spacing_um_simulated``: ``spacing_um: auto`` resolved)."""
    return float(run.attrs["spacing_um_simulated"]) * 1e-6


def _label_of(depths, dataset) -> str:
    return str(depths["title"].sel(dataset=dataset).values)


def _spacings_text(spacing_um) -> str:
    """'0.025 µm' or '0.0125-0.05 µm' of the spacings of a curve's points."""
    values = sorted({float(x) for x in np.asarray(spacing_um).ravel() if np.isfinite(x)})
    if not values:
        return "spacing unknown"
    return f"{values[0]:g} µm" if len(values) == 1 else f"{values[0]:g}-{values[-1]:g} µm"


def _draw_band(ax, uncertainty: xr.Dataset, dataset: str, color) -> bool:
    """The 5-95 % band of the input uncertainty of one dataset (False: nothing to draw): every sample is the
    prediction's column at the spacing the nominal prediction converged at, so band and curve are one quantity."""
    if uncertainty is None or dataset not in uncertainty["dataset"].values:
        return False
    q = uncertainty["ablation_depth_quantile"].sel(dataset=dataset)
    ok = np.isfinite(q.sel(quantile=0.5).values)
    if not ok.any():
        return False
    f = q["fluence"].values[ok]
    n = int((uncertainty["design"].values == "band").sum())
    ax.fill_between(f, q.sel(quantile=0.05).values[ok], q.sel(quantile=0.95).values[ok], color=color, alpha=0.16,
                    lw=0, label=f"5-95 % band of the unknown inputs ({n} samples)")
    return True


def _prediction_label(variant: str, lasers: str, spacing_um) -> str:
    what = "prediction" if variant == "full" else f"prediction, {variant.replace('_', ' ')}"
    return f"{what} ({lasers}; {_spacings_text(spacing_um)}) ± discretisation error"


def _in_words(text: str) -> str:
    """Units as the figures write them (µm)."""
    return text.replace(" um", " µm")


def depth_figure(depths: xr.Dataset, datasets: list[str], title: str = "", figure_name: str = "",
                 show_components: bool = True, uncertainty: xr.Dataset | None = None):
    """Figs 7-10: the predicted ablation depth vs fluence with the measured points of each dataset.

    One quantity per drawn element, named in the legend: the prediction of each variant (``variant_kind``
    prediction: the converged crater-centre depth, error bars its discretisation error, an open marker where
    its refinement did not converge), the 5-95 % band of the unknown inputs (``uncertainty``, computed in the
    same columns at the same spacings), and each reading as its own dashed curve (the paper's 4.8 µm box with
    cold sides). Simulations of datasets that share their runs (same laser) are drawn once; a depth the bottom
    of the box capped (``depth_limited_by_box``) is marked as a lower bound. Measured points are drawn with
    their error bars (triangles: single pulse, squares: multi-pulse average); a dataset without points gets a
    visible note instead; synthetic points are labelled as such.

    Parameters
    ----------
    depths : xarray.Dataset
        The study's ``depths.nc`` (:func:`sphablate.study.collect_depths`).
    datasets : list of str
        Dataset ids drawn on this figure.
    title : str
        Figure title.
    figure_name : str
        e.g. ``fig07`` (prefixes the title).
    show_components : bool
        Also draw the phase-explosion part of the full prediction (dotted).
    uncertainty : xarray.Dataset, optional
        The study's ``uncertainty.nc`` (:func:`sphablate.study.uncertainty.collect_uncertainty`).
    """
    kinds = dict(zip(depths["variant"].values.tolist(), depths["variant_kind"].values.tolist()))
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(7.2, 5.0))
        drawn_runs: list = []
        capped_drawn = False
        notes, extra = [], iter(_EXTRA_COLOURS)
        f_max, d_max = 0.0, 0.0
        bands_drawn: list = []
        footer = set()
        for dataset in datasets:
            ds = depths.sel(dataset=dataset)
            lasers = f"{float(ds['wavelength_nm']):g} nm, {float(ds['pulse_duration_ns']):g} ns"
            for variant in depths["variant"].values:
                sim = ds["ablation_depth"].sel(variant=variant)
                ok = np.isfinite(sim.values)
                if not ok.any():
                    continue
                runs = tuple(ds["run"].sel(variant=variant).values[ok])
                if runs in drawn_runs:
                    continue
                drawn_runs.append(runs)
                f = sim["fluence"].values[ok]
                depth = sim.values[ok]
                f_max, d_max = max(f_max, f.max()), max(d_max, depth.max())
                spacing = ds["spacing_um_simulated"].sel(variant=variant).values[ok]
                if kinds[str(variant)] == "reading":
                    geometry = _in_words(str(ds["geometry"].sel(variant=variant).values[ok][0]))
                    name = str(variant).replace("_", " ")
                    ax.plot(f, depth, color="0.35", lw=1.2, ls="--", marker="x", ms=4.5,
                            label=f"{name}, as given:\n{geometry}")
                    footer.add(f"{name}: the scene run as given ({geometry}), its own quantity, not the prediction; "
                               "no discretisation error estimated")
                    continue
                style = dict(_VARIANT_STYLES.get(str(variant)) or dict(color=next(extra, "k"), marker="D", ls="-."))
                label = _prediction_label(str(variant), lasers, spacing)
                pe = ds["depth_phase_explosion"].sel(variant=variant).values[ok]
                draw_pe = False
                if show_components and variant == "full":
                    # within 1 % of the largest depth the two curves cannot be told apart on the figure
                    visible = 0.01 * max(float(np.max(depth)), 1e-300)
                    evaporated = depth - pe
                    if np.all(pe == 0):
                        label += "; all by evaporation"
                    elif np.all(evaporated <= visible):
                        label += "; all by phase explosion"
                    elif not np.all(pe <= visible):
                        draw_pe = True
                error = ds["discretisation_error"].sel(variant=variant).values[ok]
                converged = ds["converged"].sel(variant=variant).values[ok] > 0
                ax.errorbar(f, depth, yerr=np.where(np.isfinite(error), error, 0.0), ms=4.5, lw=1.5, capsize=2.5,
                            label=label, **style)
                if (~converged).any():
                    ax.plot(f[~converged], depth[~converged], ls="none", marker="o", ms=9, mfc="none",
                            mec="darkred", label="not converged at the finest spacing (0.00625 µm)")
                capped = ds["depth_limited_by_box"].sel(variant=variant).values[ok] > 0
                if capped.any():  # the box, not the model, set these depths: lower bounds
                    ax.plot(f[capped], depth[capped], ls="none", marker=r"$\Uparrow$", ms=13, color="darkred",
                            label=None if capped_drawn else "capped by the column bottom (a lower bound)")
                    capped_drawn = True
                if draw_pe:
                    ax.plot(f, pe, color=style["color"], lw=0.9, ls=":", label="of which phase explosion")
                if variant == band_variant(uncertainty) and runs not in bands_drawn and _draw_band(
                        ax, uncertainty, dataset, style["color"]):
                    bands_drawn.append(runs)
                    q = uncertainty["ablation_depth_quantile"].sel(dataset=dataset, quantile=0.95).values
                    d_max = max(d_max, float(np.nanmax(q)))
            mf = ds["measured_fluence"].values
            keep = np.isfinite(mf)
            status = str(ds["points_status"].values)
            name = _label_of(depths, dataset)
            if keep.any():
                md, me = ds["measured_depth"].values[keep], ds["measured_depth_err"].values[keep]
                mode = "multi" if "multi" in dataset else "single"
                marker = _POINT_MARKERS[mode]
                label = f"measured: {name}"
                if status == "synthetic":
                    label = f"SYNTHETIC points (not measured): {dataset}"
                ax.errorbar(mf[keep], md, yerr=np.where(np.isfinite(me), me, 0.0), fmt=marker, ms=6,
                            mfc="white" if mode == "multi" else "k", mec="k", ecolor="0.3", capsize=2,
                            ls="none", label=label)
                f_max = max(f_max, mf[keep].max())
                d_max = max(d_max, float(np.nanmax(md)))
            else:
                notes.append(f"{name}: {NO_POINTS_NOTE}")
        ax.set_xlabel(r"Fluence (J/cm$^2$)")
        ax.set_ylabel("Ablation depth (µm)")
        ax.set_xlim(0, f_max * 1.05 if f_max > 0 else 1)
        # head room above the curves and the band for the legend inside the axes
        ax.set_ylim(0, d_max * 1.75 if d_max > 0 else 1)
        heading = f"Fig. {int(figure_name[3:5])}: " if figure_name[:3] == "fig" and figure_name[3:5].isdigit() else ""
        ax.set_title(heading + (title or ", ".join(datasets)), fontsize=10.5)
        handles, labels = ax.get_legend_handles_labels()
        unique = dict(zip(labels, handles))  # each entry once (datasets of one laser share their runs)
        priority = ("prediction", "of which", "not converged", "capped", "5-95", "measured", "SYNTHETIC")
        order = sorted(unique, key=lambda label: next((i for i, p in enumerate(priority) if label.startswith(p)),
                                                      len(priority)))
        ax.legend([unique[k] for k in order], order, loc="upper left", frameon=True, framealpha=0.92, fontsize=7.5)
        lines = []
        if notes:
            lines += notes
        study = depths.attrs.get("study", "")
        text = (f"Study {study}. The prediction is the crater-centre depth of a flat spot: a 1D column with no cold "
                "side wall, refined until its finest three spacings bound the error within 2 %; its error bar is that "
                "bound (the grid convergence index). "
                "The band's samples are the same columns at the same spacings.")
        fig.text(0.01, -0.02, "\n".join([*lines, text, *sorted(footer)]), fontsize=7.5, color="0.3", ha="left",
                 va="top", wrap=True)
    return fig
