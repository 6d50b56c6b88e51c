//! Collision geometry and distances (beside the model, below kinematics' users).
//!
//! - `shape`: the shapes (sphere, capsule, cylinder, box, convex hull, half-space) with their
//!   checks, bounding radii and support points; parry3d-f64 builds the hulls and gives the
//!   penetration depth (EPA) of shapes whose cores overlap.
//! - `closed_form`: segment-segment closest points (Ericson 2005, sect. 5.1.9) for sphere and
//!   capsule pairs (and cylinders where the capsule's witness points lie on them), a point's
//!   nearest boundary point on a cylinder or a box (a sphere against them).
//! - `cylinder_pair`: two cylinders whose closest points are on a rim or an end face: Newton's
//!   method on the features' angles, accepted on a separating-plane certificate (else GJK).
//! - `support`: the shapes' cores (a point, a segment, a cylinder, a box, a hull with its vertex
//!   graph) and their support maps; `gjk`: our GJK distance on two cores, in f64, no allocation.
//! - `geometry`: `GeometryModel` (the objects: a shape on a body or in the world, with its
//!   placement, and the pairs to check), beside `Model` as Pinocchio's GeometryModel.
//! - `distance`: one pair's signed distance with witness points and normal; all pairs of a
//!   configuration; the boolean check with early exit and margin.
//! - `jacobian`: d(d_k)/dq = n_k^T (J_B(p_B) - J_A(p_A)) for every pair.
pub mod closed_form;
pub mod cylinder_pair;
pub mod distance;
pub mod geometry;
pub mod gjk;
pub mod jacobian;
pub mod shape;
pub mod support;

pub use distance::{compute_distances, in_collision, pair_distance, PairDistance, DISTANCE_LEN};
pub use geometry::{GeometryModel, GeometryObject, PairDrop};
pub use jacobian::distance_jacobian;
pub use shape::Shape;

/// uniform numbers in [0, 1) from a xorshift generator started at `seed` (the collision tests'
/// random shapes and poses: a fixed sequence, so their counts are exact)
#[cfg(test)]
pub(crate) fn uniform_sequence(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}
