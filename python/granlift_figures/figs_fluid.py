"""Figures comparing granular lift with fluid lift: 11c."""
import numpy as np

from . import style
from .common import (LABEL_FL, LABEL_US, errorbars, finite_curve, new_figure, outside_legend,
                     theory_curves, top_scaled_axis)
from .figs_lift import main_set_or_skip
from .registry import Skip, figure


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
