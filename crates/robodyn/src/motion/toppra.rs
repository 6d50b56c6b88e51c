//! Time-optimal path parameterisation by reachability analysis (TOPP-RA; Pham & Pham, "A new
//! approach to time-optimal path parameterization based on reachability analysis", IEEE T-RO
//! 34(3), 2018): the path speed x = s_dot^2 and u = s_ddot on a grid s_0 < ... < s_N, with
//! x_{i+1} = x_i + 2 Delta_i u_i (constant u on each interval, eq. 5).
//!
//! Every limit is of the second-order form a(s) u + b(s) x + c(s) in [lo, hi] (eq. 3): joint
//! acceleration qdd = q' u + q'' x; joint torque tau = M q' u + (M q'' + C(q, q') q') x + g(q)
//! [+ Coulomb friction signed by q' (s_dot >= 0)], its coefficients from three RNEA calls per
//! gridpoint; user rows a u + b x + c in [lo, hi] given at the gridpoints; joint velocity
//! q' s_dot in [lo, hi] and the tool's linear speed |J_v q' + (J_w q') x R p| s_dot <= v_max as
//! bounds on x (first-order).
//!
//! Viscous friction F_v q' s_dot = F_v q' sqrt(x) is neither: it enters the torque rows through
//! the tangent of sqrt(x) at a point x0_i per gridpoint, exact at x0_i. The parameterisation is
//! first solved without it (x0 = that solution), then again with the tangents at the last
//! solution until x stops changing (sequential linear programming; at the fixed point every
//! torque row holds exactly at the solution and the optimality conditions are those of the
//! true constraint).
//!
//! 1. backward pass: the controllable sets K_i = [x_lo, x_hi] (Alg. 1, eq. 12), two LPs per stage;
//! 2. forward pass: greedy x_{i+1} = max reachable within K_{i+1} (Alg. 1, line 8);
//! 3. dense check: every interval sampled between its gridpoints with the true dynamics (the
//!    torques of 64 intervals' samples at a time through the batched chain RNEA); where a
//!    limit is exceeded by more than `tol` (relative), the limits at that interval's gridpoints are
//!    tightened by the excess and the parameterisation runs again.
use super::lp2d;
use super::path::CubicPath;
use crate::dynamics::options::{friction, DynOptions};
use crate::dynamics::rnea::inverse_dynamics;
use crate::error::{Error, Result};
use crate::kinematics::jacobian::{compute_jacobian, Frame};
use crate::math::Vec3;
use crate::model::data::Data;
use crate::model::{JointType, Model};
use std::time::Instant;

/// the discretisation of the constraints between gridpoints (Pham & Pham 2018, Sec. VI)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scheme {
    /// the limits at s_i only
    Collocation,
    /// first-order interpolation: the limits at s_i and at s_{i+1} with the same u (tighter)
    Interpolation,
}

/// per-joint lower and upper bounds (n values each, lo < hi)
#[derive(Clone, Debug)]
pub struct Bounds {
    /// lower bounds
    pub lo: Vec<f64>,
    /// upper bounds
    pub hi: Vec<f64>,
}

/// the limits of one parameterisation
#[derive(Clone, Debug, Default)]
pub struct Limits {
    /// joint velocity [rad/s or m/s]; lo <= 0 <= hi
    pub vel: Option<Bounds>,
    /// joint acceleration [rad/s^2 or m/s^2]; lo <= 0 <= hi
    pub acc: Option<Bounds>,
    /// joint torque or force [N m or N]
    pub tau: Option<Bounds>,
    /// the tool's linear speed (needs the robot)
    pub tool_speed: Option<ToolSpeed>,
    /// user constraints of the second-order form, values at the gridpoints
    pub user: Option<UserRows>,
}

/// a limit on the linear speed of a point fixed in the robot's tool frame
#[derive(Clone, Copy, Debug)]
pub struct ToolSpeed {
    /// the largest speed [m/s], > 0
    pub vmax: f64,
    /// the point in the tool frame [m]
    pub point: [f64; 3],
}

/// m user constraints a(s) u + b(s) x + c(s) in [lo(s), hi(s)] at each gridpoint: every array
/// (N+1, m) row-major; an infinite lo or hi drops that side. Between gridpoints (dense check)
/// each value is interpolated linearly.
#[derive(Clone, Debug, Default)]
pub struct UserRows {
    /// constraints per gridpoint
    pub m: usize,
    /// the coefficient of u = s_ddot
    pub a: Vec<f64>,
    /// the coefficient of x = s_dot^2
    pub b: Vec<f64>,
    /// the constant term
    pub c: Vec<f64>,
    /// lower bounds (may be -inf)
    pub lo: Vec<f64>,
    /// upper bounds (may be +inf)
    pub hi: Vec<f64>,
}

/// options of one parameterisation
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// the constraint discretisation
    pub scheme: Scheme,
    /// path speed at the start and the end [1/s]
    pub sd_start: f64,
    /// path speed at the end [1/s]
    pub sd_end: f64,
    /// points checked inside each interval (0: no dense check)
    pub check_points: usize,
    /// the largest number of tightening rounds
    pub max_rounds: usize,
    /// the allowed relative excess of a limit in the dense check
    pub tol: f64,
    /// compute the maximum velocity curve (`Solution::mvc`; one more LP per gridpoint)
    pub mvc: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { scheme: Scheme::Interpolation, sd_start: 0.0, sd_end: 0.0, check_points: 6, max_rounds: 12, tol: 1e-6, mvc: true }
    }
}

/// the result: path speed on the grid and the time at each gridpoint
#[derive(Clone, Debug, Default)]
pub struct Solution {
    /// the grid s_0..s_N
    pub grid: Vec<f64>,
    /// x_i = s_dot_i^2
    pub x: Vec<f64>,
    /// u_i = s_ddot on [s_i, s_{i+1}] (u_N = u_{N-1})
    pub u: Vec<f64>,
    /// the time at each gridpoint [s]
    pub t: Vec<f64>,
    /// the controllable sets K_i = [k_lo_i, k_hi_i] (of the last round)
    pub k_lo: Vec<f64>,
    /// upper ends of the controllable sets
    pub k_hi: Vec<f64>,
    /// the maximum velocity curve: the largest x the limits at s_i allow on their own (empty
    /// unless `Options::mvc`)
    pub mvc: Vec<f64>,
    /// tightening rounds used by the dense check
    pub rounds: usize,
    /// the largest relative limit excess found by the last dense check
    pub worst: f64,
    /// seconds spent in the dynamics (constraint coefficients), the LPs, the dense check
    pub seconds: [f64; 3],
}

impl Solution {
    /// the duration [s]
    pub fn duration(&self) -> f64 {
        *self.t.last().unwrap_or(&0.0)
    }
}

/// the robot part of a torque or tool-speed limit: the model and the options of its dynamics
/// (gravity; `friction` adds Coulomb friction to c(s) and viscous friction exactly, see above)
pub struct Robot<'a> {
    /// the model
    pub model: &'a Model,
    /// its work buffers
    pub data: &'a mut Data,
    /// gravity, friction, armature
    pub opts: DynOptions,
}

/// q, q' and q'' of every joint at every gridpoint, the torque coefficients a, b, c and the
/// viscous slope k = Fv q' (each (N+1, n)), the tool's speed per unit path speed (N+1,)
struct Coeffs {
    n: usize,
    /// 1 / lo, 1 / hi of each joint's velocity limit (2 n; empty without one)
    inv_vel: Vec<f64>,
    q: Vec<f64>,
    dq: Vec<f64>,
    ddq: Vec<f64>,
    ta: Vec<f64>,
    tb: Vec<f64>,
    tc: Vec<f64>,
    kv: Vec<f64>,
    tool: Vec<f64>,
}

/// |J_v q' + (J_w q') x (R p)|: the speed of the tool point per unit path speed (runs FK)
fn tool_rate(model: &Model, data: &mut Data, q: &[f64], dq: &[f64], point: &[f64; 3]) -> f64 {
    compute_jacobian(model, data, q, Frame::Base);
    let (mut v, mut w) = (Vec3::zeros(), Vec3::zeros());
    for (j, &d) in dq.iter().enumerate() {
        v += Vec3::new(data.jac[(0, j)], data.jac[(1, j)], data.jac[(2, j)]) * d;
        w += Vec3::new(data.jac[(3, j)], data.jac[(4, j)], data.jac[(5, j)]) * d;
    }
    let r = data.o_tool.r * Vec3::new(point[0], point[1], point[2]);
    (v + w.cross(&r)).norm()
}

/// a grid of at least `min_points` points that holds every breakpoint of the path, each
/// segment cut into equal intervals no longer than (s_K - s_0) / (min_points - 1)
pub fn auto_grid(path: &CubicPath, min_points: usize) -> Vec<f64> {
    let (s0, s1) = path.domain();
    let h = (s1 - s0) / (min_points.max(2) - 1) as f64;
    let mut g = vec![s0];
    for w in path.breaks.windows(2) {
        let m = ((w[1] - w[0]) / h - 1e-9).ceil().max(1.0) as usize;
        for k in 1..=m {
            g.push(if k == m { w[1] } else { w[0] + (w[1] - w[0]) * k as f64 / m as f64 });
        }
    }
    g
}

fn check_bounds(what: &str, b: &Bounds, n: usize, straddle_zero: bool) -> Result<()> {
    crate::error::check_vector(&format!("{what} lower bounds"), &b.lo, n)?;
    crate::error::check_vector(&format!("{what} upper bounds"), &b.hi, n)?;
    for j in 0..n {
        let bad = if straddle_zero { !(b.lo[j] < 0.0 && b.hi[j] > 0.0) } else { !(b.lo[j] < b.hi[j]) };
        if bad {
            let want = if straddle_zero { "lower < 0 < upper" } else { "lower < upper" };
            return Err(Error::OutOfRange { what: format!("{what} limits"), detail: format!("q{}: expected {want}, got [{}, {}]", j + 1, b.lo[j], b.hi[j]) });
        }
    }
    Ok(())
}

/// the torque coefficients of every gridpoint, rows (N+1, n) of q, q', q'': c = g(q) =
/// RNEA(q, 0, 0), a = M q' = RNEA_0(q, 0, q'), b = M q'' + C(q, q') q' = RNEA_0(q, q', q'')
/// (RNEA_0 without gravity; armature in a and b, friction apart), each one batched RNEA over
/// the whole grid (`rnea_batch::inverse_dynamics_batch`: 4 gridpoints per AVX2 register)
pub(super) fn torque_coeffs(rb: &mut Robot, q: &[f64], dq: &[f64], ddq: &[f64], ta: &mut [f64], tb: &mut [f64], tc: &mut [f64]) {
    use crate::dynamics::rnea_batch::{inverse_dynamics_batch, States};
    let (model, n) = (rb.model, rb.model.nv());
    let weight = DynOptions { friction: false, armature: false, ..rb.opts };
    let inertial = DynOptions { friction: false, gravity: Vec3::zeros(), ..rb.opts };
    inverse_dynamics_batch(model, rb.data, States { q, qd: None, qdd: None }, &weight, tc);
    inverse_dynamics_batch(model, rb.data, States { q, qd: None, qdd: Some((dq, n)) }, &inertial, ta);
    inverse_dynamics_batch(model, rb.data, States { q, qd: Some((dq, n)), qdd: Some((ddq, n)) }, &inertial, tb);
}

/// q, q', q'' and the torque and tool-speed coefficients at every gridpoint
fn fill_coeffs(path: &CubicPath, grid: &[f64], lim: &Limits, robot: Option<&mut Robot>, c: &mut Coeffs) {
    let n = c.n;
    for (i, &s) in grid.iter().enumerate() {
        let r = i * n..(i + 1) * n;
        path.eval(s, &mut c.q[r.clone()], &mut c.dq[r.clone()], &mut c.ddq[r]);
    }
    let Some(rb) = robot else { return };
    if let Some(ts) = &lim.tool_speed {
        for i in 0..grid.len() {
            let r = i * n..(i + 1) * n;
            c.tool[i] = tool_rate(rb.model, rb.data, &c.q[r.clone()], &c.dq[r], &ts.point);
        }
    }
    if lim.tau.is_none() {
        return;
    }
    torque_coeffs(rb, &c.q, &c.dq, &c.ddq, &mut c.ta, &mut c.tb, &mut c.tc);
    for k in 0..c.tc.len() {
        let joint = &rb.model.joints[k % n];
        if rb.opts.friction {
            // Coulomb and offset signed by the direction of motion (s_dot >= 0), viscous apart
            c.tc[k] += friction(joint, c.dq[k]) - joint.viscous * c.dq[k];
            c.kv[k] = joint.viscous * c.dq[k];
        }
    }
}

/// the largest x the velocity and tool-speed limits allow at gridpoint i (tightened by delta)
fn x_vel(lim: &Limits, c: &Coeffs, i: usize, delta: f64) -> f64 {
    let mut x = X_BIG;
    if let Some(ts) = &lim.tool_speed {
        let r = c.tool[i];
        if r > 0.0 {
            let bound = ts.vmax * (1.0 - delta) / r;
            x = x.min(bound * bound);
        }
    }
    if lim.vel.is_none() {
        return x;
    }
    // x <= min_j (v_j / q'_j)^2 = 1 / max_j (q'_j / v_j)^2: one division for all joints
    let mut worst = 0.0f64;
    for j in 0..c.n {
        let d = c.dq[i * c.n + j];
        let r = if d > 0.0 { d * c.inv_vel[2 * j + 1] } else { d * c.inv_vel[2 * j] };
        worst = worst.max(r * r);
    }
    if worst > 0.0 {
        let scale = 1.0 - delta;
        x = x.min(scale * scale / worst);
    }
    x
}

/// an upper bound on x and u where no limit gives one (a finite box keeps the LPs exact)
const X_BIG: f64 = 1e10;
const U_BIG: f64 = 1e10;

/// push the slab lo <= a u + b x <= hi (a zero one only when it cannot hold)
#[inline]
fn push_slab(rows: &mut Vec<lp2d::Slab>, a: f64, b: f64, lo: f64, hi: f64) {
    if a != 0.0 || b != 0.0 || !(lo <= 0.0 && 0.0 <= hi) {
        rows.push(lp2d::slab(a, b, lo, hi));
    }
}

/// the larger finite magnitude of a [lo, hi] pair (1 where both are 0 or infinite): the scale
/// of relative excess and tightening
#[inline]
fn scale_of(lo: f64, hi: f64) -> f64 {
    let f = |v: f64| if v.is_finite() { v.abs() } else { 0.0 };
    let s = f(lo).max(f(hi));
    if s > 0.0 {
        s
    } else {
        1.0
    }
}

/// the rows of gridpoint i, with u standing for u and x for x + 2 `shift` u (shift = 0: the
/// collocation rows; shift = Delta: the rows of s_{i+1} seen from stage i); viscous friction
/// through the tangent of sqrt(x) at `x0` (None: left out)
#[allow(clippy::too_many_arguments)]
fn push_point_rows(rows: &mut Vec<lp2d::Slab>, lim: &Limits, c: &Coeffs, i: usize, shift: f64, delta: f64, x0: Option<f64>) {
    let n = c.n;
    let tight = |lo: f64, hi: f64| {
        if delta == 0.0 {
            return (lo, hi);
        }
        let w = delta * scale_of(lo, hi);
        (lo + w, hi - w)
    };
    if let Some(us) = &lim.user {
        for k in i * us.m..(i + 1) * us.m {
            let (a, b, cc) = (us.a[k], us.b[k], us.c[k]);
            let (lo, hi) = tight(us.lo[k], us.hi[k]);
            if lo.is_finite() || hi.is_finite() {
                push_slab(rows, a + 2.0 * shift * b, b, lo - cc, hi - cc);
            }
        }
    }
    if let Some(acc) = &lim.acc {
        for j in 0..n {
            let (a, b) = (c.dq[i * n + j], c.ddq[i * n + j]);
            let (lo, hi) = tight(acc.lo[j], acc.hi[j]);
            push_slab(rows, a + 2.0 * shift * b, b, lo, hi);
        }
    }
    if let Some(tau) = &lim.tau {
        // viscous k sqrt(x) ~ k (x / (2 r0) + r0 / 2), the tangent at x0 = r0^2 (equal at x0)
        let r0 = x0.map(|x| x.max(1e-12).sqrt());
        for j in 0..n {
            let k = i * n + j;
            let (a, mut b, mut cc, kv) = (c.ta[k], c.tb[k], c.tc[k], c.kv[k]);
            if let Some(r0) = r0 {
                b += kv / (2.0 * r0);
                cc += kv * r0 / 2.0;
            }
            let (lo, hi) = tight(tau.lo[j], tau.hi[j]);
            push_slab(rows, a + 2.0 * shift * b, b, lo - cc, hi - cc);
        }
    }
}

/// work buffers of one parameterisation (sized once, before the per-gridpoint loops)
struct Stage {
    rows: Vec<lp2d::Slab>,
    order: Vec<usize>,
    warm: [[usize; 2]; 2],
}

impl Stage {
    fn with_capacity(m: usize) -> Stage {
        Stage { rows: Vec::with_capacity(m), order: Vec::with_capacity(m), warm: [[usize::MAX; 2]; 2] }
    }

    /// the order of the rows: the two last active for this objective first (warm start)
    fn set_order(&mut self, which: usize) {
        self.order.clear();
        let w = self.warm[which];
        let m = self.rows.len();
        for &k in w.iter().rev() {
            if k < m && !self.order.contains(&k) {
                self.order.push(k);
            }
        }
        for k in 0..m {
            if !w.contains(&k) || k >= m {
                self.order.push(k);
            }
        }
    }
}

/// everything one stage LP reads
#[derive(Clone, Copy)]
struct Problem<'a> {
    lim: &'a Limits,
    c: &'a Coeffs,
    grid: &'a [f64],
    delta: &'a [f64],
    xv: &'a [f64],
    /// the tangent points of the viscous friction (None: without it)
    x0: Option<&'a [f64]>,
    scheme: Scheme,
}

impl Problem<'_> {
    /// the rows of stage i (its own limits, those of s_{i+1} under interpolation, x_{i+1} in
    /// [k_lo, k_hi])
    fn stage_rows(&self, st: &mut Stage, i: usize, k_lo: f64, k_hi: f64) {
        st.rows.clear();
        push_point_rows(&mut st.rows, self.lim, self.c, i, 0.0, self.delta[i], self.x0.map(|x| x[i]));
        let h = self.grid[i + 1] - self.grid[i];
        if self.scheme == Scheme::Interpolation {
            push_point_rows(&mut st.rows, self.lim, self.c, i + 1, h, self.delta[i + 1], self.x0.map(|x| x[i + 1]));
        }
        push_slab(&mut st.rows, 2.0 * h, 1.0, k_lo, k_hi);
    }
}

/// the gridpoint's own limits at rest violated the most: (joint, needed, lo, hi), if any
fn worst_at_rest(lim: &Limits, c: &Coeffs, i: usize) -> Option<(usize, f64, f64, f64)> {
    let tau = lim.tau.as_ref()?;
    let mut best: Option<(usize, f64, f64, f64)> = None;
    let mut excess = 0.0;
    for j in 0..c.n {
        let g = c.tc[i * c.n + j];
        let e = (g - tau.hi[j]).max(tau.lo[j] - g);
        if e > excess {
            excess = e;
            best = Some((j, g, tau.lo[j], tau.hi[j]));
        }
    }
    best
}

fn infeasible(lim: &Limits, c: &Coeffs, robot: Option<&Robot>, grid: &[f64], i: usize) -> Error {
    let s = grid[i];
    let detail = match worst_at_rest(lim, c, i) {
        Some((j, g, lo, hi)) => {
            let unit = match robot.map(|r| r.model.joints[j].jtype) {
                Some(JointType::Prismatic) => "N",
                _ => "N m",
            };
            format!("the path is infeasible at s = {s:.6}: joint q{} needs {g:.6} {unit} to hold the path against gravity (and friction), outside its torque limits [{lo}, {hi}] {unit}", j + 1)
        }
        None => format!("the path is infeasible at s = {s:.6}: no path speed satisfies the limits there (the controllable set is empty)"),
    };
    Error::OutOfRange { what: "time_optimal".into(), detail }
}

/// the controllable sets, backward from K_N = {sd_end^2} (Alg. 1); Err names the first empty set
fn backward(p: &Problem, st: &mut Stage, x_end: f64, k_lo: &mut [f64], k_hi: &mut [f64]) -> std::result::Result<(), usize> {
    let nn = p.grid.len() - 1;
    // the end speed must satisfy the last gridpoint's own limits for some u
    st.rows.clear();
    push_point_rows(&mut st.rows, p.lim, p.c, nn, 0.0, p.delta[nn], p.x0.map(|x| x[nn]));
    if x_end > p.xv[nn] * (1.0 + 1e-9) || lp2d::solve_u(1.0, x_end, &st.rows, -U_BIG, U_BIG).is_none() {
        return Err(nn);
    }
    k_lo[nn] = x_end;
    k_hi[nn] = x_end;
    for i in (0..nn).rev() {
        p.stage_rows(st, i, k_lo[i + 1], k_hi[i + 1]);
        let (lo, hi) = ([-U_BIG, 0.0], [U_BIG, p.xv[i]]);
        // an end of the box that some u makes feasible is the optimum (one 1-D pass instead of
        // the 2-D LP): the top x = xv where the velocity limits bind, the bottom x = 0 nearly
        // always (mostly with u = 0 too: no pass at all)
        k_hi[i] = if hi[1] < X_BIG && lp2d::solve_u(1.0, hi[1], &st.rows, -U_BIG, U_BIG).is_some() {
            hi[1]
        } else {
            st.set_order(0);
            let top = lp2d::solve([0.0, 1.0], &st.rows, &st.order, lo, hi).ok_or(i)?;
            st.warm[0] = top.active;
            top.y[1].max(0.0)
        };
        k_lo[i] = if lp2d::holds_at_rest(&st.rows) || lp2d::solve_u(1.0, 0.0, &st.rows, -U_BIG, U_BIG).is_some() {
            0.0
        } else {
            st.set_order(1);
            let bottom = lp2d::solve([0.0, -1.0], &st.rows, &st.order, lo, hi).ok_or(i)?;
            st.warm[1] = bottom.active;
            bottom.y[1].clamp(0.0, k_hi[i])
        };
    }
    Ok(())
}

/// the greedy forward pass from x_0 (Alg. 1): the largest u keeping x_{i+1} in K_{i+1}
fn forward(p: &Problem, st: &mut Stage, x0: f64, k_lo: &[f64], k_hi: &[f64], x: &mut [f64], u: &mut [f64]) {
    let nn = p.grid.len() - 1;
    x[0] = x0;
    for i in 0..nn {
        let h = p.grid[i + 1] - p.grid[i];
        p.stage_rows(st, i, k_lo[i + 1], k_hi[i + 1]);
        let xi = x[i].clamp(k_lo[i], k_hi[i]);
        // K_i guarantees a feasible u up to rounding; else the bounds of K_{i+1} alone
        let ui = lp2d::solve_u(1.0, xi, &st.rows, -U_BIG, U_BIG).unwrap_or((k_lo[i + 1] - xi) / (2.0 * h));
        u[i] = ui;
        x[i + 1] = (xi + 2.0 * h * ui).clamp(k_lo[i + 1], k_hi[i + 1]).max(0.0);
        u[i] = (x[i + 1] - xi) / (2.0 * h);
        x[i] = xi;
    }
    u[nn] = if nn > 0 { u[nn - 1] } else { 0.0 };
}

/// the maximum velocity curve: at each gridpoint the largest x its own limits allow
fn max_velocity_curve(p: &Problem, st: &mut Stage, mvc: &mut [f64]) {
    for (i, m) in mvc.iter_mut().enumerate() {
        st.rows.clear();
        push_point_rows(&mut st.rows, p.lim, p.c, i, 0.0, 0.0, p.x0.map(|x| x[i]));
        st.set_order(0);
        *m = lp2d::solve([0.0, 1.0], &st.rows, &st.order, [-U_BIG, 0.0], [U_BIG, p.xv[i]]).map_or(0.0, |s| s.y[1]);
    }
}

/// the largest value of a smooth function sampled at equal steps: the vertex of the parabola
/// through the largest sample and its neighbours (the peak between samples, error O(h^3))
fn peak(v: impl Fn(usize) -> f64, m: usize) -> f64 {
    let k = (0..m).fold(0, |b, k| if v(k) > v(b) { k } else { b });
    let c = k.clamp(1, m - 2);
    let (y0, y1, y2) = (v(c - 1), v(c), v(c + 1));
    let curv = y0 - 2.0 * y1 + y2;
    if curv >= 0.0 {
        return v(k);
    }
    let t = (0.5 * (y0 - y2) / curv).clamp(-1.0, 1.0);
    v(k).max(y1 + 0.5 * t * (y2 - y0) + 0.5 * t * t * curv)
}

/// v0 + theta (v1 - v0), exact at the ends; an infinite bound (the loose side) stays infinite
#[inline]
fn lerp(v0: f64, v1: f64, theta: f64) -> f64 {
    if v0 == v1 || theta == 0.0 {
        v0
    } else if theta == 1.0 {
        v1
    } else if v0.is_finite() && v1.is_finite() {
        v0 + theta * (v1 - v0)
    } else if v0.is_finite() {
        v1
    } else {
        v0
    }
}

/// the joint velocity per unit q' that stands for rest (signs Coulomb friction, nothing else)
const AT_REST: f64 = 1e-200;

/// the columns of one dense-check sample: qd, qdd, tau (n each), the tool speed, the user rows
fn check_width(n: usize, lim: &Limits) -> usize {
    3 * n + 1 + lim.user.as_ref().map_or(0, |u| u.m)
}

/// intervals per batch of the dense check: the torques of their samples in one call of the chain
/// kernel (64 intervals x 8 samples = 512 states, whole AVX2 / AVX-512 registers)
const CHECK_CHUNK: usize = 64;

/// work buffers of the dense check, sized once per call for `CHECK_CHUNK` intervals of m + 2
/// samples each (rows = CHECK_CHUNK (m + 2)): q, q', q'', qd, qdd and tau (rows, n) row-major,
/// s_dot (rows,), the relative excess of every limit `vals` (rows, check_width)
pub(super) struct CheckWork {
    m: usize,
    q: Vec<f64>,
    dq: Vec<f64>,
    ddq: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
    vals: Vec<f64>,
}

impl CheckWork {
    /// the buffers of m interior points per interval
    pub(super) fn new(n: usize, lim: &Limits, m: usize) -> CheckWork {
        let rows = CHECK_CHUNK * (m + 2);
        let z = |w: usize| vec![0.0; rows * w];
        CheckWork { m, q: z(n), dq: z(n), ddq: z(n), qd: z(n), qdd: z(n), tau: z(n), vals: z(check_width(n, lim)) }
    }
}

/// the m + 2 samples of interval i (grid[i]..grid[i+1], x = x0 at its start, s_ddot = u) into
/// rows r0.. of `wk`: the path, qd, qdd and every limit's relative excess but the torque's
#[allow(clippy::too_many_arguments)]
fn sample_interval(path: &CubicPath, lim: &Limits, mut robot: Option<&mut Robot>, grid: &[f64], i: usize, x0: f64, u: f64, r0: usize, wk: &mut CheckWork) {
    let n = path.n;
    let m = wk.m;
    let (s0, h) = (grid[i], grid[i + 1] - grid[i]);
    let w = check_width(n, lim);
    for k in 0..m + 2 {
        let r = r0 + k;
        let theta = k as f64 / (m + 1) as f64;
        let ds = h * theta;
        let x = (x0 + 2.0 * u * ds).max(0.0);
        let sd = x.sqrt();
        let rn = r * n..(r + 1) * n;
        let (q, dq, ddq) = (&mut wk.q[rn.clone()], &mut wk.dq[rn.clone()], &mut wk.ddq[rn.clone()]);
        path.eval(s0 + ds, q, dq, ddq);
        let (qd, qdd) = (&mut wk.qd[rn.clone()], &mut wk.qdd[rn]);
        for j in 0..n {
            qd[j] = dq[j] * sd;
            qdd[j] = dq[j] * u + ddq[j] * x;
        }
        let row = &mut wk.vals[r * w..(r + 1) * w];
        row.fill(f64::NEG_INFINITY);
        if let Some(v) = &lim.vel {
            (0..n).for_each(|j| row[j] = rel_excess(qd[j], v.lo[j], v.hi[j]));
        }
        if let Some(a) = &lim.acc {
            (0..n).for_each(|j| row[n + j] = rel_excess(qdd[j], a.lo[j], a.hi[j]));
        }
        if let Some(us) = &lim.user {
            // the rows interpolated linearly between the gridpoints
            for c in 0..us.m {
                let at = |v: &[f64]| lerp(v[i * us.m + c], v[(i + 1) * us.m + c], theta);
                let val = at(&us.a) * u + at(&us.b) * x + at(&us.c);
                row[3 * n + 1 + c] = rel_excess(val, at(&us.lo), at(&us.hi));
            }
        }
        if let (Some(ts), Some(rb)) = (&lim.tool_speed, robot.as_deref_mut()) {
            row[3 * n] = (tool_rate(rb.model, rb.data, q, dq, &ts.point) * sd - ts.vmax) / ts.vmax;
        }
        if sd == 0.0 {
            // at rest (s_dot = 0) Coulomb friction is that of the motion about to start or just
            // ended, signed by q' as in the LP rows: qd a vanishing multiple of q'
            (0..n).for_each(|j| qd[j] = dq[j] * AT_REST);
        }
    }
}

/// the true torques (friction included, as `rb.opts` says) of the first `rows` samples of `wk`:
/// one batched RNEA over the samples (`batched`), else one RNEA per sample (the reference the
/// tests compare with); their relative excess into the torque columns of `wk.vals`
fn sample_torques(rb: &mut Robot, t: &Bounds, lim: &Limits, rows: usize, batched: bool, wk: &mut CheckWork) {
    let model = rb.model;
    let n = model.nv();
    let rn = 0..rows * n;
    if batched {
        use crate::dynamics::rnea_batch::{inverse_dynamics_batch, States};
        let x = States { q: &wk.q[rn.clone()], qd: Some((&wk.qd[rn.clone()], n)), qdd: Some((&wk.qdd[rn.clone()], n)) };
        inverse_dynamics_batch(model, rb.data, x, &rb.opts, &mut wk.tau[rn]);
    } else {
        for r in 0..rows {
            let rn = r * n..(r + 1) * n;
            inverse_dynamics(model, rb.data, &wk.q[rn.clone()], &wk.qd[rn.clone()], &wk.qdd[rn.clone()], &rb.opts, None, &mut wk.tau[rn]);
        }
    }
    let w = check_width(n, lim);
    for r in 0..rows {
        (0..n).for_each(|j| wk.vals[r * w + 2 * n + j] = rel_excess(wk.tau[r * n + j], t.lo[j], t.hi[j]));
    }
}

/// the relative excess of v over [lo, hi] (negative inside)
#[inline]
fn rel_excess(v: f64, lo: f64, hi: f64) -> f64 {
    (v - hi).max(lo - v) / scale_of(lo, hi)
}

/// dense check: the largest relative excess of any limit on every interval i (x_i, u_i of the
/// solution) at m = `wk.m` interior points and both ends (each limit's peak between the points by
/// parabolic interpolation) into `excess` (N,); the samples of `CHECK_CHUNK` intervals at a time,
/// their torques batched (`rnea_batch::inverse_dynamics_batch`) where `batched`
#[allow(clippy::too_many_arguments)]
pub(super) fn dense_check(path: &CubicPath, lim: &Limits, mut robot: Option<&mut Robot>, grid: &[f64], x: &[f64], u: &[f64], batched: bool, wk: &mut CheckWork, excess: &mut [f64]) {
    let n = path.n;
    let per = wk.m + 2;
    let w = check_width(n, lim);
    let nn = grid.len() - 1;
    for i0 in (0..nn).step_by(CHECK_CHUNK) {
        let i1 = (i0 + CHECK_CHUNK).min(nn);
        for i in i0..i1 {
            sample_interval(path, lim, robot.as_deref_mut(), grid, i, x[i], u[i], (i - i0) * per, wk);
        }
        if let (Some(t), Some(rb)) = (&lim.tau, robot.as_deref_mut()) {
            sample_torques(rb, t, lim, (i1 - i0) * per, batched, wk);
        }
        for (r, e) in excess[i0..i1].iter_mut().enumerate() {
            let vals = &wk.vals[r * per * w..(r + 1) * per * w];
            *e = (0..w).filter(|&c| vals[c] > f64::NEG_INFINITY).fold(0.0f64, |acc, c| acc.max(peak(|k| vals[k * w + c], per)));
        }
    }
}

/// the time at each gridpoint: Delta t_i = 2 Delta_i / (s_dot_i + s_dot_{i+1})
fn times(grid: &[f64], x: &[f64], t: &mut [f64]) -> Result<()> {
    t[0] = 0.0;
    for i in 0..grid.len() - 1 {
        let v = x[i].sqrt() + x[i + 1].sqrt();
        if v <= 0.0 {
            return Err(Error::OutOfRange { what: "time_optimal".into(), detail: format!("the path cannot be followed from s = {:.6}: the limits allow no motion there (path speed 0 at both ends of an interval)", grid[i]) });
        }
        t[i + 1] = t[i] + 2.0 * (grid[i + 1] - grid[i]) / v;
    }
    Ok(())
}

/// the limits checked against the path, the grid and the robot
fn check_limits_input(lim: &Limits, n: usize, np: usize, robot: Option<&Robot>) -> Result<()> {
    if let Some(v) = &lim.vel {
        check_bounds("velocity", v, n, true)?;
    }
    if let Some(a) = &lim.acc {
        check_bounds("acceleration", a, n, true)?;
    }
    if let Some(t) = &lim.tau {
        check_bounds("torque", t, n, false)?;
    }
    if let Some(ts) = &lim.tool_speed {
        if !(ts.vmax.is_finite() && ts.vmax > 0.0) {
            return Err(Error::OutOfRange { what: "tool_speed".into(), detail: format!("expected a finite speed > 0 m/s, got {}", ts.vmax) });
        }
        crate::error::check_finite("tool point", &ts.point)?;
    }
    if let Some(us) = &lim.user {
        check_user(us, np)?;
    }
    if lim.tau.is_some() || lim.tool_speed.is_some() {
        match robot {
            None => return Err(Error::OutOfRange { what: "time_optimal".into(), detail: "torque and tool-speed limits need a robot".into() }),
            Some(r) if r.model.nv() != n => return Err(Error::Dimension { what: "time_optimal path".into(), expected: format!("{} joints (the robot's)", r.model.nv()), got: format!("{n} joints") }),
            _ => {}
        }
    }
    Ok(())
}

/// user rows: (np, m) arrays, finite coefficients, lo <= hi (either may be infinite)
fn check_user(us: &UserRows, np: usize) -> Result<()> {
    let want = np * us.m;
    for (name, v) in [("a", &us.a), ("b", &us.b), ("c", &us.c), ("lo", &us.lo), ("hi", &us.hi)] {
        if v.len() != want {
            return Err(Error::Dimension { what: format!("constraint {name}"), expected: format!("{np} gridpoints x {} constraints = {want} values", us.m), got: format!("{} values", v.len()) });
        }
        if ["a", "b", "c"].contains(&name) {
            crate::error::check_finite(&format!("constraint {name}"), v)?;
        } else if let Some(k) = v.iter().position(|x| x.is_nan()) {
            return Err(Error::OutOfRange { what: format!("constraint {name}"), detail: format!("constraint {} at gridpoint {} is NaN", k % us.m + 1, k / us.m + 1) });
        }
    }
    if let Some(k) = (0..want).find(|&k| !(us.lo[k] <= us.hi[k])) {
        return Err(Error::OutOfRange { what: "constraint bounds".into(), detail: format!("constraint {} at gridpoint {}: expected lo <= hi, got [{}, {}]", k % us.m + 1, k / us.m + 1, us.lo[k], us.hi[k]) });
    }
    Ok(())
}

/// the largest number of tangent updates of the viscous friction per round
const MAX_TANGENT_UPDATES: usize = 30;

/// one round: controllable sets and the greedy pass, repeated with the viscous tangents at the
/// last solution until x stops changing (`x0` holds the tangent points, None before the first
/// solution); Err(i): the first empty controllable set
fn solve_round(p: &Problem, st: &mut Stage, opts: &Options, x0: &mut Option<Vec<f64>>, viscous: bool, sol: &mut Solution) -> std::result::Result<(), (usize, bool)> {
    let x_start = opts.sd_start * opts.sd_start;
    for it in 0..MAX_TANGENT_UPDATES {
        let p = &Problem { x0: x0.as_deref(), ..*p };
        if let Err(i) = backward(p, st, opts.sd_end * opts.sd_end, &mut sol.k_lo, &mut sol.k_hi) {
            if it > 0 {
                // a tangent away from the last solution emptied a set: keep the last solution
                return Ok(());
            }
            return Err((i, false));
        }
        if x_start > sol.k_hi[0] * (1.0 + 1e-9) + 1e-12 {
            return Err((0, true));
        }
        forward(p, st, x_start.max(sol.k_lo[0]), &sol.k_lo, &sol.k_hi, &mut sol.x, &mut sol.u);
        if !viscous {
            return Ok(());
        }
        let top = sol.x.iter().fold(0.0f64, |m, &v| m.max(v));
        let change = x0.as_ref().map_or(f64::INFINITY, |old| old.iter().zip(&sol.x).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())));
        *x0 = Some(sol.x.clone());
        if change <= 1e-10 * top.max(1e-12) {
            return Ok(());
        }
    }
    Ok(())
}

/// Time-optimal parameterisation of `path` on `grid` under `lim` (torque and tool-speed limits
/// need `robot`).
///
/// ```
/// use robodyn::motion::{path::CubicPath, toppra::{time_optimal, Bounds, Limits, Options}};
/// // one joint, q = s on [0, 1]: v <= 1, a <= 2 gives the trapezoid of 1.5 s
/// let path = CubicPath::new(vec![0.0, 1.0], vec![0.0, 1.0, 0.0, 0.0], 1).unwrap();
/// let lim = Limits { vel: Some(Bounds { lo: vec![-1.0], hi: vec![1.0] }), acc: Some(Bounds { lo: vec![-2.0], hi: vec![2.0] }), ..Limits::default() };
/// let grid: Vec<f64> = (0..=1000).map(|k| k as f64 / 1000.0).collect();
/// let sol = time_optimal(&path, None, &lim, &grid, &Options::default()).unwrap();
/// assert!((sol.duration() - 1.5).abs() < 2e-3);
/// ```
pub fn time_optimal(path: &CubicPath, robot: Option<&mut Robot>, lim: &Limits, grid: &[f64], opts: &Options) -> Result<Solution> {
    time_optimal_with(path, robot, lim, grid, opts, true)
}

/// `time_optimal` with the dense check's torques batched (`batched`) or one RNEA per sample
pub(super) fn time_optimal_with(path: &CubicPath, mut robot: Option<&mut Robot>, lim: &Limits, grid: &[f64], opts: &Options, batched: bool) -> Result<Solution> {
    let n = path.n;
    check_grid(path, grid)?;
    let np = grid.len();
    check_limits_input(lim, n, np, robot.as_deref())?;
    for (name, v) in [("sd_start", opts.sd_start), ("sd_end", opts.sd_end)] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(Error::OutOfRange { what: name.into(), detail: format!("expected a finite path speed >= 0, got {v}") });
        }
    }
    let t_start = Instant::now();
    // every buffer, sized once
    let z = || vec![0.0; np * n];
    let inv_vel = lim.vel.as_ref().map_or(Vec::new(), |v| (0..2 * n).map(|k| 1.0 / if k % 2 == 0 { v.lo[k / 2] } else { v.hi[k / 2] }).collect());
    let mut c = Coeffs { n, inv_vel, q: z(), dq: z(), ddq: z(), ta: z(), tb: z(), tc: z(), kv: z(), tool: vec![0.0; np] };
    fill_coeffs(path, grid, lim, robot.as_deref_mut(), &mut c);
    let viscous = lim.tau.is_some() && c.kv.iter().any(|&k| k != 0.0);
    let t_dyn = t_start.elapsed().as_secs_f64();
    let mut sol = Solution { grid: grid.to_vec(), x: vec![0.0; np], u: vec![0.0; np], t: vec![0.0; np], k_lo: vec![0.0; np], k_hi: vec![0.0; np], mvc: vec![0.0; np], ..Default::default() };
    let mut delta = vec![0.0; np];
    let mut xv = vec![0.0; np];
    let mut x0: Option<Vec<f64>> = None;
    let per_point = 2 * n + 1 + lim.user.as_ref().map_or(0, |u| u.m);
    let mut st = Stage::with_capacity(2 * per_point + 2);
    let mut wk = CheckWork::new(n, lim, opts.check_points);
    let mut excess = vec![0.0; np - 1];
    let (mut t_lp, mut t_check) = (0.0, 0.0);
    loop {
        let t_a = Instant::now();
        for (i, x) in xv.iter_mut().enumerate() {
            *x = x_vel(lim, &c, i, delta[i]);
        }
        let p = Problem { lim, c: &c, grid, delta: &delta, xv: &xv, x0: None, scheme: opts.scheme };
        match solve_round(&p, &mut st, opts, &mut x0, viscous, &mut sol) {
            Ok(()) => {}
            Err((_, true)) => {
                return Err(Error::OutOfRange { what: "sd_start".into(), detail: format!("the path speed {} at the start is more than the limits allow while staying on the path (largest {:.6})", opts.sd_start, sol.k_hi[0].sqrt()) });
            }
            Err((i, false)) => {
                if i == np - 1 && worst_at_rest(lim, &c, i).is_none() {
                    return Err(Error::OutOfRange { what: "sd_end".into(), detail: format!("the path speed {} at the end breaks the limits there (largest allowed {:.6})", opts.sd_end, xv[i].min(X_BIG).sqrt()) });
                }
                return Err(infeasible(lim, &c, robot.as_deref(), grid, i));
            }
        }
        t_lp += t_a.elapsed().as_secs_f64();
        if opts.check_points == 0 {
            break;
        }
        // dense check: tighten the gridpoints of every interval that exceeds a limit
        let t_b = Instant::now();
        let mut worst = 0.0f64;
        let mut any = false;
        dense_check(path, lim, robot.as_deref_mut(), grid, &sol.x, &sol.u, batched, &mut wk, &mut excess);
        for (i, &e) in excess.iter().enumerate() {
            worst = worst.max(e);
            if e > opts.tol {
                any = true;
                let d = 1.5 * e + 0.1 * opts.tol;
                delta[i] = (delta[i] + d).min(0.5);
                delta[i + 1] = (delta[i + 1] + d).min(0.5);
            }
        }
        sol.worst = worst;
        t_check += t_b.elapsed().as_secs_f64();
        if !any || sol.rounds >= opts.max_rounds {
            break;
        }
        sol.rounds += 1;
    }
    let t_c = Instant::now();
    let p = Problem { lim, c: &c, grid, delta: &delta, xv: &xv, x0: x0.as_deref(), scheme: opts.scheme };
    if opts.mvc {
        max_velocity_curve(&p, &mut st, &mut sol.mvc);
    } else {
        sol.mvc.clear();
    }
    times(grid, &sol.x, &mut sol.t)?;
    sol.seconds = [t_dyn, t_lp, t_check + t_c.elapsed().as_secs_f64()];
    Ok(sol)
}

fn check_grid(path: &CubicPath, grid: &[f64]) -> Result<()> {
    if grid.len() < 2 {
        return Err(Error::Dimension { what: "gridpoints".into(), expected: "at least 2 points".into(), got: format!("{}", grid.len()) });
    }
    crate::error::check_finite("gridpoints", grid)?;
    let (s0, s1) = path.domain();
    let tol = 1e-12 * (s1 - s0).abs().max(1.0);
    if (grid[0] - s0).abs() > tol || (grid[grid.len() - 1] - s1).abs() > tol {
        return Err(Error::OutOfRange { what: "gridpoints".into(), detail: format!("expected a grid from s = {s0} to s = {s1}, got [{}, {}]", grid[0], grid[grid.len() - 1]) });
    }
    if let Some(i) = (0..grid.len() - 1).find(|&i| grid[i + 1] <= grid[i]) {
        return Err(Error::OutOfRange { what: "gridpoints".into(), detail: format!("expected increasing values, got {} after {}", grid[i + 1], grid[i]) });
    }
    Ok(())
}

/// the parameterised path at times `t` (each in [0, duration]): s, s_dot, s_ddot (len(t),) and
/// q, qd, qdd (len(t), n), row-major; on [t_i, t_{i+1}] s = s_i + s_dot_i tau + u_i tau^2 / 2
#[allow(clippy::too_many_arguments)]
pub fn sample(path: &CubicPath, sol: &Solution, t: &[f64], s: &mut [f64], sd: &mut [f64], sdd: &mut [f64], q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
    let n = path.n;
    let nn = sol.t.len() - 1;
    let mut dq = vec![0.0; n];
    let mut ddq = vec![0.0; n];
    for (k, &tk) in t.iter().enumerate() {
        let i = sol.t[1..nn].partition_point(|&ti| ti <= tk);
        let tau = (tk - sol.t[i]).clamp(0.0, sol.t[i + 1] - sol.t[i]);
        let (sd0, u) = (sol.x[i].sqrt(), sol.u[i]);
        let si = (sol.grid[i] + sd0 * tau + 0.5 * u * tau * tau).clamp(sol.grid[i], sol.grid[i + 1]);
        // s_dot from x(s) = x_i + 2 u (s - s_i), exact on the interval
        let x = (sol.x[i] + 2.0 * u * (si - sol.grid[i])).max(0.0);
        s[k] = si;
        sd[k] = x.sqrt();
        sdd[k] = u;
        let r = k * n..(k + 1) * n;
        path.eval(si, &mut q[r.clone()], &mut dq, &mut ddq);
        for j in 0..n {
            qd[k * n + j] = dq[j] * sd[k];
            qdd[k * n + j] = dq[j] * u + ddq[j] * x;
        }
    }
}
