"""Drag figures: 6 (C_D vs Re_i) and 7 (lift-to-drag ratio)."""
import numpy as np
import matplotlib.pyplot as plt

from . import style
from .analysis import drag_coefficient, ratio_with_error, reynolds, viscosity
from .common import LABEL_USS, errorbars, new_figure, outside_legend, place_inset
from .data import Row
from .registry import Skip, figure


def _drag_sets(ctx):
    sets = ctx.study.sets(lambda r: r.motion == "fixed" and r.rotation == "none",
                          need=("slip", "lift", "drag"))
    sets = [s.where(lambda r: r.slip > 0 and r.drag != 0) for s in sets]
    return [s for s in sets if len(s)]


def _ordered(sets):
    return sorted(sets, key=lambda s: (not s.is_base_flow(), s.key.shear_rate,
                                       s.key.pressure, s.key.size_ratio))


@figure("fig6", "drag coefficient C_D vs Re_i with 8/Re and 24/Re")
def fig6(ctx):
    sets = _drag_sets(ctx)
    fl = ctx.study.fluid()
    if not sets:
        if fl is None or "drag" not in fl:
            raise Skip("no rows with a fixed non-rotating intruder, u_s > 0 and "
                       "measure.drag.mean")
        ctx.note("fig6: no DEM drag rows (fixed, non-rotating, u_s > 0, measure.drag.mean); "
                 "CFD points only")
    fig, ax = new_figure(height=2.8)
    allre = []
    for s in _ordered(sets):
        col, mk = style.set_style(s.key)
        r0 = s.first
        eta = np.array([viscosity(r) for r in s.rows])
        u, D, De = s.col("slip"), s.col("drag"), s.col("drag_sem")
        cd = drag_coefficient(D, r0.rho, r0.d_i, u)
        cde = drag_coefficient(De, r0.rho, r0.d_i, u)
        re = reynolds(r0.rho, r0.d_i, u, eta)
        allre.extend(re)
        errorbars(ax, re, cd, cde, col, mk, label=style.set_label(s.key))
    if fl is not None and "drag" in fl:
        base = ctx.study.base_set()
        # fluid.csv is the analogue of the base case; without base-case rows
        # the paper's base parameters (Row defaults) stand in.
        r0 = base.first if base is not None else Row({})
        eta = viscosity(r0)
        u = fl["slip_velocity"]
        ok = (u > 0) & np.isfinite(fl["drag"])
        re = reynolds(r0.rho, r0.d_i, u[ok], eta)
        allre.extend(re)
        ax.plot(re, drag_coefficient(fl["drag"][ok], r0.rho, r0.d_i, u[ok]),
                label="CFD", **style.cfd_kwargs(style.BLACK))
        ctx.note("fig6: CFD points use rho, d_i and eta of the base case "
                 "(rho=%g kg/m3, d_i=%g m, eta=%.4g Pa s)" % (r0.rho, r0.d_i, eta))
    else:
        ctx.note("fig6: no CFD points (no fluid/fluid.csv with a drag column)")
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
    sets = _drag_sets(ctx)
    if not sets:
        raise Skip("no rows with a fixed non-rotating intruder, u_s > 0 and "
                   "measure.drag.mean")
    fig, ax = new_figure(height=2.8)
    style.zero_line(ax)
    small = [s.where(lambda r: r.slip_scaled < 0.3) for s in sets]
    want_inset = any(len(s) for s in small)
    if not want_inset:
        ctx.note("fig7: inset omitted, no points with u*_s < 0.3")
    ins = None
    px, py = [], []
    for s in _ordered(sets):
        r, e = ratio_with_error(s.col("lift"), s.col("lift_sem"), s.col("drag"),
                                s.col("drag_sem"))
        px.extend(s.col("slip_scaled"))
        py.extend(r)
    ax.plot(px, py, ls="none")  # sets the limits before the inset is placed
    if want_inset:
        ins, _ = place_inset(ax, px, py, w=0.45, h=0.45)
    for s in _ordered(sets):
        col, mk = style.set_style(s.key)
        r, e = ratio_with_error(s.col("lift"), s.col("lift_sem"), s.col("drag"),
                                s.col("drag_sem"))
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
