"""Teach and playback without a browser: Program editing, files, PTP/CP motion planning."""
import json

import numpy as np
import pytest

import robodyn as rd
from robodyn.viewer import Program, Waypoint


@pytest.fixture
def puma():
    return rd.models.puma560()


def test_record_edit_delete(puma):
    p = Program(puma.name)
    p.record(puma.qz)
    p.record(puma.qr, motion="line", duration=2.0)
    p.record(puma.qs, name="place")
    assert [w.name for w in p.waypoints] == ["P1", "P2", "place"]
    p.edit(1, motion="ptp", q=list(puma.qn))
    assert p.waypoints[1].motion == "ptp" and np.allclose(p.waypoints[1].q, puma.qn)
    p.delete(0)
    assert [w.name for w in p.waypoints] == ["P2", "place"]
    with pytest.raises(IndexError, match="no waypoint 5"):
        p.delete(5)
    with pytest.raises(ValueError, match="motion must be one of"):
        p.record(puma.qz, motion="spline")
    with pytest.raises(ValueError, match="finite"):
        Waypoint([0.0, np.nan])


def test_save_load_roundtrip(puma, tmp_path):
    p = Program(puma.name, profile="trapezoidal", vmax=0.5)
    p.record(puma.qz)
    p.record(puma.qn, motion="ptp")
    path = p.save(tmp_path / "prog.json")
    q = Program.load(path)
    assert q == p
    (tmp_path / "bad.json").write_text(json.dumps({"format": "other"}))
    with pytest.raises(ValueError, match="not a robodyn-program/1 file"):
        Program.load(tmp_path / "bad.json")
    (tmp_path / "broken.json").write_text("{")
    with pytest.raises(ValueError, match="cannot read"):
        Program.load(tmp_path / "broken.json")


@pytest.mark.parametrize("profile", ["quintic", "trapezoidal"])
def test_ptp_motion_passes_every_waypoint(puma, profile):
    p = Program(puma.name, profile=profile, vmax=1.0, amax=2.0)
    for q in (puma.qz, puma.qn, puma.qs):
        p.record(q)
    m = p.motion(puma)
    assert np.all(np.diff(m.t) > 0)
    for (t0, kind), w in zip(m.segments, p.waypoints[:-1]):
        k = int(np.argmin(abs(m.t - t0)))
        assert np.allclose(m.q[k], w.q, atol=1e-9) and kind == f"ptp-{profile}"
    assert np.allclose(m.q[-1], puma.qs, atol=1e-12)
    # rests at every waypoint; the joint speed stays under vmax (finite differences, 1 % margin)
    v = np.diff(m.q, axis=0) / np.diff(m.t)[:, None]
    assert np.abs(v).max() <= 1.01 * p.vmax


def test_cp_line_and_arc_keep_the_tool_on_the_path(puma):
    q0 = np.array([0.0, 0.6, -0.4, 0.0, 0.7, 0.0])
    T0 = puma.fk(q0)
    qa, qb = q0 + [0.15, 0.05, 0.0, 0.0, 0.0, 0.0], q0 + [0.3, 0.0, 0.05, 0.0, 0.0, 0.0]
    p = Program(puma.name)
    p.record(q0)
    p.record(qb, motion="line")
    m = p.motion(puma)
    P = puma.fk(m.q)[:, :3, 3]
    a, b = T0[:3, 3], puma.fk(qb)[:3, 3]
    d = np.linalg.norm(np.cross(P - a, b - a), axis=1) / np.linalg.norm(b - a)
    assert d.max() < 1e-6, f"tool leaves the straight line by {d.max():.2e} m"
    p = Program(puma.name)
    p.record(q0)
    p.record(qa, motion="arc")
    p.record(qb)
    m = p.motion(puma)
    P = puma.fk(m.q)[:, :3, 3]
    # all samples lie on the circle through the three taught tool positions
    A, B, C = a, puma.fk(qa)[:3, 3], b
    n = np.cross(B - A, C - A)
    n /= np.linalg.norm(n)
    assert np.abs((P - A) @ n).max() < 1e-6
    M = np.array([B - A, C - A, n])
    rhs = np.array([(B @ B - A @ A) / 2, (C @ C - A @ A) / 2, n @ A])
    centre = np.linalg.solve(M, rhs)
    r = np.linalg.norm(P - centre, axis=1)
    assert np.ptp(r) < 1e-6
    assert np.allclose(P[-1], C, atol=1e-9)


def test_arc_needs_an_end(puma):
    p = Program(puma.name)
    p.record(puma.qz)
    p.record(puma.qn, motion="arc")
    with pytest.raises(ValueError, match="no waypoint ends the arc"):
        p.motion(puma)
    with pytest.raises(ValueError, match="at least 2 waypoints"):
        Program().motion(puma)


@pytest.mark.parametrize("model, q1, q2", [("planar2r", [0.3, 0.8], [0.9, 0.4]), ("planar3r", [0.3, 0.8, -0.5], [0.9, 0.4, -0.9]),
                                           ("scara", [0.3, 0.8, 0.05, 0.2], [0.9, 0.4, 0.1, -0.3])])
def test_line_moves_on_arms_with_fewer_than_six_joints(model, q1, q2):
    # the tool follows the straight line in the rows the arm can follow (a 2R: x and z only)
    robot = rd.models.get(model)
    p = Program(robot.name)
    p.record(q1)
    p.record(q2, motion="line", duration=1.0)
    m = p.motion(robot)
    P = robot.fk(m.q)[:, :3, 3]
    a, b = robot.fk(q1)[:3, 3], robot.fk(q2)[:3, 3]
    u = (b - a) / np.linalg.norm(b - a)
    off_line = np.linalg.norm((P - a) - np.outer((P - a) @ u, u), axis=1)
    assert off_line.max() < 1e-6 and np.allclose(P[-1], b, atol=1e-6) and np.allclose(m.q[-1], q2, atol=1e-6)


def _speeds(m):
    """joint speeds and accelerations of a sampled Motion by finite differences"""
    v = np.diff(m.q, axis=0) / np.diff(m.t)[:, None]
    return v


def test_fastest_profile_times_the_waypoints_by_topp_ra():
    panda = rd.models.panda()
    w = np.array([np.zeros(7), [0.5, 0.3, 0, -0.5, 0, 0.5, 0], [1.0, 0.5, 0, -1.2, 0, 1.0, 0.5]])
    p = Program(panda.name)
    for q in w:
        p.record(q)
    p.profile = "fastest"
    m = p.motion(panda)
    assert m.segments == [(0.0, "ptp-fastest (through)")]
    assert np.allclose(m.q[0], w[0]) and np.allclose(m.q[-1], w[-1], atol=1e-9)
    # the motion is rt.time_optimal along the chord-length spline through the waypoints, with
    # the Panda's speed and torque limits (Franka's data sheet) and the program's amax (2 rad/s^2)
    lim = p.fastest_limits(panda)
    assert np.allclose(lim["vlim"], [2.175] * 4 + [2.61] * 3) and np.allclose(lim["tau_limits"], [87] * 4 + [12] * 3)
    assert np.allclose(lim["alim"], 2.0)
    chord = np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(w, axis=0), axis=1))])
    tr = rd.trajectory.time_optimal(rd.trajectory.spline_path(w, s=chord / chord[-1]), panda, **lim)
    assert m.duration == pytest.approx(tr.duration, rel=1e-12)
    assert tr.check_limits() == [], "the fastest motion breaks a limit"
    # the spline passes the middle waypoint without stopping there
    k = int(np.argmin(np.linalg.norm(m.q - w[1], axis=1)))
    assert np.linalg.norm(m.q[k] - w[1]) < 0.05 and np.abs(_speeds(m)[k]).max() > 0.1
    assert np.abs(_speeds(m)).max(axis=0).max() <= 1.001 * 2.61
    # faster than both other profiles under the same program limits
    d = p.durations(panda)
    assert p.profile == "fastest" and set(d) == {"quintic", "trapezoidal", "fastest"}
    assert d["fastest"] < 0.8 * d["trapezoidal"] < d["quintic"]


def test_fastest_profile_stops_where_the_joints_turn_back(puma):
    # q1 goes out and back: a spline through would overshoot P2, stopping there is faster
    p = Program(puma.name, vmax=1.0, amax=2.0, profile="fastest")
    for dq in (0.0, 0.5, -0.3):
        p.record(puma.qz + dq)
    m = p.motion(puma)
    assert m.segments == [(0.0, "ptp-fastest (stop at each)")]
    d = p.durations(puma)
    # the Puma's model has no speed or torque limits: the program's, and then the stops are
    # the trapezoids (1 rad/s, 2 rad/s^2: 0.5 rad in 1.0 s, 0.8 rad in 1.3 s), to the grid error
    assert sorted(p.fastest_limits(puma)) == ["alim", "vlim"]
    assert d["fastest"] == pytest.approx(2.3, rel=2e-4) and d["trapezoidal"] == pytest.approx(2.3)
    k = int(np.argmin(np.abs(m.t - 1.0)))
    assert np.allclose(m.q[k], puma.qz + 0.5, atol=1e-3)


def test_ptp_moves_ignore_round_off_in_a_joint(puma):
    # a waypoint computed from another (q + 0.4 - 0.4) moves q4 by 1e-16: no "move must be 0" error
    p = Program(puma.name, profile="trapezoidal")
    q = np.array([0.1, 0.2, 0.3, 0.7, 0.1, 0.2])
    p.record(q)
    p.record(q + [0.5, 0, 0, 0.4, 0, 0] - [0, 0, 0, 0.4, 0, 0])
    assert p.waypoints[1].q[3] != q[3]
    m = p.motion(puma)
    assert m.q[-1][0] == pytest.approx(0.6) and np.allclose(m.q[:, 3], 0.7, atol=1e-15)


def test_fastest_runs_mix_with_cp_moves_and_save(puma, tmp_path):
    q0 = np.array([0.0, 0.6, -0.4, 0.0, 0.7, 0.0])
    p = Program(puma.name, profile="fastest")
    p.record(q0)
    p.record(q0 + [0.3, 0.1, 0.0, 0.0, 0.0, 0.0])
    p.record(q0 + [0.3, 0.1, 0.0, 0.0, 0.0, 0.0])  # a repeat: dropped from the spline
    p.record(q0 + [0.5, 0.0, 0.1, 0.0, 0.0, 0.0])
    p.record(q0 + [0.6, 0.0, 0.1, 0.0, 0.0, 0.0], motion="line")
    p.record(q0, duration=0.5)  # the fastest profile ignores durations
    m = p.motion(puma)
    assert [k for _, k in m.segments] == ["ptp-fastest (through)", "line", "ptp-fastest (through)"]
    assert np.all(np.diff(m.t) > 0) and np.allclose(m.q[-1], q0, atol=1e-9)
    assert m.duration - m.segments[2][0] > 0.5
    assert Program.load(p.save(tmp_path / "f.json")).profile == "fastest"
    with pytest.raises(ValueError, match="profile must be one of"):
        Program(puma.name, profile="fast")
