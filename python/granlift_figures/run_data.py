"""One run directory of ``granlift run`` for ``granlift plot``.

Reads ``timeseries.csv`` (through data.read_columns), ``case.resolved.toml``,
``summary.json`` (absent while a run is unfinished) and ``provenance.json``
(one entry per process that ran it). Every statistic (means, correlated
standard errors, n_eff, the halves check) comes from ``granlift stats``
(the C++, stats/steadiness.hpp); nothing here recomputes one.
"""
import json
import os
import subprocess

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

from .data import DataError, read_columns

TIMESERIES_COLUMNS = ["time", "phase", "intruder_fx", "intruder_fz", "intruder_z", "intruder_wy",
                      "wall_pressure_top", "wall_pressure_bottom", "wall_z_top", "wall_z_bottom",
                      "packing_fraction"]

# The columns whose measure-phase statistics the figure shows.
STATS_COLUMNS = ["intruder_fz", "intruder_fx", "wall_pressure_top", "wall_pressure_bottom",
                 "packing_fraction", "intruder_wy"]

RUNNING_POINTS = 40


def _read_json(path):
    if not os.path.isfile(path):
        return None
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        raise DataError("%s: not readable JSON: %s" % (path, e))


def _read_case(path):
    if not os.path.isfile(path):
        raise DataError("%s does not exist (the run writes it when it starts)" % path)
    if tomllib is None:
        raise DataError("reading %s needs Python 3.11 (tomllib)" % path)
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except (OSError, ValueError) as e:
        raise DataError("%s: %s" % (path, e))


class Run:
    """A run directory: its samples, case, summary and provenance."""

    def __init__(self, directory, granlift):
        self.dir = directory
        self.granlift = granlift
        self.timeseries_path = os.path.join(directory, "timeseries.csv")
        self.ts = read_columns(self.timeseries_path, TIMESERIES_COLUMNS)
        if len(self.ts["time"]) == 0:
            raise DataError("%s has no samples yet" % self.timeseries_path)
        self.case = _read_case(os.path.join(directory, "case.resolved.toml"))
        self.summary = _read_json(os.path.join(directory, "summary.json"))
        prov = _read_json(os.path.join(directory, "provenance.json")) or {}
        self.sessions = prov.get("sessions", [])
        self._stats = {}

    # --- what the run is ---
    @property
    def finished(self):
        return self.summary is not None

    @property
    def resumes(self):
        """How many times the run was resumed (provenance.json sessions)."""
        if self.sessions:
            return len(self.sessions) - 1
        return 1 if self.summary and self.summary.get("performance", {}).get("resumed") else 0

    def case_value(self, section, key):
        try:
            return self.case[section][key]
        except KeyError:
            raise DataError("%s: no %s.%s" % (os.path.join(self.dir, "case.resolved.toml"),
                                              section, key))

    def phase_spans(self):
        """[(phase, t_first, t_last)] of consecutive samples in one phase."""
        t, ph = self.ts["time"], self.ts["phase"]
        spans = []
        start = 0
        for i in range(1, len(t) + 1):
            if i == len(t) or ph[i] != ph[start]:
                spans.append((int(ph[start]), t[start], t[i - 1]))
                start = i
        return spans

    def measure_start(self):
        """Time of the first measure-phase (phase 3) sample, or None."""
        for p, t0, _ in self.phase_spans():
            if p == 3:
                return t0
        return None

    def measure_samples(self):
        return int((self.ts["phase"] == 3).sum())

    # --- statistics, from granlift stats ---
    def stats(self, column):
        """granlift stats' JSON for the measure phase of a column (with
        "running" and, from 8 samples, "halves"), or None before 2 samples."""
        if column in self._stats:
            return self._stats[column]
        t3, n = self.measure_start(), self.measure_samples()
        out = None
        if t3 is not None and n >= 2:
            cmd = [self.granlift, "stats", self.timeseries_path, "--column", column,
                   "--skip-until", repr(float(t3)), "--running", str(RUNNING_POINTS)]
            if n >= 8:
                cmd.append("--halves")
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                raise DataError("%s failed (%d): %s" % (" ".join(cmd), r.returncode,
                                                        r.stderr.strip()))
            out = json.loads(r.stdout)
        self._stats[column] = out
        return out

    def provenance(self):
        """The builds that wrote the run: its sessions, else the summary's."""
        if self.sessions:
            return self.sessions
        if self.summary and "provenance" in self.summary:
            return [self.summary["provenance"]]
        return []
