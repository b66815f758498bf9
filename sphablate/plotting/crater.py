"""The crater report's figures (:mod:`sphablate.study.crater`): profiles and ablated volume per dataset."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .common import STYLE  # noqa: E402

__all__ = ["crater_profile_figure", "crater_volume_figure"]


def _panels(n):
    cols = min(n, 2)
    rows = int(np.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(6.2 * cols, 4.0 * rows), squeeze=False)
    for ax in axes.ravel()[n:]:
        ax.set_visible(False)
    return fig, axes.ravel()


def _names(craters):
    return list(craters["dataset"].values)


def crater_profile_figure(craters):
    """Per dataset, the crater depth against radius at each fluence (mirrored about the axis, as a section)."""
    with plt.rc_context(STYLE):
        fig, axes = _panels(craters.sizes["dataset"])
        r = craters["radius"].values * 1e6
        for ax, dataset in zip(axes, _names(craters)):
            sel = craters.sel(dataset=dataset)
            for fluence in sel["fluence"].values:
                d = sel["crater_depth"].sel(fluence=fluence).values * 1e6
                if not np.isfinite(d).any():  # a fluence of another dataset
                    continue
                model = str(sel["crater_model"].sel(fluence=fluence).values)
                line, = ax.plot(r, -d, label=f"{fluence:g} J/cm2 ({'3D' if model == '3D' else 'columns'})")
                ax.plot(-r, -d, color=line.get_color())
            ax.set_title(dataset)
            ax.set_xlabel("radius [um]")
            ax.set_ylabel("surface below the initial surface [um]")
            ax.legend(fontsize=8)
        fig.suptitle(f"Crater sections: {craters.attrs['spot']}")
        fig.tight_layout()
    return fig


def crater_volume_figure(craters):
    """Per dataset, the ablated volume and the crater diameter against fluence."""
    with plt.rc_context(STYLE):
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.4))
        for dataset in _names(craters):
            sel = craters.sel(dataset=dataset)
            f = sel["fluence"].values
            ok = np.isfinite(sel["crater_volume"].values)
            a1.plot(f[ok], sel["crater_volume"].values[ok] * 1e18, "o-", ms=4, label=dataset)
            a2.plot(f[ok], sel["crater_diameter"].values[ok] * 1e6, "o-", ms=4, label=dataset)
        a1.set_ylabel("ablated volume [um^3]")
        a2.set_ylabel("crater diameter [um]")
        for ax in (a1, a2):
            ax.set_xlabel(f"{craters['fluence'].attrs['long_name']} [J/cm2]")
            ax.legend(fontsize=8)
        fig.suptitle(f"Ablated volume and diameter: {craters.attrs['spot']}")
        fig.tight_layout()
    return fig
