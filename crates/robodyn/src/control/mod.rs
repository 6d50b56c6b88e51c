//! Closed-loop control: the simulator (plant integration with a controller in the loop) and the
//! built-in controllers of the course (Spong, Hutchinson & Vidyasagar 2006, ch. 8–9; Slotine &
//! Li 1991, ch. 7–9; Siciliano et al. 2009, ch. 8; Arimoto 1984 for learning control).
//!
//! - `signal`: sampled references q_d(t), qd_d(t), qdd_d(t) and sampled signals (disturbances,
//!   feedforward tables), interpolated between samples.
//! - `gain`: gains given as a scalar, n values (diagonal) or an n x n matrix.
//! - `controllers`: the `Controller` trait and the built-in laws (`Law`).
//! - `obstacles`: the obstacle task of resolved-acceleration control (an acceleration-level
//!   velocity damper per collision pair in the tool task's null space).
//! - `sim`: one generic loop (RK4 / semi-implicit Euler / explicit Euler), zero-order hold or
//!   continuous control, the realism switches and divergence detection.
//! - `shared`: M(q) and C qd + g computed once a stage for the controller and the plant when
//!   the law runs on the plant's own model.
//! - `ilc`: the iterative-learning update between trials.
//!
//! Sign conventions: the tracking error is e = q_d - q, e_dot = qd_d - qd (Spong); the sliding
//! variable is s = e_dot + Lambda e.
pub mod controllers;
pub mod gain;
pub mod ilc;
pub mod noise;
pub mod obstacles;
pub mod shared;
pub mod signal;
pub mod sim;

pub use controllers::{BuiltIn, Controller, CtrlIn, Law};
pub use gain::Gain;
pub use obstacles::ObstacleTask;
pub use signal::{Reference, Signal};
pub use sim::{simulate, Method, SimOutput, SimSetup};

#[cfg(test)]
mod tests;
