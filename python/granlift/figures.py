"""The paper's figures of a study and the figure of one run, as matplotlib
Figures (docs/python.md, "Figures").

    import granlift.figures
    granlift.figures.names()                       # {"fig2": "Lift force vs slip velocity ...", ...}
    figs = granlift.figures.draw("fig2", "runs/study")   # {"fig2_lift_vs_slip": Figure}
    figs["fig2_lift_vs_slip"].savefig("fig2.png")
    fig = granlift.figures.plot_run("runs/x")      # what `granlift plot runs/x` draws

They are drawn by granlift_figures, the package behind ``granlift figures``
and ``granlift plot``, from the files the C++ writes; the theory curves come
from granlift.theory and a run's statistics from ``granlift stats``. This
module leaves matplotlib's backend and rcParams as it finds them: the
journal style applies inside each call only, and the figures are open
pyplot figures (``plt.show()`` shows them, ``plt.close(fig)`` frees one).
``import granlift`` does not import this module or matplotlib;
``granlift.figures`` does, on first use.
"""
import os
import shutil

__all__ = ["Figures", "Skip", "names", "draw", "plot_run", "find_executable"]


class Skip(ValueError):
    """The study has no data for the figure: ``figure`` names it, ``reason``
    says what is missing (the reason ``granlift figures`` prints when it
    skips it)."""

    def __init__(self, figure, reason):
        super().__init__("%s: not drawn: %s" % (figure, reason))
        self.figure, self.reason = figure, reason


class Figures(dict):
    """{stem: matplotlib.figure.Figure} of one paper figure, in the order
    drawn; ``stem`` is the file name ``granlift figures`` gives it (without
    the extension). ``notes`` holds the figure's remarks (what it left out
    or drew instead), as in ``figures_report.txt``."""

    def __init__(self, figures=(), notes=()):
        super().__init__(figures)
        self.notes = list(notes)


def _package():
    try:
        import granlift_figures  # noqa: F401
        import matplotlib  # noqa: F401
    except ImportError as e:
        raise ImportError("granlift.figures needs granlift_figures (installed beside granlift; "
                          "in the build tree PYTHONPATH=build/python:python) and matplotlib "
                          "(apt-get install python3-matplotlib): %s" % e) from e
    from granlift_figures import registry
    return registry


def names():
    """{name: title} of the paper's figures, in the paper's order (as
    ``granlift figures --list``)."""
    return {n: spec.title for n, spec in _package().all_figures().items()}


def _study(study_dir, what):
    from granlift_figures.data import DataError, Study
    try:
        return Study(os.fspath(study_dir))
    except DataError as e:
        raise ValueError("%s: %s" % (what, e)) from e


def draw(name, study_dir):
    """Draws the paper's figure ``name`` (one of ``names()``) from the
    study directory ``study_dir`` (its results.csv, fits.csv, case
    directories and fluid/): returns ``Figures``, a dict {stem: Figure}
    with one entry for every figure file ``granlift figures --only name``
    would write (one for each figure of the paper so far), and writes
    nothing.

    Raises ValueError for an unknown name or a study directory without a
    readable results.csv, and ``Skip`` (a ValueError) naming the figure and
    the reason when the study has no data for it."""
    registry = _package()
    figures = registry.all_figures()
    if name not in figures:
        raise ValueError("unknown figure %r (known: %s)" % (name, ", ".join(figures)))
    study = _study(study_dir, "granlift.figures.draw(%r)" % name)
    import granlift
    import matplotlib
    from granlift_figures.data import DataError
    from granlift_figures.theory import ModuleTheoryProvider

    ctx = registry.Context(study, None, [], ModuleTheoryProvider(granlift, study), collect=True)
    with matplotlib.rc_context():  # the journal style (style.apply) for this call only
        try:
            figures[name].func(ctx)
        except (registry.Skip, DataError) as e:
            _close(ctx.figures.values())
            raise Skip(name, str(e)) from e
        except BaseException:
            _close(ctx.figures.values())
            raise
    if not ctx.figures:
        raise Skip(name, "nothing drawn")
    return Figures(ctx.figures, ctx.notes)


def _close(figs):
    import matplotlib.pyplot as plt
    for f in list(figs):
        plt.close(f)


def find_executable(granlift=None):
    """The granlift executable: ``granlift`` when given, else the one
    beside this package (the build tree's ``build/granlift`` for
    ``build/python/granlift``; an install's ``PREFIX/bin/granlift`` for
    ``PREFIX/lib/python3/dist-packages/granlift``), else ``granlift`` on
    PATH. Raises FileNotFoundError saying where it looked."""
    if granlift is not None:
        exe = os.fspath(granlift)
        if os.path.isfile(exe) and os.access(exe, os.X_OK):
            return exe
        raise FileNotFoundError("granlift executable %s: not an executable file" % exe)
    here = os.path.dirname(os.path.abspath(__file__))
    tried = []
    d = here
    for _ in range(6):  # PREFIX/lib/python3/dist-packages/granlift: 4 levels
        d = os.path.dirname(d)
        for cand in (os.path.join(d, "granlift"), os.path.join(d, "bin", "granlift")):
            tried.append(cand)
            if os.path.isfile(cand) and os.access(cand, os.X_OK):
                return cand
    on_path = shutil.which("granlift")
    if on_path:
        return on_path
    raise FileNotFoundError("no granlift executable beside %s (tried %s) nor on PATH; "
                            "pass granlift=PATH" % (here, ", ".join(tried)))


def plot_run(run_dir, granlift=None):
    """The figure ``granlift plot run_dir`` draws, as one Figure: seven
    panels over time (lift, drag, wall pressures with P0, packing fraction,
    wall gap, intruder z and omega_y, the running SE and n_eff), the phases
    shaded, the steadiness verdict and the provenance line below. Works on
    finished, unfinished and resumed runs. Its statistics come from
    ``granlift stats`` of the executable ``find_executable(granlift)``.

    Raises ValueError when run_dir has no timeseries.csv with samples or
    no case.resolved.toml."""
    _package()
    exe = find_executable(granlift)
    import granlift as _granlift
    import matplotlib
    from granlift_figures import run_figure
    from granlift_figures.data import DataError
    from granlift_figures.run_data import Run

    import matplotlib.pyplot as plt

    what = "granlift.figures.plot_run(%r)" % os.fspath(run_dir)
    before = set(plt.get_fignums())
    with matplotlib.rc_context():  # the style of `granlift plot` for this call only
        try:
            run = Run(os.fspath(run_dir), exe)
            return run_figure.draw(run, _granlift.provenance())
        except BaseException as e:
            for n in set(plt.get_fignums()) - before:  # a figure begun, not returned
                plt.close(n)
            if isinstance(e, DataError):
                raise ValueError("%s: %s" % (what, e)) from e
            raise
