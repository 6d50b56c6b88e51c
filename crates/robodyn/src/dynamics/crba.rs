//! Joint-space inertia matrix M(q) by the composite-rigid-body algorithm (Featherstone 2008,
//! Table 6.2), in body frames.
use crate::model::data::Data;
use crate::model::{AxisKind, Joint, JointType};
use crate::dynamics::kernels::packed::{self, PForce, PInertia, P3};
use crate::model::Model;

/// M(q) into `data.mass` (both triangles), with the armature Jm G^2 on the diagonal when `armature`.
///
/// ```
/// use robodyn::{model::dh::{DhLink, Convention, model_from_dh}, Data, math::{Se3, Vec3, Mat3}};
/// let mut l = DhLink::revolute(1.0, 0.0, 0.0, 0.0);
/// l.mass = 1.0; l.com = Vec3::new(-0.5, 0.0, 0.0); l.inertia = Mat3::from_diagonal(&Vec3::new(0.0, 1.0 / 12.0, 1.0 / 12.0));
/// let model = model_from_dh("1R", &[l], Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
/// let mut data = Data::new(&model);
/// robodyn::dynamics::crba::mass_matrix(&model, &mut data, &[0.3], false);
/// assert!((data.mass[(0, 0)] - 1.0 / 3.0).abs() < 1e-12); // m l^2 / 3
/// ```
pub fn mass_matrix(model: &Model, data: &mut Data, q: &[f64], armature: bool) {
    crba_impl(model, data, q, armature)
}

crate::simd::dispatch! {
    /// `crba_any` for the CPU; AVX-512 (32 vector registers) for the chain kernel only
    fn crba_impl(model: &Model, data: &mut Data, q: &[f64], armature: bool) = crba_any,
        max = if model.derived.rz.is_some() { crate::simd::Level::Avx512 } else { crate::simd::Level::Avx2 }
}

/// M(q) written row-major into `out` (n x n); on chains of revolute-z joints the kernel writes
/// `out` directly and `data.mass` is not touched, otherwise `data.mass` holds M too
pub fn mass_matrix_row_major(model: &Model, data: &mut Data, q: &[f64], armature: bool, out: &mut [f64]) {
    let n = model.nv();
    if model.derived.rz.is_some() {
        return crba_chain_into_impl(model, data, q, armature, out);
    }
    mass_matrix(model, data, q, armature);
    // M is exactly symmetric: its column-major storage is the row-major answer
    out[..n * n].copy_from_slice(data.mass.as_slice());
}

/// the chain kernel writing M into `out`
#[inline(always)]
fn crba_chain_into<const W: usize, const F: bool>(model: &Model, data: &mut Data, q: &[f64], armature: bool, out: &mut [f64]) {
    let Some(chain) = &model.derived.rz else { return };
    chain.fill_sin_cos::<F>(&q[..model.nv()], &mut data.scratch.sin_q, &mut data.scratch.cos_q);
    crate::dynamics::kernels::crba::crba_k::<F>(&chain.links, &data.scratch.sin_q, &data.scratch.cos_q, |i| if armature { model.joints[i].armature() } else { 0.0 }, out);
}

crate::simd::dispatch! {
    /// `crba_chain_into` for the CPU
    fn crba_chain_into_impl(model: &Model, data: &mut Data, q: &[f64], armature: bool, out: &mut [f64]) = crba_chain_into
}

/// the chain kernel when it applies, else the packed CRBA
#[inline(always)]
fn crba_any<const W: usize, const F: bool>(model: &Model, data: &mut Data, q: &[f64], armature: bool) {
    if model.derived.rz.is_some() {
        crba_chain::<F>(model, data, q, armature);
        return;
    }
    crba_general(model, data, q, armature)
}

/// the revolute-z / Rx(alpha) chain kernel (`dynamics::kernels`); `model.derived.rz` must be set
#[inline(always)]
fn crba_chain<const F: bool>(model: &Model, data: &mut Data, q: &[f64], armature: bool) {
    let Some(chain) = &model.derived.rz else { return };
    chain.fill_sin_cos::<F>(&q[..model.nv()], &mut data.scratch.sin_q, &mut data.scratch.cos_q);
    let d = &mut *data;
    crate::dynamics::kernels::crba::crba_k::<F>(&chain.links, &d.scratch.sin_q, &d.scratch.cos_q, |i| if armature { model.joints[i].armature() } else { 0.0 }, d.mass.as_mut_slice());
}

#[inline(always)]
fn crba_general(model: &Model, data: &mut Data, q: &[f64], armature: bool) {
    if !model.is_chain {
        // bodies on different branches do not couple
        data.mass.fill(0.0);
    }
    // placements and composite inertias start as the body inertias (packed 3-vectors)
    data.fill_sin_cos(q);
    for (i, j) in model.joints.iter().enumerate() {
        let pk = &model.derived.packed;
        data.scratch.pk_x[i] = packed::joint_pose(j, &pk.tree[i], pk.tree_p[i], q[i], data.scratch.sin_q[i], data.scratch.cos_q[i]);
        data.scratch.pk_ic[i] = pk.inertia[i];
    }
    // backward pass: F = Ic_i s_i, H_ii = s_i^T F, then F carried to each ancestor j: H_ji = s_j^T F;
    // Ic_p += X_i^T Ic_i X_i
    for (i, j) in model.joints.iter().enumerate().rev() {
        let axis = model.derived.packed.axis[i];
        let ic = data.scratch.pk_ic[i];
        let mut f = ic_times_s(j, axis, &ic);
        let mut hii = packed::s_dot(j, axis, &f);
        if armature {
            hii += j.armature();
        }
        data.mass[(i, i)] = hii;
        let mut k = i;
        while let Some(p) = model.joints[k].parent {
            f = packed::force_to_parent(&data.scratch.pk_x[k], &f);
            k = p;
            let h = packed::s_dot(&model.joints[k], model.derived.packed.axis[k], &f);
            data.mass[(k, i)] = h;
            data.mass[(i, k)] = h;
        }
        if let Some(p) = j.parent {
            let icp = ic.to_parent(&data.scratch.pk_x[i]);
            data.scratch.pk_ic[p].add_assign(&icp);
        }
    }
}

/// F = Ic s (packed), with the revolute-z fast path (I_o e_z, e_z x h)
#[inline(always)]
fn ic_times_s(j: &Joint, axis: P3, ic: &PInertia) -> PForce {
    match (j.jtype, j.axis_kind) {
        (JointType::Revolute, AxisKind::Z) => PForce { n: ic.i.c[2], f: P3::new(-ic.h.y(), ic.h.x(), 0.0) },
        (JointType::Revolute, _) => PForce { n: ic.i.mv(axis), f: axis.cross(ic.h) },
        (JointType::Prismatic, _) => PForce { n: ic.h.cross(axis), f: axis * ic.m },
    }
}

