//! The robot model: read-only topology, placements, joints, inertias and limits.
//!
//! Body `i`'s frame is its joint frame after the joint motion:
//! `parent body frame --x_tree[i]--> joint frame --motion(q_i)--> body frame i`.
//! `frame_post[i]` maps body frame i to the user-visible link frame i (identity for modified DH
//! and URDF; `Rz(offset) Tz(d) Tx(a) Rx(alpha)` for standard DH).
use crate::error::{Error, Result};
use crate::math::{rodrigues, Mat3, Se3, Vec3};

/// a one-degree-of-freedom joint
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum JointType {
    /// turns about its axis (q in rad)
    Revolute,
    /// slides along its axis (q in m)
    Prismatic,
}

impl JointType {
    /// 'R' or 'P'
    pub fn letter(&self) -> char {
        match self {
            JointType::Revolute => 'R',
            JointType::Prismatic => 'P',
        }
    }
    /// the type of 'R' / 'revolute' or 'P' / 'prismatic'
    pub fn parse(s: &str) -> Result<JointType> {
        match s.to_ascii_lowercase().as_str() {
            "r" | "revolute" | "continuous" => Ok(JointType::Revolute),
            "p" | "prismatic" => Ok(JointType::Prismatic),
            _ => Err(Error::Unknown { what: "joint type".into(), got: s.into(), expected: "'R' (revolute) or 'P' (prismatic)".into() }),
        }
    }
}

/// which coordinate axis a joint axis is, for the fast paths of the joint motion
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum AxisKind {
    /// the x axis
    X,
    /// the y axis
    Y,
    /// the z axis
    Z,
    /// any other unit axis
    General,
}

/// inertial parameters of one body, in the body frame
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Inertia {
    /// mass [kg]
    pub mass: f64,
    /// centre of mass in the body frame [m]
    pub com: Vec3,
    /// inertia tensor about the centre of mass, body-frame axes [kg m^2]
    pub i_com: Mat3,
}

impl Inertia {
    /// no mass
    pub fn zero() -> Self {
        Inertia { mass: 0.0, com: Vec3::zeros(), i_com: Mat3::zeros() }
    }
    /// the same body seen from frame b, where `x` is the pose of the current frame in b
    pub fn transformed(&self, x: &Se3) -> Inertia {
        Inertia { mass: self.mass, com: x.act(&self.com), i_com: x.r * self.i_com * x.r.transpose() }
    }
    /// inertia about the frame origin (parallel-axis theorem): I_o = I_c + m (c^T c I - c c^T)
    pub fn i_origin(&self) -> Mat3 {
        let c = self.com;
        self.i_com + (Mat3::identity() * c.dot(&c) - c * c.transpose()) * self.mass
    }
}

/// one joint with its body
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Joint {
    /// the joint's name
    pub name: String,
    /// revolute or prismatic
    pub jtype: JointType,
    /// unit axis in the joint frame
    pub axis: Vec3,
    /// which coordinate axis `axis` is (the fast paths)
    pub axis_kind: AxisKind,
    /// (cos a, sin a) when x_tree's rotation is Rx(a) (every DH joint without offset): a faster
    /// composition
    pub x_tree_rotx: Option<(f64, f64)>,
    /// the placement as Rx(alpha) Rz(theta) and a translation, when it is one (every modified-DH
    /// placement with its theta offset, `canonical.rs`; for joint 0 seen from `Model::base_xz`):
    /// the chain kernels then turn by Rz(q + theta)
    pub x_tree_xz: Option<crate::model::canonical::RotXZ>,
    /// parent body index, None for a root
    pub parent: Option<usize>,
    /// placement of the joint frame in the parent body frame (or in the base frame for a root)
    pub x_tree: Se3,
    /// body frame -> user-visible link frame
    pub frame_post: Se3,
    /// the body frame the model was built with, seen from this body frame: identity, except
    /// for a model rebuilt on its modified-DH frames (`canonical.rs`), which keeps it to describe
    /// itself as it was built
    pub built_frame: Se3,
    /// the body after the joint: mass, COM and inertia about the COM in the body frame
    pub inertia: Inertia,
    /// lower limit [rad or m]
    pub q_lower: f64,
    /// upper limit [rad or m]
    pub q_upper: f64,
    /// velocity limit [rad/s or m/s]
    pub v_max: f64,
    /// torque / force limit [N m or N]
    pub tau_max: f64,
    /// viscous friction Fv
    pub viscous: f64,
    /// symmetric Coulomb friction Fc >= 0: Fc sign(qd)
    pub coulomb: f64,
    /// sign-dependent part of the Coulomb friction, (Tc+ + Tc-) / 2, added while the joint moves:
    /// the friction torque is Tc+ = coulomb + coulomb_asym for qd > 0 and
    /// Tc- = -coulomb + coulomb_asym for qd < 0 (0 at rest; 0 by default: symmetric)
    pub coulomb_asym: f64,
    /// constant friction offset
    pub friction_offset: f64,
    /// motor inertia Jm [kg m^2]
    pub motor_inertia: f64,
    /// gear ratio G
    pub gear_ratio: f64,
    /// actuated (false: a passive joint)
    pub active: bool,
}

impl Joint {
    /// a revolute or prismatic joint on `axis` with a massless body and no limits
    pub fn new(name: &str, jtype: JointType, axis: Vec3, parent: Option<usize>, x_tree: Se3) -> Joint {
        Joint {
            name: name.into(),
            jtype,
            axis,
            axis_kind: AxisKind::General,
            x_tree_rotx: None,
            x_tree_xz: None,
            parent,
            x_tree,
            frame_post: Se3::identity(),
            built_frame: Se3::identity(),
            inertia: Inertia::zero(),
            q_lower: f64::NEG_INFINITY,
            q_upper: f64::INFINITY,
            v_max: f64::INFINITY,
            tau_max: f64::INFINITY,
            viscous: 0.0,
            coulomb: 0.0,
            coulomb_asym: 0.0,
            friction_offset: 0.0,
            motor_inertia: 0.0,
            gear_ratio: 1.0,
            active: true,
        }
    }

    /// armature seen at the joint: motor inertia times gear ratio squared
    #[inline]
    pub fn armature(&self) -> f64 {
        self.motor_inertia * self.gear_ratio * self.gear_ratio
    }

    /// motion of the joint for coordinate q: joint frame -> body frame
    #[inline]
    pub fn motion(&self, q: f64) -> Se3 {
        match self.jtype {
            JointType::Revolute => Se3::from_rotation(match self.axis_kind {
                AxisKind::X => crate::math::rotx(q),
                AxisKind::Y => crate::math::roty(q),
                AxisKind::Z => crate::math::rotz(q),
                AxisKind::General => rodrigues(&self.axis, q),
            }),
            JointType::Prismatic => Se3::from_translation(self.axis * q),
        }
    }

    /// x * x_tree * motion(q): the body pose from its parent's pose, with a fused fast path for a
    /// revolute z joint whose placement rotation is Rx(alpha) (30 multiplications instead of 48)
    #[inline]
    pub fn compose(&self, x: &Se3, q: f64) -> Se3 {
        if let (JointType::Revolute, AxisKind::Z, Some((ca, sa))) = (self.jtype, self.axis_kind, self.x_tree_rotx) {
            let r = &x.r;
            // p' = p + R t
            let p = x.p + r * self.x_tree.p;
            // R Rx(alpha): columns 1 and 2 mix
            let c0 = r.column(0).into_owned();
            let c1 = r.column(1) * ca + r.column(2) * sa;
            let c2 = r.column(2) * ca - r.column(1) * sa;
            // (R Rx(alpha)) Rz(q): columns 0 and 1 mix
            let (s, c) = crate::math::sin_cos(q);
            let n0 = c0 * c + c1 * s;
            let n1 = c1 * c - c0 * s;
            Se3 { r: Mat3::from_columns(&[n0, n1, c2]), p }
        } else {
            x.mul(&self.local_pose(q))
        }
    }

    /// parent body frame -> body frame for coordinate q (x_tree * motion(q)), with fast paths
    #[inline]
    pub fn local_pose(&self, q: f64) -> Se3 {
        match (self.jtype, self.axis_kind) {
            (JointType::Revolute, AxisKind::Z) => {
                // x_tree.r * Rz(q): only the first two columns mix
                let (s, c) = crate::math::sin_cos(q);
                let r = &self.x_tree.r;
                let mut out = *r;
                for i in 0..3 {
                    let a = r[(i, 0)];
                    let b = r[(i, 1)];
                    out[(i, 0)] = a * c + b * s;
                    out[(i, 1)] = b * c - a * s;
                }
                Se3 { r: out, p: self.x_tree.p }
            }
            (JointType::Prismatic, _) => Se3 { r: self.x_tree.r, p: self.x_tree.p + self.x_tree.r * (self.axis * q) },
            _ => self.x_tree.mul(&self.motion(q)),
        }
    }
}

/// the read-only robot model
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Model {
    /// the robot's name
    pub name: String,
    /// joints (one per body) in topological order: parent index < own index
    pub joints: Vec<Joint>,
    /// world pose of the base frame
    pub base: Se3,
    /// tool frame in the link frame of `tool_body`
    pub tool: Se3,
    /// body that carries the tool
    pub tool_body: usize,
    /// default gravity in the base frame [m/s^2]
    pub gravity: Vec3,
    /// for each body, the list of its ancestors and itself, root first (the joints that move it)
    pub support: Vec<Vec<usize>>,
    /// true when every joint's parent is the previous one (a serial chain)
    pub is_chain: bool,
    /// the tool in the body frame of `tool_body`: frame_post * tool (derived, for the fast paths)
    pub tool_in_body: Se3,
    /// world pose of the frame in which the chain kernels place joint 0 (`Joint::x_tree_xz`):
    /// the base, turned about its z axis when joint 0's axis leaves the base's y-z plane
    pub base_xz: Se3,
    /// the root link: the body fixed to the base (a URDF's root link with the links welded to it),
    /// mass, COM and inertia about the COM in the base frame. It never moves with the joints, so
    /// no algorithm reads it (a fixed-base arm's dynamics do not depend on it); it is kept so that
    /// a robot mounted on another (`Robot.attach`: a mobile base) carries it, and so files keep it.
    /// Serialised last (`serial.rs` reads files written before it as a zero inertia)
    pub root_inertia: Inertia,
    /// constants derived from the joints for the fast paths (not serialised: rebuilt on load)
    #[serde(skip)]
    pub(crate) derived: crate::model::derived::Derived,
}

/// the largest offset or centre-of-mass distance a model may hold [m]: beyond it the products in
/// the inertias (m |c|^2, about 1e12 m^2 kg at most) could overflow to infinity
pub const MAX_LENGTH: f64 = 1e6;
/// the largest body mass [kg], inertia [kg m^2], motor inertia, gear ratio and friction a model may hold
pub const MAX_MAGNITUDE: f64 = 1e12;
/// the smallest non-zero body mass [kg] (a microgram): a denormal mass (5e-324) made the
/// articulated inertias of forward dynamics 1/0 = inf and the accelerations NaN
pub const MIN_MASS: f64 = 1e-9;
/// the smallest non-zero entry of an inertia tensor about the COM [kg m^2]: the smallest normal
/// float64 (2.2e-308); a denormal entry is corrupted data, and its reciprocal overflows (entries of
/// 1e-33 are ordinary round-off of rotated tensors and stay; an answer they make overflow is
/// refused by the bindings' finiteness check)
pub const MIN_INERTIA: f64 = f64::MIN_POSITIVE;

/// refuse a body whose mass, COM or inertia is not physical: a negative or non-finite mass, a
/// non-finite, asymmetric or indefinite tensor (M(q) could be indefinite), or magnitudes whose
/// products in the dynamics would overflow (a fuzzed URDF with a COM at 1e306 m gave an infinite
/// M); `who` names the body in the messages ("joint q2 ('elbow')")
fn check_inertia(who: &str, m: &Inertia) -> Result<()> {
    if !(m.mass >= 0.0) || !m.mass.is_finite() {
        return Err(Error::Model(format!("{who} body mass must be >= 0, got {}", m.mass)));
    }
    if m.com.iter().chain(m.i_com.iter()).any(|v| !v.is_finite()) {
        return Err(Error::Model(format!("{who} has a non-finite COM or inertia")));
    }
    if (m.i_com - m.i_com.transpose()).norm() > 1e-9 * (1.0 + m.i_com.norm()) {
        return Err(Error::Model(format!("{who} inertia tensor is not symmetric")));
    }
    // a physical inertia about the COM is positive semi-definite (else M(q) can be indefinite)
    let lowest = m.i_com.symmetric_eigenvalues().min();
    if lowest < -1e-9 * (1.0 + m.i_com.norm()) {
        return Err(Error::Model(format!("{who} inertia tensor is not positive semi-definite (smallest eigenvalue {lowest:.3e} kg m^2)")));
    }
    if !(m.com.amax() <= MAX_LENGTH) {
        return Err(Error::Model(format!("{who}: an offset or centre of mass {:e} m away is beyond the {MAX_LENGTH:e} m a model may span", m.com.amax())));
    }
    if m.mass != 0.0 && m.mass < MIN_MASS {
        return Err(Error::Model(format!("{who}: body mass {:e} kg is below the {MIN_MASS:e} kg a non-zero mass may have (use 0 for a massless link)", m.mass)));
    }
    if let Some(v) = m.i_com.iter().find(|v| **v != 0.0 && v.abs() < MIN_INERTIA) {
        return Err(Error::Model(format!("{who}: inertia entry {v:e} kg m^2 is below the {MIN_INERTIA:e} kg m^2 a non-zero entry may have (use 0)")));
    }
    if let Some(v) = [m.mass, m.i_com.amax()].iter().find(|v| !(**v <= MAX_MAGNITUDE)) {
        return Err(Error::Model(format!("{who}: a mass, inertia, friction or gear value {v:e} is beyond {MAX_MAGNITUDE:e}")));
    }
    Ok(())
}

/// refuse offsets and drive values whose products in the dynamics would overflow; every value is
/// finite here already
fn check_scale(who: &str, j: &Joint) -> Result<()> {
    let lengths = [j.x_tree.p.amax(), j.frame_post.p.amax()];
    if let Some(v) = lengths.iter().find(|v| !(**v <= MAX_LENGTH)) {
        return Err(Error::Model(format!("{who}: an offset or centre of mass {v:e} m away is beyond the {MAX_LENGTH:e} m a model may span")));
    }
    let sizes = [j.viscous, j.coulomb, j.coulomb_asym.abs(), j.friction_offset.abs(), j.motor_inertia, j.gear_ratio.abs()];
    if let Some(v) = sizes.iter().find(|v| !(**v <= MAX_MAGNITUDE)) {
        return Err(Error::Model(format!("{who}: a mass, inertia, friction or gear value {v:e} is beyond {MAX_MAGNITUDE:e}")));
    }
    Ok(())
}

impl Model {
    /// build and validate a model
    pub fn new(name: &str, mut joints: Vec<Joint>, base: Se3, tool: Se3, tool_body: Option<usize>) -> Result<Model> {
        let n = joints.len();
        if n == 0 {
            return Err(Error::Model("a robot needs at least one joint".into()));
        }
        for (i, j) in joints.iter_mut().enumerate() {
            if let Some(p) = j.parent {
                if p >= i {
                    return Err(Error::Model(format!("joint q{} ('{}') has parent {p}: parents must come before their children", i + 1, j.name)));
                }
            }
            let an = j.axis.norm();
            if !(an > 1e-9) || !an.is_finite() {
                return Err(Error::Model(format!("joint q{} ('{}') has a zero or non-finite axis", i + 1, j.name)));
            }
            j.axis /= an;
            j.axis_kind = if (j.axis - Vec3::x()).norm() < 1e-15 {
                AxisKind::X
            } else if (j.axis - Vec3::y()).norm() < 1e-15 {
                AxisKind::Y
            } else if (j.axis - Vec3::z()).norm() < 1e-15 {
                AxisKind::Z
            } else {
                AxisKind::General
            };
            let r = &j.x_tree.r;
            j.x_tree_rotx = if r[(0, 0)] == 1.0 && r[(0, 1)] == 0.0 && r[(0, 2)] == 0.0 && r[(1, 0)] == 0.0 && r[(2, 0)] == 0.0 && r[(1, 1)] == r[(2, 2)] && r[(2, 1)] == -r[(1, 2)] {
                Some((r[(1, 1)], r[(2, 1)]))
            } else {
                None
            };
            crate::math::check_rotation(&j.x_tree.r, 1e-6).map_err(|e| Error::Model(format!("joint q{} ('{}') placement: {e}", i + 1, j.name)))?;
            crate::math::check_rotation(&j.frame_post.r, 1e-6).map_err(|e| Error::Model(format!("joint q{} ('{}') link frame: {e}", i + 1, j.name)))?;
            if j.q_lower > j.q_upper {
                return Err(Error::Model(format!("joint q{} ('{}') has lower limit {} above upper limit {}", i + 1, j.name, j.q_lower, j.q_upper)));
            }
            if !j.coulomb_asym.is_finite() {
                return Err(Error::Model(format!("joint q{} ('{}'): the sign-dependent Coulomb term must be finite, got {}", i + 1, j.name, j.coulomb_asym)));
            }
            for v in [j.viscous, j.coulomb, j.motor_inertia] {
                if !(v >= 0.0) || !v.is_finite() {
                    return Err(Error::Model(format!("joint q{} ('{}'): friction and motor inertia must be finite and >= 0, got {v}", i + 1, j.name)));
                }
            }
            let who = format!("joint q{} ('{}')", i + 1, j.name);
            check_inertia(&who, &j.inertia)?;
            check_scale(&who, j)?;
        }
        for (what, x) in [("base", &base), ("tool", &tool)] {
            if !(x.p.amax() <= MAX_LENGTH) {
                return Err(Error::Model(format!("{what} offset {:e} m is beyond the {MAX_LENGTH:e} m a model may span", x.p.amax())));
            }
        }
        let tool_body = tool_body.unwrap_or(n - 1);
        if tool_body >= n {
            return Err(Error::Model(format!("tool body {tool_body} does not exist (the robot has {n} bodies)")));
        }
        let mut support = Vec::with_capacity(n);
        for i in 0..n {
            let mut s = vec![i];
            let mut k = joints[i].parent;
            while let Some(p) = k {
                s.push(p);
                k = joints[p].parent;
            }
            s.reverse();
            support.push(s);
        }
        let is_chain = joints.iter().enumerate().all(|(i, j)| j.parent == if i == 0 { None } else { Some(i - 1) });
        let tool_in_body = joints[tool_body].frame_post.mul(&tool);
        // the placements for the chain kernels (joint 0 seen from base_xz)
        let base_xz = crate::model::canonical::fill_xz(&mut joints, &base);
        let mut m = Model { name: name.into(), joints, base, tool, tool_body, gravity: Vec3::new(0.0, 0.0, -9.81), support, is_chain, tool_in_body, base_xz, root_inertia: Inertia::zero(), derived: Default::default() };
        m.refresh_derived();
        Ok(m)
    }

    /// the model with the root link's inertia (in the base frame, see `root_inertia`), checked as
    /// a body's inertia is
    pub fn with_root_inertia(mut self, root: Inertia) -> Result<Model> {
        check_inertia("the root link", &root)?;
        self.root_inertia = root;
        Ok(self)
    }

    /// rebuild the derived constants (packed placements, chain-kernel constants, body inertias)
    /// after `joints` were edited in place (inertias, axes, placements)
    pub fn refresh_derived(&mut self) {
        self.derived = crate::model::derived::Derived::new(self);
    }

    /// the constants of the revolute-z chain kernels, when the model is such a chain
    #[inline]
    pub fn rz_chain(&self) -> Option<&crate::model::rz_chain::RzChain> {
        self.derived.rz.as_ref()
    }

    /// number of degrees of freedom (= number of one-DOF joints = bodies)
    #[inline]
    pub fn nv(&self) -> usize {
        self.joints.len()
    }

    /// check a configuration-sized vector
    pub fn check_q(&self, what: &str, q: &[f64]) -> Result<()> {
        crate::error::check_vector(what, q, self.nv())
    }

    /// check that q lies within the joint limits of the prismatic joints
    pub fn check_prismatic_limits(&self, q: &[f64]) -> Result<()> {
        for (i, j) in self.joints.iter().enumerate() {
            if j.jtype == JointType::Prismatic && (q[i] < j.q_lower - 1e-12 || q[i] > j.q_upper + 1e-12) {
                return Err(Error::Limit {
                    joint: i,
                    name: j.name.clone(),
                    kind: "prismatic".into(),
                    value: q[i],
                    lower: j.q_lower,
                    upper: j.q_upper,
                    unit: "m".into(),
                });
            }
        }
        Ok(())
    }
}

pub mod canonical;
pub mod data;
pub(crate) mod derived;
pub mod dh;
pub mod joint_motion;
pub mod rz_chain;
pub mod serial;
pub mod urdf;
pub mod screws;
