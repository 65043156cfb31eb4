"""The python module granlift: cases checked by the C++ (the CLI's messages),
runs, the Simulation's arrays, and the C++ statistics, theory and fluid
solver, compared with the command line's output where there is one."""
import json
import os
import signal

import numpy as np
import pandas as pd
import pytest

import granlift
from conftest import SOURCE_DIR, granlift as granlift_cli

PAPER = os.path.join(SOURCE_DIR, "examples", "paper-base.toml")


def test_case_load_set_resolved():
    c = granlift.Case.load(PAPER)
    r = c.resolved()
    assert r["intruder"]["size_ratio"] == 3
    c.set("flow.slip_velocity", 0.05)
    assert c.resolved()["flow"]["slip_velocity"] == 0.05
    c.set("intruder.motion", "free_z")
    assert c.resolved()["intruder"]["motion"] == "free_z"


def test_case_errors_are_the_clis():
    c = granlift.Case.load(PAPER)
    with pytest.raises(granlift.CaseError) as e:
        c.set("flow.pressure", -5)
    cli = granlift_cli("info", PAPER, "--set", "flow.pressure=-5")
    assert cli.returncode == 2
    assert str(e.value) in cli.stderr, (str(e.value), cli.stderr)
    assert "flow.pressure" in str(e.value)
    # The case is unchanged by a refused value.
    assert c.resolved()["flow"]["pressure"] == 1000
    with pytest.raises(granlift.CaseError, match="did you mean"):
        c.set("flow.presure", 5)
    with pytest.raises(granlift.CaseError):
        granlift.Case.load("/nonexistent/case.toml")
    assert issubclass(granlift.CaseError, ValueError)


def test_run_then_load_run(tmp_path, tiny_case_file):
    case = granlift.Case.load(tiny_case_file)
    lines = []
    out = str(tmp_path / "r")
    summary = granlift.run(case, out=out, threads=1, progress=lines.append)
    assert summary["case"]["run"]["threads"] == 1
    ts = granlift.load_run(out)
    assert isinstance(ts, pd.DataFrame)
    assert ts.attrs["units"]["intruder_fz"] == "N"
    assert ts.attrs["summary"]["measure"]["lift"]["mean"] == summary["measure"]["lift"]["mean"]
    # The summary's lift is the correlated mean of the measure phase's samples.
    lift = ts["intruder_fz"][ts["phase"] == 3].to_numpy()
    est = granlift.stats.correlated_mean(lift)
    assert est["mean"] == pytest.approx(summary["measure"]["lift"]["mean"], rel=1e-6)
    assert est["sem"] == pytest.approx(summary["measure"]["lift"]["sem"], rel=1e-6)
    assert est["n"] == len(lift)
    # The same case by the CLI gives the same bits.
    cli_out = str(tmp_path / "cli")
    r = granlift_cli("run", tiny_case_file, "--quiet", "--out", cli_out)
    assert r.returncode == 0, r.stderr
    with open(os.path.join(out, "timeseries.csv")) as a, open(os.path.join(cli_out, "timeseries.csv")) as b:
        assert a.read() == b.read()


def test_ctrl_c_leaves_a_resumable_checkpoint(tmp_path, tiny_case_file):
    # Long enough to outlast the first progress line (2 s of wall time): the
    # run takes several seconds (6 s of measure phase; 2 s of it ran in under
    # 2 s of wall time with the current kernels). The interrupt comes at
    # that line.
    case = granlift.Case.load(tiny_case_file).set("run.measure_time", 6.0)
    out = str(tmp_path / "int")
    seen = []

    def progress(line):
        seen.append(line)
        if len(seen) == 1:
            os.kill(os.getpid(), signal.SIGINT)  # as Ctrl-C

    with pytest.raises(KeyboardInterrupt):
        granlift.run(case, out=out, progress=progress)
    assert os.path.isfile(os.path.join(out, "checkpoint.bin"))
    assert not os.path.isfile(os.path.join(out, "summary.json"))
    summary = granlift.run(case, out=out, resume=True)
    assert summary["performance"]["resumed"] is True


def test_simulation_arrays(tiny_case_file):
    sim = granlift.Simulation(granlift.Case.load(tiny_case_file))
    n = sim.size
    pos = sim.positions()
    assert pos.shape == (n, 3)
    assert sim.radii().shape == (n,)
    assert sim.kinds()[sim.intruder_index] == 2
    x = sim.view("x")
    assert not x.flags.writeable and not x.flags.owndata
    np.testing.assert_array_equal(x, pos[:, 0])
    with pytest.raises(RuntimeError, match="view"):
        sim.step(10)  # a view is alive
    del x
    sim.step(10)
    assert sim.step_count == 10
    f = sim.forces()
    assert f.shape == (n, 3) and np.isfinite(f).all()
    s = sim.sample()
    assert s["phase"] == 1 and s["intruder_fz"] == pytest.approx(f[sim.intruder_index, 2])
    # The keys are timeseries.csv's columns, the lift's normal part included.
    assert list(s)[:3] == ["time", "phase", "intruder_fx"] and len(s) == 15
    assert np.isfinite(s["intruder_fz_normal"])
    with pytest.raises(KeyError, match="one of x, y, z"):
        sim.view("q")


def test_stats_match_the_cli(tmp_path):
    rng = np.random.default_rng(3)
    x = np.convolve(rng.normal(size=4000), np.ones(20) / 20, mode="valid")
    est = granlift.stats.correlated_mean(x)
    assert est["n_eff"] < est["n"]
    p = tmp_path / "s.csv"
    pd.DataFrame({"time": np.arange(len(x)), "signal": x}).to_csv(p, index=False)
    r = granlift_cli("stats", str(p), "--column", "signal")
    assert r.returncode == 0, r.stderr
    cli = json.loads(r.stdout)
    for k in ("mean", "sem", "sem_blocking", "n", "n_eff", "cutoff_lag", "g"):
        assert est[k] == pytest.approx(cli[k], rel=1e-12), k
    b = granlift.stats.blocking(x)
    assert b["sem"] == pytest.approx(est["sem_blocking"])
    u = np.array([0.5, 1, 2, 3, 4, 5.0])
    fit = granlift.stats.fit_lift_curve(u, 1.0 - (u - 2.0) ** 2 / 4, np.full(6, 0.01))
    assert fit["peak"]["x_max"] == pytest.approx(2.0, abs=1e-6)
    assert fit["zero"] is not None


def test_theory_matches_granlift_theory():
    case = granlift.Case.load(PAPER)
    f = granlift.theory.fluid_analogue(case)
    u = np.array([0.05, 0.1])
    r = granlift_cli("theory", PAPER, "--slip", "0.05,0.1")
    cli = pd.read_csv(__import__("io").StringIO(r.stdout))
    np.testing.assert_allclose(granlift.theory.saffman_lift(f, u), cli["lift_saffman"], rtol=1e-9)
    np.testing.assert_allclose(granlift.theory.shi_rzehak_lift(f, u), cli["lift_shi_rzehak"], rtol=1e-9)
    np.testing.assert_allclose(granlift.theory.stokes_drag(f, u), cli["drag_stokes"], rtol=1e-9)
    I = granlift.theory.inertial_number(5.0, 0.005, 1000.0, 2500.0)
    assert 0 < granlift.theory.mu_of_I(I) < 1


@pytest.mark.skipif(granlift.fluid is None, reason="built without the fluid solver")
def test_fluid_solver_is_the_clis(tmp_path, tiny_case_file):
    case = granlift.Case.load(tiny_case_file)
    p = granlift.fluid.Problem(granlift.theory.fluid_analogue(case), 0.1)
    p.outer_radius = 3
    res = granlift.fluid.solve(p)
    r = granlift_cli("fluid", tiny_case_file, "--slip", "0.1", "--outer-radius", "3", "--out", str(tmp_path))
    assert r.returncode == 0, r.stderr
    cli = pd.read_csv(tmp_path / "fluid.csv")
    assert res["lift"] == pytest.approx(cli["lift"].iloc[0], rel=1e-8)
    assert res["drag"] == pytest.approx(cli["drag"].iloc[0], rel=1e-8)
    assert set(res["surface"]) >= {"theta", "phi", "pressure", "sigma_z"}
