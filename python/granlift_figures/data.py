"""Reading a granlift study directory.

``DIR/results.csv``    one row per case (case.*, measure.*, scaled.*, ...)
``DIR/cases/<name>/timeseries.csv``  per-case time series
``DIR/fluid/fluid.csv``              optional CFD results (fluid analogue)
``DIR/fits.csv``                     optional per-set lift fits (see docs)

Only the standard library and numpy are used; all values are SI.
"""
import csv
import math
import os
from collections import OrderedDict, namedtuple

import numpy as np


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


class Row:
    """One case of results.csv with typed accessors and derived scales."""

    def __init__(self, raw):
        self.raw = raw

    def text(self, key, default=""):
        v = self.raw.get(key)
        return default if v is None else v.strip()

    def num(self, key, default=math.nan):
        v = to_float(self.raw.get(key))
        return default if math.isnan(v) else v

    @property
    def name(self):
        return self.text("name")

    @property
    def status(self):
        return self.text("status").lower()

    def ok(self):
        s = self.status
        return not any(b in s for b in _BAD_STATUS)

    # --- case parameters (paper defaults where a column is absent) ---
    @property
    def d(self):
        return self.num("case.bed.diameter", 0.005)

    @property
    def rho(self):
        return self.num("case.bed.density", 2500.0)

    @property
    def size_ratio(self):
        return self.num("case.intruder.size_ratio", 3.0)

    @property
    def d_i(self):
        return self.size_ratio * self.d

    @property
    def pressure(self):
        return self.num("case.flow.pressure", 1000.0)

    @property
    def shear_rate(self):
        return self.num("case.flow.shear_rate", 5.0)

    @property
    def slip(self):
        return self.num("case.flow.slip_velocity")

    @property
    def motion(self):
        return self.text("case.intruder.motion", "fixed").lower() or "fixed"

    @property
    def rotation(self):
        return self.text("case.intruder.rotation", "none").lower() or "none"

    @property
    def omega0_scaled(self):
        return self.num("case.intruder.angular_velocity_scaled", 0.0)

    @property
    def spring_stiffness(self):
        return self.num("case.intruder.spring_stiffness")

    # --- scales (paper Sec. 3.1) ---
    @property
    def force_scale(self):
        v = self.num("derived.lift_scale")
        return v if v > 0 else self.pressure * (self.d_i + self.d) ** 2 / 4.0

    @property
    def velocity_scale(self):
        v = self.num("derived.slip_scale")
        return v if v > 0 else self.shear_rate * (self.d_i + self.d)

    @property
    def slip_scaled(self):
        v = self.num("scaled.slip")
        return v if not math.isnan(v) else self.slip / self.velocity_scale

    @property
    def lift(self):
        return self.num("measure.lift.mean")

    @property
    def lift_sem(self):
        return self.num("measure.lift.sem", 0.0)

    @property
    def lift_scaled(self):
        v = self.num("scaled.lift")
        return v if not math.isnan(v) else self.lift / self.force_scale

    @property
    def lift_scaled_sem(self):
        v = self.num("scaled.lift_sem")
        return v if not math.isnan(v) else self.lift_sem / self.force_scale

    @property
    def drag(self):
        return self.num("measure.drag.mean")

    @property
    def drag_sem(self):
        return self.num("measure.drag.sem", 0.0)

    @property
    def inertial_number(self):
        v = self.num("derived.inertial_number")
        if not math.isnan(v):
            return v
        return self.shear_rate * self.d / math.sqrt(self.pressure / self.rho)


SetKey = namedtuple("SetKey", "shear_rate pressure size_ratio rotation "
                              "angular_velocity_scaled motion")


def _r(x):
    return float("%.6g" % x) if not math.isnan(x) else x


def set_key(row):
    w = row.omega0_scaled if row.rotation == "imposed" else 0.0
    return SetKey(_r(row.shear_rate), _r(row.pressure), _r(row.size_ratio),
                  row.rotation, _r(w), row.motion)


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
        self._fits = None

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

    # --- optional fits table ---
    def fits(self):
        """{(shear_rate, pressure, size_ratio): {"lift_max":..,"slip_zero":..}}
        from DIR/fits.csv, or {} when absent/unusable."""
        if self._fits is None:
            self._fits = read_fits(os.path.join(self.dir, "fits.csv"))
        return self._fits


_FIT_KEYS = {
    "shear_rate": ("shear_rate", "case.flow.shear_rate", "gamma0"),
    "pressure": ("pressure", "case.flow.pressure", "P0"),
    "size_ratio": ("size_ratio", "case.intruder.size_ratio", "R"),
    "lift_max": ("lift_max", "fit.lift_max", "F_L_max", "lift_peak"),
    "slip_zero": ("slip_zero", "fit.slip_zero", "slip_at_zero_lift",
                  "u_s_zero", "slip_zero_lift"),
    "rotation": ("rotation", "case.intruder.rotation"),
    "motion": ("motion", "case.intruder.motion"),
}


def read_fits(path):
    if not os.path.isfile(path):
        return {}
    header, raw = read_csv(path)

    def pick(name):
        for c in _FIT_KEYS[name]:
            if c in header:
                return c
        return None

    cols = {k: pick(k) for k in _FIT_KEYS}
    if not all(cols[k] for k in ("shear_rate", "pressure", "size_ratio")) or \
            not (cols["lift_max"] or cols["slip_zero"]):
        raise DataError("%s: needs columns shear_rate, pressure, size_ratio and "
                        "lift_max and/or slip_zero (see docs/figures.md)" % path)
    out = {}
    for r in raw:
        if cols["rotation"] and r[cols["rotation"]].strip().lower() not in ("", "none"):
            continue
        if cols["motion"] and r[cols["motion"]].strip().lower() not in ("", "fixed"):
            continue
        key = (_r(to_float(r[cols["shear_rate"]])), _r(to_float(r[cols["pressure"]])),
               _r(to_float(r[cols["size_ratio"]])))
        out[key] = {
            "lift_max": to_float(r[cols["lift_max"]]) if cols["lift_max"] else math.nan,
            "slip_zero": to_float(r[cols["slip_zero"]]) if cols["slip_zero"] else math.nan,
        }
    return out
