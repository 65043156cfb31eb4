"""granlift figure package: paper figures from a granlift study directory.

Layout
------
data      reading results.csv, timeseries, fluid.csv, fits.csv; data sets
analysis  small derived quantities and least-squares fits used for plotting
theory    fluid-theory curves, obtained from ``granlift theory`` (C++)
style     journal rcParams, per-data-set symbols, colours and labels
registry  the figure registry (``@figure``) and the rendering context
figs_*    figure modules; each registers its figure functions on import

A new figure type (e.g. surface stress maps from ``surface.csv``, flow-field
maps from ``field_xz.csv``) is a new ``figs_<topic>.py`` module whose
functions are decorated with ``@figure`` and imported in ``all_figures``.
"""

__all__ = ["main"]


def main(argv=None):
    from .cli import main as _main
    return _main(argv)
