"""The viewer's Collision panel without a browser: where the collision shapes are drawn, their
meshes, the closest pair and its label, links in collision turned red, obstacles added and
dragged into the Scene, and a taught program checked for collisions before it plays."""
import sys
from pathlib import Path

import numpy as np
import pytest

import robodyn as rd
from robodyn.viewer import Program, Viewer
from robodyn.viewer._scene import HIT_COLOR, LINK_COLOR
from robodyn.viewer.collision_display import (collision_state, distance_label, object_poses, obstacle_shape,
                                              shape_mesh)


def _panda_dir():
    for p in map(Path, sys.path):
        d = p / "cmeel.prefix" / "share" / "example-robot-data" / "robots" / "panda_description"
        if d.is_dir():
            return d
    raise RuntimeError("example-robot-data is a test dependency (pip install '.[test]')")


def _panda():
    d = _panda_dir()
    return rd.Robot.from_urdf(d / "urdf" / "panda_collision.urdf", srdf=d / "srdf" / "panda.srdf",
                              tip_link="panda_hand")


@pytest.fixture(scope="module")
def panda():
    return _panda()


def _seg_dist(p, a, b):
    t = np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0)
    return float(np.linalg.norm(p - (a + t * (b - a))))


def test_object_poses_carry_the_witness_points(panda):
    """Every witness point lies on its object's surface where object_poses puts the object:
    spheres (|p - c| = r) and cylinders (on the rim, cap or side) of the URDF Panda."""
    core = panda.collision._core
    q = panda.random_q(rng=5)
    T = object_poses(panda, q)
    assert T.shape == (len(core.names), 4, 4)
    res = panda.distances(q)
    checked = {"sphere": 0, "cylinder": 0}
    for k, (a, b) in enumerate(res.pairs):
        for name, p in ((a, res.point_a[k]), (b, res.point_b[k])):
            i = core.names.index(name)
            kind, s, _ = core.shapes[i]
            local = np.linalg.solve(T[i], np.append(p, 1.0))[:3]
            if kind == "sphere":
                assert np.linalg.norm(local) == pytest.approx(s[0], abs=1e-9)
            elif kind == "cylinder":
                r, h = np.hypot(*local[:2]), abs(local[2])
                assert r <= s[0] + 1e-9 and h <= s[1] / 2 + 1e-9
                assert min(abs(r - s[0]), abs(h - s[1] / 2)) < 1e-9, "a cylinder's witness point is not on its surface"
            checked[kind] += 1
    assert checked["sphere"] > 20 and checked["cylinder"] > 20


def test_object_poses_of_capsules_and_the_base():
    r = rd.models.puma560().with_capsules(0.05)
    r.add_collision(0, rd.collision.Sphere(0.2), rd.trans(0.0, 0.0, -0.3))
    q = np.array([0.3, 0.5, -0.7, 0.2, 0.4, 0.1])
    T = object_poses(r, q)
    core = r.collision._core
    assert np.allclose(T[-1][:3, 3], (r.base @ rd.trans(0.0, 0.0, -0.3))[:3, 3])
    res = r.distances(q)
    for k, (a, _) in enumerate(res.pairs):
        i = core.names.index(a)
        kind, (rad, *rest), _ = core.shapes[i]
        if kind == "capsule":
            half = rest[0] / 2
            ends = [(T[i] @ [0, 0, z, 1])[:3] for z in (-half, half)]
            assert _seg_dist(res.point_a[k], *ends) == pytest.approx(rad, abs=1e-9)


@pytest.mark.parametrize("kind, sizes, lo, hi", [
    ("sphere", [0.1], [-0.1] * 3, [0.1] * 3),
    ("capsule", [0.05, 0.3], [-0.05, -0.05, -0.2], [0.05, 0.05, 0.2]),
    ("cylinder", [0.05, 0.3], [-0.05, -0.05, -0.15], [0.05, 0.05, 0.15]),
    ("box", [0.1, 0.2, 0.3], [-0.05, -0.1, -0.15], [0.05, 0.1, 0.15]),
])
def test_shape_meshes_fill_the_shapes(kind, sizes, lo, hi):
    m = shape_mesh(kind, sizes)
    assert np.allclose(m.bounds, [lo, hi], atol=1e-9)
    assert m.is_watertight


def test_convex_hull_mesh_and_halfspace():
    pts = np.random.default_rng(0).normal(size=(40, 3))
    m = shape_mesh("convex", [], pts)
    assert m.is_convex and np.allclose(m.bounds, [pts.min(0), pts.max(0)])
    assert shape_mesh("halfspace", [0, 0, 1, 0]) is None


def test_collision_state_names_the_closest_pair_and_the_hits():
    r = rd.models.planar2r()
    r.add_collision(2, rd.collision.Sphere(0.1))
    scene = rd.collision.Scene()
    scene.add("post", rd.collision.Sphere(0.1), [2.5, 0, 0])
    s = collision_state(r, [0.0, 0.0], scene)
    assert s.pair == ("link2_0", "post") and s.distance == pytest.approx(0.3)
    assert np.allclose(s.point_a, [2.1, 0, 0]) and np.allclose(s.point_b, [2.4, 0, 0])
    assert s.colliding == set() and s.bodies == set() and s.label == "link2_0 - post: 300.0 mm"
    scene.move("post", [2.15, 0, 0])
    s = collision_state(r, [0.0, 0.0], scene)
    assert s.distance == pytest.approx(-0.05) and s.colliding == {"link2_0", "post"} and s.bodies == {1}
    assert s.label == "link2_0 - post: -50.0 mm"
    assert collision_state(rd.models.planar2r(), [0.0, 0.0]).pair is None  # no geometry: nothing to say


def test_obstacle_shapes_and_labels():
    assert obstacle_shape("sphere", 150) == rd.collision.Sphere(0.075)
    assert obstacle_shape("box", 40) == rd.collision.Box((0.04, 0.04, 0.04))
    with pytest.raises(ValueError, match="sphere"):
        obstacle_shape("cone", 10)
    with pytest.raises(rd.RangeError):
        obstacle_shape("sphere", -5)
    assert distance_label(("a", "b"), -0.0) == "a - b: 0.0 mm"


@pytest.fixture(scope="module")
def view(panda):
    v = Viewer(panda, np.zeros(panda.n), port=8771)
    yield v
    v.close()


def _link_colors(v):
    return [tuple(h.color) for h in v.scene.links]


def test_panel_shapes_obstacles_closest_pair_and_red_links(view):
    r = view.robot
    view.q = np.zeros(r.n)
    view.show_collision(True)
    core = r.collision._core
    assert set(view.collision.shapes) == set(core.names) and view.gui_collision.value
    # the shapes sit where the objects are and follow q
    q = np.array([0.4, -0.3, 0.2, -1.2, 0.1, 1.0, 0.3])
    view.q = q
    T = dict(zip(core.names, object_poses(r, q)))
    for name, h in view.collision.shapes.items():
        assert h.visible and np.allclose(h.position, T[name][:3, 3], atol=1e-6)
    st = view.collision_state
    assert st.pair is not None and st.distance > 0 and not st.hits
    assert np.allclose(view.collision.line.points[0], [st.point_a, st.point_b], atol=1e-6)
    assert view.collision.label.text == st.label and "mm" in view.gui_distance.content
    # an obstacle on link 4's origin: those links turn red, their shapes too
    p4 = r.fk_all(q)[4][:3, 3]
    name = view.add_obstacle("sphere", 120, p4)
    assert name == "sphere1" and view.obstacles.names == ["sphere1"] and view.gui_obstacles.value == "sphere1"
    st = view.collision_state
    assert st.distance < 0 and 3 in st.bodies and all(name in p for p in st.hits)
    colors = _link_colors(view)
    for k, c in enumerate(colors):
        assert c == (HIT_COLOR if k // 3 in st.bodies else LINK_COLOR), k
    hit_obj = next(n for n in st.colliding if n != name)
    assert tuple(view.collision.shapes[hit_obj].color) == HIT_COLOR
    assert "in collision" in view.gui_distance.content
    # dragging the gizmo moves the obstacle in the Scene: clear again, links back to blue
    _, gizmo = view.collision.obstacles[name]
    gizmo.position = tuple(p4 + [0.0, 0.0, 1.5])
    view.collision._on_drag(name)
    assert np.allclose(view.obstacles.pose(name)[:3, 3], p4 + [0, 0, 1.5])
    assert view.collision_state.distance > 0 and not view.collision_state.bodies
    assert set(_link_colors(view)) == {LINK_COLOR}
    # collision geometry off: the robot's shapes hide; the obstacle and the closest pair stay
    view.show_collision(False)
    assert not any(h.visible for h in view.collision.shapes.values()) and not view.gui_collision.value
    assert view.collision.line.visible and view.collision_state.pair is not None
    view.remove_obstacle(name)
    assert view.obstacles.names == [] and view.gui_obstacles.value == "-"


def test_taught_program_that_collides_says_when_and_which_pair(view):
    r = view.robot
    view.show_collision(False)
    qa = np.array([1.0, 0.0, 0.0, -1.0, 0.0, 1.2, 0.0])
    qb = qa * [-1, 1, 1, 1, 1, 1, 1]
    prog = Program(r.name)
    prog.record(qa)
    prog.record(qb)
    view.load_program(prog)
    m = view.play_program(profile="quintic", speed=8.0, wait=True)
    assert m.collision is None and view.program_collision is None
    # a ball where the hand passes half-way
    q_mid = m.evaluate([m.duration / 2])[0][0]
    name = view.add_obstacle("sphere", 100, r.fk(q_mid)[:3, 3])
    m = view.play_program(speed=8.0, wait=True)
    hit = m.collision
    assert hit is not None and hit.collided and name in hit.pair
    # the time reported is the first colliding sample: clear a little before, in collision at it
    assert 0 < hit.time < m.duration / 2
    q_hit = m.evaluate([hit.time])[0][0]
    assert view.robot.in_collision(q_hit, view.obstacles)
    assert not view.robot.in_collision(m.evaluate([hit.time - 0.01])[0][0], view.obstacles)
    text = f"collides at t = {hit.time:.2f} s: {hit.pair[0]} - {hit.pair[1]}"
    assert text in view.gui_distance.content and text in view.gui_status.content
    assert "fastest" in view.gui_durations.content and "quintic" in view.gui_durations.content
    view.remove_obstacle(name)


def test_viewer_of_a_robot_without_collision_geometry_says_how_to_add_it():
    r = rd.models.planar2r()
    with Viewer(r, port=8772) as v:
        assert "with_capsules" in v.gui_distance.content
        v.show_collision(True)  # nothing to draw, nothing fails
        assert v.collision_state.pair is None
        r.with_capsules(0.05)
        scene_pt = r.fk([0.0, 0.0])[:3, 3]
        v.add_obstacle("box", 100, scene_pt)
        assert v.collision_state.distance < 0 and v.collision.shapes


def test_a_urdf_robots_collision_meshes_are_read_only_when_wanted():
    r = _panda()
    with Viewer(r, port=8773) as v:
        assert "_collision_pending" in r.__dict__, "opening the viewer read the URDF's collision geometry"
        assert "tick" in v.gui_distance.content
        v.show_collision(True)
        assert "_collision_pending" not in r.__dict__ and len(v.collision.shapes) == len(r.collision)
        assert "closest pair" in v.gui_distance.content


def test_viewer_shows_a_given_scene_and_moves_it():
    r = rd.models.planar2r().with_capsules(0.05)
    scene = rd.collision.Scene()
    scene.add("post", rd.collision.Box((0.2, 0.2, 0.2)), [2.3, 0.0, 0.0])
    with Viewer(r, [0.0, 0.0], port=8774, obstacles=scene) as v:
        assert v.obstacles is scene and set(v.collision.obstacles) == {"post"}
        v.show_collision(True)
        assert v.collision_state.pair[1] == "post" and v.collision_state.distance == pytest.approx(0.15)
        v.move_obstacle("post", [2.0, 0.0, 0.0])  # onto the tool: the last link turns red
        assert np.allclose(scene.pose("post")[:3, 3], [2.0, 0, 0]) and 1 in v.collision_state.bodies
        assert tuple(v.scene.links[3].color) == HIT_COLOR and tuple(v.scene.links[0].color) == LINK_COLOR
        with pytest.raises(rd.UnknownNameError):
            v.move_obstacle("nope", [0, 0, 0])
