"""Obstacle avoidance through redundancy: IK steps that keep every pair ``safety`` apart.

Two methods, side by side (docs/collision.md):

- ``"qp"`` (default): the velocity-damper inequality of Faverjon & Tournassoud (1987) in a small
  QP per step (Clarabel):  min |J dq - e|^2 + lam |dq|^2 + w |dq - k_n (q_near - q)|^2
  subject to  J_d,k dq >= -xi (d_k - d_s) / (d_i - d_s)  for each pair with d_k < d_i
  (d_s = ``safety``, d_i = ``influence``, xi = ``gain``): a pair may close at most the fraction
  xi of its margin per step and never passes d_s.
- ``"projection"``: the gradient projection of Liegeois (1977) / Maciejewski & Klein (1985):
  dq = J^+ e + (I - J^+ J) k_o sum_k grad d_k w(d_k), w = (d_i - d_k) / (d_i - d_s) inside the
  influence distance: the obstacle gradient acts only in the task's null space (no guarantee).

The task is the full tool pose (6 components); a 7-joint arm has one spare motion.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from ..errors import IKError, RangeError

__all__ = ["ik_step", "ik_avoid", "track_poses", "track_line"]


def _pose_error(T, Td):
    """[pd - p; rotation vector of Rd R^T] (base frame; ``trajectory.pose_error``, which sits
    above this layer)"""
    from ..spatial import log_so3
    return np.concatenate([Td[:3, 3] - T[:3, 3], np.asarray(log_so3(Td[:3, :3] @ T[:3, :3].T), float)])


def _qp(H, g, A, b, E=None, f=None):
    """min 1/2 x^T H x + g^T x  s.t.  A x <= b (and E x = f) (Clarabel)"""
    import clarabel
    n = len(g)
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    if (A is None or len(A) == 0) and E is None:
        return np.linalg.solve(H, -g)
    rows, rhs, cones = [], [], []
    if E is not None:
        rows.append(E); rhs.append(f); cones.append(clarabel.ZeroConeT(len(f)))
    if A is not None and len(A):
        rows.append(A); rhs.append(b); cones.append(clarabel.NonnegativeConeT(len(b)))
    solver = clarabel.DefaultSolver(sp.csc_matrix(np.triu(H)), g, sp.csc_matrix(np.vstack(rows)), np.concatenate(rhs),
                                    cones, settings)
    sol = solver.solve()
    if str(sol.status) not in ("Solved", "AlmostSolved"):
        return None
    return np.asarray(sol.x)[:n]


def ik_step(robot, q, Td, scene=None, safety=0.02, influence=0.1, gain=0.5, method="qp",
            damping=1e-6, q_near=None, null_gain=0.05, max_dq=0.2, avoid=True, null=True):
    """one step from q toward the pose Td (``avoid=False``: no distance constraint, the plain
    damped least squares with the posture term; ``null=False``: no posture or repulsion term, the
    smallest step that meets the task and the dampers): (dq, smallest distance at q)"""
    if not influence > safety >= 0:
        raise RangeError(f"avoidance: needs influence > safety >= 0, got influence {influence}, safety {safety}")
    e = _pose_error(robot.fk(q), Td)
    J = robot.jacobian(q)
    n = len(q)
    if avoid:
        d = robot.distances(q, scene).distance
        Jd = robot.distance_jacobian(q, scene)
    else:
        d, Jd = np.zeros(0), np.zeros((0, n))
    near = d < influence
    posture = np.zeros(n) if q_near is None else null_gain * (np.asarray(q_near) - q)
    # the repulsion of Liegeois / Maciejewski & Klein: the distances' gradients, weighted inside
    # the influence distance (the null-space objective of both methods)
    w = np.clip((influence - d) / (influence - safety), 0, None) * near
    push = (w[:, None] * Jd).sum(axis=0) if len(d) else np.zeros(n)
    if not null:
        posture, push = np.zeros(n), np.zeros(n)
    if method == "qp":
        posture = posture + gain * push
        H = 2 * (J.T @ J + damping * np.eye(n) + 1e-5 * np.eye(n))
        g = -2 * (J.T @ e + 1e-5 * posture)
        A = -Jd[near]
        b = gain * (d[near] - safety) / (influence - safety)
        # the task as an equality (the tool stays on its path), the damper in the null space
        dq = _qp(H, g, A, b, J, e) if len(A) else None
        if dq is None:
            dq = _qp(H, g, A, b)
        if dq is None:
            raise IKError(f"avoidance: no step keeps every pair {safety} m apart (closest {d.min():.4g} m)")
    elif method == "projection":
        Jp = J.T @ np.linalg.inv(J @ J.T + damping * np.eye(6))
        dq = Jp @ e + (np.eye(n) - Jp @ J) @ (gain * push + posture)
    else:
        raise RangeError(f"avoidance method: 'qp' or 'projection', got {method!r}")
    s = np.abs(dq).max()
    if s > max_dq:
        dq *= max_dq / s
    return dq, float(d.min()) if len(d) else np.inf


def ik_avoid(robot, Td, q0, scene=None, safety=0.02, influence=0.1, gain=0.5, method="qp", tol=1e-9,
             max_iter=300, q_near=None):
    """IK to the pose ``Td`` from ``q0`` keeping every pair ``safety`` apart: an
    :class:`robodyn.ik.IKResult` whose ``reason`` says when the clearance cannot be kept
    (success is then False: never a silent collision); ``.clearance`` [m] is added"""
    from ..ik import IKResult
    q = np.array(q0, dtype=float)
    it = 0
    for it in range(1, max_iter + 1):
        dq, _ = ik_step(robot, q, Td, scene, safety, influence, gain, method, q_near=q_near)
        q = q + dq
        err = np.linalg.norm(_pose_error(robot.fk(q), Td))
        if err < tol and np.abs(dq).max() < 1e-9:
            break
    e = _pose_error(robot.fk(q), Td)
    ep, eo = float(np.linalg.norm(e[:3])), float(np.linalg.norm(e[3:]))
    clearance = float(robot.min_distance(q, scene))
    reached = ep < max(tol, 1e-8) * 10 and eo < max(tol, 1e-8) * 10
    if clearance < safety - 1e-9:
        reason = f"cannot keep the clearance: {clearance:.4g} m < safety {safety} m"
    elif not reached and clearance < influence:
        reason = f"cannot reach the target and keep the clearance (closest pair {clearance:.4g} m, safety {safety} m)"
    else:
        reason = "converged" if reached else "max_iter"
    res = IKResult(q, bool(reached and clearance >= safety - 1e-9), it, 0, ep, eo, reason)
    return res


def track_poses(robot, q0, poses, scene=None, safety=0.02, influence=0.1, gain=0.5, method="qp", avoid=True,
                iters=30, q_near=None, tol=1e-10):
    """the tool through the poses ``poses`` (K, 4, 4) in turn from q0, each sample solved from the
    previous one by :func:`ik_step` (the task as an equality, the clearance in its null space),
    then corrected by the smallest steps that meet the pose to ``tol`` (at most ``iters``): the
    spare joints take one step per sample, so the joint path stays smooth. Returns (q (K+1, n) with q0 first,
    tool position error per sample [m], orientation error per sample [rad], clearance per sample
    [m])"""
    q = np.array(q0, dtype=float)
    qs, errs, rots, clear = [q.copy()], [0.0], [0.0], [float(robot.min_distance(q, scene))]
    for Td in poses:
        for it in range(iters):
            dq, _ = ik_step(robot, q, Td, scene, safety, influence, gain, method, q_near=q_near, avoid=avoid, null=it == 0)
            q = q + dq
            e = _pose_error(robot.fk(q), Td)
            if np.abs(dq).max() < 1e-10 or np.linalg.norm(e) < tol:
                break
        e = _pose_error(robot.fk(q), Td)
        qs.append(q.copy())
        errs.append(float(np.linalg.norm(e[:3])))
        rots.append(float(np.linalg.norm(e[3:])))
        clear.append(float(robot.min_distance(q, scene)))
    return np.array(qs), np.array(errs), np.array(rots), np.array(clear)


def track_line(robot, q0, p1, steps=200, scene=None, safety=0.02, influence=0.1, gain=0.5, method="qp",
               avoid=True, iters=30, q_near=None):
    """the tool from its pose at q0 along the straight line to position ``p1`` (orientation kept),
    converted to joints: (q (steps+1, n), path error per sample [m], clearance per sample [m])"""
    T0 = robot.fk(q0)
    poses = np.repeat(T0[None], steps, axis=0)
    s = np.linspace(0, 1, steps + 1)[1:, None]
    poses[:, :3, 3] = T0[:3, 3] + s * (np.asarray(p1, float) - T0[:3, 3])
    q, errs, _, clear = track_poses(robot, q0, poses, scene, safety, influence, gain, method, avoid, iters, q_near)
    return q, errs, clear
