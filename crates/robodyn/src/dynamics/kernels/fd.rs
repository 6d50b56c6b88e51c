//! Chain forward dynamics: M qdd = tau - b by the chain CRBA, the chain RNEA with qdd = 0 and an
//! in-place Cholesky factorisation (the ABA of `aba.rs` stays for trees, general joints, tool
//! wrenches and the singular-M error).
use crate::dynamics::kernels::{crba::crba_k, rnea::rnea_single};
use crate::model::rz_chain::{RzChain, MAX_DOF};
use crate::model::Model;
use crate::simd::fnm;
use crate::dynamics::options::DynOptions;

/// the dimension of a kernel: N when the caller fixed it at compile time (N > 0: loops of known
/// length, unrolled, copies inlined), n otherwise
#[inline(always)]
pub(crate) const fn dim<const N: usize>(n: usize) -> usize {
    if N > 0 { N } else { n }
}

/// `f::<N, ..>(args)` with N = n for n in 1..=8 (the fixed-size kernels) and N = 0 (any n)
/// otherwise
#[macro_export]
#[doc(hidden)]
macro_rules! by_dim {
    ($n:expr, $f:ident $(::<$($g:ident),+>)? ($($a:expr),* $(,)?)) => {
        match $n {
            1 => $f::<1 $($(, $g)+)?>($($a),*),
            2 => $f::<2 $($(, $g)+)?>($($a),*),
            3 => $f::<3 $($(, $g)+)?>($($a),*),
            4 => $f::<4 $($(, $g)+)?>($($a),*),
            5 => $f::<5 $($(, $g)+)?>($($a),*),
            6 => $f::<6 $($(, $g)+)?>($($a),*),
            7 => $f::<7 $($(, $g)+)?>($($a),*),
            8 => $f::<8 $($(, $g)+)?>($($a),*),
            _ => $f::<0 $($(, $g)+)?>($($a),*),
        }
    };
}
pub(crate) use crate::by_dim;

/// the two terms of the chain's forward dynamics: b = RNEA(q, qd, 0) (C qd + g, with friction
/// when `opts.friction`; Featherstone 2008, Table 5.1) into `bias` (n) and M(q) by the chain CRBA
/// (Table 6.2, armature when `opts.armature`) into `mass` (n x n, row-major); sin / cos of q given;
/// n = N when N > 0
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn chain_terms<const N: usize, const F: bool>(
    model: &Model, chain: &RzChain, sin: &[f64], cos: &[f64], qd: &[f64], opts: &DynOptions, bias: &mut [f64], mass: &mut [f64],
) {
    let links = &chain.links[..dim::<N>(chain.links.len())];
    rnea_single::<F, true, false>(model, links, sin, cos, qd, &[], opts, bias);
    let armature = opts.armature;
    crba_k::<F>(links, sin, cos, |i| if armature { model.joints[i].armature() } else { 0.0 }, mass);
}

/// M x = r in place: the factorisation M = L D L^T (L unit lower triangular, D diagonal; the
/// square-root-free Cholesky, Golub & Van Loan 2013, Alg. 4.1.2) row by row into the strict lower
/// triangle of `l` (n x n, row-major; the upper triangle is not read), then L y = r,
/// L^T x = D^-1 y; n = N when N > 0 (unrolled, on the stack). False (`l`, `r` unspecified) when M
/// is not safely positive definite
#[inline(always)]
pub(crate) fn spd_solve<const N: usize, const F: bool>(l: &mut [f64], n: usize, r: &mut [f64]) -> bool {
    let n = dim::<N>(n);
    let (l, r) = (&mut l[..n * n], &mut r[..n]);
    // row i: u_ij = L_ij D_j = m_ij - sum_k<j u_ik L_jk, D_i = m_ii - sum_k<i u_ik L_ik; 1 / D_i kept
    // u: row i's u_ij for j < i, each written before it is read (one buffer for every row)
    let (mut inv, mut u) = ([0.0; MAX_DOF], [0.0; MAX_DOF]);
    for i in 0..n {
        for j in 0..i {
            let mut t = l[i * n + j];
            for k in 0..j {
                t = fnm::<f64, F>(u[k], l[j * n + k], t);
            }
            u[j] = t;
        }
        let mut d = l[i * n + i];
        for k in 0..i {
            let lik = u[k] * inv[k];
            l[i * n + k] = lik;
            d = fnm::<f64, F>(u[k], lik, d);
        }
        #[allow(clippy::neg_cmp_op_on_partial_ord)] // also catches NaN
        if !(d > 1e-12 * l[i * n + i].abs()) || !d.is_finite() {
            return false;
        }
        inv[i] = 1.0 / d;
    }
    // L y = r, then x = D^-1 y - L^T x (from the last row up)
    for i in 0..n {
        let mut t = r[i];
        for k in 0..i {
            t = fnm::<f64, F>(l[i * n + k], r[k], t);
        }
        r[i] = t;
    }
    for i in (0..n).rev() {
        // the terms from the last row up: x_{i+1}, found just before, enters last (one multiply-add
        // on the chain from row to row instead of n - 1 - i)
        let mut t = r[i] * inv[i];
        for k in (i + 1..n).rev() {
            t = fnm::<f64, F>(l[k * n + i], r[k], t);
        }
        r[i] = t;
    }
    true
}

/// forward dynamics on the chain: M qdd = tau - b (b = RNEA(q, qd, 0) with friction), by CRBA and
/// Cholesky; `scratch` holds n x n values. False (and `qdd` unspecified) when M is not safely
/// positive definite: the caller then runs the ABA, which reports a singular M.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn forward_single<const F: bool>(
    model: &Model, chain: &RzChain, sin: &[f64], cos: &[f64], qd: &[f64], tau: &[f64], opts: &DynOptions, mass: &mut [f64], qdd: &mut [f64],
) -> bool {
    by_dim!(chain.links.len(), forward_n::<F>(model, chain, sin, cos, qd, tau, opts, mass, qdd))
}

/// `forward_single` with n = N when N > 0
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn forward_n<const N: usize, const F: bool>(
    model: &Model, chain: &RzChain, sin: &[f64], cos: &[f64], qd: &[f64], tau: &[f64], opts: &DynOptions, mass: &mut [f64], qdd: &mut [f64],
) -> bool {
    let n = dim::<N>(chain.links.len());
    let (qdd, tau) = (&mut qdd[..n], &tau[..n]);
    let mut bias = [0.0; MAX_DOF];
    chain_terms::<N, F>(model, chain, sin, cos, qd, opts, &mut bias[..n], mass);
    for i in 0..n {
        qdd[i] = tau[i] - bias[i];
    }
    spd_solve::<N, F>(mass, n, qdd)
}
