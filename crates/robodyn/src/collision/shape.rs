//! Collision shapes, in their own frame: sphere (centre at the origin), capsule and cylinder
//! (axis z, centred), box (centred), convex hull of points, half-space `{x : n.x <= offset}`.
//! The curved primitives follow URDF and coal: cylinders and capsules along z, `length` between
//! the end faces (the capsule's hemispheres are added beyond it).
use crate::error::{Error, Result};
use crate::math::{Mat3, Se3, Vec3};
use parry3d_f64::math::{Matrix, Pose, Rotation, Vector};
use crate::collision::support::{Core, HullGraph, NO_HINT};
use parry3d_f64::shape::{Ball, Capsule, ConvexPolyhedron, Cuboid, Cylinder, SharedShape};

/// what a shape is, with its sizes [m] (the fields are named in each variant's line)
#[allow(missing_docs)]
#[derive(Clone, Debug, PartialEq)]
pub enum ShapeKind {
    /// a ball of `radius` about the origin
    Sphere { radius: f64 },
    /// the points within `radius` of the segment z in [-half_length, half_length]
    Capsule { radius: f64, half_length: f64 },
    /// a solid cylinder of `radius`, z in [-half_length, half_length]
    Cylinder { radius: f64, half_length: f64 },
    /// a box |x| <= half.x, |y| <= half.y, |z| <= half.z
    Box { half: Vec3 },
    /// the convex hull of `points` (its vertices)
    Convex { points: Vec<Vec3> },
    /// the half-space n.x <= offset (`normal` unit); world obstacles only (a floor, a wall)
    HalfSpace { normal: Vec3, offset: f64 },
}

/// a checked shape: its core and radius for our GJK (a sphere is a point grown by its radius, a
/// capsule a segment), and the parry shape for the penetration depth (EPA) of overlapping cores
#[derive(Clone)]
pub struct Shape {
    /// kind and sizes
    pub kind: ShapeKind,
    /// radius of a ball about `bounding_centre` that holds it (infinite for a half-space)
    pub bounding_radius: f64,
    /// the centre of that ball in the shape's frame (the origin, or a hull's box centre)
    pub bounding_centre: Vec3,
    /// the core (the shape less `margin`) with its support map
    core: Core,
    /// the radius grown around the core [m] (a sphere's, a capsule's; 0 for the others)
    margin: f64,
    /// the parry shape in parry's frame (its cylinders are along y: see `parry_frame`)
    parry: Option<SharedShape>,
}

impl std::fmt::Debug for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.kind.fmt(f)
    }
}

/// a size that must be finite and > 0 (or >= 0 for a length)
fn size(what: &str, v: f64, zero_ok: bool) -> Result<f64> {
    if !v.is_finite() {
        return Err(Error::OutOfRange { what: what.into(), detail: format!("must be finite, got {v}") });
    }
    if v < 0.0 || (!zero_ok && v == 0.0) {
        let need = if zero_ok { ">= 0" } else { "> 0" };
        return Err(Error::OutOfRange { what: what.into(), detail: format!("must be {need} m, got {v}") });
    }
    Ok(v)
}

/// glam vector from nalgebra
#[inline]
pub(crate) fn gv(v: &Vec3) -> Vector {
    Vector::new(v.x, v.y, v.z)
}

/// nalgebra vector from glam
#[inline]
pub(crate) fn nv(v: Vector) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// an `Se3` as a parry pose (the rotation as a unit quaternion: the conversion at the boundary)
#[inline]
pub(crate) fn parry_pose(x: &Se3) -> Pose {
    let r = &x.r;
    let m = Matrix::from_cols(gv(&r.column(0).into_owned()), gv(&r.column(1).into_owned()), gv(&r.column(2).into_owned()));
    Pose::from_parts(gv(&x.p), Rotation::from_mat3(&m).normalize())
}

impl Shape {
    fn new(kind: ShapeKind, bounding_radius: f64, parry: Option<SharedShape>) -> Shape {
        let (core, margin) = match &kind {
            ShapeKind::Sphere { radius } => (Core::Point, *radius),
            ShapeKind::Capsule { radius, half_length } => (Core::Segment { half_length: *half_length }, *radius),
            ShapeKind::Cylinder { radius, half_length } => (Core::Cylinder { radius: *radius, half_length: *half_length }, 0.0),
            ShapeKind::Box { half } => (Core::Box { half: *half }, 0.0),
            // the hull's graph is set by `convex`, which has parry's edges
            ShapeKind::Convex { .. } | ShapeKind::HalfSpace { .. } => (Core::None, 0.0),
        };
        Shape { kind, bounding_radius, bounding_centre: Vec3::zeros(), core, margin, parry }
    }

    /// the core of the shape (the shape less `margin`) in its frame
    #[inline]
    pub fn core(&self) -> &Core {
        &self.core
    }

    /// the radius grown around the core [m]
    #[inline]
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// a sphere of `radius` > 0
    pub fn sphere(radius: f64) -> Result<Shape> {
        let r = size("sphere radius", radius, false)?;
        Ok(Shape::new(ShapeKind::Sphere { radius: r }, r, Some(SharedShape::new(Ball::new(r)))))
    }

    /// a capsule of `radius` > 0 around a segment of `length` >= 0 on z (hemispheres beyond)
    pub fn capsule(radius: f64, length: f64) -> Result<Shape> {
        let r = size("capsule radius", radius, false)?;
        let h = size("capsule length", length, true)? / 2.0;
        Ok(Shape::new(ShapeKind::Capsule { radius: r, half_length: h }, r + h, Some(SharedShape::new(Capsule::new_z(h, r)))))
    }

    /// a cylinder of `radius` > 0 and `length` > 0 along z
    pub fn cylinder(radius: f64, length: f64) -> Result<Shape> {
        let r = size("cylinder radius", radius, false)?;
        let h = size("cylinder length", length, false)? / 2.0;
        Ok(Shape::new(ShapeKind::Cylinder { radius: r, half_length: h }, (r * r + h * h).sqrt(), Some(SharedShape::new(Cylinder::new(h, r)))))
    }

    /// a box of edge lengths `size` (x, y, z), each > 0
    pub fn cuboid(edges: Vec3) -> Result<Shape> {
        let half = Vec3::new(size("box size x", edges.x, false)?, size("box size y", edges.y, false)?, size("box size z", edges.z, false)?) / 2.0;
        Ok(Shape::new(ShapeKind::Box { half }, half.norm(), Some(SharedShape::new(Cuboid::new(gv(&half))))))
    }

    /// the convex hull of `points` (at least 4 not in one plane, all finite)
    pub fn convex(points: &[Vec3]) -> Result<Shape> {
        if let Some(k) = points.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
            return Err(Error::OutOfRange { what: "convex hull points".into(), detail: format!("point {} is not finite: {:?}", k + 1, points[k].as_slice()) });
        }
        let pts: Vec<Vector> = points.iter().map(gv).collect();
        let hull = ConvexPolyhedron::from_convex_hull(&pts).ok_or_else(|| Error::OutOfRange {
            what: "convex hull points".into(),
            detail: format!("{} points span no volume (need at least 4 not in one plane)", points.len()),
        })?;
        let verts: Vec<Vec3> = hull.points().iter().map(|p| nv(*p)).collect();
        // the bounding ball about the centre of the hull's box (a mesh is rarely about its origin)
        let (lo, hi) = verts.iter().fold((verts[0], verts[0]), |(lo, hi), p| (lo.inf(p), hi.sup(p)));
        let c = (lo + hi) / 2.0;
        let r = verts.iter().map(|p| (p - c).norm()).fold(0.0, f64::max);
        let edges: Vec<[u32; 2]> = hull.edges().iter().map(|e| e.vertices).collect();
        let graph = HullGraph::new(verts.clone(), &edges);
        let mut s = Shape::new(ShapeKind::Convex { points: verts }, r, Some(SharedShape::new(hull)));
        s.core = Core::Hull(graph);
        s.bounding_centre = c;
        Ok(s)
    }

    /// the half-space normal.x <= offset (normal made unit)
    pub fn half_space(normal: Vec3, offset: f64) -> Result<Shape> {
        let l = normal.norm();
        if !(l > 1e-12) || !l.is_finite() || !offset.is_finite() {
            return Err(Error::OutOfRange { what: "half-space".into(), detail: format!("needs a finite non-zero normal and a finite offset, got normal {:?}, offset {offset}", normal.as_slice()) });
        }
        Ok(Shape::new(ShapeKind::HalfSpace { normal: normal / l, offset: offset / l }, f64::INFINITY, None))
    }

    /// the parry shape, if this kind has one
    pub(crate) fn parry(&self) -> Option<&SharedShape> {
        self.parry.as_ref()
    }

    /// the segment and radius of a sphere or capsule in its frame (None for other kinds)
    #[inline]
    pub fn swept_ball(&self) -> Option<(f64, f64)> {
        match self.kind {
            ShapeKind::Sphere { radius } => Some((0.0, radius)),
            ShapeKind::Capsule { radius, half_length } => Some((half_length, radius)),
            _ => None,
        }
    }

    /// the pose handed to parry for this shape at world pose `x` (parry's cylinders lie along y:
    /// turned by Rx(pi/2), which carries y onto z)
    pub(crate) fn parry_frame(&self, x: &Se3) -> Pose {
        match self.kind {
            ShapeKind::Cylinder { .. } => {
                let rx = Mat3::new(1.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 1.0, 0.0);
                parry_pose(&Se3::new(x.r * rx, x.p))
            }
            _ => parry_pose(x),
        }
    }

    /// the point of the shape (at world pose `x`) farthest along the world direction `dir`
    pub fn support_point(&self, x: &Se3, dir: &Vec3) -> Vec3 {
        let u = x.r.transpose() * dir;
        let mut hint = NO_HINT;
        let local = self.core.support(&u, &mut hint) + unit(&u) * self.margin;
        x.p + x.r * local
    }
}

/// v / |v|, or 0 for a zero vector
#[inline]
fn unit(v: &Vec3) -> Vec3 {
    let l = v.norm();
    if l > 0.0 {
        v / l
    } else {
        Vec3::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_hull_off_its_origin_gets_a_tight_bounding_ball() {
        // points on a ball of radius 0.1 about (1, 2, 0): the ball about the box centre, not
        // about the origin (radius 2.3 there)
        let c = Vec3::new(1.0, 2.0, 0.0);
        let pts: Vec<Vec3> = (0..80)
            .map(|k| {
                let (t, f) = (k as f64 * 2.399963, (1.0 - 2.0 * (k as f64 + 0.5) / 80.0).acos());
                c + Vec3::new(f.sin() * t.cos(), f.sin() * t.sin(), f.cos()) * 0.1
            })
            .collect();
        let s = Shape::convex(&pts).unwrap();
        assert!((s.bounding_centre - c).norm() < 0.01, "{:?}", s.bounding_centre);
        assert!(s.bounding_radius < 0.11, "{}", s.bounding_radius);
        let ShapeKind::Convex { points } = &s.kind else { panic!("a hull") };
        assert!(points.iter().all(|p| (p - s.bounding_centre).norm() <= s.bounding_radius));
        // the primitives' balls are about their origin
        let b = Shape::cuboid(Vec3::new(0.2, 0.4, 0.4)).unwrap();
        assert!(b.bounding_centre == Vec3::zeros() && (b.bounding_radius - 0.3).abs() < 1e-15);
    }
}
