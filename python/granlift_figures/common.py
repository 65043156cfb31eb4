"""Helpers shared by the figure modules."""
import numpy as np
import matplotlib.pyplot as plt

from . import style
from .theory import TheoryUnavailable

LABEL_US = r"$u_\mathrm{s}$ (m/s)"
LABEL_USS = r"$u^*_\mathrm{s}$"
LABEL_FL = r"$F_\mathrm{L}$ (N)"
LABEL_FLS = r"$F^*_\mathrm{L}$"


def new_figure(width=style.SINGLE_COL, height=2.6, ncols=1, nrows=1, **kw):
    style.apply()
    fig, axes = plt.subplots(nrows, ncols, figsize=(width, height), **kw)
    return fig, axes


def errorbars(ax, x, y, yerr, colour, marker, label=None, **kw):
    yerr = np.where(np.isfinite(yerr), yerr, 0.0)
    args = style.data_kwargs(colour, marker)
    args.update(kw)
    return ax.errorbar(x, y, yerr=yerr, label=label, **args)


def top_scaled_axis(ax, scale, label=LABEL_USS):
    """Secondary top axis u*_s = u_s / scale."""
    sec = ax.secondary_xaxis("top", functions=(lambda u: u / scale,
                                               lambda v: v * scale))
    sec.set_xlabel(label)
    sec.tick_params(direction="in")
    ax.tick_params(top=False, which="both")
    return sec


def theory_curves(ctx, row, umin, umax, n=81):
    """Theory curves on a uniform grid, or (None, reason)."""
    grid = np.linspace(umin, umax, n)
    try:
        return ctx.theory.curves(row, grid), None
    except TheoryUnavailable as e:
        return None, str(e)


def finite_curve(curves, col):
    if curves is None or col not in curves:
        return None
    x, y = curves["slip_velocity"], curves[col]
    ok = np.isfinite(x) & np.isfinite(y)
    return (x[ok], y[ok]) if ok.any() else None


def panel_letter(ax, letter, x=-0.2, y=1.02):
    ax.text(x, y, "(%s)" % letter, transform=ax.transAxes, ha="left", va="bottom")
