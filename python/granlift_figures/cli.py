"""Command line: make_figures.py DIR [--out FIGDIR] [--format png,pdf]
[--granlift EXE] [--only fig2,fig6] [--list].

Exit status: 0 when every figure was written or skipped for want of data;
1 when a figure failed unexpectedly; 2 for bad arguments or an unreadable
study directory (no results.csv, malformed table).
"""
import argparse
import os
import sys
import traceback

FORMATS = ("png", "pdf", "svg")


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        self.print_usage(sys.stderr)
        sys.stderr.write("granlift figures: error: %s\n" % message)
        sys.exit(2)


def parse_args(argv):
    p = _Parser(prog="granlift figures",
                description="Draw the paper's figures from a granlift study directory.")
    p.add_argument("dir", metavar="DIR", help="study directory with results.csv")
    p.add_argument("--out", metavar="FIGDIR", help="output folder (default DIR/figures)")
    p.add_argument("--format", default="png,pdf", metavar="LIST",
                   help="comma-separated file formats: png, pdf, svg (default png,pdf)")
    p.add_argument("--granlift", metavar="EXE",
                   help="granlift executable used for 'granlift theory' curves")
    p.add_argument("--only", metavar="LIST", help="comma-separated figure names")
    p.add_argument("--list", action="store_true", help="list the figures and exit")
    a = p.parse_args(argv)
    fmts = [f.strip().lower() for f in a.format.split(",") if f.strip()]
    bad = [f for f in fmts if f not in FORMATS]
    if not fmts or bad:
        p.error("--format: %s is not one of %s" % (
            ", ".join(bad) if bad else "(empty)", ", ".join(FORMATS)))
    a.formats = list(dict.fromkeys(fmts))
    return a, p


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    if "--list" in argv:
        from .registry import all_figures
        for spec in all_figures().values():
            print("%-7s %s" % (spec.name, spec.title))
        return 0
    a, parser = parse_args(argv)
    from .registry import Context, Skip, all_figures
    from .data import DataError, Study
    from .theory import TheoryProvider

    registry = all_figures()
    names = list(registry)
    if a.only:
        want = [n.strip() for n in a.only.split(",") if n.strip()]
        unknown = [n for n in want if n not in registry]
        if unknown:
            parser.error("--only: unknown figure(s) %s (known: %s)"
                         % (", ".join(unknown), ", ".join(names)))
        names = want
    try:
        study = Study(a.dir)
    except DataError as e:
        sys.stderr.write("granlift figures: error: %s\n" % e)
        return 2
    outdir = a.out or os.path.join(a.dir, "figures")
    try:
        os.makedirs(outdir, exist_ok=True)
    except OSError as e:
        sys.stderr.write("granlift figures: error: --out %s: %s\n" % (outdir, e.strerror))
        return 2
    theory = TheoryProvider(a.granlift, study)
    ctx = Context(study, outdir, a.formats, theory)
    print("granlift figures: %s: %d case(s)%s" % (
        study.results_path, len(study.all_rows),
        ", %d left out by status" % study.excluded if study.excluded else ""))
    failed = 0
    lines = []
    for name in names:
        spec = registry[name]
        before, nnotes = len(ctx.written), len(ctx.notes)
        try:
            spec.func(ctx)
        except (Skip, DataError) as e:
            entry = "%s: skipped, %s" % (name, e)
        except Exception as e:  # a bug: say so, keep going, exit 1
            failed += 1
            entry = "%s: FAILED, %s: %s" % (name, type(e).__name__, e)
            traceback.print_exc(file=sys.stderr)
        else:
            paths = ctx.written[before:]
            entry = ("%s: wrote %s" % (name, ", ".join(paths)) if paths
                     else "%s: skipped, nothing drawn" % name)
        block = [entry] + ["  note: " + n for n in ctx.notes[nnotes:]]
        lines.extend(block)
        print("\n".join(block))
        sys.stdout.flush()
    report = os.path.join(outdir, "figures_report.txt")
    with open(report, "w") as f:
        f.write("\n".join(lines) + "\n")
    nw = sum(1 for ln in lines if ": wrote " in ln)
    ns = sum(1 for ln in lines if ": skipped, " in ln)
    print("granlift figures: %d written, %d skipped, %d failed (report %s)"
          % (nw, ns, failed, report))
    return 1 if failed else 0
