"""The ablation-study report's figures (docs/ablation.md; :mod:`sphablate.study.ablation` computes the numbers)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402

from .common import STYLE  # noqa: E402

__all__ = ["ablation_change_figure", "ablation_depth_figure", "sensitivity_figure"]

#: colours of the ablation variants' curves (cycled; the full model is always black)
_ABLATION_COLOURS = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown",
                     "tab:pink", "tab:olive", "tab:cyan", "tab:gray"]
_GROUP_STYLES = ["-", "--", "-.", ":"]


def _ablation_panels(variants, groups):
    """(switches, uncertain): the variants in the 'physics off' and 'uncertain inputs' panels."""
    uncertain = [v for members in groups.values() for v in members if v != "full" and v in variants]
    uncertain = list(dict.fromkeys(uncertain))
    switches = [v for v in variants if v != "full" and v not in uncertain]
    return switches, uncertain


def ablation_depth_figure(depths: xr.Dataset, groups: dict | None = None, shared: dict | None = None):
    """Depth vs fluence per dataset, one curve per ablation variant.

    One row per dataset; left: the model with one piece of physics off (or swapped), right:
    the uncertain inputs (the variants of ``groups``, one colour per input, one line style
    per value). The full model is the thick black line in both. A variant whose runs are the
    full model's own (``shared``, e.g. ``Tc_6700``) is not drawn again; the legend says so.

    Parameters
    ----------
    depths : xarray.Dataset
        The ablation cube (``results/<study>/ablation/depths.nc``).
    groups : dict, optional
        Uncertain input -> variant names (config ``ablation.sensitivity``).
    shared : dict, optional
        Variant -> the variant whose runs it shares (:func:`sphablate.study.ablation.shared_with`).
    """
    groups = groups or {}
    shared = shared or {}
    variants = [str(v) for v in depths["variant"].values]
    switches, uncertain = _ablation_panels(variants, groups)
    datasets = list(depths["dataset"].values)
    group_of = {v: g for g, members in groups.items() for v in members}
    group_colour = {g: _ABLATION_COLOURS[i % len(_ABLATION_COLOURS)] for i, g in enumerate(groups)}
    switch_colour = {v: _ABLATION_COLOURS[i % len(_ABLATION_COLOURS)] for i, v in enumerate(switches)}
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(len(datasets), 2, figsize=(13, 3.6 * len(datasets) + 0.6), squeeze=False,
                                 sharex="row")
        for i, dataset in enumerate(datasets):
            ds = depths.sel(dataset=dataset)
            laser = f"{float(ds['wavelength_nm']):g} nm, {float(ds['pulse_duration_ns']):g} ns"
            for j, (panel, members) in enumerate((("physics switched off or swapped", switches),
                                                  ("uncertain inputs (docs/physics_notes.md Sec. 5)", uncertain))):
                ax = axes[i, j]
                for variant in ["full", *members]:
                    if variant in shared:
                        continue  # the full model's own runs: named in the legend below
                    d = ds["ablation_depth"].sel(variant=variant)
                    ok = np.isfinite(d.values)
                    if variant == "full":
                        style = dict(color="k", lw=2.6, marker="o", ms=4, ls="-", zorder=5)
                    elif j == 0:
                        style = dict(color=switch_colour[variant], lw=1.4, marker="o", ms=3, ls="-")
                    else:
                        g = group_of[variant]
                        k = [m for m in groups[g] if m != "full" and m not in shared].index(variant)
                        style = dict(color=group_colour[g], lw=1.5, marker="o", ms=3,
                                     ls=_GROUP_STYLES[k % len(_GROUP_STYLES)])
                    # every variant gets its legend entry (in the same order on every row)
                    ax.plot(d["fluence"].values[ok], d.values[ok], label=variant, **style)
                ax.set_ylim(bottom=0)
                ax.set_ylabel(r"Ablation depth ($\mu$m)")
                ax.set_title(f"{dataset} ({laser}): {panel}", fontsize=9.5)
                if i == len(datasets) - 1:
                    ax.set_xlabel(r"Fluence (J/cm$^2$)")
        for j, members in enumerate((switches, uncertain)):
            # one legend per column, under the last row: the curves stay visible
            handles, labels = axes[0, j].get_legend_handles_labels()
            same = [v for v in members if v in shared]
            if same:
                handles.append(plt.Line2D([], [], color="none"))
                labels.append("= full (same runs):\n" + ",\n".join(same))
            axes[-1, j].legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.14 - 0.1 / len(datasets)),
                               ncol=3 if j == 0 else 2, fontsize=8, frameon=False)
        fig.suptitle(f"Ablation study {depths.attrs.get('study', '')}: depth against fluence per variant "
                     "(predictions: 1D columns converged by their own check)", fontsize=11)
        fig.tight_layout(rect=(0, 0, 1, 0.985))
    return fig


def ablation_change_figure(changes, variants: list | None = None, clip_percent: float = 100.0):
    """Heat map of the depth change of each variant relative to ``full`` [%], per dataset and fluence.

    Parameters
    ----------
    changes : pandas.DataFrame
        :func:`sphablate.study.ablation.depth_changes`.
    variants : list of str, optional
        Row order (default: as in ``changes``, ``full`` left out).
    clip_percent : float
        Colour scale limit; cells beyond it are drawn at the limit and annotated with the value.

    Cells where the full model removes nothing (change undefined in %) are hatched and annotated
    with the absolute change in um when it is not zero.
    """
    variants = [v for v in (variants or list(dict.fromkeys(changes["variant"]))) if v != "full"]
    datasets = list(dict.fromkeys(changes["dataset"]))
    widths = [max(1, changes[changes["dataset"] == d]["fluence_J_cm2"].nunique()) for d in datasets]
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, len(datasets), figsize=(2.2 + 0.62 * sum(widths) + 0.5 * len(datasets),
                                                            1.2 + 0.33 * len(variants)),
                                 gridspec_kw={"width_ratios": widths}, squeeze=False, sharey=True)
        image = None
        for ax, dataset in zip(axes[0], datasets):
            part = changes[changes["dataset"] == dataset]
            fluences = sorted(part["fluence_J_cm2"].unique())
            pct = part.pivot_table(index="variant", columns="fluence_J_cm2", values="change_percent", dropna=False)
            um = part.pivot_table(index="variant", columns="fluence_J_cm2", values="change_um", dropna=False)
            pct = pct.reindex(index=variants, columns=fluences)
            um = um.reindex(index=variants, columns=fluences)
            values = pct.to_numpy(dtype=float)
            run = part.pivot_table(index="variant", columns="fluence_J_cm2", values="depth_um", dropna=False)
            simulated = np.isfinite(run.reindex(index=variants, columns=fluences).to_numpy(dtype=float))
            image = ax.imshow(np.clip(values, -clip_percent, clip_percent), cmap="RdBu_r", vmin=-clip_percent,
                              vmax=clip_percent, aspect="auto")
            for r in range(values.shape[0]):
                for c in range(values.shape[1]):
                    v, a = values[r, c], um.to_numpy(dtype=float)[r, c]
                    if np.isfinite(v):
                        text = f"{v:+.0f}" if abs(v) >= 0.5 else "0"
                        ax.text(c, r, text, ha="center", va="center", fontsize=6.5,
                                color="white" if abs(v) > 0.6 * clip_percent else "k")
                    elif not simulated[r, c]:
                        ax.text(c, r, "not run", ha="center", va="center", fontsize=5.5, color="0.5")
                    else:
                        ax.add_patch(plt.Rectangle((c - 0.5, r - 0.5), 1, 1, fill=False, hatch="///",
                                                   ec="0.75", lw=0))
                        if np.isfinite(a) and abs(a) >= 5e-4:
                            ax.text(c, r, f"{a:+.3f}\n\u00b5m", ha="center", va="center", fontsize=5.5)
            ax.set_xticks(range(len(fluences)), [f"{f:g}" for f in fluences], rotation=90, fontsize=7.5)
            ax.set_yticks(range(len(variants)), variants, fontsize=8)
            ax.set_title(dataset, fontsize=8.5)
            ax.set_xlabel(r"Fluence (J/cm$^2$)", fontsize=8)
            ax.grid(False)
        cbar = fig.colorbar(image, ax=axes[0].tolist(), fraction=0.025, pad=0.01)
        cbar.set_label(f"depth change vs full (%), clipped at \u00b1{clip_percent:g}")
        fig.suptitle("Depth change of each variant relative to the full model (hatched: full removes < 10 nm; "
                     "the absolute change is written if not zero)", fontsize=9.5)
    return fig


def sensitivity_figure(table, overall=None):
    """Bar chart of the uncertain inputs' effect on depth [% of the full model's mean depth].

    One panel per dataset (inputs sorted by effect) plus, if ``overall`` is given
    (:func:`sphablate.study.ablation.overall_ranking`), a panel with the mean over the datasets.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`sphablate.study.ablation.sensitivity`.
    """
    datasets = list(dict.fromkeys(table["dataset"]))
    inputs = list(dict.fromkeys(table["input"]))
    colours = {g: _ABLATION_COLOURS[i % len(_ABLATION_COLOURS)] for i, g in enumerate(inputs)}
    n = len(datasets) + (overall is not None)
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, n, figsize=(4.4 * n + 1.0, 0.5 * len(inputs) + 1.8), squeeze=False,
                                 layout="constrained")
        for ax, dataset in zip(axes[0], datasets):
            part = table[table["dataset"] == dataset].sort_values("effect_um", na_position="first")
            value = part["effect_percent"].to_numpy(dtype=float)
            ax.barh(part["input"], np.nan_to_num(value), color=[colours[g] for g in part["input"]])
            for y, (v, um) in enumerate(zip(value, part["effect_um"].to_numpy(dtype=float))):
                ax.text(np.nan_to_num(v), y, f" {v:.0f}% ({um:.2f} \u00b5m)" if np.isfinite(v) else " n/a",
                        va="center", fontsize=7)
            ax.set_title(dataset, fontsize=8.5)
            ax.set_xlabel("mean depth spread (% of full)", fontsize=8)
            ax.margins(x=0.45)
        if overall is not None:
            ax = axes[0][-1]
            part = overall.sort_values("mean_effect_percent", na_position="first")
            value = part["mean_effect_percent"].to_numpy(dtype=float)
            ax.barh(part.index, np.nan_to_num(value), color=[colours.get(g, "k") for g in part.index])
            for y, v in enumerate(value):
                ax.text(np.nan_to_num(v), y, f" {v:.0f}%" if np.isfinite(v) else " n/a", va="center", fontsize=7)
            ax.set_title("mean over the datasets", fontsize=8.5, fontweight="bold")
            ax.set_xlabel("mean depth spread (% of full)", fontsize=8)
            ax.margins(x=0.3)
        fig.suptitle("Sensitivity of the depth to the uncertain inputs: spread across each input's variants, "
                     "mean over fluences", fontsize=10)
    return fig
