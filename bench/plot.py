"""Particle-steps/s vs particle count, granlift and LIGGGHTS, from the
bench harness's JSON lines (bench/out/results.jsonl, or several files);
several rounds of a case are drawn as their median with the range as a bar.

    /usr/bin/python3 bench/plot.py bench/out/results.jsonl [...] --out FILE.png
"""
import argparse
import json
import statistics

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("results", nargs="+")
    ap.add_argument("--out", default="bench/out/rate_vs_particles.png")
    a = ap.parse_args()
    rows = [json.loads(l) for f in a.results for l in open(f) if l.strip()]
    fig, ax = plt.subplots(figsize=(4.5, 3.2))
    style = {("granlift", 1): "o-", ("granlift", 2): "o--", ("liggghts", 1): "s-", ("liggghts", 2): "s--"}
    for (code, w), fmt in style.items():
        # Several rounds of one case: the median, with the range as a bar.
        by_n = {}
        for r in rows:
            if r["code"] == code and r.get("threads", r.get("mpi_ranks")) == w:
                by_n.setdefault(r["particles"], []).append(r["particle_steps_per_second"])
        if by_n:
            n = sorted(by_n)
            med = [statistics.median(by_n[k]) for k in n]
            err = [[m - min(by_n[k]) for k, m in zip(n, med)], [max(by_n[k]) - m for k, m in zip(n, med)]]
            label = "%s, %d %s" % ("granlift" if code == "granlift" else "LIGGGHTS 3.8", w,
                                   ("thread" if code == "granlift" else "rank") + ("s" if w > 1 else ""))
            ax.errorbar(n, med, yerr=err, fmt=fmt, capsize=3, label=label,
                        color="C0" if code == "granlift" else "C3")
    ax.set_xscale("log")
    ax.set_xlabel("particles (shear cell, R = 1 and 3)")
    ax.set_ylabel("particle-steps per second")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=150)
    print("wrote", a.out)


if __name__ == "__main__":
    main()
