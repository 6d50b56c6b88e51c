//! Distance Jacobians: row k = d(d_k)/dq = n_k^T (J_B(p_B) - J_A(p_A)), with J_X(p) the linear
//! velocity Jacobian of the point p fixed to body X (columns z_j x (p - o_j) for a revolute
//! joint j that moves X, z_j for a prismatic one, 0 for the world). The witness points move with
//! their bodies; for smooth convex shapes this is the exact derivative of the distance.
//!
//! Each joint's column is read off its axis line once per call: by the scalar triple product,
//! n . (z x (p - o)) = z . (p x n) + n . (o x z), so with a revolute joint's (u, m) = (z, o x z)
//! (the axis' Plücker coordinates: direction and moment) and a prismatic one's (0, z) its entry
//! for the pair (p, n) is u . (p x n) + m . n: one cross product per witness point, two dot
//! products per joint.
use crate::collision::distance::DISTANCE_LEN;
use crate::collision::geometry::GeometryModel;
use crate::math::Vec3;
use crate::model::data::Data;
use crate::model::{JointType, Model};

/// joints whose axis lines are kept on the stack (a longer chain forms them per pair)
const LINES: usize = 32;

/// joint j's axis line (u, m) in the world (forward kinematics in `data`)
#[inline]
fn axis_line(model: &Model, data: &Data, j: usize) -> (Vec3, Vec3) {
    let x = &data.kinematics.o_mi[j];
    let z = x.r * model.joints[j].axis;
    match model.joints[j].jtype {
        JointType::Revolute => (z, x.p.cross(&z)),
        JointType::Prismatic => (Vec3::zeros(), z),
    }
}

/// add sign * n^T J_body(p) to `row` (n floats), the joints' lines from `line(j)`
#[inline]
fn add_point_rate(model: &Model, body: Option<usize>, p: &Vec3, n: &Vec3, sign: f64, row: &mut [f64], line: impl Fn(usize) -> (Vec3, Vec3)) {
    let Some(b) = body else { return };
    let c = p.cross(n);
    for &j in &model.support[b] {
        let (u, m) = line(j);
        row[j] += sign * (u.dot(&c) + m.dot(n));
    }
}

/// the distance Jacobian (pairs x n, row-major) from the distances `dist` of `compute_distances`
/// at the same configuration (its forward kinematics still in `data`)
pub fn distance_jacobian(model: &Model, data: &Data, geom: &GeometryModel, dist: &[f64], out: &mut [f64]) {
    let n = model.nv();
    out.fill(0.0);
    // the joints' axis lines once (on the stack), or per pair for a chain longer than LINES
    let mut lines = [(Vec3::zeros(), Vec3::zeros()); LINES];
    for (j, l) in lines.iter_mut().enumerate().take(n) {
        *l = axis_line(model, data, j);
    }
    let line = |j: usize| if n <= LINES { lines[j] } else { axis_line(model, data, j) };
    for (k, &(a, b)) in geom.pairs.iter().enumerate() {
        let r = &dist[k * DISTANCE_LEN..(k + 1) * DISTANCE_LEN];
        let p_a = Vec3::new(r[1], r[2], r[3]);
        let p_b = Vec3::new(r[4], r[5], r[6]);
        let nrm = Vec3::new(r[7], r[8], r[9]);
        let row = &mut out[k * n..(k + 1) * n];
        add_point_rate(model, geom.objects[b].body, &p_b, &nrm, 1.0, row, line);
        add_point_rate(model, geom.objects[a].body, &p_a, &nrm, -1.0, row, line);
    }
}
