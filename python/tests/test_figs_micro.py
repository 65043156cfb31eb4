"""Microstructure figures (figs_micro) rendered from synthetic case files.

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

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))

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
            "scaled": {"slip": us, "lift": 0.1}}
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
        f.write("x,z,u,w,packing_fraction,pressure,samples\n# m,m,m/s,m/s,-,Pa,-\n")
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
        from granlift_figures import figs_micro as fm
        write_case(self.tmp, "u1", 1.0)
        c = fm.MicroCase(os.path.join(self.tmp, "cases", "u1"))
        s = fm.read_surface(c)
        self.assertEqual(fm.grid_of(s), (6, 16))
        m = fm.mirrored(s, "pressure")
        np.testing.assert_allclose(m, m[::-1, :])
        a = fm.read_vtp_particles(os.path.join(c.path, "snapshots", "snap_000000.vtp"))
        self.assertEqual(a["points"].shape, (19, 3))
        self.assertEqual(int(a["kind"][0]), 2)


if __name__ == "__main__":
    unittest.main()
