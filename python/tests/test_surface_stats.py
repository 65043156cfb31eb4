"""surface_stats: integrals and half/quadrant means of an intruder-surface map.

Run: python3 -m unittest discover -s python/tests
"""
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

try:
    import numpy as np
    from granlift_figures import surface_stats
    HAVE = True
except ImportError:
    HAVE = False


def equal_area_map(P, tau_z, nt=40, nph=80, a=0.01):
    """A surface table (the columns of surface.csv) for P(n), tau_z(n)."""
    cols = {c: [] for c in surface_stats.COLS}
    for j in range(nt):
        th = math.acos(1 - 2 * (j + 0.5) / nt)
        for k in range(nph):
            ph = 2 * math.pi * (k + 0.5) / nph
            n = (math.sin(th) * math.sin(ph), math.cos(th), math.sin(th) * math.cos(ph))
            p, t = P(*n), tau_z(*n)
            for c, v in zip(surface_stats.COLS, (th, ph, n[0], n[1], n[2],
                                                 4 * math.pi * a * a / (nt * nph),
                                                 p, -p * n[2], t, -p * n[2] + t)):
                cols[c].append(v)
    return {c: np.array(v) for c, v in cols.items()}, a


@unittest.skipUnless(HAVE, "numpy not available")
class SurfaceStats(unittest.TestCase):
    def test_integrals_match_the_analytic_forces(self):
        # P = P0 (1 - b n_z): F_z = -int P n_z dA = P0 b (4 pi a^2 / 3).
        P0, b = 1000.0, 0.3
        s, a = equal_area_map(lambda x, y, z: P0 * (1 - b * z), lambda x, y, z: 20.0 * z * z)
        out = surface_stats.summarise(s)
        self.assertAlmostEqual(out["Fz_P"], P0 * b * 4 * math.pi * a * a / 3, delta=2e-3 * P0 * a * a)
        self.assertAlmostEqual(out["Fz_tau"], 20.0 * 4 * math.pi * a * a / 3, delta=1e-3)
        self.assertAlmostEqual(out["Fz_total"], out["Fz_P"] + out["Fz_tau"], places=12)
        self.assertAlmostEqual(out["P_leading"], P0, delta=1.0)  # symmetric in x
        self.assertAlmostEqual(out["P_trailing"], P0, delta=1.0)

    def test_leading_trailing_and_quadrants(self):
        # Load on the leading (x > 0) side only: the trailing half is empty,
        # and sigma_z = -P n_z points down on top and up underneath.
        s, _ = equal_area_map(lambda x, y, z: 2000.0 * max(x, 0.0), lambda x, y, z: 0.0)
        out = surface_stats.summarise(s)
        self.assertEqual(out["P_trailing"], 0.0)
        self.assertGreater(out["P_leading"], 900.0)
        self.assertLess(out["sigma_z_top_leading"], 0.0)
        self.assertGreater(out["sigma_z_bottom_leading"], 0.0)
        self.assertEqual(out["sigma_z_top_trailing"], 0.0)
        self.assertAlmostEqual(out["Fz_total"], 0.0, delta=1e-9)  # up-down symmetric


if __name__ == "__main__":
    unittest.main()
