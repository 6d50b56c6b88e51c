"""`robodyn identify`: a simulated CSV log, the real Panda log, --plan excitation, bad input (exit 2)."""
from __future__ import annotations

import numpy as np
import pytest

import robodyn as rd
from robodyn import identification as ident
from robodyn.cli import main


def _log(tmp_path, robot, N=800):
    g = np.random.default_rng(0)
    t = np.linspace(0, 8, N)
    coef = 0.3 * g.normal(size=(robot.dof, 2, 3))
    lo, hi = robot.qlim
    q, qd, qdd = ident.fourier_states(coef, 0.8, (lo + hi) / 2, t)
    tau = robot.inverse_dynamics(q, qd, qdd, armature=False)
    return ident.save_log(tmp_path / "log.csv", t, q, tau, qd=qd, qdd=qdd)


def test_identify_a_csv_log(tmp_path, capsys):
    r = rd.models.planar2r()
    path = _log(tmp_path, r)
    assert main(["identify", "planar2r", str(path), "--cutoff", "0", "--out", str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out
    assert "planar 2R: 12 base parameters (OLS" in out  # 6 rigid + Fv, Fc, Fo per joint
    assert "sigma %" in out and "condition number" in out and "validation:" in out
    assert (tmp_path / "o" / "identify_validation.png").exists()
    overall = float(out.split("validation:")[1].split("overall")[1].split("%")[0])
    assert overall < 1e-3  # noiseless simulated data, no filter


def test_plan_excitation_writes_a_csv(tmp_path, capsys):
    csv = tmp_path / "ex.csv"
    assert main(["identify", "planar2r", "--plan", "excitation", "--harmonics", "2", "--wf", "1.0", "--maxiter", "5",
                 "--no-friction", "--csv", str(csv)]) == 0
    d = ident.load_log(csv)
    assert d["q"].shape[1] == 2 and d["t"][-1] < 2 * np.pi
    assert "condition number" in capsys.readouterr().out


@pytest.mark.parametrize("argv,msg", [
    (["identify", "planar2r"], "LOG"),
    (["identify", "planar2r", "/nonexistent/log.csv"], "no such file"),
    (["identify", "planar2r", "x.csv", "--fraction", "3"], "--fraction"),
])
def test_bad_input_is_one_line_and_exit_2(argv, msg, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert msg in err and "Traceback" not in err and err.count("\n") == 1


@pytest.mark.skipif(ident.panda_log_dir() is None, reason="the real Panda log ../shared/data/panda-gaz2019 is absent")
def test_identify_the_real_panda_log(tmp_path, capsys):
    assert main(["identify", "panda", str(ident.panda_log_dir()), "--no-plots"]) == 0
    out = capsys.readouterr().out
    assert "64 base parameters" in out
    val = float(out.split("validation:")[1].split("overall")[1].split("%")[0])
    assert val <= 1.41


def test_identify_with_the_lagged_sigmoid_and_position_terms(tmp_path, capsys):
    from robodyn.identification.friction import friction_law

    r = rd.models.planar2r()
    g = np.random.default_rng(0)
    t = np.linspace(0, 8, 800)
    lo, hi = r.qlim
    q, qd, qdd = ident.fourier_states(0.3 * g.normal(size=(2, 2, 3)), 0.8, (lo + hi) / 2, t)
    law = friction_law("sigmoid_lag", position=2)
    c = np.array([[0.05, 0.1, 0.6, 0.0, 0.0, 0.0, 0.0], [0.02, -0.05, 0.4, 0.03, -0.02, 0.01, 0.02]])
    th = np.array([[20.0, 0.01, 0.02], [30.0, -0.01, 0.03]])
    tau = r.inverse_dynamics(q, qd, qdd, friction=False, armature=False) + law.torque(qd, c, th, q, qdd)
    path = ident.save_log(tmp_path / "log.csv", t, q, tau, qd=qd, qdd=qdd)
    assert main(["identify", "planar2r", str(path), "--cutoff", "0", "--no-plots", "--friction-model", "sigmoid_lag",
                 "--position-terms", "2"]) == 0
    out = capsys.readouterr().out
    assert "sigmoid_lag friction:" in out and "tl2" in out and "Ps2_2" in out and "validation:" in out
    overall = float(out.split("validation:")[1].split("overall")[1].split("%")[0])
    assert overall < 1e-3  # noiseless, the same law


def test_position_terms_with_the_linear_law_is_exit_2(tmp_path, capsys):
    path = _log(tmp_path, rd.models.planar2r())
    assert main(["identify", "planar2r", str(path), "--no-plots", "--position-terms"]) == 2
    err = capsys.readouterr().err
    assert "position_terms needs a nonlinear friction_model" in err and "Traceback" not in err and err.count("\n") == 1
