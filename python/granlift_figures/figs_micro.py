"""Microstructure figures (He et al. JFM §3.4-3.5) from per-case outputs of
``granlift run``: ``DIR/cases/<name>/surface.csv`` (intruder contact-stress
maps), ``field_xz.csv`` + ``pathlines.csv`` (xz flow field in the d-wide
slab) and ``snapshots/*.vtp`` (particles), with ``summary.json`` for the
case parameters.

fig9     pressure field + pathlines (dots every 0.05 s), zero-velocity line
         z/d = (R+1) u*_s, controller-free circle (3 d_i), phi inset with
         the phi = 0.3 contour; one column per u*_s
fig10    pressure P on the intruder surface per u*_s
fig11a   particles cut by the y = y_i plane (last snapshot, largest u*_s)
fig12bg  tau_z (b-d) and P_z (e-g) for omega*_0 = 0, +1, -1 (rotation cases)
fig13    sigma_z on the intruder per u*_s (tex label "sigmaz")
fig14    tau_z (top row, "sigmazt") and P_z (bottom row, "sigmazn") per u*_s

Figures 9, 10, 13 and 14 add a fluid (CFD) row under each granular row when
DIR/fluid has fluid_surface_<u>.csv / fluid_field_<u>.csv (fluid_data.py);
columns are u*_s, granular and fluid matched by it (granular_and_fluid).

Sphere maps are orthographic views from -y (x to the right, z up, as in the
xz-plane figures: the leading side, facing the incoming bed for u_s > 0, is
on the right). Each bin is drawn with the mean of itself and its mirror bin
(y -> -y, theta -> pi - theta): the flow is statistically symmetric in y,
and the average halves the noise of the front view.
"""
import glob
import json
import math
import os
import struct
import xml.etree.ElementTree as ET

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.collections import PolyCollection
from matplotlib.colors import TwoSlopeNorm
from matplotlib.patches import Circle

from . import style
from .data import DataError, read_csv, to_float
from .fluid_data import fluid_surfaces_or_reason, pathlines
from .registry import Skip, figure

MAX_COLUMNS = 6  # the paper shows u*_s = 0, 0.5, 1, 2, 3, 5


# ---------------------------------------------------------------- data
class MicroCase:
    """One case directory with microstructure outputs."""

    def __init__(self, path):
        self.path = path
        self.name = os.path.basename(path.rstrip("/"))
        self.summary = {}
        sp = os.path.join(path, "summary.json")
        if os.path.isfile(sp):
            try:
                with open(sp, encoding="utf-8") as f:
                    self.summary = json.load(f)
            except (OSError, ValueError):
                self.summary = {}
        case = self.summary.get("case", {})
        self.d = _get(case, "bed", "diameter", 0.005)
        self.size_ratio = _get(case, "intruder", "size_ratio", 3.0)
        self.d_i = self.size_ratio * self.d
        self.exclusion = _get(case, "controller", "exclusion_radius", 3.0)
        self.rotation = str(_get(case, "intruder", "rotation", "none"))
        self.omega = _get(case, "intruder", "angular_velocity_scaled", 0.0)
        self.slip_scaled = to_float(str(self.summary.get("scaled", {}).get("slip", "nan")))
        self.lift_scaled = to_float(str(self.summary.get("scaled", {}).get("lift", "nan")))

    def has(self, f):
        return os.path.isfile(os.path.join(self.path, f))

    def table(self, f, columns):
        header, rows = read_csv(os.path.join(self.path, f))
        missing = [c for c in columns if c not in header]
        if missing:
            raise DataError("%s: missing column(s) %s" % (os.path.join(self.path, f),
                                                         ", ".join(missing)))
        return {c: np.array([to_float(r[c]) for r in rows]) for c in columns}


def _get(case, sec, key, default):
    try:
        v = case[sec][key]
    except (KeyError, TypeError):
        return default
    return v if v is not None else default


def micro_cases(ctx, need):
    """Cases with the file `need`, sorted by u*_s (finite slips only)."""
    out = []
    for p in sorted(glob.glob(os.path.join(ctx.study.dir, "cases", "*"))):
        if os.path.isdir(p):
            c = MicroCase(p)
            if c.has(need) and math.isfinite(c.slip_scaled):
                out.append(c)
    return sorted(out, key=lambda c: (c.slip_scaled, c.name))


def slip_series(ctx, need, name):
    """Non-rotating cases of one size ratio (the most common), u*_s >= 0, at
    most MAX_COLUMNS spread over the range; Skip when there are none."""
    cases = [c for c in micro_cases(ctx, need) if c.rotation == "none" and c.slip_scaled >= 0]
    if not cases:
        raise Skip("no case directory with %s (granlift run writes it; cases/<name>/%s)"
                   % (need, need))
    ratios = [c.size_ratio for c in cases]
    R = max(set(ratios), key=ratios.count)
    if len(set(ratios)) > 1:
        ctx.note("%s: R = %g cases shown (the most common size ratio)" % (name, R))
    cases = [c for c in cases if c.size_ratio == R]
    # One case per slip (the first by name).
    uniq = {}
    for c in cases:
        uniq.setdefault(round(c.slip_scaled, 6), c)
    cases = [uniq[k] for k in sorted(uniq)]
    if len(cases) > MAX_COLUMNS:
        idx = np.unique(np.round(np.linspace(0, len(cases) - 1, MAX_COLUMNS)).astype(int))
        ctx.note("%s: %d slips available, %d shown" % (name, len(cases), len(idx)))
        cases = [cases[i] for i in idx]
    return cases


def read_surface(case):
    cols = ["theta", "phi", "nx", "ny", "nz", "area", "pressure", "shear_x", "shear_y",
            "shear_z", "P_z", "tau_z", "sigma_z"]
    return case.table("surface.csv", cols)


def grid_of(s):
    """(n_theta, n_phi) of an equal-area surface table in row order."""
    th = s["theta"]
    n_theta = len(np.unique(np.round(th, 9)))
    if n_theta == 0 or len(th) % n_theta:
        raise DataError("surface.csv: not a theta x phi grid")
    return n_theta, len(th) // n_theta


def mirrored(s, col):
    """col averaged with the mirror bin (theta -> pi - theta); the row order
    is theta-major (band j, sector k)."""
    nt, nph = grid_of(s)
    v = s[col].reshape(nt, nph)
    return 0.5 * (v + v[::-1, :])


# ---------------------------------------------------------------- sphere maps
def band_edges(s):
    """theta band edges of a surface table (theta-major rows, bands of equal
    theta). From the band areas, so both the granular equal-area bins and the
    fluid solver's uniform-theta cells come out right: a band's area is
    2 pi a^2 (cos t0 - cos t1)."""
    nt, nph = grid_of(s)
    band = s["area"].reshape(nt, nph).sum(axis=1)
    total = band.sum()
    if not (np.all(np.isfinite(band)) and total > 0):
        ct = 1.0 - 2.0 * np.arange(nt + 1) / nt  # equal-area fallback
    else:
        ct = 1.0 - 2.0 * np.concatenate([[0.0], np.cumsum(band)]) / total
    return np.arccos(np.clip(ct, -1, 1))


def sphere_view(ax, s, col, norm, cmap, mask=None, masked_colour="0.88"):
    """Orthographic view from -y of the y < 0 hemisphere (x right, z up).
    ``mask`` (n_theta x n_phi, bool) marks the bins to colour; the others
    are drawn in ``masked_colour``."""
    nt, nph = grid_of(s)
    v = mirrored(s, col)
    # The front hemisphere is theta > pi/2.
    th_e = band_edges(s)
    ph_e = 2 * np.pi * np.arange(nph + 1) / nph
    polys, vals, grey = [], [], []
    for j in range(nt):
        if th_e[j + 1] <= np.pi / 2 + 1e-12:
            continue  # back hemisphere (drawn through the mirror average)
        t0 = max(th_e[j], np.pi / 2)
        t1 = th_e[j + 1]
        for k in range(nph):
            p0, p1 = ph_e[k], ph_e[k + 1]
            ts = np.linspace(t0, t1, 6)
            ps = np.linspace(p0, p1, 6)
            edge = ([(t0, p) for p in ps] + [(t, p1) for t in ts[1:]] +
                    [(t1, p) for p in ps[::-1][1:]] + [(t, p0) for t in ts[::-1][1:]])
            poly = [(math.sin(t) * math.sin(p), math.sin(t) * math.cos(p)) for t, p in edge]
            if mask is not None and not mask[j, k]:
                grey.append(poly)
            else:
                polys.append(poly)
                vals.append(v[j, k])
    if grey:
        ax.add_collection(PolyCollection(grey, facecolors=masked_colour, edgecolors="face",
                                         linewidths=0.2))
    pc = PolyCollection(polys, array=np.array(vals), cmap=cmap, norm=norm,
                        edgecolors="face", linewidths=0.2)
    ax.add_collection(pc)
    ax.add_patch(Circle((0, 0), 1.0, fill=False, lw=0.6, color="k"))
    ax.set_xlim(-1.05, 1.05)
    ax.set_ylim(-1.05, 1.05)
    ax.set_aspect("equal")
    blank_axes(ax)
    return pc


def blank_axes(ax):
    ax.set_xticks([])
    ax.set_yticks([])
    for sp in ax.spines.values():
        sp.set_visible(False)


class MapRow:
    """One row of sphere maps: a surface table (or None: an empty panel) per
    column, the column to draw, its colour-bar label and colour mode:
    "seq" (0..max, viridis), "div" (symmetric about 0, PuOr_r: orange up,
    purple down) or "signed" (a pressure that may be negative: white at 0,
    red positive, blue negative; seq when it never is)."""

    def __init__(self, surfs, col, label, mode, name="", titles=None, notes=None):
        self.surfs, self.col, self.label, self.mode = surfs, col, label, mode
        self.name, self.titles, self.notes = name, titles, notes


def row_norm(vals, mode):
    vals = vals[np.isfinite(vals)]
    if vals.size == 0:
        vals = np.zeros(1)
    # 98th percentile: a few bins with rare hard contacts would otherwise
    # set the scale (the colour bar is extended beyond it).
    vmax = float(np.percentile(np.abs(vals), 98)) or float(np.max(np.abs(vals))) or 1.0
    if mode == "signed" and np.percentile(vals, 1) < 0:
        lo = float(np.percentile(vals, 1))
        hi = max(float(np.percentile(vals, 99)), 1e-9 * abs(lo))
        return TwoSlopeNorm(vcenter=0.0, vmin=lo, vmax=hi), "RdBu_r", "both"
    if mode == "div":
        return TwoSlopeNorm(vcenter=0.0, vmin=-vmax, vmax=vmax), "PuOr_r", "both"
    return plt.Normalize(0.0, vmax), "viridis", "max"


def label_two_slope(cb, norm):
    """Ticks on both halves of a colour bar with an asymmetric TwoSlopeNorm
    (matplotlib labels only one of them)."""
    if not isinstance(norm, TwoSlopeNorm):
        return
    from matplotlib.ticker import MaxNLocator
    lo, hi = norm.vmin, norm.vmax
    t = [v for v in MaxNLocator(6).tick_values(lo, hi) if lo <= v <= hi and v != 0]
    neg = [v for v in t if v < 0] or [v for v in MaxNLocator(2).tick_values(lo, 0) if lo <= v < 0]
    pos = [v for v in t if v > 0]
    cb.set_ticks(neg + [0.0] + pos)


def sphere_rows(ctx, rows, column_titles, stem, first_letter="a", footer=None):
    """Rows of sphere maps (one colour scale per row), panels lettered
    row by row (empty panels get no letter)."""
    ncol = len(column_titles)
    style.apply()
    named = any(r.name for r in rows)
    fig, axes = plt.subplots(len(rows), ncol,
                             figsize=(min(style.DOUBLE_COL, 1.25 * ncol + 0.9 + 0.25 * named),
                                      1.35 * len(rows) + 0.3),
                             squeeze=False)
    letter = ord(first_letter)
    for r, row in enumerate(rows):
        present = [s for s in row.surfs if s is not None]
        vals = np.concatenate([mirrored(s, row.col).ravel() for s in present])
        norm, cmap, extend = row_norm(vals, row.mode)
        pc = None
        for k, s in enumerate(row.surfs):
            ax = axes[r][k]
            t = row.titles[k] if row.titles else column_titles[k]
            if s is None:
                blank_axes(ax)
                ax.set_xlim(-1.05, 1.05)
                ax.set_ylim(-1.05, 1.05)
                ax.set_aspect("equal")
                ax.add_patch(Circle((0, 0), 1.0, fill=False, lw=0.5, ls=":", color="0.6"))
                ax.text(0, 0, "no %s\ncase" % (row.name.split()[0] if row.name else "data"),
                        ha="center", va="center", fontsize=6.5, color="0.5")
                ax.set_title(t, fontsize=7.5, color="0.5")
                continue
            pc = sphere_view(ax, s, row.col, norm, cmap)
            ax.set_title("(%s) %s" % (chr(letter), t), fontsize=7.5)
            if row.notes and row.notes[k]:
                ax.text(0, -1.12, row.notes[k], ha="center", va="top", fontsize=6)
            letter += 1
        if row.name:
            axes[r][0].text(-1.25, 0, row.name, rotation=90, ha="right", va="center",
                            fontsize=7.5)
        cb = fig.colorbar(pc, ax=list(axes[r]), shrink=0.85, pad=0.02, extend=extend)
        label_two_slope(cb, norm)
        cb.set_label(row.label + " (Pa)")
    fig.text(0.02, 0.01, footer or r"view from $-y$: $x$ right, $z$ up", fontsize=6.5)
    ctx.save(fig, stem)


def sphere_row(ctx, cases, cols, labels, stem, title_fmt, diverging, first_letter="a",
               titles=None):
    """One row per column name in `cols`, one panel per granular case."""
    surfs = [read_surface(c) for c in cases]
    titles = titles or [title_fmt % c.slip_scaled for c in cases]
    rows = [MapRow(surfs, col, lab, "div" if diverging else "seq")
            for col, lab in zip(cols, labels)]
    sphere_rows(ctx, rows, titles, stem, first_letter=first_letter)


# ---------------------------------------------------------------- granular + fluid
def _key(us):
    return round(float(us), 6)


def granular_and_fluid(ctx, name, need="surface.csv", kind="surface"):
    """(columns u*_s, {u*: granular case}, fluid set or None, {u*: fluid u_s}).
    Columns are the u*_s of either (matched by u*_s to 6 digits), at most
    MAX_COLUMNS: those both have first, the rest spread over the range.
    Skip when neither has data; a note when one is missing."""
    try:
        cases = slip_series(ctx, need, name)
        why_g = None
    except Skip as e:
        cases, why_g = [], str(e)
    fl, why_f = fluid_surfaces_or_reason(ctx, kind)
    if not cases and fl is None:
        raise Skip("%s; and %s" % (why_g, why_f))
    g = {_key(c.slip_scaled): c for c in cases}
    f = {}
    if fl is not None:
        for u in fl.slips(kind):
            f.setdefault(_key(fl.slip_scaled(u)), u)
    if why_g:
        ctx.note("%s: fluid (CFD) rows only: %s" % (name, why_g))
    if why_f:
        ctx.note("%s: no fluid (CFD) rows: %s" % (name, why_f))
    keys = sorted(set(g) | set(f))
    if len(keys) > MAX_COLUMNS:
        both = [k for k in keys if k in g and k in f]
        rest = [k for k in keys if k not in both]
        n = MAX_COLUMNS - len(both)
        if n <= 0:
            both = [both[i] for i in np.unique(np.round(
                np.linspace(0, len(both) - 1, MAX_COLUMNS)).astype(int))]
            rest = []
        else:
            rest = [rest[i] for i in np.unique(np.round(
                np.linspace(0, len(rest) - 1, n)).astype(int))]
        ctx.note("%s: %d slips available, %d shown" % (name, len(keys), len(both) + len(rest)))
        keys = sorted(both + rest)
    if g and f and fl is not None:
        R = cases[0].size_ratio
        if abs(fl.size_ratio - R) > 1e-3 * R:
            ctx.note("%s: granular R = %g, fluid R = %.3g (d_i = %g m); columns matched by u*_s"
                     % (name, R, fl.size_ratio, 2 * fl.a))
    return keys, g, fl, f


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
def field_grid(case):
    f = case.table("field_xz.csv", ["x", "z", "u", "w", "packing_fraction", "pressure"])
    xs, zs = np.unique(f["x"]), np.unique(f["z"])
    if len(xs) * len(zs) != len(f["x"]):
        raise DataError("%s/field_xz.csv: not a regular x-z grid" % case.path)
    shape = (len(zs), len(xs))
    return xs, zs, {k: v.reshape(shape) for k, v in f.items()}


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
    us_max = max(c.slip_scaled for c in present)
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
        zlim = min(zfield, max(2.5 * R + 1, 1.15 * (R + 1) * us_max + 1))
        xlim = min(0.5 * (xs[-1] - xs[0] + (xs[1] - xs[0])) / d, 2.5 * R + 1)
        im = ax.pcolormesh(edges(xs) / d, edges(zs) / d, g["pressure"], cmap="Reds", norm=norm,
                           shading="flat", rasterized=True)
        if c.has("pathlines.csv"):
            p = c.table("pathlines.csv", ["line", "t", "x", "z"])
            for ln in np.unique(p["line"]):
                m = p["line"] == ln
                ax.plot(p["x"][m] / d, p["z"][m] / d, "k-", lw=0.4)
                dots = m & (np.abs(p["t"] / 0.05 - np.round(p["t"] / 0.05)) < 1e-6)
                ax.plot(p["x"][dots] / d, p["z"][dots] / d, "k.", ms=1.2)
        else:
            ctx.note("fig9: %s has no pathlines.csv" % c.name)
        if id(c) in ends:
            ax.add_patch(Circle((0, 0), c.exclusion * R, fill=False, ls="--", lw=0.8,
                                color="orange", zorder=4))
        first = _field_axes(ax, R, (R + 1) * c.slip_scaled, xlim, zlim, c.slip_scaled, label,
                            first)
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
    """Fluid pressure (white at P = 0, blue below) and pathlines from
    fluid_field_<u>.csv; lengths in units of the bed diameter d of the
    case (fluid.csv), as the paper does (d = 5 mm)."""
    d, R, a = fl.d, fl.size_ratio, fl.a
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
    us_max = max(k for k, _ in present)
    im = None
    first = True
    for k, u in zip(keys, slips):
        ax = axes[keys.index(k)]
        if u is None:
            _empty_panel(ax, k, "fluid")
            continue
        xs, zs, g = fields[u]
        zfield = 0.5 * (zs[-1] - zs[0]) / d
        zlim = min(zfield, max(2.5 * R + 1, 1.15 * (R + 1) * us_max + 1))
        xlim = min(0.5 * (xs[-1] - xs[0]) / d, 2.5 * R + 1)
        im = ax.pcolormesh(edges(xs) / d, edges(zs) / d, np.ma.masked_invalid(g["p"]),
                           cmap=cmap, norm=norm, shading="flat", rasterized=True)
        z0 = u / fl.gamma0  # zero velocity of the undisturbed flow, = (R+1) u*_s d
        zmax = min(0.98 * zs[-1], max(5 * a, abs(z0) + 2 * a))
        n = int(math.floor(zmax / (a / 2) + 1e-9))
        lines = pathlines(xs, zs, g["u"], g["w"], a, (a / 2) * np.arange(-n, n + 1))
        for t, x, z in lines:
            ax.plot(x / d, z / d, "k-", lw=0.4)
            dots = np.abs(t / 0.05 - np.round(t / 0.05)) < 1e-6
            ax.plot(x[dots] / d, z[dots] / d, "k.", ms=1.2)
        first = _field_axes(ax, R, z0 / d, xlim, zlim, k, label, first)
    cb = fig.colorbar(im, ax=list(axes), shrink=0.8, pad=0.02,
                      extend="both" if lo < 0 else "max")
    label_two_slope(cb, norm)
    cb.set_label(r"$P$ (Pa)")
    ctx.note("fig9: fluid row R = %.3g, lengths in d = %g m (fluid.csv), pathlines "
             "integrated here from fluid_field_<u>.csv (seeds every d_i/4 on the upstream "
             "edge x = %+.3g d)" % (R, d, xs[0] / d))


# ---------------------------------------------------------------- fig 11a
def read_vtp_particles(path):
    """Points, radius and kind of a granlift particle snapshot (appended raw
    binary, UInt64 headers; io/vtk.cpp)."""
    with open(path, "rb") as f:
        data = f.read()
    mark = data.find(b'<AppendedData encoding="raw">')
    if mark < 0:
        raise DataError("%s: not a granlift appended-raw snapshot" % path)
    start = data.index(b"_", mark) + 1
    head = data[:mark].decode("utf-8", "replace") + "</VTKFile>"
    root = ET.fromstring(head)
    bo = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    types = {"Float64": "f8", "UInt8": "u1", "UInt32": "u4", "Int64": "i8"}
    arrays = {}
    for da in root.iter("DataArray"):
        if da.get("format") != "appended":
            continue
        off = start + int(da.get("offset"))
        (nbytes,) = struct.unpack(bo + "Q", data[off:off + 8])
        dt = np.dtype(types[da.get("type")]).newbyteorder(bo)
        arr = np.frombuffer(data[off + 8:off + 8 + nbytes], dtype=dt)
        nc = int(da.get("NumberOfComponents", "1"))
        arrays[da.get("Name")] = arr.reshape(-1, nc) if nc > 1 else arr
    for need in ("points", "radius", "kind"):
        if need not in arrays:
            raise DataError("%s: no %s array" % (path, need))
    return arrays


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
    lx = np.ptp(pts[:, 0]) if len(pts) > 1 else 1.0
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
    del lx
    ax.set_xlim(-ext, ext)
    ax.set_ylim(-ext, ext)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$x/d$")
    ax.set_ylabel(r"$z/d$")
    ax.set_title(r"(a) $y=y_\mathrm{i}$ slice, $u^*_\mathrm{s}=%g$ (%s)"
                 % (c.slip_scaled, os.path.basename(snaps[-1])), fontsize=8)
    ctx.save(fig, "fig11a_snapshot_slice")
