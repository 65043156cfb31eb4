"""Reading the per-case microstructure outputs of ``granlift run`` for the
microstructure figures (figs_micro, figs_fluid):

``DIR/cases/<name>/summary.json``   case parameters, scaled.slip, profile.*
``DIR/cases/<name>/surface.csv``    intruder contact-stress map (theta-major
                                    equal-area bins; docs/microstructure.md)
``DIR/cases/<name>/field_xz.csv``   xz flow field in the d-wide slab
``DIR/cases/<name>/pathlines.csv``  pathlines of that field (line,t,x,z),
                                    integrated by the C++ (measure/flow_field)
``DIR/cases/<name>/snapshots/*.vtp`` particle snapshots (io/vtk.cpp)

and the pairing of granular cases with the fluid maps of DIR/fluid
(fluid_data) by u*_s.
"""
import glob
import json
import math
import os
import struct
import xml.etree.ElementTree as ET

import numpy as np

from .data import SURFACE_COLUMNS, DataError, read_csv, to_float
from .fluid_data import fluid_surfaces_or_reason
from .registry import Skip

MAX_COLUMNS = 6  # the paper shows u*_s = 0, 0.5, 1, 2, 3, 5


class MicroCase:
    """One case directory with microstructure outputs; its parameters come
    from its summary.json (slip_scaled is nan without one)."""

    def __init__(self, path):
        self.path = path
        self.name = os.path.basename(path.rstrip("/"))
        self.summary = {}
        sp = os.path.join(path, "summary.json")
        if os.path.isfile(sp):
            try:
                with open(sp, encoding="utf-8") as f:
                    self.summary = json.load(f)
            except (OSError, ValueError):
                self.summary = {}
        self.slip_scaled = to_float(str(self.summary.get("scaled", {}).get("slip", "nan")))

    def value(self, *keys):
        """summary.json value at the key path; DataError names a missing one."""
        v = self.summary
        for k in keys:
            if not isinstance(v, dict) or v.get(k) is None:
                raise DataError("%s/summary.json has no %s" % (self.path, ".".join(keys)))
            v = v[k]
        return v

    @property
    def d(self):
        return float(self.value("case", "bed", "diameter"))

    @property
    def size_ratio(self):
        return float(self.value("case", "intruder", "size_ratio"))

    @property
    def exclusion(self):
        return float(self.value("case", "controller", "exclusion_radius"))

    @property
    def rotation(self):
        return str(self.value("case", "intruder", "rotation"))

    @property
    def omega(self):
        return float(self.value("case", "intruder", "angular_velocity_scaled"))

    @property
    def zero_velocity_z(self):
        """Height of zero bed velocity of the undisturbed linear profile
        relative to the intruder, u_s/gamma0 (m), as the run states it."""
        return float(self.value("profile", "expected_zero_velocity_z"))

    def has(self, f):
        return os.path.isfile(os.path.join(self.path, f))

    def table(self, f, columns):
        header, rows = read_csv(os.path.join(self.path, f))
        missing = [c for c in columns if c not in header]
        if missing:
            raise DataError("%s: missing column(s) %s" % (os.path.join(self.path, f),
                                                         ", ".join(missing)))
        return {c: np.array([to_float(r[c]) for r in rows]) for c in columns}


def micro_cases(ctx, need):
    """Cases with the file `need`, sorted by u*_s (finite slips only)."""
    out = []
    for p in sorted(glob.glob(os.path.join(ctx.study.dir, "cases", "*"))):
        if os.path.isdir(p):
            c = MicroCase(p)
            if c.has(need) and math.isfinite(c.slip_scaled):
                out.append(c)
    return sorted(out, key=lambda c: (c.slip_scaled, c.name))


def slip_series(ctx, need, name):
    """Non-rotating cases of one size ratio (the most common), u*_s >= 0, at
    most MAX_COLUMNS spread over the range; Skip when there are none."""
    cases = [c for c in micro_cases(ctx, need) if c.rotation == "none" and c.slip_scaled >= 0]
    if not cases:
        raise Skip("no case directory with %s (granlift run writes it; cases/<name>/%s)"
                   % (need, need))
    ratios = [c.size_ratio for c in cases]
    R = max(set(ratios), key=ratios.count)
    if len(set(ratios)) > 1:
        ctx.note("%s: R = %g cases shown (the most common size ratio)" % (name, R))
    cases = [c for c in cases if c.size_ratio == R]
    # One case per slip (the first by name).
    uniq = {}
    for c in cases:
        uniq.setdefault(round(c.slip_scaled, 6), c)
    cases = [uniq[k] for k in sorted(uniq)]
    if len(cases) > MAX_COLUMNS:
        idx = np.unique(np.round(np.linspace(0, len(cases) - 1, MAX_COLUMNS)).astype(int))
        ctx.note("%s: %d slips available, %d shown" % (name, len(cases), len(idx)))
        cases = [cases[i] for i in idx]
    return cases


# ---------------------------------------------------------------- surface maps
def read_surface(case):
    return case.table("surface.csv", SURFACE_COLUMNS)


def grid_of(s):
    """(n_theta, n_phi) of a surface table in row order (theta-major)."""
    th = s["theta"]
    n_theta = len(np.unique(np.round(th, 9)))
    if n_theta == 0 or len(th) % n_theta:
        raise DataError("surface.csv: not a theta x phi grid")
    return n_theta, len(th) // n_theta


def mirrored(s, col):
    """col averaged with the mirror bin (theta -> pi - theta); the row order
    is theta-major (band j, sector k)."""
    nt, nph = grid_of(s)
    v = s[col].reshape(nt, nph)
    return 0.5 * (v + v[::-1, :])


# ---------------------------------------------------------------- xz field
def field_grid(case):
    f = case.table("field_xz.csv", ["x", "z", "u", "w", "packing_fraction", "pressure"])
    xs, zs = np.unique(f["x"]), np.unique(f["z"])
    if len(xs) * len(zs) != len(f["x"]):
        raise DataError("%s/field_xz.csv: not a regular x-z grid" % case.path)
    shape = (len(zs), len(xs))
    return xs, zs, {k: v.reshape(shape) for k, v in f.items()}


def read_pathlines(case):
    """[(t, x, z)] per line of the case's pathlines.csv (the C++ integrates
    them in the field of field_xz.csv)."""
    p = case.table("pathlines.csv", ["line", "t", "x", "z"])
    out = []
    for ln in np.unique(p["line"]):
        m = p["line"] == ln
        out.append((p["t"][m], p["x"][m], p["z"][m]))
    return out


# ---------------------------------------------------------------- snapshots
def read_vtp_particles(path):
    """Points, radius and kind of a granlift particle snapshot (appended raw
    binary, UInt64 headers; io/vtk.cpp)."""
    with open(path, "rb") as f:
        data = f.read()
    mark = data.find(b'<AppendedData encoding="raw">')
    if mark < 0:
        raise DataError("%s: not a granlift appended-raw snapshot" % path)
    start = data.index(b"_", mark) + 1
    head = data[:mark].decode("utf-8", "replace") + "</VTKFile>"
    root = ET.fromstring(head)
    bo = "<" if root.get("byte_order", "LittleEndian") == "LittleEndian" else ">"
    types = {"Float64": "f8", "UInt8": "u1", "UInt32": "u4", "Int64": "i8"}
    arrays = {}
    for da in root.iter("DataArray"):
        if da.get("format") != "appended":
            continue
        off = start + int(da.get("offset"))
        (nbytes,) = struct.unpack(bo + "Q", data[off:off + 8])
        dt = np.dtype(types[da.get("type")]).newbyteorder(bo)
        arr = np.frombuffer(data[off + 8:off + 8 + nbytes], dtype=dt)
        nc = int(da.get("NumberOfComponents", "1"))
        arrays[da.get("Name")] = arr.reshape(-1, nc) if nc > 1 else arr
    for need in ("points", "radius", "kind"):
        if need not in arrays:
            raise DataError("%s: no %s array" % (path, need))
    return arrays


# ---------------------------------------------------------------- granular + fluid
def _key(us):
    return round(float(us), 6)


def granular_and_fluid(ctx, name, need="surface.csv", kind="surface"):
    """(columns u*_s, {u*: granular case}, fluid set or None, {u*: fluid u_s}).
    Columns are the u*_s of either (matched by u*_s to 6 digits), at most
    MAX_COLUMNS: those both have first, the rest spread over the range.
    Skip when neither has data; a note when one is missing."""
    try:
        cases = slip_series(ctx, need, name)
        why_g = None
    except Skip as e:
        cases, why_g = [], str(e)
    fl, why_f = fluid_surfaces_or_reason(ctx, kind)
    if not cases and fl is None:
        raise Skip("%s; and %s" % (why_g, why_f))
    g = {_key(c.slip_scaled): c for c in cases}
    f = {}
    if fl is not None:
        for u in fl.slips(kind):
            f.setdefault(_key(fl.slip_scaled(u)), u)
    if why_g:
        ctx.note("%s: fluid (CFD) rows only: %s" % (name, why_g))
    if why_f:
        ctx.note("%s: no fluid (CFD) rows: %s" % (name, why_f))
    keys = sorted(set(g) | set(f))
    if len(keys) > MAX_COLUMNS:
        both = [k for k in keys if k in g and k in f]
        rest = [k for k in keys if k not in both]
        n = MAX_COLUMNS - len(both)
        if n <= 0:
            both = [both[i] for i in np.unique(np.round(
                np.linspace(0, len(both) - 1, MAX_COLUMNS)).astype(int))]
            rest = []
        else:
            rest = [rest[i] for i in np.unique(np.round(
                np.linspace(0, len(rest) - 1, n)).astype(int))]
        ctx.note("%s: %d slips available, %d shown" % (name, len(keys), len(both) + len(rest)))
        keys = sorted(both + rest)
    if g and f and fl is not None:
        R = cases[0].size_ratio
        if abs(fl.size_ratio - R) > 1e-3 * R:
            ctx.note("%s: granular R = %g, fluid R = %.3g (d_i = %g m); columns matched by u*_s"
                     % (name, R, fl.size_ratio, 2 * fl.a))
    return keys, g, fl, f
