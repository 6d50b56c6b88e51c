"""Collision geometry and distances (issue 20): against coal through Pinocchio on
example-robot-data's Panda (panda_collision.urdf: 39 spheres and cylinders; panda.urdf's STL meshes
as convex hulls), closed forms for spheres and capsules, distance Jacobians by central
differences, batches of 1 and 3, and bad input."""
from __future__ import annotations

import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

import robodyn as rd
from robodyn.collision import Box, Capsule, Cylinder, HalfSpace, Mesh, Scene, Sphere
from robodyn.collision.example_robot_data import load_panda, panda_description

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benches"))
from _common import coal_geometry  # noqa: E402  (Pinocchio + coal on the same model and pairs)


PANDA = panda_description()
URDF_PRIM = PANDA / "urdf" / "panda_collision.urdf"
URDF_MESH = PANDA / "urdf" / "panda.urdf"


def _pin_setup(robot, meshes=False):
    """pin model, geometry model with robodyn's pairs, geometry data at GJK tolerance 1e-9"""
    model, _, geom, gdata = coal_geometry(robot, meshes)
    return model, geom, gdata


def _coal(setup, q):
    """coal's distances, witness points and normals for q"""
    import pinocchio as pin
    model, geom, gdata = setup
    pin.computeDistances(model, pin.Data(model), geom, gdata, q)
    res = gdata.distanceResults
    return (np.array([r.min_distance for r in res]), np.array([r.getNearestPoint1() for r in res]),
            np.array([r.getNearestPoint2() for r in res]), np.array([r.normal for r in res]))


@pytest.fixture(scope="module")
def panda():
    return load_panda()


@pytest.fixture(scope="module")
def pin_prim(panda):
    return _pin_setup(panda)


def _configs(k, seed=3, spread=1.0):
    q = np.random.default_rng(seed).uniform(-1, 1, (k, 9)) * spread
    q[:, 7:] = 0.02
    return q


def test_panda_pairs_follow_srdf(panda):
    # 39 objects; pairs on the same link, adjacent links and the SRDF's pairs dropped, with reasons
    assert len(panda.collision) == 39
    links = {n: n.rsplit("_", 1)[0] for n in panda.collision.names}
    pairs = {frozenset((links[a], links[b])) for a, b in panda.collision_pairs}
    assert frozenset(("panda_link0", "panda_link2")) not in pairs      # srdf Never
    assert frozenset(("panda_link1", "panda_link2")) not in pairs      # adjacent
    assert frozenset(("panda_link1", "panda_link5")) in pairs
    reasons = {d.reason for d in panda.collision.dropped}
    assert {"same link", "adjacent", "same body (fixed joint)", "srdf: Never", "srdf: Default"} <= reasons
    assert len(panda.collision_pairs) + len(panda.collision.dropped) == 39 * 38 // 2


def test_distances_equal_coal_on_primitives(panda, pin_prim):
    # separated pairs: distance to 1e-8 m (ours is optimal to ~1e-15: the support-point check
    # below; coal stops at its 1e-9 GJK tolerance); pairs with a sphere: witness points to 1e-8 m
    names = panda.collision.names
    spheres = np.array([(panda.collision._core.shapes[names.index(a)][0] == "sphere" or
                         panda.collision._core.shapes[names.index(b)][0] == "sphere") for a, b in panda.collision_pairs])
    checked = 0
    for q in _configs(6):
        d, pa, pb, n = _coal(pin_prim, q)
        r = panda.distances(q)
        sep = d > 1e-6
        assert np.abs(r.distance[sep] - d[sep]).max() < 1e-8
        both = sep & spheres
        assert np.abs(r.point_a[both] - pa[both]).max() < 1e-8
        assert np.abs(r.point_b[both] - pb[both]).max() < 1e-8
        assert np.abs(r.normal[both] - n[both]).max() < 1e-8
        # every pair: |p_b - p_a| = |d| along the normal
        gap = np.einsum("ij,ij->i", r.point_b - r.point_a, r.normal)
        assert np.allclose(gap, r.distance, atol=1e-12)
        checked += sep.sum()
    assert checked > 1000


def _cylinder_support(T, radius, length, u):
    """the point of the cylinder (radius, length along z, pose T) farthest along the world u"""
    R, p = T[:3, :3], T[:3, 3]
    l = R.T @ u
    rho = np.hypot(l[0], l[1])
    k = radius / rho if rho > 0 else 0.0
    return p + R @ np.array([l[0] * k, l[1] * k, np.copysign(length / 2, l[2])])


def test_cylinder_pairs_are_optimal(panda, pin_prim):
    # separated cylinder pairs (rim to rim, rim to side, face to rim: the rim Newton with its
    # restarts): witness points on the cylinders, |p_b - p_a| = d, and the plane of the normal
    # separates the cylinders by d to 1e-12 m (d is then the distance); coal's GJK at 1e-9 stops
    # above it (its distance up to ~1.6e-9 m larger, its witness points up to ~3e-5 m off along
    # the rims), so ours is never the larger and within 1e-8 m of it
    names, shapes = panda.collision.names, panda.collision._core.shapes
    checked = 0
    for q in _configs(8, seed=21, spread=0.8):
        d_coal, *_ = _coal(pin_prim, q)
        r = panda.distances(q)
        for k, (a, b) in enumerate(panda.collision_pairs):
            ia, ib = names.index(a), names.index(b)
            if shapes[ia][0] != "cylinder" or shapes[ib][0] != "cylinder" or r.distance[k] <= 1e-6:
                continue
            (ra, la), (rb, lb) = shapes[ia][1], shapes[ib][1]
            Ta, Tb = _world_pose(panda, ia, q), _world_pose(panda, ib, q)
            n, d = r.normal[k], r.distance[k]
            lower = n @ _cylinder_support(Tb, rb, lb, -n) - n @ _cylinder_support(Ta, ra, la, n)
            assert d - lower < 1e-12 and d >= lower - 1e-12, (a, b, d, lower)
            assert abs(np.linalg.norm(r.point_b[k] - r.point_a[k]) - d) < 1e-12
            for T, rad, ln, p in ((Ta, ra, la, r.point_a[k]), (Tb, rb, lb, r.point_b[k])):
                loc = np.linalg.solve(T, np.r_[p, 1])[:3]
                assert np.hypot(loc[0], loc[1]) < rad + 1e-12 and abs(loc[2]) < ln / 2 + 1e-12
            assert -1e-8 < d_coal[k] - d < 1e-8 and d <= d_coal[k] + 1e-12
            checked += 1
    assert checked > 150


def test_far_pairs_are_exact(panda, pin_prim):
    # the arm stretched: pairs up to ~1 m apart get exact distances, no cut-off
    q = np.array([0, 0.3, 0, -0.2, 0, 3.0, 0.5, 0.02, 0.02])
    d, *_ = _coal(pin_prim, q)
    r = panda.distances(q)
    assert d.max() > 0.7 and np.all(np.isfinite(r.distance))
    assert np.abs(r.distance - d).max() < 1e-8


def test_penetration_depths(panda, pin_prim):
    # penetrating sphere pairs equal coal's depth to 1e-12; a sphere inside a cylinder gets its
    # true depth r + (distance of the centre to the nearest face), checked by hand (coal's EPA
    # answers a deeper, non-minimal depth for some of these)
    q = _configs(1, seed=1, spread=0.5)[0]
    d, *_ = _coal(pin_prim, q)
    r = panda.distances(q)
    shapes = panda.collision._core.shapes
    names = panda.collision.names
    kind = [(shapes[names.index(a)][0], shapes[names.index(b)][0]) for a, b in panda.collision_pairs]
    pen = np.where(r.distance < 0)[0]
    assert len(pen) >= 5
    for k in pen:
        if kind[k] == ("sphere", "sphere"):
            assert abs(r.distance[k] - d[k]) < 1e-12
    # hand check: sphere B inside cylinder A
    for k in pen:
        if kind[k] == ("cylinder", "sphere"):
            a, b = panda.collision_pairs[k]
            ia, ib = names.index(a), names.index(b)
            (ra, la), rb = shapes[ia][1], shapes[ib][1][0]
            Ta = _world_pose(panda, ia, q)
            c = np.linalg.solve(Ta, np.r_[_world_pose(panda, ib, q)[:3, 3], 1])[:3]
            side, cap = ra - np.hypot(c[0], c[1]), la / 2 - abs(c[2])
            if side > 0 and cap > 0:
                assert abs(r.distance[k] - (-(min(side, cap) + rb))) < 1e-12


def _world_pose(robot, i, q):
    """world pose of object i: link frame (fk_all) times its placement"""
    c = robot.collision._core
    body = c.bodies[i]
    T = robot.fk_all(q)[0 if body is None else body + 1]
    return T @ np.array(c.placements[i]).reshape(4, 4)


def _vertices(robot, i, q):
    """world vertices of polytope object i (a hull's points, a box's corners)"""
    c = robot.collision._core
    kind, size, pts = c.shapes[i]
    P = np.array(pts) if kind == "convex" else np.array(np.meshgrid(*[[-s / 2, s / 2] for s in size])).reshape(3, -1).T
    T = _world_pose(robot, i, q)
    return P @ T[:3, :3].T + T[:3, 3]


def test_convex_hulls_equal_coal():
    # panda.urdf's STL meshes as convex hulls (a HullWarning per file), coal on the same hulls
    robot = load_panda(meshes=True)
    with pytest.warns(rd.collision.HullWarning):
        robot.collision
    setup = _pin_setup(robot, meshes=True)
    pairs = robot.collision._core.pairs
    for q in _configs(3, seed=5):
        d, *_ = _coal(setup, q)
        r = robot.distances(q)
        sep = d > 1e-4
        assert sep.sum() > 10
        # ours is exact: the plane of the normal separates the vertices by the distance itself
        for k in np.where(sep)[0]:
            A, B = _vertices(robot, pairs[k][0], q), _vertices(robot, pairs[k][1], q)
            lower = (B @ r.normal[k]).min() - (A @ r.normal[k]).max()
            assert abs(r.distance[k] - lower) < 1e-9
        # nearly all pairs agree with coal to 1e-9; where not, coal's is the larger (by up to
        # 2.5e-5 m seen over 50 configurations): its GJK on hulls stopped short of the optimum
        err = r.distance[sep] - d[sep]
        assert np.median(np.abs(err)) < 1e-9
        assert err.max() < 1e-9 and err.min() > -1e-4


def test_convex_hull_penetrations_and_boolean_agree():
    # the pairs that overlap on panda.urdf's hulls (the hand's finger boxes in link 5): depths,
    # witness points and normals by our EPA (run from GJK's tetrahedron) within EPA's tolerances
    # (1e-6 m each) of coal's, p_b - p_a = d n (witnesses were 2.3e-3 m off where the nearest
    # face was one of a flat facet's triangles); the boolean check (bounding balls about each
    # hull's box centre, then GJK) says the same as the distances, with and without a margin
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_panda(meshes=True)
        robot.collision
    setup = _pin_setup(robot, meshes=True)
    deep = 0
    for q in _configs(40, seed=0, spread=0.8):
        d, pa, pb, n = _coal(setup, q)
        r = robot.distances(q)
        pen = d < -1e-4
        deep += pen.sum()
        assert np.abs(r.distance[pen] - d[pen]).max(initial=0.0) < 2e-6
        for mine, coal in ((r.point_a, pa), (r.point_b, pb), (r.normal, n)):
            assert np.linalg.norm(mine[pen] - coal[pen], axis=-1).max(initial=0.0) < 2e-6
        gap = r.point_b - r.point_a - r.distance[:, None] * r.normal
        assert np.linalg.norm(gap, axis=-1).max() < 1e-9
        for margin in (0.0, 0.05):
            assert robot.in_collision(q, margin=margin) == bool((r.distance < margin).any())
    assert deep > 10


def _rot(R):
    """a (4, 4) of a rotation"""
    T = np.eye(4)
    T[:3, :3] = R
    return T


def _world_robot(shape_a, pose_a):
    """a 1-joint robot carrying shape_a at pose_a at q = 0 (prismatic along x)"""
    r = rd.Robot.from_joints([rd.JointSpec("slide", "P", axis=(1, 0, 0))])
    r.add_collision(1, shape_a, pose_a)
    return r


def test_closed_forms():
    # sphere-sphere, sphere-capsule, capsule-capsule (skew and parallel), capsule-box, floor
    cases = [
        (Sphere(0.1), np.eye(4), Sphere(0.2), rd.trans(1, 0, 0), 0.7),
        (Sphere(0.1), np.eye(4), Capsule(0.05, 1.0), rd.trans(0, 0, 0.5) @ rd.trans(0.5, 0, 0), 0.35),
        (Capsule(0.1, 2.0), np.eye(4), Capsule(0.1, 2.0), rd.trans(0, 0.5, 0) @ _rot(rd.rotx(np.pi / 2) @ rd.roty(np.pi / 2)), 0.3),
        (Capsule(0.1, 2.0), np.eye(4), Capsule(0.1, 1.0), rd.trans(0.3, 0, 0), 0.1),
        (Sphere(0.1), np.eye(4), Sphere(0.2), rd.trans(0.2, 0, 0), -0.1),
        (Capsule(0.1, 0.4), np.eye(4), Box([0.2, 0.2, 0.2]), rd.trans(0.5, 0, 0), 0.3),
        (Cylinder(0.1, 0.4), np.eye(4), HalfSpace((0, 0, 1), -0.5), np.eye(4), 0.3),
        # cylinders: side by side (their capsules' closed form holds: the witnesses are on the
        # sides), end to end (it does not: capsules would touch, the cylinders are 0.2 apart),
        # rim to rim (GJK), a cylinder's end face against a capsule
        (Cylinder(0.1, 0.4), np.eye(4), Cylinder(0.1, 0.4), rd.trans(0.3, 0, 0.1), 0.1),
        (Cylinder(0.1, 0.4), np.eye(4), Cylinder(0.1, 0.4), rd.trans(0, 0, 0.6), 0.2),
        (Cylinder(0.1, 0.4), np.eye(4), Cylinder(0.1, 0.4), rd.trans(0.3, 0, 0.5), np.hypot(0.1, 0.1)),
        (Cylinder(0.1, 0.4), np.eye(4), Capsule(0.05, 1.0), rd.trans(0, 0, 0.35) @ _rot(rd.roty(np.pi / 2)), 0.1),
    ]
    for sa, pa, sb, pb, want in cases:
        robot = _world_robot(sa, pa)
        scene = Scene()
        scene.add("b", sb, pb)
        r = robot.distances([0.0], scene)
        assert r.pairs == [("link1_0", "b")]
        assert abs(r.distance[0] - want) < 1e-12, (sa, sb, r.distance[0])
        assert abs(np.linalg.norm(r.normal[0]) - 1) < 1e-12


def test_distance_jacobian_by_central_differences(panda):
    q = _configs(1, seed=11, spread=0.8)[0]
    scene = Scene()
    scene.add("ball", Sphere(0.1), rd.trans(0.4, 0.2, 0.5))
    scene.add("floor", HalfSpace((0, 0, 1), -0.05))
    J = panda.distance_jacobian(q, scene)
    d0 = panda.distances(q, scene).distance
    h = 1e-6
    num = np.zeros_like(J)
    for i in range(9):
        e = np.zeros(9)
        e[i] = h
        num[:, i] = (panda.distances(q + e, scene).distance - panda.distances(q - e, scene).distance) / (2 * h)
    smooth = np.abs(d0) > 1e-3
    assert np.abs(J[smooth] - num[smooth]).max() < 1e-5
    assert J.shape == (len(d0), 9)


def test_batches_answer_in_kind(panda):
    scene = Scene()
    scene.add("ball", Sphere(0.1), rd.trans(0.4, 0.2, 0.5))
    for k in (1, 3):
        q = _configs(k, seed=k)
        r = panda.distances(q, scene)
        P = len(r.pairs)
        assert r.distance.shape == (k, P) and r.point_a.shape == (k, P, 3)
        for i in range(k):
            assert np.array_equal(r.distance[i], panda.distances(q[i], scene).distance)
        assert panda.in_collision(q, scene).shape == (k,)
        assert np.array_equal(panda.min_distance(q, scene), r.distance.min(axis=1))
        assert panda.distance_jacobian(q, scene).shape == (k, P, 9)
    q = _configs(1)[0]
    assert isinstance(panda.in_collision(q), bool) and isinstance(panda.min_distance(q), float)


def test_in_collision_margin(panda):
    q = np.array([0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.02, 0.02])
    dmin = panda.min_distance(q)
    assert dmin > 0
    assert not panda.in_collision(q)
    assert not panda.in_collision(q, margin=dmin - 1e-9)
    assert panda.in_collision(q, margin=dmin + 1e-9)
    scene = Scene()
    scene.add("ball", Sphere(0.05), panda.fk(q)[:3, 3])
    assert panda.in_collision(q, scene)
    assert panda.first_collision(q, scene)[1] == "ball"


def test_pair_pruning_by_sampling():
    robot = load_panda()
    before = len(robot.collision_pairs)
    new = robot.collision.prune_sampled(samples=300, seed=0)
    assert len(robot.collision_pairs) == before - len(new) and len(new) > 0
    assert all("samples" in d.reason for d in new)


def test_with_capsules_on_dh():
    r = rd.models.puma560().with_capsules(0.05)
    assert len(r.collision_pairs) > 0
    assert all(np.isfinite(r.distances(r.qz).distance))
    with pytest.raises(rd.RangeError, match="one per link"):
        rd.models.puma560().with_capsules([0.1, 0.2])


def test_bad_input(tmp_path):
    for bad in (lambda: Sphere(-1.0), lambda: Sphere(float("nan")), lambda: Capsule(0.1, -1),
                lambda: Box([1, 0, 1]), lambda: Cylinder(0.1, float("inf")), lambda: HalfSpace((0, 0, 0))):
        with pytest.raises(rd.RangeError):
            bad()
    # a missing mesh names the file and the folders searched
    text = URDF_MESH.read_text()
    lazy = rd.Robot.from_urdf(text, package_dirs=["/nowhere"])   # meshes are read on first use
    with pytest.raises(rd.ModelError, match=r"link0\.stl.*searched.*nowhere"):
        lazy.distances(np.zeros(9))
    scene = Scene()
    with pytest.raises(rd.UnknownNameError, match="ghost"):
        scene.move("ghost", np.eye(4))
    r = rd.models.planar2r()
    with pytest.raises(rd.UnknownNameError, match="elbow"):
        r.add_collision("elbow", Sphere(0.1))
    with pytest.raises(rd.RangeError, match="world obstacle"):
        r.add_collision(1, HalfSpace())
    # an SRDF naming a link the robot lacks: a warning naming it
    srdf = '<robot name="p"><disable_collisions link1="panda_link1" link2="panda_nolink" reason="Never"/></robot>'
    with pytest.warns(UserWarning, match="panda_nolink"):
        rd.Robot.from_urdf(URDF_PRIM, srdf=srdf)
    with pytest.raises(rd.NonFiniteError):
        rd.Robot.from_urdf(URDF_PRIM).distances(np.full(9, np.nan))


def test_pickle_keeps_the_collision_model(panda):
    import pickle
    q = _configs(1, seed=2)[0]
    back = pickle.loads(pickle.dumps(panda))
    assert back.collision_pairs == panda.collision_pairs
    assert np.array_equal(back.distances(q).distance, panda.distances(q).distance)
    lazy = pickle.loads(pickle.dumps(load_panda()))  # not yet read
    assert lazy.collision_pairs == panda.collision_pairs
