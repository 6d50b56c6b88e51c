//! Geometric and analytical Jacobians of the tool, and the bias acceleration Jdot*qd.
use crate::model::data::Data;
use crate::error::{Error, Result};
use crate::kinematics::fk::forward_kinematics;
use crate::model::{JointType, Model};
use crate::math::{Mat3, Vec3};

/// frame in which a Jacobian is expressed
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    /// the base (world) frame, reference point at the tool origin
    Base,
    /// the tool frame, reference point at the tool origin
    Tool,
}

impl Frame {
    /// the frame named "base" / "world" / "0" or "tool" / "ee" / "e"
    pub fn parse(s: &str) -> Result<Frame> {
        match s {
            "base" | "world" | "0" => Ok(Frame::Base),
            "tool" | "ee" | "e" => Ok(Frame::Tool),
            _ => Err(Error::Unknown { what: "frame".into(), got: s.into(), expected: "'base' or 'tool'".into() }),
        }
    }
}

/// geometric Jacobian of the tool (6 x n, rows [v; omega]) into `data.jac`; runs forward kinematics.
/// Column i (Siciliano et al. eq. 3.30): revolute [z_i x (p_e - p_i); z_i], prismatic [z_i; 0].
pub fn compute_jacobian(model: &Model, data: &mut Data, q: &[f64], frame: Frame) {
    forward_kinematics(model, data, q);
    let p_e = data.o_tool.p;
    data.jac.fill(0.0);
    // columns of the joints that move the tool
    for &i in &model.support[model.tool_body] {
        let j = &model.joints[i];
        let x = &data.kinematics.o_mi[i];
        let z = x.r * j.axis;
        let (v, w) = match j.jtype {
            JointType::Revolute => (z.cross(&(p_e - x.p)), z),
            JointType::Prismatic => (z, Vec3::zeros()),
        };
        let (v, w) = match frame {
            Frame::Base => (v, w),
            Frame::Tool => {
                let rt = data.o_tool.r.transpose();
                (rt * v, rt * w)
            }
        };
        for k in 0..3 {
            data.jac[(k, i)] = v[k];
            data.jac[(k + 3, i)] = w[k];
        }
    }
}

/// geometric Jacobian written row-major (6 x n) into `out`: the fast path used by the bindings
/// (same columns as `compute_jacobian`, without the DMatrix and the parent-relative poses)
pub fn jacobian_row_major(model: &Model, data: &mut Data, q: &[f64], frame: Frame, out: &mut [f64]) {
    let n = model.nv();
    if model.is_chain {
        // the fused chain walk (chain.rs) for the common sizes
        match n {
            6 => return jacobian_chain_cpu::<6>(model, q, frame, out),
            7 => return jacobian_chain_cpu::<7>(model, q, frame, out),
            _ => {}
        }
    }
    // body poses: a single walk for a chain
    if model.is_chain {
        let mut x = model.base;
        for (i, j) in model.joints.iter().enumerate() {
            x = j.compose(&x, q[i]);
            data.kinematics.o_mi[i] = x;
        }
        let b = model.tool_body;
        data.o_tool = data.kinematics.o_mi[b].mul(&model.tool_in_body);
    } else {
        forward_kinematics(model, data, q);
    }
    let p_e = data.o_tool.p;
    let rt = data.o_tool.r.transpose();
    out.fill(0.0);
    // one column per joint that moves the tool
    for &i in &model.support[model.tool_body] {
        let j = &model.joints[i];
        let x = &data.kinematics.o_mi[i];
        let z = match j.axis_kind {
            crate::model::AxisKind::Z => x.r.column(2).into_owned(),
            _ => x.r * j.axis,
        };
        let (mut v, mut w) = match j.jtype {
            JointType::Revolute => (z.cross(&(p_e - x.p)), z),
            JointType::Prismatic => (z, Vec3::zeros()),
        };
        if frame == Frame::Tool {
            v = rt * v;
            w = rt * w;
        }
        for k in 0..3 {
            out[k * n + i] = v[k];
            out[(k + 3) * n + i] = w[k];
        }
    }
}

/// `jacobian_chain` for the dispatch (the lanes and fused multiply-adds are not used: the same
/// operations, bit for bit, in wider registers)
#[inline(always)]
fn jacobian_chain_k<const W: usize, const F: bool, const N: usize>(model: &Model, q: &[f64], frame: Frame, out: &mut [f64]) {
    jacobian_chain::<N>(model, q, frame, out)
}

crate::simd::dispatch! {
    /// `jacobian_chain` compiled for AVX2 where the CPU has it: each padded pose column is one
    /// register, and a load of part of a column no longer waits on two half stores (SSE2 code
    /// spent a sixth of the Panda's Jacobian there)
    fn jacobian_chain_cpu<const N: usize>(model: &Model, q: &[f64], frame: Frame, out: &mut [f64]) = jacobian_chain_k::<N>, max = crate::simd::Level::Avx2
}

/// `jacobian_row_major` of an N-joint serial chain through `chain::Chain`
#[inline(always)]
fn jacobian_chain<const N: usize>(model: &Model, q: &[f64], frame: Frame, out: &mut [f64]) {
    let ch = crate::kinematics::chain::Chain::<N>::new(model);
    let mut qa = [0.0; N];
    qa.copy_from_slice(&q[..N]);
    let mut cols = [[0.0; 8]; N];
    let tool = ch.jacobian_cols(model, &qa, &mut cols);
    for (i, col) in cols.iter().enumerate() {
        let (v, w) = if frame == Frame::Tool {
            // R^T v: dot products with the tool's columns
            let c = &tool.c;
            let d = |x: &[f64]| [c[0][0] * x[0] + c[0][1] * x[1] + c[0][2] * x[2], c[1][0] * x[0] + c[1][1] * x[1] + c[1][2] * x[2], c[2][0] * x[0] + c[2][1] * x[1] + c[2][2] * x[2]];
            (d(&col[0..3]), d(&col[3..6]))
        } else {
            ([col[0], col[1], col[2]], [col[3], col[4], col[5]])
        };
        for k in 0..3 {
            out[k * N + i] = v[k];
            out[(k + 3) * N + i] = w[k];
        }
    }
}

/// orientation representation of an analytical Jacobian
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rep {
    /// roll-pitch-yaw, R = Rz(yaw) Ry(pitch) Rx(roll), rates (roll, pitch, yaw)
    Rpy,
    /// ZYZ Euler, R = Rz(phi) Ry(theta) Rz(psi), rates (phi, theta, psi)
    Zyz,
}

impl Rep {
    /// the representation of its name
    pub fn parse(s: &str) -> Result<Rep> {
        match s {
            "rpy" => Ok(Rep::Rpy),
            "zyz" | "eul" | "euler" => Ok(Rep::Zyz),
            _ => Err(Error::Unknown { what: "orientation representation".into(), got: s.into(), expected: "'rpy' or 'zyz'".into() }),
        }
    }
}

/// matrix E with omega = E(phi) phi_dot for the given angles (Siciliano et al. eq. 3.64)
pub fn angular_rate_matrix(rep: Rep, a: (f64, f64, f64)) -> Mat3 {
    match rep {
        Rep::Rpy => {
            // omega = Rz(y)Ry(p) e_x roll' + Rz(y) e_y pitch' + e_z yaw'
            let (_r, p, y) = a;
            let (sp, cp) = p.sin_cos();
            let (sy, cy) = y.sin_cos();
            Mat3::new(cy * cp, -sy, 0.0, sy * cp, cy, 0.0, -sp, 0.0, 1.0)
        }
        Rep::Zyz => {
            // omega = e_z phi' + Rz(phi) e_y theta' + Rz(phi)Ry(theta) e_z psi'
            let (ph, th, _ps) = a;
            let (sph, cph) = ph.sin_cos();
            let (sth, cth) = th.sin_cos();
            Mat3::new(0.0, -sph, cph * sth, 0.0, cph, sph * sth, 1.0, 0.0, cth)
        }
    }
}

/// analytical Jacobian [p_dot; phi_dot] = J_a qd, with J_a = diag(I, E^-1) J (base frame);
/// error at a representation singularity (pitch = +-pi/2 for rpy, theta = 0 or pi for zyz)
pub fn compute_jacobian_analytic(model: &Model, data: &mut Data, q: &[f64], rep: Rep) -> Result<()> {
    compute_jacobian(model, data, q, Frame::Base);
    let r = data.o_tool.r;
    let angles = match rep {
        Rep::Rpy => crate::math::to_rpy(&r),
        Rep::Zyz => crate::math::to_euler_zyz(&r),
    };
    let e = angular_rate_matrix(rep, angles);
    let det = e.determinant();
    if det.abs() < 1e-9 {
        return Err(Error::Singular {
            what: "analytical Jacobian".into(),
            detail: format!("the {rep:?} representation is singular at this pose (det E = {det:.3e}); use the geometric Jacobian or the other representation"),
        });
    }
    let e_inv = e.try_inverse().unwrap();
    for c in 0..model.nv() {
        let w = Vec3::new(data.jac[(3, c)], data.jac[(4, c)], data.jac[(5, c)]);
        let rate = e_inv * w;
        for k in 0..3 {
            data.jac[(3 + k, c)] = rate[k];
        }
    }
    Ok(())
}

/// the bias acceleration Jdot(q, qd) qd of the tool, [a; alpha] in the base frame: the tool's
/// linear and angular acceleration when qdd = 0 (velocity propagation, Siciliano et al. §3.1 / 7.5)
pub fn jacobian_dot_qd(model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) -> [f64; 6] {
    forward_kinematics(model, data, q);
    // velocities and accelerations of each body, base to tip
    for (i, j) in model.joints.iter().enumerate() {
        let x = data.kinematics.o_mi[i];
        let z = x.r * j.axis;
        data.kinematics.axis_w[i] = z;
        let (w_p, v_p, dw_p, dv_p, p_p) = match j.parent {
            Some(p) => (data.kinematics.w_w[p], data.kinematics.v_w[p], data.kinematics.dw_w[p], data.kinematics.dv_w[p], data.kinematics.o_mi[p].p),
            None => (Vec3::zeros(), Vec3::zeros(), Vec3::zeros(), Vec3::zeros(), model.base.p),
        };
        let r = x.p - p_p;
        let mut w = w_p;
        let mut v = v_p + w_p.cross(&r);
        let mut dw = dw_p;
        let mut dv = dv_p + dw_p.cross(&r) + w_p.cross(&w_p.cross(&r));
        match j.jtype {
            JointType::Revolute => {
                w += z * qd[i];
                dw += w_p.cross(&z) * qd[i];
            }
            JointType::Prismatic => {
                v += z * qd[i];
                dv += w_p.cross(&z) * (2.0 * qd[i]);
            }
        }
        data.kinematics.w_w[i] = w;
        data.kinematics.v_w[i] = v;
        data.kinematics.dw_w[i] = dw;
        data.kinematics.dv_w[i] = dv;
    }
    // tool point: a_e = a_b + alpha_b x r + w_b x (w_b x r)
    let b = model.tool_body;
    let r = data.o_tool.p - data.kinematics.o_mi[b].p;
    let (w, dw, dv) = (data.kinematics.w_w[b], data.kinematics.dw_w[b], data.kinematics.dv_w[b]);
    let a = dv + dw.cross(&r) + w.cross(&w.cross(&r));
    [a.x, a.y, a.z, dw.x, dw.y, dw.z]
}
