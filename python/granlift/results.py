"""A run's and a study's tables as pandas DataFrames.

Every CSV granlift writes has its header on the first line and its units in
the sidecar NAME.units.json ({column: unit}; "1" dimensionless, "" text;
docs/studies.md). read_table puts them in ``df.attrs["units"]`` and the
file in ``df.attrs["source"]``.
"""
import json
import os

import pandas as pd


def read_units(csv_path):
    """{column: unit} from NAME.units.json beside NAME.csv ({} if absent)."""
    base = csv_path[:-4] if csv_path.endswith(".csv") else csv_path
    try:
        with open(base + ".units.json", encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        return {}


def read_table(csv_path):
    """One granlift CSV as a DataFrame with attrs units and source."""
    df = pd.read_csv(csv_path)
    df.attrs["units"] = read_units(csv_path)
    df.attrs["source"] = os.path.abspath(csv_path)
    return df


def _need(path, what):
    if not os.path.isfile(path):
        raise FileNotFoundError("%s: no %s (%s)" % (path, os.path.basename(path), what))


def load_run(directory):
    """The time series of a run folder (``granlift run CASE --out DIR`` or
    ``granlift.run``): timeseries.csv as a DataFrame, its units in
    ``attrs["units"]``, the run's summary.json (if written) in
    ``attrs["summary"]``. The other tables of the folder are
    ``read_table(DIR/velocity_profile.csv)`` etc."""
    path = os.path.join(directory, "timeseries.csv")
    _need(path, "written by granlift run")
    df = read_table(path)
    summary = os.path.join(directory, "summary.json")
    if os.path.isfile(summary):
        with open(summary, encoding="utf-8") as f:
            df.attrs["summary"] = json.load(f)
    return df


def load_study(directory, table="results"):
    """A study folder's (``granlift sweep``) results.csv (one row per case)
    or, with table="fits", fits.csv (one row per data set), units in
    ``attrs["units"]``."""
    if table not in ("results", "fits"):
        raise ValueError("table %r: use 'results' or 'fits'" % (table,))
    path = os.path.join(directory, table + ".csv")
    _need(path, "written by granlift sweep")
    return read_table(path)
