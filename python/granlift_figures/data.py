"""Reading a granlift study directory.

``DIR/results.csv``    one row per case (case.*, measure.*, scaled.*, ...)
``DIR/cases/<name>/timeseries.csv``  per-case time series
``DIR/fluid/fluid.csv``              optional CFD results (fluid analogue)
``DIR/fits.csv``                     per-set lift fits (C++ gather; fits.py)

Only the standard library and numpy are used; all values are SI.
"""
import csv
import math
import os
from collections import OrderedDict, namedtuple

import numpy as np


# The columns of an intruder surface map: surface.csv of granlift run
# (docs/microstructure.md) and fluid_surface_<u>.csv of granlift fluid.
SURFACE_COLUMNS = ["theta", "phi", "nx", "ny", "nz", "area", "pressure", "shear_x", "shear_y",
                   "shear_z", "P_z", "tau_z", "sigma_z"]


class DataError(Exception):
    """The study directory or one of its tables cannot be used."""


# Status values that mark a case whose numbers must not be plotted.
_BAD_STATUS = ("fail", "error", "pending", "running", "queued", "skip",
               "missing", "crash", "abort", "timeout", "incomplete", "invalid")


def to_float(text):
    if text is None:
        return math.nan
    text = text.strip()
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        return math.nan


def read_csv(path):
    """(header, list of dict rows); '#' comment lines are skipped."""
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            lines = [ln for ln in f if not ln.lstrip().startswith("#")]
    except OSError as e:
        raise DataError("cannot read %s: %s" % (path, e.strerror or e))
    except UnicodeDecodeError as e:
        raise DataError("%s: not a text (UTF-8) CSV file: %s" % (path, e))
    if not lines or not lines[0].strip():
        raise DataError("%s: empty file (no header line)" % path)
    reader = csv.DictReader(lines)
    header = [h.strip() for h in (reader.fieldnames or [])]
    reader.fieldnames = header
    rows = []
    for i, r in enumerate(reader):
        if None in r:  # more fields than the header
            raise DataError("%s: line %d has %d fields, header has %d"
                            % (path, i + 2, len(header) + len(r[None]), len(header)))
        rows.append(r)
    return header, rows


def read_columns(path, columns):
    """dict column -> float array of a CSV table (header line, '#' comment
    lines skipped wherever they are), for the named columns; DataError naming
    the file and the missing columns when it lacks some."""
    header, raw = read_csv(path)
    missing = [c for c in columns if c not in header]
    if missing:
        raise DataError("%s: missing column(s) %s" % (path, ", ".join(missing)))
    return {c: np.array([to_float(r[c]) for r in raw]) for c in columns}


class Row:
    """One case of results.csv. Every number is a column of the table (the
    flattened summary.json of the run): the scales, I, eta, C_D, Re_i and
    the scaled forces are computed by the C++ (``granlift run``), never here.
    A column the table lacks raises DataError naming it; a column present
    but empty for this row reads as nan."""

    def __init__(self, raw):
        self.raw = raw

    def text(self, key):
        v = self.raw.get(key)
        if v is None:
            raise missing_column(key)
        return v.strip()

    def num(self, key):
        if key not in self.raw:
            raise missing_column(key)
        return to_float(self.raw[key])

    def has(self, key):
        return key in self.raw

    @property
    def name(self):
        return self.raw.get("name", "").strip()

    @property
    def status(self):
        return self.raw.get("status", "").strip().lower()

    def ok(self):
        s = self.status
        return not any(b in s for b in _BAD_STATUS)

    # --- case parameters (inputs) ---
    @property
    def d(self):
        return self.num("case.bed.diameter")

    @property
    def rho(self):
        return self.num("case.bed.density")

    @property
    def size_ratio(self):
        return self.num("case.intruder.size_ratio")

    @property
    def pressure(self):
        return self.num("case.flow.pressure")

    @property
    def shear_rate(self):
        return self.num("case.flow.shear_rate")

    @property
    def slip(self):
        return self.num("case.flow.slip_velocity")

    @property
    def motion(self):
        return self.text("case.intruder.motion").lower()

    @property
    def rotation(self):
        return self.text("case.intruder.rotation").lower()

    @property
    def omega0_scaled(self):
        return self.num("case.intruder.angular_velocity_scaled")

    @property
    def spring_stiffness(self):
        return self.num("case.intruder.spring_stiffness")

    # --- measured (measure.*) ---
    @property
    def lift(self):
        return self.num("measure.lift.mean")

    @property
    def lift_sem(self):
        return self.num("measure.lift.sem")

    # --- derived scales (derived.*, paper Sec. 3.1-3.2) ---
    @property
    def d_i(self):
        return self.num("derived.intruder_diameter")

    @property
    def velocity_scale(self):
        return self.num("derived.slip_scale")

    @property
    def inertial_number(self):
        return self.num("derived.inertial_number")

    # --- scaled quantities (scaled.*) ---
    @property
    def slip_scaled(self):
        return self.num("scaled.slip")

    @property
    def lift_scaled(self):
        return self.num("scaled.lift")

    @property
    def lift_scaled_sem(self):
        return self.num("scaled.lift_sem")

    @property
    def lift_to_drag(self):
        return self.num("scaled.lift_to_drag")

    @property
    def lift_to_drag_sem(self):
        return self.num("scaled.lift_to_drag_sem")

    @property
    def angular_velocity_scaled(self):
        return self.num("scaled.angular_velocity")

    # --- drag law (drag_law.*) ---
    @property
    def reynolds(self):
        return self.num("drag_law.reynolds")

    @property
    def drag_coefficient(self):
        return self.num("drag_law.drag_coefficient")

    @property
    def drag_coefficient_sem(self):
        return self.num("drag_law.drag_coefficient_sem")


def missing_column(key, table="results.csv"):
    return DataError("%s has no column %s (the study predates it; the figures read it "
                     "from the run summaries, they do not recompute it)" % (table, key))


SetKey = namedtuple("SetKey", "shear_rate pressure size_ratio rotation "
                              "angular_velocity_scaled motion")


def _r(x):
    return float("%.6g" % x) if not math.isnan(x) else x


def make_set_key(shear_rate, pressure, size_ratio, rotation, angular_velocity_scaled,
                 motion):
    """The data-set key; omega*_0 counts only for an imposed rotation (the
    C++ gather groups its fits the same way)."""
    w = angular_velocity_scaled if rotation == "imposed" else 0.0
    return SetKey(_r(shear_rate), _r(pressure), _r(size_ratio), rotation, _r(w), motion)


def set_key(row):
    return make_set_key(row.shear_rate, row.pressure, row.size_ratio, row.rotation,
                        row.omega0_scaled, row.motion)


def flow_of(dataset):
    """(shear_rate, pressure, size_ratio) of a data set."""
    k = dataset.key
    return (k.shear_rate, k.pressure, k.size_ratio)


class DataSet:
    """Rows sharing (shear_rate, pressure, size_ratio, rotation,
    angular_velocity_scaled, motion), sorted by slip velocity."""

    def __init__(self, key, rows):
        self.key = key
        self.rows = sorted(rows, key=lambda r: (r.slip, r.name))

    def __len__(self):
        return len(self.rows)

    def col(self, attr):
        return np.array([getattr(r, attr) for r in self.rows], dtype=float)

    def finite(self, *attrs):
        """The subset whose listed attributes are all finite."""
        keep = [r for r in self.rows
                if all(math.isfinite(getattr(r, a)) for a in attrs)]
        return DataSet(self.key, keep)

    def where(self, pred):
        return DataSet(self.key, [r for r in self.rows if pred(r)])

    @property
    def first(self):
        return self.rows[0]

    def is_base_flow(self):
        from .style import BASE
        k = self.key
        return (abs(k.shear_rate - BASE["shear_rate"]) < 1e-9
                and abs(k.pressure - BASE["pressure"]) < 1e-9
                and abs(k.size_ratio - BASE["size_ratio"]) < 1e-9)


class Study:
    """A study directory: results table plus lazily read extras."""

    def __init__(self, directory):
        self.dir = directory
        path = os.path.join(directory, "results.csv")
        if not os.path.isfile(path):
            raise DataError("no results table: %s does not exist "
                            "(run the study first, or give the study directory)" % path)
        header, raw = read_csv(path)
        required = ["name", "case.flow.slip_velocity", "measure.lift.mean"]
        if raw:
            missing = [c for c in required if c not in header]
            if missing:
                raise DataError("%s: missing column(s) %s" % (path, ", ".join(missing)))
        self.results_path = path
        self.header = header
        self.all_rows = [Row(r) for r in raw]
        self.rows = [r for r in self.all_rows if r.ok()]
        self.excluded = len(self.all_rows) - len(self.rows)
        self._fluid = None
        self._fits = ()

    def fits(self):
        """{SetKey: fits.Fit} of DIR/fits.csv, or None when the study has no
        fits.csv."""
        if self._fits == ():
            from .fits import read_fits
            self._fits = read_fits(os.path.join(self.dir, "fits.csv"))
        return self._fits

    # --- data sets ---
    def sets(self, pred=None, need=("slip", "lift"), nonneg=True):
        """Data sets of the rows passing ``pred`` with finite ``need``
        attributes; only u_s >= 0 unless ``nonneg`` is False (the paper shows
        u_s < 0 only in figure 2, F_L being antisymmetric)."""
        groups = OrderedDict()
        for r in self.rows:
            if pred is not None and not pred(r):
                continue
            if nonneg and not r.slip >= 0:
                continue
            if not all(math.isfinite(getattr(r, a)) for a in need):
                continue
            groups.setdefault(set_key(r), []).append(r)
        return [DataSet(k, v) for k, v in groups.items()]

    def fixed_nonrotating_sets(self):
        return self.sets(lambda r: r.motion == "fixed" and r.rotation == "none")

    def base_set(self, motion="fixed", rotation="none", omega=None, nonneg=True):
        for s in self.sets(lambda r: r.motion == motion and r.rotation == rotation,
                           nonneg=nonneg):
            if s.is_base_flow() and (omega is None or
                                     abs(s.key.angular_velocity_scaled - omega) < 1e-9):
                return s
        return None

    def main_set(self, nonneg=True):
        """(set, is_base): the paper's base set (fixed, non-rotating, R = 3,
        P0 = 1000 Pa, gamma0 = 5 1/s) when the study has it, else the fixed
        non-rotating set with the most rows; (None, False) when none."""
        base = self.base_set(nonneg=nonneg)
        if base is not None and len(base):
            return base, True
        sets = self.sets(lambda r: r.motion == "fixed" and r.rotation == "none",
                         nonneg=nonneg)
        if not sets:
            return None, False
        return max(sets, key=len), False

    def flow_set(self, flow, motion="fixed", rotation="none", nonneg=True):
        """The set of a flow (shear_rate, pressure, size_ratio) for a motion
        and rotation, or None."""
        for s in self.sets(lambda r: r.motion == motion and r.rotation == rotation,
                           nonneg=nonneg):
            if flow_of(s) == flow:
                return s
        return None

    # --- time series ---
    def timeseries_path(self, name):
        return os.path.join(self.dir, "cases", name, "timeseries.csv")

    def timeseries(self, name, columns):
        """dict column -> array (and 'phase' as a list of strings)."""
        header, raw = read_csv(self.timeseries_path(name))
        missing = [c for c in columns if c not in header]
        if missing:
            raise DataError("%s: missing column(s) %s"
                            % (self.timeseries_path(name), ", ".join(missing)))
        out = {c: np.array([to_float(r[c]) for r in raw]) for c in columns}
        if "phase" in header:
            out["phase"] = [r["phase"].strip() for r in raw]
        return out

    # --- fluid CFD table ---
    def fluid(self):
        """dict column -> array sorted by slip, or None when absent."""
        if self._fluid is None:
            path = os.path.join(self.dir, "fluid", "fluid.csv")
            if not os.path.isfile(path):
                self._fluid = {}
            else:
                header, raw = read_csv(path)
                if "slip_velocity" not in header:
                    raise DataError("%s: missing column slip_velocity" % path)
                cols = {c: np.array([to_float(r[c]) for r in raw]) for c in header}
                order = np.argsort(cols["slip_velocity"])
                self._fluid = {c: v[order] for c, v in cols.items()}
        return self._fluid or None
