"""Numbers behind the intruder-surface maps (paper Sec. 3.4), a diagnostic.

For each case directory with a surface.csv (granlift run), prints:
- F_z from P_z, from tau_z and in total (area integrals, N), and the measured
  mean lift for comparison (summary.json): the maps must add up to it;
- the mean pressure P on the leading (x > 0) and trailing (x < 0) halves
  (the bed streams past the fixed intruder in -x, so x > 0 faces it);
- sigma_z integrated over the four xz quadrants (N): at u*_s = 0 the paper
  sees downward stress top-left and upward stress bottom-right;
- |tau_z| against |P_z| (area integrals of the magnitudes, and the peaks).

    python3 -m granlift_figures.surface_stats CASE_DIR [CASE_DIR ...]
"""
import json
import os
import sys

import numpy as np

from .data import read_csv, to_float

COLS = ["theta", "phi", "nx", "ny", "nz", "area", "pressure", "P_z", "tau_z", "sigma_z"]


def load(path):
    header, rows = read_csv(os.path.join(path, "surface.csv"))
    missing = [c for c in COLS if c not in header]
    if missing:
        raise ValueError("%s/surface.csv: missing column(s) %s" % (path, ", ".join(missing)))
    return {c: np.array([to_float(r[c]) for r in rows]) for c in COLS}


def summarise(s):
    """Dictionary of the quantities listed in the module docstring (SI)."""
    A = s["area"]
    lead, trail = s["nx"] > 0, s["nx"] < 0
    top, bottom = s["nz"] > 0, s["nz"] < 0
    out = {
        "Fz_P": float(np.sum(s["P_z"] * A)),
        "Fz_tau": float(np.sum(s["tau_z"] * A)),
        "Fz_total": float(np.sum(s["sigma_z"] * A)),
        "P_leading": float(np.sum(s["pressure"][lead] * A[lead]) / np.sum(A[lead])),
        "P_trailing": float(np.sum(s["pressure"][trail] * A[trail]) / np.sum(A[trail])),
        "abs_P_z": float(np.sum(np.abs(s["P_z"]) * A)),
        "abs_tau_z": float(np.sum(np.abs(s["tau_z"]) * A)),
        "max_abs_P_z": float(np.max(np.abs(s["P_z"]))),
        "max_abs_tau_z": float(np.max(np.abs(s["tau_z"]))),
    }
    for name, m in (("top_leading", top & lead), ("top_trailing", top & trail),
                    ("bottom_leading", bottom & lead), ("bottom_trailing", bottom & trail)):
        out["sigma_z_" + name] = float(np.sum(s["sigma_z"][m] * A[m]))
    return out


def main(argv):
    if not argv:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    print("%-28s %7s %9s %9s %9s %9s %8s %8s %9s %9s %9s %9s %7s %7s" % (
        "case", "u*_s", "F_L run", "Fz(P_z)", "Fz(tau_z)", "Fz(sum)", "P lead", "P trail",
        "sz TL", "sz TR", "sz BL", "sz BR", "|Pz|/|tz|", "peak"))
    print("%-28s %7s %9s %9s %9s %9s %8s %8s %9s %9s %9s %9s %7s %7s" % (
        "", "-", "N", "N", "N", "N", "Pa", "Pa", "N", "N", "N", "N", "-", "-"))
    for path in argv:
        try:
            s = summarise(load(path))
        except (OSError, ValueError) as e:
            print("surface_stats: %s" % e, file=sys.stderr)
            return 1
        us, lift = float("nan"), float("nan")
        try:
            with open(os.path.join(path, "summary.json")) as f:
                j = json.load(f)
            us, lift = j["scaled"]["slip"], j["measure"]["lift"]["mean"]
        except (OSError, KeyError, ValueError):
            pass
        print("%-28s %7.3g %9.3g %9.3g %9.3g %9.3g %8.0f %8.0f %9.3g %9.3g %9.3g %9.3g %7.2f %7.2f" % (
            os.path.basename(os.path.normpath(path))[:28], us, lift, s["Fz_P"], s["Fz_tau"],
            s["Fz_total"], s["P_leading"], s["P_trailing"], s["sigma_z_top_trailing"],
            s["sigma_z_top_leading"], s["sigma_z_bottom_trailing"], s["sigma_z_bottom_leading"],
            s["abs_P_z"] / max(s["abs_tau_z"], 1e-300), s["max_abs_P_z"] / max(s["max_abs_tau_z"], 1e-300)))
    print("sz TL/TR/BL/BR: sigma_z over the top-left (z > 0, x < 0, trailing), top-right, "
          "bottom-left and bottom-right quarters; |Pz|/|tz|: area integrals of the magnitudes; "
          "peak: ratio of the largest bin values")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
