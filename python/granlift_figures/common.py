"""Helpers shared by the figure modules."""
import numpy as np
import matplotlib.pyplot as plt

from . import style
from .data import flow_of
from .registry import Skip
from .theory import TheoryUnavailable

BASE_TXT = "R=3, P0=1000 Pa, gamma0=5 1/s"

LABEL_US = r"$u_\mathrm{s}$ (m/s)"
LABEL_USS = r"$u^*_\mathrm{s}$"
LABEL_FL = r"$F_\mathrm{L}$ (N)"
LABEL_FLS = r"$F^*_\mathrm{L}$"


def main_set_or_skip(ctx, fig, nonneg=True):
    """The base set, else (with a note) the largest fixed non-rotating set."""
    s, is_base = ctx.study.main_set(nonneg=nonneg)
    if s is None:
        raise Skip("no rows with a fixed, non-rotating intruder (case.intruder.motion="
                   "fixed, case.intruder.rotation=none)")
    if not is_base:
        ctx.note("%s: no rows for the paper's base case (%s); drawn for %s"
                 % (fig, BASE_TXT, style.set_text(s.key)))
    return s


def pick_flow(ctx, fig, sets):
    """Sets of the base flow when there are any, else of the flow with the
    most rows (noted)."""
    base = [s for s in sets if s.is_base_flow()]
    if base:
        return base
    counts = {}
    for s in sets:
        counts[flow_of(s)] = counts.get(flow_of(s), 0) + len(s)
    best = max(counts, key=counts.get)
    chosen = [s for s in sets if flow_of(s) == best]
    ctx.note("%s: no rows for the paper's base case (%s); drawn for %s"
             % (fig, BASE_TXT, style.set_text(chosen[0].key)))
    return chosen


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


def outside_legend(ax, title=r"$\{\dot\gamma_0,\ P_0,\ R\}$", **kw):
    """Legend to the right of the axes (many data sets)."""
    args = dict(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0,
                fontsize=7, title=title, title_fontsize=7)
    args.update(kw)
    # Data sets first (their labels are the {gamma0, P0, R} triples), then
    # CFD points and reference lines.
    h, l = ax.get_legend_handles_labels()
    order = sorted(range(len(l)), key=lambda i: (not l[i].startswith(r"$\{"), i))
    return ax.legend([h[i] for i in order], [l[i] for i in order], **args)


_CORNERS = {  # name -> (x0, y0) of a w x h box in axes fraction, legend loc
    "upper right": lambda w, h, m: (1 - m - w, 1 - m - h),
    "upper left": lambda w, h, m: (m, 1 - m - h),
    "lower left": lambda w, h, m: (m, m),
    "lower right": lambda w, h, m: (1 - m - w, m),
}


def _axes_fraction(ax, xs, ys):
    ax.autoscale_view()
    out = []
    for lim, scale, v in ((ax.get_xlim(), ax.get_xscale(), xs),
                          (ax.get_ylim(), ax.get_yscale(), ys)):
        v = np.asarray(v, float)
        lo, hi = lim
        if scale == "log":
            with np.errstate(divide="ignore", invalid="ignore"):
                v, lo, hi = np.log10(v), np.log10(lo), np.log10(hi)
        out.append((v - lo) / (hi - lo))
    return out


def corners_by_emptiness(ax, xs, ys, w, h, margin=0.03, exclude=()):
    """Corner names ordered by how few of the points (xs, ys) a w x h box
    (axes fraction) there would cover."""
    fx, fy = _axes_fraction(ax, xs, ys)
    ok = np.isfinite(fx) & np.isfinite(fy)
    fx, fy = fx[ok], fy[ok]
    pad = 0.03
    ranked = []
    for i, (name, at) in enumerate(_CORNERS.items()):
        if name in exclude:
            continue
        x0, y0 = at(w, h, margin)
        n = int(((fx > x0 - pad) & (fx < x0 + w + pad) &
                 (fy > y0 - pad) & (fy < y0 + h + pad)).sum())
        ranked.append((n, i, name))
    return [name for _, _, name in sorted(ranked)]


def place_inset(ax, xs, ys, w=0.38, h=0.36, margin=0.04, exclude=()):
    """An inset axes in the corner of ``ax`` covering the fewest points;
    returns (inset, corner name)."""
    corner = corners_by_emptiness(ax, xs, ys, w, h, margin, exclude)[0]
    x0, y0 = _CORNERS[corner](w, h, margin)
    # Leave room for the inset's own tick labels on its left and bottom.
    lx = 0.1 if corner.endswith("left") else 0.0
    ly = 0.1 if corner.startswith("lower") else 0.0
    ins = ax.inset_axes([x0 + lx, y0 + ly, w - lx, h - ly])
    return ins, corner
