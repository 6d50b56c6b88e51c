//! Work buffers of every algorithm, grouped by purpose. Made once per model; algorithms never
//! allocate after that. The results a caller reads (tool pose, Jacobian, M, M^-1, C, tau, qdd)
//! are top-level fields; the per-body intermediate values are in `kinematics`, `dynamics` and
//! `scratch`. The constants derived from the model live in the read-only `Model`.
use crate::math::{Se3, Vec3};
use crate::model::Model;
use crate::spatial::packed::{BodyLanes, PForce, PInertia, PMotion, PSe3};
use crate::spatial::{ArtInertia, Force, Motion, RbInertia};
use nalgebra::DMatrix;

/// the per-body values of the kinematics (forward kinematics, Jacobians, velocities)
#[derive(Clone, Debug)]
pub struct KinematicsWork {
    /// parent body frame -> body frame, per body (n)
    pub li_mi: Vec<Se3>,
    /// world pose of each body frame (n)
    pub o_mi: Vec<Se3>,
    /// world joint axes (unit), per body (n)
    pub axis_w: Vec<Vec3>,
    /// angular velocity of each body in the world frame (n)
    pub w_w: Vec<Vec3>,
    /// linear velocity of each body origin in the world frame (n)
    pub v_w: Vec<Vec3>,
    /// angular acceleration with qdd = 0 in the world frame (n)
    pub dw_w: Vec<Vec3>,
    /// linear acceleration of each body origin with qdd = 0 in the world frame (n)
    pub dv_w: Vec<Vec3>,
}

/// the per-body values of the dynamics algorithms (RNEA, CRBA, ABA, Coriolis matrix), body frames
/// unless named frame 0
#[derive(Clone, Debug)]
pub struct DynamicsWork {
    /// spatial velocity of each body (n)
    pub v: Vec<Motion>,
    /// spatial acceleration of each body (n)
    pub a: Vec<Motion>,
    /// spatial force across each joint / bias force of each body (n)
    pub f: Vec<Force>,
    /// composite rigid-body inertias (n)
    pub ic: Vec<RbInertia>,
    /// articulated-body inertias IA (n)
    pub ia: Vec<ArtInertia>,
    /// articulated bias forces pA (n)
    pub pa: Vec<Force>,
    /// U = IA s (n)
    pub u_f: Vec<Force>,
    /// D = s^T U (+ armature) (n)
    pub d: Vec<f64>,
    /// u = tau - s^T pA (n)
    pub u: Vec<f64>,
    /// velocity-product accelerations c = v x s qd (n)
    pub c: Vec<Motion>,
    /// pose of each body in frame 0 (the root's parent frame) (n)
    pub x0: Vec<Se3>,
    /// frame-0 joint motion columns S_j (Coriolis matrix) (n)
    pub s0: Vec<Motion>,
    /// their rates v_j x S_j (n)
    pub ds0: Vec<Motion>,
    /// frame-0 body inertias (n)
    pub i0: Vec<RbInertia>,
    /// frame-0 momenta I_i v_i (n)
    pub iv0: Vec<Force>,
}

/// buffers of the fast paths: packed (4-lane) placements, motions, forces and composite
/// inertias, the 4-state RNEA's lanes, sin and cos of q
#[derive(Clone, Debug)]
pub(crate) struct Scratch {
    /// packed placements (n)
    pub pk_x: Vec<PSe3>,
    /// packed velocities (n)
    pub pk_v: Vec<PMotion>,
    /// packed accelerations (n)
    pub pk_a: Vec<PMotion>,
    /// packed forces (n)
    pub pk_f: Vec<PForce>,
    /// packed composite inertias (CRBA) (n)
    pub pk_ic: Vec<PInertia>,
    /// per-body lane buffers of the 4-state RNEA (n)
    pub lanes: Vec<BodyLanes>,
    /// sin of every joint coordinate, four at a time (n rounded up to 4)
    pub sin_q: Vec<f64>,
    /// cos of every joint coordinate (n rounded up to 4)
    pub cos_q: Vec<f64>,
    /// n zeros, never written: the zero qd / qdd rows of `rnea_batch::inverse_dynamics_batch`
    pub zero: Vec<f64>,
}

/// every work buffer of one model (one per thread: the model itself is shared read-only)
#[derive(Clone, Debug)]
pub struct Data {
    /// world pose of the tool
    pub o_tool: Se3,
    /// geometric Jacobian of the tool, rows [v; omega] (6 x n)
    pub jac: DMatrix<f64>,
    /// joint torques out of the dynamics algorithms (n)
    pub tau: Vec<f64>,
    /// joint accelerations out of the dynamics algorithms (n)
    pub qdd: Vec<f64>,
    /// joint-space inertia matrix M(q) (n x n, both triangles)
    pub mass: DMatrix<f64>,
    /// M^-1 (n x n)
    pub mass_inv: DMatrix<f64>,
    /// Coriolis matrix C(q, qd) (n x n)
    pub coriolis: DMatrix<f64>,
    /// per-body kinematics
    pub kinematics: KinematicsWork,
    /// per-body dynamics
    pub dynamics: DynamicsWork,
    /// fast-path buffers
    pub(crate) scratch: Scratch,
}

impl Data {
    /// the work buffers for `model` (sized by its number of bodies)
    pub fn new(model: &Model) -> Data {
        let n = model.nv();
        let se3s = || vec![Se3::identity(); n];
        let vecs = || vec![Vec3::zeros(); n];
        let motions = || vec![Motion::zero(); n];
        let forces = || vec![Force::zero(); n];
        Data {
            o_tool: Se3::identity(),
            jac: DMatrix::zeros(6, n),
            tau: vec![0.0; n],
            qdd: vec![0.0; n],
            mass: DMatrix::zeros(n, n),
            mass_inv: DMatrix::zeros(n, n),
            coriolis: DMatrix::zeros(n, n),
            kinematics: KinematicsWork { li_mi: se3s(), o_mi: se3s(), axis_w: vecs(), w_w: vecs(), v_w: vecs(), dw_w: vecs(), dv_w: vecs() },
            dynamics: DynamicsWork {
                v: motions(),
                a: motions(),
                f: forces(),
                ic: vec![RbInertia::zero(); n],
                ia: vec![ArtInertia::default(); n],
                pa: forces(),
                u_f: forces(),
                d: vec![0.0; n],
                u: vec![0.0; n],
                c: motions(),
                x0: se3s(),
                s0: motions(),
                ds0: motions(),
                i0: vec![RbInertia::zero(); n],
                iv0: forces(),
            },
            scratch: Scratch {
                pk_x: vec![PSe3::default(); n],
                pk_v: vec![PMotion::default(); n],
                pk_a: vec![PMotion::default(); n],
                pk_f: vec![PForce::default(); n],
                pk_ic: vec![PInertia::default(); n],
                lanes: vec![BodyLanes::default(); n],
                sin_q: vec![0.0; n.div_ceil(4) * 4],
                cos_q: vec![0.0; n.div_ceil(4) * 4],
                zero: vec![0.0; n],
            },
        }
    }

    /// fill `scratch.sin_q`, `scratch.cos_q` with sin and cos of q (four lanes at a time)
    #[inline(always)]
    pub fn fill_sin_cos(&mut self, q: &[f64]) {
        crate::math::fill_sin_cos_f::<false>(q, &mut self.scratch.sin_q, &mut self.scratch.cos_q);
    }
}
