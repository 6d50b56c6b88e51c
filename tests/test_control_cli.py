"""`robodyn control` and the demo section."""
import numpy as np
import pytest

from robodyn.cli import main


def test_control_command_prints_the_figures_and_writes_files(tmp_path, capsys):
    png, csv = tmp_path / "ct.png", tmp_path / "ct.csv"
    assert main(["control", "planar2r", "-c", "computed-torque", "--goal", "0.5", "0.2", "--t-final", "2", "--plot", str(png), "--csv", str(csv)]) == 0
    out = capsys.readouterr().out
    assert "computed torque on planar 2R" in out and "q2" in out and "rms error" in out
    assert png.stat().st_size > 10000
    data = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert data.shape == (2001, 17)
    assert np.abs(data[:, -2:]).max() < 1e-6          # the exact model tracks the quintic from its start


@pytest.mark.parametrize("name", ["pid", "pd-gravity", "lqr", "resolved-acceleration", "sliding-mode", "adaptive", "robust"])
def test_every_controller_runs_from_the_cli(name, capsys):
    assert main(["control", "planar2r", "-c", name, "--goal", "0.4", "0.3", "--t-final", "1", "--payload", "0.2", "--uncertainty", "5"]) == 0
    assert "peak torque" in capsys.readouterr().out


def test_ilc_from_the_cli_prints_decreasing_norms(capsys):
    assert main(["control", "planar2r", "-c", "ilc", "--goal", "0.4", "0.3", "--duration", "1", "--t-final", "1", "--trials", "4"]) == 0
    line = [l for l in capsys.readouterr().out.splitlines() if l.startswith("ILC error norms")][0]
    norms = [float(v) for v in line.split(":")[1].split()]
    assert len(norms) == 4 and all(b < a for a, b in zip(norms, norms[1:]))


@pytest.mark.parametrize("argv, msg", [
    (["control", "planar2r", "-c", "computed-torque", "--goal", "1", "2", "3"], "--goal: expected 2 values"),
    (["control", "planar2r", "-c", "pid", "--control-dt", "0.0015"], "whole multiple of dt"),
    (["control", "planar2r", "-c", "pid", "--duration", "0"], "--duration must be > 0"),
])
def test_control_command_errors_are_one_line_and_exit_2(argv, msg, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert msg in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_demo_section_writes_its_plots(tmp_path):
    import robodyn.demo as d

    files = d.run(tmp_path, sections=["control"], quiet=True)
    names = {f.name for f in files}
    assert {"control_compare.png", "control_table.png", "control_computed_torque.png", "control_adaptive.png",
            "control_time_optimal.png"} <= names
