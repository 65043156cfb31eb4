"""Figure 3: depthwise trajectories of a free (free_z) intruder."""
import math

import numpy as np
import matplotlib.pyplot as plt

from . import style
from .common import new_figure, panel_letter
from .data import DataError
from .registry import Skip, figure


def _release_index(z):
    """Index of the release: the last sample before z_i first changes (a
    held intruder has exactly constant z_i); 0 for an intruder free from
    the start."""
    moved = np.nonzero(z != z[0])[0]
    return max(int(moved[0]) - 1, 0) if len(moved) else 0


@figure("fig3", "free-intruder trajectories z_i/(d_i+d) vs t per u*_s,0")
def fig3(ctx):
    st = ctx.study
    sets = st.sets(lambda r: r.motion == "free_z", need=("slip",))
    if not sets:
        raise Skip("no rows with case.intruder.motion=free_z")
    base = [s for s in sets if s.is_base_flow() and s.key.rotation == "none"]
    s = base[0] if base else max(sets, key=len)
    if not base:
        ctx.note("fig3: no free_z set for R=3, P0=1000 Pa, gamma0=5 1/s; "
                 "using %s" % style.set_text(s.key))
    tracks = []
    for r in s.rows:
        try:
            ts = st.timeseries(r.name, ["time", "intruder_z"])
        except DataError as e:
            ctx.note("fig3: case %s left out (%s)" % (r.name, e))
            continue
        t, z = ts["time"], ts["intruder_z"]
        ok = np.isfinite(t) & np.isfinite(z)
        t, z = t[ok], z[ok]
        if len(t) < 2:
            ctx.note("fig3: case %s left out (fewer than 2 samples)" % r.name)
            continue
        i0 = _release_index(z)
        scale = r.d_i + r.d
        tracks.append((r.slip_scaled, t[i0:] - t[i0], (z[i0:] - z[i0]) / scale))
    if not tracks:
        raise Skip("no readable timeseries.csv (time, intruder_z) for the free_z cases")
    tracks.sort(key=lambda x: x[0])
    cmap = plt.get_cmap("viridis")
    n = len(tracks)
    fig, (a, b) = new_figure(width=style.DOUBLE_COL, height=2.6, ncols=2)
    umax_a = 3.0 + 1e-9
    in_a = [tr for tr in tracks if tr[0] <= umax_a]
    for i, (us0, t, zz) in enumerate(tracks):
        col = cmap(0.9 * i / max(1, n - 1))
        lab = r"$u^*_{\mathrm{s},0}=%s$" % style.fmt_num(round(us0, 3))
        b.plot(t, zz, color=col, lw=0.9, label=lab)
        if us0 <= umax_a:
            a.plot(t, zz, color=col, lw=0.9, label=lab)
            a.axhline(us0, color=col, lw=0.6, ls=":", zorder=0)
    for ax, letter in ((a, "a"), (b, "b")):
        ax.set_xlabel(r"$t$ (s)")
        ax.set_ylabel(r"$z_\mathrm{i}/(d_\mathrm{i}+d)$")
        panel_letter(ax, letter, x=-0.14)
    if in_a:
        lo = min(0.0, min(zz.min() for _, _, zz in in_a))
        hi = max(max(us0 for us0, _, _ in in_a), max(zz.max() for _, _, zz in in_a))
        span = (hi - lo) or 1.0
        a.set_ylim(lo - 0.12 * span, hi + 0.12 * span)
    else:
        a.text(0.5, 0.5, r"no runs with $u^*_{\mathrm{s},0}\leq 3$",
               transform=a.transAxes, ha="center", color="0.5")
    b.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7,
             borderaxespad=0.0)
    fig.subplots_adjust(wspace=0.28)
    if any(math.isnan(x[0]) for x in tracks):
        ctx.note("fig3: some cases have no slip velocity")
    ctx.save(fig, "fig3_free_intruder_trajectories")
