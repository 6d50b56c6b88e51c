//! Motion timing above the dynamics: how fast a robot can follow a joint-space path within its
//! velocity, acceleration and torque limits (TOPP-RA, `toppra`), on piecewise-cubic paths
//! (`path`; the C2 spline through waypoints in `spline`), with exact two-variable LPs (`lp2d`, Seidel's algorithm).
pub mod lp2d;
pub mod path;
pub mod spline;
pub mod toppra;

#[cfg(test)]
mod tests;
