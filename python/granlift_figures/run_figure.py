"""``granlift plot RUNDIR``: the lab-notebook figure of one run.

Seven panels over time, phases shaded: lift, drag (samples, the running
measure-phase mean with its correlated SE band), wall pressures with P0,
packing fraction, wall gap, intruder z and omega_y, and the running SE of
lift and drag with n_eff. A verdict line says whether the measure phase's
halves agree within 2 SE (granlift stats --halves). The statistics are the
C++'s (run_data.Run.stats); this module only draws them.
"""
import argparse
import json
import math
import os
import sys

import numpy as np
import matplotlib.pyplot as plt

from . import style
from .data import DataError
from .provenance import figure_metadata, label as _label
from .run_data import Run

FORMATS = ("png", "pdf", "svg")
# Legends on a light box, so that they stay readable over the samples.
LEGEND_BOX = {"frameon": True, "framealpha": 0.85, "edgecolor": "none", "facecolor": "white"}
PHASES = {1: ("pressure", "#dfe6f2"), 2: ("settle", "#f4ecd6"), 3: ("measure", "#dcefdc")}
# The quantities judged for steadiness (column, name in the verdict).
VERDICT = [("intruder_fz", "lift"), ("intruder_fx", "drag"),
           ("wall_pressure_top", "P_top"), ("wall_pressure_bottom", "P_bottom"),
           ("packing_fraction", "phi")]


def _pm(e, scale=1.0, unit=""):
    if e is None:
        return "n/a"
    return "%.4g \u00b1 %.2g%s" % (e["mean"] * scale, e["sem"] * scale, unit)


def _shade(axes, run):
    for p, t0, t1 in run.phase_spans():
        _, colour = PHASES.get(p, ("?", "#eeeeee"))
        for ax in axes:
            ax.axvspan(t0, t1, color=colour, lw=0, zorder=0)
    top = axes[0]
    seen = set()
    for p, t0, t1 in run.phase_spans():
        if p in seen:
            continue
        seen.add(p)
        top.text(0.5 * (t0 + t1), 1.02, "phase %d: %s" % (p, PHASES.get(p, ("?",))[0]),
                 transform=top.get_xaxis_transform(), ha="center", va="bottom", fontsize=7)


def _robust_limits(ax, y):
    """Y limits from the 0.5-99.5 % range of the samples (single spikes of
    a contact force would otherwise flatten the panel)."""
    y = y[np.isfinite(y)]
    if len(y) < 10:
        return
    lo, hi = np.percentile(y, [0.5, 99.5])
    pad = 0.1 * (hi - lo) if hi > lo else 1.0
    ax.set_ylim(lo - pad, hi + pad)


def _running_band(ax, st, colour, label, scale=1.0):
    """The C++'s running measure-phase mean with its +-SE band, and the
    whole-phase mean as a line."""
    if st is None or not st.get("running"):
        return
    r = st["running"]
    t = np.array([e["time"] for e in r])
    m = np.array([e["mean"] for e in r]) * scale
    s = np.array([e["sem"] for e in r]) * scale
    ax.fill_between(t, m - s, m + s, color=colour, alpha=0.35, lw=0, zorder=3)
    ax.plot(t, m, color=colour, lw=1.4, zorder=4,
            label="%s: running mean \u00b1 SE; all: %s" % (label, _pm(st, scale)))


def _samples(ax, t, y, colour, label=None):
    ax.plot(t, y, color=colour, lw=0.5, alpha=0.55, zorder=2, label=label)


def draw(run, provenance_figure):
    style.apply()
    ts = run.ts
    t = ts["time"]
    fig, axes = plt.subplots(7, 1, figsize=(7.0, 10.5), sharex=True,
                             gridspec_kw={"hspace": 0.12})
    _shade(axes, run)
    P0 = float(run.case_value("flow", "pressure"))
    d = float(run.case_value("bed", "diameter"))

    st_l, st_d = run.stats("intruder_fz"), run.stats("intruder_fx")
    ax = axes[0]
    _samples(ax, t, ts["intruder_fz"], style.GREY, "samples")
    _robust_limits(ax, ts["intruder_fz"])
    _running_band(ax, st_l, style.BLUE, r"$F_\mathrm{L}$", 1.0)
    ax.axhline(0, color="k", lw=0.4)
    ax.set_ylabel(r"lift $F_\mathrm{L}$ (N)")

    ax = axes[1]
    _samples(ax, t, ts["intruder_fx"], style.GREY, "samples")
    _robust_limits(ax, ts["intruder_fx"])
    _running_band(ax, st_d, style.RED, r"$F_\mathrm{D}$", 1.0)
    ax.axhline(0, color="k", lw=0.4)
    ax.set_ylabel(r"drag $F_\mathrm{D}$ (N)")

    ax = axes[2]
    ax.plot(t, ts["wall_pressure_top"], color=style.BLUE, lw=0.6, label="top wall")
    ax.plot(t, ts["wall_pressure_bottom"], color=style.ORANGE, lw=0.6, label="bottom wall")
    ax.axhline(P0, color="k", ls="--", lw=0.9, label=r"$P_0$ = %g Pa" % P0)
    if run.summary:
        e = run.summary["measure"]["wall_pressure"]
        chk = run.summary["measure"].get("wall_pressure_check", {})
        ax.axhline(e["mean"], color=style.GREEN, lw=1.0,
                   label="measure mean %s Pa (%+.1f %% of $P_0$)"
                   % (_pm(e), 100 * chk.get("relative_deviation", float("nan"))))
    _robust_limits(ax, np.concatenate([ts["wall_pressure_top"], ts["wall_pressure_bottom"],
                                       [P0]]))
    ax.set_ylabel("wall pressure (Pa)")

    ax = axes[3]
    ax.plot(t, ts["packing_fraction"], color=style.BLACK, lw=0.7, label="bulk")
    _running_band(ax, run.stats("packing_fraction"), style.GREEN, r"$\phi$")
    _robust_limits(ax, ts["packing_fraction"])
    ax.set_ylabel(r"packing fraction $\phi$")

    ax = axes[4]
    gap = ts["wall_z_top"] - ts["wall_z_bottom"]
    ax.plot(t, gap / d, color=style.PURPLE, lw=0.9)
    ax.set_ylabel(r"wall gap / $d$")

    ax = axes[5]
    ax.plot(t, ts["intruder_z"] / d, color=style.BLACK, lw=0.8, label=r"$z_i/d$")
    ax.set_ylabel(r"intruder $z_i/d$")
    ax2 = ax.twinx()
    ax2.plot(t, ts["intruder_wy"], color=style.CYAN, lw=0.6, label=r"$\omega_y$")
    ax2.set_ylabel(r"$\omega_y$ (rad/s)", color=style.CYAN)
    _robust_limits(ax2, ts["intruder_wy"])
    lines = ax.get_lines()[:1] + ax2.get_lines()[:1]
    ax.legend(lines, [ln.get_label() for ln in lines], loc="upper left", fontsize=7, **LEGEND_BOX)

    ax = axes[6]
    ax2 = ax.twinx()
    for st, colour, name in ((st_l, style.BLUE, r"$F_\mathrm{L}$"), (st_d, style.RED, r"$F_\mathrm{D}$")):
        if st and st.get("running"):
            r = st["running"]
            tt = [e["time"] for e in r]
            ax.plot(tt, [e["sem"] for e in r], color=colour, lw=1.2, label="SE of " + name)
            ax2.plot(tt, [e["n_eff"] for e in r], color=colour, lw=0.8, ls=":",
                     label=r"$n_\mathrm{eff}$ of " + name)
    ax.set_ylabel("correlated SE (N)")
    ax2.set_ylabel(r"$n_\mathrm{eff}$ (dotted)")
    ax.set_yscale("log") if ax.get_lines() else None
    ax.set_xlabel("time (s)")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    if h1:
        ax.legend(h1 + h2, l1 + l2, loc="best", fontsize=6.5, ncol=2, **LEGEND_BOX)

    for ax in axes[:4]:
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="best", fontsize=6.5, ncol=2, **LEGEND_BOX)
    axes[-1].set_xlim(t[0], t[-1])

    fig.suptitle(title(run), fontsize=9, y=0.995)
    # The verdict, then its notes, one line each.
    lines = verdict(run).split("; ")
    fig.text(0.5, 0.040, lines[0], ha="center", fontsize=7.5, weight="bold")
    if len(lines) > 1:
        fig.text(0.5, 0.026, "; ".join(lines[1:]), ha="center", fontsize=7.5, weight="bold")
    fig.text(0.5, 0.010, provenance_line(run, provenance_figure), ha="center", fontsize=6,
             color=style.GREY)
    fig.subplots_adjust(left=0.11, right=0.89, top=0.93, bottom=0.085)
    return fig


def title(run):
    R = run.case_value("intruder", "size_ratio")
    P0 = run.case_value("flow", "pressure")
    g = run.case_value("flow", "shear_rate")
    flow = run.case.get("flow", {})
    # The case gives the slip either in m/s or scaled (u*_s); say which it gave.
    slip = ("$u^*_s$ = %g" % flow["slip_velocity_scaled"] if "slip_velocity_scaled" in flow
            else "$u_s$ = %.4g m/s" % run.case_value("flow", "slip_velocity"))
    head = "%s \u2014 R = %g, $P_0$ = %g Pa, $\\gamma_0$ = %g 1/s, %s" % (
        os.path.basename(os.path.normpath(run.dir)), R, P0, g, slip)
    if run.finished:
        sc = run.summary["scaled"]
        state = "finished: $u^*_s$ = %.3g, $F^*_L$ = %.4g \u00b1 %.2g" % (
            sc["slip"], sc["lift"], sc["lift_sem"] if sc["lift_sem"] is not None else float("nan"))
    else:
        state = "UNFINISHED (no summary.json): samples to t = %.4g s" % run.ts["time"][-1]
    if run.resumes:
        state += "; resumed %d\u00d7" % run.resumes
    return head + "\n" + state


def verdict(run):
    """One line: the halves check of granlift stats for the judged columns."""
    n = run.measure_samples()
    if n < 8:
        return "Steadiness not judged: %d measure-phase sample(s), the halves check needs 8" % n
    bad, good = [], []
    for col, name in VERDICT:
        h = (run.stats(col) or {}).get("halves")
        if h is None:
            continue
        sig = h["sigmas"]
        txt = "%s %s SE" % (name, "%.1f" % sig if sig is not None else "inf")
        (good if h["agree"] else bad).append(txt)
    if not bad:
        line = "Steady: measure-phase halves agree within 2 SE (%s)" % ", ".join(good)
    else:
        line = "NOT steady: halves differ by more than 2 SE in %s (agree: %s)" % (
            ", ".join(bad), ", ".join(good) or "none")
    if run.summary:
        chk = run.summary["measure"].get("wall_pressure_check")
        if chk and not chk["within"]:
            line += "; wall pressure %+.1f %% off $P_0$" % (100 * chk["relative_deviation"])
    return line


def provenance_line(run, prov_fig):
    runs = run.provenance()
    ran = "; ".join("%s on %s, %s" % (_label(p), p.get("host", "?"), p.get("date", "?"))
                    for p in runs) or "unknown build"
    return "run by %s | drawn by %s, %s" % (ran, _label(prov_fig), prov_fig.get("date", "?"))


def metadata(run, prov_fig, fmt):
    return figure_metadata(fmt, "granlift plot %s" % run.dir, run.dir,
                           {"run": run.provenance(), "figure": prov_fig}, _label(prov_fig))


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        sys.stderr.write("granlift plot: error: %s\n" % message)
        sys.exit(2)


def main(argv=None):
    p = _Parser(prog="granlift plot", description="Draw one granlift run.")
    p.add_argument("dir", metavar="RUNDIR")
    p.add_argument("--out", metavar="DIR", help="output folder (default RUNDIR)")
    p.add_argument("--format", default="png,pdf")
    p.add_argument("--granlift", required=True, metavar="EXE")
    p.add_argument("--provenance", default="{}", help="JSON provenance of the drawing granlift")
    a = p.parse_args(argv)
    fmts = [f.strip() for f in a.format.split(",") if f.strip()]
    if not fmts or any(f not in FORMATS for f in fmts):
        p.error("--format: use png, pdf or svg (comma-separated), not %r" % a.format)
    try:
        prov_fig = json.loads(a.provenance)
    except ValueError as e:
        p.error("--provenance: not JSON: %s" % e)
    try:
        run = Run(a.dir, a.granlift)
        fig = draw(run, prov_fig)
    except DataError as e:
        sys.stderr.write("granlift plot: error: %s\n" % e)
        return 2
    out = a.out or a.dir
    os.makedirs(out, exist_ok=True)
    for f in fmts:
        path = os.path.join(out, "run." + f)
        fig.savefig(path, metadata=metadata(run, prov_fig, f))
        print("granlift plot: wrote %s" % path)
    print("granlift plot: " + verdict(run).replace("$P_0$", "P0"))
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
