"""Every CSV granlift writes loads by default: its header is the first line
(no '#' rows before or after it) and its units are in NAME.units.json beside
it, one unit per column in column order (io/csv_table.hpp). Checked on the
files of a tiny run, a tiny sweep, a tiny `granlift fluid` and on the
stdout of `granlift theory`."""
import glob
import io
import json
import os

import numpy as np
import pandas as pd
import pytest

from conftest import SOURCE_DIR, TINY_STUDY, granlift


def check_csv(path):
    df = pd.read_csv(path)
    with open(path, encoding="utf-8") as f:
        first = f.readline().rstrip("\n")
    assert not first.startswith("#"), path
    assert list(df.columns) == first.split(","), path
    assert all(not str(c).startswith(("#", "Unnamed")) for c in df.columns), (path, list(df.columns))
    if len(df):
        assert not df.iloc[:, 0].astype(str).str.startswith("#").any(), path
    sidecar = path[:-4] + ".units.json"
    assert os.path.isfile(sidecar), "no units sidecar for " + path
    with open(sidecar, encoding="utf-8") as f:
        units = json.load(f)
    assert list(units) == list(df.columns), path
    assert all(isinstance(u, str) for u in units.values()), path
    return df, units


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory, tiny_case_file):
    out = str(tmp_path_factory.mktemp("run") / "out")
    r = granlift("run", tiny_case_file, "--quiet", "--out", out)
    assert r.returncode == 0, r.stderr
    return out


def test_run_files(run_dir):
    paths = sorted(glob.glob(os.path.join(run_dir, "*.csv")))
    names = {os.path.basename(p) for p in paths}
    assert {"timeseries.csv", "velocity_profile.csv", "surface.csv", "field_xz.csv",
            "pathlines.csv"} <= names, names
    for p in paths:
        check_csv(p)
    ts, units = check_csv(os.path.join(run_dir, "timeseries.csv"))
    assert units["intruder_fz"] == "N" and units["time"] == "s"
    assert (ts["phase"] == 3).any()
    # numpy reads it too, by name.
    a = np.genfromtxt(os.path.join(run_dir, "timeseries.csv"), delimiter=",", names=True)
    assert a["intruder_fz"].shape == (len(ts),)


def test_sweep_files(tmp_path):
    study = tmp_path / "tiny-study.toml"
    study.write_text(TINY_STUDY)
    out = str(tmp_path / "o")
    r = granlift("sweep", str(study), "--out", out, "--jobs", "2")
    assert r.returncode == 0, r.stdout + r.stderr
    paths = sorted(glob.glob(os.path.join(out, "*.csv")) + glob.glob(os.path.join(out, "cases", "*", "*.csv")))
    assert {"results.csv", "fits.csv"} <= {os.path.basename(p) for p in paths}
    for p in paths:
        check_csv(p)
    results, units = check_csv(os.path.join(out, "results.csv"))
    assert len(results) == 2
    assert units["measure.lift.mean"] == "N"
    assert units["case.flow.pressure"] == "Pa"
    assert units["case.bed.diameter"] == "m"
    assert units["scaled.lift"] == "1"
    assert units["status"] == ""
    assert units["case.intruder.motion"] == ""


def test_fluid_files(tmp_path, tiny_case_file):
    out = str(tmp_path / "fluid")
    r = granlift("fluid", tiny_case_file, "--slip", "0.1", "--outer-radius", "3",
                 "--grid-size", "4x4x16", "--out", out)
    assert r.returncode == 0, r.stderr
    paths = sorted(glob.glob(os.path.join(out, "*.csv")))
    assert len(paths) == 4, paths
    for p in paths:
        check_csv(p)
    fl, units = check_csv(os.path.join(out, "fluid.csv"))
    assert units["lift"] == "N" and units["eta"] == "Pa s"
    assert fl["wall"].iloc[0] == "no-slip"


def test_theory_stdout_is_a_csv():
    r = granlift("theory", os.path.join(SOURCE_DIR, "examples", "paper-base.toml"), "--slip", "0,0.1")
    assert r.returncode == 0, r.stderr
    df = pd.read_csv(io.StringIO(r.stdout))
    assert list(df.columns)[:3] == ["slip_velocity", "slip_scaled", "lift_saffman"]
    assert len(df) == 2
