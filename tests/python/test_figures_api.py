"""granlift.figures: the paper's figures of a tiny study and the figure of a
tiny run as matplotlib Figures, drawn from the C++'s files (the theory
curves from granlift.theory, as `granlift theory` prints them), with
matplotlib's backend and rcParams left as they were; granlift.provenance()
is summary.json's provenance record."""
import os
import subprocess
import sys
import textwrap

import numpy as np
import pandas as pd
import pytest

import granlift
from conftest import BINARY, TINY_STUDY, granlift as granlift_cli

matplotlib = pytest.importorskip("matplotlib")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import granlift.figures as gf  # noqa: E402


@pytest.fixture(scope="module")
def study_dir(tmp_path_factory):
    """The two-case tiny study (slips u*_s = 0 and 1) of conftest."""
    tmp = tmp_path_factory.mktemp("figstudy")
    (tmp / "tiny-study.toml").write_text(TINY_STUDY)
    out = str(tmp / "o")
    r = granlift_cli("sweep", str(tmp / "tiny-study.toml"), "--out", out, "--jobs", "2")
    assert r.returncode == 0, r.stdout + r.stderr
    return out


@pytest.fixture(scope="module")
def results(study_dir):
    return pd.read_csv(os.path.join(study_dir, "results.csv"))


@pytest.fixture(scope="module")
def run_dir(study_dir, results):
    """One finished case of the study: a run directory."""
    return os.path.join(study_dir, "cases", results["name"].iloc[-1])


def lines_of(fig):
    return [ln for ax in fig.axes for ln in ax.get_lines()]


def test_import_granlift_imports_no_matplotlib():
    code = textwrap.dedent("""
        import sys
        import granlift
        assert "matplotlib" not in sys.modules, "import granlift imported matplotlib"
        assert "granlift.figures" not in sys.modules
        names = granlift.figures.names()      # imported on first use
        assert "matplotlib" in sys.modules and "fig2" in names
    """)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr


def test_names():
    names = gf.names()
    assert list(names)[0] == "fig2" and list(names)[-1] == "figA1"
    assert {"fig2", "fig3", "fig5", "fig6", "fig7", "figA1"} <= set(names)
    assert all(isinstance(t, str) and t for t in names.values())
    assert "Saffman" in names["fig2"]


def test_draw_returns_figures_with_the_studys_data(study_dir, results):
    before = set(plt.get_fignums())
    figs = gf.draw("fig2", study_dir)
    assert isinstance(figs, gf.Figures) and isinstance(figs, dict)
    assert list(figs) == ["fig2_lift_vs_slip"]
    fig = figs["fig2_lift_vs_slip"]
    assert isinstance(fig, Figure)
    # Open pyplot figures, left for the caller; nothing written to the study.
    assert set(plt.get_fignums()) - before == {fig.number}
    assert not os.path.exists(os.path.join(study_dir, "figures"))
    # The DEM points are results.csv's slip and lift.
    xs = np.concatenate([np.asarray(ln.get_xdata(), float) for ln in lines_of(fig)])
    ys = np.concatenate([np.asarray(ln.get_ydata(), float) for ln in lines_of(fig)])
    for u, F in zip(results["case.flow.slip_velocity"], results["measure.lift.mean"]):
        hit = np.isclose(xs, u, rtol=1e-12, atol=0) & np.isclose(ys, F, rtol=1e-12, atol=0)
        assert hit.any(), (u, F)
    # The theory curves come from the C++ module: Saffman's lift of the
    # case's fluid analogue on the curve's own slips.
    saff = [ln for ln in lines_of(fig) if ln.get_label() == "Saffman (1965)"]
    assert len(saff) == 1, [ln.get_label() for ln in lines_of(fig)]
    x, y = np.asarray(saff[0].get_xdata(), float), np.asarray(saff[0].get_ydata(), float)
    assert len(x) > 10
    case = granlift.Case.load(os.path.join(study_dir, "cases", results["name"].iloc[0],
                                           "case.resolved.toml"))
    f = granlift.theory.fluid_analogue(case)
    np.testing.assert_allclose(y, granlift.theory.saffman_lift(f, x), rtol=1e-12)
    assert not any("theory curves omitted" in n for n in figs.notes), figs.notes
    plt.close(fig)


def test_module_theory_is_granlift_theorys(study_dir):
    from granlift_figures.data import Study
    from granlift_figures.theory import ModuleTheoryProvider, TheoryProvider
    study = Study(study_dir)
    slips = [-0.05, 0.0, 0.01, 0.2]
    for row in study.all_rows:
        mod = ModuleTheoryProvider(granlift, study).curves(row, slips)
        cli = TheoryProvider(BINARY, study).curves(row, slips)
        assert set(mod) == set(cli)
        for col in cli:  # the CLI prints 10 significant digits
            np.testing.assert_allclose(mod[col], cli[col], rtol=1e-9, atol=1e-300, err_msg=col)


def test_draw_without_data_raises_skip(study_dir):
    before = set(plt.get_fignums())
    with pytest.raises(gf.Skip) as e:
        gf.draw("fig3", study_dir)          # no free_z cases
    assert e.value.figure == "fig3"
    assert "free_z" in e.value.reason and str(e.value).startswith("fig3: ")
    assert isinstance(e.value, ValueError)
    with pytest.raises(gf.Skip, match="figA1: .*spring_z"):
        gf.draw("figA1", study_dir)
    assert set(plt.get_fignums()) == before  # nothing left open
    with pytest.raises(ValueError, match="unknown figure 'fig99'"):
        gf.draw("fig99", study_dir)
    with pytest.raises(ValueError, match="results.csv"):
        gf.draw("fig2", os.path.join(study_dir, "cases"))


def test_plot_run_returns_the_plot_figure(run_dir):
    fig = gf.plot_run(run_dir)
    assert isinstance(fig, Figure)
    # Seven panels over time, two of them with a twin axis (omega_y; n_eff).
    assert len(fig.axes) == 9
    labels = [ax.get_ylabel() for ax in fig.axes]
    for want in ("lift", "drag", "wall pressure", "packing fraction", "wall gap",
                 "intruder", "correlated SE"):
        assert any(want in lb for lb in labels), (want, labels)
    ts = pd.read_csv(os.path.join(run_dir, "timeseries.csv"))
    samples = fig.axes[0].get_lines()[0]
    np.testing.assert_array_equal(np.asarray(samples.get_ydata(), float), ts["intruder_fz"])
    np.testing.assert_array_equal(np.asarray(samples.get_xdata(), float), ts["time"])
    texts = " ".join(t.get_text() for t in fig.texts)   # the title, verdict, provenance
    assert os.path.basename(run_dir) in texts
    assert "drawn by granlift %s" % granlift.__version__ in texts
    plt.close(fig)
    with pytest.raises(ValueError, match="timeseries.csv"):
        gf.plot_run(os.path.dirname(run_dir))


def test_find_executable_beside_the_package():
    # build/python/granlift -> build/granlift, without PATH.
    exe = gf.find_executable()
    assert os.path.samefile(exe, BINARY), (exe, BINARY)
    assert gf.find_executable(BINARY) == BINARY
    with pytest.raises(FileNotFoundError):
        gf.find_executable("/nonexistent/granlift")


def test_backend_and_rcparams_unchanged(study_dir, run_dir):
    """Importing and drawing leave a non-Agg backend chosen by the caller,
    and the caller's rcParams, as they were."""
    code = textwrap.dedent("""
        import matplotlib
        matplotlib.use("svg")
        matplotlib.rcParams["font.size"] = 13.0
        matplotlib.rcParams["font.family"] = ["monospace"]
        import matplotlib.pyplot as plt
        import granlift, granlift.figures as gf
        import granlift_figures.registry, granlift_figures.style
        granlift_figures.registry.all_figures()
        assert matplotlib.get_backend() == "svg", matplotlib.get_backend()
        figs = gf.draw("fig2", %r)
        fig = gf.plot_run(%r)
        assert matplotlib.get_backend() == "svg", matplotlib.get_backend()
        assert type(fig.canvas).__module__.endswith("backend_svg"), type(fig.canvas)
        assert matplotlib.rcParams["font.size"] == 13.0
        assert matplotlib.rcParams["font.family"] == ["monospace"]
        # The figures carry the journal style all the same.
        fig2 = figs["fig2_lift_vs_slip"]
        assert fig2.axes[0].xaxis.label.get_fontsize() == 9.0
        print("ok")
    """) % (study_dir, run_dir)
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=300, env=env)
    assert r.returncode == 0 and r.stdout.strip() == "ok", r.stdout + r.stderr


def test_provenance_is_summary_jsons(run_dir):
    import json
    p = granlift.provenance()
    with open(os.path.join(run_dir, "summary.json"), encoding="utf-8") as f:
        run = json.load(f)["provenance"]
    assert set(p) == set(run)
    for key in ("version", "git_commit", "git_dirty", "compiler", "flags", "build_type"):
        assert p[key] == run[key], key  # the same build wrote the run
    assert p["version"] == granlift.__version__
    assert p["openmp_threads"] >= 1 and p["date"].endswith("Z")
    cli = granlift_cli("--version")
    assert cli.returncode == 0 and p["git_commit"] in cli.stdout
