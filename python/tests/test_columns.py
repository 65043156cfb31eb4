"""The figures draw the C++ columns themselves (results.csv, fits.csv), not
numbers recomputed from the case and measure columns.

Run: python3 -m unittest discover -s python/tests
"""
import csv
import importlib.util
import os
import shutil
import sys
import tempfile
import unittest

# The figure package leaves the backend to its caller; these tests draw
# off-screen.
os.environ.setdefault("MPLBACKEND", "Agg")

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))

import synth  # noqa: E402
from test_figures import _read, _write  # noqa: E402

HAVE_HERE = importlib.util.find_spec("numpy") is not None and \
    importlib.util.find_spec("matplotlib") is not None


class _Capture:
    """A rendering context that keeps, per saved figure, every point drawn
    (lines, markers, error-bar caps) of every axes, then closes it."""

    def __init__(self, study, theory=None):
        from granlift_figures.registry import Context
        self.ctx = Context(study, None, [], theory)
        self.points = {}
        self.ctx.save = self._save

    def _save(self, fig, stem):
        import numpy as np
        import matplotlib.pyplot as plt
        axes = list(fig.axes)
        for ax in list(axes):  # insets are child axes
            axes.extend(ax.child_axes)
        pts = [ln.get_xydata() for ax in axes for ln in ax.lines]
        self.points[stem] = np.concatenate([p for p in pts if len(p)]) if pts else np.zeros((0, 2))
        plt.close(fig)


@unittest.skipUnless(HAVE_HERE, "this python3 lacks numpy/matplotlib")
class ReadsTheColumns(unittest.TestCase):
    """Each figure plots the C++ columns themselves: the study's columns are
    scaled by distinct factors (so that no recomputation from the case and
    measure columns, and no other column, gives the plotted numbers), and the
    points drawn must be the altered values."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="granlift_cols_")
        synth.full_study(cls.tmp, fluid=False)
        cls.factor = {"drag_law.reynolds": 3.0, "drag_law.drag_coefficient": 7.0,
                      "drag_law.drag_coefficient_sem": 7.0, "scaled.lift_to_drag": 1.7,
                      "scaled.lift_to_drag_sem": 1.7, "scaled.lift": 1.3,
                      "scaled.slip": 1.1, "scaled.angular_velocity": 2.3,
                      "measure.spring_lift.mean": 1.9}
        path = os.path.join(cls.tmp, "results.csv")
        header, rows = _read(path)
        for r in rows:
            for k, f in cls.factor.items():
                if r[k]:
                    r[k] = repr(float(r[k]) * f)
        _write(path, header, rows)
        fpath = os.path.join(cls.tmp, "fits.csv")
        header, rows = _read(fpath)
        for r in rows:
            if r["lift_max"]:
                r["lift_max"] = repr(float(r["lift_max"]) * 1.4)
                r["zero_crossing_slip"] = repr(float(r["zero_crossing_slip"]) * 0.8)
                r["zero_crossing_slip_scaled"] = repr(float(r["zero_crossing_slip_scaled"]) + 1)
                r["inertial_number"] = repr(float(r["inertial_number"]) * 2)
        _write(fpath, header, rows)
        with open(path, newline="") as f:
            cls.rows = list(csv.DictReader(f))
        with open(fpath, newline="") as f:
            cls.fits = list(csv.DictReader(f))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def draw(self, name):
        from granlift_figures.data import Study
        from granlift_figures.registry import all_figures
        cap = _Capture(Study(self.tmp))
        all_figures()[name].func(cap.ctx)
        return next(iter(cap.points.values()))

    def assertDrawn(self, pts, x, y):
        import numpy as np
        for a, b in zip(x, y):
            hit = np.isclose(pts[:, 0], a, rtol=1e-9, atol=0) & \
                np.isclose(pts[:, 1], b, rtol=1e-9, atol=0)
            self.assertTrue(hit.any(), "point (%r, %r) not drawn" % (a, b))

    def fixed_rows(self, col):
        return [r for r in self.rows if r["case.intruder.motion"] == "fixed" and
                r["case.intruder.rotation"] == "none" and r["status"] == "ok" and
                float(r["case.flow.slip_velocity"]) > 0 and r[col]]

    def test_fig6_reads_drag_law(self):
        rows = self.fixed_rows("drag_law.reynolds")
        self.assertGreater(len(rows), 50)
        self.assertDrawn(self.draw("fig6"), [float(r["drag_law.reynolds"]) for r in rows],
                         [float(r["drag_law.drag_coefficient"]) for r in rows])

    def test_fig7_reads_lift_to_drag(self):
        rows = self.fixed_rows("scaled.lift_to_drag")
        self.assertDrawn(self.draw("fig7"), [float(r["scaled.slip"]) for r in rows],
                         [float(r["scaled.lift_to_drag"]) for r in rows])

    def test_fig5_reads_scaled_columns_and_fits(self):
        pts = self.draw("fig5")
        rows = [r for r in self.fixed_rows("scaled.lift")]
        self.assertDrawn(pts, [float(r["scaled.slip"]) for r in rows],
                         [float(r["scaled.lift"]) for r in rows])
        fits = {(r["shear_rate"], r["pressure"], r["size_ratio"]): r for r in self.fits
                if r["motion"] == "fixed" and r["rotation"] == "none"}
        for r in rows:  # panel (b): normalised by the fits.csv values
            f = fits[(r["case.flow.shear_rate"], r["case.flow.pressure"],
                      r["case.intruder.size_ratio"])]
            self.assertDrawn(pts, [float(r["case.flow.slip_velocity"]) /
                                   float(f["zero_crossing_slip"])],
                             [float(r["measure.lift.mean"]) / float(f["lift_max"])])
        self.assertDrawn(pts, [float(f["inertial_number"]) for f in fits.values()],
                         [float(f["zero_crossing_slip_scaled"]) for f in fits.values()])

    def test_fig12a_reads_scaled_angular_velocity(self):
        rows = [r for r in self.rows if r["case.intruder.rotation"] == "free"]
        self.assertDrawn(self.draw("fig12a"), [float(r["scaled.slip"]) for r in rows],
                         [float(r["scaled.angular_velocity"]) for r in rows])

    def test_figA1_reads_spring_lift(self):
        rows = [r for r in self.rows if r["case.intruder.motion"] == "spring_z"]
        self.assertDrawn(self.draw("figA1"), [float(r["case.flow.slip_velocity"]) for r in rows],
                         [float(r["measure.spring_lift.mean"]) for r in rows])


if __name__ == "__main__":
    unittest.main()
