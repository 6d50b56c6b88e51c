//! The `Controller` trait and the built-in control laws. Each law is written with the course's
//! symbols; e = q_d - q, e_dot = qd_d - qd throughout.
use super::gain::Gain;
use crate::math::linalg::{cholesky, cholesky_solve};
use super::shared::{law_torque, law_torque_n};
use super::obstacles::{ObstacleTask, ObstacleWork};
use super::signal::Signal;
use crate::dynamics::kernels::fd::{by_dim, dim};
use crate::dynamics::rnea::{gravity_torques, inverse_dynamics};
use crate::error::{Error, Result};
use crate::identification::{param_count, regressor_slotine_li, RegressorOptions, RegressorWork};
use crate::kinematics::jacobian::{compute_jacobian, jacobian_dot_qd, Frame};
use crate::math::{log_so3, rot_to_quat, Mat3, Vec3};
use crate::model::data::Data;
use crate::model::Model;
use crate::dynamics::options::DynOptions;

/// what a controller sees at time t: the measured state and the joint reference
pub struct CtrlIn<'a> {
    pub t: f64,
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub q_d: &'a [f64],
    pub qd_d: &'a [f64],
    pub qdd_d: &'a [f64],
    /// M(q) (n x n, row-major) and b0(q, qd) = C qd + g of the plant when the loop shares them
    /// with a law that asked for them (`Controller::shares_dynamics`); None: compute your own
    pub terms: Option<(&'a [f64], &'a [f64])>,
}

/// a control law tau = k(t, q, qd, ref, x) with internal states x (x_dot = f(...)), integrated
/// by the simulator with the plant (continuous control) or updated at each sample (held torque)
pub trait Controller {
    /// joints
    fn nv(&self) -> usize;
    /// number of internal states (integrators, filters, parameter estimates)
    fn n_states(&self) -> usize {
        0
    }
    /// their initial values
    fn init_states(&self, _x: &mut [f64]) {}
    /// the torque `tau` (n) and the state rates `xdot` (n_states)
    fn eval(&mut self, c: &CtrlIn<'_>, x: &[f64], tau: &mut [f64], xdot: &mut [f64]) -> Result<()>;
    /// values recorded per sample in task space (0: none); see `task_record`
    fn task_dim(&self) -> usize {
        0
    }
    /// the task-space record of the last `eval` (`task_dim` values)
    fn task_record(&self, _out: &mut [f64]) {}
    /// the model and options of a law tau = M(q) a + b(q, qd) that can take M and b from the
    /// plant's forward dynamics (`CtrlIn::terms`) when the models are the same; None: no sharing
    fn shares_dynamics(&self) -> Option<(&Model, &DynOptions)> {
        None
    }
}

/// anti-windup of the PID integrator
#[derive(Clone, Debug, PartialEq)]
pub enum AntiWindup {
    None,
    /// conditional integration: stop integrating while the output is saturated and the error
    /// would drive it further into saturation
    Clamp,
    /// back-calculation: z_dot = e + kb (sat(u) - u)
    BackCalculation(f64),
}

/// the regressor Y(q, qd, qd_r, qdd_r) with Y a = M(q) qdd_r + C(q, qd) qd_r + g(q)
#[derive(Clone, Debug, PartialEq)]
pub enum Regressor {
    /// the planar two-link arm of Slotine & Li (1991), Example 9.2, with
    /// a = [I1 + m1 lc1^2 + Ie + me lce^2 + me l1^2, Ie + me lce^2, me l1 lce cos de, me l1 lce sin de]
    /// and no gravity (the arm moves in a horizontal plane)
    TwoLinkSlotineLi,
    /// the general Slotine–Li regressor of `identification` (10 link-frame parameters per link
    /// in the `dynamic_parameters()` layout, plus armature columns when `armature`)
    Standard { armature: bool },
}

impl Regressor {
    pub fn n_params(&self, n: usize) -> usize {
        match self {
            Regressor::TwoLinkSlotineLi => 4,
            Regressor::Standard { armature } => param_count(n, &RegressorOptions { gravity: Vec3::zeros(), friction: None, armature: *armature }),
        }
    }

    /// Y (n x p, row-major) into `y`
    #[allow(clippy::too_many_arguments)]
    fn eval(&self, model: &Model, work: &mut Option<RegressorWork>, gravity: &Vec3, q: &[f64], qd: &[f64], qd_r: &[f64], qdd_r: &[f64], y: &mut [f64]) -> Result<()> {
        match self {
            Regressor::Standard { armature } => {
                let opts = RegressorOptions { gravity: *gravity, friction: None, armature: *armature };
                let w = work.get_or_insert_with(|| RegressorWork::new(model));
                return regressor_slotine_li(model, w, q, qd, qd_r, qdd_r, &opts, y);
            }
            Regressor::TwoLinkSlotineLi => {
                let (s2, c2) = q[1].sin_cos();
                // H11 = a1 + 2 a3 c2 + 2 a4 s2, H12 = a2 + a3 c2 + a4 s2, H22 = a2, h = a3 s2 - a4 c2,
                // C = [-h qd2, -h (qd1 + qd2); h qd1, 0]
                let x = qd[1] * qd_r[0] + (qd[0] + qd[1]) * qd_r[1];
                let w = 2.0 * qdd_r[0] + qdd_r[1];
                y[..4].copy_from_slice(&[qdd_r[0], qdd_r[1], w * c2 - x * s2, w * s2 + x * c2]);
                let v = qd[0] * qd_r[0];
                y[4..8].copy_from_slice(&[0.0, qdd_r[0] + qdd_r[1], qdd_r[0] * c2 + v * s2, qdd_r[0] * s2 - v * c2]);
            }
        }
        Ok(())
    }
}

/// orientation error of resolved-acceleration control
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OrientationError {
    /// e_o = log(R_d R^T) (angle times unit axis, base frame)
    AxisAngle,
    /// e_o = eta eps_d - eta_d eps - eps_d x eps (Siciliano et al. 2009, eq. 3.91)
    Quaternion,
}

/// a sampled Cartesian reference: position (3), quaternion w x y z (4), twist [v; w] (6) and
/// acceleration [a; alpha] (6) per sample, base frame, 19 values a row
pub type CartesianReference = Signal;

/// the built-in control laws
#[derive(Clone, Debug)]
pub enum Law {
    /// tau = Kp e + Ki int e + Kd e_dot_f, e_dot_f the measured e_dot (tf = 0) or the filtered
    /// derivative of e, (e - z_f)/tf with z_f_dot = (e - z_f)/tf; saturation at tau_max with
    /// anti-windup
    Pid { kp: Gain, ki: Gain, kd: Gain, tf: f64, tau_max: Vec<f64>, anti_windup: AntiWindup },
    /// tau = Kp e + Kd e_dot + g_hat(q) (plain PD when `gravity` is false)
    PdGravity { kp: Gain, kd: Gain, gravity: bool },
    /// tau = u0 + K (x_d - x), x = [q; qd] (K is n x 2n, row-major)
    StateFeedback { k: Vec<f64>, u0: Vec<f64> },
    /// tau = M(q) (qdd_d + Kd e_dot + Kp e + Ki int e) + C(q, qd) qd + g(q)
    ComputedTorque { kp: Gain, kd: Gain, ki: Gain },
    /// xdd* = xdd_d + Kd (xd_d - xd) + Kp e_x; qdd* = J#(xdd* - Jdot qd) + (I - J# J)(Kn (q_n - q) - Dn qd);
    /// tau = M qdd* + C qd + g. J# = J^T (J J^T + damping^2 I)^-1; `task_rows` 3 (position) or 6.
    /// `obstacles`: the obstacle task below the tool task (`obstacles.rs`), which overrides the
    /// posture where a pair would close too fast.
    ResolvedAcceleration { kp: Gain, kd: Gain, task_rows: usize, orientation: OrientationError, damping: f64, null_kp: f64, null_kd: f64, posture: Vec<f64>, cartesian: Option<CartesianReference>, obstacles: Option<ObstacleTask> },
    /// s = e_dot + Lambda e; tau = M(q) (qdd_d + Lambda e_dot + K sat(s / phi)) + C qd + g, so that with
    /// the exact model s_dot = -K sat(s / phi) (K, phi per joint; phi = 0: sign)
    SlidingMode { lam: Gain, k: Vec<f64>, phi: Vec<f64> },
    /// tau = M(q) (qdd_d + Kd e_dot + Kp e + da) + C qd + g, da = -rho w / |w| (|w| > eps) or
    /// -rho w / eps, w = B^T P x~, x~ = [q - q_d; qd - qd_d] (Spong 1992); `bp` = B^T P (n x 2n)
    Robust { kp: Gain, kd: Gain, bp: Vec<f64>, rho: f64, eps: f64 },
    /// Slotine–Li: qd_r = qd_d + Lambda e, qdd_r = qdd_d + Lambda e_dot, s = qd - qd_r,
    /// tau = Y(q, qd, qd_r, qdd_r) a_hat - K_D s, a_hat_dot = -Gamma Y^T s
    Adaptive { lam: Gain, kd: Gain, gamma: Gain, a0: Vec<f64>, regressor: Regressor },
    /// tau = u_ff(t) + Kp e + Kd e_dot: the trial's learned feedforward plus a feedback law
    Ilc { kp: Gain, kd: Gain, ff: Signal },
}

/// work buffers of the built-in laws (n or task-sized)
#[derive(Clone, Debug)]
struct Work {
    e: Vec<f64>,
    ed: Vec<f64>,
    a: Vec<f64>,
    t1: Vec<f64>,
    t2: Vec<f64>,
    y: Vec<f64>,
    ya: Vec<f64>,
    rw: Option<RegressorWork>,
    jm: [f64; 36],
    xr: [f64; 19],
    /// p, quat, e_p, e_o; with obstacles also the smallest distance [m] and its pair (-1: none)
    task: [f64; TASK_OBSTACLES],
    ow: Option<ObstacleWork>,
}

/// task-record values of resolved-acceleration control without and with the obstacle task
const TASK_POSE: usize = 13;
const TASK_OBSTACLES: usize = 15;

/// a built-in law on its own model (which may differ from the plant)
#[derive(Clone, Debug)]
pub struct BuiltIn {
    pub model: Model,
    pub data: Data,
    /// the controller's dynamics options (gravity, friction compensation, armature)
    pub opts: DynOptions,
    pub law: Law,
    w: Work,
}

fn check_len(what: &str, v: &[f64], n: usize) -> Result<()> {
    crate::error::check_vector(what, v, n)
}

impl BuiltIn {
    /// check the law against the model and make the work buffers
    pub fn new(model: Model, opts: DynOptions, law: Law) -> Result<BuiltIn> {
        let n = model.nv();
        let gain = |what: &str, g: &Gain, m: usize| -> Result<()> {
            if g.n != m {
                return Err(Error::Dimension { what: what.into(), expected: format!("a {m} x {m} gain"), got: format!("{0} x {0}", g.n) });
            }
            Ok(())
        };
        let mut p = 0;
        match &law {
            Law::Pid { kp, ki, kd, tf, tau_max, .. } => {
                gain("kp", kp, n)?;
                gain("ki", ki, n)?;
                gain("kd", kd, n)?;
                if !(*tf >= 0.0 && tf.is_finite()) {
                    return Err(Error::OutOfRange { what: "tf".into(), detail: format!("the derivative filter time constant must be >= 0 s, got {tf}") });
                }
                if !tau_max.is_empty() {
                    check_len("tau_max", tau_max, n)?;
                }
            }
            Law::PdGravity { kp, kd, .. } | Law::ComputedTorque { kp, kd, .. } | Law::Ilc { kp, kd, .. } => {
                gain("kp", kp, n)?;
                gain("kd", kd, n)?;
                if let Law::ComputedTorque { ki, .. } = &law {
                    gain("ki", ki, n)?;
                }
                if let Law::Ilc { ff, .. } = &law {
                    if ff.n != n {
                        return Err(Error::Dimension { what: "ILC feedforward".into(), expected: format!("{n} columns"), got: format!("{}", ff.n) });
                    }
                }
            }
            Law::StateFeedback { k, u0 } => {
                check_len("state-feedback gain K (n x 2n)", k, 2 * n * n)?;
                check_len("u0", u0, n)?;
            }
            Law::ResolvedAcceleration { kp, kd, task_rows, damping, posture, cartesian, null_kp, null_kd, obstacles, .. } => {
                if let Some(o) = obstacles {
                    o.check(&model)?;
                }
                if *task_rows != 3 && *task_rows != 6 {
                    return Err(Error::OutOfRange { what: "task".into(), detail: format!("3 (position) or 6 (pose) task rows, got {task_rows}") });
                }
                gain("kp", kp, *task_rows)?;
                gain("kd", kd, *task_rows)?;
                check_len("posture", posture, n)?;
                for (w, v) in [("damping", damping), ("null_kp", null_kp), ("null_kd", null_kd)] {
                    if !(*v >= 0.0 && v.is_finite()) {
                        return Err(Error::OutOfRange { what: w.into(), detail: format!("must be >= 0, got {v}") });
                    }
                }
                if let Some(c) = cartesian {
                    if c.n != 19 {
                        return Err(Error::Dimension { what: "Cartesian reference".into(), expected: "19 values a sample (p, quat, twist, acceleration)".into(), got: format!("{}", c.n) });
                    }
                }
            }
            Law::SlidingMode { lam, k, phi } => {
                gain("lam", lam, n)?;
                check_len("k", k, n)?;
                check_len("boundary", phi, n)?;
                if let Some(i) = (0..n).find(|&i| k[i] < 0.0 || phi[i] < 0.0) {
                    return Err(Error::OutOfRange { what: "sliding mode".into(), detail: format!("k and boundary must be >= 0, got k = {}, boundary = {} for joint q{}", k[i], phi[i], i + 1) });
                }
            }
            Law::Robust { kp, kd, bp, rho, eps } => {
                gain("kp", kp, n)?;
                gain("kd", kd, n)?;
                check_len("B^T P (n x 2n)", bp, 2 * n * n)?;
                if !(*rho >= 0.0 && rho.is_finite() && *eps > 0.0 && eps.is_finite()) {
                    return Err(Error::OutOfRange { what: "robust".into(), detail: format!("need rho >= 0 and eps > 0, got rho = {rho}, eps = {eps}") });
                }
            }
            Law::Adaptive { lam, kd, gamma, a0, regressor } => {
                gain("lam", lam, n)?;
                gain("kd", kd, n)?;
                p = regressor.n_params(n);
                if *regressor == Regressor::TwoLinkSlotineLi && n != 2 {
                    return Err(Error::Dimension { what: "the two-link Slotine–Li regressor".into(), expected: "a 2-joint robot".into(), got: format!("{n} joints") });
                }
                gain("gamma", gamma, p)?;
                check_len("a0", a0, p)?;
            }
        }
        let data = Data::new(&model);
        let w = Work { e: vec![0.0; n], ed: vec![0.0; n], a: vec![0.0; n], t1: vec![0.0; 2 * n], t2: vec![0.0; n], y: vec![0.0; n * p.max(1)], ya: vec![0.0; p], rw: None, jm: [0.0; 36], xr: [0.0; 19], task: [0.0; TASK_OBSTACLES], ow: None };
        let ow = match &law {
            Law::ResolvedAcceleration { obstacles: Some(o), .. } => Some(o.work(n)),
            _ => None,
        };
        let w = Work { ow, ..w };
        Ok(BuiltIn { model, data, opts, law, w })
    }

    /// tau = M(q) a + C(q, qd) qd + g(q) of the controller's model: one RNEA, or M a + b0 with
    /// the plant's shared M and b0
    #[inline]
    fn inverse_dynamics(&mut self, c: &CtrlIn<'_>, tau: &mut [f64]) {
        match c.terms {
            Some((m, b0)) => law_torque(&self.model, &self.opts, m, b0, c.qd, &self.w.a, tau),
            None => inverse_dynamics(&self.model, &mut self.data, c.q, c.qd, &self.w.a, &self.opts, None, tau),
        }
    }
}

/// a = qdd_d + Kd e_dot + Kp e (one pass for diagonal gains; n = N when N > 0)
#[inline(always)]
fn pd_accel<const N: usize>(n: usize, qdd_d: &[f64], kd: &Gain, ed: &[f64], kp: &Gain, e: &[f64], a: &mut [f64]) {
    let n = dim::<N>(n);
    if kd.diag && kp.diag {
        for i in 0..n {
            a[i] = qdd_d[i] + kd.d(i) * ed[i] + kp.d(i) * e[i];
        }
        return;
    }
    a[..n].copy_from_slice(&qdd_d[..n]);
    kd.apply_add(ed, a);
    kp.apply_add(e, a);
}

/// the computed-torque law on the shared terms with diagonal gains: e, e_dot, a = qdd_d +
/// Kd e_dot + Kp e (`pd_accel`) and tau = M a + b0 (+ friction; `law_torque`) in one pass, the
/// same arithmetic in the same order; n = N when N > 0
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn computed_torque_shared<const N: usize>(model: &Model, opts: &DynOptions, c: &CtrlIn<'_>, m: &[f64], b0: &[f64], kp: &Gain, kd: &Gain, e: &mut [f64], ed: &mut [f64], a: &mut [f64], tau: &mut [f64]) {
    let n = dim::<N>(b0.len());
    let (e, ed, a) = (&mut e[..n], &mut ed[..n], &mut a[..n]);
    let (q, qd, q_d, qd_d, qdd_d) = (&c.q[..n], &c.qd[..n], &c.q_d[..n], &c.qd_d[..n], &c.qdd_d[..n]);
    let (kpm, kdm) = (&kp.m[..n * n], &kd.m[..n * n]);
    for i in 0..n {
        e[i] = q_d[i] - q[i];
        ed[i] = qd_d[i] - qd[i];
        a[i] = qdd_d[i] + kdm[i * n + i] * ed[i] + kpm[i * n + i] * e[i];
    }
    law_torque_n::<N>(model, opts, m, b0, qd, a, tau);
}

/// y = sat(x) = clamp(x, -1, 1) (sign when the layer is 0)
#[inline]
fn sat(x: f64, phi: f64) -> f64 {
    if phi > 0.0 {
        (x / phi).clamp(-1.0, 1.0)
    } else if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Controller for BuiltIn {
    fn nv(&self) -> usize {
        self.model.nv()
    }

    fn n_states(&self) -> usize {
        let n = self.model.nv();
        match &self.law {
            Law::Pid { tf, .. } => n + if *tf > 0.0 { n } else { 0 },
            Law::ComputedTorque { ki, .. } => if ki.m.iter().any(|v| *v != 0.0) { n } else { 0 },
            Law::Adaptive { a0, .. } => a0.len(),
            _ => 0,
        }
    }

    fn init_states(&self, x: &mut [f64]) {
        x.fill(0.0);
        if let Law::Adaptive { a0, .. } = &self.law {
            x.copy_from_slice(a0);
        }
    }

    fn task_dim(&self) -> usize {
        match &self.law {
            Law::ResolvedAcceleration { obstacles: Some(_), .. } => TASK_OBSTACLES,
            Law::ResolvedAcceleration { .. } => TASK_POSE,
            _ => 0,
        }
    }

    fn task_record(&self, out: &mut [f64]) {
        let k = out.len().min(TASK_OBSTACLES);
        out[..k].copy_from_slice(&self.w.task[..k]);
    }

    fn shares_dynamics(&self) -> Option<(&Model, &DynOptions)> {
        let ends_in_id = matches!(self.law, Law::ComputedTorque { .. } | Law::SlidingMode { .. } | Law::Robust { .. } | Law::ResolvedAcceleration { .. });
        ends_in_id.then_some((&self.model, &self.opts))
    }

    fn eval(&mut self, c: &CtrlIn<'_>, x: &[f64], tau: &mut [f64], xdot: &mut [f64]) -> Result<()> {
        let n = self.model.nv();
        // computed torque on the shared M and b0 with diagonal gains, no integrator: one pass
        if let (Law::ComputedTorque { kp, kd, .. }, Some((m, b0)), true) = (&self.law, c.terms, xdot.is_empty()) {
            if kp.diag && kd.diag {
                let w = &mut self.w;
                by_dim!(n, computed_torque_shared(&self.model, &self.opts, c, m, b0, kp, kd, &mut w.e, &mut w.ed, &mut w.a, tau));
                return Ok(());
            }
        }
        // tracking errors e = q_d - q, e_dot = qd_d - qd
        let (e, ed) = (&mut self.w.e[..n], &mut self.w.ed[..n]);
        for i in 0..n {
            e[i] = c.q_d[i] - c.q[i];
            ed[i] = c.qd_d[i] - c.qd[i];
        }
        match &self.law {
            Law::Pid { kp, ki, kd, tf, tau_max, anti_windup } => {
                let (tf, w) = (*tf, &mut self.w);
                // derivative: measured, or filtered from e (state z_f)
                if tf > 0.0 {
                    for i in 0..n {
                        w.a[i] = (w.e[i] - x[n + i]) / tf;
                        xdot[n + i] = w.a[i];
                    }
                } else {
                    w.a[..n].copy_from_slice(&w.ed);
                }
                kp.apply(&w.e, tau);
                ki.apply_add(&x[..n], tau);
                kd.apply_add(&w.a, tau);
                // saturation and anti-windup
                for i in 0..n {
                    let u = tau[i];
                    let us = if tau_max.is_empty() { u } else { u.clamp(-tau_max[i], tau_max[i]) };
                    xdot[i] = match anti_windup {
                        AntiWindup::Clamp if us != u && u * w.e[i] > 0.0 => 0.0,
                        AntiWindup::BackCalculation(kb) => w.e[i] + kb * (us - u),
                        _ => w.e[i],
                    };
                    tau[i] = us;
                }
            }
            Law::PdGravity { kp, kd, gravity } => {
                if *gravity {
                    gravity_torques(&self.model, &mut self.data, c.q, &self.opts.gravity, tau);
                } else {
                    tau[..n].fill(0.0);
                }
                kp.apply_add(&self.w.e, tau);
                kd.apply_add(&self.w.ed, tau);
            }
            Law::StateFeedback { k, u0 } => {
                for i in 0..n {
                    let row = &k[i * 2 * n..(i + 1) * 2 * n];
                    tau[i] = u0[i] + (0..n).map(|j| row[j] * self.w.e[j] + row[n + j] * self.w.ed[j]).sum::<f64>();
                }
            }
            Law::ComputedTorque { kp, kd, ki } => {
                // a* = qdd_d + Kd e_dot + Kp e (+ Ki int e), then tau = RNEA(q, qd, a*)
                let w = &mut self.w;
                by_dim!(n, pd_accel(n, c.qdd_d, kd, &w.ed, kp, &w.e, &mut w.a));
                if !xdot.is_empty() {
                    ki.apply_add(&x[..n], &mut w.a);
                    xdot[..n].copy_from_slice(&w.e);
                }
                self.inverse_dynamics(c, tau);
            }
            Law::SlidingMode { lam, k, phi } => {
                // s = e_dot + Lambda e; a = qdd_d + Lambda e_dot + K sat(s / phi)
                let w = &mut self.w;
                lam.apply(&w.e, &mut w.t2);
                lam.apply(&w.ed, &mut w.a);
                for i in 0..n {
                    let s = w.ed[i] + w.t2[i];
                    w.a[i] += c.qdd_d[i] + k[i] * sat(s, phi[i]);
                }
                self.inverse_dynamics(c, tau);
            }
            Law::Robust { kp, kd, bp, rho, eps } => {
                // w = B^T P [q - q_d; qd - qd_d] = -B^T P [e; e_dot]
                let w = &mut self.w;
                let mut norm2 = 0.0;
                for i in 0..n {
                    let row = &bp[i * 2 * n..(i + 1) * 2 * n];
                    let wi = -(0..n).map(|j| row[j] * w.e[j] + row[n + j] * w.ed[j]).sum::<f64>();
                    w.t2[i] = wi;
                    norm2 += wi * wi;
                }
                let scale = -rho / norm2.sqrt().max(*eps);
                by_dim!(n, pd_accel(n, c.qdd_d, kd, &w.ed, kp, &w.e, &mut w.a));
                for i in 0..n {
                    w.a[i] += scale * w.t2[i];
                }
                self.inverse_dynamics(c, tau);
            }
            Law::Adaptive { lam, kd, gamma, regressor, .. } => {
                // qd_r = qd_d + Lambda e (t1[..n]), qdd_r = qdd_d + Lambda e_dot (a), s = qd - qd_r (t2)
                let w = &mut self.w;
                let p = x.len();
                lam.apply(&w.e, &mut w.t1[..n]);
                lam.apply(&w.ed, &mut w.a);
                for i in 0..n {
                    w.t1[i] += c.qd_d[i];
                    w.a[i] += c.qdd_d[i];
                    w.t2[i] = c.qd[i] - w.t1[i];
                }
                regressor.eval(&self.model, &mut w.rw, &self.opts.gravity, c.q, c.qd, &w.t1[..n], &w.a, &mut w.y)?;
                // tau = Y a_hat - K_D s
                kd.apply(&w.t2, tau);
                for i in 0..n {
                    tau[i] = (0..p).map(|j| w.y[i * p + j] * x[j]).sum::<f64>() - tau[i];
                }
                // a_hat_dot = -Gamma Y^T s
                for j in 0..p {
                    xdot[j] = -(0..n).map(|i| w.y[i * p + j] * w.t2[i]).sum::<f64>();
                }
                w.ya[..p].copy_from_slice(&xdot[..p]);
                gamma.apply(&w.ya, xdot);
            }
            Law::Ilc { kp, kd, ff } => {
                ff.eval(c.t, tau);
                kp.apply_add(&self.w.e, tau);
                kd.apply_add(&self.w.ed, tau);
            }
            Law::ResolvedAcceleration { .. } => self.resolved_acceleration(c, tau)?,
        }
        Ok(())
    }
}

impl BuiltIn {
    /// resolved-acceleration control (Siciliano et al. 2009, §8.6.3; Luh, Walker & Paul 1980)
    fn resolved_acceleration(&mut self, c: &CtrlIn<'_>, tau: &mut [f64]) -> Result<()> {
        let n = self.model.nv();
        let Law::ResolvedAcceleration { kp, kd, task_rows, orientation, damping, null_kp, null_kd, posture, cartesian, obstacles } = &self.law else { unreachable!() };
        let (m, model, data, w) = (*task_rows, &self.model, &mut self.data, &mut self.w);
        // the desired pose, twist and acceleration: sampled, or from the joint reference by
        // x_d = FK(q_d), xd_d = J(q_d) qd_d, xdd_d = J(q_d) qdd_d + Jdot qd_d
        match cartesian {
            Some(s) => s.eval(c.t, &mut w.xr),
            None => {
                let jdq = jacobian_dot_qd(model, data, c.q_d, c.qd_d);
                compute_jacobian(model, data, c.q_d, Frame::Base);
                let (p, quat) = (data.o_tool.p, rot_to_quat(&data.o_tool.r));
                w.xr[..3].copy_from_slice(p.as_slice());
                w.xr[3..7].copy_from_slice(&quat);
                for r in 0..6 {
                    let (mut v, mut a) = (0.0, jdq[r]);
                    for j in 0..n {
                        v += data.jac[(r, j)] * c.qd_d[j];
                        a += data.jac[(r, j)] * c.qdd_d[j];
                    }
                    w.xr[7 + r] = v;
                    w.xr[13 + r] = a;
                }
            }
        }
        // the measured pose, J, Jdot qd and twist
        let jdq = jacobian_dot_qd(model, data, c.q, c.qd);
        compute_jacobian(model, data, c.q, Frame::Base);
        let (p, r) = (data.o_tool.p, data.o_tool.r);
        let qd_ = crate::math::quat_to_rot([w.xr[3], w.xr[4], w.xr[5], w.xr[6]])?;
        // errors: position p_d - p, orientation by axis-angle or quaternion
        let ep = Vec3::new(w.xr[0], w.xr[1], w.xr[2]) - p;
        let eo = orientation_error(*orientation, &qd_, &r);
        let quat = rot_to_quat(&r);
        w.task[..3].copy_from_slice(p.as_slice());
        w.task[3..7].copy_from_slice(&quat);
        w.task[7..10].copy_from_slice(ep.as_slice());
        w.task[10..13].copy_from_slice(eo.as_slice());
        // b = xdd* - Jdot qd, xdd* = xdd_d + Kd (xd_d - J qd) + Kp e (rows 0..m)
        let mut ex = [0.0; 6];
        let mut ev = [0.0; 6];
        let mut b = [0.0; 6];
        ex[..3].copy_from_slice(ep.as_slice());
        ex[3..].copy_from_slice(eo.as_slice());
        for rr in 0..m {
            let v: f64 = (0..n).map(|j| data.jac[(rr, j)] * c.qd[j]).sum();
            ev[rr] = w.xr[7 + rr] - v;
        }
        kp.apply(&ex[..m], &mut b[..m]);
        kd.apply_add(&ev[..m], &mut b[..m]);
        for rr in 0..m {
            b[rr] += w.xr[13 + rr] - jdq[rr];
        }
        // A = J J^T + damping^2 I, factor once; qdd* = J^T A^-1 b
        let lam2 = damping * damping;
        for i in 0..m {
            for k in 0..m {
                w.jm[i * m + k] = (0..n).map(|j| data.jac[(i, j)] * data.jac[(k, j)]).sum::<f64>() + if i == k { lam2 } else { 0.0 };
            }
        }
        cholesky(&mut w.jm[..m * m], m).map_err(|_| Error::OutOfRange {
            what: "resolved-acceleration control".into(),
            detail: format!("J J^T is singular at t = {:.6} s (a kinematic singularity); give damping > 0", c.t),
        })?;
        cholesky_solve(&w.jm[..m * m], m, &mut b[..m]);
        for j in 0..n {
            w.a[j] = (0..m).map(|i| data.jac[(i, j)] * b[i]).sum();
        }
        // null-space posture: z = Kn (q_n - q) - Dn qd, qdd* += z - J^T A^-1 J z
        if *null_kp > 0.0 || *null_kd > 0.0 {
            for j in 0..n {
                w.t2[j] = null_kp * (posture[j] - c.q[j]) - null_kd * c.qd[j];
            }
            null_project(&data.jac, &w.jm[..m * m], m, &mut w.t2[..n]);
            for j in 0..n {
                w.a[j] += w.t2[j];
            }
        }
        // the obstacle task below the tool task, in its null space (obstacles.rs)
        if let (Some(o), Some(ow)) = (obstacles, w.ow.as_mut()) {
            o.measure(model, data, ow, c.q, c.qd)?;
            let (jac, chol) = (&data.jac, &w.jm[..m * m]);
            o.apply(ow, n, &mut w.a[..n], |v| null_project(jac, chol, m, v));
            w.task[13] = ow.closest.0;
            w.task[14] = ow.closest.1;
        }
        self.inverse_dynamics(c, tau);
        Ok(())
    }
}

/// the orientation error between the desired `rd` and the actual `r` (base frame)
pub fn orientation_error(kind: OrientationError, rd: &Mat3, r: &Mat3) -> Vec3 {
    match kind {
        OrientationError::AxisAngle => log_so3(&(rd * r.transpose())),
        OrientationError::Quaternion => {
            let (qd, q) = (rot_to_quat(rd), rot_to_quat(r));
            let (eta_d, eps_d) = (qd[0], Vec3::new(qd[1], qd[2], qd[3]));
            let (mut eta, mut eps) = (q[0], Vec3::new(q[1], q[2], q[3]));
            // the shorter way round
            if eta * eta_d + eps.dot(&eps_d) < 0.0 {
                eta = -eta;
                eps = -eps;
            }
            eps_d * eta - eps * eta_d - eps_d.cross(&eps)
        }
    }
}

/// v <- (I - J^T (J J^T + lambda^2 I)^-1 J) v, the null-space projector of the first `m` rows of
/// `jac` with `chol` the Cholesky factor of J J^T + lambda^2 I (m x m)
fn null_project(jac: &nalgebra::DMatrix<f64>, chol: &[f64], m: usize, v: &mut [f64]) {
    let n = v.len();
    let mut jz = [0.0; 6];
    for i in 0..m {
        jz[i] = (0..n).map(|j| jac[(i, j)] * v[j]).sum();
    }
    cholesky_solve(chol, m, &mut jz[..m]);
    for j in 0..n {
        v[j] -= (0..m).map(|i| jac[(i, j)] * jz[i]).sum::<f64>();
    }
}
