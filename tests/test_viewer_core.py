"""The viewer's pieces without a browser: geometry, matplotlib drawing, the Viewer's Python API,
static export, mechanisms, URDF meshes and the ``robodyn view`` command."""
import base64
import re
from pathlib import Path

import matplotlib
import numpy as np
import pytest

import robodyn as rd
from robodyn.viewer._geometry import matrix_from_quat, quat_from_matrix, quat_from_z, skeleton

import viser  # noqa: E402 - a default dependency
from robodyn.viewer import Viewer  # noqa: E402

MODELS = ["puma560", "puma560_modified", "scara", "panda", "ur5", "cartesian", "planar3r"]


@pytest.mark.parametrize("name", MODELS)
def test_skeleton_matches_kinematics(name):
    r = rd.models.get(name)
    q = r.random_q(rng=1)
    sk = skeleton(r, q)
    assert np.allclose(sk.frames[:-1], r.fk_all(q)) and np.allclose(sk.tool, r.fk(q))
    ax = r.joint_axes_world(q)
    for j, (p, a) in zip(sk.joints, ax):
        assert np.allclose(j.origin, p) and np.allclose(j.axis, a)
    # the pieces of each body join up: parent origin -> joint -> along the axis -> link origin
    seg = sk.segments[:-1].reshape(r.n, 3, 2, 3)
    assert np.allclose(seg[:, 0, 1], seg[:, 1, 0]) and np.allclose(seg[:, 1, 1], seg[:, 2, 0])
    assert np.allclose(seg[:, 2, 1], sk.frames[1:-1, :3, 3])
    assert np.allclose(sk.segments[-1, 1], sk.tool[:3, 3])
    for j in sk.joints:
        if j.kind == "P":  # the block sits on its rail
            t = (j.origin - j.rail[0]) @ j.axis / np.linalg.norm(j.rail[1] - j.rail[0])
            assert -1e-9 <= t <= 1 + 1e-9


def test_quaternions():
    R = rd.rotz(0.7) @ rd.roty(-2.9) @ rd.rotx(1.3)
    assert np.allclose(matrix_from_quat(quat_from_matrix(R)), R)
    for z in ([0, 0, 1], [0, 0, -1], [1, 0, 0], np.array([1.0, 2.0, -3.0]) / np.sqrt(14)):
        assert np.allclose(matrix_from_quat(quat_from_z(z))[:, 2], z)


def test_plot_uses_pyplot_without_changing_backend():
    import matplotlib.pyplot as plt

    before = matplotlib.get_backend()
    r = rd.models.puma560()
    ax = r.plot(r.qn, frames=True, label="qn")
    assert matplotlib.get_backend() == before
    assert ax.figure.number in plt.get_fignums()
    # the axes hold the robot and not much more: the arm spans > 40 % of the widest axis
    P = skeleton(r, r.qn).points()
    span = max(np.ptp(P, axis=0))
    lims = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
    assert np.all(P.min(axis=0) >= lims[:, 0]) and np.all(P.max(axis=0) <= lims[:, 1])
    assert span / np.ptp(lims, axis=1).max() > 0.4
    plt.close("all")


def test_animate_gif(tmp_path):
    from robodyn.plotting import animate

    r = rd.models.planar2r()
    tr = rd.trajectory.quintic(r.qz, [1.0, -1.0], 1.0, t=11)
    animate(r, tr, tmp_path / "a.gif", fps=5)
    data = (tmp_path / "a.gif").read_bytes()
    assert data[:6] in (b"GIF89a", b"GIF87a") and data.count(b"\x21\xf9\x04") == 6  # one frame per 0.2 s
    with pytest.raises(ValueError, match=".gif or .mp4"):
        animate(r, tr, tmp_path / "a.avi")


@pytest.fixture(scope="module")
def view():
    r = rd.models.puma560()
    v = Viewer(r, r.qn, port=8761)
    yield v
    v.close()


def test_viewer_api(view):
    r = view.robot
    assert view.url.startswith("http://127.0.0.1:")
    view.q = r.qr
    assert np.allclose(view.q, r.qr)
    assert [s.value for s, _ in view.sliders][1] == pytest.approx(np.rad2deg(r.qr[1]))
    with pytest.raises(ValueError, match="6 finite values"):
        view.q = [0.0, np.nan, 0, 0, 0, 0]
    ro = view.readouts()
    assert ro["manipulability"] == pytest.approx(r.manipulability(r.qr))
    assert ro["sigma_min"] == pytest.approx(r.min_singular_value(r.qr))
    # the gizmo's IK: closed form on the chosen branch, tool exactly on the target
    q = np.array([0.3, 0.4, -0.5, 0.2, 0.6, 0.1])
    T = r.fk(q)
    assert view.move_tool(T)
    assert np.allclose(r.fk(view.q), T, atol=1e-9) and "closed form" in view.ik_info
    labels = view.gui_branch.options[1:]
    assert len(labels) >= 2
    for lab in labels:
        assert view.move_tool(T, branch=lab) and lab in view.ik_info
        assert np.allclose(r.fk(view.q), T, atol=1e-9)
    far = np.eye(4)
    far[:3, 3] = [5.0, 0.0, 0.0]
    assert not view.move_tool(far) and "unreachable" in view.ik_info


def test_viewer_numerical_ik_and_animation():
    r = rd.models.panda()
    with Viewer(r, port=8762) as v:
        q = r.qr + 0.1
        assert v.move_tool(r.fk(q)) and "numerical" in v.ik_info
        assert np.allclose(r.fk(v.q), r.fk(q), atol=1e-6)
        tr = rd.trajectory.quintic(r.qz, r.qr, 0.5, t=30)

        class Sim:  # a SimResult, duck-typed: t, q and the reference q_ref
            t, q, q_ref = tr.t, tr.q + 0.01, tr.q

        v.animate(Sim, speed=4.0, wait=True)
        assert v.player.done and np.allclose(v.q, tr.q[-1] + 0.01)
        assert v._ghost is not None
        with pytest.raises(ValueError, match="expected an object with t and q"):
            v.animate(object())


def test_static_export_embeds_the_scene(view, tmp_path):
    r = view.robot
    path = view.to_html(tmp_path / "p.html", animation=rd.trajectory.quintic(r.qz, r.qn, 0.4, t=5))
    html = path.read_text()
    m = re.search(r'__VISER_EMBED_DATA__ = "([A-Za-z0-9+/=]+)"', html)
    assert m, "no embedded scene"
    data = base64.b64decode(m.group(1))
    assert len(data) > 1000
    assert not re.search(r'(src|href)="https?://', html), "the page loads something from the network"


def test_overlays(view):
    from robodyn.mechanism import DeltaRobot, FiveBar, StewartPlatform
    from robodyn.viewer.mechanisms import mechanism_segments

    view.show_workspace(n=200)
    view.show_ellipsoid()
    view.show_path(np.random.default_rng(0).normal(size=(10, 3)))
    d = DeltaRobot.trossen()
    seg = mechanism_segments(d, [0.2, 0.3, 0.1])
    assert np.allclose(seg[6:9, 0], d.B, atol=0) and np.allclose(seg[9:, 1], d.fk([0.2, 0.3, 0.1]) + d.r * d.u)
    view.show_mechanism(StewartPlatform.symmetric(), offset=(1.0, 0, 0))
    fb = FiveBar.symmetric()
    s5 = mechanism_segments(fb, [2.0, 1.0])
    assert np.allclose(s5[-1, 1, :2], fb.fk([2.0, 1.0])) and np.allclose(s5[:, :, 2], 0)
    assert {"workspace", "ellipsoid", "path", "mechanism"} <= set(view._overlays)
    view.clear_overlays()
    assert not view._overlays
    with pytest.raises(ValueError, match="DeltaRobot, StewartPlatform or FiveBar"):
        mechanism_segments(object())


def test_teach_pendant_buttons(view, tmp_path):
    r = view.robot
    view.load_program(rd.viewer.Program(r.name))
    view.q = r.qz
    view.record()
    view.q = r.qr
    view.record()
    assert view.gui_wp.options == ("P1", "P2")
    view.gui_wp.value = "P1"
    view._wp_action("goto")
    assert np.allclose(view.q, r.qz)
    view.q = r.qn
    view._wp_action("update")
    assert np.allclose(view.program.waypoints[0].q, r.qn)
    view.gui_file.value = str(tmp_path / "t.json")
    view._save_gui()
    view._wp_action("delete")
    assert len(view.program) == 1
    view._load_gui()
    assert len(view.program) == 2 and np.allclose(view.program.waypoints[0].q, r.qn)


URDF = Path(__file__).resolve().parents[0]


def _panda_urdf():
    import glob
    import sys

    hits = glob.glob(f"{sys.prefix}/lib/python3*/site-packages/cmeel.prefix/share/example-robot-data/"
                     "robots/panda_description/urdf/panda.urdf")
    return Path(hits[0]) if hits else None


def test_urdf_meshes_follow_the_joints():
    from robodyn.viewer._urdf_visuals import link_poses, load_visuals

    path = _panda_urdf()
    # example-robot-data is in the test extra and pycollada in the default install: neither may skip
    assert path is not None, "example-robot-data is not installed (test extra: pip install \".[test]\")"
    import collada  # noqa: F401 - DAE meshes
    vis, root = load_visuals(path)
    assert len(vis) >= 8
    r = rd.Robot.from_urdf(path, tip_link="panda_link8")
    q = r.random_q(rng=3)
    poses = link_poses(root, dict(zip(r.joint_names, q)), r.base)
    # the URDF's own tree puts link 7 where robodyn's model puts its last body frame
    L = r.fk_all(q)
    assert np.allclose(poses["panda_link7"][:3, 3], L[-1][:3, 3], atol=1e-9) or \
        np.allclose(poses["panda_link8"][:3, 3], r.fk(q)[:3, 3], atol=1e-9)


def test_cli_view(tmp_path, capsys):
    from robodyn.cli import main

    out = tmp_path / "v.html"
    assert main(["view", "planar2r", "--export", str(out), "--port", "8763"]) == 0
    assert out.stat().st_size > 500_000 and "wrote" in capsys.readouterr().out
    assert main(["view", "nosuch"]) == 2
    assert "unknown model" in capsys.readouterr().err
    assert main(["view", "planar2r", "--play"]) == 2
    assert "--play needs --program" in capsys.readouterr().err


def test_animate_cartesian_path_and_notebook_display():
    r = rd.models.puma560()
    q0 = np.array([0.0, 0.6, -0.4, 0.0, 0.7, 0.0])
    T0 = r.fk(q0)
    T1 = T0.copy()
    T1[:3, 3] += [0.05, 0.1, -0.05]
    with Viewer(r, q0, port=8764) as v:
        v.animate(rd.trajectory.line(T0, T1, duration=0.5), speed=4.0, wait=True)
        assert np.allclose(r.fk(v.q), T1, atol=1e-6), "the CP animation does not end at the path's end"
        assert "path" in v._overlays  # the Cartesian path is drawn
        html = v._repr_html_()
        assert html.startswith("<iframe") and v.url in html


def test_workspace_plot_and_demo_leave_the_backend_alone(tmp_path):
    import matplotlib
    import matplotlib.pyplot as plt
    before = matplotlib.get_backend()
    plt.switch_backend("svg")          # a user's (non-interactive) choice that must survive
    try:
        rd.models.planar2r().workspace(n=50, plot=True)
        plt.close("all")
        from robodyn.demo import run
        run(tmp_path, sections=["kinematics", "ik"], quiet=True)
        assert matplotlib.get_backend() == "svg"
    finally:
        plt.switch_backend(before)


def test_frame_labels_are_drawn_over_the_joint_drums():
    """mplot3d sorts its collections (drums, links, arrows) by depth and numbers their zorders
    from the panes up; the frame labels must come after all of them (kinematics_puma560.png had
    {1}..{3} behind the drums) and sit off the drums, not at the frame origin."""
    import matplotlib.pyplot as plt

    r = rd.models.puma560()
    ax = r.plot(r.qn, frames=True)
    ax.figure.canvas.draw()
    labels = [t for t in ax.texts if t.get_text().startswith("{") or t.get_text() == "tool"]
    assert [t.get_text() for t in labels] == ["{0}", "{1}", "{2}", "{3}", "{4,5,6}", "tool"]
    top = max(c.get_zorder() for c in ax.collections)
    assert len(ax.collections) > 20 and all(t.get_zorder() > top for t in labels), \
        (top, [t.get_zorder() for t in labels])
    s = skeleton(r, r.qn).scale
    for t, T in zip(labels[:4], r.fk_all(r.qn)[:4]):
        x, y, z = t._x, t._y, t._z
        assert np.linalg.norm(np.array([x, y, z]) - T[:3, 3]) > 1.2 * s, "label on the frame origin, inside the drum"
    plt.close(ax.figure)
