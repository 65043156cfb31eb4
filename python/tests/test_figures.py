"""Tests of the figure package and make_figures.py on synthetic studies.

Run: python3 -m unittest discover -s python/tests
(uses a python3 that has numpy and matplotlib: this one, else /usr/bin/python3).
"""
import csv
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
PYDIR = os.path.dirname(HERE)
SCRIPT = os.path.join(PYDIR, "make_figures.py")
sys.path.insert(0, HERE)
sys.path.insert(0, PYDIR)

import synth  # noqa: E402

FIGURES = ["fig2", "fig3", "fig4", "fig5", "fig6", "fig7", "fig11c", "fig12a", "figA1"]
# Microstructure figures (figs_micro, and the fluid maps 11b and 15 of
# figs_fluid; tested in test_figs_micro.py): drawn from per-case surface/field
# files and DIR/fluid/fluid_surface_<u>.csv, which these synthetic studies do
# not have.
MICRO = ["fig9", "fig10", "fig11a", "fig11b", "fig12bg", "fig13", "fig14", "fig15"]


def _has_plotting(py):
    try:
        return subprocess.run([py, "-c", "import matplotlib, numpy"],
                              capture_output=True).returncode == 0
    except OSError:
        return False


def _python():
    for py in (sys.executable, "/usr/bin/python3"):
        if py and _has_plotting(py):
            return py
    return None


PY = _python()
HAVE_HERE = importlib.util.find_spec("numpy") is not None and \
    importlib.util.find_spec("matplotlib") is not None


def run_script(*args, timeout=300):
    env = dict(os.environ, MPLBACKEND="Agg")
    return subprocess.run([PY, SCRIPT] + list(args), capture_output=True, text=True,
                          timeout=timeout, env=env)


def figure_files(outdir):
    return sorted(os.listdir(outdir))


def check_png(test, path, min_bytes=15000):
    with open(path, "rb") as f:
        head = f.read(8)
    test.assertEqual(head, b"\x89PNG\r\n\x1a\n", path)
    test.assertGreater(os.path.getsize(path), min_bytes, path)


def check_pdf(test, path, min_bytes=5000):
    with open(path, "rb") as f:
        data = f.read()
    test.assertTrue(data.startswith(b"%PDF-"), path)
    test.assertIn(b"%%EOF", data[-64:], path)
    test.assertGreater(len(data), min_bytes, path)


@unittest.skipUnless(PY, "no python3 with matplotlib (apt-get install python3-matplotlib)")
class FullStudy(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="granlift_fig_")
        cls.study = os.path.join(cls.tmp, "study")
        synth.full_study(cls.study)
        cls.fake = synth.write_fake_granlift(os.path.join(cls.tmp, "granlift"))
        cls.out = os.path.join(cls.tmp, "figs")
        cls.proc = run_script(cls.study, "--out", cls.out, "--format", "png,pdf",
                              "--granlift", cls.fake)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_exit_zero(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr + self.proc.stdout)

    def test_every_figure_written_png_and_pdf(self):
        out = self.proc.stdout
        for name in FIGURES:
            line = [ln for ln in out.splitlines() if ln.startswith(name + ": ")]
            self.assertEqual(len(line), 1, out)
            self.assertIn(": wrote ", line[0])
            paths = line[0].split(": wrote ", 1)[1].split(", ")
            self.assertEqual(sorted(p.rsplit(".", 1)[1] for p in paths), ["pdf", "png"])
            for p in paths:
                self.assertTrue(os.path.isfile(p), p)
                (check_png if p.endswith(".png") else check_pdf)(self, p)
        self.assertIn("9 written, %d skipped, 0 failed" % len(MICRO), out)

    def test_no_theory_notes_when_theory_available(self):
        self.assertNotIn("theory curves omitted", self.proc.stdout)

    def test_failed_status_row_left_out(self):
        self.assertIn("1 left out by status", self.proc.stdout)

    def test_report_file(self):
        with open(os.path.join(self.out, "figures_report.txt")) as f:
            text = f.read()
        for name in FIGURES:
            self.assertIn(name + ": wrote", text)


@unittest.skipUnless(PY, "no python3 with matplotlib (apt-get install python3-matplotlib)")
class PartialAndBadInput(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="granlift_fig_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_empty_table_skips_everything_exit_zero(self):
        d = os.path.join(self.tmp, "empty")
        synth.Builder().write(d)  # header only
        p = run_script(d, "--format", "png")
        self.assertEqual(p.returncode, 0, p.stderr)
        for name in FIGURES:
            self.assertRegex(p.stdout, r"(?m)^%s: skipped, \S" % name)
        self.assertIn("0 written, %d skipped, 0 failed" % (9 + len(MICRO)), p.stdout)
        self.assertFalse([f for f in os.listdir(os.path.join(d, "figures"))
                          if f.endswith(".png")])

    def test_partial_table(self):
        d = os.path.join(self.tmp, "partial")
        b = synth.Builder()
        for u in (0.0, 0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4):
            b.add("u%g" % u, flow__slip_velocity=u)
        for row in b.rows:  # an older table: no drag, nor its derived columns
            for k in [k for k in row if "drag" in k]:
                del row[k]
        b.write(d)
        p = run_script(d, "--format", "png")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"(?m)^fig2: wrote .*fig2_lift_vs_slip\.png$")
        self.assertRegex(p.stdout, r"(?m)^fig3: skipped, no rows with "
                                   r"case\.intruder\.motion=free_z")
        self.assertRegex(p.stdout, r"(?m)^fig6: skipped, results\.csv has no column "
                                   r"drag_law\.reynolds")
        self.assertRegex(p.stdout, r"(?m)^fig7: skipped, results\.csv has no column "
                                   r"scaled\.lift_to_drag")
        self.assertRegex(p.stdout, r"(?m)^fig12a: skipped, no rows with a rotating")
        self.assertRegex(p.stdout, r"(?m)^figA1: skipped, no rows with "
                                   r"case\.intruder\.motion=spring_z")
        # No granlift given: figure 2 is drawn without the theory curves.
        self.assertIn("fig2: fluid theory curves omitted", p.stdout)
        # Figure 11c has nothing to compare with: skipped, not failed.
        self.assertRegex(p.stdout, r"(?m)^fig11c: skipped, no fluid lift")

    def test_cfd_points_without_dem_drag(self):
        """fig6 draws the CFD drag alone when the table has no drag, from
        fluid.csv's reynolds and drag_coefficient; without those columns it
        says which are missing and draws no CFD point."""
        d = os.path.join(self.tmp, "nodrag")
        b = synth.Builder()
        for u in (0.0, 0.05, 0.1, 0.2, 0.3):
            b.add("u%g" % u, flow__slip_velocity=u)
        for row in b.rows:
            for k in [k for k in row if "drag" in k]:
                del row[k]
        b.write(d)
        synth.write_fluid(d)
        p = run_script(d, "--format", "png", "--only", "fig2,fig6")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"(?m)^fig6: wrote .*fig6_drag_coefficient\.png$")
        self.assertIn("fig6: no DEM drag rows (results.csv has no column drag_law.reynolds",
                      p.stdout)
        self.assertNotIn("fig2: no CFD points", p.stdout)
        check_png(self, os.path.join(d, "figures", "fig6_drag_coefficient.png"))
        synth.write_fluid(d, drag_law=False)  # an older fluid.csv: no C_D, Re_i
        p = run_script(d, "--format", "png", "--only", "fig6")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"(?m)^fig6: skipped, results\.csv has no column "
                                   r"drag_law\.reynolds")

    def test_other_flow_than_base_case(self):
        d = os.path.join(self.tmp, "r1")
        b = synth.Builder()
        for u in (0.0, 0.5, 1.0, 2.0, 3.0, 4.0):
            b.add("u%g" % u, flow__slip_velocity=u * 5.0 * 0.01, intruder__size_ratio=1.0)
            b.add("k%g" % u, flow__slip_velocity=u * 5.0 * 0.01, intruder__size_ratio=1.0,
                  intruder__motion="spring_z")
        b.write(d)
        p = run_script(d, "--format", "png", "--only", "fig2,figA1")
        self.assertEqual(p.returncode, 0, p.stderr)
        for name in ("fig2", "figA1"):
            self.assertRegex(p.stdout, r"(?m)^%s: wrote " % name)
            self.assertIn("%s: no rows for the paper's base case (R=3, P0=1000 Pa, "
                          "gamma0=5 1/s); drawn for {gamma0=5 1/s, P0=1000 Pa, R=1}" % name,
                          p.stdout)

    def test_missing_results_exit_2(self):
        p = run_script(os.path.join(self.tmp, "nowhere"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("results.csv", p.stderr)
        self.assertIn("does not exist", p.stderr)

    def test_malformed_results_exit_2(self):
        d = os.path.join(self.tmp, "bad")
        os.makedirs(d)
        with open(os.path.join(d, "results.csv"), "w") as f:
            f.write("name,status,foo\ncase1,ok,1\n")
        p = run_script(d)
        self.assertEqual(p.returncode, 2)
        self.assertIn("missing column(s)", p.stderr)
        self.assertIn("measure.lift.mean", p.stderr)

    def test_ragged_results_exit_2(self):
        d = os.path.join(self.tmp, "ragged")
        os.makedirs(d)
        with open(os.path.join(d, "results.csv"), "w") as f:
            f.write("name,case.flow.slip_velocity,measure.lift.mean\na,0.1,0.2,9,9\n")
        p = run_script(d)
        self.assertEqual(p.returncode, 2)
        self.assertIn("line 2", p.stderr)

    def test_bad_format_exit_2(self):
        d = os.path.join(self.tmp, "e")
        synth.Builder().write(d)
        p = run_script(d, "--format", "png,gif")
        self.assertEqual(p.returncode, 2)
        self.assertIn("--format", p.stderr)
        self.assertIn("gif", p.stderr)

    def test_bad_only_exit_2(self):
        d = os.path.join(self.tmp, "e")
        synth.Builder().write(d)
        p = run_script(d, "--only", "fig99")
        self.assertEqual(p.returncode, 2)
        self.assertIn("--only", p.stderr)

    def test_failing_theory_and_missing_timeseries(self):
        d = os.path.join(self.tmp, "s")
        synth.full_study(d, fluid=False)
        os.remove(os.path.join(d, "cases", "freez_u2", "timeseries.csv"))
        bad = os.path.join(self.tmp, "granlift")
        with open(bad, "w") as f:
            f.write("#!/bin/sh\necho 'theory: unknown command' >&2\nexit 2\n")
        os.chmod(bad, 0o755)
        p = run_script(d, "--format", "png", "--granlift", bad,
                       "--only", "fig2,fig3,fig11c")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"(?m)^fig2: wrote ")
        self.assertIn("fig2: fluid theory curves omitted ('granlift theory' exited 2: "
                      "theory: unknown command)", p.stdout)
        self.assertRegex(p.stdout, r"(?m)^fig3: wrote ")
        self.assertIn("fig3: case freez_u2 left out", p.stdout)
        self.assertRegex(p.stdout, r"(?m)^fig11c: skipped, no fluid lift")

    def test_without_fits_csv_fig5b_says_so(self):
        d = os.path.join(self.tmp, "nofits")
        synth.full_study(d, fluid=False)
        os.remove(os.path.join(d, "fits.csv"))
        p = run_script(d, "--format", "png", "--only", "fig5")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"(?m)^fig5: wrote ")
        self.assertIn("fig5b: no fits.csv in the study directory", p.stdout)

    def test_fits_csv_missing_column_is_named(self):
        d = os.path.join(self.tmp, "badfits")
        synth.full_study(d, fluid=False)
        with open(os.path.join(d, "fits.csv"), "w") as f:
            f.write("shear_rate,pressure,size_ratio,lift_max,slip_zero\n5,1000,3,0.1,0.3\n")
        p = run_script(d, "--format", "png", "--only", "fig5")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"(?m)^fig5: skipped, .*fits\.csv: missing column\(s\) "
                                   r"set, motion, rotation, angular_velocity_scaled, "
                                   r"inertial_number")

    def test_fit_note_of_a_set_without_fit(self):
        d = os.path.join(self.tmp, "fitnote")
        synth.full_study(d, fluid=False)
        path = os.path.join(d, "fits.csv")
        header, rows = _read(path)
        for r in rows:
            if r["shear_rate"] == "10" and r["rotation"] == "none":
                r["zero_crossing_slip"] = ""
                r["fit_note"] = "no sign change"
        _write(path, header, rows)
        p = run_script(d, "--format", "png", "--only", "fig5")
        self.assertIn("fig5b: set {gamma0=10 1/s, P0=1000 Pa, R=3} left out (no zero "
                      "crossing of F_L; fits.csv: no sign change)", p.stdout)


def _read(path):
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        return r.fieldnames, list(r)


def _write(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=header)
        w.writeheader()
        w.writerows(rows)


@unittest.skipUnless(HAVE_HERE, "this python3 lacks numpy/matplotlib")
class Units(unittest.TestCase):
    def test_case_toml_roundtrip(self):
        import tomllib
        from granlift_figures.data import Row
        from granlift_figures.theory import case_toml
        b = synth.Builder()
        row = b.add("x", flow__slip_velocity=0.1, intruder__motion="free_z")
        c = tomllib.loads(case_toml(Row(row)))
        self.assertEqual(c["intruder"]["motion"], "free_z")
        self.assertEqual(c["run"]["seed"], 1)
        self.assertIsInstance(c["run"]["seed"], int)
        self.assertAlmostEqual(c["material"]["youngs_modulus"], 5e7)
        self.assertNotIn("slip_velocity_scaled", c["flow"])  # empty value left out

    def test_theory_case_toml_minimal_floats(self):
        import tomllib
        from granlift_figures.data import Row
        from granlift_figures.theory import theory_case_toml
        row = synth.Builder().add("x", flow__slip_velocity=0.1, bed__density=2500)
        c = tomllib.loads(theory_case_toml(Row(row)))
        self.assertEqual(c, {"bed": {"diameter": 0.005, "density": 2500.0},
                             "intruder": {"size_ratio": 3.0},
                             "flow": {"pressure": 1000.0, "shear_rate": 5.0}})

    def test_grouping(self):
        from granlift_figures.data import Study
        with tempfile.TemporaryDirectory() as d:
            synth.full_study(d, fluid=False)
            st = Study(d)
            keys = {s.key for s in st.sets(nonneg=False)}
            self.assertTrue(any(k.rotation == "imposed" and k.angular_velocity_scaled == -1
                                for k in keys))
            base = st.base_set(nonneg=False)
            self.assertTrue(base.is_base_flow())
            self.assertTrue(any(r.slip < 0 for r in base.rows))
            self.assertTrue(all(r.slip >= 0 for r in st.base_set().rows))
            u = base.col("slip")
            self.assertTrue((u[1:] >= u[:-1]).all())

    def test_release_index(self):
        import numpy as np
        from granlift_figures.figs_free import _release_index
        held = np.array([0.0, 0.0, 0.0, 0.001, 0.003])
        self.assertEqual(_release_index(held), 2)
        free = np.array([0.0, 1e-6, 3e-6])
        self.assertEqual(_release_index(free), 0)
        self.assertEqual(_release_index(np.zeros(4)), 0)

    def test_figure_modules_import_no_figure_module(self):
        import ast
        import glob
        pkg = os.path.join(PYDIR, "granlift_figures")
        mods = glob.glob(os.path.join(pkg, "figs_*.py"))
        self.assertGreaterEqual(len(mods), 5)
        for path in mods:
            with open(path) as f:
                tree = ast.parse(f.read())
            for node in ast.walk(tree):
                names = []
                if isinstance(node, ast.ImportFrom):
                    names = [node.module or ""] + [a.name for a in node.names]
                elif isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                bad = [n for n in names if n.split(".")[-1].startswith("figs_")]
                self.assertFalse(bad, "%s imports %s" % (os.path.basename(path), bad))

    def test_no_rheology_constants_in_the_package(self):
        """mu(I) (mu_s = 0.36, mu_2 = 0.91, I_c = 0.73) lives in the C++
        theory module only."""
        import glob
        for path in glob.glob(os.path.join(PYDIR, "granlift_figures", "*.py")):
            with open(path) as f:
                text = f.read()
            self.assertNotRegex(text, r"\b0\.(91|73)\b|mu_of_I|MU_S", path)

    def test_registry_order_and_names(self):
        from granlift_figures.registry import all_figures
        from granlift_figures.registry import _order
        self.assertEqual(list(all_figures()), sorted(FIGURES + MICRO, key=_order))


if __name__ == "__main__":
    unittest.main()
