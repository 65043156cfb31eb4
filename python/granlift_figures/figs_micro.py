"""Microstructure figures (He et al. JFM Sec. 3.4-3.5) from the per-case
outputs of ``granlift run`` (micro_data) and the fluid analogue in DIR/fluid
(fluid_data); the maps are drawn by sphere_maps.

fig9     pressure field + pathlines (dots every 0.05 s; granular pathlines.csv,
         fluid fluid_pathlines_<u>.csv, both integrated by the C++), zero-velocity line
         z = u_s/gamma0, controller-free circle (3 d_i), phi inset with the
         phi = 0.3 contour; one column per u*_s
fig10    pressure P on the intruder surface per u*_s
fig11a   particles cut by the y = y_i plane (last snapshot, largest u*_s)
fig12bg  tau_z (b-d) and P_z (e-g) for omega*_0 = 0, +1, -1 (rotation cases)
fig13    sigma_z on the intruder per u*_s (tex label "sigmaz")
fig14    tau_z (top row, "sigmazt") and P_z (bottom row, "sigmazn") per u*_s

Figures 9, 10, 13 and 14 add a fluid (CFD) row under each granular row when
DIR/fluid has fluid_surface_<u>.csv / fluid_field_<u>.csv; columns are u*_s,
granular and fluid matched by it (micro_data.granular_and_fluid).
"""
import glob
import math
import os

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.colors import TwoSlopeNorm
from matplotlib.patches import Circle

from . import style
from .fluid_data import HOW
from .micro_data import (field_grid, granular_and_fluid, micro_cases, read_pathlines,
                         read_surface, read_vtp_particles)
from .registry import Skip, figure
from .sphere_maps import MapRow, blank_axes, label_two_slope, sphere_row, sphere_rows


def _rows_for(ctx, name, specs):
    """Rows granular/fluid per (col, label, mode) spec; column titles."""
    keys, g, fl, f = granular_and_fluid(ctx, name)
    titles = [r"$u^*_\mathrm{s}=%g$" % k for k in keys]
    gs = [read_surface(g[k]) if k in g else None for k in keys] if g else None
    fs = [fl.surface(f[k]) if k in f else None for k in keys] if f else None
    rows = []
    two = gs is not None and fs is not None
    for col, lab, mode in specs:
        if gs is not None:
            rows.append(MapRow(gs, col, lab, mode,
                               "granular (DEM)" if two else ""))
        if fs is not None:
            fmode = "signed" if mode == "seq" else mode
            rows.append(MapRow(fs, col, lab, fmode, "fluid (CFD)"))
    return rows, titles


@figure("fig10", "pressure P on the intruder surface vs u*_s (granular; fluid row from fluid/)")
def fig10(ctx):
    rows, titles = _rows_for(ctx, "fig10", [("pressure", r"$P$", "seq")])
    sphere_rows(ctx, rows, titles, "fig10_surface_pressure")


@figure("fig13", "net vertical stress sigma_z on the intruder vs u*_s (granular; fluid row)")
def fig13(ctx):
    rows, titles = _rows_for(ctx, "fig13", [("sigma_z", r"$\sigma_z$", "div")])
    sphere_rows(ctx, rows, titles, "fig13_surface_sigma_z")


@figure("fig14", "vertical shear tau_z and normal P_z on the intruder vs u*_s (granular; fluid)")
def fig14(ctx):
    rows, titles = _rows_for(ctx, "fig14", [("tau_z", r"$\tau_z$", "div"),
                                            ("P_z", r"$P_z$", "div")])
    sphere_rows(ctx, rows, titles, "fig14_surface_tau_z_P_z")


@figure("fig12bg", "tau_z and P_z on the intruder for omega*_0 = 0, +1, -1 at u*_s = 2")
def fig12bg(ctx):
    cases = micro_cases(ctx, "surface.csv")
    if not cases:
        raise Skip("no case directory with surface.csv")
    target = 2.0
    near = [c for c in cases if abs(c.slip_scaled - target) < 1e-6] or \
        [min(cases, key=lambda c: abs(c.slip_scaled - target))]
    us = near[0].slip_scaled
    pick = []
    for want in (0.0, 1.0, -1.0):
        m = [c for c in cases if abs(c.slip_scaled - us) < 1e-6 and
             (c.rotation == "imposed" and abs(c.omega - want) < 1e-9 or
              want == 0.0 and c.rotation == "none")]
        if m:
            pick.append((want, m[0]))
    if len(pick) < 2:
        raise Skip("needs u*_s = %g cases with rotation none and imposed omega*_0 = +-1 "
                   "(found %d)" % (us, len(pick)))
    if us != target:
        ctx.note("fig12bg: drawn at u*_s = %g (no u*_s = 2 cases)" % us)
    titles = [r"$\omega^*_0=%+g$" % w if w else r"$\omega^*_0=0$" for w, _ in pick]
    sphere_row(ctx, [c for _, c in pick], ["tau_z", "P_z"], [r"$\tau_z$", r"$P_z$"],
               "fig12bg_rotation_tau_z_P_z", "", diverging=True, first_letter="b",
               titles=titles)


# ---------------------------------------------------------------- fig 9
def edges(c):
    h = np.diff(c)
    return np.concatenate([[c[0] - h[0] / 2], c[:-1] + h / 2, [c[-1] + h[-1] / 2]])


@figure("fig9", "xz pressure field and pathlines around the intruder (granular; fluid row)")
def fig9(ctx):
    keys, g, fl, f = granular_and_fluid(ctx, "fig9", need="field_xz.csv", kind="field")
    ncol = len(keys)
    nrow = (1 if g else 0) + (1 if f else 0)
    style.apply()
    fig, axes = plt.subplots(nrow, ncol, figsize=(min(style.DOUBLE_COL, 1.6 * ncol + 0.8),
                                                  2.9 * nrow), squeeze=False)
    r = 0
    if g:
        _granular_field_row(ctx, fig, axes[r], [g.get(k) for k in keys], keys,
                            "granular (DEM)" if f else None)
        r += 1
    if f:
        _fluid_field_row(ctx, fig, axes[r], fl, [f.get(k) for k in keys], keys,
                         "fluid (CFD)")
    ctx.save(fig, "fig9_flow_field")


def _empty_panel(ax, us, what):
    blank_axes(ax)
    ax.text(0.5, 0.5, "no %s case" % what, transform=ax.transAxes, ha="center",
            va="center", fontsize=7, color="0.5")
    ax.set_title(r"$u^*_\mathrm{s}=%g$" % us, fontsize=8, color="0.5")


def _granular_field_row(ctx, fig, axes, cases, keys, label):
    present = [c for c in cases if c is not None]
    grids = {id(c): field_grid(c) for c in present}
    g0 = grids[id(present[0])][2]
    pmax = max(float(np.nanmax(grids[id(c)][2]["pressure"])) for c in present) or 1.0
    dense = g0["packing_fraction"] > 0.3
    norm = plt.Normalize(0.0, min(pmax, 3.0 * np.nanmedian(g0["pressure"][dense]))
                         if np.any(dense) else pmax)
    z0 = {id(c): c.zero_velocity_z / c.d for c in present}  # in d
    z0_max = max(abs(v) for v in z0.values())
    ends = (id(present[0]), id(present[-1]))
    im = None
    first = True
    for k, c in enumerate(cases):
        ax = axes[k]
        if c is None:
            _empty_panel(ax, keys[k], "granular")
            continue
        xs, zs, g = grids[id(c)]
        d, R = c.d, c.size_ratio
        # Tall enough for the zero-velocity line of the largest slip shown.
        zfield = 0.5 * (zs[-1] - zs[0]) / d
        zlim = min(zfield, max(2.5 * R + 1, 1.15 * z0_max + 1))
        xlim = min(0.5 * (xs[-1] - xs[0] + (xs[1] - xs[0])) / d, 2.5 * R + 1)
        im = ax.pcolormesh(edges(xs) / d, edges(zs) / d, g["pressure"], cmap="Reds", norm=norm,
                           shading="flat", rasterized=True)
        if c.has("pathlines.csv"):
            _draw_pathlines(ax, read_pathlines(c), d)
        else:
            ctx.note("fig9: %s has no pathlines.csv" % c.name)
        if id(c) in ends:
            ax.add_patch(Circle((0, 0), c.exclusion * R, fill=False, ls="--", lw=0.8,
                                color="orange", zorder=4))
        first = _field_axes(ax, R, z0[id(c)], xlim, zlim, c.slip_scaled, label, first)
        # Inset: packing fraction near the intruder, phi = 0.3 contour white.
        ins = ax.inset_axes([0.6, 0.02, 0.38, 0.3])
        ext = 1.2 * R
        ins.pcolormesh(edges(xs) / d, edges(zs) / d, g["packing_fraction"], cmap="viridis",
                       vmin=0, vmax=0.65, shading="flat", rasterized=True)
        xc, zc = np.meshgrid(xs / d, zs / d)
        try:
            ins.contour(xc, zc, g["packing_fraction"], levels=[0.3], colors="w", linewidths=0.6)
        except ValueError:
            pass
        ins.add_patch(Circle((0, 0), R / 2, fill=False, color="k", lw=0.4))
        ins.set_xlim(-ext, ext)
        ins.set_ylim(-ext, ext)
        ins.set_aspect("equal")
        ins.set_xticks([])
        ins.set_yticks([])
    cb = fig.colorbar(im, ax=list(axes), shrink=0.8, pad=0.02)
    cb.set_label(r"$P$ (Pa)")


def _draw_pathlines(ax, lines, d):
    """Pathlines [(t, x, z)] in units of d, with dots every 0.05 s."""
    for t, x, z in lines:
        ax.plot(x / d, z / d, "k-", lw=0.4)
        dots = np.abs(t / 0.05 - np.round(t / 0.05)) < 1e-6
        ax.plot(x[dots] / d, z[dots] / d, "k.", ms=1.2)


def _field_axes(ax, R, z0, xlim, zlim, us, label, first):
    """The common dress of a fig9 panel (lengths in d): the intruder, the
    zero-velocity line z0 of the undisturbed flow, limits, title, and the z
    label on the first panel of a row only. Returns `first` for the next panel."""
    ax.add_patch(Circle((0, 0), R / 2, color="0.6", zorder=3))
    if abs(z0) < zlim:
        ax.axhline(z0, color="m", lw=0.8)
    ax.set_xlim(-xlim, xlim)
    ax.set_ylim(-zlim, zlim)
    ax.set_aspect("equal")
    ax.set_title(r"$u^*_\mathrm{s}=%g$" % us, fontsize=8)
    ax.set_xlabel(r"$x/d$")
    if first:
        ax.set_ylabel(r"$z/d$" if not label else label + "\n" + r"$z/d$")
        return False
    ax.tick_params(labelleft=False)
    return first


def _fluid_field_row(ctx, fig, axes, fl, slips, keys, label):
    """Fluid pressure (white at P = 0, blue below) from fluid_field_<u>.csv
    and pathlines from fluid_pathlines_<u>.csv (both granlift fluid); lengths
    in units of the bed diameter d of the case (fluid.csv), as the paper
    does (d = 5 mm)."""
    d, R = fl.d, fl.size_ratio
    present = [(k, u) for k, u in zip(keys, slips) if u is not None]
    fields = {u: fl.field(u) for _, u in present}
    allp = np.concatenate([fields[u][2]["p"][np.isfinite(fields[u][2]["p"])]
                           for _, u in present])
    lo, hi = float(np.percentile(allp, 0.5)), float(np.percentile(allp, 99.5))
    hi = hi if hi > 0 else 1.0
    if lo < 0:
        norm, cmap = TwoSlopeNorm(vmin=lo, vcenter=0.0, vmax=hi), "RdBu_r"
    else:
        norm, cmap = plt.Normalize(0.0, hi), "Reds"
    # Zero velocity of the undisturbed (fluid) flow, u_s/gamma0, per slip.
    z0 = {u: u / fl.gamma0 for _, u in present}
    z0_max = max(abs(v) for v in z0.values()) / d
    im = None
    first = True
    for k, u in zip(keys, slips):
        ax = axes[keys.index(k)]
        if u is None:
            _empty_panel(ax, k, "fluid")
            continue
        xs, zs, g = fields[u]
        zfield = 0.5 * (zs[-1] - zs[0]) / d
        zlim = min(zfield, max(2.5 * R + 1, 1.15 * z0_max + 1))
        xlim = min(0.5 * (xs[-1] - xs[0]) / d, 2.5 * R + 1)
        im = ax.pcolormesh(edges(xs) / d, edges(zs) / d, np.ma.masked_invalid(g["p"]),
                           cmap=cmap, norm=norm, shading="flat", rasterized=True)
        lines = fl.pathlines(u)
        if lines is None:
            ctx.note("fig9: fluid u_s = %g has no fluid_pathlines_%g.csv (%s)" % (u, u, HOW))
        else:
            _draw_pathlines(ax, lines, d)
        first = _field_axes(ax, R, z0[u] / d, xlim, zlim, k, label, first)
    cb = fig.colorbar(im, ax=list(axes), shrink=0.8, pad=0.02,
                      extend="both" if lo < 0 else "max")
    label_two_slope(cb, norm)
    cb.set_label(r"$P$ (Pa)")
    ctx.note("fig9: fluid row R = %.3g, lengths in d = %g m (fluid.csv), pathlines "
             "from fluid_pathlines_<u>.csv" % (R, d))


# ---------------------------------------------------------------- fig 11a
@figure("fig11a", "particles in the y = y_i plane (snapshot), largest u*_s")
def fig11a(ctx):
    cases = [c for c in micro_cases(ctx, "snapshots.pvd") if c.rotation == "none"]
    if not cases:
        raise Skip("no case with snapshots (set output.snapshot_interval > 0)")
    c = cases[-1]
    snaps = sorted(glob.glob(os.path.join(c.path, "snapshots", "snap_*.vtp")))
    if not snaps:
        raise Skip("%s: snapshots.pvd but no snapshots/snap_*.vtp" % c.name)
    a = read_vtp_particles(snaps[-1])
    pts, rad, kind = a["points"], a["radius"], a["kind"]
    ii = np.where(kind == 2)[0]
    if len(ii) == 0:
        raise Skip("%s: no intruder in the snapshot" % c.name)
    ci = pts[ii[0]]
    d = c.d
    dy = pts[:, 1] - ci[1]
    style.apply()
    fig, ax = plt.subplots(figsize=(style.SINGLE_COL, style.SINGLE_COL * 0.8))
    # Periodic y: the snapshot is wrapped; cut through the plane y = y_i.
    ext = 2.5 * c.size_ratio
    for q in range(len(rad)):
        if abs(dy[q]) >= rad[q]:
            continue
        rc = math.sqrt(rad[q] ** 2 - dy[q] ** 2)
        x = (pts[q, 0] - ci[0]) / d
        z = (pts[q, 2] - ci[2]) / d
        if abs(x) > ext + 1 or abs(z) > ext + 1:
            continue
        col = {0: "#7aa6d6", 1: "0.3", 2: "#d95f02"}.get(int(kind[q]), "k")
        ax.add_patch(Circle((x, z), rc / d, color=col, lw=0))
    ax.set_xlim(-ext, ext)
    ax.set_ylim(-ext, ext)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$x/d$")
    ax.set_ylabel(r"$z/d$")
    ax.set_title(r"(a) $y=y_\mathrm{i}$ slice, $u^*_\mathrm{s}=%g$ (%s)"
                 % (c.slip_scaled, os.path.basename(snaps[-1])), fontsize=8)
    ctx.save(fig, "fig11a_snapshot_slice")
