"""Fluid-theory curves from ``granlift theory CASE --slip LIST``.

The formulas live in the C++ theory module only (one source of truth); this
module just runs the command and parses its CSV:

    # comment line
    slip_velocity,slip_scaled,lift_saffman,lift_shi_rzehak,
    lift_leading_hemisphere,lift_positive_pressure,drag_stokes

The CASE file is the case's own TOML in ``DIR/cases/<name>/`` when one is
there, otherwise a minimal one written from the row: the theory needs only
d, rho, R, P0 and gamma0 (every other key keeps its default).

``ModuleTheoryProvider`` gives the same columns from the C++ module in this
process (``granlift.theory``, the functions ``granlift theory`` calls), for
``granlift.figures``, which has the module but may have no executable.
"""
import os
import re
import subprocess
import tempfile

import numpy as np

from .data import read_csv, to_float, DataError

COLUMNS = ("slip_velocity", "slip_scaled", "lift_saffman", "lift_shi_rzehak",
           "lift_leading_hemisphere", "lift_positive_pressure", "drag_stokes")

_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$|^[+-]?(inf|nan)$")
_BARE = re.compile(r"^(true|false)$")


class TheoryUnavailable(Exception):
    pass


# The case keys the fluid theory depends on (section, key, Row attribute).
THEORY_KEYS = (("bed", "diameter", "d"), ("bed", "density", "rho"),
               ("intruder", "size_ratio", "size_ratio"), ("flow", "pressure", "pressure"),
               ("flow", "shear_rate", "shear_rate"))


def theory_case_toml(row):
    """Minimal TOML case for ``granlift theory``: the keys it depends on,
    as floats."""
    lines, last = [], None
    for sec, key, attr in THEORY_KEYS:
        if sec != last:
            lines.append("%s[%s]" % ("\n" if last else "", sec))
            last = sec
        lines.append("%s = %r" % (key, float(getattr(row, attr))))
    return "\n".join(lines) + "\n"


def case_toml(row):
    """TOML text of the case in a results row (its case.<section>.<key>
    columns, empty values left out)."""
    sections = {}
    for col, val in row.raw.items():
        if col is None or not col.startswith("case."):
            continue
        parts = col.split(".")
        if len(parts) != 3:
            continue
        val = (val or "").strip()
        if val == "":
            continue
        sections.setdefault(parts[1], []).append((parts[2], val))
    lines = []
    for sec, items in sections.items():
        lines.append("[%s]" % sec)
        for k, v in items:
            if _NUMBER.match(v) or _BARE.match(v):
                lines.append("%s = %s" % (k, v))
            else:
                lines.append('%s = "%s"' % (k, v.replace("\\", "\\\\").replace('"', '\\"')))
        lines.append("")
    return "\n".join(lines)


class TheoryProvider:
    """Runs ``granlift theory`` once per (case, slip list) and caches."""

    def __init__(self, granlift, study, workdir=None, timeout=60):
        self.granlift = granlift
        self.study = study
        self.timeout = timeout
        self.workdir = workdir
        self._cache = {}

    def _own_case_file(self, row):
        """The case's own TOML in DIR/cases/<name>/, or None."""
        cdir = os.path.join(self.study.dir, "cases", row.name)
        for cand in ("case.resolved.toml", "case.toml", row.name + ".toml"):
            p = os.path.join(cdir, cand)
            if os.path.isfile(p):
                return p
        return None

    def _case_file(self, row, tmpdir):
        own = self._own_case_file(row)
        if own:
            return own
        p = os.path.join(tmpdir, "case.toml")
        with open(p, "w") as f:
            f.write(theory_case_toml(row))
        return p

    def curves(self, row, slips):
        """dict column -> array for the case of ``row`` at ``slips`` (m/s).
        Raises TheoryUnavailable with the reason."""
        if not self.granlift:
            raise TheoryUnavailable("no granlift executable given (--granlift)")
        if not (os.path.isfile(self.granlift) and os.access(self.granlift, os.X_OK)):
            raise TheoryUnavailable("granlift executable not found: %s" % self.granlift)
        slips = [float(s) for s in slips]
        key = (row.name, tuple(slips))
        if key in self._cache:
            return self._cache[key]
        slip_list = ",".join("%.10g" % s for s in slips)
        with tempfile.TemporaryDirectory(dir=self.workdir) as tmp:
            case = self._case_file(row, tmp)
            # "--slip=LIST": a list starting with a negative number must not
            # look like a flag.
            cmd = [self.granlift, "theory", case, "--slip=" + slip_list]
            try:
                proc = subprocess.run(cmd, capture_output=True, text=True,
                                      timeout=self.timeout)
            except (OSError, subprocess.TimeoutExpired) as e:
                raise TheoryUnavailable("'granlift theory' failed to run: %s" % e)
            if proc.returncode != 0:
                msg = (proc.stderr or proc.stdout).strip().splitlines()
                raise TheoryUnavailable("'granlift theory' exited %d: %s" % (
                    proc.returncode, msg[-1] if msg else "(no message)"))
            out = os.path.join(tmp, "theory.csv")
            with open(out, "w") as f:
                f.write(proc.stdout)
            try:
                header, raw = read_csv(out)
            except DataError as e:
                raise TheoryUnavailable("'granlift theory' output unreadable: %s" % e)
        missing = [c for c in ("slip_velocity",) if c not in header]
        if missing or not raw:
            raise TheoryUnavailable("'granlift theory' printed no slip_velocity table")
        res = {c: np.array([to_float(r.get(c)) for r in raw]) for c in header}
        self._cache[key] = res
        return res


class ModuleTheoryProvider(TheoryProvider):
    """The curves of ``granlift theory`` from the C++ module ``granlift``
    (passed in; this package does not import it): the case is loaded by
    ``granlift.Case`` (the command line's checks), its analogue is
    ``granlift.theory.fluid_analogue`` (phi = 0.58, as ``granlift theory``'s
    default) and each column is the same C++ function, evaluated on the
    slips as an array."""

    def __init__(self, granlift, study):
        super().__init__(None, study)
        self.module = granlift

    def _case(self, row):
        own = self._own_case_file(row)
        if own:
            return self.module.Case.load(own)
        case = self.module.Case()
        for sec, key, attr in THEORY_KEYS:
            case.set("%s.%s" % (sec, key), float(getattr(row, attr)))
        return case

    def curves(self, row, slips):
        slips = np.array([float(s) for s in slips])
        key = (row.name, tuple(slips))
        if key in self._cache:
            return self._cache[key]
        th = self.module.theory
        try:
            case = self._case(row)
            f = th.fluid_analogue(case)
            d = case.resolved()["bed"]["diameter"]
        except (ValueError, TypeError) as e:  # CaseError, a parameter out of range
            raise TheoryUnavailable("granlift.theory for case %s: %s" % (row.name, e))
        scale = th.slip_velocity_scale(f.shear_rate, 2.0 * f.radius, d)
        res = {"slip_velocity": slips,
               "slip_scaled": slips / scale,
               "lift_saffman": np.asarray(th.saffman_lift(f, slips), float),
               "lift_shi_rzehak": np.asarray(th.shi_rzehak_lift(f, slips), float),
               "lift_leading_hemisphere": np.asarray(th.leading_hemisphere_lift(f, slips), float),
               "lift_positive_pressure": np.asarray(th.positive_pressure_lift(f, slips), float),
               "drag_stokes": np.asarray(th.stokes_drag(f, slips), float)}
        self._cache[key] = res
        return res
