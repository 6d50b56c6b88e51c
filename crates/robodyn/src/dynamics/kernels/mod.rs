//! Fast kernels for serial chains of revolute joints about z whose placements rotate by Rx(alpha)
//! (every DH arm without prismatic joints, standard or modified, e.g. the Puma 560 and the Panda).
//!
//! Joint i's placement is then `R_i = Rx(alpha_i) Rz(q_i)` with a constant offset `p_i` (in the
//! parent frame), so every rotation is two plane rotations (8 multiply-adds instead of 15), the
//! joint column is `e_z` (`S^T f` = `n_z`, `v x S qd` = two updates), and the composite inertia
//! `(m, h = m c, I_o)` is 10 numbers rotated with double angles. The algorithms are those of
//! `rnea.rs` (Featherstone 2008 Table 5.1) and `crba.rs` (Table 6.2); forward dynamics is
//! `M^-1 (tau - C qd - g - friction)` by CRBA, the RNEA with qdd = 0 and a Cholesky solve (the ABA
//! of `aba.rs` is kept for trees, general joints, tool wrenches and the singular-M error).
//!
//! The kernels are generic over the lane type `T` (`f64` for one state, `Lanes<4>` / `Lanes<8>`
//! for 4 / 8 states at once, one per SIMD lane) and over `F` (fused multiply-adds, used only in
//! the builds compiled with FMA, chosen at run time).
//!
//! Files by algorithm: `chain_step.rs` (the shared placement step), `rnea.rs` (one state),
//! `rnea_rows.rs` (N states in lanes), `crba.rs`, `fd.rs`; the chain constants are derived once
//! in `model::rz_chain`. `packed.rs` holds the packed 3-vectors of the general single-state paths.
pub(crate) mod chain_step;
pub mod crba;
pub mod fd;
pub(crate) mod packed;
pub mod rnea;
pub mod rnea_rows;
