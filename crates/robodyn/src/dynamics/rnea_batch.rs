//! Inverse dynamics of four states at once: the RNEA of `rnea.rs` (Featherstone 2008, Table 5.1)
//! with every scalar replaced by four lanes, one state per lane. All arithmetic is lane-wise, so the
//! AVX2 build runs it on 4-wide registers without shuffles; used by the batched Python calls.
use crate::model::data::Data;
use crate::spatial::gravity_in_frame0;
use crate::dynamics::options::{friction, DynOptions};
use crate::model::{AxisKind, JointType, Model};
use crate::math::{Mat3, Vec3};
use crate::simd::{Lanes, Ln, V3};

/// four lanes of f64
pub(crate) type L4 = Lanes<4>;
pub(crate) use crate::spatial::packed::{M3L, V3L};

/// a constant vector in every lane
#[inline(always)]
fn splat(v: &Vec3) -> V3L {
    V3::splat(&[v.x, v.y, v.z])
}

/// a constant matrix times a lane vector
#[inline(always)]
fn cmv(c: &Mat3, v: V3L) -> V3L {
    let row = |i: usize| V3::splat(&[c[(i, 0)], c[(i, 1)], c[(i, 2)]]);
    V3 { x: row(0).dot(v), y: row(1).dot(v), z: row(2).dot(v) }
}

/// rows k of four (q, qd, qdd) inputs to lanes
#[inline(always)]
fn lanes(x: [&[f64]; 4], i: usize) -> L4 {
    Lanes([x[0][i], x[1][i], x[2][i], x[3][i]])
}

/// Inverse dynamics of four states (`q[k]`, `qd[k]`, `qdd[k]`, k = 0..4) into `tau[k]`, the same
/// as four calls of `rnea::inverse_dynamics` without a tool wrench.
pub fn inverse_dynamics4(model: &Model, data: &mut Data, q: [&[f64]; 4], qd: [&[f64]; 4], qdd: [&[f64]; 4], opts: &DynOptions, tau: [&mut [f64]; 4]) {
    rnea4(model, data, q, qd, qdd, opts, tau)
}

/// One batch of states for `inverse_dynamics_batch`: `q` rows (m, n); `qd` and `qdd` as
/// (values, stride), stride n giving one row per state and stride 0 one row for every state;
/// `None`: zero (not read)
#[derive(Clone, Copy, Debug)]
pub struct States<'a> {
    /// joint coordinates, rows (m, n)
    pub q: &'a [f64],
    /// joint velocities (values, stride), or zero
    pub qd: Option<(&'a [f64], usize)>,
    /// joint accelerations (values, stride), or zero
    pub qdd: Option<(&'a [f64], usize)>,
}

/// Inverse dynamics of a batch of states without a tool wrench into `tau` (m, n): a revolute-z
/// chain through the rows kernel (`kernels::rnea_rows`, 4 states per AVX2 register, 8 per
/// AVX-512 register), any other robot through `inverse_dynamics4` four states at a time and
/// the last m mod 4 one by one. Every batched caller (bindings, TOPP-RA) goes through here.
///
/// ```
/// use robodyn::{model::dh::{DhLink, Convention, model_from_dh}, Data, math::{Se3, Vec3}};
/// use robodyn::dynamics::{options::DynOptions, rnea::inverse_dynamics, rnea_batch::{inverse_dynamics_batch, States}};
/// // an RP arm (not a revolute-z chain): five states, four through the lane RNEA, one alone
/// let links: Vec<DhLink> = [DhLink::revolute(0.4, 1.2, 0.1, 0.0), DhLink::prismatic(0.2, 0.0, 0.3, 0.0)]
///     .into_iter().map(|mut l| { l.mass = 1.5; l.com = Vec3::new(-0.1, 0.0, 0.05); l }).collect();
/// let model = model_from_dh("RP", &links, Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
/// let mut data = Data::new(&model);
/// let q: Vec<f64> = (0..5 * 2).map(|k| 0.1 * k as f64).collect();
/// let qd = [0.5, -0.2];
/// let opts = DynOptions::new(&model);
/// let mut tau = vec![0.0; 5 * 2];
/// inverse_dynamics_batch(&model, &mut data, States { q: &q, qd: Some((&qd, 0)), qdd: None }, &opts, &mut tau);
/// let mut one = [0.0; 2];
/// inverse_dynamics(&model, &mut data, &q[8..], &qd, &[0.0, 0.0], &opts, None, &mut one);
/// assert!(tau[8..].iter().zip(&one).all(|(a, b)| (a - b).abs() < 1e-12));
/// ```
pub fn inverse_dynamics_batch<'a>(model: &Model, data: &mut Data, x: States<'a>, opts: &DynOptions, tau: &mut [f64]) {
    let n = model.nv();
    // a revolute-z chain: the rows kernel (qd / qdd flags say which are zero)
    if let Some(chain) = &model.derived.rz {
        let (qd, qd_stride) = x.qd.unwrap_or((x.q, 0));
        let (qdd, qdd_stride) = x.qdd.unwrap_or((x.q, 0));
        crate::dynamics::kernels::rnea_rows::inverse_dynamics_rows(model, chain, x.q, qd, qd_stride, qdd, qdd_stride, x.qd.is_some(), x.qdd.is_some(), opts, tau);
        return;
    }
    // any other robot: four states per call of the lane RNEA, then one by one
    let zero = std::mem::take(&mut data.scratch.zero);
    let m = tau.len() / n;
    let rows = |v: Option<(&'a [f64], usize)>, k: usize| row_of(v, &zero, k, n);
    let mut k = 0;
    for t in tau.chunks_exact_mut(4 * n) {
        let (t01, t23) = t.split_at_mut(2 * n);
        let (t0, t1) = t01.split_at_mut(n);
        let (t2, t3) = t23.split_at_mut(n);
        let q = [0, 1, 2, 3].map(|i| &x.q[(k + i) * n..(k + i + 1) * n]);
        let (qd, qdd) = ([0, 1, 2, 3].map(|i| rows(x.qd, k + i)), [0, 1, 2, 3].map(|i| rows(x.qdd, k + i)));
        inverse_dynamics4(model, data, q, qd, qdd, opts, [t0, t1, t2, t3]);
        k += 4;
    }
    for (k, t) in (k..m).zip(tau[k * n..].chunks_exact_mut(n)) {
        crate::dynamics::rnea::inverse_dynamics(model, data, &x.q[k * n..(k + 1) * n], rows(x.qd, k), rows(x.qdd, k), opts, None, t);
    }
    data.scratch.zero = zero;
}

/// row k (length n) of a batch input with a stride, or `zero` where the input is zero
#[inline(always)]
fn row_of<'a>(v: Option<(&'a [f64], usize)>, zero: &'a [f64], k: usize, n: usize) -> &'a [f64] {
    v.map_or(zero, |(v, s)| &v[k * s..k * s + n])
}

crate::simd::dispatch! {
    /// `rnea4_body` compiled for AVX2 (the 4-lane kernel gains nothing from AVX-512)
    fn rnea4(model: &Model, data: &mut Data, q: [&[f64]; 4], qd: [&[f64]; 4], qdd: [&[f64]; 4], opts: &DynOptions, tau: [&mut [f64]; 4]) = rnea4_body, max = crate::simd::Level::Avx2
}

#[inline(always)]
fn rnea4_body<const W: usize, const F: bool>(model: &Model, data: &mut Data, q: [&[f64]; 4], qd: [&[f64]; 4], qdd: [&[f64]; 4], opts: &DynOptions, tau: [&mut [f64]; 4]) {
    let g0 = gravity_in_frame0(&model.base, &opts.gravity);
    let zero = V3L::zero();
    let a_root = [zero, splat(&(-g0))];
    let lb = &mut data.scratch.lanes;
    let chain = model.is_chain;
    let (mut vp, mut ap) = ([zero, zero], a_root);
    // forward pass: v_i = X_i v_p + s_i qd_i, a_i = X_i a_p + s_i qdd_i + v_i x s_i qd_i, f_i = I_i a_i + v_i x* I_i v_i
    for (i, j) in model.joints.iter().enumerate() {
        let (qi, qdi, qddi) = (lanes(q, i), lanes(qd, i), lanes(qdd, i));
        // the placement x_tree * motion(q_i), lane by lane
        let mut r = M3L::default();
        let mut p = splat(&j.x_tree.p);
        let t = &j.x_tree.r;
        match (j.jtype, j.axis_kind) {
            (JointType::Revolute, AxisKind::Z) => {
                let (s, c) = qi.sin_cos::<false>();
                for (row, rr) in r.rows.iter_mut().enumerate() {
                    let (a, b) = crate::simd::rz::<L4, false>(L4::splat(t[(row, 0)]), L4::splat(t[(row, 1)]), c, s);
                    *rr = V3 { x: a, y: b, z: L4::splat(t[(row, 2)]) };
                }
            }
            (JointType::Prismatic, _) => {
                r.rows = std::array::from_fn(|row| V3::splat(&[t[(row, 0)], t[(row, 1)], t[(row, 2)]]));
                let d = t * j.axis;
                p = V3L { x: p.x + qi * d.x, y: p.y + qi * d.y, z: p.z + qi * d.z };
            }
            _ => {
                for k in 0..4 {
                    let x = j.local_pose(qi.0[k]);
                    for (row, rr) in r.rows.iter_mut().enumerate() {
                        (rr.x.0[k], rr.y.0[k], rr.z.0[k]) = (x.r[(row, 0)], x.r[(row, 1)], x.r[(row, 2)]);
                    }
                }
            }
        }
        if !chain {
            (vp, ap) = match j.parent {
                Some(pi) => (lb[pi].v, lb[pi].a),
                None => ([zero, zero], a_root),
            };
        }
        // X m = [R^T w; R^T (v - p x w)]
        let mut v = [r.mtv(vp[0]), r.mtv(vp[1].sub(p.cross(vp[0])))];
        let mut a = [r.mtv(ap[0]), r.mtv(ap[1].sub(p.cross(ap[0])))];
        // joint terms s qd, s qdd, v x s qd
        let k = j.axis;
        match j.jtype {
            JointType::Revolute => {
                let (sq, sqq) = (splat(&k).scale(qdi), splat(&k).scale(qddi));
                v[0] = v[0].add(sq);
                a[0] = a[0].add(sqq).add(v[0].cross(sq));
                a[1] = a[1].add(v[1].cross(sq));
            }
            JointType::Prismatic => {
                let (sq, sqq) = (splat(&k).scale(qdi), splat(&k).scale(qddi));
                v[1] = v[1].add(sq);
                a[1] = a[1].add(sqq).add(v[0].cross(sq));
            }
        }
        // f = I a + v x* I v with I = (m, h, I_o): I m = [I_o w + h x v; m v + w x h]
        let b = &model.derived.body_inertia[i];
        let (h, m) = (splat(&b.h), L4::splat(b.m));
        let iv = [cmv(&b.i, v[0]).sub(v[1].cross(h)), v[1].scale(m).add(v[0].cross(h))];
        let ia = [cmv(&b.i, a[0]).sub(a[1].cross(h)), a[1].scale(m).add(a[0].cross(h))];
        let f = [ia[0].add(v[0].cross(iv[0])).add(v[1].cross(iv[1])), ia[1].add(v[0].cross(iv[1]))];
        let b = &mut lb[i];
        (b.r, b.p, b.f) = (r, p, f);
        if !chain {
            (b.v, b.a) = (v, a);
        }
        (vp, ap) = (v, a);
    }
    // backward pass: tau_i = s_i^T f_i, f_p += X_i^T f_i
    let mut tau = tau;
    for (i, j) in model.joints.iter().enumerate().rev() {
        let bl = &lb[i];
        let t = match j.jtype {
            JointType::Revolute => bl.f[0].dot(splat(&j.axis)),
            JointType::Prismatic => bl.f[1].dot(splat(&j.axis)),
        };
        for (k, tk) in tau.iter_mut().enumerate() {
            let mut x = t.0[k];
            if opts.armature {
                x += j.armature() * qdd[k][i];
            }
            if opts.friction {
                x += friction(j, qd[k][i]);
            }
            tk[i] = x;
        }
        if let Some(pi) = j.parent {
            // X^T f = [R n + p x R f; R f]
            let ff = bl.r.mv(bl.f[1]);
            let nn = bl.r.mv(bl.f[0]).add(bl.p.cross(ff));
            let fp = &mut lb[pi].f;
            fp[0] = fp[0].add(nn);
            fp[1] = fp[1].add(ff);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{inverse_dynamics_batch, States};
    use crate::dynamics::{options::DynOptions, rnea::inverse_dynamics};
    use crate::math::{Mat3, Se3, Vec3};
    use crate::model::dh::{model_from_dh, Convention, DhLink};
    use crate::model::data::Data;

    /// a 4-link arm: revolute only (a revolute-z chain: the rows kernel) or with a prismatic
    /// second joint (the lane RNEA), friction and armature on
    fn arm(prismatic: bool) -> crate::Model {
        let links: Vec<DhLink> = (0..4)
            .map(|k| {
                let mut l = if prismatic && k == 1 { DhLink::prismatic(0.1, 0.7, 0.2, 0.1) } else { DhLink::revolute(0.3, [1.2, -0.4, 0.0, 1.5][k], 0.05, 0.0) };
                l.mass = 2.0 - 0.3 * k as f64;
                l.com = Vec3::new(-0.1, 0.03 * k as f64, 0.02);
                l.inertia = Mat3::from_diagonal(&Vec3::new(0.02, 0.03, 0.01));
                (l.viscous, l.coulomb, l.motor_inertia, l.gear_ratio) = (0.3, 0.2, 0.01, 4.0);
                l
            })
            .collect();
        model_from_dh("arm", &links, Convention::Standard, Se3::identity(), Se3::identity()).unwrap()
    }

    /// every batch size 0..=9 (whole and partial groups of four), qd one row per state or one
    /// row for all, qdd zero or given: each state's torques equal one RNEA's to 1e-12
    #[test]
    fn a_batch_equals_one_rnea_per_state() {
        for prismatic in [false, true] {
            let model = arm(prismatic);
            assert_eq!(model.derived.rz.is_some(), !prismatic);
            let (n, mut data) = (4, Data::new(&model));
            let opts = DynOptions::new(&model);
            assert!(opts.friction && opts.armature);
            for m in 0..=9 {
                let f = |k: usize, s: f64| (s * k as f64 + 0.3).sin();
                let (q, qd, qdd): (Vec<f64>, Vec<f64>, Vec<f64>) = ((0..m * n).map(|k| f(k, 0.7)).collect(), (0..m * n).map(|k| f(k, 1.3)).collect(), (0..m * n).map(|k| f(k, 2.1)).collect());
                let one_qd = [0.4, -0.3, 0.2, 0.9];
                let cases: [(Option<(&[f64], usize)>, Option<(&[f64], usize)>); 3] = [(Some((&qd, n)), Some((&qdd, n))), (Some((&one_qd, 0)), None), (None, None)];
                for (c, (xqd, xqdd)) in cases.into_iter().enumerate() {
                    let mut tau = vec![f64::NAN; m * n];
                    inverse_dynamics_batch(&model, &mut data, States { q: &q, qd: xqd, qdd: xqdd }, &opts, &mut tau);
                    let (zero, mut one) = (vec![0.0; n], vec![0.0; n]);
                    for k in 0..m {
                        let (a, b) = (super::row_of(xqd, &zero, k, n), super::row_of(xqdd, &zero, k, n));
                        inverse_dynamics(&model, &mut data, &q[k * n..(k + 1) * n], a, b, &opts, None, &mut one);
                        let err = tau[k * n..(k + 1) * n].iter().zip(&one).fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
                        assert!(err <= 1e-12, "prismatic {prismatic}, m {m}, case {c}, state {k}: {err:e}");
                    }
                }
            }
            assert!(data.scratch.zero.iter().all(|&z| z == 0.0) && data.scratch.zero.len() == n);
        }
    }
}
