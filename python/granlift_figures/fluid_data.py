"""Reading the fluid-analogue outputs of ``granlift fluid ... --out DIR/fluid``
(docs/fluid.md) for the microstructure figures.

``DIR/fluid/fluid.csv``               one row per slip; its ``#`` line carries
                                      rho_f, eta, a, gamma0, P0, wall, grid
``DIR/fluid/fluid_surface_<u>.csv``   surface map, columns of surface.csv
                                      (theta from +y, phi from +z towards +x;
                                      pressure absolute, P0 included)
``DIR/fluid/fluid_field_<u>.csv``     x,z,u,w,p on a regular grid of the y = 0
                                      plane (m, m/s in the intruder frame, Pa);
                                      points inside the sphere are left out

<u> is the slip velocity in m/s as ``{:g}`` writes it; u*_s is fluid.csv's
slip_scaled.
"""
import glob
import math
import os
import re

import numpy as np

from .data import DataError, read_csv, to_float

SURFACE_COLUMNS = ["theta", "phi", "nx", "ny", "nz", "area", "pressure", "shear_x",
                   "shear_y", "shear_z", "P_z", "tau_z", "sigma_z"]
FIELD_COLUMNS = ["x", "z", "u", "w", "p"]

# The paper's base case (d_i = 1.5 cm, d = 5 mm, gamma0 = 5 1/s), used only
# where fluid.csv does not say.
_DEFAULTS = {"a": 0.0075, "gamma0": 5.0, "P0": 1000.0, "d": 0.005}
_META = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)=([^\s,;]+)")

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
        path = os.path.join(directory, "fluid.csv")
        if os.path.isfile(path):
            with open(path, encoding="utf-8") as f:
                for line in f:
                    if not line.lstrip().startswith("#"):
                        break
                    for k, v in _META.findall(line):
                        self.meta[k] = v
            header, raw = read_csv(path)
            if "slip_velocity" in header:
                self.table = {c: np.array([to_float(r[c]) for r in raw]) for c in header}
        self.a = self._num("a")
        self.gamma0 = self._num("gamma0")
        self.P0 = self._num("P0")
        self.wall = self.meta.get("wall", "no-slip")
        self.d = _DEFAULTS["d"]
        if self.table is not None and "slip_scaled" in self.table:
            u, us = self.table["slip_velocity"], self.table["slip_scaled"]
            ok = np.isfinite(u) & np.isfinite(us) & (np.abs(us) > 0)
            if ok.any():
                k = int(np.argmax(ok))
                d = u[k] / (self.gamma0 * us[k]) - 2 * self.a
                if d > 0:
                    self.d = float(d)
        self.size_ratio = 2 * self.a / self.d
        self.surface_paths = self._files("fluid_surface_")
        self.field_paths = self._files("fluid_field_")

    def _num(self, key):
        v = to_float(self.meta.get(key))
        return v if math.isfinite(v) and v > 0 else _DEFAULTS[key]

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
        path = os.path.join(self.dir, "fluid.csv")
        if self.table is None or "slip_scaled" not in self.table:
            raise DataError("%s: no slip_scaled column (or no table); %s" % (path, HOW))
        m = self._rows_at(u)
        if not m.any():
            raise DataError("%s: no row for slip_velocity %g (fluid_surface/field files "
                            "for it exist)" % (path, u))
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


# ---------------------------------------------------------------- pathlines
def _bilinear(xs, zs, g, x, z):
    """g (nz x nx, nan -> 0) at points (x, z); nan outside the grid."""
    hx, hz = xs[1] - xs[0], zs[1] - zs[0]
    fx, fz = (x - xs[0]) / hx, (z - zs[0]) / hz
    eps = 1e-6  # the grid's own end points, whatever the rounding
    inside = (fx >= -eps) & (fx <= len(xs) - 1 + eps) & (fz >= -eps) & (fz <= len(zs) - 1 + eps)
    fx, fz = np.where(inside, fx, 0.0), np.where(inside, fz, 0.0)
    i = np.clip(np.floor(fx).astype(int), 0, len(xs) - 2)
    j = np.clip(np.floor(fz).astype(int), 0, len(zs) - 2)
    tx, tz = np.clip(fx - i, 0, 1), np.clip(fz - j, 0, 1)
    v = ((1 - tx) * (1 - tz) * g[j, i] + tx * (1 - tz) * g[j, i + 1] +
         (1 - tx) * tz * g[j + 1, i] + tx * tz * g[j + 1, i + 1])
    return np.where(inside, v, np.nan)


def pathlines(xs, zs, U, W, radius, seeds_z, t_max=20.0, dt=0.01, sub=4):
    """RK4 pathlines of the (steady) field, seeded on the upstream edge at
    the heights seeds_z (x = xs[0] where u > 0, xs[-1] where u < 0; seeds
    with |u| below 1e-3 of the largest edge speed are left out). Points
    inside the sphere (nan) count as at rest (no-slip wall). A line ends when
    it leaves the grid, enters the sphere or after t_max. Returns a list of
    (t, x, z) arrays, points every dt."""
    U0, W0 = np.nan_to_num(U), np.nan_to_num(W)
    xe = np.array([xs[0], xs[-1]])
    zs_seed = np.asarray(seeds_z, float)
    ue = [_bilinear(xs, zs, U0, np.full_like(zs_seed, x), zs_seed) for x in xe]
    umax = max(np.nanmax(np.abs(ue[0])), np.nanmax(np.abs(ue[1])), 1e-300)
    x0, z0 = [], []
    for q, z in enumerate(zs_seed):
        if ue[0][q] > 1e-3 * umax:
            x0.append(xe[0])
            z0.append(z)
        elif ue[1][q] < -1e-3 * umax:
            x0.append(xe[1])
            z0.append(z)
    if not x0:
        return []
    x, z = np.array(x0, float), np.array(z0, float)
    # Start just inside the grid so the first step interpolates.
    hx = xs[1] - xs[0]
    x = np.where(x <= xs[0], xs[0] + 1e-6 * hx, xs[-1] - 1e-6 * hx)
    alive = np.ones(len(x), bool)
    tr_x, tr_z = [x.copy()], [z.copy()]
    h = dt / sub

    def vel(px, pz):
        return _bilinear(xs, zs, U0, px, pz), _bilinear(xs, zs, W0, px, pz)

    n_out = int(round(t_max / dt))
    for _ in range(n_out):
        for _s in range(sub):
            k1 = vel(x, z)
            k2 = vel(x + 0.5 * h * k1[0], z + 0.5 * h * k1[1])
            k3 = vel(x + 0.5 * h * k2[0], z + 0.5 * h * k2[1])
            k4 = vel(x + h * k3[0], z + h * k3[1])
            nx = x + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            nz = z + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            bad = ~(np.isfinite(nx) & np.isfinite(nz)) | (nx * nx + nz * nz < radius * radius)
            alive &= ~bad
            x = np.where(alive, nx, x)
            z = np.where(alive, nz, z)
        tr_x.append(np.where(alive, x, np.nan))
        tr_z.append(np.where(alive, z, np.nan))
        if not alive.any():
            break
    X, Z = np.array(tr_x), np.array(tr_z)
    t = dt * np.arange(X.shape[0])
    out = []
    for q in range(X.shape[1]):
        ok = np.isfinite(X[:, q])
        out.append((t[ok], X[ok, q], Z[ok, q]))
    return out
