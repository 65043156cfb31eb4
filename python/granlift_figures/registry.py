"""The figure registry and the context a figure function renders in.

A figure function takes a ``Context`` and returns nothing; it calls
``ctx.save(fig, stem)`` for each figure file it makes, ``ctx.note(text)``
for remarks that go into the report, and raises ``Skip(reason)`` when the
study has no data for it. Register it with ``@figure(name, title)``.

A Context writes each saved figure to its files and closes it (``granlift
figures``), or, made with ``collect=True``, keeps it open in
``ctx.figures`` ({stem: Figure}) and writes nothing (``granlift.figures.draw``).
"""
import json
import os
from collections import OrderedDict

import matplotlib.pyplot as plt

from .provenance import figure_metadata

REGISTRY = OrderedDict()


class Skip(Exception):
    """The figure cannot be drawn from this study (the reason says why)."""


class FigureSpec:
    def __init__(self, name, title, func):
        self.name, self.title, self.func = name, title, func


def figure(name, title):
    def deco(func):
        if name in REGISTRY:
            raise ValueError("figure %s registered twice" % name)
        REGISTRY[name] = FigureSpec(name, title, func)
        return func
    return deco


class Context:
    def __init__(self, study, outdir, formats, theory, collect=False):
        self.study = study
        self.outdir = outdir
        self.formats = formats
        self.theory = theory
        self.collect = collect
        self.figures = OrderedDict()
        self.written = []
        self.notes = []

    def _provenance(self):
        """The study's results.provenance.json (the builds behind its
        numbers), or None when the study predates it."""
        path = os.path.join(self.study.dir, "results.provenance.json")
        try:
            with open(path, encoding="utf-8") as f:
                return {"results": json.load(f)}
        except (OSError, ValueError):
            return {"results": None}

    def note(self, text):
        self.notes.append(text)

    def save(self, fig, stem):
        if self.collect:
            self.figures[stem] = fig
            return
        os.makedirs(self.outdir, exist_ok=True)
        for ext in self.formats:
            path = os.path.join(self.outdir, "%s.%s" % (stem, ext))
            fig.savefig(path, format=ext, bbox_inches="tight", pad_inches=0.02,
                        metadata=figure_metadata(ext, "granlift figures %s" % stem,
                                                 self.study.dir, self._provenance()))
            self.written.append(path)
        plt.close(fig)


def all_figures():
    """Import every figure module (each registers its figures)."""
    from . import figs_lift, figs_free, figs_drag, figs_fluid, figs_micro  # noqa: F401
    return OrderedDict(sorted(REGISTRY.items(), key=lambda kv: _order(kv[0])))


def _order(name):
    """fig2 < fig3 < ... < fig12a < figA1 (appendix figures last)."""
    import re
    m = re.match(r"fig(A?)(\d+)(\w*)$", name)
    if not m:
        return (2, 0, name)
    return (1 if m.group(1) else 0, int(m.group(2)), m.group(3))
