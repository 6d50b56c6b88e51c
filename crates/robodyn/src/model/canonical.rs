//! Every serial chain as a modified-DH chain: the canonical form the fast kernels run on.
//!
//! A serial chain of revolute/prismatic joints has an equivalent modified (proximal) DH
//! description (Khalil & Kleinfinger 1986; Craig, *Introduction to Robotics*, 3rd ed., §3.4):
//! link frame i has `z_i` on joint axis i and `x_i` on the common normal from axis i to axis
//! i + 1, and `T_i = Tx(a_i) Rx(alpha_i) Tz(d_i) Rz(theta_i)` (theta_i = q_i + offset for a
//! revolute joint, d_i = q_i + offset for a prismatic one). It is read off the joint axes at
//! q = 0 ([`derive`]):
//! - skew axes: `x_i` along `z_i x z_{i+1}`, frame origin at the foot of the common normal on
//!   axis i;
//! - intersecting axes: the same direction, origin at the intersection (`a_{i+1} = 0`);
//! - parallel axes: `x_i` along the perpendicular from axis i to axis i + 1, origin where the
//!   previous normal meets axis i (`d_i = 0`); along the previous axis (collinear): `x_i = x_{i-1}`;
//! - of the two signs of `x_i`, the one nearer `x_{i-1}` (|theta offset| <= pi/2), so a URDF
//!   whose zero pose is the DH zero pose gets zero offsets; the last frame keeps `x_{n-1}`.
//!
//! [`canonical_model`] rebuilds the model on these frames: body i's frame becomes DH frame i
//! (placements `Tx Rx Tz Rz`, joint axis z), its inertia is re-expressed there, and `frame_post`
//! carries the DH frame to the original link frame (`P_i = C_i^-1 J_i`, C_i and J_i the DH and
//! original frames at q = 0), so link frames, the tool and every joint-space answer are unchanged.
//! Model::new then finds each placement in the form `Rx(alpha) Rz(theta)` ([`RotXZ`],
//! [`fill_xz`]) and the chain kernels (`dynamics/kernels/`, `kinematics/chain.rs`,
//! `kinematics/fk_batch.rs`) take it, turning by `Rz(q + theta)`. The first placement is seen
//! from `Model::base_xz`, the base turned about its z axis so that joint 1's axis lies in its y-z
//! plane: then any first placement fits, and no base transform is needed in the model.
use crate::error::{Error, Result};
use crate::math::{rotx, rotz, Mat3, Se3, Vec3};
use crate::model::{AxisKind, Joint, JointType, Model};

/// |z_i x z_{i+1}| below this: parallel axes
const PARALLEL: f64 = 1e-10;
/// distances [m] below this: the axes meet (or coincide)
const MEET: f64 = 1e-10;

/// a placement as the chain kernels take it: rotation `Rx(alpha) Rz(theta)`, translation `p`
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RotXZ {
    /// cos alpha
    pub ca: f64,
    /// sin alpha
    pub sa: f64,
    /// theta [rad]
    pub theta: f64,
    /// the placement offset in the parent frame [m]
    pub p: Vec3,
}

/// (cos alpha, sin alpha, theta) when `r = Rx(alpha) Rz(theta)` to rounding, else None
pub fn rotx_rotz(r: &Mat3) -> Option<(f64, f64, f64)> {
    // Rx(a) Rz(t) = [[ct, -st, 0], [ca st, ca ct, -sa], [sa st, sa ct, ca]]
    if r[(0, 2)].abs() > 1e-15 {
        return None;
    }
    let (ca, sa) = (r[(2, 2)], -r[(1, 2)]);
    let theta = if r[(0, 1)] == 0.0 && r[(0, 0)] > 0.0 { 0.0 } else { (-r[(0, 1)]).atan2(r[(0, 0)]) };
    let back = rotx(sa.atan2(ca)) * rotz(theta);
    ((back - r).amax() <= 4e-15).then_some((ca, sa, theta))
}

/// fill every joint's `x_tree_xz` and return `base_xz` (the world pose joint 0's is seen from)
pub fn fill_xz(joints: &mut [Joint], base: &Se3) -> Se3 {
    let mut base_xz = *base;
    for (i, j) in joints.iter_mut().enumerate() {
        let mut x = j.x_tree;
        if i == 0 {
            // turn the base about z by phi so that joint 0's z axis has no x component there
            let z0 = x.r.column(2);
            if z0[0].abs() > 1e-15 {
                let phi = (-z0[0]).atan2(z0[1]);
                let turn = Se3::from_rotation(rotz(phi));
                base_xz = base.mul(&turn);
                x = turn.inverse().mul(&x);
            }
        }
        j.x_tree_xz = rotx_rotz(&x.r).map(|(ca, sa, theta)| RotXZ { ca, sa, theta, p: x.p });
    }
    base_xz
}

/// true when a joint runs on the chain kernels: revolute about z, placed by Rx(alpha) Rz(theta)
pub fn on_chain_kernel(j: &Joint) -> bool {
    j.jtype == JointType::Revolute && j.axis_kind == AxisKind::Z && j.x_tree_xz.is_some()
}

/// one modified-DH row: `T_i = Tx(a) Rx(alpha) Tz(d) Rz(theta)`; `theta` (revolute) or `d`
/// (prismatic) is the offset added to q
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MdhRow {
    /// link length a [m]
    pub a: f64,
    /// link twist alpha [rad]
    pub alpha: f64,
    /// link offset d [m]
    pub d: f64,
    /// joint angle offset theta [rad]
    pub theta: f64,
    /// revolute or prismatic
    pub jtype: JointType,
}

impl MdhRow {
    /// the fixed transform Tx(a) Rx(alpha) Tz(d) Rz(theta) (the row at q = 0)
    pub fn transform(&self) -> Se3 {
        let (sa, ca) = self.alpha.sin_cos();
        Se3::new(rotx(self.alpha) * rotz(self.theta), Vec3::new(self.a, -sa * self.d, ca * self.d))
    }
    /// the row's transform at joint value q
    pub fn transform_at(&self, q: f64) -> Se3 {
        match self.jtype {
            JointType::Revolute => MdhRow { theta: self.theta + q, ..*self }.transform(),
            JointType::Prismatic => MdhRow { d: self.d + q, ..*self }.transform(),
        }
    }
}

/// the modified-DH description of a serial chain
#[derive(Clone, Debug, PartialEq)]
pub struct Canonical {
    /// rows 1..n
    pub rows: Vec<MdhRow>,
    /// pose of DH frame 0 in the robot's base frame (identity when row 1 starts at the base)
    pub base: Se3,
    /// the robot's tool frame in DH frame `tool_body + 1`
    pub tool: Se3,
    /// body carrying the tool (as in the model)
    pub tool_body: usize,
    /// placement of DH frame 1 in the base frame at q = 0 (base * row 1)
    pub frame1: Se3,
    /// DH frame i -> the model's link frame i (constant)
    pub link_in_dh: Vec<Se3>,
    /// DH frame i -> the model's body frame i (constant, `P_i`)
    pub body_in_dh: Vec<Se3>,
}

/// a unit vector orthogonal to z, nearest to `hint` (or to x, then y, when `hint` is along z)
fn orthogonal(z: &Vec3, hint: &Vec3) -> Vec3 {
    for h in [*hint, Vec3::x(), Vec3::y()] {
        let v = h - z * z.dot(&h);
        if v.norm() > 1e-6 {
            return v.normalize();
        }
    }
    unreachable!("x and y cannot both be along z")
}

/// x axis and origin of frame i from axis i (o1, z1) and axis i + 1 (o2, z2), and the foot of
/// the normal on axis i + 1; `x_prev` picks the sign, `foot` is where the previous normal meets
/// axis i
fn common_normal(o1: &Vec3, z1: &Vec3, o2: &Vec3, z2: &Vec3, x_prev: &Vec3, foot: &Vec3) -> (Vec3, Vec3, Vec3) {
    let n = z1.cross(z2);
    let s = n.norm();
    let pick = |x: Vec3| if x.dot(x_prev) < 0.0 { -x } else { x };
    if s > PARALLEL {
        // skew or intersecting: closest points o1 + t1 z1, o2 + t2 z2
        let w = o2 - o1;
        let (b, d1, d2) = (z1.dot(z2), z1.dot(&w), z2.dot(&w));
        let den = 1.0 - b * b;
        let t1 = (d1 - b * d2) / den;
        let t2 = (b * d1 - d2) / den;
        return (pick(n / s), o1 + z1 * t1, o2 + z2 * t2);
    }
    // parallel: the perpendicular from the foot on axis i to axis i + 1
    let w = o2 - foot;
    let perp = w - z1 * z1.dot(&w);
    if perp.norm() > MEET {
        (pick(perp.normalize()), *foot, foot + perp)
    } else {
        // collinear: keep the previous x
        (orthogonal(z1, x_prev), *foot, *foot)
    }
}

/// the modified-DH description of a serial chain (joint axes read at q = 0)
pub fn derive(model: &Model) -> Result<Canonical> {
    if !model.is_chain {
        return Err(Error::Model("a DH table needs a serial chain (every joint's parent is the previous one); this model is a tree".into()));
    }
    let n = model.nv();
    // original joint (= body, at q = 0) frames in the base frame, axis lines (o_i, z_i)
    let mut jf = Vec::with_capacity(n);
    let mut x = Se3::identity();
    for j in &model.joints {
        x = x.mul(&j.x_tree);
        jf.push(x);
    }
    let z: Vec<Vec3> = jf.iter().zip(&model.joints).map(|(f, j)| (f.r * j.axis).normalize()).collect();
    let o: Vec<Vec3> = jf.iter().map(|f| f.p).collect();

    // frame 1: its x on the normal to axis 2, origin on axis 1 (nearest the base origin)
    let foot0 = o[0] - z[0] * z[0].dot(&o[0]);
    let x_hint = orthogonal(&z[0], &Vec3::x());
    let (x0, c0, mut foot) = if n > 1 { common_normal(&o[0], &z[0], &o[1], &z[1], &x_hint, &foot0) } else { (x_hint, foot0, foot0) };
    let r0 = Mat3::from_columns(&[x0, z[0].cross(&x0), z[0]]);
    // row 1 from the base when the base fits (x_base normal to axis 1, origin on the base x axis)
    let (rows0, base, frame1) = match rotx_rotz(&r0).or_else(|| (z[0].x.abs() < 1e-14).then(|| {
        let alpha = (-z[0].y).atan2(z[0].z);
        let k = rotx(alpha);
        let xk = k.transpose() * x0;
        (alpha.cos(), alpha.sin(), xk.y.atan2(xk.x))
    })) {
        Some((ca, sa, theta)) if (c0.y * ca + c0.z * sa).abs() < 1e-12 => {
            let row = MdhRow { a: c0.x, alpha: sa.atan2(ca), d: -sa * c0.y + ca * c0.z, theta, jtype: model.joints[0].jtype };
            (row, Se3::identity(), row.transform())
        }
        _ => {
            let f1 = Se3::new(r0, c0);
            (MdhRow { a: 0.0, alpha: 0.0, d: 0.0, theta: 0.0, jtype: model.joints[0].jtype }, f1, f1)
        }
    };
    let mut rows = vec![rows0];
    let mut c = vec![frame1];
    for i in 1..n {
        let prev = c[i - 1];
        let xp = prev.r.column(0).into_owned();
        // Tx(a) Rx(alpha): along the previous normal to axis i, then about it onto z_i
        let zl = prev.r.transpose() * z[i];
        let alpha = (-zl.y).atan2(zl.z);
        let a = prev.inverse().act(&foot).x;
        let k = prev.mul(&Se3::new(rotx(alpha), Vec3::new(a, 0.0, 0.0)));
        // this frame's x and origin from axis i + 1
        let (xi, ci, next_foot) = if i + 1 < n {
            common_normal(&o[i], &z[i], &o[i + 1], &z[i + 1], &xp, &foot)
        } else {
            (orthogonal(&z[i], &xp), foot, foot)
        };
        let d = (ci - k.p).dot(&z[i]);
        let xk = k.r.transpose() * xi;
        let theta = xk.y.atan2(xk.x);
        let row = MdhRow { a, alpha, d, theta, jtype: model.joints[i].jtype };
        c.push(prev.mul(&row.transform()));
        rows.push(row);
        foot = next_foot;
    }
    // P_i = C_i^-1 J_i: DH frame -> original body frame
    let body_in_dh: Vec<Se3> = c.iter().zip(&jf).map(|(ci, ji)| ci.inverse().mul(ji)).collect();
    let link_in_dh: Vec<Se3> = body_in_dh.iter().zip(&model.joints).map(|(p, j)| p.mul(&j.frame_post)).collect();
    let tool = link_in_dh[model.tool_body].mul(&model.tool);
    Ok(Canonical { rows, base, tool, tool_body: model.tool_body, frame1: c[0], link_in_dh, body_in_dh })
}

/// the same robot on its modified-DH frames (see the module notes); link frames, tool, limits,
/// friction and drives are kept, inertias re-expressed in the new body frames
pub fn canonical_model(model: &Model) -> Result<Model> {
    let k = derive(model)?;
    let mut joints = Vec::with_capacity(model.nv());
    for (i, (j, row)) in model.joints.iter().zip(&k.rows).enumerate() {
        let x_tree = if i == 0 { k.frame1 } else { row.transform() };
        let p = &k.body_in_dh[i];
        let mut c = Joint::new(&j.name, j.jtype, Vec3::z(), j.parent, x_tree);
        c.frame_post = k.link_in_dh[i];
        c.built_frame = p.mul(&j.built_frame);
        c.inertia = j.inertia.transformed(p);
        (c.q_lower, c.q_upper, c.v_max, c.tau_max) = (j.q_lower, j.q_upper, j.v_max, j.tau_max);
        (c.viscous, c.coulomb, c.coulomb_asym, c.friction_offset) = (j.viscous, j.coulomb, j.coulomb_asym, j.friction_offset);
        (c.motor_inertia, c.gear_ratio, c.active) = (j.motor_inertia, j.gear_ratio, j.active);
        joints.push(c);
    }
    let mut m = Model::new(&model.name, joints, model.base, model.tool, Some(model.tool_body))?;
    m.gravity = model.gravity;
    // the root link is in the base frame, which the rebuild keeps
    m.root_inertia = model.root_inertia;
    Ok(m)
}

/// tiny values (rounding left by a change of frames) as zero
fn snap(x: f64) -> f64 {
    if x.abs() < 1e-14 {
        0.0
    } else {
        x
    }
}

fn snap_se3(x: &Se3) -> Se3 {
    Se3::new(x.r.map(snap), x.p.map(snap))
}

/// the joints as the model was built (placements, axes, link frames and inertias in the body
/// frames it was given), undoing `canonical_model`; the joints themselves for any other model
pub fn as_built(model: &Model) -> Vec<Joint> {
    let mut out: Vec<Joint> = model.joints.clone();
    for (i, j) in model.joints.iter().enumerate() {
        let p = &j.built_frame;
        if *p == Se3::identity() {
            continue;
        }
        let before = j.parent.map(|k| model.joints[k].built_frame.inverse()).unwrap_or_else(Se3::identity);
        let b = &mut out[i];
        b.x_tree = snap_se3(&before.mul(&j.x_tree).mul(p));
        b.axis = (p.r.transpose() * j.axis).map(snap).normalize();
        b.frame_post = snap_se3(&p.inverse().mul(&j.frame_post));
        let inr = j.inertia.transformed(&p.inverse());
        b.inertia = crate::model::Inertia { mass: inr.mass, com: inr.com.map(snap), i_com: inr.i_com.map(snap) };
        b.built_frame = Se3::identity();
    }
    out
}

/// the model to run: a serial chain of revolute joints not yet on the chain kernels is rebuilt on
/// its modified-DH frames (`canonical_model`); any other model is returned as it is (trees, chains
/// with prismatic joints, which the chain kernels do not take, and chains already on them)
pub fn on_fast_kernels(model: Model) -> Model {
    let revolute = model.joints.iter().all(|j| j.jtype == JointType::Revolute);
    if !model.is_chain || !revolute || model.joints.iter().all(on_chain_kernel) {
        return model;
    }
    match canonical_model(&model) {
        Ok(m) if m.joints.iter().all(on_chain_kernel) => m,
        _ => model,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::aba::forward_dynamics;
    use crate::dynamics::coriolis::coriolis_matrix;
    use crate::dynamics::crba::mass_matrix;
    use crate::dynamics::rnea::inverse_dynamics;
    use crate::kinematics::fk::{forward_kinematics, link_frame};
    use crate::kinematics::fk_batch::fk_chain_batch;
    use crate::kinematics::jacobian::{jacobian_row_major, Frame};
    use crate::math::rpy;
    use crate::model::data::Data;
    use crate::model::Inertia;
    use crate::dynamics::options::DynOptions;
    use crate::tests::kinematics::Rng;

    /// a random inertia with a valid tensor
    fn inertia(rng: &mut Rng) -> Inertia {
        let r = rpy(rng.uniform(-3.0, 3.0), rng.uniform(-1.5, 1.5), rng.uniform(-3.0, 3.0));
        let (a, b) = (rng.uniform(0.01, 0.2), rng.uniform(0.01, 0.2));
        let c = rng.uniform((a - b).abs() + 0.005, a + b);
        let com = Vec3::new(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
        Inertia { mass: rng.uniform(0.5, 5.0), com, i_com: r * Mat3::from_diagonal(&Vec3::new(a, b, c)) * r.transpose() }
    }

    /// a random serial chain: `kinds[i]` picks joint i's placement and axis relative to the
    /// previous one: 'g' general rpy and axis, 'p' parallel (rotation about the axis only),
    /// 'i' intersecting (no offset), 'c' collinear (offset along the axis, no rotation), 'u' a
    /// URDF-style axis (x, y or z, possibly negative) with a general rpy; 'P' prismatic, general
    fn chain(seed: u64, kinds: &str) -> Model {
        let mut rng = Rng::new(seed);
        let mut joints = Vec::new();
        let mut prev_axis = Vec3::z();
        for (i, k) in kinds.chars().enumerate() {
            let ang = Vec3::new(rng.uniform(-3.0, 3.0), rng.uniform(-1.5, 1.5), rng.uniform(-3.0, 3.0));
            let p = Vec3::new(rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4), rng.uniform(-0.4, 0.4));
            let axis = Vec3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)).normalize();
            let pick = [Vec3::x(), Vec3::y(), Vec3::z(), -Vec3::x(), -Vec3::y(), -Vec3::z()][(rng.uniform(0.0, 5.999)) as usize];
            let (x, a, jt) = match k {
                'p' => (Se3::new(crate::math::rodrigues(&prev_axis, ang.x), p), prev_axis, JointType::Revolute),
                'i' => (Se3::new(rpy(ang.x, ang.y, ang.z), Vec3::zeros()), axis, JointType::Revolute),
                'c' => (Se3::new(Mat3::identity(), prev_axis * p.x), prev_axis, JointType::Revolute),
                'u' => (Se3::new(rpy(ang.x, ang.y, ang.z), p), pick, JointType::Revolute),
                'P' => (Se3::new(rpy(ang.x, ang.y, ang.z), p), axis, JointType::Prismatic),
                _ => (Se3::new(rpy(ang.x, ang.y, ang.z), p), axis, JointType::Revolute),
            };
            let mut j = Joint::new(&format!("j{i}"), jt, a, if i == 0 { None } else { Some(i - 1) }, x);
            j.inertia = inertia(&mut rng);
            (j.viscous, j.coulomb, j.motor_inertia, j.gear_ratio) = (rng.uniform(0.0, 1.0), rng.uniform(0.0, 0.5), 1e-4, 10.0);
            if jt == JointType::Prismatic {
                (j.q_lower, j.q_upper) = (-1.0, 1.0);
            }
            // a link frame other than the body frame, to check it is kept
            if i % 2 == 1 {
                j.frame_post = Se3::new(rpy(0.3, -0.2, 0.7), Vec3::new(0.05, 0.0, -0.1));
            }
            prev_axis = a;
            joints.push(j);
        }
        let base = Se3::new(rpy(0.2, -0.4, 1.1), Vec3::new(0.1, -0.2, 0.3));
        let tool = Se3::new(rpy(-0.5, 0.1, 0.3), Vec3::new(0.0, 0.05, 0.12));
        Model::new("chain", joints, base, tool, None).unwrap()
    }

    fn max_diff(a: &[f64], b: &[f64]) -> f64 {
        a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
    }

    fn pose(x: &Se3) -> Vec<f64> {
        let mut v = vec![0.0; 16];
        x.write_row_major(&mut v);
        v
    }

    /// link frames, tool, Jacobian, batched FK, RNEA, CRBA, ABA and Coriolis of `a` and `b` agree
    fn same_robot(a: &Model, b: &Model, seed: u64) {
        let n = a.nv();
        let mut rng = Rng::new(seed);
        let (mut da, mut db) = (Data::new(a), Data::new(b));
        for _ in 0..20 {
            let q: Vec<f64> = (0..n).map(|i| if a.joints[i].jtype == JointType::Prismatic { rng.uniform(-1.0, 1.0) } else { rng.uniform(-3.2, 3.2) }).collect();
            let qd: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
            let qdd: Vec<f64> = (0..n).map(|_| rng.uniform(-3.0, 3.0)).collect();
            forward_kinematics(a, &mut da, &q);
            forward_kinematics(b, &mut db, &q);
            for i in 0..n {
                let e = max_diff(&pose(&link_frame(a, &da, i)), &pose(&link_frame(b, &db, i)));
                assert!(e < 1e-12, "link frame {i}: {e}");
            }
            assert!(max_diff(&pose(&da.o_tool), &pose(&db.o_tool)) < 1e-12);
            for frame in [Frame::Base, Frame::Tool] {
                let (mut ja, mut jb) = (vec![0.0; 6 * n], vec![0.0; 6 * n]);
                jacobian_row_major(a, &mut da, &q, frame, &mut ja);
                jacobian_row_major(b, &mut db, &q, frame, &mut jb);
                assert!(max_diff(&ja, &jb) < 1e-12, "jacobian {}", max_diff(&ja, &jb));
            }
            let (mut fa, mut fb) = (vec![0.0; 16], vec![0.0; 16]);
            fk_chain_batch(a, &q, &mut fa);
            fk_chain_batch(b, &q, &mut fb);
            assert!(max_diff(&fa, &fb) < 1e-12, "batched fk {}", max_diff(&fa, &fb));
            for opts in [DynOptions::new(a), DynOptions::rigid(a)] {
                let (mut ta, mut tb) = (vec![0.0; n], vec![0.0; n]);
                inverse_dynamics(a, &mut da, &q, &qd, &qdd, &opts, None, &mut ta);
                inverse_dynamics(b, &mut db, &q, &qd, &qdd, &opts, None, &mut tb);
                assert!(max_diff(&ta, &tb) < 1e-12 * (1.0 + ta.iter().fold(0.0f64, |m, v| m.max(v.abs()))), "rnea {}", max_diff(&ta, &tb));
                let (mut aa, mut ab) = (vec![0.0; n], vec![0.0; n]);
                forward_dynamics(a, &mut da, &q, &qd, &ta, &opts, None, &mut aa).unwrap();
                forward_dynamics(b, &mut db, &q, &qd, &ta, &opts, None, &mut ab).unwrap();
                assert!(max_diff(&aa, &ab) < 1e-10, "aba {}", max_diff(&aa, &ab));
                assert!(max_diff(&ab, &qdd) < 1e-9, "aba o rnea {}", max_diff(&ab, &qdd));
            }
            mass_matrix(a, &mut da, &q, true);
            mass_matrix(b, &mut db, &q, true);
            assert!(max_diff(da.mass.as_slice(), db.mass.as_slice()) < 1e-12, "crba {}", max_diff(da.mass.as_slice(), db.mass.as_slice()));
            coriolis_matrix(a, &mut da, &q, &qd);
            coriolis_matrix(b, &mut db, &q, &qd);
            assert!(max_diff(da.coriolis.as_slice(), db.coriolis.as_slice()) < 1e-12, "coriolis");
        }
    }

    /// the table's own forward kinematics: base * T_1(q_1) ... T_n(q_n) * tool
    fn table_fk(k: &Canonical, q: &[f64]) -> Se3 {
        let mut x = k.base;
        for (r, &v) in k.rows.iter().zip(q) {
            x = x.mul(&r.transform_at(v));
        }
        x.mul(&k.tool)
    }

    #[test]
    fn random_rpy_chains_run_on_the_chain_kernels_and_agree() {
        for (seed, kinds) in [(1, "gggggg"), (2, "ggggggg"), (3, "gpppgg"), (4, "giigig"), (5, "gcpgcg"), (6, "uuuuuu"), (7, "uppuiu"), (8, "ggg"), (9, "g"), (10, "gggggggggg")] {
            let m = chain(seed, kinds);
            let c = canonical_model(&m).unwrap();
            assert!(c.joints.iter().all(on_chain_kernel), "{kinds}: a joint is not on the chain kernels");
            assert!(c.rz_chain().is_some(), "{kinds}: no chain kernel");
            same_robot(&m, &c, seed);
            // on_fast_kernels converts these and leaves the result alone
            let f = on_fast_kernels(m.clone());
            assert!(f.joints.iter().all(on_chain_kernel));
            assert!(on_fast_kernels(f.clone()).joints.iter().zip(&f.joints).all(|(a, b)| a.x_tree == b.x_tree));
        }
    }

    #[test]
    fn the_model_describes_itself_as_built() {
        let m = chain(31, "gpiguu");
        let c = canonical_model(&m).unwrap();
        for (a, b) in as_built(&c).iter().zip(&m.joints) {
            assert!(max_diff(&pose(&a.x_tree), &pose(&b.x_tree)) < 1e-12);
            assert!(max_diff(&pose(&a.frame_post), &pose(&b.frame_post)) < 1e-12);
            assert!((a.axis - b.axis).amax() < 1e-12 && (a.inertia.com - b.inertia.com).amax() < 1e-12 && (a.inertia.i_com - b.inertia.i_com).amax() < 1e-12);
        }
        // rebuilt from that description, it is the same robot on the same kernels
        let again = Model::new("again", as_built(&c), c.base, c.tool, Some(c.tool_body)).unwrap();
        same_robot(&on_fast_kernels(again), &m, 32);
    }

    #[test]
    fn prismatic_chains_convert_correctly_and_keep_the_general_path() {
        for (seed, kinds) in [(11, "gPgggg"), (12, "Pgpg"), (13, "gggP")] {
            let m = chain(seed, kinds);
            let c = canonical_model(&m).unwrap();
            same_robot(&m, &c, seed);
            // not converted by the hook: the chain kernels are revolute-only
            assert!(on_fast_kernels(m.clone()).joints.iter().zip(&m.joints).all(|(a, b)| a.x_tree == b.x_tree));
        }
    }

    #[test]
    fn the_table_reproduces_the_robot() {
        for (seed, kinds) in [(21, "gggggg"), (22, "gPpgig"), (23, "uuuuuuu"), (24, "gcg")] {
            let m = chain(seed, kinds);
            let k = derive(&m).unwrap();
            let mut rng = Rng::new(seed);
            let mut d = Data::new(&m);
            for _ in 0..10 {
                let q: Vec<f64> = (0..m.nv()).map(|_| rng.uniform(-1.0, 1.0)).collect();
                forward_kinematics(&m, &mut d, &q);
                let t = m.base.inverse().mul(&d.o_tool);
                assert!(max_diff(&pose(&table_fk(&k, &q)), &pose(&t)) < 1e-12);
            }
        }
    }

    #[test]
    fn a_dh_arm_gives_back_its_table() {
        // the Panda's modified-DH table (Gaz et al. 2019), frame 7 to the flange in the tool
        let rows = [(0.0, 0.0, 0.333), (0.0, -1.5707963267948966, 0.0), (0.0, 1.5707963267948966, 0.316), (0.0825, 1.5707963267948966, 0.0), (-0.0825, -1.5707963267948966, 0.384), (0.0, 1.5707963267948966, 0.0), (0.088, 1.5707963267948966, 0.0)];
        let links: Vec<crate::model::dh::DhLink> = rows.iter().map(|&(a, al, d)| crate::model::dh::DhLink::revolute(a, al, d, 0.0)).collect();
        let m = crate::model::dh::model_from_dh("panda", &links, crate::model::dh::Convention::Modified, Se3::identity(), Se3::identity()).unwrap();
        let k = derive(&m).unwrap();
        assert_eq!(k.base, Se3::identity());
        for (r, &(a, al, d)) in k.rows.iter().zip(&rows) {
            assert!((r.a - a).abs() < 1e-14 && (r.alpha - al).abs() < 1e-14 && (r.d - d).abs() < 1e-14 && r.theta.abs() < 1e-14, "{r:?}");
        }
        // a DH arm is already on the chain kernels: the hook leaves it as it is
        assert!(on_fast_kernels(m.clone()).joints.iter().zip(&m.joints).all(|(a, b)| a.x_tree == b.x_tree));
    }

    #[test]
    fn rotx_rotz_reads_its_angles() {
        let (ca, sa, t) = rotx_rotz(&(rotx(0.7) * rotz(-2.1))).unwrap();
        assert!((ca - 0.7f64.cos()).abs() < 1e-15 && (sa - 0.7f64.sin()).abs() < 1e-15 && (t + 2.1).abs() < 1e-14);
        assert!(rotx_rotz(&rpy(0.1, 0.2, 0.3)).is_none());
        assert_eq!(rotx_rotz(&rotx(0.4)).unwrap().2, 0.0);
    }
}
