"""Reading the fluid-analogue outputs of ``granlift fluid ... --out DIR/fluid``
(docs/fluid.md) for the microstructure figures.

``DIR/fluid/fluid.csv``               one row per slip, with Re_i and C_D, and
                                      the columns d, rho, rho_f, eta, a, gamma0,
                                      P0, wall, grid (the same on every row)
``DIR/fluid/fluid_surface_<u>.csv``   surface map, columns of surface.csv
                                      (theta from +y, phi from +z towards +x;
                                      pressure absolute, P0 included)
``DIR/fluid/fluid_field_<u>.csv``     x,z,u,w,p on a regular grid of the y = 0
                                      plane (m, m/s in the intruder frame, Pa);
                                      points inside the sphere are left out
``DIR/fluid/fluid_pathlines_<u>.csv`` pathlines of that plane (line,t,x,z),
                                      integrated by the C++ (measure/pathlines)
                                      as the granular pathlines.csv

<u> is the slip velocity in m/s as ``{:g}`` writes it; u*_s is fluid.csv's
slip_scaled. Nothing here is computed from the files' numbers but their
arrangement on grids and lines.
"""
import glob
import math
import os

import numpy as np

from .data import DataError, read_csv, to_float

SURFACE_COLUMNS = ["theta", "phi", "nx", "ny", "nz", "area", "pressure", "shear_x",
                   "shear_y", "shear_z", "P_z", "tau_z", "sigma_z"]
FIELD_COLUMNS = ["x", "z", "u", "w", "p"]
PATHLINE_COLUMNS = ["line", "t", "x", "z"]

# fluid.csv's columns that are the analogue's parameters, not per slip.
PARAMETER_COLUMNS = ("d", "rho", "rho_f", "eta", "a", "gamma0", "P0", "wall", "grid",
                     "grid_size", "far_field", "outer_radius", "outer_condition")

HOW = "granlift fluid CASE --slip LIST --out DIR/fluid writes them"


def _read_columns(path, columns):
    """The named columns of a CSV file as arrays; DataError names any missing."""
    header, rows = read_csv(path)
    missing = [c for c in columns if c not in header]
    if missing:
        raise DataError("%s: missing column(s) %s" % (path, ", ".join(missing)))
    return {c: np.array([to_float(r[c]) for r in rows]) for c in columns}


def _slip_of(path, prefix):
    tag = os.path.basename(path)[len(prefix):-len(".csv")]
    v = to_float(tag)
    return v if math.isfinite(v) else None


class FluidSet:
    """The fluid results in one directory (DIR/fluid)."""

    def __init__(self, directory):
        self.dir = directory
        self.meta = {}
        self.table = None
        self.path = os.path.join(directory, "fluid.csv")
        if os.path.isfile(self.path):
            header, raw = read_csv(self.path)
            if raw:
                self.meta = {k: raw[0][k].strip() for k in PARAMETER_COLUMNS if k in header}
            if "slip_velocity" in header:
                self.table = {c: np.array([to_float(r[c]) for r in raw]) for c in header}
        self.wall = self.meta.get("wall", "no-slip")
        self.surface_paths = self._files("fluid_surface_")
        self.field_paths = self._files("fluid_field_")
        self.pathline_paths = self._files("fluid_pathlines_")

    def _num(self, key, what):
        """The value of fluid.csv's parameter column ``key``; DataError when
        the file does not say (granlift fluid writes it)."""
        v = to_float(self.meta.get(key))
        if not (math.isfinite(v) and v > 0):
            raise DataError("%s: no column %s (%s; %s; rerun it)"
                            % (self.path, key, what, HOW))
        return v

    @property
    def a(self):
        """Intruder radius a, m."""
        return self._num("a", "intruder radius")

    @property
    def d(self):
        """Bed particle diameter d of the case, m."""
        return self._num("d", "bed diameter")

    @property
    def gamma0(self):
        """Shear rate gamma0, 1/s."""
        return self._num("gamma0", "shear rate")

    @property
    def size_ratio(self):
        return 2 * self.a / self.d

    def _files(self, prefix):
        out = {}
        for p in glob.glob(os.path.join(self.dir, prefix + "*.csv")):
            u = _slip_of(p, prefix)
            if u is not None:
                out[u] = p
        return dict(sorted(out.items()))

    def slip_scaled(self, u):
        """u*_s of slip u from fluid.csv; DataError when the table or its
        row for u is missing."""
        if self.table is None or "slip_scaled" not in self.table:
            raise DataError("%s: no slip_scaled column (or no table); %s" % (self.path, HOW))
        m = self._rows_at(u)
        if not m.any():
            raise DataError("%s: no row for slip_velocity %g (fluid_surface/field files "
                            "for it exist)" % (self.path, u))
        return float(self.table["slip_scaled"][m][0])

    def slips(self, kind="surface"):
        """Slip velocities u_s >= 0 with a surface (or field) file."""
        paths = self.surface_paths if kind == "surface" else self.field_paths
        return [u for u in paths if u >= 0]

    def _rows_at(self, u):
        """Mask of the fluid.csv rows at slip velocity u."""
        return np.abs(self.table["slip_velocity"] - u) <= 1e-9 * max(1.0, abs(u))

    def row(self, u, col):
        """fluid.csv value at slip u (nan when absent)."""
        if self.table is None or col not in self.table:
            return math.nan
        m = self._rows_at(u)
        return float(self.table[col][m][0]) if m.any() else math.nan

    def surface(self, u):
        return _read_columns(self.surface_paths[u], SURFACE_COLUMNS)

    def field(self, u):
        """(xs, zs, {u, w, p}) on the regular grid, nan inside the sphere."""
        path = self.field_paths[u]
        t = _read_columns(path, FIELD_COLUMNS)
        xs, zs = np.unique(t["x"]), np.unique(t["z"])
        if len(xs) < 2 or len(zs) < 2:
            raise DataError("%s: fewer than 2 x or z values" % path)
        ix = np.searchsorted(xs, t["x"])
        iz = np.searchsorted(zs, t["z"])
        out = {}
        for c in ("u", "w", "p"):
            g = np.full((len(zs), len(xs)), np.nan)
            g[iz, ix] = t[c]
            out[c] = g
        dx, dz = np.diff(xs), np.diff(zs)
        if np.ptp(dx) > 1e-6 * dx.mean() or np.ptp(dz) > 1e-6 * dz.mean():
            raise DataError("%s: not a regular x-z grid" % path)
        return xs, zs, out

    def pathlines(self, u):
        """[(t, x, z)] per line of fluid_pathlines_<u>.csv, or None when
        there is no such file."""
        path = self.pathline_paths.get(u)
        if path is None:
            return None
        t = _read_columns(path, PATHLINE_COLUMNS)
        return [(t["t"][m], t["x"][m], t["z"][m])
                for m in (t["line"] == ln for ln in np.unique(t["line"]))]


def fluid_set(ctx):
    """The FluidSet of DIR/fluid, or None when that directory is absent."""
    d = os.path.join(ctx.study.dir, "fluid")
    return FluidSet(d) if os.path.isdir(d) else None


def fluid_surfaces_or_reason(ctx, kind="surface"):
    """(FluidSet, None) when DIR/fluid has surface maps (kind "surface") or
    y = 0 fields (kind "field") for u_s >= 0, else (None, reason)."""
    fl = fluid_set(ctx)
    if fl is None:
        return None, "no fluid/ directory (%s)" % HOW
    if not fl.slips(kind):
        return None, "no fluid/fluid_%s_<u>.csv with u_s >= 0 (%s)" % (kind, HOW)
    return fl, None
