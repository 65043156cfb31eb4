"""Reading DIR/fits.csv: the per-set lift fits of figure 5b.

The C++ sweep's gather fits each data set (src/stats/fit.hpp: a weighted
parabola about the lift maximum, a weighted line about the + to - sign
change of F_L) and writes one row per set, header on the first line:

    set,shear_rate,pressure,size_ratio,motion,rotation,angular_velocity_scaled,
    inertial_number,points,lift_max_scaled,lift_max_scaled_sem,
    slip_at_lift_max_scaled,slip_at_lift_max_scaled_sem,
    zero_crossing_slip_scaled,zero_crossing_slip_scaled_sem,lift_max,
    lift_max_sem,zero_crossing_slip,zero_crossing_slip_sem,fit_note

A set is the runs sharing (shear_rate, pressure, size_ratio, motion,
rotation, angular_velocity_scaled, the latter 0 unless the rotation is
imposed): the key of data.set_key. Empty values read as nan; fit_note says
why a fit is missing.
"""
import os
from collections import namedtuple

from .data import DataError, make_set_key, read_csv, to_float

KEY_COLUMNS = ("shear_rate", "pressure", "size_ratio", "motion", "rotation",
               "angular_velocity_scaled")
VALUE_COLUMNS = ("inertial_number", "points", "lift_max_scaled", "lift_max_scaled_sem",
                 "slip_at_lift_max_scaled", "slip_at_lift_max_scaled_sem",
                 "zero_crossing_slip_scaled", "zero_crossing_slip_scaled_sem", "lift_max",
                 "lift_max_sem", "zero_crossing_slip", "zero_crossing_slip_sem")
COLUMNS = ("set",) + KEY_COLUMNS + VALUE_COLUMNS + ("fit_note",)

Fit = namedtuple("Fit", ("set",) + VALUE_COLUMNS + ("fit_note",))


def read_fits(path):
    """{SetKey: Fit} of a fits.csv, or None when the file does not exist.
    DataError names a missing column or a set given twice."""
    if not os.path.isfile(path):
        return None
    header, raw = read_csv(path)
    missing = [c for c in COLUMNS if c not in header]
    if missing:
        raise DataError("%s: missing column(s) %s" % (path, ", ".join(missing)))
    out = {}
    for i, r in enumerate(raw):
        key = make_set_key(to_float(r["shear_rate"]), to_float(r["pressure"]),
                           to_float(r["size_ratio"]), r["rotation"].strip().lower(),
                           to_float(r["angular_velocity_scaled"]), r["motion"].strip().lower())
        if key in out:
            raise DataError("%s: line %d repeats the set of line %d (%s)"
                            % (path, i + 2, out[key][0] + 2, r["set"].strip()))
        fit = Fit(r["set"].strip(), *[to_float(r[c]) for c in VALUE_COLUMNS],
                  fit_note=r["fit_note"].strip())
        out[key] = (i, fit)
    return {k: v[1] for k, v in out.items()}
