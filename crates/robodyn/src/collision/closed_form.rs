//! Closed forms: closest points of two segments (a sphere is a segment of length 0, a capsule a
//! segment swept by a ball), and the nearest boundary point of a cylinder or a box to a point
//! (a sphere's centre).
use crate::math::Vec3;

/// closest points of segments [p1, q1] and [p2, q2]: (c1, c2) (Ericson, Real-Time Collision
/// Detection, 2005, sect. 5.1.9 `ClosestPtSegmentSegment`)
pub fn segment_closest_points(p1: &Vec3, q1: &Vec3, p2: &Vec3, q2: &Vec3) -> (Vec3, Vec3) {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.dot(&d1);
    let e = d2.dot(&d2);
    let f = d2.dot(&r);
    const EPS: f64 = 1e-30;
    // both degenerate: two points
    if a <= EPS && e <= EPS {
        return (*p1, *p2);
    }
    let (s, t);
    if a <= EPS {
        // first segment is a point
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(&r);
        if e <= EPS {
            // second segment is a point
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            // the general case: s on the infinite lines, clamped, then t from s, then s again
            let b = d1.dot(&d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 1e-14 * a * e { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    (p1 + d1 * s, p2 + d2 * t)
}

/// a unit vector orthogonal to `v` (for coincident centres, where any direction is a normal)
pub fn any_normal(v: &Vec3) -> Vec3 {
    let a = if v.x.abs() < 0.9 { Vec3::x() } else { Vec3::y() };
    let n = v.cross(&a);
    let l = n.norm();
    if l > 0.0 {
        n / l
    } else {
        Vec3::z()
    }
}

/// signed distance of two swept balls (segment [a0, a1] radius ra, segment [b0, b1] radius rb):
/// (d, witness on A, witness on B, unit normal from A to B)
pub fn swept_balls(a0: &Vec3, a1: &Vec3, ra: f64, b0: &Vec3, b1: &Vec3, rb: f64) -> (f64, Vec3, Vec3, Vec3) {
    let (ca, cb) = segment_closest_points(a0, a1, b0, b1);
    let w = cb - ca;
    let l = w.norm();
    // the normal: along the centres' segment, any direction when they coincide
    let n = if l > 1e-300 { w / l } else { any_normal(&(a1 - a0 + (b1 - b0))) };
    (l - ra - rb, ca + n * ra, cb - n * rb, n)
}

/// the point of the boundary of the cylinder of `radius` about z, z in [-half_length,
/// half_length], nearest to `c` (all in the cylinder's frame), and whether `c` is inside
/// (then the nearest of the side and the two end faces)
pub fn cylinder_boundary_point(c: &Vec3, radius: f64, half_length: f64) -> (Vec3, bool) {
    let rho = (c.x * c.x + c.y * c.y).sqrt();
    // the radial direction (any for a point on the axis)
    let (ux, uy) = if rho > 0.0 {
        let k = 1.0 / rho;
        (c.x * k, c.y * k)
    } else {
        (1.0, 0.0)
    };
    if rho <= radius && c.z.abs() <= half_length {
        let (side, cap) = (radius - rho, half_length - c.z.abs());
        let p = if cap < side { Vec3::new(c.x, c.y, half_length.copysign(c.z)) } else { Vec3::new(ux * radius, uy * radius, c.z) };
        return (p, true);
    }
    let r = rho.min(radius);
    (Vec3::new(ux * r, uy * r, c.z.clamp(-half_length, half_length)), false)
}

/// the point of the boundary of the box |x_i| <= half_i nearest to `c` (box frame), and whether
/// `c` is inside (then on the nearest face)
pub fn box_boundary_point(c: &Vec3, half: &Vec3) -> (Vec3, bool) {
    let inside = (0..3).all(|i| c[i].abs() <= half[i]);
    if !inside {
        return (Vec3::new(c.x.clamp(-half.x, half.x), c.y.clamp(-half.y, half.y), c.z.clamp(-half.z, half.z)), false);
    }
    let k = (0..3).min_by(|&i, &j| (half[i] - c[i].abs()).total_cmp(&(half[j] - c[j].abs()))).unwrap_or(0);
    let mut p = *c;
    p[k] = half[k].copysign(c[k]);
    (p, true)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::distance::pair_distance;
    use crate::collision::shape::Shape;
    use crate::math::Se3;

    #[test]
    fn segments_skew_parallel_and_points() {
        // skew: x axis and a line along y at z = 1
        let (a, b) = segment_closest_points(&Vec3::new(-1.0, 0.0, 0.0), &Vec3::new(1.0, 0.0, 0.0), &Vec3::new(0.5, -1.0, 1.0), &Vec3::new(0.5, 1.0, 1.0));
        assert!((a - Vec3::new(0.5, 0.0, 0.0)).norm() < 1e-15 && (b - Vec3::new(0.5, 0.0, 1.0)).norm() < 1e-15);
        // parallel, overlapping: distance 2
        let (a, b) = segment_closest_points(&Vec3::zeros(), &Vec3::x(), &Vec3::new(0.5, 2.0, 0.0), &Vec3::new(3.0, 2.0, 0.0));
        assert!(((b - a).norm() - 2.0).abs() < 1e-15);
        // two points
        let (a, b) = segment_closest_points(&Vec3::zeros(), &Vec3::zeros(), &Vec3::z(), &Vec3::z());
        assert_eq!((a, b), (Vec3::zeros(), Vec3::z()));
    }

    #[test]
    fn sphere_capsule_cylinder_and_floor() {
        let at = |x: f64, y: f64, z: f64| Se3::from_translation(Vec3::new(x, y, z));
        let s = Shape::sphere(0.1).unwrap();
        let c = Shape::capsule(0.05, 1.0).unwrap();
        let d = pair_distance(&s, &at(0.0, 0.0, 0.0), &c, &at(0.5, 0.0, 0.3)).unwrap();
        assert!((d.distance - 0.35).abs() < 1e-15 && (d.normal - Vec3::x()).norm() < 1e-15);
        // a sphere inside a cylinder: depth r + distance to the nearest face (the cap, 0.05)
        let cyl = Shape::cylinder(0.2, 0.4).unwrap();
        let d = pair_distance(&cyl, &at(0.0, 0.0, 0.0), &s, &at(0.0, 0.0, 0.15)).unwrap();
        assert!((d.distance + 0.15).abs() < 1e-14, "{}", d.distance);
        // a cylinder above a floor z <= -0.5: its lowest point is at -0.2
        let floor = Shape::half_space(Vec3::z(), -0.5).unwrap();
        let d = pair_distance(&cyl, &at(0.0, 0.0, 0.0), &floor, &Se3::identity()).unwrap();
        assert!((d.distance - 0.3).abs() < 1e-15 && (d.normal + Vec3::z()).norm() < 1e-15);
        // far cylinders: exact (side to side, 2 m apart, radii 0.2)
        let d = pair_distance(&cyl, &at(0.0, 0.0, 0.0), &cyl, &at(2.0, 0.0, 0.0)).unwrap();
        assert!((d.distance - 1.6).abs() < 1e-12, "{}", d.distance);
    }

    #[test]
    fn sphere_centre_inside_a_cylinder_or_a_box() {
        // the centre leaves through the nearest face: depth r + that face's distance, a unit
        // normal along which the sphere (B) leaves, witness points on the face and the sphere
        let at = |x: f64, y: f64, z: f64| Se3::from_translation(Vec3::new(x, y, z));
        let s = Shape::sphere(0.05).unwrap();
        let cyl = Shape::cylinder(0.2, 0.4).unwrap();
        let cuboid = Shape::cuboid(Vec3::new(0.4, 0.3, 0.2)).unwrap();
        // (shape, sphere centre, depth, normal, witness on the shape)
        let cases = [
            (&cyl, Vec3::new(0.12, 0.0, 0.05), -(0.08 + 0.05), Vec3::x(), Vec3::new(0.2, 0.0, 0.05)),
            (&cyl, Vec3::new(0.0, -0.03, -0.17), -(0.03 + 0.05), -Vec3::z(), Vec3::new(0.0, -0.03, -0.2)),
            (&cuboid, Vec3::new(0.05, 0.12, 0.0), -(0.03 + 0.05), Vec3::y(), Vec3::new(0.05, 0.15, 0.0)),
        ];
        for (shape, c, depth, n, p) in cases {
            let r = pair_distance(shape, &Se3::identity(), &s, &at(c.x, c.y, c.z)).unwrap();
            assert!((r.distance - depth).abs() < 1e-14, "{} vs {depth}", r.distance);
            assert!((r.normal - n).norm() < 1e-14, "{:?}", r.normal);
            assert!((r.p_a - p).norm() < 1e-14 && (r.p_b - (c - n * 0.05)).norm() < 1e-14);
            // seen from the sphere: the same, swapped
            let q = pair_distance(&s, &at(c.x, c.y, c.z), shape, &Se3::identity()).unwrap();
            assert!((q.distance - depth).abs() < 1e-14 && (q.normal + n).norm() < 1e-14 && (q.p_b - p).norm() < 1e-14);
        }
    }

    #[test]
    fn bad_sizes_are_refused() {
        assert!(Shape::sphere(-1.0).is_err() && Shape::sphere(f64::NAN).is_err());
        assert!(Shape::capsule(0.1, -0.1).is_err() && Shape::cylinder(0.1, 0.0).is_err());
        assert!(Shape::cuboid(Vec3::new(1.0, f64::INFINITY, 1.0)).is_err());
        assert!(Shape::convex(&[Vec3::zeros(), Vec3::x(), Vec3::y(), Vec3::new(f64::NAN, 0.0, 0.0)]).is_err());
        assert!(Shape::half_space(Vec3::zeros(), 0.0).is_err());
    }
}
