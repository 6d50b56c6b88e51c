"""robodyn traj --waypoints FILE --time-optimal: the fastest motion along waypoints from the CLI."""
import subprocess
import sys

import numpy as np

from test_time_optimal_toppra import panda_text


def run(*args):
    return subprocess.run([sys.executable, "-m", "robodyn", "traj", *args], capture_output=True, text=True)


def test_time_optimal_from_the_command_line(tmp_path):
    urdf = tmp_path / "panda.urdf"
    urdf.write_text(panda_text())
    w = tmp_path / "w.csv"
    np.savetxt(w, [[0, 0, 0, -1.5, 0, 1.5, 0], [0.5, 0.3, -0.2, -1.2, 0.3, 1.8, 0.5], [1.0, 0.0, 0.2, -1.0, 0, 2.0, 0]],
               delimiter=",")
    out = tmp_path / "out.png"
    r = run(str(urdf), "--waypoints", str(w), "--time-optimal", "--vmax", "2", "--amax", "5", "--tau-scale", "0.8",
            "--plot", str(out))
    assert r.returncode == 0, r.stderr
    assert "time-optimal along" in r.stdout and "duration" in r.stdout
    assert out.stat().st_size > 10000 and (tmp_path / "out_phase.png").stat().st_size > 10000
    # a slower limit gives a longer motion
    dur = lambda text: float(text.split("duration ")[1].split(" s")[0])  # noqa: E731
    slow = run(str(urdf), "--waypoints", str(w), "--time-optimal", "--vmax", "1", "--amax", "5")
    assert slow.returncode == 0 and dur(slow.stdout) > dur(r.stdout)


def test_cli_errors_are_one_line(tmp_path):
    w = tmp_path / "w.csv"
    np.savetxt(w, [[0, 0], [1, 1]], delimiter=",")
    r = run("puma560", "--waypoints", str(w), "--time-optimal", "--vmax", "1")
    assert r.returncode == 2 and "expected at least 2 lines of 6 numbers" in r.stderr and "Traceback" not in r.stderr
    r = run("puma560", "--waypoints", str(w), "--vmax", "1")
    assert r.returncode == 2 and "--time-optimal" in r.stderr


def _panda_files(tmp_path, rows):
    urdf = tmp_path / "panda.urdf"
    urdf.write_text(panda_text())
    w = tmp_path / "w.csv"
    np.savetxt(w, rows, delimiter=",")
    return str(urdf), str(w)


#: three Panda waypoints with a corner at the middle one
CORNER = [[0, 0, 0, -1.5, 0, 1.5, 0], [0.5, 0.3, -0.2, -1.2, 0.3, 1.8, 0.5], [1.0, 0.0, 0.2, -1.0, 0, 2.0, 0]]


def _duration(text):
    return float(text.split("duration ")[1].split(" s")[0])


def test_tool_speed_limits_the_tool_and_slows_the_motion(tmp_path):
    """--tool-speed: the CLI's motion equals the Python API's with tool_speed=, the printed peak
    tool speed is at the limit, and a lower limit gives a longer motion"""
    import robodyn as rd
    import robodyn.trajectory as rt

    urdf, w = _panda_files(tmp_path, CORNER)
    fast = run(urdf, "--waypoints", w, "--time-optimal", "--vmax", "2", "--amax", "5")
    slow = run(urdf, "--waypoints", w, "--time-optimal", "--vmax", "2", "--amax", "5", "--tool-speed", "0.2")
    assert fast.returncode == 0 and slow.returncode == 0, slow.stderr
    assert _duration(slow.stdout) > 1.2 * _duration(fast.stdout)
    peak = float(slow.stdout.split("peak tool speed: ")[1].split(" m/s")[0])
    assert 0.19 < peak <= 0.2 * (1 + 1e-5), slow.stdout
    want = rt.time_optimal(np.array(CORNER), rd.Robot.from_urdf(panda_text()), vlim=2.0, alim=5.0, tool_speed=0.2)
    assert _duration(slow.stdout) == float(f"{want.duration:.4f}")


def test_blend_follows_straight_lines_with_blended_corners(tmp_path):
    """--blend D: the path is the blended polyline (its duration equals the Python API's with
    blend=D), the summary says so, and a wider blend is faster through the corner"""
    import robodyn as rd
    import robodyn.trajectory as rt

    urdf, w = _panda_files(tmp_path, CORNER)
    narrow = run(urdf, "--waypoints", w, "--time-optimal", "--vmax", "2", "--amax", "5", "--blend", "0.01")
    wide = run(urdf, "--waypoints", w, "--time-optimal", "--vmax", "2", "--amax", "5", "--blend", "0.2")
    assert narrow.returncode == 0 and wide.returncode == 0, narrow.stderr
    assert "corners blended within 0.01" in narrow.stdout
    assert _duration(wide.stdout) < _duration(narrow.stdout)
    want = rt.time_optimal(np.array(CORNER), rd.Robot.from_urdf(panda_text()), vlim=2.0, alim=5.0, blend=0.2)
    assert _duration(wide.stdout) == float(f"{want.duration:.4f}")


def test_tool_speed_and_blend_errors_are_one_line(tmp_path):
    urdf, w = _panda_files(tmp_path, CORNER)
    cases = [(("--tool-speed", "0"), "--tool-speed: expected a finite speed > 0 m/s, got 0"),
             (("--tool-speed", "nan"), "--tool-speed: expected a finite speed > 0 m/s, got nan"),
             (("--blend", "-0.1"), "--blend: expected a finite distance > 0, got -0.1")]
    for extra, msg in cases:
        r = run(urdf, "--waypoints", w, "--time-optimal", "--vmax", "2", *extra)
        assert r.returncode == 2 and msg in r.stderr, r.stderr
        assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    r = run("puma560", "--ptp", "qz", "qr", "--duration", "2", "--tool-speed", "0.2")
    assert r.returncode == 2 and "--tool-speed belongs to --waypoints FILE --time-optimal" in r.stderr
    r = run("puma560", "--ptp", "qz", "qr", "--duration", "2", "--blend", "0.1")
    assert r.returncode == 2 and "--blend belongs to" in r.stderr and "Traceback" not in r.stderr


def test_help_teaches_tool_speed_and_blend():
    r = run("--help")
    assert r.returncode == 0
    text = " ".join(r.stdout.split())
    assert "--tool-speed V" in text and "linear speed of the tool frame's origin" in text
    assert "--blend D" in text and "parabolic blend" in text and "Kunz & Stilman" in text
