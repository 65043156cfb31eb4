"""Drawing intruder surface maps (granular surface.csv and fluid
fluid_surface_<u>.csv): orthographic views from -y, colour scales, rows of
maps with one colour bar each.

Views are from -y (x to the right, z up, as in the xz-plane figures: the
leading side, facing the incoming bed for u_s > 0, is on the right). Each bin
is drawn with the mean of itself and its mirror bin (y -> -y, theta -> pi -
theta): the flow is statistically symmetric in y, and the average halves the
noise of the front view.
"""
import math

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.collections import PolyCollection
from matplotlib.colors import TwoSlopeNorm
from matplotlib.patches import Circle

from . import style
from .micro_data import grid_of, mirrored, read_surface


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
