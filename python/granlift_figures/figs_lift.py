"""Lift-force figures: 2, 4a-c, 5a-b, 12a and A1."""
import math

import numpy as np

from . import style
from .common import (BASE_TXT, LABEL_FL, LABEL_FLS, LABEL_US, LABEL_USS,
                     corners_by_emptiness, errorbars, finite_curve, main_set_or_skip,
                     new_figure, panel_letter, pick_flow, place_inset, theory_curves,
                     top_scaled_axis)
from .data import flow_of
from .registry import Skip, figure

@figure("fig2", "F_L vs u_s, base set, with Saffman and Shi-Rzehak fluid lift")
def fig2(ctx):
    s = main_set_or_skip(ctx, "fig2", nonneg=False)
    u, F, e = s.col("slip"), s.col("lift"), s.col("lift_sem")
    fig, ax = new_figure(height=2.7)
    style.zero_line(ax)
    lo, hi = min(0.0, u.min()), max(u.max(), 0.0)
    pad = 0.03 * (hi - lo or 1.0)
    curves, why = theory_curves(ctx, s.first, lo, hi + pad)
    c = finite_curve(curves, "lift_saffman")
    if c:
        ax.plot(*c, color=style.SAFFMAN, lw=1.1, label="Saffman (1965)", zorder=2)
    c2 = finite_curve(curves, "lift_shi_rzehak")
    if c2:
        ax.plot(*c2, color=style.SHI_RZEHAK, lw=1.1, label="Shi & Rzehak (2019)",
                zorder=2)
    if why:
        ctx.note("fig2: fluid theory curves omitted (%s)" % why)
    fl = ctx.study.fluid()
    if fl is not None and "lift" in fl:
        ok = np.isfinite(fl["lift"])
        ax.plot(fl["slip_velocity"][ok], fl["lift"][ok], label="CFD",
                **style.cfd_kwargs(style.BLACK))
    else:
        ctx.note("fig2: no CFD points (no fluid/fluid.csv with a lift column)")
    errorbars(ax, u, F, e, style.BLACK, "o", label="DEM")
    ax.set_xlim(lo - pad, hi + pad)
    ax.set_xlabel(LABEL_US)
    ax.set_ylabel(LABEL_FL)
    top_scaled_axis(ax, s.first.velocity_scale)
    px, py = list(u), list(F)
    for cv in (c, c2):
        if cv:
            px.extend(cv[0])
            py.extend(cv[1])
    ax.legend(loc=corners_by_emptiness(ax, px, py, 0.42, 0.3)[0])
    ctx.save(fig, "fig2_lift_vs_slip")


_FIG4_PANELS = (
    ("a", "shear_rate", ("pressure", "size_ratio")),
    ("b", "pressure", ("shear_rate", "size_ratio")),
    ("c", "size_ratio", ("shear_rate", "pressure")),
)


def _panel_sets(ctx, held):
    out = []
    for s in ctx.study.fixed_nonrotating_sets():
        if all(abs(getattr(s.key, h) - style.BASE[h]) < 1e-9 for h in held):
            out.append(s)
    return out


def _sort_sets(sets, vary):
    return sorted(sets, key=lambda s: getattr(s.key, vary))


@figure("fig4", "F_L vs u_s varying (a) shear rate, (b) pressure, (c) size ratio")
def fig4(ctx):
    panels = [(letter, vary, _sort_sets(_panel_sets(ctx, held), vary))
              for letter, vary, held in _FIG4_PANELS]
    if not any(sets for _, _, sets in panels):
        raise Skip("no rows with a fixed non-rotating intruder that vary shear rate, "
                   "pressure or size ratio about %s" % BASE_TXT)
    # Common horizontal range: that of panels (b) and (c) when they have data
    # (the paper leaves two gamma0 = 10 points beyond 1.25 m/s out of (a)).
    bc = [s.col("slip").max() for _, _, sets in panels[1:] for s in sets]
    allu = [s.col("slip").max() for _, _, sets in panels for s in sets]
    umax = max(bc) if bc else max(allu)
    umin = min(0.0, min(s.col("slip").min() for _, _, sets in panels for s in sets))
    pad = 0.04 * (umax - umin or 1.0)
    fig, axes = new_figure(width=style.DOUBLE_COL, height=2.3, ncols=3, sharey=True)
    hidden = 0
    for ax, (letter, vary, sets) in zip(axes, panels):
        style.zero_line(ax)
        for s in sets:
            col, mk = style.set_style(s.key)
            u, F, e = s.col("slip"), s.col("lift"), s.col("lift_sem")
            keep = u <= umax + pad
            hidden += int((~keep).sum())
            errorbars(ax, u[keep], F[keep], e[keep], col, mk,
                      label=style.set_label(s.key, vary), lw=0.6, ls="-")
        ax.set_xlim(umin - pad, umax + pad)
        ax.set_xlabel(LABEL_US)
        panel_letter(ax, letter, x=0.0, y=1.02)
        if sets:
            ax.legend(loc="upper right")
        else:
            ax.text(0.5, 0.5, "no data", transform=ax.transAxes, ha="center",
                    color="0.5")
            ctx.note("fig4%s: no data sets varying %s" % (letter, vary))
    axes[0].set_ylabel(LABEL_FL)
    if hidden:
        ctx.note("fig4: %d point(s) beyond u_s = %.3g m/s not shown, to keep the "
                 "axes common (as in the paper)" % (hidden, umax + pad))
    fig.subplots_adjust(wspace=0.08)
    ctx.save(fig, "fig4_lift_vs_slip_parameters")


def _usable(fit):
    """Why a fits.csv row cannot place a set in figure 5b, or None."""
    if not (math.isfinite(fit.lift_max) and fit.lift_max > 0):
        return "no positive lift maximum"
    if not (math.isfinite(fit.zero_crossing_slip) and fit.zero_crossing_slip > 0):
        return "no zero crossing of F_L"
    return None


@figure("fig5", "scaled lift (a) F*_L vs u*_s; (b) F_L/F_L,max vs u_s/u_s,F=0")
def fig5(ctx):
    sets = ctx.study.fixed_nonrotating_sets()
    if not sets:
        raise Skip("no rows with a fixed non-rotating intruder")
    fits = ctx.study.fits()
    fig, (a, b) = new_figure(width=style.DOUBLE_COL, height=2.8, ncols=2)
    style.zero_line(a)
    style.zero_line(b)
    ordered = sorted(sets, key=lambda s: (not s.is_base_flow(), s.key.shear_rate,
                                          s.key.pressure, s.key.size_ratio))
    inset_pts = []
    bx, by = [], []
    for s in ordered:
        col, mk = style.set_style(s.key)
        lab = style.set_label(s.key)
        errorbars(a, s.col("slip_scaled"), s.col("lift_scaled"),
                  s.col("lift_scaled_sem"), col, mk, label=lab)
        if fits is None:
            continue
        fit = fits.get(s.key)
        why = "not in fits.csv" if fit is None else _usable(fit)
        if why:
            note = fit.fit_note if fit is not None and fit.fit_note else ""
            ctx.note("fig5b: set %s left out (%s%s)" % (
                style.set_text(s.key), why, "; fits.csv: " + note if note else ""))
            continue
        # The normalisation of panel (b): points over the set's fitted values.
        x = s.col("slip") / fit.zero_crossing_slip
        y = s.col("lift") / fit.lift_max
        errorbars(b, x, y, s.col("lift_sem") / fit.lift_max, col, mk, label=lab)
        bx.extend(x)
        by.extend(y)
        inset_pts.append((fit.inertial_number, fit.zero_crossing_slip_scaled,
                          fit.zero_crossing_slip_scaled_sem, col, mk))
    a.set_xlabel(LABEL_USS)
    a.set_ylabel(LABEL_FLS)
    handles, labels = a.get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", ncol=min(5, len(labels)),
               bbox_to_anchor=(0.5, 0.0), fontsize=7, columnspacing=1.2,
               title=r"$\{\dot\gamma_0,\ P_0,\ R\}$", title_fontsize=7)
    panel_letter(a, "a", x=-0.16)
    b.set_xlabel(r"$u_\mathrm{s}/u_{\mathrm{s},F_\mathrm{L}=0}$")
    b.set_ylabel(r"$F_\mathrm{L}/F_\mathrm{L,max}$")
    panel_letter(b, "b", x=-0.16)
    if inset_pts:
        ctx.note("fig5b: F_L,max and u_s,F_L=0 from fits.csv")
        ins, _ = place_inset(b, bx, by, w=0.4, h=0.4)
        for I, us0, us0e, col, mk in inset_pts:
            ins.errorbar([I], [us0], yerr=[us0e if math.isfinite(us0e) else 0.0],
                         color=col, marker=mk, mfc="white", mec=col, ls="none", ms=3.5,
                         mew=0.8, elinewidth=0.5, capsize=1.0)
        ins.set_xlabel(r"$I$", fontsize=7, labelpad=1)
        ins.set_ylabel(r"$u^*_{\mathrm{s},F_\mathrm{L}=0}$", fontsize=7, labelpad=2)
        ins.tick_params(labelsize=6, pad=1.5)
        ins.margins(0.15)
    else:
        why = ("no fits.csv in the study directory (the C++ gather of granlift sweep "
               "writes it)" if fits is None else
               "no data set has both a lift maximum and a zero crossing in fits.csv")
        b.text(0.5, 0.5, "no fits.csv" if fits is None else
               "no set with a lift maximum\nand a zero crossing",
               transform=b.transAxes, ha="center", va="center", color="0.5")
        ctx.note("fig5b: " + why)
    fig.subplots_adjust(wspace=0.3)
    ctx.save(fig, "fig5_scaled_lift")


@figure("fig12a", "F*_L vs u*_s with imposed and free rotation; inset omega*")
def fig12a(ctx):
    st = ctx.study
    rot = [s for s in st.sets(lambda r: r.motion == "fixed" and r.rotation != "none")]
    if not rot:
        raise Skip("no rows with a rotating intruder (case.intruder.rotation="
                   "imposed or free)")
    rot = pick_flow(ctx, "fig12a", rot)
    sets = list(rot)
    plain = st.flow_set(flow_of(rot[0]))
    if plain is not None:
        sets.insert(0, plain)

    def order(s):
        return {"none": 0, "imposed": 1, "free": 2}.get(s.key.rotation, 3), \
            -s.key.angular_velocity_scaled
    fig, ax = new_figure(height=2.8)
    style.zero_line(ax)
    px, py = [], []
    for s in sorted(sets, key=order):
        col, mk, lab = style.rotation_style(s.key)
        errorbars(ax, s.col("slip_scaled"), s.col("lift_scaled"),
                  s.col("lift_scaled_sem"), col, mk, label=lab, lw=0.6, ls="-")
        px.extend(s.col("slip_scaled"))
        py.extend(s.col("lift_scaled"))
    ax.set_xlabel(LABEL_USS)
    ax.set_ylabel(LABEL_FLS)
    free = [s for s in sets if s.key.rotation == "free"]
    if free:
        s = free[0].finite("slip_scaled")
        w = s.col("angular_velocity_scaled")
        if s.rows and s.first.has("scaled.angular_velocity_sem"):
            we = np.array([r.num("scaled.angular_velocity_sem") for r in s.rows])
        else:
            we = np.full(len(w), np.nan)
            ctx.note("fig12a: inset without error bars (results.csv has no column "
                     "scaled.angular_velocity_sem)")
        ok = np.isfinite(w)
        if ok.any():
            ins, _ = place_inset(ax, px, py, w=0.4, h=0.38)
            ins.axhline(0, color="0.6", lw=0.4)
            errorbars(ins, s.col("slip_scaled")[ok], w[ok], we[ok], style.GREEN, "D",
                      ms=3, lw=0.5, ls="-")
            ins.set_xlabel(LABEL_USS, fontsize=7, labelpad=1)
            ins.set_ylabel(r"$\omega^*$", fontsize=7, labelpad=1)
            ins.tick_params(labelsize=6, pad=1.5)
        else:
            ctx.note("fig12a: inset omitted, no scaled.angular_velocity values")
    else:
        ctx.note("fig12a: inset omitted, no freely rotating set")
    ax.legend(loc="lower center", bbox_to_anchor=(0.5, 1.01), ncol=2,
              borderaxespad=0.0, columnspacing=1.5)
    ctx.save(fig, "fig12a_rotation")


@figure("figA1", "spring-method lift k<z_i> vs direct F_L")
def figA1(ctx):
    st = ctx.study
    spring = st.sets(lambda r: r.motion == "spring_z" and r.rotation == "none",
                     need=("slip",))
    if not spring:
        raise Skip("no rows with case.intruder.motion=spring_z")
    spring = [s.where(lambda r: math.isfinite(r.num("measure.spring_lift.mean")))
              for s in spring]
    spring = [s for s in spring if len(s)]
    if not spring:
        raise Skip("no spring_z row with a measure.spring_lift.mean value")
    s = max(pick_flow(ctx, "figA1", spring), key=len)
    k = s.col("spring_stiffness")
    # k <z_i> and its error as the run writes them (measure.spring_lift).
    fs = np.array([r.num("measure.spring_lift.mean") for r in s.rows])
    fse = np.array([r.num("measure.spring_lift.sem") for r in s.rows])
    fig, ax = new_figure(height=2.6)
    style.zero_line(ax)
    direct = st.flow_set(flow_of(s))
    if direct is not None:
        errorbars(ax, direct.col("slip"), direct.col("lift"), direct.col("lift_sem"),
                  style.BLACK, "o", label=r"direct, net contact force", lw=0.6, ls="-")
    else:
        ctx.note("figA1: no direct (fixed) lift rows to compare with")
    lab = r"virtual spring, $k\,z_\mathrm{i,s}$"
    if np.allclose(k, k[0]):
        lab += r" ($k=%s$ N/m)" % style.fmt_num(k[0])
    errorbars(ax, s.col("slip"), fs, fse, style.BLUE, "s", label=lab,
              lw=0.6, ls="-")
    ax.set_xlabel(LABEL_US)
    ax.set_ylabel(LABEL_FL)
    top_scaled_axis(ax, s.first.velocity_scale)
    ax.legend(loc="best")
    ctx.save(fig, "figA1_spring_vs_direct")
