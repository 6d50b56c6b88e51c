//! Analytical derivatives of inverse dynamics (RNEA) and forward dynamics, by the recursive
//! algorithm of Carpentier & Mansard (2018), "Analytical derivatives of rigid body dynamics
//! algorithms" (RSS), in the world frame as Pinocchio's `computeRNEADerivatives`.
//!
//! World-frame quantities of body i (motion vectors at the world origin): the joint column
//! J_i = (z_i, p_i x z_i) (revolute) or (0, z_i) (prismatic), v_i = v_p + J_i qd_i,
//! a_i = a_p + J_i qdd_i + (v_i x J_i) qd_i with a_root = -g (gravity as a base acceleration), and
//! the body force f_i = Y_i a_i + v_i x* Y_i v_i. When q_j moves, the subtree of j is carried
//! rigidly by J_j, plus the corrections (shared by the whole subtree)
//!   dV/dq_j = v_p x J_j,   dA/dq_j = a_p x J_j + v_p x dV/dq_j,   dA/dqd_j = v_j x J_j + dV/dq_j,
//! and the rigid transport cancels in tau_i = J_i^T F_i (F_i: the subtree's composite force), so
//!   dtau_i/dq_j  = J_i^T (Yc_i dA/dq_j  + dYc_i dV/dq_j)    j ancestor of i (or i),
//!   dtau_i/dq_j  = J_i^T (Yc_j dA/dq_j  + dYc_j dV/dq_j + J_j x* F_j)   j descendant of i,
//!   dtau_i/dqd_j = J_i^T (Yc_{max(i,j)} dA/dqd_j + dYc_{max(i,j)} J_j),
//! with Yc the composite world inertia and dYc m = sum_k v_k x* Y_k m - Y_k (v_k x m) + m x* h_k
//! (h_k = Y_k v_k) its rate (Carpentier & Mansard eq. 21-28). Forward dynamics follows from
//! M qdd = tau - b: dqdd/dq = -M^-1 dtau/dq, dqdd/dqd = -M^-1 dtau/dqd, dqdd/dtau = M^-1 at qdd = FD.
use crate::dynamics::rnea::bias_torques;
use crate::dynamics::minv::mass_matrix_inverse;
use crate::error::Result;
use crate::kinematics::fk::body_poses;
use crate::math::{skew, Mat3, Vec3};
use crate::model::data::Data;
use crate::model::{JointType, Model};
use crate::spatial::{cross, mtv, mv, Force, Motion, RbInertia};
use crate::dynamics::options::DynOptions;

/// a 6x6 map motion -> force in 3x3 blocks with a zero lower-right block,
/// f = [a b; c 0] m (m = [w; v], f = [n; f]): the form of an inertia rate
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Block6 {
    pub(crate) a: Mat3,
    pub(crate) b: Mat3,
    pub(crate) c: Mat3,
}

impl Block6 {
    #[inline(always)]
    fn mul(&self, m: &Motion) -> Force {
        Force { n: mv(&self.a, &m.w) + mv(&self.b, &m.v), f: mv(&self.c, &m.w) }
    }
    /// the row vector j^T this, as a force r with r . m = j . (this m)
    #[inline(always)]
    fn tr_mul(&self, j: &Motion) -> Force {
        Force { n: mtv(&self.a, &j.w) + mtv(&self.c, &j.v), f: mtv(&self.b, &j.w) }
    }
    #[inline(always)]
    fn add_assign(&mut self, o: &Block6) {
        self.a += o.a;
        self.b += o.b;
        self.c += o.c;
    }
}

/// [a][b] + [b][a] = a b^T + b a^T - 2 (a.b) 1
#[inline(always)]
fn skew_sym_product(a: &Vec3, b: &Vec3) -> Mat3 {
    a * b.transpose() + b * a.transpose() - Mat3::identity() * (2.0 * a.dot(b))
}

/// the rate of a world inertia Y = [I S; S^T m] (S = [s], s = m c) carried by the velocity
/// v = (w, v), plus the momentum term (Carpentier & Mansard eq. 25):
/// dY m = v x* (Y m) - Y (v x m) + m x* h, h = Y v = (h_n, h_f). In blocks, with
/// [w] I - I [w] = X + X^T (X = [w] I), [w][s] - [s][w] = [w x s] and S^T = -S:
/// a = X + X^T - ([v][s] + [s][v]) - [h_n], b = [w x s] + m [v] - [h_f], c = -[w x s] - m [v] - [h_f]
#[inline(always)]
fn inertia_rate(y: &RbInertia, v: &Motion, h: &Force) -> Block6 {
    // X = [w] I, column by column: w x I_col
    let i = &y.i;
    let x = Mat3::from_columns(&[cross(&v.w, &i.column(0).into_owned()), cross(&v.w, &i.column(1).into_owned()), cross(&v.w, &i.column(2).into_owned())]);
    let ws = skew(&cross(&v.w, &y.h));
    let mv_ = skew(&v.v) * y.m;
    let hf = skew(&h.f);
    Block6 { a: x + x.transpose() - skew_sym_product(&v.v, &y.h) - skew(&h.n), b: ws + mv_ - hf, c: -ws - mv_ - hf }
}

/// work buffers of the derivative algorithms (one per model, reused)
#[derive(Clone, Debug)]
pub struct DerivWork {
    /// world joint columns J_i and the corrections dV/dq, dA/dq, dA/dqd per joint (n)
    pub(crate) j: Vec<Motion>,
    pub(crate) dv_dq: Vec<Motion>,
    pub(crate) da_dq: Vec<Motion>,
    pub(crate) da_dv: Vec<Motion>,
    /// world velocity and acceleration (gravity included) of each body (n)
    pub(crate) v: Vec<Motion>,
    pub(crate) a: Vec<Motion>,
    /// composite world inertias, their rates and composite forces (n)
    pub(crate) yc: Vec<RbInertia>,
    pub(crate) dyc: Vec<Block6>,
    pub(crate) fc: Vec<Force>,
    /// dF/dq_j and dF/dqd_j of the subtree of j (n)
    pub(crate) df_dq: Vec<Force>,
    pub(crate) df_dv: Vec<Force>,
    /// joint accelerations of forward dynamics and a row-major n x n scratch
    pub(crate) qdd: Vec<f64>,
    pub(crate) tmp: Vec<f64>,
}

impl DerivWork {
    /// the buffers for `model`
    pub fn new(model: &Model) -> DerivWork {
        let n = model.nv();
        let z = vec![Motion::zero(); n];
        DerivWork {
            j: z.clone(),
            dv_dq: z.clone(),
            da_dq: z.clone(),
            da_dv: z.clone(),
            v: z.clone(),
            a: z,
            yc: vec![RbInertia::zero(); n],
            dyc: vec![Block6::default(); n],
            fc: vec![Force::zero(); n],
            df_dq: vec![Force::zero(); n],
            df_dv: vec![Force::zero(); n],
            qdd: vec![0.0; n],
            tmp: vec![0.0; n * n],
        }
    }
}

#[inline(always)]
/// forward pass: world columns, velocities, accelerations and the corrections dV/dq, dA/dq, dA/dqd
fn forward_pass(model: &Model, data: &mut Data, w: &mut DerivWork, q: &[f64], qd: &[f64], qdd: &[f64], g: &Vec3) {
    // world body poses only (the chain walk on 6- and 7-joint chains)
    body_poses(model, data, q);
    let a_root = Motion { w: Vec3::zeros(), v: -g };
    for (i, jt) in model.joints.iter().enumerate() {
        let x = &data.kinematics.o_mi[i];
        let z = x.r * jt.axis;
        // the joint column at the world origin
        let ji = match jt.jtype {
            JointType::Revolute => Motion { w: z, v: x.p.cross(&z) },
            JointType::Prismatic => Motion { w: Vec3::zeros(), v: z },
        };
        let (vp, ap) = match jt.parent {
            Some(p) => (w.v[p], w.a[p]),
            None => (Motion::zero(), a_root),
        };
        let vi = vp.add(&ji.scale(qd[i]));
        let dj = vi.cross_motion(&ji);
        w.a[i] = ap.add(&ji.scale(qdd[i])).add(&dj.scale(qd[i]));
        w.v[i] = vi;
        // corrections shared by the subtree of i
        let dvq = vp.cross_motion(&ji);
        w.dv_dq[i] = dvq;
        w.da_dq[i] = ap.cross_motion(&ji).add(&vp.cross_motion(&dvq));
        w.da_dv[i] = dj.add(&dvq);
        w.j[i] = ji;
        // world inertia, its rate and the body force f = Y a + v x* Y v
        let y = model.derived.body_inertia[i].to_parent(x);
        let h = y.mul(&vi);
        w.dyc[i] = inertia_rate(&y, &vi, &h);
        w.fc[i] = y.mul(&w.a[i]).add(&vi.cross_force(&h));
        w.yc[i] = y;
    }
}

#[inline(always)]
/// backward pass: composites, then row i and column i of dtau/dq and dtau/dqd (row-major n x n);
/// `tau` (optional) receives the torques of the rigid bodies
fn backward_pass(model: &Model, w: &mut DerivWork, dq: &mut [f64], dv: &mut [f64], mut tau: Option<&mut [f64]>) {
    let n = model.nv();
    dq.fill(0.0);
    dv.fill(0.0);
    for i in (0..n).rev() {
        let ji = w.j[i];
        // dF/dq_i and dF/dqd_i of the whole subtree of i
        w.df_dq[i] = w.yc[i].mul(&w.da_dq[i]).add(&w.dyc[i].mul(&w.dv_dq[i])).add(&ji.cross_force(&w.fc[i]));
        w.df_dv[i] = w.yc[i].mul(&w.da_dv[i]).add(&w.dyc[i].mul(&ji));
        // u = Yc_i J_i and r = dYc_i^T J_i: row i against the ancestors' corrections
        let u = w.yc[i].mul(&ji);
        let r = w.dyc[i].tr_mul(&ji);
        let supp = &model.support[i];
        for &k in &supp[..supp.len() - 1] {
            // k ancestor of i: row i, column k
            dq[i * n + k] = w.da_dq[k].dot(&u) + w.dv_dq[k].dot(&r);
            dv[i * n + k] = w.da_dv[k].dot(&u) + w.j[k].dot(&r);
            // column i, row k (k ancestor of i, i its descendant)
            dq[k * n + i] = w.j[k].dot(&w.df_dq[i]);
            dv[k * n + i] = w.j[k].dot(&w.df_dv[i]);
        }
        dq[i * n + i] = ji.dot(&w.df_dq[i]);
        dv[i * n + i] = ji.dot(&w.df_dv[i]);
        if let Some(t) = tau.as_deref_mut() {
            t[i] = ji.dot(&w.fc[i]);
        }
        // composites into the parent
        if let Some(p) = model.joints[i].parent {
            let (yc, dyc, fc) = (w.yc[i], w.dyc[i], w.fc[i]);
            w.yc[p].add_assign(&yc);
            w.dyc[p].add_assign(&dyc);
            w.fc[p] = w.fc[p].add(&fc);
        }
    }
}

/// Partial derivatives of inverse dynamics, dtau/dq and dtau/dqd (row-major n x n each), at
/// (q, qd, qdd), with the gravity and friction of `opts` (viscous friction adds F_v to dtau/dqd;
/// Coulomb friction is constant away from qd = 0). dtau/dqdd is M(q) (`crba::mass_matrix`).
/// `tau` (optional): the rigid-body torques, as a by-product.
///
/// ```
/// use robodyn::{model::dh::{DhLink, Convention, model_from_dh}, Data, math::{Se3, Vec3}};
/// use robodyn::dynamics::derivatives::{rnea_derivatives, DerivWork};
/// use robodyn::dynamics::options::DynOptions;
/// let mut l = DhLink::revolute(1.0, 0.0, 0.0, 0.0);
/// l.mass = 2.0; l.com = Vec3::new(-0.5, 0.0, 0.0);
/// let model = model_from_dh("1R", &[l], Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
/// let (mut data, mut work) = (Data::new(&model), DerivWork::new(&model));
/// let mut opts = DynOptions::rigid(&model);
/// opts.gravity = Vec3::new(0.0, -9.81, 0.0);
/// let (mut dq, mut dv) = ([0.0], [0.0]);
/// rnea_derivatives(&model, &mut data, &mut work, &[0.0], &[0.0], &[0.0], &opts, &mut dq, &mut dv, None);
/// // tau = m g (l/2) cos q: dtau/dq = -m g (l/2) sin q = 0 at q = 0
/// assert!(dq[0].abs() < 1e-12 && dv[0].abs() < 1e-12);
/// ```
#[allow(clippy::too_many_arguments)]
pub fn rnea_derivatives(model: &Model, data: &mut Data, w: &mut DerivWork, q: &[f64], qd: &[f64], qdd: &[f64], opts: &DynOptions, dq: &mut [f64], dv: &mut [f64], tau: Option<&mut [f64]>) {
    rnea_derivatives_impl(model, data, w, q, qd, qdd, opts, dq, dv, tau)
}

crate::simd::dispatch! {
    /// `rnea_derivatives_body` compiled for AVX2 + FMA where the CPU has them
    fn rnea_derivatives_impl(model: &Model, data: &mut Data, w: &mut DerivWork, q: &[f64], qd: &[f64], qdd: &[f64], opts: &DynOptions, dq: &mut [f64], dv: &mut [f64], tau: Option<&mut [f64]>) = rnea_derivatives_body, max = crate::simd::Level::Avx2
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn rnea_derivatives_body<const W: usize, const F: bool>(model: &Model, data: &mut Data, w: &mut DerivWork, q: &[f64], qd: &[f64], qdd: &[f64], opts: &DynOptions, dq: &mut [f64], dv: &mut [f64], tau: Option<&mut [f64]>) {
    forward_pass(model, data, w, q, qd, qdd, &opts.gravity);
    backward_pass(model, w, dq, dv, tau);
    if opts.friction {
        let n = model.nv();
        for (i, j) in model.joints.iter().enumerate() {
            dv[i * n + i] += j.viscous;
        }
    }
}

/// Partial derivatives of forward dynamics at (q, qd, tau): dqdd/dq, dqdd/dqd and dqdd/dtau = M^-1
/// (row-major n x n each), with the options of `opts` (armature in M, viscous friction). Errors
/// when M(q) is singular. `qdd` (optional) receives the accelerations.
#[allow(clippy::too_many_arguments)]
pub fn fd_derivatives(model: &Model, data: &mut Data, w: &mut DerivWork, q: &[f64], qd: &[f64], tau: &[f64], opts: &DynOptions, dq: &mut [f64], dv: &mut [f64], dtau: &mut [f64], qdd_out: Option<&mut [f64]>) -> Result<()> {
    fd_derivatives_impl(model, data, w, q, qd, tau, opts, dq, dv, dtau, qdd_out)
}

crate::simd::dispatch! {
    /// `fd_derivatives_body` compiled for AVX2 + FMA where the CPU has them
    fn fd_derivatives_impl(model: &Model, data: &mut Data, w: &mut DerivWork, q: &[f64], qd: &[f64], tau: &[f64], opts: &DynOptions, dq: &mut [f64], dv: &mut [f64], dtau: &mut [f64], qdd_out: Option<&mut [f64]>) -> Result<()> = fd_derivatives_body, max = crate::simd::Level::Avx2
}

#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn fd_derivatives_body<const W: usize, const F: bool>(model: &Model, data: &mut Data, w: &mut DerivWork, q: &[f64], qd: &[f64], tau: &[f64], opts: &DynOptions, dq: &mut [f64], dv: &mut [f64], dtau: &mut [f64], qdd_out: Option<&mut [f64]>) -> Result<()> {
    let n = model.nv();
    // M^-1 (CRBA + Cholesky), then qdd = M^-1 (tau - b(q, qd)) with the bias from the RNEA
    mass_matrix_inverse(model, data, q, opts.armature)?;
    let mut qdd = std::mem::take(&mut w.qdd);
    bias_torques(model, data, q, qd, opts, &mut qdd);
    for (b, t) in qdd.iter_mut().zip(tau) {
        *b = t - *b;
    }
    // M^-1 is symmetric: row r of it is column r of the column-major storage
    let minv = data.mass_inv.as_slice();
    w.tmp[..n].copy_from_slice(&qdd);
    for (r, x) in qdd.iter_mut().enumerate() {
        *x = minv[r * n..(r + 1) * n].iter().zip(&w.tmp[..n]).map(|(a, b)| a * b).sum();
    }
    rnea_derivatives_body::<W, F>(model, data, w, q, qd, &qdd, opts, dq, dv, None);
    if let Some(o) = qdd_out {
        o.copy_from_slice(&qdd);
    }
    w.qdd = qdd;
    let minv = data.mass_inv.as_slice();
    dtau.copy_from_slice(minv);
    // -M^-1 dtau/dq and -M^-1 dtau/dqd (fixed sizes unrolled for the common arms)
    match n {
        6 => neg_minv_times::<6>(minv, dq, dv, &mut w.tmp),
        7 => neg_minv_times::<7>(minv, dq, dv, &mut w.tmp),
        _ => neg_minv_times_dyn(n, minv, dq, dv, &mut w.tmp),
    }
    Ok(())
}

/// a <- -M^-1 a and b <- -M^-1 b for N x N row-major a, b and the symmetric M^-1 (fixed-size
/// copies on the stack, so that the compiler unrolls and vectorises the products)
#[inline(always)]
fn neg_minv_times<const N: usize>(minv: &[f64], a: &mut [f64], b: &mut [f64], _tmp: &mut [f64]) {
    let load = |x: &[f64]| {
        let mut m = [[0.0; N]; N];
        for (r, row) in m.iter_mut().enumerate() {
            row.copy_from_slice(&x[r * N..(r + 1) * N]);
        }
        m
    };
    let m = load(minv);
    for x in [a, b] {
        let t = load(x);
        for r in 0..N {
            let mut row = [0.0; N];
            for k in 0..N {
                let c = m[r][k];
                for j in 0..N {
                    row[j] -= c * t[k][j];
                }
            }
            x[r * N..(r + 1) * N].copy_from_slice(&row);
        }
    }
}

/// `neg_minv_times` for any size
fn neg_minv_times_dyn(n: usize, minv: &[f64], a: &mut [f64], b: &mut [f64], tmp: &mut [f64]) {
    for m in [a, b] {
        tmp.copy_from_slice(m);
        for (out, m_r) in m.chunks_exact_mut(n).zip(minv.chunks_exact(n)) {
            out.fill(0.0);
            for (a, t_k) in m_r.iter().zip(tmp.chunks_exact(n)) {
                for (o, b) in out.iter_mut().zip(t_k) {
                    *o -= a * b;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::rnea::inverse_dynamics;
    use crate::math::Se3;
    use crate::model::dh::{model_from_dh, Convention, DhLink};

    /// a 4-joint arm with a prismatic joint, off-axis COMs and full inertias
    fn arm() -> Model {
        let mut links = vec![
            DhLink::revolute(0.3, 1.2, 0.1, 0.0),
            DhLink::revolute(0.5, -0.4, 0.0, 0.2),
            DhLink::prismatic(0.1, 0.7, 0.3, 0.0),
            DhLink::revolute(0.2, 0.3, -0.1, 0.0),
        ];
        for (k, l) in links.iter_mut().enumerate() {
            let f = 1.0 + k as f64;
            l.mass = f;
            l.com = Vec3::new(0.05 * f, -0.02, 0.03);
            l.inertia = Mat3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.025) * f;
            l.viscous = 0.3 * f;
        }
        model_from_dh("arm", &links, Convention::Standard, Se3::trans(0.1, 0.0, 0.2), Se3::identity()).unwrap()
    }

    #[test]
    fn rnea_derivatives_match_central_differences() {
        let model = arm();
        let n = model.nv();
        let (mut data, mut w) = (Data::new(&model), DerivWork::new(&model));
        let opts = DynOptions::new(&model);
        let q = [0.3, -0.7, 0.2, 1.1];
        let qd = [0.5, -0.4, 0.3, 0.9];
        let qdd = [0.2, 0.1, -0.6, 0.4];
        let (mut dq, mut dv) = (vec![0.0; n * n], vec![0.0; n * n]);
        rnea_derivatives(&model, &mut data, &mut w, &q, &qd, &qdd, &opts, &mut dq, &mut dv, None);
        let h = 1e-6;
        let tau = |data: &mut Data, q: &[f64], qd: &[f64]| {
            let mut t = vec![0.0; n];
            inverse_dynamics(&model, data, q, qd, &qdd, &opts, None, &mut t);
            t
        };
        for j in 0..n {
            let (mut qp, mut qm, mut vp, mut vm) = (q, q, qd, qd);
            qp[j] += h;
            qm[j] -= h;
            vp[j] += h;
            vm[j] -= h;
            let (tp, tm) = (tau(&mut data, &qp, &qd), tau(&mut data, &qm, &qd));
            let (up, um) = (tau(&mut data, &q, &vp), tau(&mut data, &q, &vm));
            for i in 0..n {
                assert!((dq[i * n + j] - (tp[i] - tm[i]) / (2.0 * h)).abs() < 1e-6, "dtau{i}/dq{j}");
                assert!((dv[i * n + j] - (up[i] - um[i]) / (2.0 * h)).abs() < 1e-6, "dtau{i}/dqd{j}");
            }
        }
    }

    #[test]
    fn fd_derivatives_invert_the_rnea_ones() {
        let model = arm();
        let n = model.nv();
        let (mut data, mut w) = (Data::new(&model), DerivWork::new(&model));
        let opts = DynOptions::new(&model);
        let (q, qd, tau) = ([0.1, 0.4, -0.2, 0.8], [0.3, 0.2, -0.1, 0.5], [1.0, -2.0, 3.0, 0.5]);
        let (mut a, mut b, mut c) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        let mut qdd = vec![0.0; n];
        fd_derivatives(&model, &mut data, &mut w, &q, &qd, &tau, &opts, &mut a, &mut b, &mut c, Some(&mut qdd)).unwrap();
        // M dqdd/dq = -dtau/dq at the accelerations of forward dynamics
        let (mut dq, mut dv) = (vec![0.0; n * n], vec![0.0; n * n]);
        rnea_derivatives(&model, &mut data, &mut w, &q, &qd, &qdd, &opts, &mut dq, &mut dv, None);
        crate::dynamics::crba::mass_matrix(&model, &mut data, &q, opts.armature);
        for i in 0..n {
            for j in 0..n {
                let ma: f64 = (0..n).map(|k| data.mass[(i, k)] * a[k * n + j]).sum();
                let mc: f64 = (0..n).map(|k| data.mass[(i, k)] * c[k * n + j]).sum();
                assert!((ma + dq[i * n + j]).abs() < 1e-9);
                assert!((mc - if i == j { 1.0 } else { 0.0 }).abs() < 1e-9);
            }
        }
    }
}
