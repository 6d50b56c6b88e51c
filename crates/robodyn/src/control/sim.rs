//! The closed-loop simulator: one loop for every controller and integrator.
//!
//! State z = (q, qd, x_c) with x_c the controller's internal states. The plant is
//! M(q) qdd + C qd + g + friction = sat(tau_c) + tau_d(t) - F_v qd - F_c sign(qd) (the last two
//! the plant-only friction), integrated at dt / substeps by RK4, semi-implicit Euler or explicit
//! Euler. The controller either runs at every integrator stage (`hold = 0`, continuous control,
//! x_c integrated with the plant) or every `hold` steps of dt with its torque held in between
//! (zero-order hold, x_c advanced by forward Euler over the sample period), seeing measurements
//! with noise, quantisation and a delay of `delay` samples. Records are taken every dt.
use super::controllers::{Controller, CtrlIn};
use super::noise::Rng;
use super::shared::SharedTerms;
use super::signal::{Reference, Signal};
use crate::dynamics::aba::forward_dynamics;
use crate::dynamics::kernels::fd::{by_dim, dim};
use crate::error::{Error, Result};
use crate::model::data::Data;
use crate::model::Model;
use crate::dynamics::options::DynOptions;

/// the plant integrator
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// classical fourth-order Runge–Kutta
    Rk4,
    /// qd+ = qd + h qdd(q, qd), q+ = q + h qd+ (symplectic Euler)
    SemiImplicitEuler,
    /// q+ = q + h qd, qd+ = qd + h qdd(q, qd)
    ExplicitEuler,
}

impl Method {
    pub fn parse(s: &str) -> Result<Method> {
        match s {
            "rk4" => Ok(Method::Rk4),
            "euler" | "semi-implicit" | "semi_implicit" | "semi-implicit-euler" | "symplectic" => Ok(Method::SemiImplicitEuler),
            "explicit" | "explicit-euler" | "explicit_euler" | "forward-euler" => Ok(Method::ExplicitEuler),
            _ => Err(Error::Unknown { what: "integration method".into(), got: s.into(), expected: "'rk4', 'semi-implicit' (alias 'euler'), 'explicit'".into() }),
        }
    }
}

/// everything about a run except the controller, the reference and the initial state
#[derive(Clone, Debug)]
pub struct SimSetup {
    /// record (and base integration) step [s]
    pub dt: f64,
    /// number of steps: records at k dt, k = 0..=steps
    pub steps: usize,
    /// plant integration steps per dt (>= 1)
    pub substeps: usize,
    pub method: Method,
    /// controller sample period in steps of dt; 0 = evaluate at every integrator stage
    pub hold: usize,
    /// the plant's gravity, own friction and armature
    pub opts: DynOptions,
    /// actuator saturation |tau_i| <= tau_max_i (empty: none)
    pub tau_max: Vec<f64>,
    /// plant-only friction F_v qd + F_c sign(qd) (empty: none)
    pub viscous: Vec<f64>,
    pub coulomb: Vec<f64>,
    /// standard deviations of the measurement noise on q and qd (empty: none), and its seed
    pub noise_q: Vec<f64>,
    pub noise_qd: Vec<f64>,
    pub seed: u64,
    /// encoder resolution of q (empty or 0: none)
    pub quantum: Vec<f64>,
    /// measurement delay in controller samples (needs hold > 0)
    pub delay: usize,
    /// external disturbance torques tau_d(t) on the plant
    pub disturbance: Option<Signal>,
    /// divergence: |qd_i| above this (rad/s or m/s) or a non-finite state stops the run
    pub max_velocity: f64,
    /// share M(q) and C qd + g between a law on the plant's own model and the plant, once a
    /// stage (`shared.rs`; true by default); false: the controller runs its own RNEA
    pub share: bool,
}

impl SimSetup {
    /// RK4, continuous control, no realism switches; the plant model's gravity, friction and
    /// armature
    pub fn new(model: &Model, dt: f64, steps: usize) -> SimSetup {
        SimSetup {
            dt,
            steps,
            substeps: 1,
            method: Method::Rk4,
            hold: 0,
            opts: DynOptions::new(model),
            tau_max: vec![],
            viscous: vec![],
            coulomb: vec![],
            noise_q: vec![],
            noise_qd: vec![],
            seed: 0,
            quantum: vec![],
            delay: 0,
            disturbance: None,
            max_velocity: 1e4,
            share: true,
        }
    }

    /// check the setup against a plant of n joints
    pub fn check(&self, n: usize) -> Result<()> {
        let bad = |what: &str, detail: String| Err(Error::OutOfRange { what: what.into(), detail });
        if !(self.dt > 0.0 && self.dt.is_finite()) {
            return bad("dt", format!("the step must be > 0 s, got {}", self.dt));
        }
        if self.substeps == 0 {
            return bad("substeps", "at least one plant step per dt".into());
        }
        if self.delay > 0 && self.hold == 0 {
            return bad("delay", "a measurement delay needs a sampled controller (control_dt)".into());
        }
        if !(self.max_velocity > 0.0) {
            return bad("max_velocity", format!("must be > 0, got {}", self.max_velocity));
        }
        for (what, v) in [("tau_max", &self.tau_max), ("viscous", &self.viscous), ("coulomb", &self.coulomb), ("noise_q", &self.noise_q), ("noise_qd", &self.noise_qd), ("quantum", &self.quantum)] {
            if v.is_empty() {
                continue;
            }
            crate::error::check_vector(what, v, n)?;
            if let Some(i) = v.iter().position(|x| *x < 0.0 || (what == "tau_max" && *x == 0.0)) {
                return bad(what, format!("joint q{} has {} (values must be {})", i + 1, v[i], if what == "tau_max" { "> 0" } else { ">= 0" }));
            }
        }
        if let Some(d) = &self.disturbance {
            if d.n != n {
                return Err(Error::Dimension { what: "disturbance".into(), expected: format!("{n} columns"), got: format!("{}", d.n) });
            }
        }
        Ok(())
    }
}

/// the recorded run: (steps + 1) rows of each, row-major
#[derive(Clone, Debug, Default)]
pub struct SimOutput {
    pub n: usize,
    pub rows: usize,
    pub task_dim: usize,
    pub n_states: usize,
    pub t: Vec<f64>,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
    /// actuator torque (after saturation, before the disturbance)
    pub tau: Vec<f64>,
    pub q_ref: Vec<f64>,
    pub qd_ref: Vec<f64>,
    pub qdd_ref: Vec<f64>,
    /// task-space record of the controller (task_dim a row)
    pub task: Vec<f64>,
    /// controller states (n_states a row)
    pub states: Vec<f64>,
    /// true when the controller and the plant shared M and C qd + g (`SimSetup::share`)
    pub shared: bool,
}

impl SimOutput {
    pub fn new(n: usize, steps: usize, task_dim: usize, n_states: usize) -> SimOutput {
        let rows = steps + 1;
        let z = || vec![0.0; rows * n];
        SimOutput { n, rows, task_dim, n_states, t: vec![0.0; rows], q: z(), qd: z(), qdd: z(), tau: z(), q_ref: z(), qd_ref: z(), qdd_ref: z(), task: vec![0.0; rows * task_dim], states: vec![0.0; rows * n_states], shared: false }
    }
}

/// the loop's buffers and everything a stage needs; n = N when N > 0 (the joint count fixed at
/// compile time for n <= 8: the loops over joints unrolled, the copies inlined)
struct Loop<'a, const N: usize, C: Controller + ?Sized> {
    plant: &'a Model,
    pdata: &'a mut Data,
    ctrl: &'a mut C,
    reference: &'a Reference,
    s: &'a SimSetup,
    n: usize,
    rng: Rng,
    // measured state, noise held over a step, reference, controller torque, plant torque
    qm: Vec<f64>,
    qdm: Vec<f64>,
    nq: Vec<f64>,
    nqd: Vec<f64>,
    q_r: Vec<f64>,
    qd_r: Vec<f64>,
    qdd_r: Vec<f64>,
    tau_c: Vec<f64>,
    tau_p: Vec<f64>,
    dist: Vec<f64>,
    // delayed measurements (delay + 1 samples of q, qd), next slot
    ring: Vec<f64>,
    ring_at: usize,
    // M and C qd + g computed once a stage for both sides (`shared.rs`), when they can be
    shared: Option<SharedTerms>,
}

impl<const N: usize, C: Controller + ?Sized> Loop<'_, N, C> {
    /// the number of joints
    #[inline(always)]
    fn n(&self) -> usize {
        dim::<N>(self.n)
    }

    /// draw the measurement noise for the next sample
    fn draw_noise(&mut self) {
        if self.s.noise_q.is_empty() && self.s.noise_qd.is_empty() {
            return;
        }
        for i in 0..self.n() {
            self.nq[i] = self.s.noise_q.get(i).map_or(0.0, |s| s * self.rng.normal());
            self.nqd[i] = self.s.noise_qd.get(i).map_or(0.0, |s| s * self.rng.normal());
        }
    }

    /// what the sensors give: q + noise (quantised), qd + noise
    fn measure(&mut self, q: &[f64], qd: &[f64]) {
        for i in 0..self.n() {
            let mut x = q[i] + self.nq[i];
            if let Some(&r) = self.s.quantum.get(i) {
                if r > 0.0 {
                    x = (x / r).round() * r;
                }
            }
            self.qm[i] = x;
            self.qdm[i] = qd[i] + self.nqd[i];
        }
    }

    /// tau_c = controller(t, measured state, reference), checked finite and saturated; the
    /// reference rows are read in place when t is on its grid
    fn control(&mut self, t: f64, q: &[f64], qd: &[f64], xc: &[f64], xcdot: &mut [f64]) -> Result<()> {
        let n = self.n();
        let (q_d, qd_d, qdd_d) = self.reference.at(t, &mut self.q_r, &mut self.qd_r, &mut self.qdd_r);
        let terms = self.shared.as_ref().map(|s| (&s.m[..], &s.b0[..]));
        let c = CtrlIn { t, q: &q[..n], qd: &qd[..n], q_d, qd_d, qdd_d, terms };
        self.ctrl.eval(&c, xc, &mut self.tau_c, xcdot)?;
        for i in 0..n {
            let u = self.tau_c[i];
            if !u.is_finite() {
                return Err(Error::OutOfRange { what: format!("controller at t = {t:.6} s"), detail: format!("the torque of joint q{} is {u} (the closed loop diverged or the law is undefined here)", i + 1) });
            }
            if let Some(&m) = self.s.tau_max.get(i) {
                self.tau_c[i] = u.clamp(-m, m);
            }
        }
        Ok(())
    }

    /// the plant's acceleration under the held torque `tau_c`, disturbance and plant friction
    fn plant_qdd(&mut self, t: f64, q: &[f64], qd: &[f64], qdd: &mut [f64]) -> Result<()> {
        if let Some(d) = &self.s.disturbance {
            d.eval(t, &mut self.dist);
        }
        for i in 0..self.n() {
            let mut f = 0.0;
            if let Some(&fv) = self.s.viscous.get(i) {
                f += fv * qd[i];
            }
            if let Some(&fc) = self.s.coulomb.get(i) {
                f += fc * if qd[i] > 0.0 { 1.0 } else if qd[i] < 0.0 { -1.0 } else { 0.0 };
            }
            self.tau_p[i] = self.tau_c[i] + self.dist[i] - f;
        }
        // the shared M and b0 (a singular M falls through to the forward dynamics' error)
        if let Some(sh) = &mut self.shared {
            if sh.plant_qdd::<N>(self.plant, qd, &self.tau_p, self.s.opts.friction, qdd) {
                return Ok(());
            }
        }
        forward_dynamics(self.plant, self.pdata, q, qd, &self.tau_p, &self.s.opts, None, qdd)
            .map_err(|e| Error::OutOfRange { what: format!("plant at t = {t:.6} s"), detail: e.to_string() })
    }

    /// z_dot = (qd, qdd, x_c_dot) at a stage; the controller runs here when continuous
    fn rates(&mut self, t: f64, q: &[f64], qd: &[f64], xc: &[f64], qdd: &mut [f64], xcdot: &mut [f64]) -> Result<()> {
        if self.s.hold == 0 {
            if let Some(sh) = &mut self.shared {
                // sharing the dynamics implies exact sensors: the controller sees the true state
                sh.compute(self.plant, self.pdata, q, qd);
                self.control(t, q, qd, xc, xcdot)?;
            } else {
                self.measure(q, qd);
                self.control_measured(t, xc, xcdot)?;
            }
        }
        self.plant_qdd(t, q, qd, qdd)
    }

    /// `control` on the sensors' reading (qm, qdm)
    fn control_measured(&mut self, t: f64, xc: &[f64], xcdot: &mut [f64]) -> Result<()> {
        let (qm, qdm) = (std::mem::take(&mut self.qm), std::mem::take(&mut self.qdm));
        let r = self.control(t, &qm, &qdm, xc, xcdot);
        (self.qm, self.qdm) = (qm, qdm);
        r
    }

    /// a controller sample at the start of step k (held-torque mode)
    fn sample(&mut self, t: f64, q: &[f64], qd: &[f64], xc: &mut [f64], xcdot: &mut [f64], period: f64) -> Result<()> {
        let n = self.n();
        self.draw_noise();
        self.measure(q, qd);
        // push into the delay line, read the sample `delay` back
        let slots = self.s.delay + 1;
        let at = self.ring_at;
        self.ring[at * 2 * n..at * 2 * n + n].copy_from_slice(&self.qm);
        self.ring[at * 2 * n + n..(at + 1) * 2 * n].copy_from_slice(&self.qdm);
        self.ring_at = (at + 1) % slots;
        // the oldest slot is the next one to be written (the current one when there is no delay)
        let old = self.ring_at;
        self.qm.copy_from_slice(&self.ring[old * 2 * n..old * 2 * n + n]);
        self.qdm.copy_from_slice(&self.ring[old * 2 * n + n..(old + 1) * 2 * n]);
        self.control_measured(t, xc, xcdot)?;
        // the controller's states advance over the sample period (forward Euler)
        for (x, d) in xc.iter_mut().zip(xcdot.iter()) {
            *x += period * d;
        }
        Ok(())
    }
}

/// divergence: a non-finite or runaway state stops the run with the time and joint
fn check_state(t: f64, q: &[f64], qd: &[f64], xc: &[f64], vmax: f64) -> Result<()> {
    for i in 0..q.len() {
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !q[i].is_finite() || !qd[i].is_finite() || !(qd[i].abs() <= vmax) {
            return Err(Error::OutOfRange {
                what: format!("simulation diverged at t = {t:.6} s"),
                detail: format!("joint q{}: q = {:.6e}, qd = {:.6e} (limit |qd| <= {vmax:e}); the closed loop is unstable or dt is too large", i + 1, q[i], qd[i]),
            });
        }
    }
    if let Some(j) = xc.iter().position(|x| !x.is_finite()) {
        return Err(Error::OutOfRange { what: format!("simulation diverged at t = {t:.6} s"), detail: format!("controller state {j} is {}", xc[j]) });
    }
    Ok(())
}

/// Simulate the closed loop from (q0, qd0) and record into `out` (made by `SimOutput::new` for
/// this run). An error names the time and joint when the run diverges; `out` then holds the
/// rows up to that time only.
#[allow(clippy::too_many_arguments)]
pub fn simulate<C: Controller + ?Sized>(plant: &Model, pdata: &mut Data, ctrl: &mut C, reference: &Reference, setup: &SimSetup, q0: &[f64], qd0: &[f64], out: &mut SimOutput) -> Result<()> {
    let n = plant.nv();
    setup.check(n)?;
    if ctrl.nv() != n || reference.n != n {
        return Err(Error::Dimension { what: "controller / reference".into(), expected: format!("{n} joints (the plant)"), got: format!("controller {}, reference {}", ctrl.nv(), reference.n) });
    }
    plant.check_q("q0", q0)?;
    plant.check_q("qd0", qd0)?;
    by_dim!(n, run::<C>(plant, pdata, ctrl, reference, setup, q0, qd0, out))
}

/// `simulate` after its checks, with n = N when N > 0
#[allow(clippy::too_many_arguments)]
fn run<const N: usize, C: Controller + ?Sized>(plant: &Model, pdata: &mut Data, ctrl: &mut C, reference: &Reference, setup: &SimSetup, q0: &[f64], qd0: &[f64], out: &mut SimOutput) -> Result<()> {
    let n = dim::<N>(plant.nv());
    let (ns, td) = (ctrl.n_states(), ctrl.task_dim());
    if out.rows != setup.steps + 1 || out.n != n || out.task_dim != td || out.n_states != ns {
        *out = SimOutput::new(n, setup.steps, td, ns);
    }
    let z = || vec![0.0; n];
    // sharing needs the controller to see the true state: continuous, no noise or quantisation
    let exact = |v: &[f64]| v.iter().all(|x| *x == 0.0);
    let sees_truth = setup.share && setup.hold == 0 && exact(&setup.noise_q) && exact(&setup.noise_qd) && exact(&setup.quantum);
    let shared = if sees_truth { SharedTerms::new(plant, &setup.opts, ctrl.shares_dynamics()) } else { None };
    out.shared = shared.is_some();
    let mut lp = Loop::<N, C> {
        plant, pdata, ctrl, reference, s: setup, n, rng: Rng::new(setup.seed),
        qm: z(), qdm: z(), nq: z(), nqd: z(), q_r: z(), qd_r: z(), qdd_r: z(), tau_c: z(), tau_p: z(), dist: z(),
        ring: vec![0.0; 2 * n * (setup.delay + 1)], ring_at: 0, shared,
    };
    // state, stage rates (4 stages), stage states
    let (mut q, mut qd) = (q0.to_vec(), qd0.to_vec());
    let mut xc = vec![0.0; ns];
    lp.ctrl.init_states(&mut xc);
    let (mut kq, mut kv, mut kx) = (vec![0.0; 4 * n], vec![0.0; 4 * n], vec![0.0; 4 * ns]);
    let (mut zq, mut zv, mut zx) = (z(), z(), vec![0.0; ns]);
    let mut xdot_s = vec![0.0; ns];
    // the delay line starts full of the initial measurement
    if setup.hold > 0 {
        lp.measure(&q, &qd);
        for s in 0..=setup.delay {
            lp.ring[s * 2 * n..s * 2 * n + n].copy_from_slice(&lp.qm);
            lp.ring[s * 2 * n + n..(s + 1) * 2 * n].copy_from_slice(&lp.qdm);
        }
    }
    let h = setup.dt / setup.substeps as f64;
    let period = setup.dt * setup.hold as f64;
    for k in 0..=setup.steps {
        let t = k as f64 * setup.dt;
        // a controller sample (held-torque mode) and the record of row k
        if setup.hold > 0 && k % setup.hold == 0 && k < setup.steps {
            lp.sample(t, &q, &qd, &mut xc, &mut xdot_s, period)?;
        }
        if setup.hold == 0 {
            lp.draw_noise();
        }
        // (the record's rates are the first stage of the next step)
        record_row(&mut lp, out, k, t, &q, &qd, &xc, &mut kv[..n], &mut kx[..ns])?;
        if k == setup.steps {
            break;
        }
        for sub in 0..setup.substeps {
            let t0 = t + sub as f64 * h;
            step(&mut lp, setup.method, t0, h, sub == 0, &mut q, &mut qd, &mut xc, &mut kq, &mut kv, &mut kx, &mut zq, &mut zv, &mut zx)?;
        }
        check_state(t + setup.dt, &q, &qd, &xc, setup.max_velocity)?;
    }
    Ok(())
}

/// row k of the record: state, reference, torque, acceleration, task record, controller states
#[allow(clippy::too_many_arguments)]
fn record_row<const N: usize, C: Controller + ?Sized>(lp: &mut Loop<'_, N, C>, out: &mut SimOutput, k: usize, t: f64, q: &[f64], qd: &[f64], xc: &[f64], qdd: &mut [f64], xcdot: &mut [f64]) -> Result<()> {
    let n = lp.n();
    lp.rates(t, q, qd, xc, qdd, xcdot)?;
    let r = k * n;
    out.t[k] = t;
    out.q[r..][..n].copy_from_slice(&q[..n]);
    out.qd[r..][..n].copy_from_slice(&qd[..n]);
    out.qdd[r..][..n].copy_from_slice(&qdd[..n]);
    out.tau[r..][..n].copy_from_slice(&lp.tau_c[..n]);
    // the reference at t straight into the record (what a continuous controller read; a sampled
    // one read it at its own sample time)
    lp.reference.eval(t, &mut out.q_ref[r..][..n], &mut out.qd_ref[r..][..n], &mut out.qdd_ref[r..][..n]);
    let td = out.task_dim;
    if td > 0 {
        lp.ctrl.task_record(&mut out.task[k * td..(k + 1) * td]);
    }
    let ns = out.n_states;
    out.states[k * ns..(k + 1) * ns].copy_from_slice(xc);
    Ok(())
}

/// one plant step of length h from t0; `have_k1`: kv[..n], kx[..ns] already hold the rates at
/// (t0, q, qd, xc)
#[allow(clippy::too_many_arguments)]
fn step<const N: usize, C: Controller + ?Sized>(lp: &mut Loop<'_, N, C>, method: Method, t0: f64, h: f64, have_k1: bool, q: &mut [f64], qd: &mut [f64], xc: &mut [f64], kq: &mut [f64], kv: &mut [f64], kx: &mut [f64], zq: &mut [f64], zv: &mut [f64], zx: &mut [f64]) -> Result<()> {
    let (n, ns) = (lp.n(), xc.len());
    let cont = lp.s.hold == 0;
    match method {
        Method::Rk4 => {
            // k_i = f(t0 + c_i h, z + a_i h k_{i-1}), c = a = (0, 1/2, 1/2, 1); k_1 at the state
            // itself, usually known from the record
            const C: [f64; 4] = [0.0, 0.5, 0.5, 1.0];
            kq[..n].copy_from_slice(&qd[..n]);
            if !have_k1 {
                lp.rates(t0, q, qd, xc, &mut kv[..n], &mut kx[..ns])?;
            }
            for st in 1..4 {
                let a = C[st] * h;
                for i in 0..n {
                    zq[i] = q[i] + a * kq[(st - 1) * n + i];
                    zv[i] = qd[i] + a * kv[(st - 1) * n + i];
                    kq[st * n + i] = zv[i];
                }
                for j in 0..ns {
                    zx[j] = xc[j] + if cont { a * kx[(st - 1) * ns + j] } else { 0.0 };
                }
                let (kv_s, kx_s) = (&mut kv[st * n..][..n], &mut kx[st * ns..(st + 1) * ns]);
                lp.rates(t0 + C[st] * h, &zq[..n], &zv[..n], zx, kv_s, kx_s)?;
            }
            let w = h / 6.0;
            for i in 0..n {
                q[i] += w * (kq[i] + 2.0 * kq[n + i] + 2.0 * kq[2 * n + i] + kq[3 * n + i]);
                qd[i] += w * (kv[i] + 2.0 * kv[n + i] + 2.0 * kv[2 * n + i] + kv[3 * n + i]);
            }
            if cont {
                for j in 0..ns {
                    xc[j] += w * (kx[j] + 2.0 * kx[ns + j] + 2.0 * kx[2 * ns + j] + kx[3 * ns + j]);
                }
            }
        }
        Method::SemiImplicitEuler | Method::ExplicitEuler => {
            if !have_k1 {
                lp.rates(t0, q, qd, xc, &mut kv[..n], &mut kx[..ns])?;
            }
            for i in 0..n {
                if method == Method::SemiImplicitEuler {
                    qd[i] += h * kv[i];
                    q[i] += h * qd[i];
                } else {
                    q[i] += h * qd[i];
                    qd[i] += h * kv[i];
                }
            }
            if cont {
                for j in 0..ns {
                    xc[j] += h * kx[j];
                }
            }
        }
    }
    Ok(())
}
