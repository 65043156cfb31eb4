"""Figures comparing granular with fluid lift: 11c (lift curves), and the
fluid-analogue sphere maps 11b (leading hemisphere) and 15 ((P > 0, tau = 0)).
The modified lifts are fluid.csv's (granlift fluid) and granlift theory's."""
import math

import numpy as np
import matplotlib.pyplot as plt

from . import style
from .common import (LABEL_FL, LABEL_US, errorbars, finite_curve, main_set_or_skip,
                     new_figure, outside_legend, theory_curves, top_scaled_axis)
from .fluid_data import fluid_surfaces_or_reason
from .micro_data import MAX_COLUMNS, grid_of, mirrored
from .registry import Skip, figure
from .sphere_maps import MapRow, band_edges, label_two_slope, row_norm, sphere_rows, sphere_view


@figure("fig11c", "modified fluid lift (leading hemisphere, P>0 & tau=0) vs granular")
def fig11c(ctx):
    s = main_set_or_skip(ctx, "fig11c")
    u = s.col("slip")
    hi = u.max() * 1.03 or 0.1
    curves, why = theory_curves(ctx, s.first, 0.0, hi)
    fl = ctx.study.fluid()
    has_cfd = fl is not None and any(c in fl for c in
                                     ("lift_leading_hemisphere", "lift_positive_pressure"))
    if curves is None and not has_cfd:
        raise Skip("no fluid lift to compare with: no fluid/fluid.csv and no theory "
                   "curves (%s)" % why)
    if why:
        ctx.note("fig11c: Stokes/Shi-Rzehak curves omitted (%s)" % why)
    fig, ax = new_figure(height=2.8)
    style.zero_line(ax)
    for col, colour, lab in (
            ("lift_shi_rzehak", style.SHI_RZEHAK, "fluid theory (Shi & Rzehak)"),
            ("lift_leading_hemisphere", style.LEADING_HEMISPHERE,
             "Stokes, leading hemisphere"),
            ("lift_positive_pressure", style.POSITIVE_PRESSURE,
             r"Stokes, $(P>0,\tau=0)$")):
        c = finite_curve(curves, col)
        if c:
            ls = "-" if col == "lift_shi_rzehak" else "--"
            ax.plot(*c, color=colour, lw=1.0, ls=ls, label=lab, zorder=2)
    if has_cfd:
        uf = fl["slip_velocity"]
        for col, colour, lab in (
                ("lift", style.SHI_RZEHAK, "CFD"),
                ("lift_leading_hemisphere", style.LEADING_HEMISPHERE,
                 "CFD, leading hemisphere"),
                ("lift_positive_pressure", style.POSITIVE_PRESSURE,
                 r"CFD, $(P>0,\tau=0)$")):
            if col in fl:
                ok = np.isfinite(fl[col]) & (uf >= 0)
                ax.plot(uf[ok], fl[col][ok], label=lab, lw=0.7, ls="-",
                        **{k: v for k, v in style.cfd_kwargs(colour).items() if k != "ls"})
    else:
        ctx.note("fig11c: no CFD modified lifts (no fluid/fluid.csv); Stokes-theory "
                 "curves only")
    errorbars(ax, u, s.col("lift"), s.col("lift_sem"), style.BLACK, "o",
              label="granular (DEM)", lw=0.6, ls="-")
    ax.set_xlim(0, hi)
    ax.set_xlabel(LABEL_US)
    ax.set_ylabel(LABEL_FL)
    top_scaled_axis(ax, s.first.velocity_scale)
    outside_legend(ax, title=None)
    ctx.save(fig, "fig11c_modified_lift")


# ---------------------------------------------------------------- 11b, 15
# Sphere maps of the fluid analogue (DIR/fluid/fluid_surface_<u>.csv), drawn
# as the granular maps are (sphere_maps).

def _fluid_or_skip(ctx):
    fl, why = fluid_surfaces_or_reason(ctx)
    if fl is None:
        raise Skip(why)
    return fl


@figure("fig11b", "fluid pressure on the leading hemisphere, normal/tangential stress "
                  "arrows in y = 0 (u*_s = 5)")
def fig11b(ctx):
    fl = _fluid_or_skip(ctx)
    slips = fl.slips()
    u = min(slips, key=lambda v: (abs(fl.slip_scaled(v) - 5.0), -v))
    us = fl.slip_scaled(u)
    if abs(us - 5.0) > 1e-6:
        ctx.note("fig11b: drawn at u*_s = %g (no fluid u*_s = 5 surface map)" % us)
    s = fl.surface(u)
    nt, nph = grid_of(s)
    lead = s["nx"].reshape(nt, nph) > 0
    P = mirrored(s, "pressure")
    norm, cmap, extend = row_norm(P[lead], "signed")
    style.apply()
    fig, ax = plt.subplots(figsize=(style.SINGLE_COL, 0.95 * style.SINGLE_COL))
    pc = sphere_view(ax, s, "pressure", norm, cmap, mask=lead)
    # Tractions of the band next to y = 0 (mirror-averaged: at y = 0),
    # leading half, at the rim of the view (the y = 0 great circle).
    th_c = 0.5 * (band_edges(s)[:-1] + band_edges(s)[1:])
    j = int(np.argmin(np.where(th_c > np.pi / 2, th_c, np.inf)))
    ph = 2 * np.pi * (np.arange(nph) + 0.5) / nph
    k = np.sin(ph) > 0
    X, Z = np.sin(ph[k]), np.cos(ph[k])
    Pj = P[j, k]
    tx, tz = mirrored(s, "shear_x")[j, k], mirrored(s, "shear_z")[j, k]
    nmag = np.abs(Pj)
    top = max(float(nmag.max()), float(np.hypot(tx, tz).max()), 1e-300)
    scale = top / 0.6  # Pa per unit radius
    comp = Pj >= 0
    q = ax.quiver(X[comp], Z[comp], -Pj[comp] * X[comp], -Pj[comp] * Z[comp], color="#c0001a",
                  angles="xy", scale_units="xy", scale=scale, pivot="tip", width=0.007,
                  zorder=5)
    if (~comp).any():
        ax.quiver(X[~comp], Z[~comp], -Pj[~comp] * X[~comp], -Pj[~comp] * Z[~comp],
                  color="#c0001a", angles="xy", scale_units="xy", scale=scale, pivot="tail",
                  width=0.007, zorder=5)
    ax.quiver(X, Z, tx, tz, color="k", angles="xy", scale_units="xy", scale=scale,
              pivot="tail", width=0.007, zorder=6)
    ref = float("%.1g" % (0.5 * top))
    ax.quiverkey(q, 0.16, 0.06, ref, "%g Pa" % ref, labelpos="E", coordinates="axes",
                 fontproperties={"size": 7})
    ax.plot([], [], color="#c0001a", lw=1.2, label=r"normal, $-P\,\mathbf{n}$")
    ax.plot([], [], color="k", lw=1.2, label=r"tangential, $\tau$")
    ax.legend(loc="upper left", fontsize=7, handlelength=1.2, borderaxespad=0.1)
    ax.set_xlim(-1.08, 1.8)
    ax.set_ylim(-1.7, 1.7)
    ax.set_title(r"(b) fluid, leading hemisphere, $u^*_\mathrm{s}=%g$" % us, fontsize=8)
    cb = fig.colorbar(pc, ax=ax, shrink=0.75, pad=0.02, extend=extend)
    label_two_slope(cb, norm)
    cb.set_label(r"$P$ (Pa)")
    fig.text(0.02, 0.01, r"view from $-y$ ($x$ right, $z$ up); trailing half (grey) left out; "
             r"arrows: traction in $y=0$", fontsize=6)
    ctx.save(fig, "fig11b_fluid_leading_hemisphere")


@figure("fig15", "fluid sigma_z with P > 0 and tau = 0 (second modification) vs u*_s")
def fig15(ctx):
    fl = _fluid_or_skip(ctx)
    slips = fl.slips()
    if len(slips) > MAX_COLUMNS:
        idx = np.unique(np.round(np.linspace(0, len(slips) - 1, MAX_COLUMNS)).astype(int))
        ctx.note("fig15: %d slips available, %d shown" % (len(slips), len(idx)))
        slips = [slips[i] for i in idx]
    surfs = []
    for u in slips:
        s = fl.surface(u)
        # The map of the modification: only P > 0 (P absolute, P0 included)
        # pushes, and no shear (a medium that cannot pull, tau set to zero).
        s["sigma_z_pp"] = np.where(s["pressure"] > 0, s["P_z"], 0.0)
        surfs.append(s)
    notes = positive_pressure_notes(ctx, fl, slips)
    titles = [r"$u^*_\mathrm{s}=%g$" % fl.slip_scaled(u) for u in slips]
    row = MapRow(surfs, "sigma_z_pp", r"$\sigma_z$ $(P>0,\,\tau=0)$", "div",
                 "fluid (CFD)", notes=notes)
    sphere_rows(ctx, [row], titles, "fig15_fluid_sigma_z_positive_pressure")


def positive_pressure_notes(ctx, fl, slips):
    """Panel notes of figure 15: the (P > 0, tau = 0) lift of each slip as
    granlift fluid computes it (fluid.csv lift_positive_pressure)."""
    col = "lift_positive_pressure"
    if fl.table is None or col not in fl.table:
        ctx.note("fig15: panels without their lift (fluid/fluid.csv has no column %s)" % col)
        return None
    lifts = [fl.row(u, col) for u in slips]
    return [r"$F_\mathrm{L}=%.3g$ N" % v if math.isfinite(v) else "" for v in lifts]
