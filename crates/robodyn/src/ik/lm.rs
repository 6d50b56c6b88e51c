//! Numerical inverse kinematics: Levenberg–Marquardt (damped least squares) with adaptive damping.
//!
//! Task error e = [p* - p; log(R* R^T)] in the base frame, weighted by the mask W (6 values),
//! E = 1/2 e^T W e. Each iteration solves (Siciliano et al. 2009 §3.7.1, eq. 3.76; Sugihara 2011,
//! "Solvability-unconcerned inverse kinematics by the Levenberg–Marquardt method")
//!     (J^T W J + lambda I) dq = J^T W e,   lambda = mu E + lambda_min,
//! accepts the step when E decreases (mu halves) and rejects it otherwise (mu grows tenfold).
//! Joint limits are kept by projecting q onto the box after every step; a stalled search restarts
//! from a random configuration inside the limits (deterministic seed). For redundant tasks a
//! secondary objective is projected into the null space of J (Siciliano eq. 3.54):
//!     dq += (I - J^+ J) k (q_near - q)   or   - k grad H_limits.
//!
//! One loop (`lm`) serves every robot: on stack arrays with the fused chain walk for serial chains
//! of up to 8 joints, on the workspace's heap buffers beyond (and for trees); every option is read
//! by that one loop, so both storages give the same iterates (`tests::stack_and_heap_iterates_agree`).
use super::options::{IkOptions, IkResult, IkStatus, LimitMode, NullSpace};
use super::workspace::{random_q, Buffers, Col, IkWorkspace, PoseJacobian, Rng, Stack};
use crate::kinematics::chain::{CPose, Chain};
use crate::math::{log_so3, Mat3, Se3, Vec3};
use crate::model::{Joint, JointType, Model};

const MU_DOWN: f64 = 0.5;
const MU_UP: f64 = 10.0;
const TAU: f64 = 2.0 * std::f64::consts::PI;

/// Levenberg–Marquardt IK of the tool pose `target` from `q0` (n values): stack buffers and the
/// fused chain walk for serial chains up to 8 joints, the workspace's buffers otherwise
pub fn solve(model: &Model, ws: &mut IkWorkspace, target: &Se3, q0: &[f64], opts: &IkOptions) -> IkResult {
    solve_cpu(model, ws, target, q0, opts)
}

/// `solve_dispatch` for `simd::dispatch!` (the lanes and fused multiply-adds are not used: the
/// same operations, bit for bit, in wider registers)
#[inline(always)]
fn solve_k<const W: usize, const F: bool>(model: &Model, ws: &mut IkWorkspace, target: &Se3, q0: &[f64], opts: &IkOptions) -> IkResult {
    solve_dispatch(model, ws, target, q0, opts)
}

crate::simd::dispatch! {
    /// the solver compiled for AVX2 where the CPU has it (4-lane pose columns in one register);
    /// AVX-512 adds nothing to it
    fn solve_cpu(model: &Model, ws: &mut IkWorkspace, target: &Se3, q0: &[f64], opts: &IkOptions) -> IkResult = solve_k, max = crate::simd::Level::Avx2
}

/// the storage by size: a chain of N <= 8 joints on the stack, anything else on the heap
#[inline(always)]
fn solve_dispatch(model: &Model, ws: &mut IkWorkspace, target: &Se3, q0: &[f64], opts: &IkOptions) -> IkResult {
    if model.is_chain {
        match model.nv() {
            1 => return on_stack::<1>(model, target, q0, opts),
            2 => return on_stack::<2>(model, target, q0, opts),
            3 => return on_stack::<3>(model, target, q0, opts),
            4 => return on_stack::<4>(model, target, q0, opts),
            5 => return on_stack::<5>(model, target, q0, opts),
            6 => return on_stack::<6>(model, target, q0, opts),
            7 => return on_stack::<7>(model, target, q0, opts),
            8 => return on_stack::<8>(model, target, q0, opts),
            _ => {}
        }
    }
    let (mut kin, buffers) = ws.split();
    lm(model, &mut kin, buffers, target, q0, opts, &mut |_: &[f64]| {})
}

#[inline(always)]
fn on_stack<const N: usize>(model: &Model, target: &Se3, q0: &[f64], opts: &IkOptions) -> IkResult {
    let mut stack = Stack::<N>::new();
    lm(model, &mut Chain::<N>::new(model), stack.buffers(), target, q0, opts, &mut |_: &[f64]| {})
}

/// what the searches of one solve share
struct Ctx<'a> {
    model: &'a Model,
    target: &'a Se3,
    opts: &'a IkOptions,
    w: [f64; 6],
    w8: [f64; 8],
    limits: LimitMode,
    redundant: bool,
    /// E at the tolerances
    tol_e: f64,
}

/// the best iterate so far (inside the limits where they reject)
struct Best {
    e: f64,
    err: (f64, f64),
}

impl Best {
    #[inline(always)]
    fn offer(&mut self, q_best: &mut [f64], q: &[f64], en: f64, err: (f64, f64)) {
        if en < self.e {
            self.e = en;
            self.err = err;
            q_best.copy_from_slice(q);
        }
    }
}

/// the loop: the first search from q0, then restarts from random configurations until one
/// converges; `trace` sees every iterate (tests)
#[inline(always)]
pub(crate) fn lm<K: PoseJacobian, T: FnMut(&[f64])>(model: &Model, kin: &mut K, mut b: Buffers<'_>, target: &Se3, q0: &[f64], opts: &IkOptions, trace: &mut T) -> IkResult {
    let n = b.q.len();
    b.q.copy_from_slice(&q0[..n]);
    if target.r.iter().chain(target.p.iter()).any(|v| !v.is_finite()) || b.q.iter().any(|v| !v.is_finite()) {
        return IkResult { q: b.q.to_vec(), success: false, iterations: 0, restarts: 0, position_error: f64::NAN, orientation_error: f64::NAN, status: IkStatus::BadInput };
    }
    let limits = if opts.respect_limits { opts.limit_mode } else { LimitMode::Off };
    if limits != LimitMode::Off {
        wrap_into_limits(model, b.q);
        clamp_limits(model, b.q);
    }
    let w = opts.mask;
    let c = Ctx {
        model,
        target,
        opts,
        w,
        w8: [w[0], w[1], w[2], w[3], w[4], w[5], 0.0, 0.0],
        limits,
        redundant: !matches!(opts.null_space, NullSpace::None),
        tol_e: 0.5 * (opts.tol_position.min(opts.tol_orientation)).powi(2),
    };
    let mut rng = Rng::new(opts.seed);
    b.q_best.copy_from_slice(b.q);
    let mut best = Best { e: f64::INFINITY, err: (f64::INFINITY, f64::INFINITY) };
    let mut iterations = 0usize;
    for restart in 0..=opts.max_restarts {
        if restart > 0 {
            random_q(model, &mut rng, b.q);
        }
        if let Some(e) = search(&c, kin, &mut b, &mut best, &mut iterations, trace) {
            let (ep, er) = errors(&e, &w);
            return IkResult { q: b.q.to_vec(), success: true, iterations, restarts: restart, position_error: ep, orientation_error: er, status: IkStatus::Converged };
        }
    }
    IkResult { q: b.q_best.to_vec(), success: false, iterations, restarts: opts.max_restarts, position_error: best.err.0, orientation_error: best.err.1, status: IkStatus::NotConverged }
}

/// one search from b.q: the task error at convergence (b.q the solution), None when it stalls,
/// diverges, hits its iteration limit or converges outside the limits
#[inline(always)]
fn search<K: PoseJacobian, T: FnMut(&[f64])>(c: &Ctx, kin: &mut K, b: &mut Buffers<'_>, best: &mut Best, iterations: &mut usize, trace: &mut T) -> Option<[f64; 6]> {
    let (model, opts, w) = (c.model, c.opts, &c.w);
    let n = b.q.len();
    let x = kin.pose_jacobian(model, b.q, b.jac);
    let mut e = task_error(c.target, &x);
    let mut en = weighted_energy(&e, w);
    let mut mu = opts.mu0;
    let mut window_e = en;
    let mut ns_scale = 1.0;
    // limit_mode Project with free_first: search without limits first, project only when the
    // free solution lies outside them
    let mut lim = if c.limits == LimitMode::Project && opts.free_first { LimitMode::Off } else { c.limits };
    let mut since = 0usize;
    for _ in 0..opts.max_iter {
        trace(b.q);
        let it = since;
        since += 1;
        let err = errors(&e, w);
        let inside = match c.limits {
            LimitMode::Off => true,
            LimitMode::Project => lim == LimitMode::Project || within(model, b.q),
            LimitMode::Reject => within(model, b.q),
        };
        if inside {
            best.offer(b.q_best, b.q, en, err);
        }
        if err.0 <= opts.tol_position && err.1 <= opts.tol_orientation {
            if c.limits == LimitMode::Reject || lim != c.limits {
                // a solution counts only inside the limits (after 2 pi shifts)
                wrap_into_limits(model, b.q);
                if !within(model, b.q) {
                    if lim == c.limits {
                        return None;
                    }
                    // the free solution is outside the limits: clamp it, then project
                    clamp_limits(model, b.q);
                    let x = kin.pose_jacobian(model, b.q, b.jac);
                    e = task_error(c.target, &x);
                    en = weighted_energy(&e, w);
                    (lim, mu, window_e, since) = (c.limits, opts.mu0, en, 0);
                    continue;
                }
                best.offer(b.q_best, b.q, en, err);
            }
            return Some(e);
        }
        // converging outside the limits: give up this search early
        if c.limits == LimitMode::Reject && en < 1e4 * c.tol_e.max(1e-14) {
            b.q_wrap.copy_from_slice(b.q);
            wrap_into_limits(model, b.q_wrap);
            if model.joints.iter().zip(b.q_wrap.iter()).any(|(j, v)| *v < j.q_lower - 1e-3 || *v > j.q_upper + 1e-3) {
                return None;
            }
        }
        // stall: E fell by less than `stall_ratio` over `stall_window` iterations
        if it > 0 && it.is_multiple_of(opts.stall_window.max(1)) {
            if en > (1.0 - opts.stall_ratio) * window_e {
                return None;
            }
            window_e = en;
        }
        if mu > 1e12 {
            return None;
        }
        *iterations += 1;
        normal_equations(&c.w8, b.jac, &e, mu * en + opts.lambda_min, b.a, b.b);
        let project = lim == LimitMode::Project;
        if project {
            hold_at_limits(model, b.q, b.a, b.b, b.held);
        }
        let resolve = project && opts.resolve_clamped;
        if resolve {
            b.a0.copy_from_slice(b.a);
            b.b0.copy_from_slice(b.b);
        }
        if !ldl_solve(b.a, b.b, n) {
            mu *= MU_UP;
            continue;
        }
        b.dq.copy_from_slice(b.b);
        if resolve {
            resolve_clamped(model, b);
        }
        // secondary objective in the null space of the task, fading out as the task converges so
        // that the last iterations are pure Gauss-Newton
        if c.redundant && ns_scale > 1e-3 {
            let fade = en / (en + 1e-8);
            null_space_step(model, b.jac, b.q, w, opts, ns_scale * fade, b.z, b.dq);
        }
        // trust region: scale the step down to the step limit
        let big = b.dq.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let sc = if big > opts.step_limit { opts.step_limit / big } else { 1.0 };
        for i in 0..n {
            b.q_try[i] = b.q[i] + sc * b.dq[i];
        }
        if project {
            wrap_into_limits(model, b.q_try);
            clamp_limits(model, b.q_try);
        }
        let x = kin.pose_jacobian(model, b.q_try, b.jac_try);
        let e_try = task_error(c.target, &x);
        let en_try = weighted_energy(&e_try, w);
        if en_try < en {
            // accept: keep the Jacobian of q_try
            b.q.copy_from_slice(b.q_try);
            std::mem::swap(&mut b.jac, &mut b.jac_try);
            (e, en) = (e_try, en_try);
            mu = (mu * MU_DOWN).max(1e-6);
            ns_scale = 1.0;
        } else {
            // reject: more damping, less secondary motion
            mu *= MU_UP;
            ns_scale *= 0.25;
        }
    }
    None
}

/// the normal equations (J^T W J + lambda I) dq = J^T W e (Siciliano et al. eq. 3.76) into the
/// row-major A (n x n) and b from the Jacobian columns
#[inline(always)]
fn normal_equations(w8: &[f64; 8], jac: &[Col], e: &[f64; 6], lambda: f64, a: &mut [f64], b: &mut [f64]) {
    let n = jac.len();
    let (a, b) = (&mut a[..n * n], &mut b[..n]);
    let mut e8 = [0.0; 8];
    e8[..6].copy_from_slice(e);
    for i in 0..n {
        // column i of W J (in registers)
        let wi: Col = std::array::from_fn(|r| w8[r] * jac[i][r]);
        let mut g = 0.0;
        for r in 0..8 {
            g += wi[r] * e8[r];
        }
        b[i] = g;
        for k in 0..=i {
            let mut h = 0.0;
            for r in 0..8 {
                h += wi[r] * jac[k][r];
            }
            a[i * n + k] = h;
            a[k * n + i] = h;
        }
        a[i * n + i] += lambda;
    }
}

/// projection: a joint at a limit whose descent direction points outward is held there (its row
/// and column of A replaced by the identity's, its step zero)
#[inline(always)]
fn hold_at_limits(model: &Model, q: &[f64], a: &mut [f64], b: &mut [f64], held: &mut [bool]) {
    let n = q.len();
    for (i, j) in model.joints.iter().enumerate().take(n) {
        let at_lo = q[i] <= j.q_lower + 1e-12 && b[i] < 0.0;
        let at_hi = q[i] >= j.q_upper - 1e-12 && b[i] > 0.0;
        held[i] = at_lo || at_hi;
        if held[i] {
            for k in 0..n {
                a[i * n + k] = 0.0;
                a[k * n + i] = 0.0;
            }
            a[i * n + i] = 1.0;
            b[i] = 0.0;
        }
    }
}

/// resolve_clamped: joints the step pushes out of the box are held at their limit and the others
/// re-solved for from the unfactored A0, b0 (an active set within the iteration, rather than a
/// clamped step); at most n passes
#[inline(always)]
fn resolve_clamped(model: &Model, b: &mut Buffers<'_>) {
    let n = b.q.len();
    b.fix.fill(0.0);
    for _pass in 0..n {
        let mut any = false;
        for (i, j) in model.joints.iter().enumerate().take(n) {
            if !b.held[i] {
                if let Some(v) = out_of_box(j, b.q[i] + b.dq[i]) {
                    b.held[i] = true;
                    b.fix[i] = v - b.q[i];
                    any = true;
                }
            }
        }
        if !any {
            break;
        }
        // A dq = b with the held steps fixed: their columns move to the right-hand side
        b.a.copy_from_slice(b.a0);
        b.b.copy_from_slice(b.b0);
        for i in (0..n).filter(|&i| b.held[i]) {
            for k in 0..n {
                if !b.held[k] {
                    b.b[k] -= b.a0[k * n + i] * b.fix[i];
                }
                b.a[i * n + k] = 0.0;
                b.a[k * n + i] = 0.0;
            }
            b.a[i * n + i] = 1.0;
            b.b[i] = b.fix[i];
        }
        if !ldl_solve(b.a, b.b, n) {
            break;
        }
        b.dq.copy_from_slice(b.b);
    }
}

/// solve A x = b in place for a symmetric positive definite n x n A (row-major) by LDL^T: one
/// division per column and no square root on the critical path (Golub & Van Loan §4.1). L goes
/// to the strict lower triangle, 1/D to the diagonal, L D to the strict upper triangle (scratch);
/// false if A is not positive definite
#[inline(always)]
fn ldl_solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    let (a, b) = (&mut a[..n * n], &mut b[..n]);
    for j in 0..n {
        // d_j = a_jj - sum_k L_jk (L D)_jk
        let mut dj = a[j * n + j];
        for k in 0..j {
            dj -= a[k * n + j] * a[j * n + k];
        }
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // also catches NaN
        if !(dj > 0.0) {
            return false;
        }
        let id = 1.0 / dj;
        a[j * n + j] = id;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[k * n + j];
            }
            a[j * n + i] = s;
            a[i * n + j] = s * id;
        }
    }
    // L y = b, D z = y, L^T x = z
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s;
    }
    for i in 0..n {
        b[i] *= a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s;
    }
    true
}

/// z: the gradient step of the secondary objective (toward q_near, or away from the limits);
/// false when there is none
fn secondary_step(model: &Model, opts: &IkOptions, q: &[f64], scale: f64, z: &mut [f64]) -> bool {
    match &opts.null_space {
        NullSpace::None => false,
        NullSpace::Near(qn) => {
            for i in 0..z.len() {
                z[i] = scale * opts.null_gain * (qn[i] - q[i]);
            }
            true
        }
        NullSpace::Limits => {
            // the gradient of Liegeois' H = sum ((q - mid) / range)^2 / 4 (limited joints only)
            z.fill(0.0);
            for (i, j) in model.joints.iter().enumerate().take(z.len()) {
                if j.q_lower.is_finite() && j.q_upper.is_finite() && j.q_upper > j.q_lower {
                    let mid = 0.5 * (j.q_lower + j.q_upper);
                    let range = j.q_upper - j.q_lower;
                    z[i] = -scale * opts.null_gain * (q[i] - mid) / (range * range) * 4.0;
                }
            }
            true
        }
    }
}

/// dq += (I - J^+ J) z with J^+ = J^T (J J^T + eps I)^-1 on the weighted task rows (Siciliano et
/// al. eq. 3.54), z the step of the secondary objective
#[allow(clippy::too_many_arguments)]
fn null_space_step(model: &Model, jac: &[Col], q: &[f64], w: &[f64; 6], opts: &IkOptions, scale: f64, z: &mut [f64], dq: &mut [f64]) {
    let n = q.len();
    if !secondary_step(model, opts, q, scale, z) {
        return;
    }
    // the rows of the task (weighted), J J^T (m x m) + eps I
    let mut rows = [0usize; 6];
    let mut m = 0;
    for r in (0..6).filter(|&r| w[r] != 0.0) {
        rows[m] = r;
        m += 1;
    }
    if m >= n {
        return;
    }
    let mut jj = [0.0; 36];
    for a in 0..m {
        for b in 0..m {
            let s: f64 = jac.iter().map(|c| c[rows[a]] * c[rows[b]]).sum();
            jj[a * m + b] = s + if a == b { 1e-12 } else { 0.0 };
        }
    }
    // y = (J J^T)^-1 J z, then dq += z - J^T y
    let mut y = [0.0; 6];
    for a in 0..m {
        y[a] = jac.iter().zip(z.iter()).map(|(c, zc)| c[rows[a]] * zc).sum();
    }
    if !ldl_solve(&mut jj[..m * m], &mut y[..m], m) {
        return;
    }
    for (c, col) in jac.iter().enumerate() {
        let mut s = z[c];
        for a in 0..m {
            s -= col[rows[a]] * y[a];
        }
        dq[c] += s;
    }
}

/// the task error e = [p* - p; log(R* R^T)] for a tool pose held as columns
#[inline(always)]
fn task_error(target: &Se3, cur: &CPose) -> [f64; 6] {
    // M = R* R^T: row i is sum_k R*[i][k] (column k of R)
    let t = &target.r;
    let c = &cur.c;
    let mut m = Mat3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            m[(i, j)] = t[(i, 0)] * c[0][j] + t[(i, 1)] * c[1][j] + t[(i, 2)] * c[2][j];
        }
    }
    let w = log_rot(&m);
    [target.p.x - cur.p[0], target.p.y - cur.p[1], target.p.z - cur.p[2], w.x, w.y, w.z]
}

/// log(R) of the task error: the angle by atan2 (one libm call, accurate at small angles), a
/// series below 1e-3 rad (no libm call in the last iterations), `log_so3` near pi
#[inline]
fn log_rot(r: &Mat3) -> Vec3 {
    let w = Vec3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]);
    // w = 2 sin(t) k, c2 = 2 cos(t)
    let c2 = r[(0, 0)] + r[(1, 1)] + r[(2, 2)] - 1.0;
    let s2sq = w.norm_squared();
    if c2 > 0.0 && s2sq < 4e-6 {
        // t / sin t = asin(x) / x = 1 + x^2/6 + 3 x^4/40 + O(x^6), x = sin t < 1e-3
        let x2 = 0.25 * s2sq;
        return w * (0.5 * (1.0 + x2 * (1.0 / 6.0 + x2 * 0.075)));
    }
    let s2 = s2sq.sqrt();
    let t = s2.atan2(c2);
    if std::f64::consts::PI - t < 1e-4 {
        return log_so3(r);
    }
    w * (t / s2)
}

/// E = 1/2 e^T W e
#[inline]
fn weighted_energy(e: &[f64; 6], w: &[f64; 6]) -> f64 {
    0.5 * (0..6).map(|k| w[k] * e[k] * e[k]).sum::<f64>()
}

/// the norms of the position and orientation errors over the rows the mask keeps
#[inline]
fn errors(e: &[f64; 6], w: &[f64; 6]) -> (f64, f64) {
    let m = |k: usize| if w[k] != 0.0 { e[k] * e[k] } else { 0.0 };
    ((m(0) + m(1) + m(2)).sqrt(), (m(3) + m(4) + m(5)).sqrt())
}

/// shift revolute joints outside their limits by 2 pi when that brings them inside
#[inline]
fn wrap_into_limits(model: &Model, q: &mut [f64]) {
    for (i, j) in model.joints.iter().enumerate().take(q.len()) {
        if j.jtype == JointType::Revolute {
            if q[i] > j.q_upper && q[i] - TAU >= j.q_lower {
                q[i] -= TAU * ((q[i] - j.q_lower) / TAU).floor().max(1.0);
            } else if q[i] < j.q_lower && q[i] + TAU <= j.q_upper {
                q[i] += TAU * ((j.q_upper - q[i]) / TAU).floor().max(1.0);
            }
        }
    }
}

/// q inside the box of the joint limits
#[inline]
fn within(model: &Model, q: &[f64]) -> bool {
    model.joints.iter().zip(q).all(|(j, v)| *v >= j.q_lower && *v <= j.q_upper)
}

/// the limit a joint value is clamped to when it leaves the box (and no 2 pi shift brings it back)
#[inline]
fn out_of_box(j: &Joint, v: f64) -> Option<f64> {
    let revolute = j.jtype == JointType::Revolute;
    if v > j.q_upper {
        (!(revolute && v - TAU >= j.q_lower)).then_some(j.q_upper)
    } else if v < j.q_lower {
        (!(revolute && v + TAU <= j.q_upper)).then_some(j.q_lower)
    } else {
        None
    }
}

/// project q onto the joint limits
#[inline]
fn clamp_limits(model: &Model, q: &mut [f64]) {
    for (qi, j) in q.iter_mut().zip(&model.joints) {
        if *qi < j.q_lower {
            *qi = j.q_lower;
        } else if *qi > j.q_upper {
            *qi = j.q_upper;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::fk::tool_pose;
    use crate::model::dh::{model_from_dh, Convention, DhLink};

    /// the iterates of one solve and its result
    fn traced<K: PoseJacobian>(model: &Model, kin: &mut K, b: Buffers<'_>, t: &Se3, q0: &[f64], opts: &IkOptions) -> (Vec<Vec<f64>>, IkResult) {
        let mut iterates = vec![];
        let r = lm(model, kin, b, t, q0, opts, &mut |q: &[f64]| iterates.push(q.to_vec()));
        (iterates, r)
    }

    /// every option of the loop, one at a time
    fn option_grid(n: usize) -> Vec<IkOptions> {
        let d = IkOptions { max_restarts: 5, ..Default::default() };
        vec![
            d.clone(),
            IkOptions { limit_mode: LimitMode::Off, ..d.clone() },
            IkOptions { limit_mode: LimitMode::Project, ..d.clone() },
            IkOptions { limit_mode: LimitMode::Project, resolve_clamped: false, ..d.clone() },
            IkOptions { limit_mode: LimitMode::Project, free_first: true, ..d.clone() },
            IkOptions { respect_limits: false, ..d.clone() },
            IkOptions { mask: [1.0, 1.0, 1.0, 0.0, 0.0, 0.0], ..d.clone() },
            IkOptions { null_space: NullSpace::Near(vec![0.2; n]), null_gain: 0.5, mask: [1.0, 1.0, 1.0, 0.0, 0.0, 0.0], ..d.clone() },
            IkOptions { null_space: NullSpace::Limits, mask: [1.0, 1.0, 1.0, 0.0, 0.0, 1.0], ..d.clone() },
            IkOptions { stall_window: 2, stall_ratio: 0.9, ..d.clone() },
            IkOptions { step_limit: 0.05, mu0: 1.0, lambda_min: 1e-6, max_iter: 30, ..d.clone() },
            IkOptions { tol_position: 1e-4, tol_orientation: 1e-3, seed: 9, ..d.clone() },
        ]
    }

    /// a chain of n revolute joints with limits +-2.5 rad (modified DH, random geometry)
    fn random_chain(n: usize, seed: u64) -> Model {
        let mut rng = Rng::new(seed);
        let h = std::f64::consts::FRAC_PI_2;
        let links: Vec<DhLink> = (0..n)
            .map(|_| {
                let alpha = [0.0, h, -h][(2.999 * rng.uniform()) as usize];
                let mut l = DhLink::revolute(0.05 + 0.25 * rng.uniform(), alpha, 0.3 * rng.uniform() - 0.1, 0.0);
                (l.q_lower, l.q_upper) = (-2.5, 2.5);
                l
            })
            .collect();
        model_from_dh("chain", &links, Convention::Modified, Se3::identity(), Se3::trans(0.0, 0.0, 0.05)).unwrap()
    }

    /// solve `count` random targets under every option on the stack and on the heap, with the
    /// pose/Jacobian evaluator `kin`: the iterates must agree bit for bit
    fn storages_agree<const N: usize, K: PoseJacobian>(model: &Model, kin: &mut K, count: usize) -> (usize, usize) {
        let mut ws = IkWorkspace::new(model);
        let mut rng = Rng::new(5);
        let (mut steps, mut solved) = (0, 0);
        for opts in option_grid(N) {
            for _ in 0..count {
                let (mut q, mut q0) = ([0.0; N], [0.0; N]);
                random_q(model, &mut rng, &mut q);
                random_q(model, &mut rng, &mut q0);
                let t = tool_pose(model, &mut ws.data, &q);
                let mut stack = Stack::<N>::new();
                let (on_stack, r1) = traced(model, kin, stack.buffers(), &t, &q0, &opts);
                let mut heap = super::super::workspace::Heap::new(N);
                let (on_heap, r2) = traced(model, kin, heap.buffers(), &t, &q0, &opts);
                assert_eq!(on_stack, on_heap, "{opts:?}");
                assert_eq!((r1.q, r1.iterations, r1.restarts, r1.success), (r2.q, r2.iterations, r2.restarts, r2.success));
                assert_eq!((r1.position_error.to_bits(), r1.orientation_error.to_bits()), (r2.position_error.to_bits(), r2.orientation_error.to_bits()));
                steps += on_stack.len();
                solved += r1.success as usize;
            }
        }
        (steps, solved)
    }

    #[test]
    fn stack_and_heap_iterates_agree() {
        // the Puma (6R) with the chain walk and with the general walk, a 9R chain (beyond the
        // stack sizes `solve` uses) with the general walk
        let mut links = crate::tests::kinematics::puma_links();
        for l in links.iter_mut() {
            (l.q_lower, l.q_upper) = (-2.0, 2.0);
        }
        let puma = model_from_dh("puma", &links, Convention::Standard, Se3::identity(), Se3::trans(0.0, 0.0, 0.1)).unwrap();
        let grid = option_grid(6).len();
        let (steps, solved) = storages_agree::<6, _>(&puma, &mut Chain::<6>::new(&puma), 4);
        assert!(steps > 40 * grid && solved >= 2 * grid, "{steps} iterates, {solved} solved");
        let mut ws = IkWorkspace::new(&puma);
        let (steps, solved) = storages_agree::<6, _>(&puma, &mut ws.split().0, 2);
        assert!(steps > 20 * grid && solved >= grid, "{steps} iterates, {solved} solved");
        let chain9 = random_chain(9, 3);
        let mut ws = IkWorkspace::new(&chain9);
        let (steps, solved) = storages_agree::<9, _>(&chain9, &mut ws.split().0, 2);
        assert!(steps > 20 * grid && solved >= grid, "{steps} iterates, {solved} solved");
    }

    #[test]
    fn solve_takes_the_stack_loop() {
        // `solve` (AVX2 build where available) gives what the stack loop gives
        let model = random_chain(7, 8);
        let mut ws = IkWorkspace::new(&model);
        let mut rng = Rng::new(2);
        for opts in option_grid(7) {
            let (mut q, mut q0) = ([0.0; 7], [0.0; 7]);
            random_q(&model, &mut rng, &mut q);
            random_q(&model, &mut rng, &mut q0);
            let t = tool_pose(&model, &mut ws.data, &q);
            let r1 = solve(&model, &mut ws, &t, &q0, &opts);
            let mut stack = Stack::<7>::new();
            let (_, r2) = traced(&model, &mut Chain::<7>::new(&model), stack.buffers(), &t, &q0, &opts);
            assert_eq!((r1.q, r1.iterations, r1.restarts), (r2.q, r2.iterations, r2.restarts));
        }
    }

    #[test]
    fn chain_and_general_walks_agree() {
        // the two pose/Jacobian evaluators: the same pose and columns to 1e-12
        let model = random_chain(8, 4);
        let mut ws = IkWorkspace::new(&model);
        let mut rng = Rng::new(3);
        let mut ch = Chain::<8>::new(&model);
        for _ in 0..50 {
            let mut q = [0.0; 8];
            random_q(&model, &mut rng, &mut q);
            let (mut c1, mut c2) = ([[0.0; 8]; 8], [[0.0; 8]; 8]);
            let x1 = ch.pose_jacobian(&model, &q, &mut c1);
            let x2 = ws.split().0.pose_jacobian(&model, &q, &mut c2);
            assert!((x1.to_se3().p - x2.to_se3().p).norm() < 1e-12 && (x1.to_se3().r - x2.to_se3().r).norm() < 1e-12);
            for (a, b) in c1.iter().zip(&c2) {
                assert!(a.iter().zip(b).all(|(u, v)| (u - v).abs() < 1e-12), "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn puma_round_trip() {
        let mut links = crate::tests::kinematics::puma_links();
        for l in links.iter_mut() {
            l.q_lower = -2.7;
            l.q_upper = 2.7;
        }
        let model = model_from_dh("puma", &links, Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
        let mut ws = IkWorkspace::new(&model);
        let mut rng = Rng::new(7);
        let mut ok = 0;
        for k in 0..200 {
            let mut q = vec![0.0; 6];
            random_q(&model, &mut rng, &mut q);
            let t = tool_pose(&model, &mut ws.data, &q);
            let mut q0 = vec![0.0; 6];
            random_q(&model, &mut rng, &mut q0);
            let r = solve(&model, &mut ws, &t, &q0, &IkOptions { seed: k, ..Default::default() });
            if r.success {
                ok += 1;
                let f = tool_pose(&model, &mut ws.data, &r.q);
                assert!((f.p - t.p).norm() < 1e-7);
                assert!(r.q.iter().all(|v| v.abs() <= 2.7));
            }
        }
        assert!(ok >= 198, "{ok}");
    }

    /// tuning harness: cargo test --release -p robodyn ik::lm::tests::tune -- --ignored --nocapture
    #[test]
    #[ignore]
    fn tune() {
        let d = std::f64::consts::PI / 180.0;
        let lim = [(-160.0, 160.0), (-45.0, 225.0), (-225.0, 45.0), (-110.0, 170.0), (-100.0, 100.0), (-266.0, 266.0)];
        let mut links = crate::tests::kinematics::puma_links();
        for (l, (a, b)) in links.iter_mut().zip(lim) {
            l.q_lower = a * d;
            l.q_upper = b * d;
        }
        let model = model_from_dh("puma", &links, Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
        let mut ws = IkWorkspace::new(&model);
        let mut rng = Rng::new(7);
        let (mut ok, mut its, mut rs) = (0, 0, 0);
        let t0 = std::time::Instant::now();
        let nn = 2000;
        for k in 0..nn {
            let mut q = vec![0.0; 6];
            random_q(&model, &mut rng, &mut q);
            let t = tool_pose(&model, &mut ws.data, &q);
            let mut q0 = vec![0.0; 6];
            random_q(&model, &mut rng, &mut q0);
            let mode = match std::env::var("IK_MODE").as_deref() { Ok("project") => LimitMode::Project, Ok("off") => LimitMode::Off, _ => LimitMode::Reject };
            let r = solve(&model, &mut ws, &t, &q0, &IkOptions { seed: k, limit_mode: mode, mu0: std::env::var("IK_MU0").ok().and_then(|v| v.parse().ok()).unwrap_or(1.0), ..Default::default() });
            ok += r.success as usize;
            its += r.iterations;
            rs += r.restarts;
        }
        println!("success {} mean it {} mean restarts {} us {}", ok as f64 / nn as f64, its as f64 / nn as f64, rs as f64 / nn as f64, t0.elapsed().as_secs_f64() * 1e6 / nn as f64);
    }

    #[test]
    fn unreachable_fails() {
        let links = [DhLink::revolute(1.0, 0.0, 0.0, 0.0), DhLink::revolute(1.0, 0.0, 0.0, 0.0)];
        let model = model_from_dh("2r", &links, Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
        let mut ws = IkWorkspace::new(&model);
        let t = Se3::trans(3.0, 0.0, 0.0);
        let r = solve(&model, &mut ws, &t, &[0.1, 0.1], &IkOptions { mask: [1.0, 1.0, 0.0, 0.0, 0.0, 0.0], max_restarts: 5, ..Default::default() });
        assert!(!r.success);
        assert!((r.position_error - 1.0).abs() < 1e-3);
    }
}
