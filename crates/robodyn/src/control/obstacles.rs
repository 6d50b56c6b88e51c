//! The obstacle task of resolved-acceleration control: a second-priority task below the tool
//! task (Nakamura, Hanafusa & Yoshikawa 1987), one row per collision pair that would close too
//! fast.
//!
//! For pair k at distance d_k with gradient J_d,k = d(d_k)/dq (`collision::distance_jacobian`),
//! d_dot_k = J_d,k qd and, with the drift term J_d_dot,k qd neglected (it is of order
//! |v|^2 / r at the witness points, small beside the damper at the speeds of a tool task),
//! d_ddot_k = J_d,k qdd. Inside the influence distance d_i the acceleration-level velocity
//! damper (Faverjon & Tournassoud 1987, written for accelerations)
//!
//!   d_ddot_k >= a_k = -k_p (d_k - d_s) - k_d d_dot_k
//!
//! keeps d_k above the safety distance d_s for a critically damped pair (k_d = 2 sqrt(k_p)).
//! The correction dq of the tool-and-posture acceleration qdd_0 stays in the tool task's null
//! space, dq = N_1 v with N_1 = I - J# J, and is the smallest that meets the dampers:
//!
//!   min 1/2 |dq|^2  s.t.  G dq >= r,  G = J_d,C N_1 (rows N_1 J_d,k^T: N_1 is symmetric),
//!   r_k = a_k - J_d,k qdd_0,  C = the pairs inside d_i,
//!
//! solved through its dual, min 1/2 mu^T (G G^T + lambda_o^2 I) mu - r^T mu over mu >= 0, by
//! projected Gauss-Seidel, then dq = G^T mu (lambda_o > 0 regularises rows that depend on each
//! other, as the damped pseudo-inverse does). Only the binding pairs get mu_k > 0: a pair that
//! the others' correction already clears is left alone (an equality per pair would fight over
//! the one spare motion of a 7-joint arm). No allocation after the first call: the buffers
//! live in `ObstacleWork`.
use crate::collision::{compute_distances, distance_jacobian, GeometryModel, DISTANCE_LEN};
use crate::error::{Error, Result};
use crate::math::Se3;
use crate::model::data::Data;
use crate::model::Model;
use std::sync::Arc;

/// the most projected Gauss-Seidel sweeps per evaluation
const SWEEPS: usize = 200;

/// the obstacle task's parameters and its geometry (robot objects, obstacles, pairs)
#[derive(Clone, Debug)]
pub struct ObstacleTask {
    /// the objects and pairs (the robot's own and robot x obstacles), on the controller's model
    pub geom: Arc<GeometryModel>,
    /// safety distance d_s [m]: the damper keeps d_k >= d_s
    pub safety: f64,
    /// influence distance d_i [m]: pairs farther than this are left alone
    pub influence: f64,
    /// damper stiffness k_p [1/s^2] and damping k_d [1/s]
    pub kp: f64,
    pub kd: f64,
    /// damping lambda_o of the dual (G G^T + lambda_o^2 I), in the rows' units [m/rad]
    pub damping: f64,
}

impl ObstacleTask {
    /// check the parameters and that every object's body exists in `model`
    pub fn check(&self, model: &Model) -> Result<()> {
        let bad = |detail: String| Err(Error::OutOfRange { what: "obstacle task".into(), detail });
        if !(self.safety >= 0.0 && self.safety.is_finite()) {
            return bad(format!("safety must be >= 0 m, got {}", self.safety));
        }
        if !(self.influence > self.safety && self.influence.is_finite()) {
            return bad(format!("influence must be finite and > safety ({} m), got {}", self.safety, self.influence));
        }
        for (w, v) in [("kp", self.kp), ("kd", self.kd), ("damping", self.damping)] {
            if !(v >= 0.0 && v.is_finite()) {
                return bad(format!("{w} must be >= 0, got {v}"));
            }
        }
        if self.damping == 0.0 {
            return bad("damping must be > 0 (the pairs' rows are often dependent)".into());
        }
        let n = model.nv();
        if let Some(o) = self.geom.objects.iter().find(|o| o.body.is_some_and(|b| b >= n)) {
            return Err(Error::Dimension { what: format!("body of collision object '{}'", o.name), expected: format!("a joint index < {n}"), got: format!("{:?}", o.body) });
        }
        Ok(())
    }

    /// the work buffers for a model of n joints
    pub fn work(&self, n: usize) -> ObstacleWork {
        let p = self.geom.pairs.len();
        ObstacleWork {
            poses: Vec::with_capacity(self.geom.objects.len()),
            dist: vec![0.0; p * DISTANCE_LEN],
            jd: vec![0.0; p * n],
            g: vec![0.0; p * n],
            a: vec![0.0; p],
            active: Vec::with_capacity(p),
            r: vec![0.0; p],
            mu: vec![0.0; p],
            h: vec![0.0; p * p],
            closest: (f64::INFINITY, -1.0),
        }
    }
}

/// buffers of the obstacle task (P pairs, n joints)
#[derive(Clone, Debug)]
pub struct ObstacleWork {
    /// object poses (objects)
    poses: Vec<Se3>,
    /// per pair [d, p_a, p_b, normal] (P x DISTANCE_LEN)
    dist: Vec<f64>,
    /// distance Jacobian J_d (P x n, row-major)
    jd: Vec<f64>,
    /// projected rows N_1 J_d,k^T of the candidates (|C| x n)
    g: Vec<f64>,
    /// the damper bound a_k per pair (P)
    a: Vec<f64>,
    /// the candidates C (pair indexes inside the influence distance)
    active: Vec<usize>,
    /// r_k = a_k - J_d,k qdd_0 and the dual variables mu_k of the candidates (|C|)
    r: Vec<f64>,
    mu: Vec<f64>,
    /// H = G G^T + lambda_o^2 I (|C| x |C|)
    h: Vec<f64>,
    /// (smallest distance [m], its pair index or -1) at the last evaluation
    pub closest: (f64, f64),
}

/// J_d,k . v for pair k (n joints)
#[inline]
fn row_dot(jd: &[f64], k: usize, n: usize, v: &[f64]) -> f64 {
    jd[k * n..(k + 1) * n].iter().zip(v).map(|(x, y)| x * y).sum()
}

impl ObstacleTask {
    /// the distances, their Jacobian, the damper bounds a_k and the closest pair at (q, qd)
    pub fn measure(&self, model: &Model, data: &mut Data, w: &mut ObstacleWork, q: &[f64], qd: &[f64]) -> Result<()> {
        let (n, p) = (model.nv(), self.geom.pairs.len());
        compute_distances(model, data, &self.geom, q, &mut w.poses, &mut w.dist)?;
        distance_jacobian(model, data, &self.geom, &w.dist, &mut w.jd);
        // the damper bounds a_k and the closest pair
        w.closest = (f64::INFINITY, -1.0);
        for k in 0..p {
            let d = w.dist[k * DISTANCE_LEN];
            if d < w.closest.0 {
                w.closest = (d, k as f64);
            }
            w.a[k] = -self.kp * (d - self.safety) - self.kd * row_dot(&w.jd, k, n, qd);
        }
        Ok(())
    }

    /// correct `qdd` (n; in: qdd_0 of the tool task and posture, out: with the obstacle task)
    /// after `measure`; `project(v)` applies the tool task's null-space projector N_1 in place
    pub fn apply(&self, w: &mut ObstacleWork, n: usize, qdd: &mut [f64], project: impl Fn(&mut [f64])) {
        let p = self.geom.pairs.len();
        // the candidates C (inside the influence distance), their projected rows and r_k
        w.active.clear();
        let mut need = false;
        for k in 0..p {
            if w.dist[k * DISTANCE_LEN] < self.influence {
                let s = w.active.len();
                w.active.push(k);
                let g = &mut w.g[s * n..(s + 1) * n];
                g.copy_from_slice(&w.jd[k * n..(k + 1) * n]);
                project(g);
                w.r[s] = w.a[k] - row_dot(&w.jd, k, n, qdd);
                need |= w.r[s] > 0.0;
            }
        }
        if !need {
            return;
        }
        let m = w.active.len();
        self.dual(w, n, m);
        // dq = G^T mu
        for (s, mu) in w.mu[..m].iter().enumerate() {
            if *mu != 0.0 {
                for i in 0..n {
                    qdd[i] += mu * w.g[s * n + i];
                }
            }
        }
    }

    /// mu >= 0 minimising 1/2 mu^T H mu - r^T mu, H = G G^T + lambda_o^2 I (m x m), by projected
    /// Gauss-Seidel sweeps until no mu_k moves by more than 1e-12 of the largest
    fn dual(&self, w: &mut ObstacleWork, n: usize, m: usize) {
        let lam2 = self.damping * self.damping;
        for a in 0..m {
            for b in a..m {
                let v: f64 = (0..n).map(|i| w.g[a * n + i] * w.g[b * n + i]).sum::<f64>() + if a == b { lam2 } else { 0.0 };
                w.h[a * m + b] = v;
                w.h[b * m + a] = v;
            }
        }
        w.mu[..m].fill(0.0);
        for _ in 0..SWEEPS {
            let (mut moved, mut big) = (0.0f64, 0.0f64);
            for a in 0..m {
                let hmu: f64 = (0..m).map(|b| w.h[a * m + b] * w.mu[b]).sum();
                let new = (w.mu[a] + (w.r[a] - hmu) / w.h[a * m + a]).max(0.0);
                moved = moved.max((new - w.mu[a]).abs());
                big = big.max(new);
                w.mu[a] = new;
            }
            if moved <= 1e-12 * big {
                break;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::{GeometryObject, Shape};
    use crate::math::{Mat3, Vec3};
    use crate::model::dh::{model_from_dh, Convention, DhLink};

    /// a planar 2R arm (links 1 m) with a ball of 0.1 m at the tip of link 2 and a world ball
    /// of 0.1 m at `obstacle`
    fn setup(obstacle: Vec3) -> (Model, ObstacleTask) {
        let rod = || {
            let mut l = DhLink::revolute(1.0, 0.0, 0.0, 0.0);
            l.mass = 1.0;
            l.inertia = Mat3::from_diagonal(&Vec3::new(0.0, 0.1, 0.1));
            l
        };
        let m = model_from_dh("2R", &[rod(), rod()], Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
        let mut g = GeometryModel::new();
        let ball = |name: &str, link: &str, body, p: Vec3| GeometryObject {
            name: name.into(), link: link.into(), body, placement: Se3::from_translation(p), in_body: Se3::identity(), shape: Arc::new(Shape::sphere(0.1).unwrap()),
        };
        g.add(&m, ball("tip", "link2", Some(1), Vec3::zeros())).unwrap();
        g.add(&m, ball("post", "world", None, obstacle)).unwrap();
        g.set_pairs(vec![(0, 1)]).unwrap();
        (m, ObstacleTask { geom: Arc::new(g), safety: 0.05, influence: 0.3, kp: 25.0, kd: 10.0, damping: 1e-6 })
    }

    #[test]
    fn the_binding_damper_is_met_with_the_smallest_correction() {
        // the tip at (2, 0) moves toward a post at (2, 0.3): d = 0.1, d_dot = 0.5 m/s
        let (m, task) = setup(Vec3::new(2.0, 0.3, 0.0));
        let mut data = Data::new(&m);
        let mut w = task.work(2);
        let (q, qd) = ([0.0, 0.0], [0.25, 0.0]);
        task.measure(&m, &mut data, &mut w, &q, &qd).unwrap();
        let d = w.dist[0];
        assert!((d - 0.1).abs() < 1e-12 && w.closest == (d, 0.0));
        let rate = row_dot(&w.jd, 0, 2, &qd);
        assert!((rate + 0.5).abs() < 1e-12, "{rate}");
        // a = -25 (0.1 - 0.05) - 10 (-0.5) = 3.75 m/s^2 away: qdd = 0 violates it
        assert!((w.a[0] - 3.75).abs() < 1e-12);
        let mut qdd = [0.0, 0.0];
        task.apply(&mut w, 2, &mut qdd, |_| {});
        // met (to the damping), and along the gradient: the minimum-norm correction
        assert!((row_dot(&w.jd, 0, 2, &qdd) - 3.75).abs() < 1e-9, "{qdd:?}");
        let g = [w.jd[0], w.jd[1]];
        assert!((qdd[0] * g[1] - qdd[1] * g[0]).abs() < 1e-12);
        // moving away fast enough: no correction
        let qd = [-0.25, 0.0];
        task.measure(&m, &mut data, &mut w, &q, &qd).unwrap();
        let mut qdd = [0.3, -0.1];
        task.apply(&mut w, 2, &mut qdd, |_| {});
        assert_eq!(qdd, [0.3, -0.1]);
    }

    #[test]
    fn pairs_outside_the_influence_and_projected_rows_are_left_alone() {
        // far post: nothing to do, even moving toward it
        let (m, task) = setup(Vec3::new(2.0, 1.0, 0.0));
        let mut data = Data::new(&m);
        let mut w = task.work(2);
        task.measure(&m, &mut data, &mut w, &[0.0, 0.0], &[0.25, 0.0]).unwrap();
        let mut qdd = [0.0, 0.0];
        task.apply(&mut w, 2, &mut qdd, |_| {});
        assert_eq!(qdd, [0.0, 0.0]);
        // a null space that holds no motion: the correction is zero too (no blow-up)
        let (m, task) = setup(Vec3::new(2.0, 0.3, 0.0));
        let mut w = task.work(2);
        task.measure(&m, &mut data, &mut w, &[0.0, 0.0], &[0.25, 0.0]).unwrap();
        task.apply(&mut w, 2, &mut qdd, |v| v.fill(0.0));
        assert_eq!(qdd, [0.0, 0.0]);
    }
}
