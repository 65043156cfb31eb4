"""Shared pieces of the python tests (run by ctest through pytest; see
tests/CMakeLists.txt): where the granlift binary and the source tree are,
and the tiny cases they run."""
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("GRANLIFT_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BINARY = os.environ.get("GRANLIFT_BINARY", os.path.join(SOURCE_DIR, "build", "granlift"))

# The tiny fixtures that the C++ tests share (tests/common/tiny_case.hpp
# reads the same files).
DATA_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data")


def _data(name):
    with open(os.path.join(DATA_DIR, name)) as f:
        return f.read()


# The tiny cell with the microstructure outputs on: R = 1 in a 4 x 4 x 12
# d_i box, short phases (measure_time = 0.1).
TINY_CASE = _data("tiny-microstructure-case.toml")

# A study of two tiny cases (slips u*_s = 0 and 1, measure_time = 0.004).
TINY_STUDY = _data("tiny-study.toml")


def granlift(*args, cwd=None, env=None):
    """Runs the granlift binary; returns the CompletedProcess (text)."""
    e = dict(os.environ, OMP_WAIT_POLICY="passive")
    e.pop("GRANLIFT_RUNNER", None)  # sweeps run this binary's own `granlift run`
    e.update(env or {})
    return subprocess.run([BINARY, *args], cwd=cwd, env=e, capture_output=True, text=True,
                          timeout=600)


@pytest.fixture(scope="session")
def tiny_case_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("case") / "tiny.toml"
    p.write_text(TINY_CASE)
    return str(p)
