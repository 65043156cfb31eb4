#!/usr/bin/env python3
"""Draw one granlift run: plot_run.py RUNDIR --granlift EXE [--out DIR]
[--format png,pdf] [--provenance JSON].

Normally run through ``granlift plot RUNDIR`` (see docs/figures.md).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

if __name__ == "__main__":
    try:
        import numpy  # noqa: F401
        import matplotlib  # noqa: F401
    except ImportError as e:
        sys.stderr.write("granlift plot: error: %s for %s; install the Debian packages: "
                         "apt-get install python3-matplotlib python3-numpy\n" % (e, sys.executable))
        sys.exit(3)
    os.environ.setdefault("MPLBACKEND", "Agg")
    from granlift_figures.run_figure import main
    sys.exit(main())
