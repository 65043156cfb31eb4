"""Shared pieces of the python tests (run by ctest through pytest; see
tests/CMakeLists.txt): where the granlift binary and the source tree are,
and the tiny cases they run."""
import os
import subprocess

import pytest

SOURCE_DIR = os.environ.get("GRANLIFT_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
BINARY = os.environ.get("GRANLIFT_BINARY", os.path.join(SOURCE_DIR, "build", "granlift"))

# The smallest cell worth simulating (tests/common/tiny_case.hpp, with the
# microstructure outputs on): R = 1 in a 4 x 4 x 12 d_i box, short phases.
TINY_CASE = """
[intruder]
size_ratio = 1
[flow]
slip_velocity_scaled = 1.0
[domain]
length = 4
width = 4
height = 12
[controller]
exclusion_radius = 1
[run]
pressure_time = 0.05
settle_time = 0.02
measure_time = 0.1
threads = 1
[output]
checkpoint_interval = 0.02
snapshot_interval = 0.1
surface_bins = 96
field_bin = 1.0
"""

# A study of two tiny cases (as tests/cli/test_sweep_cli.cpp).
TINY_STUDY = """
[base]
intruder.size_ratio = 1
controller.gain = 0
domain.length = 4
domain.width = 4
domain.height = 6
run.pressure_time = 0.001
run.settle_time = 0.001
run.measure_time = 0.004
run.sample_interval = 0.001
output.checkpoint_interval = 0
[[axis]]
key = "flow.slip_velocity_scaled"
values = [0, 1]
"""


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
