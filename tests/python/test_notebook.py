"""examples/notebooks/quickstart.ipynb executes from top to bottom
(`jupyter nbconvert --execute`, Debian jupyter-nbconvert) within a CI-sized
budget, its runs written to a temporary folder, and draws its figures."""
import json
import os
import subprocess
import time

from conftest import BINARY, SOURCE_DIR

NOTEBOOK = os.path.join(SOURCE_DIR, "examples", "notebooks", "quickstart.ipynb")
BUDGET_S = 600  # the whole notebook; about 1 min on 2 busy cores


def test_quickstart_notebook_executes(tmp_path):
    env = dict(os.environ, GRANLIFT_NOTEBOOK_OUT=str(tmp_path / "runs"), GRANLIFT_BINARY=BINARY)
    env.pop("MPLBACKEND", None)  # the kernel's inline backend puts the figures in the notebook
    t0 = time.monotonic()
    r = subprocess.run(["jupyter", "nbconvert", "--to", "notebook", "--execute",
                        "--ExecutePreprocessor.timeout=%d" % BUDGET_S, "--output-dir", str(tmp_path),
                        NOTEBOOK], env=env, capture_output=True, text=True, timeout=BUDGET_S + 60)
    assert r.returncode == 0, r.stderr[-4000:]
    assert time.monotonic() - t0 < BUDGET_S
    with open(tmp_path / "quickstart.ipynb", encoding="utf-8") as f:
        nb = json.load(f)
    outputs = [o for c in nb["cells"] if c["cell_type"] == "code" for o in c.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    images = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(images) >= 3, "time series, two slips and the paper figure"
    assert (tmp_path / "runs" / "results.csv").is_file()
    assert (tmp_path / "runs" / "figures" / "fig2_lift_vs_slip.png").is_file()
