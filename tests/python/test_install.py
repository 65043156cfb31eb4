"""`cmake --install` into a temporary prefix gives a working granlift without
the source tree: the binary, `granlift figures` (finding the installed
granlift_figures), `import granlift` (a short run, load_run, stats) and
granlift.figures (finding the prefix's binary) from another directory with
PATH and PYTHONPATH pointing only at the prefix, and find_package(granlift)
in a consumer project."""
import os
import shutil
import subprocess
import sys
import textwrap

import pytest

from conftest import SOURCE_DIR, TINY_CASE

BUILD_DIR = os.environ.get("GRANLIFT_BUILD_DIR", os.path.join(SOURCE_DIR, "build"))
PYDIR = os.path.join("lib", "python3", "dist-packages")


def sh(args, cwd, env, timeout=600):
    r = subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    assert r.returncode == 0, "%s\n%s\n%s" % (" ".join(args), r.stdout, r.stderr)
    return r


@pytest.fixture(scope="module")
def prefix(tmp_path_factory):
    p = str(tmp_path_factory.mktemp("prefix"))
    sh(["cmake", "--install", BUILD_DIR, "--prefix", p], cwd=BUILD_DIR, env=os.environ)
    return p


def clean_env(prefix):
    """PATH and PYTHONPATH at the prefix only (system tools after it)."""
    return {"PATH": os.path.join(prefix, "bin") + ":/usr/bin:/bin",
            "PYTHONPATH": os.path.join(prefix, PYDIR),
            "HOME": os.environ.get("HOME", "/tmp"), "OMP_WAIT_POLICY": "passive",
            "MPLBACKEND": "Agg"}


def test_layout(prefix):
    for f in ("bin/granlift", PYDIR + "/granlift_figures/__main__.py", PYDIR + "/granlift/__init__.py",
              "share/granlift/docs/python.md", "share/granlift/examples/quickstart.toml",
              "lib/cmake/granlift/granliftConfig.cmake", "include/granlift/stats/correlated_mean.hpp"):
        assert os.path.exists(os.path.join(prefix, f)), f
    assert any(n.startswith("_granlift") for n in os.listdir(os.path.join(prefix, PYDIR, "granlift")))


def test_installed_figures_from_another_directory(prefix, tmp_path):
    sys.path.insert(0, os.path.join(SOURCE_DIR, "python", "tests"))
    import synth  # the synthetic study of the figure tests
    study = str(tmp_path / "study")
    synth.full_study(study)
    env = clean_env(prefix)
    r = sh(["granlift", "figures", study, "--format", "png", "--only", "fig2"], cwd="/tmp", env=env)
    assert os.path.isdir(os.path.join(study, "figures")), r.stdout + r.stderr
    assert any(f.endswith(".png") for f in os.listdir(os.path.join(study, "figures")))
    # It imported the installed package (its byte code is written beside it).
    assert os.path.isdir(os.path.join(prefix, PYDIR, "granlift_figures", "__pycache__"))


def test_import_granlift_outside_the_tree(prefix, tmp_path):
    case = tmp_path / "tiny.toml"
    case.write_text(TINY_CASE.replace("measure_time = 0.1", "measure_time = 0.05"))
    code = textwrap.dedent("""
        import granlift, sys
        assert granlift.__file__.startswith(%r), granlift.__file__
        c = granlift.Case.load(%r)
        s = granlift.run(c, out="run", threads=1)
        ts = granlift.load_run("run")
        m = granlift.stats.correlated_mean(ts["intruder_fz"][ts["phase"] == 3].to_numpy())
        print("lift", s["measure"]["lift"]["mean"], m["mean"], ts.attrs["units"]["intruder_fz"])
    """) % (prefix, str(case))
    r = sh(["/usr/bin/python3", "-c", code], cwd=str(tmp_path), env=clean_env(prefix))
    _, a, b, unit = r.stdout.split()
    assert float(a) == pytest.approx(float(b), rel=1e-6) and unit == "N"


def test_installed_figures_api(prefix, tmp_path):
    """granlift.figures from the prefix: draw() with the module's theory,
    and the prefix's bin/granlift found beside the package, not on PATH."""
    sys.path.insert(0, os.path.join(SOURCE_DIR, "python", "tests"))
    import synth
    study = str(tmp_path / "study")
    synth.full_study(study)
    code = textwrap.dedent("""
        import os, granlift.figures as gf
        assert gf.__file__.startswith(%r), gf.__file__
        print(os.path.realpath(gf.find_executable()))
        figs = gf.draw("fig2", %r)
        fig = figs["fig2_lift_vs_slip"]
        print(type(fig).__name__, [ln.get_label() for ln in fig.axes[0].get_lines()
                                   if ln.get_label().startswith("Saffman")])
    """) % (prefix, study)
    env = dict(clean_env(prefix), PATH="/usr/bin:/bin")
    r = sh(["/usr/bin/python3", "-c", code], cwd=str(tmp_path), env=env)
    exe, drawn = r.stdout.splitlines()
    assert exe == os.path.realpath(os.path.join(prefix, "bin", "granlift"))
    assert drawn == "Figure ['Saffman (1965)']"


def test_find_package_consumer(prefix, tmp_path):
    src = tmp_path / "consumer"
    src.mkdir()
    (src / "CMakeLists.txt").write_text(textwrap.dedent("""
        cmake_minimum_required(VERSION 3.22)
        project(consumer LANGUAGES CXX)
        set(CMAKE_CXX_STANDARD 20)
        find_package(granlift 0.1 REQUIRED)
        add_executable(consumer main.cpp)
        target_link_libraries(consumer PRIVATE granlift::stats granlift::theory)
    """))
    (src / "main.cpp").write_text(textwrap.dedent("""
        #include <cstdio>
        #include <vector>
        #include "stats/correlated_mean.hpp"
        #include "theory/granular_scaling.hpp"
        int main() {
          std::vector<double> x;
          for (int i = 0; i < 100; ++i) x.push_back(i % 7);
          const auto e = granlift::stats::mean_with_error(x);
          std::printf("%.6f %.6f\\n", e.mean, granlift::theory::mu_of_I(0.01));
        }
    """))
    build = tmp_path / "cb"
    env = dict(os.environ)
    sh(["cmake", "-S", str(src), "-B", str(build), "-DCMAKE_PREFIX_PATH=" + prefix], cwd=str(tmp_path), env=env)
    sh(["cmake", "--build", str(build)], cwd=str(tmp_path), env=env)
    r = sh([str(build / "consumer")], cwd=str(tmp_path), env=env)
    mean, mu = map(float, r.stdout.split())
    assert mean == pytest.approx(sum(i % 7 for i in range(100)) / 100)
    assert 0.36 < mu < 0.91
