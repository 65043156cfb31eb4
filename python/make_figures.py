#!/usr/bin/env python3
"""Draw the paper's figures from a granlift study directory.

Usage: make_figures.py DIR [--out FIGDIR] [--format png,pdf] [--granlift EXE]
       [--only fig2,fig6] [--list]

Normally run through ``granlift figures DIR`` (see docs/figures.md).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def _need_matplotlib():
    try:
        import numpy  # noqa: F401
        import matplotlib  # noqa: F401
    except ImportError as e:
        sys.stderr.write(
            "granlift figures: error: %s for %s; install the Debian packages: "
            "apt-get install python3-matplotlib python3-numpy\n" % (e, sys.executable))
        sys.exit(3)


if __name__ == "__main__":
    _need_matplotlib()
    os.environ.setdefault("MPLBACKEND", "Agg")
    from granlift_figures.cli import main
    sys.exit(main())
