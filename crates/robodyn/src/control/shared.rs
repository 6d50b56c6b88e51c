//! Dynamics shared by the controller and the plant within a stage.
//!
//! When a law ends in tau = M(q) a + b(q, qd) (computed torque, sliding mode, robust, resolved
//! acceleration) on the plant's own model, and it sees the true state (continuous control, no
//! noise or quantisation), one CRBA (Featherstone 2008, Table 6.2) and one bias RNEA
//! (b0 = C qd + g = RNEA(q, qd, 0), Table 5.1) per stage serve both sides: the controller takes
//! tau_c = M a + b0 (+ its friction) instead of its own RNEA, and the plant solves
//! M qdd = tau_p - b0 (- its friction) by Cholesky: the chain forward dynamics of
//! `dynamics/kernels/fd.rs`, whose two terms (`chain_terms`) are computed here once for both and
//! whose fixed-size Cholesky solve (`spd_solve`) the plant uses. Both run with n fixed at compile
//! time for n <= 8 (`by_dim!`).
use crate::dynamics::kernels::fd::{by_dim, chain_terms, dim, spd_solve};
use crate::model::rz_chain::RzChain;
use crate::model::data::Data;
use crate::model::Model;
use crate::dynamics::options::{friction, DynOptions};

/// the per-stage terms: M(q) (n x n, row-major; its Cholesky factor once the plant has solved)
/// and b0(q, qd) = C(q, qd) qd + g(q) without friction
#[derive(Clone, Debug)]
pub struct SharedTerms {
    pub m: Vec<f64>,
    pub b0: Vec<f64>,
    /// gravity, armature of both sides; no friction (added per side)
    opts: DynOptions,
}

/// true when `a` and `b` are the same model (every parameter, to the bit)
pub fn same_model(a: &Model, b: &Model) -> bool {
    std::ptr::eq(a, b) || matches!((postcard::to_allocvec(a), postcard::to_allocvec(b)), (Ok(x), Ok(y)) if x == y)
}

impl SharedTerms {
    /// the shared terms for a plant on the chain kernels whose model the controller uses with
    /// the same gravity and armature (`ctrl`); None otherwise
    pub fn new(plant: &Model, plant_opts: &DynOptions, ctrl: Option<(&Model, &DynOptions)>) -> Option<SharedTerms> {
        let (cm, co) = ctrl?;
        let fits = plant.rz_chain().is_some() && co.gravity == plant_opts.gravity && co.armature == plant_opts.armature && same_model(cm, plant);
        let n = plant.nv();
        fits.then(|| SharedTerms { m: vec![0.0; n * n], b0: vec![0.0; n], opts: DynOptions { gravity: plant_opts.gravity, friction: false, armature: plant_opts.armature } })
    }

    /// M(q) and b0(q, qd) of the plant's model
    pub fn compute(&mut self, model: &Model, data: &mut Data, q: &[f64], qd: &[f64]) {
        let chain = model.rz_chain().expect("SharedTerms::new checked the chain kernel");
        terms(model, chain, &mut data.scratch.sin_q, &mut data.scratch.cos_q, q, qd, &self.opts, &mut self.m, &mut self.b0)
    }

    /// the plant: M qdd = tau_p - b0 - friction (its own when `friction`); false when M is not
    /// positive definite (the caller's forward dynamics then reports it)
    /// (n = N when N > 0)
    #[inline(always)]
    pub fn plant_qdd<const N: usize>(&mut self, model: &Model, qd: &[f64], tau_p: &[f64], friction_on: bool, qdd: &mut [f64]) -> bool {
        let n = dim::<N>(self.b0.len());
        let (b0, tau_p, qdd) = (&self.b0[..n], &tau_p[..n], &mut qdd[..n]);
        if friction_on {
            for i in 0..n {
                qdd[i] = tau_p[i] - b0[i] - friction(&model.joints[i], qd[i]);
            }
        } else {
            // (x - 0 is x: the friction-free rows as the friction rows with f = 0)
            for i in 0..n {
                qdd[i] = tau_p[i] - b0[i];
            }
        }
        solve(&mut self.m, n, qdd)
    }
}

/// the controller: tau = M a + b0 (+ its own friction when `opts.friction`), equal to
/// RNEA(q, qd, a) with the same options
pub fn law_torque(model: &Model, opts: &DynOptions, m: &[f64], b0: &[f64], qd: &[f64], a: &[f64], tau: &mut [f64]) {
    by_dim!(b0.len(), law_torque_n(model, opts, m, b0, qd, a, tau))
}

/// `law_torque` with n = N when N > 0
#[inline(always)]
pub(super) fn law_torque_n<const N: usize>(model: &Model, opts: &DynOptions, m: &[f64], b0: &[f64], qd: &[f64], a: &[f64], tau: &mut [f64]) {
    let n = dim::<N>(b0.len());
    let (m, a) = (&m[..n * n], &a[..n]);
    for i in 0..n {
        let row = &m[i * n..][..n];
        let f = if opts.friction { friction(&model.joints[i], qd[i]) } else { 0.0 };
        tau[i] = row.iter().zip(a).map(|(x, y)| x * y).sum::<f64>() + b0[i] + f;
    }
}

/// sin and cos of q, b0 = RNEA(q, qd, 0) and M(q) on the chain kernels (W unused: the chain
/// kernels work on one state)
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn terms_k<const W: usize, const F: bool>(model: &Model, chain: &RzChain, sin: &mut [f64], cos: &mut [f64], q: &[f64], qd: &[f64], opts: &DynOptions, m: &mut [f64], b0: &mut [f64]) {
    chain.fill_sin_cos::<F>(&q[..model.nv()], sin, cos);
    by_dim!(model.nv(), chain_terms::<F>(model, chain, sin, cos, qd, opts, b0, m))
}

/// M x = r in place by Cholesky (W unused)
#[inline(always)]
fn solve_k<const W: usize, const F: bool>(m: &mut [f64], n: usize, r: &mut [f64]) -> bool {
    by_dim!(n, spd_solve::<F>(m, n, r))
}

crate::simd::dispatch! {
    /// `terms_k` compiled for the CPU
    fn terms(model: &Model, chain: &RzChain, sin: &mut [f64], cos: &mut [f64], q: &[f64], qd: &[f64], opts: &DynOptions, m: &mut [f64], b0: &mut [f64]) = terms_k
}

crate::simd::dispatch! {
    /// `solve_k` compiled for the CPU
    fn solve(m: &mut [f64], n: usize, r: &mut [f64]) -> bool = solve_k
}
