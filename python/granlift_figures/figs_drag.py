"""Drag figures: 6 (C_D vs Re_i) and 7 (lift-to-drag ratio).

C_D, Re_i and -F_L/F_D with their errors are columns of results.csv
(drag_law.*, scaled.lift_to_drag*), computed by the C++ run summary.
"""
import numpy as np
import matplotlib.pyplot as plt

from . import style
from .common import LABEL_USS, errorbars, new_figure, outside_legend, place_inset
from .data import DataError
from .registry import Skip, figure

# The fluid.csv columns of the CFD points of figure 6.
CFD_DRAG_LAW = ("reynolds", "drag_coefficient")


def _drag_sets(ctx, need):
    """Fixed, non-rotating sets at u_s > 0 with finite ``need`` attributes."""
    sets = ctx.study.sets(lambda r: r.motion == "fixed" and r.rotation == "none",
                          need=("slip",) + need)
    sets = [s.where(lambda r: r.slip > 0) for s in sets]
    return [s for s in sets if len(s)]


def _ordered(sets):
    return sorted(sets, key=lambda s: (not s.is_base_flow(), s.key.shear_rate,
                                       s.key.pressure, s.key.size_ratio))


@figure("fig6", "drag coefficient C_D vs Re_i with 8/Re and 24/Re")
def fig6(ctx):
    fl = ctx.study.fluid()
    cfd_missing = [] if fl is None else [c for c in CFD_DRAG_LAW if c not in fl]
    has_cfd = fl is not None and not cfd_missing
    why = ("no rows with a fixed non-rotating intruder, u_s > 0 and drag_law.reynolds, "
           "drag_law.drag_coefficient values")
    try:
        sets = _drag_sets(ctx, ("reynolds", "drag_coefficient"))
    except DataError as e:  # an older table without the drag_law columns
        if not has_cfd:
            raise
        sets, why = [], str(e)
    if not sets:
        if not has_cfd:
            raise Skip(why)
        ctx.note("fig6: no DEM drag rows (%s); CFD points only" % why)
    fig, ax = new_figure(height=2.8)
    allre = []
    for s in _ordered(sets):
        col, mk = style.set_style(s.key)
        re = s.col("reynolds")
        allre.extend(re)
        errorbars(ax, re, s.col("drag_coefficient"), s.col("drag_coefficient_sem"), col, mk,
                  label=style.set_label(s.key))
    if has_cfd:
        re, cd = fl["reynolds"], fl["drag_coefficient"]
        ok = (fl["slip_velocity"] > 0) & np.isfinite(re) & np.isfinite(cd)
        allre.extend(re[ok])
        ax.plot(re[ok], cd[ok], label="CFD", **style.cfd_kwargs(style.BLACK))
    elif fl is None:
        ctx.note("fig6: no CFD points (no fluid/fluid.csv)")
    else:
        ctx.note("fig6: no CFD points (fluid/fluid.csv has no column(s) %s)"
                 % ", ".join(cfd_missing))
    allre = np.array([x for x in allre if np.isfinite(x) and x > 0])
    if allre.size == 0:
        plt.close(fig)
        raise Skip("no DEM drag rows and no CFD drag at u_s > 0")
    lo, hi = allre.min() / 2, allre.max() * 2
    grid = np.geomspace(lo, hi, 50)
    ax.plot(grid, 24 / grid, color="0.25", lw=0.9, ls="-", label=r"$24/Re_\mathrm{i}$",
            zorder=1)
    ax.plot(grid, 8 / grid, color="0.25", lw=0.9, ls="--", label=r"$8/Re_\mathrm{i}$",
            zorder=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(lo, hi)
    ax.set_xlabel(r"$Re_\mathrm{i}$")
    ax.set_ylabel(r"$C_\mathrm{D}$")
    outside_legend(ax)
    ctx.save(fig, "fig6_drag_coefficient")


@figure("fig7", "lift-to-drag ratio -F_L/F_D vs u*_s, inset u*_s < 0.3")
def fig7(ctx):
    sets = _drag_sets(ctx, ("lift_to_drag",))
    if not sets:
        raise Skip("no rows with a fixed non-rotating intruder, u_s > 0 and a "
                   "scaled.lift_to_drag value")
    fig, ax = new_figure(height=2.8)
    style.zero_line(ax)
    small = [s.where(lambda r: r.slip_scaled < 0.3) for s in sets]
    want_inset = any(len(s) for s in small)
    if not want_inset:
        ctx.note("fig7: inset omitted, no points with u*_s < 0.3")
    ins = None
    px, py = [], []
    for s in _ordered(sets):
        px.extend(s.col("slip_scaled"))
        py.extend(s.col("lift_to_drag"))
    ax.plot(px, py, ls="none")  # sets the limits before the inset is placed
    if want_inset:
        ins, _ = place_inset(ax, px, py, w=0.45, h=0.45)
    for s in _ordered(sets):
        col, mk = style.set_style(s.key)
        r, e = s.col("lift_to_drag"), s.col("lift_to_drag_sem")
        x = s.col("slip_scaled")
        errorbars(ax, x, r, e, col, mk, label=style.set_label(s.key))
        if ins is not None:
            m = x < 0.3
            if m.any():
                errorbars(ins, x[m], r[m], e[m], col, mk, ms=3, elinewidth=0.5)
    ax.set_xlabel(LABEL_USS)
    ax.set_ylabel(r"$-F_\mathrm{L}/F_\mathrm{D}$")
    outside_legend(ax)
    if ins is not None:
        ins.set_xlim(0, 0.3)
        ins.tick_params(labelsize=6, pad=1.5)
        ins.set_xlabel(LABEL_USS, fontsize=7, labelpad=1)
        ins.set_ylabel(r"$-F_\mathrm{L}/F_\mathrm{D}$", fontsize=7, labelpad=1)
    ctx.save(fig, "fig7_lift_drag_ratio")
