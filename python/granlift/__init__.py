"""granlift in python: cases, runs and a steppable shear cell, the C++
statistics, theory and fluid solver, and a run's or a study's tables as
pandas DataFrames (docs/python.md).

    import granlift
    case = granlift.Case.load("examples/quickstart.toml")
    case.set("flow.slip_velocity_scaled", 0.5)
    summary = granlift.run(case, out="runs/x", threads=2)
    ts = granlift.load_run("runs/x")            # timeseries.csv, units in ts.attrs
    granlift.stats.correlated_mean(ts["intruder_fz"][ts["phase"] == 3])

Everything numeric is the C++ code of src/ (granlift._granlift); this
package only reads the files it writes. ``granlift.provenance()`` is the
build and process record that summary.json["provenance"] holds;
``granlift.figures`` (imported on first use, with matplotlib) draws the
paper's figures and a run's figure as matplotlib Figures.
"""
import sys as _sys

from ._granlift import CaseError, Case, Simulation, gather, run, stats, theory
from ._granlift import __version__, provenance
from .results import load_run, load_study, read_table, read_units

try:  # built with the fluid solver (GRANLIFT_FLUID, UMFPACK)
    from ._granlift import fluid
except ImportError:  # pragma: no cover - a build without UMFPACK
    fluid = None

# `import granlift.stats` etc. find the C++ submodules.
for _name in ("stats", "theory", "fluid"):
    if globals().get(_name) is not None:
        _sys.modules[__name__ + "." + _name] = globals()[_name]


def __getattr__(name):
    # granlift.figures on first use: `import granlift` imports no matplotlib.
    if name == "figures":
        import importlib
        return importlib.import_module(__name__ + ".figures")
    raise AttributeError("module %r has no attribute %r" % (__name__, name))


__all__ = ["Case", "CaseError", "Simulation", "gather", "run", "stats", "theory", "fluid",
           "load_run", "load_study", "read_table", "read_units", "provenance",
           "__version__"]
