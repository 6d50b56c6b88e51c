//! Dynamic-parameter identification: the dynamics are linear in the parameters,
//! tau = Y(q, qd, qdd) pi (Atkeson, An & Hollerbach 1986; Khalil & Dombre 2002, ch. 12).
//!
//! Parameter layout (the columns of every regressor), for n joints:
//! - `10 n` rigid-body parameters, link by link, `[XX, XY, XZ, YY, YZ, ZZ, mx, my, mz, m]`:
//!   inertia about the origin of link frame i, first moments m c, mass, all in link frame i
//!   (the layout of `Robot.dynamic_parameters()`);
//! - with friction: `Fv` (n), then the Coulomb block, then `Fo` (n): symmetric Coulomb is one
//!   column per joint (`Fc`, multiplying sign(qd) or tanh(qd / eps)), sign-dependent Coulomb two
//!   (`Fc+` for qd > 0, `Fc-` for qd < 0, the torque values themselves, as the Robotics
//!   Toolbox's `Tc`);
//! - with armature: `Ia` (n), multiplying qdd.
mod chain;
pub mod regressor;

pub use regressor::{param_count, regressor, regressor_rows, regressor_slotine_li, regressor_slotine_li_rows, standard_parameters, CoulombLaw, RegressorOptions, RegressorWork};

#[cfg(test)]
mod tests;
