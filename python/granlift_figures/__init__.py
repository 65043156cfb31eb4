"""granlift figure package: paper figures from a granlift study directory.

Layout
------
data         reading results.csv and timeseries; rows and data sets
fits         reading fits.csv (the per-set lift fits of the C++ gather)
fluid_data   reading DIR/fluid (granlift fluid), its pathlines included
micro_data   reading per-case surface.csv, field_xz.csv, pathlines.csv,
             snapshots; pairing granular cases with fluid maps
theory       fluid-theory curves, from ``granlift theory`` or the module's
             granlift.theory (the same C++)
sphere_maps  drawing intruder surface maps
common       plotting helpers and data-set pickers shared by the figures
style        journal rcParams, per-data-set symbols, colours and labels
registry     the figure registry (``@figure``) and the rendering context
             (writing files, or collecting Figures for granlift.figures)
figs_*       figure modules; each registers its figure functions on import
             and imports no other figure module

Every number plotted is read, not computed: the scales, I, eta, Re_i, C_D,
the scaled forces and the fits come from the C++ (results.csv, fits.csv,
fluid.csv, granlift theory). A figure whose column is missing says which.
A new figure type is a new ``figs_<topic>.py`` module whose functions are
decorated with ``@figure`` and imported in ``registry.all_figures``.
"""

__all__ = ["main"]


def main(argv=None):
    from .cli import main as _main
    return _main(argv)
