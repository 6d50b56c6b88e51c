//! Signed distance of one pair (negative: penetration depth) with witness points on each shape
//! and the unit normal from A to B, all in the world frame; all pairs of a configuration; the
//! boolean check with early exit and margin.
//!
//! The narrow phase, cheapest first:
//! - sphere and capsule pairs: the closed form of `closed_form::swept_balls`;
//! - a half-space against any shape: that shape's support point;
//! - a sphere against a cylinder or a box: its centre's nearest boundary point (closed form);
//! - a cylinder against a cylinder or a capsule: the capsules around them (closed form) where
//!   both of the capsules' witness points lie on the shapes themselves (their sides): there the
//!   two really are one, since each shape lies inside its capsule;
//! - the rest (and those cylinder pairs whose closest points are on a rim or an end face): our
//!   GJK on the cores (`gjk`), to a duality gap of 1e-12 m, so far pairs get their exact
//!   distance too (no cut-off), started from the capsules' closest points where there are some;
//! - cores that overlap: our EPA from GJK's tetrahedron in the same run (`gjk::gjk_signed`) for
//!   the penetration depth, to 1e-6 m
//!   (parry3d-f64's `query::contact` where GJK ended on touching cores or EPA's polytope
//!   degenerates), or for a sphere whose centre is inside a hull that centre's nearest boundary
//!   point.
use crate::collision::closed_form::{any_normal, box_boundary_point, cylinder_boundary_point, swept_balls};
use crate::collision::cylinder_pair::{cylinder_pair, Cylinder};
use crate::collision::geometry::GeometryModel;
use crate::collision::gjk::{epa_penetration, gjk_closer_than, gjk_signed, Signed};
use crate::collision::shape::{gv, nv, Shape, ShapeKind};
use crate::collision::support::Core;
use parry3d_f64::math::Pose;
use parry3d_f64::shape::SharedShape;
use crate::error::{Error, Result};
use crate::kinematics::fk::forward_kinematics;
use crate::math::{Mat3, Se3, Vec3};
use crate::model::data::Data;
use crate::model::Model;

/// GJK's stopping tolerance [m]: the duality gap, which bounds the distance's error
pub const GJK_TOLERANCE: f64 = 1e-12;

/// EPA's stopping tolerance [m]: the gap between the polytope's nearest face and the support
/// point beyond it, which bounds the depth's error (coal's EPA default)
pub const EPA_TOLERANCE: f64 = 1e-6;

/// floats per pair in a flat result: distance, p_a (3), p_b (3), normal (3)
pub const DISTANCE_LEN: usize = 10;

/// one pair's answer (world frame)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairDistance {
    /// signed distance [m]: > 0 apart, < 0 the penetration depth
    pub distance: f64,
    /// witness point on A
    pub p_a: Vec3,
    /// witness point on B
    pub p_b: Vec3,
    /// unit normal from A to B (d grows when B moves along it)
    pub normal: Vec3,
}

impl PairDistance {
    /// the pair seen from the other side
    #[inline]
    fn swapped(self) -> PairDistance {
        PairDistance { distance: self.distance, p_a: self.p_b, p_b: self.p_a, normal: -self.normal }
    }

    /// write as [d, p_a, p_b, n] (DISTANCE_LEN floats)
    #[inline]
    pub fn write(&self, out: &mut [f64]) {
        out[0] = self.distance;
        out[1..4].copy_from_slice(self.p_a.as_slice());
        out[4..7].copy_from_slice(self.p_b.as_slice());
        out[7..10].copy_from_slice(self.normal.as_slice());
    }
}

/// the segment ends of a swept ball at pose x: x.p -/+ h z
#[inline]
fn segment(x: &Se3, h: f64) -> (Vec3, Vec3) {
    let z = x.r.column(2).into_owned() * h;
    (x.p - z, x.p + z)
}

/// distance of shape `a` at pose `xa` to the half-space `normal.x <= offset` at pose `xh`
fn to_half_space(a: &Shape, xa: &Se3, normal: &Vec3, offset: f64, xh: &Se3) -> PairDistance {
    // the half-space in the world: n_w . x <= c_w
    let n_w = xh.r * normal;
    let c_w = offset + n_w.dot(&xh.p);
    // the deepest point of A toward the half-space, and its foot on the boundary plane
    let p = a.support_point(xa, &-n_w);
    let d = n_w.dot(&p) - c_w;
    PairDistance { distance: d, p_a: p, p_b: p - n_w * d, normal: -n_w }
}

/// signed distance of shape `a` at world pose `xa` to shape `b` at `xb`
pub fn pair_distance(a: &Shape, xa: &Se3, b: &Shape, xb: &Se3) -> Result<PairDistance> {
    // the kinds decide the narrow phase in one match, the commonest (two spheres) first
    match (&a.kind, &b.kind) {
        (ShapeKind::Sphere { radius: ra }, ShapeKind::Sphere { radius: rb }) => return Ok(two_spheres(&xa.p, *ra, &xb.p, *rb)),
        // a sphere against a cylinder or a box: its centre's nearest boundary point
        (ShapeKind::Sphere { radius }, ShapeKind::Cylinder { radius: rc, half_length }) => return Ok(sphere_to_primitive(*radius, xa, xb, |c| cylinder_boundary_point(c, *rc, *half_length)).swapped()),
        (ShapeKind::Cylinder { radius: rc, half_length }, ShapeKind::Sphere { radius }) => return Ok(sphere_to_primitive(*radius, xb, xa, |c| cylinder_boundary_point(c, *rc, *half_length))),
        (ShapeKind::Sphere { radius }, ShapeKind::Box { half }) => return Ok(sphere_to_primitive(*radius, xa, xb, |c| box_boundary_point(c, half)).swapped()),
        (ShapeKind::Box { half }, ShapeKind::Sphere { radius }) => return Ok(sphere_to_primitive(*radius, xb, xa, |c| box_boundary_point(c, half))),
        // a half-space: the support point of the other shape
        (ShapeKind::HalfSpace { .. }, ShapeKind::HalfSpace { .. }) => {
            return Err(Error::OutOfRange { what: "collision pair".into(), detail: "two half-spaces have no distance".into() })
        }
        (_, ShapeKind::HalfSpace { normal, offset }) => return Ok(to_half_space(a, xa, normal, *offset, xb)),
        (ShapeKind::HalfSpace { normal, offset }, _) => return Ok(to_half_space(b, xb, normal, *offset, xa).swapped()),
        _ => {}
    }
    // sphere and capsule pairs: the closed form
    if let (Some((ha, ra)), Some((hb, rb))) = (a.swept_ball(), b.swept_ball()) {
        return Ok(swept_pair(xa, ha, ra, xb, hb, rb));
    }
    // cylinders with cylinders or capsules: their capsules where those touch the shapes' sides
    let mut start = None;
    if let (Some((ha, ra)), Some((hb, rb))) = (around(a), around(b)) {
        let r = swept_pair(xa, ha, ra, xb, hb, rb);
        if r.distance > 0.0 && on_side(a, xa, &r.p_a) && on_side(b, xb, &r.p_b) {
            return Ok(r);
        }
        // two cylinders off their sides: the rims' and faces' closest points, if certified
        if let Some(c) = cylinders_off_sides(a, xa, b, xb, &r) {
            return Ok(c);
        }
        // capsules that touch: the cores most likely overlap, so EPA first (its own GJK tells;
        // a second GJK run to the same overlap is saved), the distance by GJK where they do not
        if !(r.distance > 0.0) {
            if let Some(p) = epa(a, xa, b, xb) {
                return Ok(p);
            }
        }
        start = Some(r.p_a - r.p_b);
    }
    gjk_pair(a, xa, b, xb, start)
}

/// two cylinders whose capsules' closest points `r` (apart) are not both on their sides: the
/// candidate of `cylinder_pair` where its separating plane certifies it to GJK's tolerance (all
/// in the world frame: no relative pose to form, no points to carry back)
fn cylinders_off_sides(a: &Shape, xa: &Se3, b: &Shape, xb: &Se3, r: &PairDistance) -> Option<PairDistance> {
    let (ShapeKind::Cylinder { radius: ra, half_length: ha }, ShapeKind::Cylinder { radius: rb, half_length: hb }) = (&a.kind, &b.kind) else { return None };
    if !(r.distance > 0.0) {
        return None;
    }
    let ca = Cylinder { radius: *ra, half_length: *ha, r: xa.r, p: xa.p };
    let cb = Cylinder { radius: *rb, half_length: *hb, r: xb.r, p: xb.p };
    let (d, pa, pb) = cylinder_pair(&ca, &cb, &r.p_a, &r.p_b, GJK_TOLERANCE)?;
    Some(PairDistance { distance: d, p_a: pa, p_b: pb, normal: (pb - pa) / d })
}

/// two spheres (centres `ca`, `cb`, radii `ra`, `rb`): along the centres' segment
#[inline]
fn two_spheres(ca: &Vec3, ra: f64, cb: &Vec3, rb: f64) -> PairDistance {
    let w = cb - ca;
    let l = w.norm();
    let n = if l > 1e-300 { w * (1.0 / l) } else { any_normal(&Vec3::z()) };
    PairDistance { distance: l - ra - rb, p_a: ca + n * ra, p_b: cb - n * rb, normal: n }
}

/// the closed form of two swept balls (segment half lengths `ha`, `hb` on z, radii `ra`, `rb`)
#[inline]
fn swept_pair(xa: &Se3, ha: f64, ra: f64, xb: &Se3, hb: f64, rb: f64) -> PairDistance {
    if ha == 0.0 && hb == 0.0 {
        return two_spheres(&xa.p, ra, &xb.p, rb);
    }
    let (a0, a1) = segment(xa, ha);
    let (b0, b1) = segment(xb, hb);
    let (distance, p_a, p_b, normal) = swept_balls(&a0, &a1, ra, &b0, &b1, rb);
    PairDistance { distance, p_a, p_b, normal }
}

/// the capsule (half length, radius) that holds a cylinder or is a capsule; None for others
#[inline]
fn around(s: &Shape) -> Option<(f64, f64)> {
    match s.kind {
        ShapeKind::Cylinder { radius, half_length } | ShapeKind::Capsule { radius, half_length } => Some((half_length, radius)),
        _ => None,
    }
}

/// true when the world point `p` of the capsule around `s` (at `x`) lies on `s` itself: between a
/// cylinder's end faces (a point of its capsule there is on its side), anywhere for a capsule
#[inline]
fn on_side(s: &Shape, x: &Se3, p: &Vec3) -> bool {
    match s.kind {
        ShapeKind::Cylinder { half_length, .. } => (p - x.p).dot(&x.r.column(2)).abs() <= half_length + 1e-12,
        _ => true,
    }
}

/// a sphere of `radius` at `xa` (A) and a shape B at `xb` whose nearest boundary point to a
/// point c of its frame, and whether c is inside, is `boundary(c)`: the distance from B to A
#[inline]
fn sphere_to_primitive(radius: f64, xa: &Se3, xb: &Se3, boundary: impl Fn(&Vec3) -> (Vec3, bool)) -> PairDistance {
    let (p, inside) = boundary(&xb.r.tr_mul(&(xa.p - xb.p)));
    ball_to_boundary(radius, &xa.p, &(xb.p + xb.r * p), inside)
}

/// the distance from a shape (A) to a ball (B) of `radius` at `c`, given the nearest point `p` of
/// A's boundary to c and whether c is inside A (then c leaves A through p)
#[inline]
fn ball_to_boundary(radius: f64, c: &Vec3, p: &Vec3, inside: bool) -> PairDistance {
    let w = c - p;
    let l = w.norm();
    let n = if l > 1e-300 { w * ((if inside { -1.0 } else { 1.0 }) / l) } else { any_normal(c) };
    let depth = if inside { -l } else { l };
    PairDistance { distance: depth - radius, p_a: *p, p_b: c - n * radius, normal: n }
}

/// A's pose and B's pose in A's frame (r_ab, p_ab)
#[inline]
fn relative(xa: &Se3, xb: &Se3) -> (Mat3, Vec3) {
    (xa.r.tr_mul(&xb.r), xa.r.tr_mul(&(xb.p - xa.p)))
}

/// GJK's first direction in A's frame: `start` (world, about p_a - p_b) or the cores' centres
#[inline]
fn first_direction(a: &Shape, xa: &Se3, b: &Shape, r_ab: &Mat3, p_ab: &Vec3, start: Option<Vec3>) -> Vec3 {
    match start {
        Some(v) => xa.r.tr_mul(&v),
        None => a.core().centre() - (p_ab + r_ab * b.core().centre()),
    }
}

/// the distance by GJK on the cores less their radii; penetration by EPA where they overlap
fn gjk_pair(a: &Shape, xa: &Se3, b: &Shape, xb: &Se3, start: Option<Vec3>) -> Result<PairDistance> {
    if matches!(a.core(), Core::None) || matches!(b.core(), Core::None) {
        return Err(Error::OutOfRange { what: "collision pair".into(), detail: format!("no narrow phase for {:?} and {:?}", a.kind, b.kind) });
    }
    let (r_ab, p_ab) = relative(xa, xb);
    let v0 = first_direction(a, xa, b, &r_ab, &p_ab, start);
    // EPA in the same run where the cores overlap, except for a sphere (see `penetration`)
    let sphere = matches!(a.kind, ShapeKind::Sphere { .. }) || matches!(b.kind, ShapeKind::Sphere { .. });
    match gjk_signed(a.core(), b.core(), &r_ab, &p_ab, &v0, GJK_TOLERANCE, (!sphere).then_some(EPA_TOLERANCE)) {
        Signed::Resolved { distance, p_a, p_b, normal: n } => {
            // grow the cores by their radii along the normal (exact for penetration too)
            let (ma, mb) = (a.margin(), b.margin());
            let world = |p: Vec3| xa.p + xa.r * p;
            Ok(PairDistance { distance: distance - ma - mb, p_a: world(p_a + n * ma), p_b: world(p_b - n * mb), normal: xa.r * n })
        }
        Signed::Unresolved => penetration(a, xa, b, xb),
    }
}

/// the penetration of shapes whose cores overlap: a sphere's centre inside a hull leaves through
/// its nearest boundary point (parry's projection); the others by EPA
fn penetration(a: &Shape, xa: &Se3, b: &Shape, xb: &Se3) -> Result<PairDistance> {
    if let (ShapeKind::Sphere { radius }, Some(gb)) = (&a.kind, b.parry()) {
        return Ok(sphere_in_parry_shape(*radius, &xa.p, gb, &b.parry_frame(xb)).swapped());
    }
    if let (ShapeKind::Sphere { radius }, Some(ga)) = (&b.kind, a.parry()) {
        return Ok(sphere_in_parry_shape(*radius, &xb.p, ga, &a.parry_frame(xa)));
    }
    if let Some(p) = epa(a, xa, b, xb) {
        return Ok(p);
    }
    // touching cores, or a polytope EPA could not grow: parry's EPA
    let (Some(ga), Some(gb)) = (a.parry(), b.parry()) else {
        return Err(Error::OutOfRange { what: "collision pair".into(), detail: format!("no narrow phase for {:?} and {:?}", a.kind, b.kind) });
    };
    let c = parry3d_f64::query::contact(&a.parry_frame(xa), ga.0.as_ref(), &b.parry_frame(xb), gb.0.as_ref(), f64::MAX)
        .map_err(|_| Error::OutOfRange { what: "collision pair".into(), detail: format!("no distance between {:?} and {:?}", a.kind, b.kind) })?
        .ok_or_else(|| Error::OutOfRange { what: "collision pair".into(), detail: "the narrow phase gave no answer".into() })?;
    Ok(PairDistance { distance: c.dist, p_a: nv(c.point1), p_b: nv(c.point2), normal: nv(c.normal1) })
}

/// our EPA from GJK's tetrahedron, the cores grown by their radii along the normal; None where
/// the cores are apart or touch, or EPA's polytope degenerates
fn epa(a: &Shape, xa: &Se3, b: &Shape, xb: &Se3) -> Option<PairDistance> {
    let (r_ab, p_ab) = relative(xa, xb);
    let v0 = first_direction(a, xa, b, &r_ab, &p_ab, None);
    let (depth, pa, pb, n) = epa_penetration(a.core(), b.core(), &r_ab, &p_ab, &v0, EPA_TOLERANCE)?;
    let (ma, mb) = (a.margin(), b.margin());
    let world = |p: Vec3| xa.p + xa.r * p;
    Some(PairDistance { distance: -depth - ma - mb, p_a: world(pa + n * ma), p_b: world(pb - n * mb), normal: xa.r * n })
}

/// the distance from shape `g` (A, at parry pose `x`) to a sphere (B) of `radius` at `c`, by
/// the centre's projection on A's boundary
fn sphere_in_parry_shape(radius: f64, c: &Vec3, g: &SharedShape, x: &Pose) -> PairDistance {
    let pr = g.project_point(x, gv(c), false);
    ball_to_boundary(radius, c, &nv(pr.point), pr.is_inside)
}

/// object poses for configuration q: forward kinematics, then every object's world pose
#[inline]
pub fn update_poses(model: &Model, data: &mut Data, geom: &GeometryModel, q: &[f64], poses: &mut Vec<Se3>) {
    forward_kinematics(model, data, q);
    geom.update_placements(model, &data.kinematics.o_mi, poses);
}

/// every pair's distance for configuration `q` into `out` (pairs x DISTANCE_LEN, row-major);
/// `poses` is a work buffer (objects)
pub fn compute_distances(model: &Model, data: &mut Data, geom: &GeometryModel, q: &[f64], poses: &mut Vec<Se3>, out: &mut [f64]) -> Result<()> {
    update_poses(model, data, geom, q, poses);
    for (k, &(a, b)) in geom.pairs.iter().enumerate() {
        let (oa, ob) = (&geom.objects[a], &geom.objects[b]);
        pair_distance(&oa.shape, &poses[a], &ob.shape, &poses[b])?.write(&mut out[k * DISTANCE_LEN..(k + 1) * DISTANCE_LEN]);
    }
    Ok(())
}

/// true when the shapes are closer than `margin`: the closed forms where they apply, otherwise
/// GJK stopped as soon as a bound of the distance decides (no EPA, no witness points)
pub fn closer_than(a: &Shape, xa: &Se3, b: &Shape, xb: &Se3, margin: f64) -> Result<bool> {
    let closed = (a.swept_ball().is_some() && b.swept_ball().is_some())
        || matches!((&a.kind, &b.kind), (ShapeKind::Sphere { .. }, ShapeKind::Cylinder { .. } | ShapeKind::Box { .. }) | (ShapeKind::Cylinder { .. } | ShapeKind::Box { .. }, ShapeKind::Sphere { .. }));
    let supported = !matches!(a.core(), Core::None) && !matches!(b.core(), Core::None);
    if closed || !supported || margin < 0.0 {
        return Ok(pair_distance(a, xa, b, xb)?.distance < margin);
    }
    let (r_ab, p_ab) = relative(xa, xb);
    let v0 = first_direction(a, xa, b, &r_ab, &p_ab, None);
    Ok(gjk_closer_than(a.core(), b.core(), &r_ab, &p_ab, &v0, margin + a.margin() + b.margin()))
}

/// the first pair (index in `geom.pairs`) closer than `margin` (distance < margin), or None;
/// a pair whose bounding balls are `margin` apart is passed without its narrow phase
pub fn in_collision(model: &Model, data: &mut Data, geom: &GeometryModel, q: &[f64], margin: f64, poses: &mut Vec<Se3>) -> Result<Option<usize>> {
    update_poses(model, data, geom, q, poses);
    for (k, &(a, b)) in geom.pairs.iter().enumerate() {
        let (oa, ob) = (&geom.objects[a], &geom.objects[b]);
        // the bounding balls first (infinite for a half-space)
        let gap = (poses[a].act(&oa.shape.bounding_centre) - poses[b].act(&ob.shape.bounding_centre)).norm() - oa.shape.bounding_radius - ob.shape.bounding_radius;
        if gap >= margin {
            continue;
        }
        if closer_than(&oa.shape, &poses[a], &ob.shape, &poses[b], margin)? {
            return Ok(Some(k));
        }
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    //! Every pair of kinds at random poses: the answer carries its own certificate (witness
    //! points on the shapes, |p_b - p_a| = d, and the plane of the normal separating the shapes
    //! up to d: then d is the distance to that gap), and agrees with parry's GJK.
    use super::*;
    use proptest::prelude::*;

    /// one of our shapes from a kind number and three sizes in [0.05, 0.5]
    fn shape(kind: u8, s: [f64; 3]) -> Shape {
        match kind % 5 {
            0 => Shape::sphere(s[0]).unwrap(),
            1 => Shape::capsule(s[0], s[1]).unwrap(),
            2 => Shape::cylinder(s[0], s[1]).unwrap(),
            3 => Shape::cuboid(Vec3::new(s[0], s[1], s[2])).unwrap(),
            _ => {
                // a hull of points on an ellipsoid
                let pts: Vec<Vec3> = (0..60)
                    .map(|k| {
                        let (t, f) = (k as f64 * 2.399963, (1.0 - 2.0 * (k as f64 + 0.5) / 60.0).acos());
                        Vec3::new(s[0] * f.sin() * t.cos(), s[1] * f.sin() * t.sin(), s[2] * f.cos())
                    })
                    .collect();
                Shape::convex(&pts).unwrap()
            }
        }
    }

    fn pose(rpy: [f64; 3], p: [f64; 3]) -> Se3 {
        Se3::new(nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).into_inner(), Vec3::new(p[0], p[1], p[2]))
    }

    /// the largest n.x over the shape (a scan of every vertex for a hull)
    fn extent(s: &Shape, x: &Se3, n: &Vec3) -> f64 {
        match &s.kind {
            ShapeKind::Convex { points } => points.iter().map(|p| n.dot(&x.act(p))).fold(f64::MIN, f64::max),
            _ => n.dot(&s.support_point(x, n)),
        }
    }

    /// how far the world point p lies outside the shape (0 inside), by parry's projection
    fn outside(s: &Shape, x: &Se3, p: &Vec3) -> f64 {
        let g = s.parry().unwrap();
        let pr = g.project_point(&s.parry_frame(x), gv(p), true);
        (nv(pr.point) - p).norm()
    }

    fn check(ka: u8, sa: [f64; 3], xa: Se3, kb: u8, sb: [f64; 3], xb: Se3) {
        let (a, b) = (shape(ka, sa), shape(kb, sb));
        let r = pair_distance(&a, &xa, &b, &xb).unwrap();
        assert!((r.normal.norm() - 1.0).abs() < 1e-12);
        let reference = parry3d_f64::query::distance(&a.parry_frame(&xa), a.parry().unwrap().0.as_ref(), &b.parry_frame(&xb), b.parry().unwrap().0.as_ref()).unwrap().distance;
        if r.distance > 1e-9 {
            // witness points on the shapes, |p_b - p_a| = d along the normal
            assert!(outside(&a, &xa, &r.p_a) < 1e-9 && outside(&b, &xb, &r.p_b) < 1e-9, "{:?} {:?}", a.kind, b.kind);
            assert!(((r.p_b - r.p_a).norm() - r.distance).abs() < 1e-12);
            assert!(((r.p_b - r.p_a).dot(&r.normal) - r.distance).abs() < 1e-12);
            // the separating plane: the distance is at least the gap between the shapes along n
            // (1e-8 m, the bound for primitives: GJK restarted on a flat face, or a hull
            // pair, can stop a few 1e-10 m above the separating plane)
            let lower = -extent(&b, &xb, &-r.normal) - extent(&a, &xa, &r.normal);
            assert!(r.distance - lower < 1e-8, "{:?} {:?}: d {} lower {}", a.kind, b.kind, r.distance, lower);
            // ours is an upper bound (witness points on the shapes) within 1e-5 of the lower bound
            // above; parry's GJK can be the worse one (1.1e-5 m above ours seen on a cylinder pair)
            assert!(r.distance - reference < 1e-5, "{} vs parry {}", r.distance, reference);
        } else {
            assert!(reference < 1e-6, "{:?} {:?}: d {} vs parry {}", a.kind, b.kind, r.distance, reference);
        }
        if r.distance < -1e-6 {
            // penetration: parry's EPA agrees, and B moved along the normal by the depth touches A
            let c = parry3d_f64::query::contact(&a.parry_frame(&xa), a.parry().unwrap().0.as_ref(), &b.parry_frame(&xb), b.parry().unwrap().0.as_ref(), f64::MAX).unwrap().unwrap();
            // (parry's EPA stops within a relative tolerance on deep overlaps: 2.4e-4 m short of
            // the exact closed form at 0.49 m on two capsules; the move-out check below is exact)
            // (two swept balls are our exact closed form, and parry's EPA was seen 1.6e-3 m short
            // at 0.54 m on two capsules: those rest on the move-out check alone)
            let exact = a.swept_ball().is_some() && b.swept_ball().is_some();
            assert!(exact || (r.distance - c.dist).abs() < 1e-5 + 1e-3 * c.dist.abs(), "{:?} {:?}: depth {} vs parry {}", a.kind, b.kind, r.distance, c.dist);
            // (EPA's depth is a lower bound within EPA_TOLERANCE: moved out by it and 2e-6 m more)
            let moved = Se3::new(xb.r, xb.p + r.normal * (2e-6 - r.distance));
            let after = pair_distance(&a, &xa, &b, &moved).unwrap().distance;
            assert!(after > 0.0 && after < 3e-6, "{:?} {:?}: {} after moving out by the depth", a.kind, b.kind, after);
        }
        // the boolean check agrees with the distance
        for margin in [0.0, 0.05, 0.3] {
            if (r.distance - margin).abs() > 1e-9 {
                assert_eq!(closer_than(&a, &xa, &b, &xb, margin).unwrap(), r.distance < margin, "{:?} {:?} margin {margin}", a.kind, b.kind);
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]
        #[test]
        fn every_pair_of_kinds(ka in 0u8..5, kb in 0u8..5, sa in prop::array::uniform3(0.05..0.5f64), sb in prop::array::uniform3(0.05..0.5f64),
                               ra in prop::array::uniform3(-3.2..3.2f64), rb in prop::array::uniform3(-3.2..3.2f64),
                               pb in prop::array::uniform3(-1.5..1.5f64)) {
            check(ka, sa, pose(ra, [0.0; 3]), kb, sb, pose(rb, pb));
        }
    }

    #[test]
    fn far_and_parallel_cylinders() {
        // far apart (exact, no cut-off), parallel sides (the capsules' closed form), end to end
        // (GJK on the faces) and rim to rim (GJK on the curved edges)
        let c = Shape::cylinder(0.09, 0.28).unwrap();
        let cases = [
            (pose([0.0; 3], [0.0; 3]), pose([0.0; 3], [25.0, 0.0, 0.0]), 25.0 - 0.18),
            (pose([0.0; 3], [0.0; 3]), pose([0.0; 3], [0.3, 0.0, 0.05]), 0.12),
            (pose([0.0; 3], [0.0; 3]), pose([0.0; 3], [0.05, 0.0, 0.5]), 0.5 - 0.28),
        ];
        for (xa, xb, want) in cases {
            let r = pair_distance(&c, &xa, &c, &xb).unwrap();
            assert!((r.distance - want).abs() < 1e-12, "{} vs {want}", r.distance);
        }
        check(2, [0.09, 0.28, 0.0], pose([0.4, 0.0, 0.0], [0.0; 3]), 2, [0.09, 0.28, 0.0], pose([-0.3, 0.9, 0.0], [0.25, 0.1, 0.33]));
    }
}
