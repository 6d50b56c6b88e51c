//! Two cylinders whose closest points are off their sides (a rim, an end face): the candidate
//! closest points of the features the capsules' closed form points to (rim to rim, rim to side,
//! end face to rim), found by Newton's method on the features' angles, and accepted only on a
//! certificate: the plane of their normal separates the cylinders up to `tol`, so the distance
//! lies between that plane's gap and |p_b - p_a| (van den Bergen 2003, sect. 4.3.5, with the
//! support maps in closed form). Uncertified pairs go on to GJK. Everything is in one frame, the
//! caller's (the world).
use crate::math::{Mat3, Vec3};

/// a rim: the circle of `radius` about `centre` in the plane of the unit vectors `e1`, `e2`
#[derive(Clone, Copy, Debug)]
struct Circle {
    centre: Vec3,
    e1: Vec3,
    e2: Vec3,
    radius: f64,
}

/// a cylinder's side: the points within `radius` of the segment centre + t axis, |t| <= half_length
#[derive(Clone, Copy, Debug)]
struct Side {
    centre: Vec3,
    axis: Vec3,
    radius: f64,
    half_length: f64,
}

/// a cylinder (radius, half length) at pose (r, p) in the common frame
#[derive(Clone, Copy, Debug)]
pub struct Cylinder {
    /// [m]
    pub radius: f64,
    /// [m]
    pub half_length: f64,
    /// its axes in the common frame
    pub r: Mat3,
    /// its centre in the common frame
    pub p: Vec3,
}

impl Cylinder {
    /// the rim at end `sign` (+1: +z)
    #[inline]
    fn rim(&self, sign: f64) -> Circle {
        let z = self.r.column(2).into_owned();
        Circle { centre: self.p + z * (sign * self.half_length), e1: self.r.column(0).into_owned(), e2: self.r.column(1).into_owned(), radius: self.radius }
    }

    #[inline]
    fn side(&self) -> Side {
        Side { centre: self.p, axis: self.r.column(2).into_owned(), radius: self.radius, half_length: self.half_length }
    }

    /// the point farthest along `u`
    #[inline]
    fn support(&self, u: &Vec3) -> Vec3 {
        let l = self.r.tr_mul(u);
        let rho = (l.x * l.x + l.y * l.y).sqrt();
        let k = if rho > 0.0 { self.radius / rho } else { 0.0 };
        self.p + self.r * Vec3::new(l.x * k, l.y * k, self.half_length.copysign(l.z))
    }

    /// the end (+1 or -1) nearest the point x, and whether x is beyond that end
    #[inline]
    fn end(&self, x: &Vec3) -> (f64, bool) {
        let t = (x - self.p).dot(&self.r.column(2));
        (1f64.copysign(t), t.abs() >= self.half_length)
    }
}

/// the unit vector of the circle's plane nearest the direction u (None when u is normal to it)
#[inline]
fn in_plane(c: &Circle, u: &Vec3) -> Option<(f64, f64)> {
    let (x, y) = (u.dot(&c.e1), u.dot(&c.e2));
    let l = (x * x + y * y).sqrt();
    (l > 1e-9 * u.norm()).then(|| (x / l, y / l))
}

/// the circle's point at (cos, sin) and its derivative along the angle
#[inline]
fn at(c: &Circle, cs: (f64, f64)) -> (Vec3, Vec3) {
    let radial = c.e1 * cs.0 + c.e2 * cs.1;
    (c.centre + radial * c.radius, (c.e2 * cs.0 - c.e1 * cs.1) * c.radius)
}

/// turn (cos, sin) by the angle 2 atan(d / 2) = d - d^3 / 12 + ...: the rotation whose
/// half-angle tangent is t = d / 2, cos = (1 - t^2) / (1 + t^2), sin = 2 t / (1 + t^2) (the
/// rational parametrisation of the circle), so the pair stays unit with one division and no
/// square root; a Newton step so shortened still converges quadratically, and a long one
/// (far from the minimum) turns by less than pi
#[inline]
fn turn(cs: (f64, f64), d: f64) -> (f64, f64) {
    let t = 0.5 * d;
    let k = 1.0 / (1.0 + t * t);
    let (c, s) = ((1.0 - t * t) * k, 2.0 * t * k);
    (cs.0 * c - cs.1 * s, cs.1 * c + cs.0 * s)
}

/// at most this many Newton steps (from the capsules' points 3-5 suffice)
const NEWTON_STEPS: usize = 16;

/// Newton stops after a step below this [rad]: convergence is quadratic, so the angles are then
/// within about its square (1e-12 rad, 1e-13 m on a rim of 0.1 m; the certificate decides the
/// distance in any case)
const LAST_STEP: f64 = 1e-6;

/// the closest points of two circles by Newton's method on their angles, from the points of
/// each nearest the direction towards `ga` / `gb` (guesses of the other's point)
fn rim_rim(a: &Circle, b: &Circle, ga: &Vec3, gb: &Vec3) -> Option<(Vec3, Vec3)> {
    let mut ua = in_plane(a, &(gb - a.centre))?;
    let mut ub = in_plane(b, &(at(a, ua).0 - b.centre)).or_else(|| in_plane(b, &(ga - b.centre)))?;
    for _ in 0..NEWTON_STEPS {
        let ((p, dp), (q, dq)) = (at(a, ua), at(b, ub));
        let w = p - q;
        // f = |w|^2 / 2: gradient and Hessian in the two angles (p'' = -(p - centre), |p'| = radius)
        let g = [w.dot(&dp), -w.dot(&dq)];
        let h00 = a.radius * a.radius - w.dot(&(p - a.centre));
        let h11 = b.radius * b.radius + w.dot(&(q - b.centre));
        let h01 = -dp.dot(&dq);
        let det = h00 * h11 - h01 * h01;
        let (da, db) = if h00 > 0.0 && det > 0.0 {
            let k = 1.0 / det;
            ((g[1] * h01 - g[0] * h11) * k, (g[0] * h01 - g[1] * h00) * k)
        } else {
            // not convex here: a gradient step
            let k = w.norm();
            (-g[0] / (a.radius * (a.radius + k)), -g[1] / (b.radius * (b.radius + k)))
        };
        ua = turn(ua, da);
        ub = turn(ub, db);
        if da.abs() + db.abs() < LAST_STEP {
            break;
        }
    }
    Some((at(a, ua).0, at(b, ub).0))
}

/// the closest points of a circle and a cylinder's side, by Newton's method on the angle
/// (None where the circle cuts into the side)
fn rim_side(a: &Circle, b: &Side, gb: &Vec3) -> Option<(Vec3, Vec3)> {
    let off = |u: Vec3| u - b.axis * u.dot(&b.axis);
    let mut ua = in_plane(a, &(gb - a.centre))?;
    for _ in 0..NEWTON_STEPS {
        let (p, dp) = at(a, ua);
        // f = |off(p - o)|^2 / 2, off the projection normal to the axis
        let w = off(p - b.centre);
        let g = w.dot(&dp);
        let h = off(dp).norm_squared() - w.dot(&(p - a.centre));
        let d = if h > 0.0 { -g / h } else { -g / (a.radius * (a.radius + w.norm())) };
        ua = turn(ua, d);
        if d.abs() < LAST_STEP {
            break;
        }
    }
    // the side's point: radially out from the axis point nearest p (clamped to the ends: then
    // on the end's rim, still a point of the cylinder)
    let p = at(a, ua).0;
    let foot = b.centre + b.axis * (p - b.centre).dot(&b.axis).clamp(-b.half_length, b.half_length);
    let u = off(p - foot);
    let l = u.norm();
    (l > b.radius).then(|| (p, foot + u * (b.radius / l)))
}

/// the point of a circle nearest the end face of `b` at end `sign`, and its foot on that face
/// (clamped into the face)
fn face_rim(b: &Cylinder, sign: f64, a: &Circle) -> Option<(Vec3, Vec3)> {
    let n = b.r.column(2).into_owned() * sign;
    let centre = b.p + n * b.half_length;
    let (c, s) = in_plane(a, &-n)?;
    let p = at(a, (c, s)).0;
    let h = (p - centre).dot(&n);
    if h <= 0.0 {
        return None;
    }
    let flat = p - n * h - centre;
    let l = flat.norm();
    let foot = if l > b.radius { centre + flat * (b.radius / l) } else { centre + flat };
    Some((p, foot))
}

/// the distance of two cylinders (poses in one frame) with witness points (in that frame),
/// where a candidate of the features that the guesses (`ga` on A, `gb` on B: the capsules'
/// closest points) point to is certified to `tol` [m] by a separating plane; None otherwise
pub fn cylinder_pair(a: &Cylinder, b: &Cylinder, ga: &Vec3, gb: &Vec3, tol: f64) -> Option<(f64, Vec3, Vec3)> {
    let ((sa, end_a), (sb, end_b)) = (a.end(ga), b.end(gb));
    let (ra, rb) = (a.rim(sa), b.rim(sb));
    let mut best: Option<(f64, Vec3, Vec3)> = None;
    // the features the capsules point to first
    let rim_rim_ = || rim_rim(&ra, &rb, ga, gb);
    let rim_a_side_b = || rim_side(&ra, &b.side(), gb);
    let rim_b_side_a = || rim_side(&rb, &a.side(), ga).map(|(p, q)| (q, p));
    match (end_a, end_b) {
        (true, true) => nearer(&mut best, rim_rim_()),
        (true, false) => nearer(&mut best, rim_a_side_b()),
        (false, true) => nearer(&mut best, rim_b_side_a()),
        (false, false) => {}
    }
    if let Some(r) = certified(a, b, best, tol) {
        return Some(r);
    }
    // the first restart right away (the commonest miss: a rim pair on another local minimum)
    if let Some(r) = (RESTARTS > 0).then(|| restart(a, b, &mut best, tol)).flatten() {
        return Some(r);
    }
    // then the others, and the end faces against the other's rim
    match (end_a, end_b) {
        (true, true) => {
            nearer(&mut best, rim_a_side_b());
            nearer(&mut best, rim_b_side_a());
        }
        (true, false) | (false, true) => {
            nearer(&mut best, rim_rim_());
            nearer(&mut best, if end_a { rim_b_side_a() } else { rim_a_side_b() });
        }
        (false, false) => {}
    }
    nearer(&mut best, face_rim(b, sb, &ra));
    nearer(&mut best, face_rim(a, sa, &rb).map(|(p, q)| (q, p)));
    if let Some(r) = certified(a, b, best, tol) {
        return Some(r);
    }
    (1..RESTARTS).find_map(|_| restart(a, b, &mut best, tol))
}

/// a rim pair whose Newton ended on another local minimum of the circles' distance (they have
/// up to four): again from the support points along the best candidate's normal (the points the
/// separating-plane test found beyond that plane: a GJK step's new vertices), kept if nearer;
/// the best candidate if certified
fn restart(a: &Cylinder, b: &Cylinder, best: &mut Option<(f64, Vec3, Vec3)>, tol: f64) -> Option<(f64, Vec3, Vec3)> {
    let (d, pa, pb) = (*best)?;
    let n = (pb - pa) / d;
    let (ga, gb) = (a.support(&n), b.support(&-n));
    let (ra, rb) = (a.rim(a.end(&ga).0), b.rim(b.end(&gb).0));
    nearer(best, rim_rim(&ra, &rb, &ga, &gb));
    certified(a, b, *best, tol)
}

/// restarts of the rim pair's Newton from the support points (then GJK): the first after the
/// first candidate, the others after all the features
const RESTARTS: usize = 2;

/// keep the candidate (p_a, p_b) in `best` if it is nearer
#[inline]
fn nearer(best: &mut Option<(f64, Vec3, Vec3)>, c: Option<(Vec3, Vec3)>) {
    if let Some((pa, pb)) = c {
        let d = (pb - pa).norm();
        if d > 0.0 && best.is_none_or(|(bd, _, _)| d < bd) {
            *best = Some((d, pa, pb));
        }
    }
}

/// the candidate if the plane normal to p_b - p_a separates the cylinders up to `tol`
#[inline]
fn certified(a: &Cylinder, b: &Cylinder, c: Option<(f64, Vec3, Vec3)>, tol: f64) -> Option<(f64, Vec3, Vec3)> {
    let (d, pa, pb) = c?;
    let n = (pb - pa) / d;
    let lower = n.dot(&b.support(&-n)) - n.dot(&a.support(&n));
    (d - lower <= tol).then_some((d, pa, pb))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::gjk::{gjk_distance, Gjk};
    use crate::collision::support::Core;
    use proptest::prelude::*;

    /// how far x lies outside the cylinder (negative inside)
    fn outside(c: &Cylinder, x: &Vec3) -> f64 {
        let l = c.r.tr_mul(&(x - c.p));
        ((l.x * l.x + l.y * l.y).sqrt() - c.radius).max(l.z.abs() - c.half_length)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4000))]
        /// a certified answer has its witness points on the cylinders and lies within GJK's
        /// bounds [d - gap, d] (GJK run to 1e-13 m from the answer's normal)
        #[test]
        fn certified_answers_lie_within_gjk_bounds(sa in prop::array::uniform2(0.02..0.3f64), sb in prop::array::uniform2(0.02..0.3f64),
                                                   rpy in prop::array::uniform3(-3.2..3.2f64), p in prop::array::uniform3(-0.8..0.8f64),
                                                   ga in prop::array::uniform3(-1.0..1.0f64)) {
            let r = nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner();
            let a = cyl(sa[0], sa[1], Mat3::identity(), Vec3::zeros());
            let b = cyl(sb[0], sb[1], r, Vec3::new(p[0], p[1], p[2]));
            // guesses: A's support towards B and B's towards a random direction's mix
            let g = Vec3::new(ga[0], ga[1], ga[2]);
            let (gpa, gpb) = (a.support(&(b.p + g * 0.1)), b.support(&-(b.p + g * 0.1)));
            // (about 9 in 10 of these cases are certified)
            if let Some((d, pa, pb)) = cylinder_pair(&a, &b, &gpa, &gpb, 1e-12) {
                prop_assert!(outside(&a, &pa) < 1e-12 && outside(&b, &pb) < 1e-12);
                prop_assert!(((pb - pa).norm() - d).abs() < 1e-15);
                let (ca, cb) = (Core::Cylinder { radius: a.radius, half_length: a.half_length }, Core::Cylinder { radius: b.radius, half_length: b.half_length });
                if let Gjk::Separated { distance, gap, .. } = gjk_distance(&ca, &cb, &r, &b.p, &(pa - pb), 1e-13) {
                    prop_assert!(d <= distance + 1e-12 && d >= distance - gap - 1e-12, "d {d} gjk {distance} gap {gap}");
                } else {
                    prop_assert!(false, "GJK finds the cylinders touching, the fast path {d} apart");
                }
            }
        }
    }

    #[test]
    fn turn_is_the_half_angle_tangent_rotation() {
        // unit to rounding, by 2 atan(d / 2) (= d to third order), long steps by less than pi
        for (c, s) in [(1.0, 0.0), (0.6, -0.8), ((0.3f64).cos(), (0.3f64).sin())] {
            for d in [-40.0, -2.0, -0.5, -1e-4, 1e-7, 0.3, 3.0] {
                let (c1, s1) = turn((c, s), d);
                assert!((c1 * c1 + s1 * s1 - 1.0).abs() < 1e-15);
                let angle = (c * s1 - s * c1).atan2(c * c1 + s * s1);
                assert!((angle - 2.0 * (0.5 * d).atan()).abs() < 1e-14, "{d}: {angle}");
            }
        }
    }

    #[test]
    fn capsule_guesses_are_nearly_always_certified() {
        // Panda-sized cylinders (radius 0.015-0.09 m, length 0.03-0.28 m) at random poses with
        // their capsules apart and the capsules' witnesses off a side: from the capsules' closest
        // points (as `pair_distance` does) the rim Newton with its restarts certifies 9986 of
        // these 10000 (9973 without the restarts: rim pairs on another local minimum; on the
        // Panda's own pairs 1.04 of 27 per configuration went to GJK without them, 0.06 with),
        // and every certified answer is GJK's distance to 1e-12 m (a deterministic sequence)
        use crate::collision::closed_form::swept_balls;
        let mut next = crate::collision::uniform_sequence(0x2545F4914F6CDD1D);
        let (mut tried, mut certified) = (0, 0);
        while tried < 10000 {
            let (ra, ha, rb, hb) = (0.015 + 0.075 * next(), 0.015 + 0.125 * next(), 0.015 + 0.075 * next(), 0.015 + 0.125 * next());
            let r = nalgebra::Rotation3::from_euler_angles(6.3 * next(), 6.3 * next(), 6.3 * next()).into_inner();
            let p = Vec3::new(next() - 0.5, next() - 0.5, next() - 0.5) * 1.2;
            let (a, b) = (cyl(ra, ha, Mat3::identity(), Vec3::zeros()), cyl(rb, hb, r, p));
            let zb = r.column(2).into_owned();
            let (d, ga, gb, _) = swept_balls(&Vec3::new(0.0, 0.0, -ha), &Vec3::new(0.0, 0.0, ha), ra, &(p - zb * hb), &(p + zb * hb), rb);
            if d <= 0.0 || (ga.z.abs() <= ha && (gb - p).dot(&zb).abs() <= hb) {
                continue;
            }
            tried += 1;
            let Some((d, _, _)) = cylinder_pair(&a, &b, &ga, &gb, 1e-12) else { continue };
            certified += 1;
            let (ca, cb) = (Core::Cylinder { radius: ra, half_length: ha }, Core::Cylinder { radius: rb, half_length: hb });
            let Gjk::Separated { distance, gap, .. } = gjk_distance(&ca, &cb, &r, &p, &-p, 1e-13) else { panic!("GJK: touching") };
            assert!(d <= distance + 1e-12 && d >= distance - gap - 1e-12, "d {d} gjk {distance}");
        }
        assert!(certified >= 9980, "{certified} of {tried} certified");
    }

    fn cyl(radius: f64, half_length: f64, r: Mat3, p: Vec3) -> Cylinder {
        Cylinder { radius, half_length, r, p }
    }

    #[test]
    fn rims_face_and_side_are_certified() {
        let i = Mat3::identity();
        // end to end, offset sideways by more than both radii: rim to rim, 0.1 m axially and
        // 0.5 - 0.2 - 0.2 = 0.1 m radially
        let a = cyl(0.2, 0.5, i, Vec3::zeros());
        let b = cyl(0.2, 0.5, i, Vec3::new(0.5, 0.0, 1.1));
        let (d, pa, pb) = cylinder_pair(&a, &b, &Vec3::new(0.2, 0.0, 0.6), &Vec3::new(0.3, 0.0, 0.5), 1e-12).unwrap();
        assert!((d - 0.1f64.hypot(0.1)).abs() < 1e-14, "{d}");
        assert!((pa - Vec3::new(0.2, 0.0, 0.5)).norm() < 1e-12 && (pb - Vec3::new(0.3, 0.0, 0.6)).norm() < 1e-12);
        // B tilted above A's face, its rim lowest point over the face: face to rim
        let r = nalgebra::Rotation3::from_euler_angles(0.4, 0.0, 0.0).into_inner();
        let b = cyl(0.1, 0.3, r, Vec3::new(0.0, 0.0, 1.0));
        let low = b.p - r.column(2) * 0.3 - (r.column(1) * 0.1) * 0.4f64.sin().signum();
        let (d, _, _) = cylinder_pair(&a, &b, &Vec3::new(0.0, 0.0, 0.5), &low, 1e-12).unwrap();
        let want = b.support(&-Vec3::z()).z - 0.5;
        assert!((d - want).abs() < 1e-13, "{d} vs {want}");
    }
}
