"""Microstructure figures (figs_micro, figs_fluid) rendered from synthetic
case files, and the readers behind them (micro_data, fluid_data).

Run: python3 -m unittest discover -s python/tests
"""
import json
import math
import os
import shutil
import struct
import sys
import tempfile
import unittest

# The figure package leaves the backend to its caller; these tests draw
# off-screen.
os.environ.setdefault("MPLBACKEND", "Agg")

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
sys.path.insert(0, HERE)

import synth  # noqa: E402

try:
    import numpy as np  # noqa: F401
    import matplotlib  # noqa: F401
    HAVE = True
except ImportError:
    HAVE = False

SURF_COLS = "theta,phi,nx,ny,nz,area,pressure,shear_x,shear_y,shear_z,P_z,tau_z,sigma_z"


def write_case(root, name, us, rotation="none", omega=0.0, R=2.0, d=0.005):
    c = os.path.join(root, "cases", name)
    os.makedirs(os.path.join(c, "snapshots"), exist_ok=True)
    summ = {"case": {"bed": {"diameter": d}, "intruder": {"size_ratio": R, "rotation": rotation,
                                                         "angular_velocity_scaled": omega},
                     "controller": {"exclusion_radius": 3.0}},
            "scaled": {"slip": us, "lift": 0.1},
            # u_s/gamma0 = u*_s (d_i + d), as granlift run writes it.
            "profile": {"expected_zero_velocity_z": us * (R + 1) * d}}
    with open(os.path.join(c, "summary.json"), "w") as f:
        json.dump(summ, f)
    nt, nph, a = 6, 16, 0.5 * R * d
    with open(os.path.join(c, "surface.csv"), "w") as f:
        f.write(SURF_COLS + "\n# rad,rad,-,-,-,m2,Pa,Pa,Pa,Pa,Pa,Pa,Pa\n")
        for j in range(nt):
            th = math.acos(1 - 2 * (j + 0.5) / nt)
            for k in range(nph):
                ph = 2 * math.pi * (k + 0.5) / nph
                nx, ny, nz = math.sin(th) * math.sin(ph), math.cos(th), math.sin(th) * math.cos(ph)
                P = max(0.0, 1000 * (1 + us * nx))  # leading side loaded
                tz = 50 * nx * nz
                f.write(",".join("%.8g" % v for v in (th, ph, nx, ny, nz, 4 * math.pi * a * a / (nt * nph),
                                                      P, 0, 0, tz, -P * nz, tz, -P * nz + tz)) + "\n")
    with open(os.path.join(c, "field_xz.csv"), "w") as f:
        f.write("x,z,u,w,packing_fraction,pressure,samples\n")
        for iz in range(-24, 24):
            for ix in range(-12, 12):
                x, z = (ix + 0.5) * d / 2, (iz + 0.5) * d / 2
                inside = x * x + z * z < a * a
                f.write("%g,%g,%g,%g,%g,%g,%d\n" % (x, z, 0 if inside else 5 * z - us * 0.075,
                                                    0, 0 if inside else 0.58,
                                                    0 if inside else 1000, 10))
    with open(os.path.join(c, "pathlines.csv"), "w") as f:
        f.write("line,t,x,z\n# -,s,m,m\n")
        for ln, z in enumerate((-0.02, 0.02)):
            for q in range(30):
                f.write("%d,%g,%g,%g\n" % (ln, 0.01 * q, -0.03 + 0.002 * q, z))
    write_vtp(os.path.join(c, "snapshots", "snap_000000.vtp"), a, d)
    with open(os.path.join(c, "snapshots.pvd"), "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n'
                '  <DataSet timestep="0" group="" part="0" file="snapshots/snap_000000.vtp"/>\n'
                '</Collection>\n</VTKFile>\n')


def fluid_lines(u, a=0.0075, g=5.0):
    """Synthetic pathlines of slip u: straight lines at z = +-2a in the
    undisturbed flow g z - u, entering at the inflow edge x = -+10a."""
    lines = []
    for z in (-2 * a, 2 * a):
        v = g * z - u
        x0 = -10 * a if v > 0 else 10 * a
        lines.append([(0.01 * q, x0 + v * 0.01 * q, z) for q in range(20)])
    return lines


def write_fluid(root, slips=(0.0, 0.1, 0.5), nt=8, nph=16, table=True):
    """DIR/fluid as granlift fluid writes it (docs/fluid.md): fluid.csv with
    its parameter columns, fluid_surface_<u>.csv on uniform-theta cells of the full
    sphere, fluid_field_<u>.csv on a regular y = 0 grid (|x|, |z| <= 10a,
    points inside the sphere left out) and fluid_pathlines_<u>.csv
    (fluid_lines). R = 3 (a = 7.5 mm, d = 5 mm)."""
    d = os.path.join(root, "fluid")
    os.makedirs(d, exist_ok=True)
    a, g, P0, dd = 0.0075, 5.0, 1000.0, 0.005
    rows = []
    for u in slips:
        cells = []
        for j in range(nt):
            t0, t1 = math.pi * j / nt, math.pi * (j + 1) / nt
            th = 0.5 * (t0 + t1)
            for k in range(nph):
                ph = 2 * math.pi * (k + 0.5) / nph
                nx, ny, nz = math.sin(th) * math.sin(ph), math.cos(th), math.sin(th) * math.cos(ph)
                area = a * a * (math.cos(t0) - math.cos(t1)) * 2 * math.pi / nph
                P = P0 + 8000 * (u / 0.5) * nx * 1.6 + 300 * nx * nz   # negative behind
                sx, sz = -1500 * u / 0.1 * (1 - nx * nx), 400 * nx * nz
                cells.append((th, ph, nx, ny, nz, area, P, sx, 0.0, sz, -P * nz, sz, -P * nz + sz))
        with open(os.path.join(d, "fluid_surface_%g.csv" % u), "w") as f:
            f.write(SURF_COLS + "\n")
            for c in cells:
                f.write(",".join("%.10g" % v for v in c) + "\n")
        lift = sum(c[12] * c[5] for c in cells)
        lead = sum(c[12] * c[5] for c in cells if c[2] > 0)
        pos = sum((c[10] if c[6] > 0 else 0.0) * c[5] for c in cells)
        rows.append((u, u / (g * (2 * a + dd)), lift, -6 * math.pi * 77.65 * a * u, 0.002, lead, pos))
        with open(os.path.join(d, "fluid_field_%g.csv" % u), "w") as f:
            f.write("x,z,u,w,p\n")
            n = 40
            for iz in range(-n, n + 1):
                for ix in range(-n, n + 1):
                    x, z = 10 * a * ix / n, 10 * a * iz / n
                    r2 = x * x + z * z
                    if r2 < a * a:
                        continue
                    damp = 1 - a * a / r2
                    f.write("%.8g,%.8g,%.8g,%.8g,%.8g\n" % (
                        x, z, (g * z - u) * damp, 0.0, P0 + 3000 * (u / 0.5) * x * a / r2))
        synth.write_fluid_pathlines(d, u, fluid_lines(u, a, g))
    if table:
        with open(os.path.join(d, "fluid.csv"), "w") as f:
            f.write(synth.FLUID_COLUMNS + "," + synth.FLUID_PARAMETERS + "\n")
            params = synth.fluid_parameter_cells(d=dd, a=a, g=g, P0=P0, eta=77.65)
            for r in rows:
                f.write(",".join("%.10g" % v for v in r) + "," + params + "\n")


def write_vtp(path, a, d):
    """The layout of io/vtk.cpp write_particles_vtp (points, radius, kind)."""
    pts = [(0.0, 0.0, 0.0)] + [(x * d, 0.001 * (x % 3), z * d) for x in range(-4, 5)
                               for z in (-2, 2)]
    n = len(pts)
    rad = [a] + [0.5 * d] * (n - 1)
    kind = [2] + [0] * (n - 1)
    arrays = [("points", "Float64", 3, struct.pack("<%dd" % (3 * n), *[c for p in pts for c in p])),
              ("radius", "Float64", 1, struct.pack("<%dd" % n, *rad)),
              ("kind", "UInt8", 1, bytes(kind))]
    off, decl, blob = 0, "", b""
    for name, typ, nc, data in arrays:
        decl += ('<DataArray type="%s" Name="%s" NumberOfComponents="%d" format="appended" '
                 'offset="%d"/>\n' % (typ, name, nc, off))
        blob += struct.pack("<Q", len(data)) + data
        off += 8 + len(data)
    head = ('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian" '
            'header_type="UInt64">\n<PolyData>\n<Piece NumberOfPoints="%d">\n<PointData>\n%s'
            '</PointData>\n</Piece>\n</PolyData>\n<AppendedData encoding="raw">\n_' % (n, decl))
    with open(path, "wb") as f:
        f.write(head.encode() + blob + b"\n</AppendedData>\n</VTKFile>\n")


class Ctx:
    def __init__(self, d, out):
        class S:
            pass
        self.study = S()
        self.study.dir = d
        self.outdir, self.formats, self.written, self.notes = out, ["png"], [], []

    def note(self, t):
        self.notes.append(t)

    def save(self, fig, stem):
        import matplotlib.pyplot as plt
        os.makedirs(self.outdir, exist_ok=True)
        p = os.path.join(self.outdir, stem + ".png")
        fig.savefig(p)
        plt.close(fig)
        self.written.append(p)


class KeepCtx(Ctx):
    """A Ctx that keeps each figure open (by stem) to inspect what it drew."""

    def __init__(self, d, out):
        super().__init__(d, out)
        self.figures = {}

    def save(self, fig, stem):
        self.figures[stem] = fig
        self.written.append(stem)


def drawn_lines(fig):
    """(x, y) data of every solid line ("-") on the figure's axes."""
    import numpy as np
    return [(np.asarray(ln.get_xdata(), float), np.asarray(ln.get_ydata(), float))
            for ax in fig.axes for ln in ax.get_lines() if ln.get_linestyle() == "-"]


@unittest.skipUnless(HAVE, "numpy/matplotlib missing")
class MicroFigures(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="granlift_micro_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_all_render_from_synthetic_files(self):
        from granlift_figures import figs_micro as fm
        for us in (0.0, 1.0, 2.0):
            write_case(self.tmp, "u%g" % us, us)
        write_case(self.tmp, "wp", 2.0, "imposed", 1.0)
        write_case(self.tmp, "wm", 2.0, "imposed", -1.0)
        ctx = Ctx(self.tmp, os.path.join(self.tmp, "figs"))
        for f in (fm.fig9, fm.fig10, fm.fig11a, fm.fig12bg, fm.fig13, fm.fig14):
            f(ctx)
        self.assertEqual(len(ctx.written), 6)
        for p in ctx.written:
            self.assertGreater(os.path.getsize(p), 5000, p)

    def test_missing_data_skips(self):
        from granlift_figures import figs_micro as fm
        from granlift_figures.registry import Skip
        os.makedirs(os.path.join(self.tmp, "cases", "empty"))
        ctx = Ctx(self.tmp, os.path.join(self.tmp, "figs"))
        for f in (fm.fig9, fm.fig10, fm.fig11a, fm.fig12bg, fm.fig13, fm.fig14):
            with self.assertRaises(Skip):
                f(ctx)

    def test_mirror_average_and_vtp_reader(self):
        import numpy as np
        from granlift_figures import micro_data as md
        write_case(self.tmp, "u1", 1.0)
        c = md.MicroCase(os.path.join(self.tmp, "cases", "u1"))
        s = md.read_surface(c)
        self.assertEqual(md.grid_of(s), (6, 16))
        m = md.mirrored(s, "pressure")
        np.testing.assert_allclose(m, m[::-1, :])
        a = md.read_vtp_particles(os.path.join(c.path, "snapshots", "snap_000000.vtp"))
        self.assertEqual(a["points"].shape, (19, 3))
        self.assertEqual(int(a["kind"][0]), 2)

    def test_granular_pathlines_are_read_not_integrated(self):
        """fig9's granular row draws pathlines.csv (integrated by the C++)."""
        from granlift_figures import figs_micro as fm, micro_data as md
        write_case(self.tmp, "u1", 1.0)
        lines = md.read_pathlines(md.MicroCase(os.path.join(self.tmp, "cases", "u1")))
        self.assertEqual(len(lines), 2)
        t, x, z = lines[1]
        self.assertEqual(len(t), 30)
        self.assertAlmostEqual(float(z[0]), 0.02)
        ctx = KeepCtx(self.tmp, os.path.join(self.tmp, "figs"))
        fm.fig9(ctx)
        drawn = drawn_lines(ctx.figures["fig9_flow_field"])
        self.assertTrue(any(np.allclose(xy[1], 0.02 / 0.005) and len(xy[0]) == 30
                            for xy in drawn), "pathlines.csv's line at z = 0.02 m not drawn")

    def test_missing_summary_key_is_named(self):
        from granlift_figures import figs_micro as fm
        from granlift_figures.data import DataError
        write_case(self.tmp, "u1", 1.0)
        p = os.path.join(self.tmp, "cases", "u1", "summary.json")
        with open(p) as f:
            j = json.load(f)
        del j["profile"]
        with open(p, "w") as f:
            json.dump(j, f)
        with self.assertRaisesRegex(DataError, r"summary\.json has no "
                                               r"profile\.expected_zero_velocity_z"):
            fm.fig9(Ctx(self.tmp, os.path.join(self.tmp, "figs")))


@unittest.skipUnless(HAVE, "numpy/matplotlib missing")
class FluidFigures(unittest.TestCase):
    """Fluid rows of figs 9, 10, 13, 14 and figs 11b, 15 (DIR/fluid)."""

    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="granlift_fluidmap_")
        self.ctx = Ctx(self.tmp, os.path.join(self.tmp, "figs"))

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_granular_and_fluid_rows_render(self):
        from granlift_figures import figs_micro as fm, figs_fluid as ff
        for us in (0.0, 1.0, 2.0):
            write_case(self.tmp, "u%g" % us, us)
        write_fluid(self.tmp, slips=(0.0, 0.1, 0.5))   # u*_s = 0, 1, 5
        for f in (fm.fig9, fm.fig10, fm.fig13, fm.fig14, ff.fig11b, ff.fig15):
            f(self.ctx)
        self.assertEqual([os.path.basename(p) for p in self.ctx.written],
                         ["fig9_flow_field.png", "fig10_surface_pressure.png",
                          "fig13_surface_sigma_z.png", "fig14_surface_tau_z_P_z.png",
                          "fig11b_fluid_leading_hemisphere.png",
                          "fig15_fluid_sigma_z_positive_pressure.png"])
        for p in self.ctx.written:
            self.assertGreater(os.path.getsize(p), 5000, p)
        text = "\n".join(self.ctx.notes)
        self.assertIn("fig10: granular R = 2, fluid R = 3", text)
        self.assertIn("fig9: fluid row R = 3", text)

    def test_fig15_lifts_are_fluid_csv_values(self):
        """The panel lifts of figure 15 are fluid.csv's lift_positive_pressure
        (the C++ sum), not sums of the maps: a table value unlike the map's
        sum is what the panel shows."""
        from granlift_figures import figs_fluid as ff
        from granlift_figures.fluid_data import FluidSet
        write_fluid(self.tmp, slips=(0.0, 0.1))
        path = os.path.join(self.tmp, "fluid", "fluid.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        head = lines[0].split(",")
        k = head.index("lift_positive_pressure")
        for i, v in ((1, "0.0123"), (2, "-4.56")):
            row = lines[i].split(",")
            row[k] = v
            lines[i] = ",".join(row)
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        fl = FluidSet(os.path.join(self.tmp, "fluid"))
        self.assertEqual(ff.positive_pressure_notes(self.ctx, fl, [0.0, 0.1]),
                         [r"$F_\mathrm{L}=0.0123$ N", r"$F_\mathrm{L}=-4.56$ N"])
        ff.fig15(self.ctx)
        self.assertEqual(len(self.ctx.written), 1)

    def test_columns_matched_by_slip(self):
        from granlift_figures.micro_data import granular_and_fluid
        for us in (0.0, 1.0, 2.0):
            write_case(self.tmp, "u%g" % us, us)
        write_fluid(self.tmp, slips=(0.0, 0.1, 0.5))
        keys, g, fl, f = granular_and_fluid(self.ctx, "fig10")
        self.assertEqual(keys, [0.0, 1.0, 2.0, 5.0])
        self.assertEqual(sorted(g), [0.0, 1.0, 2.0])
        self.assertEqual(f, {0.0: 0.0, 1.0: 0.1, 5.0: 0.5})

    def test_fluid_only_rows(self):
        from granlift_figures import figs_micro as fm
        write_fluid(self.tmp, slips=(0.0, 0.5))
        for f in (fm.fig9, fm.fig10, fm.fig13, fm.fig14):
            f(self.ctx)
        self.assertEqual(len(self.ctx.written), 4)
        self.assertTrue(any("fig10: fluid (CFD) rows only" in n for n in self.ctx.notes))

    def test_skips_name_the_missing_files(self):
        from granlift_figures import figs_micro as fm, figs_fluid as ff
        from granlift_figures.registry import Skip
        for f in (ff.fig11b, ff.fig15):
            with self.assertRaisesRegex(Skip, r"no fluid/ directory \(granlift fluid"):
                f(self.ctx)
        with self.assertRaisesRegex(Skip, r"surface\.csv.*; and no fluid/ directory"):
            fm.fig10(self.ctx)
        os.makedirs(os.path.join(self.tmp, "fluid"))
        with open(os.path.join(self.tmp, "fluid", "fluid.csv"), "w") as fh:
            fh.write("slip_velocity,lift\n0.1,-0.02\n")
        for f in (ff.fig11b, ff.fig15, fm.fig13):
            with self.assertRaisesRegex(Skip, r"no fluid/fluid_surface_<u>\.csv"):
                f(self.ctx)
        with self.assertRaisesRegex(Skip, r"no fluid/fluid_field_<u>\.csv"):
            fm.fig9(self.ctx)
        # Granular cases but no fluid: drawn, with a note.
        write_case(self.tmp, "u1", 1.0)
        fm.fig10(self.ctx)
        self.assertTrue(any("fig10: no fluid (CFD) rows" in n for n in self.ctx.notes))

    def test_fluid_set_reads_units_line_and_grid(self):
        import numpy as np
        from granlift_figures.fluid_data import FluidSet
        from granlift_figures.sphere_maps import band_edges
        write_fluid(self.tmp, slips=(0.0, 0.1), nt=8, nph=16)
        fl = FluidSet(os.path.join(self.tmp, "fluid"))
        self.assertAlmostEqual(fl.a, 0.0075)
        self.assertAlmostEqual(fl.d, 0.005)
        self.assertAlmostEqual(fl.size_ratio, 3.0)
        self.assertEqual(fl.slips(), [0.0, 0.1])
        self.assertAlmostEqual(fl.slip_scaled(0.1), 1.0)
        s = fl.surface(0.1)
        # Uniform-theta cells: the band edges come back from the areas.
        np.testing.assert_allclose(band_edges(s), np.pi * np.arange(9) / 8, atol=1e-7)
        xs, zs, g = fl.field(0.1)
        self.assertEqual(g["u"].shape, (81, 81))
        self.assertTrue(np.isnan(g["u"][40, 40]))  # inside the sphere

    def test_fluid_pathlines_are_read_not_integrated(self):
        """fig9's fluid row draws fluid_pathlines_<u>.csv (integrated by
        granlift fluid) point for point, in units of fluid.csv's d; python has
        no pathline integrator to fall back on."""
        import numpy as np
        from granlift_figures import figs_micro as fm, fluid_data
        write_fluid(self.tmp, slips=(0.0, 0.1))
        self.assertFalse(hasattr(fluid_data, "pathlines"))
        self.assertFalse(hasattr(fm, "pathlines"))
        fl = fluid_data.FluidSet(os.path.join(self.tmp, "fluid"))
        want = fluid_lines(0.1)
        got = fl.pathlines(0.1)
        self.assertEqual(len(got), len(want))
        np.testing.assert_allclose(got[1][1], [p[1] for p in want[1]], rtol=1e-8)
        ctx = KeepCtx(self.tmp, os.path.join(self.tmp, "figs"))
        fm.fig9(ctx)
        drawn = drawn_lines(ctx.figures["fig9_flow_field"])
        for u in (0.0, 0.1):
            for line in fluid_lines(u):
                x = np.array([p[1] for p in line]) / 0.005
                z = np.array([p[2] for p in line]) / 0.005
                self.assertTrue(any(len(dx) == len(x) and np.allclose(dx, x) and np.allclose(dz, z)
                                    for dx, dz in drawn),
                                "u_s = %g: line at z = %g d not drawn from the file" % (u, z[0]))
        # Without the file the panel has no pathlines, and a note says why.
        os.remove(os.path.join(self.tmp, "fluid", "fluid_pathlines_0.1.csv"))
        ctx = KeepCtx(self.tmp, os.path.join(self.tmp, "figs"))
        fm.fig9(ctx)
        self.assertTrue(any("has no fluid_pathlines_0.1.csv" in n for n in ctx.notes), ctx.notes)
        n_drawn = len(drawn_lines(ctx.figures["fig9_flow_field"]))
        self.assertEqual(n_drawn, len(drawn) - len(fluid_lines(0.1)))

    def test_fluid_set_needs_the_files_parameters(self):
        """a, d and gamma0 are fluid.csv's (parameter columns), never
        defaults: a file without them is named when they are needed."""
        from granlift_figures.data import DataError
        from granlift_figures.fluid_data import FluidSet
        write_fluid(self.tmp, slips=(0.0, 0.1))
        path = os.path.join(self.tmp, "fluid", "fluid.csv")
        with open(path) as f:
            text = f.read()
        head, rows = text.split("\n", 1)
        self.assertIn(",d,", head)
        with open(path, "w") as f:
            f.write(head.replace(",d,", ",d_i,") + "\n" + rows.replace(",0.0075,", ",0.006,"))
        fl = FluidSet(os.path.join(self.tmp, "fluid"))
        self.assertAlmostEqual(fl.a, 0.006)
        with self.assertRaisesRegex(DataError, r"fluid\.csv: no column d \(bed diameter"):
            fl.size_ratio

if __name__ == "__main__":
    unittest.main()
