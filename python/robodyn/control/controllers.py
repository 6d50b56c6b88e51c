"""The eight controller families of the course, as classes that the Rust loop runs.

Symbols: e = q_d - q and e_dot = qd_d - qd (joint space), M, C, g the controller's model (which
may differ from the plant). Gains take a scalar, an (n,) vector (diagonal) or an (n, n)
symmetric positive semi-definite matrix. Units: Kp [1/s^2], Kd [1/s] where they multiply an
acceleration (computed torque, resolved acceleration, robust, sliding mode); Kp [N m/rad]
(N/m for prismatic joints), Kd [N m s/rad] where they give a torque (PID, PD + gravity).
"""
from __future__ import annotations

import numpy as np

from ..errors import as_floats

from ._common import ClearanceWarning, ControlError, as_matrix, gain, number, vector


class Controller:
    """Base of the built-in controllers: ``law(robot)`` gives the dictionary the core runs.

    ``model``: the controller's robot model (None: the robot given to :func:`simulate`).

    >>> import robodyn as rd
    >>> pd = rd.control.PDGravity(kp=100, kd=20)  # N m/rad, N m s/rad
    >>> isinstance(pd, rd.control.Controller), pd.kind, pd.model is None
    (True, 'pd_gravity', True)
    >>> law = pd.law(rd.models.planar2r())  # what the Rust loop runs
    >>> law["kind"], law["kp"]
    ('pd_gravity', array(100.))
    """

    kind = ""
    label = ""

    def __init__(self, model=None):
        self.model = model

    def law(self, robot) -> dict:  # pragma: no cover - every subclass overrides it
        raise NotImplementedError

    def _n(self, robot) -> int:
        m = self.model if self.model is not None else robot
        return m.dof

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.label or self.kind})"


class PID(Controller):
    r"""Independent-joint PID with a filtered derivative and anti-windup.

    tau = Kp e + Ki \int e dt + Kd e_dot_f, with e_dot_f the measured e_dot when ``tf = 0``, else
    the derivative of e through a first-order filter of time constant ``tf`` [s]:
    e_dot_f = (e - z) / tf, z_dot = (e - z) / tf. With ``tau_max`` the output saturates at
    +-tau_max and the integrator stops while saturated and the error drives further in
    (``anti_windup="clamp"``) or is bled off, z_I_dot = e + kb (sat(u) - u)
    (``"back-calculation"``).

    Gains: Kp [N m/rad], Ki [N m/(rad s)], Kd [N m s/rad] (N/m... for prismatic joints).

    >>> import numpy as np, robodyn as rd
    >>> r = rd.models.planar2r()
    >>> res = rd.simulate(r, rd.control.PID(kp=200, ki=100, kd=30), [0.5, 0.2], t_final=4.0)
    >>> bool(np.all(np.abs(res.error[-1]) < 1e-2))
    True
    """

    kind = "pid"
    label = "PID"

    def __init__(self, kp, ki=0.0, kd=0.0, *, tf: float = 0.0, tau_max=None, anti_windup: str = "clamp", kb: float = 1.0):
        super().__init__(None)
        self.kp, self.ki, self.kd = kp, ki, kd
        tf = number(tf, "PID: the derivative filter time constant tf", low=0.0, high=1e6, unit="s")
        if anti_windup not in ("clamp", "back-calculation", "none"):
            raise ControlError(f"PID: anti_windup must be 'clamp', 'back-calculation' or 'none', got {anti_windup!r}")
        self.tf, self.tau_max, self.anti_windup, self.kb = float(tf), tau_max, anti_windup, float(kb)

    def law(self, robot) -> dict:
        n = self._n(robot)
        d = {"kind": "pid", "kp": gain(self.kp, n, "kp"), "ki": gain(self.ki, n, "ki"), "kd": gain(self.kd, n, "kd"),
             "tf": self.tf, "anti_windup": self.anti_windup, "kb": self.kb}
        if self.tau_max is not None:
            d["tau_max"] = vector(self.tau_max, n, "tau_max", positive=True)
        return d


class PDGravity(Controller):
    r"""PD plus gravity compensation: tau = Kp e + Kd e_dot + g_hat(q).

    With an exact g and a constant set-point q_d the equilibrium is q = q_d and
    V = 1/2 qd^T M qd + 1/2 e^T Kp e decreases (V_dot = -qd^T Kd qd) (Spong et al. 2006, §8.4).
    ``gravity=False`` gives plain PD, whose equilibrium keeps the steady error e = Kp^-1 g(q).
    Gains Kp [N m/rad], Kd [N m s/rad].

    >>> import numpy as np, robodyn as rd
    >>> r = rd.models.planar2r()
    >>> res = rd.simulate(r, rd.control.PDGravity(r, kp=100, kd=20), [0.5, 0.2], t_final=5.0)
    >>> bool(np.abs(res.error[-1]).max() < 1e-6)
    True
    """

    kind = "pd_gravity"
    label = "PD + gravity"

    def __init__(self, model=None, kp=100.0, kd=20.0, *, gravity: bool = True):
        super().__init__(model)
        self.kp, self.kd, self.gravity = kp, kd, bool(gravity)
        if model is not None:
            self.law(model)
        if not gravity:
            self.label = "PD"

    def law(self, robot) -> dict:
        n = self._n(robot)
        return {"kind": "pd_gravity", "kp": gain(self.kp, n, "kp"), "kd": gain(self.kd, n, "kd"), "gravity_comp": self.gravity}


class PD(PDGravity):
    """Plain PD, tau = Kp e + Kd e_dot (no gravity compensation): it settles with e = Kp^-1 g(q).

    >>> import numpy as np, robodyn as rd
    >>> r = rd.models.planar2r()
    >>> res = rd.simulate(r, rd.control.PD(kp=100, kd=20), [0.5, 0.2], t_final=5.0)
    >>> bool(np.allclose(res.error[-1], r.gravity_torques(res.q[-1]) / 100, atol=1e-6))
    True
    """

    def __init__(self, kp=100.0, kd=20.0, model=None):
        super().__init__(model, kp, kd, gravity=False)


class StateFeedback(Controller):
    r"""Linear state feedback about an operating point: tau = u0 + K (x_d - x), x = [q; qd].

    ``K`` (n, 2n) from :meth:`lqr` or :meth:`place` on the linearisation
    x_dot = A x + B u about (q0, 0) (``linearization`` holds ``A``, ``B``, ``q0``, ``u0``), run on
    the nonlinear plant. u0 = g(q0) holds the arm at q0.

    >>> import numpy as np, robodyn as rd
    >>> r = rd.models.planar2r()
    >>> sf = rd.control.StateFeedback.place(r, [0.3, 0.2], poles=[-4, -5, -6, -7])
    >>> sorted(np.round(np.linalg.eigvals(sf.linearization.A - sf.linearization.B @ sf.K).real, 6).tolist())
    [-7.0, -6.0, -5.0, -4.0]
    >>> res = rd.simulate(r, sf, [0.3, 0.2], t_final=4.0, q0=[0.25, 0.25])
    >>> bool(np.abs(res.error[-1]).max() < 1e-4)
    True
    """

    kind = "state_feedback"
    label = "state feedback"

    def __init__(self, K, u0=None, linearization=None, model=None):
        super().__init__(model)
        K = as_floats(K, "K")
        if K.ndim != 2 or K.shape[1] != 2 * K.shape[0]:
            raise ControlError(f"StateFeedback: K must have shape (n, 2n), got {K.shape}")
        if not np.all(np.isfinite(K)):
            raise ControlError("StateFeedback: K must be finite")
        self.K = K
        n = K.shape[0]
        self.u0 = np.zeros(n) if u0 is None else vector(u0, n, "u0")
        self.linearization = linearization

    @classmethod
    def lqr(cls, robot, q0, Q=None, R=None):
        """LQR about (q0, 0): minimise the integral of x^T Q x + u^T R u on the linearisation
        (python-control ``lqr``); Q defaults to diag(100 I, I), R to I."""
        import control as ct

        from .linear import linearize

        lin = linearize(robot, q0)
        n = robot.dof
        Q = np.diag(np.r_[np.full(n, 100.0), np.ones(n)]) if Q is None else np.asarray(Q, float)
        R = np.eye(n) if R is None else np.asarray(R, float)
        if Q.shape != (2 * n, 2 * n) or R.shape != (n, n):
            raise ControlError(f"lqr: Q must be ({2 * n}, {2 * n}) and R ({n}, {n}), got {Q.shape} and {R.shape}")
        K, _, _ = ct.lqr(lin.A, lin.B, Q, R)
        out = cls(np.asarray(K), lin.u0, lin)
        out.label = "LQR"
        return out

    @classmethod
    def place(cls, robot, q0, poles):
        """Pole placement about (q0, 0): the 2n closed-loop poles of A - B K at ``poles``
        (python-control ``place``, distinct poles)."""
        import control as ct

        from .linear import linearize

        lin = linearize(robot, q0)
        poles = np.asarray(poles)
        if poles.shape != (2 * robot.dof,):
            raise ControlError(f"place: expected {2 * robot.dof} poles, got {poles.shape}")
        if np.any(np.real(poles) >= 0):
            raise ControlError(f"place: poles must have negative real parts for a stable loop, got {poles.tolist()}")
        K = ct.place(lin.A, lin.B, poles)
        out = cls(np.asarray(K), lin.u0, lin)
        out.label = "pole placement"
        return out

    def law(self, robot) -> dict:
        n = self._n(robot)
        if self.K.shape != (n, 2 * n):
            raise ControlError(f"StateFeedback: K has shape {self.K.shape}, the robot needs ({n}, {2 * n})")
        return {"kind": "state_feedback", "k": self.K, "u0": self.u0}


class ComputedTorque(Controller):
    r"""Computed torque (inverse dynamics control):
    tau = M(q) (qdd_d + Kd e_dot + Kp e + Ki \int e) + C(q, qd) qd + g(q).

    With the exact model the error obeys e_ddot + Kd e_dot + Kp e (+ Ki \int e) = 0 exactly
    (Spong et al. 2006, §8.5). Gains Kp [1/s^2], Kd [1/s], Ki [1/s^3]; critical damping:
    Kd = 2 sqrt(Kp).

    >>> import numpy as np, robodyn as rd
    >>> r = rd.models.planar2r()
    >>> res = rd.simulate(r, rd.control.ComputedTorque(r, kp=100, kd=20), [0.5, 0.2], t_final=1.0)
    >>> e0 = 0.5                                   # e(t) = e0 (1 + 10 t) exp(-10 t), joint 1
    >>> bool(abs(res.error[500, 0] - e0 * 6 * np.exp(-5)) < 1e-8)
    True
    """

    kind = "computed_torque"
    label = "computed torque"

    def __init__(self, model=None, kp=100.0, kd=20.0, ki=0.0, *, friction: bool = False):
        super().__init__(model)
        self.kp, self.kd, self.ki, self.friction = kp, kd, ki, bool(friction)
        if model is not None:
            self.law(model)

    def law(self, robot) -> dict:
        n = self._n(robot)
        return {"kind": "computed_torque", "kp": gain(self.kp, n, "kp"), "kd": gain(self.kd, n, "kd"), "ki": gain(self.ki, n, "ki"),
                "friction": self.friction}


class ResolvedAcceleration(Controller):
    r"""Resolved-acceleration (task-space inverse dynamics) control.

    xdd* = xdd_d + Kd (xd_d - J qd) + Kp e_x, e_x = [p_d - p; e_o] with the orientation error
    e_o = log(R_d R^T) (``orientation="axis-angle"``) or eta eps_d - eta_d eps - eps_d x eps
    (``"quaternion"``, Siciliano et al. 2009 eq. 3.91); then
    qdd* = J#(xdd* - Jdot qd) + (I - J# J)(k_n (q_n - q) - d_n qd), J# = J^T (J J^T + lambda^2 I)^-1
    (damped pseudo-inverse, null-space posture q_n for redundant arms), and
    tau = M(q) qdd* + C qd + g (Siciliano et al. 2009, §8.6.3).

    ``task="pose"`` controls all 6 rows, ``"position"`` the tool position only (3 rows).
    The reference: the joint reference given to :func:`simulate` mapped through the kinematics
    (x_d = FK(q_d), xd_d = J qd_d, xdd_d = J qdd_d + Jdot qd_d), or ``cartesian=`` a Cartesian
    path of ``robodyn.trajectory`` (``line``, ``arc``, ``chain``) or a callable
    ``t -> (T_d (4, 4), twist_d (6,), accel_d (6,))`` in the base frame. Gains Kp [1/s^2],
    Kd [1/s], scalar or (rows,) or (rows, rows).

    Obstacles (``obstacles=scene``, a :class:`robodyn.collision.Scene`; the robot needs collision
    geometry): a second task below the tool task (task priority, Nakamura, Hanafusa & Yoshikawa
    1987), run inside the Rust loop. Every collision pair k (the robot's own pairs and robot x
    obstacles) closer than ``influence`` d_i [m] must keep the acceleration-level velocity damper
    d_ddot_k >= a_k = -k_p,o (d_k - d_s) - k_d,o d_dot_k (d_s = ``safety`` [m], k_p,o =
    ``obstacle_kp`` [1/s^2], k_d,o = ``obstacle_kd`` [1/s], critically damped at k_d,o =
    2 sqrt(k_p,o)). The tool-and-posture acceleration qdd_0 is corrected by the smallest dq in
    the tool task's null space N_1 that meets every damper: min |dq|^2 s.t.
    J_d,k N_1 dq >= a_k - J_d,k qdd_0, solved by its dual (projected Gauss-Seidel), dq = G^T mu
    with G = J_d N_1 and (G G^T + lambda_o^2 I) regularised by ``obstacle_damping`` lambda_o
    [m/rad]; only the binding pairs act. The drift term J_d_dot qd is neglected.
    The result records the smallest distance per sample (``res.clearance``, ``res.closest_pair``)
    and says when the clearance could not be kept (``res.clearance_kept`` False and a
    :class:`ClearanceWarning` naming the time and the pair).

    >>> import numpy as np, robodyn as rd
    >>> r = rd.models.puma560()
    >>> rac = rd.control.ResolvedAcceleration(r, kp=100, kd=20)
    >>> res = rd.simulate(r, rac, r.configs["qn"], t_final=1.5, q0=r.configs["qn"] + 0.05)
    >>> bool(np.abs(res.x_error[-1]).max() < 1e-4)
    True
    """

    kind = "resolved_acceleration"
    label = "resolved acceleration"

    def __init__(self, model=None, kp=100.0, kd=20.0, *, task: str = "pose", orientation: str = "axis-angle",
                 damping: float = 0.0, null_kp: float = 0.0, null_kd: float = 0.0, posture=None, cartesian=None,
                 obstacles=None, safety: float = 0.02, influence: float = 0.1, obstacle_kp: float = 25.0,
                 obstacle_kd: float = 10.0, obstacle_damping: float = 1e-4):
        super().__init__(model)
        if task not in ("pose", "position"):
            raise ControlError(f"ResolvedAcceleration: task must be 'pose' or 'position', got {task!r}")
        if orientation not in ("axis-angle", "quaternion"):
            raise ControlError(f"ResolvedAcceleration: orientation must be 'axis-angle' or 'quaternion', got {orientation!r}")
        for nm, v in (("damping", damping), ("null_kp", null_kp), ("null_kd", null_kd)):
            if not (np.isfinite(v) and v >= 0):
                raise ControlError(f"ResolvedAcceleration: {nm} must be >= 0, got {v}")
        self.kp, self.kd, self.task, self.orientation = kp, kd, task, orientation
        self.damping, self.null_kp, self.null_kd, self.posture = float(damping), float(null_kp), float(null_kd), posture
        self.cartesian = cartesian
        self.rows = 6 if task == "pose" else 3
        self.obstacles = obstacles
        self.safety = number(safety, "ResolvedAcceleration: safety", low=0.0, high=1e3, unit="m")
        self.influence = number(influence, "ResolvedAcceleration: influence", low=0.0, high=1e3, unit="m")
        if not self.influence > self.safety:
            raise ControlError(f"ResolvedAcceleration: influence must be > safety, got influence {self.influence} m, safety {self.safety} m")
        self.obstacle_kp = number(obstacle_kp, "ResolvedAcceleration: obstacle_kp", low=0.0, high=1e9, unit="1/s^2")
        self.obstacle_kd = number(obstacle_kd, "ResolvedAcceleration: obstacle_kd", low=0.0, high=1e9, unit="1/s")
        self.obstacle_damping = number(obstacle_damping, "ResolvedAcceleration: obstacle_damping", low=1e-12, high=1e6)
        if obstacles is not None:
            from ..collision import Scene
            if not isinstance(obstacles, Scene):
                raise ControlError(f"ResolvedAcceleration: obstacles must be a robodyn.collision.Scene, got {type(obstacles).__name__}")
        #: the pair names (a, b) of the last law built with obstacles (SimResult names the closest)
        self.pair_names: list = []
        gain(kp, self.rows, "kp")
        gain(kd, self.rows, "kd")

    def law(self, robot, *, dt=None, steps=None) -> dict:
        n = self._n(robot)
        m = self.model if self.model is not None else robot
        posture = m.configs.get("qz", np.zeros(n)) if self.posture is None else self.posture
        d = {"kind": "resolved_acceleration", "kp": gain(self.kp, self.rows, "kp"), "kd": gain(self.kd, self.rows, "kd"),
             "task_rows": self.rows, "orientation": self.orientation, "damping": self.damping,
             "null_kp": self.null_kp, "null_kd": self.null_kd, "posture": vector(posture, n, "posture")}
        if self.cartesian is not None and dt is not None:
            d["cartesian"], d["cartesian_h"] = _sample_cartesian(self.cartesian, dt, steps), dt / 2
        if self.obstacles is not None:
            core, pairs = m.collision._with(self.obstacles)
            if not pairs:
                raise ControlError("ResolvedAcceleration: obstacles given but the robot has no collision pairs "
                                   "(give it geometry: Robot.from_urdf with <collision>, with_capsules, add_collision)")
            self.pair_names = pairs
            d.update(obstacles=core, safety=self.safety, influence=self.influence, obstacle_kp=self.obstacle_kp,
                     obstacle_kd=self.obstacle_kd, obstacle_damping=self.obstacle_damping)
        return d


def _sample_cartesian(fn, dt, steps):
    """(2 steps + 1, 19) samples [p, quat, twist, accel] of a Cartesian reference at half steps:
    a ``robodyn.trajectory`` Cartesian path (held at its end) or a callable t -> (T, twist, accel)."""
    from .._core import rot_to_quat

    ts = np.arange(2 * steps + 1) * dt / 2
    if hasattr(fn, "evaluate"):
        T, tw, ac = fn.evaluate(np.minimum(ts, float(fn.duration)))
        # after its end the path rests at its last pose
        after = ts > float(fn.duration)
        tw, ac = np.array(tw), np.array(ac)
        tw[after], ac[after] = 0.0, 0.0
        quats = np.array([rot_to_quat(R) for R in T[:, :3, :3]])
        return np.hstack([T[:, :3, 3], quats, tw, ac])
    rows = []
    for t in ts:
        T, tw, ac = fn(t)
        T = np.asarray(T, float)
        if T.shape != (4, 4):
            raise ControlError(f"Cartesian reference: expected a 4x4 pose, got shape {T.shape}")
        rows.append(np.r_[T[:3, 3], np.asarray(rot_to_quat(T[:3, :3]), float), np.asarray(tw, float).reshape(6), np.asarray(ac, float).reshape(6)])
    return np.array(rows)


class SlidingMode(Controller):
    r"""Sliding-mode (variable-structure) control with a boundary layer.

    Sliding surface s = e_dot + Lambda e; tau = M(q) (qdd_d + Lambda e_dot + K sat(s / Phi)) + C qd + g,
    sat the unit saturation (sign when Phi = 0). With the model's acceleration error bounded by
    ``rho`` [rad/s^2] the switching gain K = rho + eta makes s s_dot <= -eta |s| outside the
    layer: |s_i| reaches Phi_i within (|s_i(0)| - Phi_i) / eta_i (Slotine & Li 1991, §7.1–7.2).
    Inside the layer the control is smooth (no chattering) at the price of a tracking error
    bounded by Phi / lambda. Lambda [1/s]; K, eta, rho [rad/s^2]; Phi [rad/s].

    >>> import numpy as np, robodyn as rd
    >>> r = rd.models.planar2r()
    >>> smc = rd.control.SlidingMode(r, lam=10, eta=5.0, boundary=0.05)
    >>> res = rd.simulate(r, smc, [0.5, 0.2], t_final=3.0)
    >>> float(smc.reaching_time(res.s[0])[0]) < 3.0 and bool(np.abs(res.s[-1]).max() <= 0.05)
    True
    """

    kind = "sliding_mode"
    label = "sliding mode"

    def __init__(self, model=None, lam=10.0, k=None, boundary=0.05, *, eta=1.0, rho=0.0):
        super().__init__(model)
        self.lam, self.boundary, self.eta, self.rho = lam, boundary, eta, rho
        self.k = k
        if model is not None:
            self.law(model)

    def gains(self, n):
        eta = vector(self.eta, n, "eta", nonneg=True)
        k = vector(self.rho, n, "rho", nonneg=True) + eta if self.k is None else vector(self.k, n, "k", nonneg=True)
        return k, vector(self.boundary, n, "boundary", nonneg=True)

    def reaching_time(self, s0, n=None):
        """The predicted time for |s_i| to reach the boundary layer from s0: (|s0| - Phi) / eta."""
        s0 = np.abs(np.asarray(s0, float))
        n = s0.shape[-1] if n is None else n
        k, phi = self.gains(n)
        eta = vector(self.eta, n, "eta", nonneg=True) if self.k is None else k
        with np.errstate(divide="ignore"):
            return np.maximum(s0 - phi, 0.0) / eta

    def sliding_variable(self, e, edot):
        """s = e_dot + Lambda e for (N, n) errors."""
        e = np.asarray(e, float)
        lam = as_matrix(gain(self.lam, e.shape[-1], "lam"), e.shape[-1])
        return np.asarray(edot, float) + e @ lam.T

    def law(self, robot) -> dict:
        n = self._n(robot)
        k, phi = self.gains(n)
        return {"kind": "sliding_mode", "lam": gain(self.lam, n, "lam"), "k": k, "boundary": phi}


class Robust(Controller):
    r"""Robust computed torque by Lyapunov redesign (Spong 1992; Spong et al. 2006, §8.5.1).

    tau = M_hat(q) (qdd_d + Kd e_dot + Kp e + delta_a) + C_hat qd + g_hat, with
    delta_a = -rho w / |w| (|w| > eps) or -rho w / eps (boundary layer), w = B^T P x~,
    x~ = [q - q_d; qd - qd_d], P the solution of A^T P + P A = -Q for A = [0 I; -Kp -Kd].
    ``rho`` [rad/s^2] bounds |eta|, the acceleration error the model mismatch causes.

    >>> import numpy as np, robodyn as rd
    >>> r = rd.models.planar2r()
    >>> res = rd.simulate(r, rd.control.Robust(r, kp=100, kd=20, rho=5.0), [0.5, 0.2], t_final=2.0)
    >>> bool(np.abs(res.error[-1]).max() < 1e-3)
    True
    """

    kind = "robust"
    label = "robust (Lyapunov redesign)"

    def __init__(self, model=None, kp=100.0, kd=20.0, rho=1.0, eps=1e-2, Q=None):
        super().__init__(model)
        if not (np.isfinite(rho) and rho >= 0 and np.isfinite(eps) and eps > 0):
            raise ControlError(f"Robust: need rho >= 0 and eps > 0, got rho={rho}, eps={eps}")
        self.kp, self.kd, self.rho, self.eps, self.Q = kp, kd, float(rho), float(eps), Q
        if model is not None:
            self.law(model)

    def lyapunov(self, n):
        """P of A^T P + P A = -Q (scipy.linalg.solve_continuous_lyapunov)."""
        from scipy.linalg import solve_continuous_lyapunov

        Kp, Kd = as_matrix(gain(self.kp, n, "kp"), n), as_matrix(gain(self.kd, n, "kd"), n)
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-Kp, -Kd]])
        if np.any(np.linalg.eigvals(A).real >= 0):
            raise ControlError("Robust: Kp and Kd must make A = [0 I; -Kp -Kd] stable (Kp, Kd > 0)")
        Q = np.eye(2 * n) if self.Q is None else np.asarray(self.Q, float)
        if Q.shape != (2 * n, 2 * n):
            raise ControlError(f"Robust: Q must be ({2 * n}, {2 * n}), got {Q.shape}")
        return solve_continuous_lyapunov(A.T, -Q)

    def law(self, robot) -> dict:
        n = self._n(robot)
        P = self.lyapunov(n)
        return {"kind": "robust", "kp": gain(self.kp, n, "kp"), "kd": gain(self.kd, n, "kd"), "bp": P[n:, :],
                "rho": self.rho, "eps": self.eps}


class Adaptive(Controller):
    r"""Slotine–Li adaptive control (Slotine & Li 1987; Applied Nonlinear Control 1991, §9.2).

    qd_r = qd_d + Lambda e, qdd_r = qdd_d + Lambda e_dot, s = qd - qd_r,
    tau = Y(q, qd, qd_r, qdd_r) a_hat - K_D s,  a_hat_dot = -Gamma Y^T s,
    with Y a = M(q) qdd_r + C(q, qd) qd_r + g(q). V = 1/2 s^T M s + 1/2 a~^T Gamma^-1 a~ gives
    V_dot = -s^T K_D s: s -> 0, so e -> 0, while a_hat stays bounded (it need not converge).

    ``regressor="standard"`` (any robot): the Slotine–Li regressor of the identification module,
    a = the 10 n link parameters of ``dynamic_parameters()`` followed by the n armatures
    (p = 11 n), a_hat(0) = the controller model's own parameters unless ``a0`` is given.
    ``regressor="two-link"``: the planar two-link arm of Slotine & Li's Example 9.2, parameters
    a = [I1 + m1 lc1^2 + Ie + me lce^2 + me l1^2, Ie + me lce^2, me l1 lce cos de, me l1 lce sin de]
    (no gravity), a_hat(0) = 0 by default. Lambda [1/s], K_D [N m s/rad], Gamma (p,) or (p, p).

    >>> import numpy as np, robodyn as rd
    >>> r = rd.control.slotine_li_arm()
    >>> ad = rd.control.Adaptive(r, lam=20, kd=100, gamma=[0.03, 0.05, 0.1, 0.3], regressor="two-link")
    >>> res = rd.simulate(r, ad, rd.control.slotine_li_reference(), t_final=3.0)
    >>> bool(np.abs(res.error[-1]).max() < 0.02), res.states.shape
    (True, (3001, 4))
    """

    kind = "adaptive"
    label = "adaptive (Slotine-Li)"

    def __init__(self, model=None, lam=20.0, kd=100.0, gamma=0.1, a0=None, *, regressor: str = "standard"):
        super().__init__(model)
        if regressor not in ("standard", "two-link"):
            raise ControlError(f"Adaptive: regressor must be 'standard' or 'two-link', got {regressor!r}")
        self.lam, self.kd, self.gamma, self.a0, self.regressor = lam, kd, gamma, a0, regressor
        if model is not None:
            self.law(model)

    def n_params(self, n: int) -> int:
        """p, the number of adapted parameters for n joints."""
        return 4 if self.regressor == "two-link" else 11 * n

    def law(self, robot) -> dict:
        n = self._n(robot)
        p = self.n_params(n)
        if self.regressor == "two-link" and n != 2:
            raise ControlError(f"Adaptive: the two-link regressor needs a 2-joint robot, got {n} joints")
        if self.a0 is not None:
            a0 = vector(self.a0, p, "a0")
        elif self.regressor == "two-link":
            a0 = np.zeros(p)
        else:
            m = self.model if self.model is not None else robot
            a0 = m.dynamic_parameters(armature=True)
        return {"kind": "adaptive", "lam": gain(self.lam, n, "lam"), "kd": gain(self.kd, n, "kd"),
                "gamma": gain(self.gamma, p, "gamma"), "a0": a0, "regressor": self.regressor, "armature_params": True}


def slotine_li_arm():
    """The two-link arm of Slotine & Li (1991), Example 9.2, moving in a horizontal plane:
    m1 = 1 kg, l1 = 1 m, lc1 = 0.5 m, I1 = 0.12 kg m^2, and a load me = 2 kg at lce = 0.6 m,
    de = 30 deg off link 2, Ie = 0.25 kg m^2: a = [3.34, 0.97, 1.04, 0.6].

    >>> import numpy as np, robodyn as rd
    >>> M = rd.control.slotine_li_arm().mass_matrix([0.0, 0.7])
    >>> a = [3.34, 0.97, 0.6 * 2 * np.cos(np.pi / 6), 0.6]
    >>> bool(np.isclose(M[0, 0], a[0] + 2 * a[2] * np.cos(0.7) + 2 * a[3] * np.sin(0.7)))
    True
    """
    from ..robot import DHLink, Robot

    de = np.pi / 6
    l1 = DHLink(a=1.0, mass=1.0, com=(-0.5, 0.0, 0.0), inertia=np.diag([0.0, 0.0, 0.12]))
    l2 = DHLink(a=1.0, mass=2.0, com=(-1.0 + 0.6 * np.cos(de), -0.6 * np.sin(de), 0.0), inertia=np.diag([0.0, 0.0, 0.25]))
    return Robot.from_dh([l1, l2], name="Slotine-Li two-link arm", source="Slotine & Li 1991, Example 9.2",
                         description="planar two-link arm with a load, horizontal plane")


def slotine_li_reference():
    """q_d = [30 deg, 45 deg] (1 - cos 2 pi t) of Example 9.2, as a callable t -> (q, qd, qdd);
    t a scalar gives (2,) arrays, t an array (K,) gives (K, 2) arrays (sampled in one call).

    >>> import numpy as np, robodyn as rd
    >>> q, qd, qdd = rd.control.slotine_li_reference()(0.5)
    >>> np.degrees(q).round(6).tolist(), rd.control.slotine_li_reference()(np.zeros(3))[0].shape
    ([60.0, 90.0], (3, 2))
    """
    amp = np.radians([30.0, 45.0])
    w = 2 * np.pi

    def ref(t):
        # one row per time when t is an array
        wt = w * as_floats(t, "t")[..., None]
        return amp * (1 - np.cos(wt)), amp * w * np.sin(wt), amp * w * w * np.cos(wt)

    return ref
