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
def sphere_view(ax, s, col, norm, cmap):
    """Orthographic view from -y of the y < 0 hemisphere (x right, z up)."""
    nt, nph = grid_of(s)
    v = mirrored(s, col)
    # Band edges uniform in cos(theta); the front hemisphere is theta > pi/2.
    ct = 1.0 - 2.0 * np.arange(nt + 1) / nt
    th_e = np.arccos(np.clip(ct, -1, 1))
    ph_e = 2 * np.pi * np.arange(nph + 1) / nph
    polys, vals = [], []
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
            polys.append([(math.sin(t) * math.sin(p), math.sin(t) * math.cos(p))
                          for t, p in edge])
            vals.append(v[j, k])
    pc = PolyCollection(polys, array=np.array(vals), cmap=cmap, norm=norm,
                        edgecolors="face", linewidths=0.2)
    ax.add_collection(pc)
    ax.add_patch(Circle((0, 0), 1.0, fill=False, lw=0.6, color="k"))
    ax.set_xlim(-1.05, 1.05)
    ax.set_ylim(-1.05, 1.05)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    for sp in ax.spines.values():
        sp.set_visible(False)
    return pc


def sphere_row(ctx, cases, cols, labels, stem, title_fmt, diverging, first_letter="a",
               titles=None):
    """One row per column name in `cols`, one panel per case."""
    surfs = [read_surface(c) for c in cases]
    ncol = len(cases)
    fig, axes = plt.subplots(len(cols), ncol, figsize=(min(style.DOUBLE_COL, 1.25 * ncol + 0.9),
                                                      1.35 * len(cols) + 0.3),
                             squeeze=False)
    style.apply()
    letter = ord(first_letter)
    for r, col in enumerate(cols):
        vals = np.concatenate([mirrored(s, col).ravel() for s in surfs])
        # 98th percentile: a few bins with rare hard contacts would otherwise
        # set the scale (the colour bar is extended beyond it).
        vmax = float(np.nanpercentile(np.abs(vals), 98)) or float(np.nanmax(np.abs(vals))) or 1.0
        if diverging:
            norm, cmap = TwoSlopeNorm(vcenter=0.0, vmin=-vmax, vmax=vmax), "PuOr_r"
        else:
            norm, cmap = plt.Normalize(0.0, vmax), "viridis"
        pc = None
        for k, (c, s) in enumerate(zip(cases, surfs)):
            ax = axes[r][k]
            pc = sphere_view(ax, s, col, norm, cmap)
            t = titles[k] if titles else title_fmt % c.slip_scaled
            ax.set_title("(%s) %s" % (chr(letter), t), fontsize=7.5)
            letter += 1
        cb = fig.colorbar(pc, ax=list(axes[r]), shrink=0.85, pad=0.02,
                          extend="both" if diverging else "max")
        cb.set_label(labels[r] + " (Pa)")
    fig.text(0.02, 0.01, r"view from $-y$: $x$ right, $z$ up", fontsize=6.5)
    ctx.save(fig, stem)


@figure("fig10", "pressure P on the intruder surface vs u*_s (granular)")
def fig10(ctx):
    cases = slip_series(ctx, "surface.csv", "fig10")
    sphere_row(ctx, cases, ["pressure"], [r"$P$"], "fig10_surface_pressure",
               r"$u^*_\mathrm{s}=%g$", diverging=False)


@figure("fig13", "net vertical stress sigma_z on the intruder vs u*_s (granular)")
def fig13(ctx):
    cases = slip_series(ctx, "surface.csv", "fig13")
    sphere_row(ctx, cases, ["sigma_z"], [r"$\sigma_z$"], "fig13_surface_sigma_z",
               r"$u^*_\mathrm{s}=%g$", diverging=True)


@figure("fig14", "vertical shear tau_z and normal P_z on the intruder vs u*_s (granular)")
def fig14(ctx):
    cases = slip_series(ctx, "surface.csv", "fig14")
    sphere_row(ctx, cases, ["tau_z", "P_z"], [r"$\tau_z$", r"$P_z$"], "fig14_surface_tau_z_P_z",
               r"$u^*_\mathrm{s}=%g$", diverging=True)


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


@figure("fig9", "xz pressure field, pathlines and packing fraction around the intruder")
def fig9(ctx):
    cases = slip_series(ctx, "field_xz.csv", "fig9")
    ncol = len(cases)
    style.apply()
    fig, axes = plt.subplots(1, ncol, figsize=(min(style.DOUBLE_COL, 1.6 * ncol + 0.8), 2.9),
                             squeeze=False)
    axes = axes[0]
    grids = [field_grid(c) for c in cases]
    pmax = max(float(np.nanmax(g[2]["pressure"])) for g in grids) or 1.0
    norm = plt.Normalize(0.0, min(pmax, 3.0 * np.nanmedian(grids[0][2]["pressure"][
        grids[0][2]["packing_fraction"] > 0.3]) if np.any(grids[0][2]["packing_fraction"] > 0.3)
        else pmax))
    im = None
    for k, (c, (xs, zs, g)) in enumerate(zip(cases, grids)):
        ax = axes[k]
        d, R = c.d, c.size_ratio
        # Tall enough for the zero-velocity line of the largest slip shown.
        zfield = 0.5 * (zs[-1] - zs[0]) / d
        zlim = min(zfield, max(2.5 * R + 1, 1.15 * (R + 1) * cases[-1].slip_scaled + 1))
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
        ax.add_patch(Circle((0, 0), R / 2, color="0.6", zorder=3))
        z0 = (R + 1) * c.slip_scaled
        if abs(z0) < zlim:
            ax.axhline(z0, color="m", lw=0.8)
        if k in (0, ncol - 1):
            ax.add_patch(Circle((0, 0), c.exclusion * R, fill=False, ls="--", lw=0.8,
                                color="orange", zorder=4))
        ax.set_xlim(-xlim, xlim)
        ax.set_ylim(-zlim, zlim)
        ax.set_aspect("equal")
        ax.set_title(r"$u^*_\mathrm{s}=%g$" % c.slip_scaled, fontsize=8)
        ax.set_xlabel(r"$x/d$")
        if k == 0:
            ax.set_ylabel(r"$z/d$")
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
    ctx.save(fig, "fig9_flow_field")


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
