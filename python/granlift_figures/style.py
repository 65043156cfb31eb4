"""Journal-like matplotlib style and the symbols/colours of the data sets.

Symbols follow the paper's idea: the base set (R = 3, P0 = 1000 Pa,
gamma0 = 5 1/s, fixed non-rotating intruder) is black open circles in every
figure; each set that changes one parameter has its own colour and marker,
kept the same across figures 4-7.
"""
import matplotlib.pyplot as plt

BASE = {"shear_rate": 5.0, "pressure": 1000.0, "size_ratio": 3.0}

SINGLE_COL = 3.4   # inches (JFM-like single column)
DOUBLE_COL = 7.0   # inches (full text width)

RC = {
    "font.family": "serif",
    "font.serif": ["STIXGeneral", "DejaVu Serif"],
    "mathtext.fontset": "stix",
    "font.size": 9,
    "axes.labelsize": 9,
    "axes.titlesize": 9,
    "legend.fontsize": 7.5,
    "xtick.labelsize": 8,
    "ytick.labelsize": 8,
    "axes.linewidth": 0.7,
    "lines.linewidth": 1.1,
    "lines.markersize": 4.5,
    "errorbar.capsize": 1.8,
    "xtick.direction": "in",
    "ytick.direction": "in",
    "xtick.top": True,
    "ytick.right": True,
    "xtick.major.size": 3.5,
    "ytick.major.size": 3.5,
    "xtick.minor.size": 2.0,
    "ytick.minor.size": 2.0,
    "xtick.major.width": 0.6,
    "ytick.major.width": 0.6,
    "legend.frameon": False,
    "legend.handletextpad": 0.4,
    "legend.borderaxespad": 0.4,
    "legend.labelspacing": 0.3,
    "savefig.dpi": 300,
    "figure.dpi": 150,
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
    "axes.unicode_minus": True,
}


def apply():
    plt.rcParams.update(RC)


# Colours (colour-blind friendly, close to the paper's black/blue/red idea).
BLACK = "#000000"
BLUE = "#1f5fbf"
RED = "#c8102e"
GREEN = "#2a9d3a"
ORANGE = "#e07b00"
PURPLE = "#7b3fa0"
CYAN = "#0096a0"
BROWN = "#8c564b"
MAGENTA = "#c2188b"
GREY = "#666666"

# Fluid theory / CFD curves.
SAFFMAN = BLUE
SHI_RZEHAK = RED
LEADING_HEMISPHERE = BLUE
POSITIVE_PRESSURE = GREEN

_BY_SHEAR = {2.5: (BLUE, "^"), 10.0: (RED, "v")}
_BY_PRESSURE = {250.0: (GREEN, "D"), 500.0: (CYAN, "s"), 2000.0: (MAGENTA, "p")}
_BY_RATIO = {1.0: (ORANGE, "<"), 2.0: (PURPLE, ">"), 4.0: (BROWN, "h")}
_FALLBACK = [(GREY, "X"), (ORANGE, "P"), (PURPLE, "*"), (CYAN, "d"),
             (BROWN, "8"), (MAGENTA, "H"), (GREEN, "x"), (BLUE, "1")]


def _close(a, b):
    return abs(a - b) <= 1e-6 * max(1.0, abs(a), abs(b))


def _lookup(table, value):
    for k, v in table.items():
        if _close(k, value):
            return v
    return None


def set_style(key):
    """(colour, marker) of a flow data set key (SetKey)."""
    g, p, r = key.shear_rate, key.pressure, key.size_ratio
    bg, bp, br = BASE["shear_rate"], BASE["pressure"], BASE["size_ratio"]
    same_g, same_p, same_r = _close(g, bg), _close(p, bp), _close(r, br)
    if same_g and same_p and same_r:
        return BLACK, "o"
    hit = None
    if same_p and same_r:
        hit = _lookup(_BY_SHEAR, g)
    elif same_g and same_r:
        hit = _lookup(_BY_PRESSURE, p)
    elif same_g and same_p:
        hit = _lookup(_BY_RATIO, r)
    if hit:
        return hit
    h = abs(hash((round(g, 6), round(p, 6), round(r, 6))))
    return _FALLBACK[h % len(_FALLBACK)]


def rotation_style(key):
    """(colour, marker, label) for the rotation sets of figure 12a."""
    if key.rotation == "free":
        return GREEN, "D", "free rotation"
    if key.rotation == "imposed":
        w = key.angular_velocity_scaled
        if w > 0:
            return RED, "^", r"$\omega_0^*=%s$" % fmt_num(w)
        if w < 0:
            return BLUE, "v", r"$\omega_0^*=%s$" % fmt_num(w)
        return GREY, "s", r"$\omega_0^*=0$"
    return BLACK, "o", "no rotation"


def fmt_num(x):
    """Short number for labels: 5 -> '5', 2.5 -> '2.5', 1e-3 -> '0.001'."""
    if x == int(x) and abs(x) < 1e6:
        return "%d" % int(x)
    return ("%.4g" % x)


def set_label(key, vary=None):
    """Legend label of a data set; ``vary`` names the parameter that changes
    within the panel (shear_rate, pressure, size_ratio) or None for the
    paper's {gamma0, P0, R} triple."""
    if vary == "shear_rate":
        return r"$\dot\gamma_0=%s\,\mathrm{s^{-1}}$" % fmt_num(key.shear_rate)
    if vary == "pressure":
        return r"$P_0=%s\,\mathrm{Pa}$" % fmt_num(key.pressure)
    if vary == "size_ratio":
        return r"$R=%s$" % fmt_num(key.size_ratio)
    return r"$\{%s\,\mathrm{s^{-1}},\,%s\,\mathrm{Pa},\,%s\}$" % (
        fmt_num(key.shear_rate), fmt_num(key.pressure), fmt_num(key.size_ratio))


def set_text(key):
    """Plain-text name of a data set for reports."""
    return "{gamma0=%s 1/s, P0=%s Pa, R=%s}" % (
        fmt_num(key.shear_rate), fmt_num(key.pressure), fmt_num(key.size_ratio))


def data_kwargs(colour, marker):
    """Open symbols with error bars, as in the paper."""
    return dict(color=colour, marker=marker, mfc="white", mec=colour, mew=0.9,
                ls="none", elinewidth=0.7, ecolor=colour, zorder=3)


def cfd_kwargs(colour):
    return dict(color=colour, marker="+", ms=6, mew=1.0, ls="none", zorder=4)


def zero_line(ax):
    ax.axhline(0.0, color="0.6", lw=0.5, zorder=0)
