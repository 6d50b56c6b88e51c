//! Two-variable linear programs solved exactly by Seidel's incremental algorithm (Seidel 1991;
//! the scheme of toppra's `seidel` solver): maximise v . y over y = (u, x) subject to
//! slabs lo <= a u + b x <= hi (the two sides of one limit) and the box low <= y <= high.
//!
//! Slabs are taken in order; when the current optimum violates a side of slab i, the optimum
//! moves onto that side's line a_i u + b_i x = side, where a one-variable LP over the slabs before
//! i and the box gives the new optimum. The first two slabs of the order are the ones active last
//! time (warm start), so a stage that looks like the previous one needs about one pass.

/// the slack allowed on a slab, relative to its scale |a| + |b|
pub const TOL: f64 = 1e-10;
/// a slab's direction counts as parallel to the line below this fraction of its scale
const PARALLEL: f64 = 1e-14;

/// a slab lo <= a u + b x <= hi (either side may be infinite) as [a, b, lo, hi, w] with its scale
/// w = |a| + |b|: both sides of a limit cost one product, and slabs are not normalised (the slack
/// and the parallel test scale with w), so building one costs no division
pub type Slab = [f64; 5];

/// the slab lo <= a u + b x <= hi, stored with a >= 0 (the sign flipped when a < 0: the
/// 1-D passes at fixed x then take one branch)
#[inline(always)]
pub fn slab(a: f64, b: f64, lo: f64, hi: f64) -> Slab {
    if a < 0.0 {
        [-a, -b, -hi, -lo, b.abs() - a]
    } else {
        [a, b, lo, hi, a + b.abs()]
    }
}

/// the optimum of a 2-variable LP and the slabs that hold it (indices, or usize::MAX for the box)
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LpSol {
    /// the optimal (u, x)
    pub y: [f64; 2],
    /// the slabs active at the optimum (usize::MAX: a box bound or none)
    pub active: [usize; 2],
}

/// maximise v t subject to lo_k <= p_k t + q_k <= hi_k (scale w_k) and lo <= t <= hi; the
/// optimum and the active slab (usize::MAX: a bound), or None when infeasible. A bound is divided
/// out only when it cuts the current interval (a slab that leaves it alone costs two multiply-adds).
#[inline]
fn lp1d(v: f64, pq: impl Iterator<Item = (usize, f64, f64, f64, f64, f64)>, mut lo: f64, mut hi: f64) -> Option<(f64, usize)> {
    let (mut act_lo, mut act_hi) = (usize::MAX, usize::MAX);
    for (k, p, q, slo, shi, w) in pq {
        // with p > 0: (slo - q) / p <= t <= (shi - q) / p; with p < 0 the sides swap
        let (top, bottom) = if p > PARALLEL * w {
            (shi, slo)
        } else if p < -PARALLEL * w {
            (slo, shi)
        } else {
            if q > shi + TOL * w || q < slo - TOL * w {
                return None;
            }
            continue;
        };
        let sign = p.signum();
        if sign * (p * hi + q - top) > 0.0 {
            hi = (top - q) / p;
            act_hi = k;
            if lo > hi + TOL * (1.0 + hi.abs()) {
                return None;
            }
        }
        if sign * (p * lo + q - bottom) < 0.0 {
            lo = (bottom - q) / p;
            act_lo = k;
            if lo > hi + TOL * (1.0 + hi.abs()) {
                return None;
            }
        }
    }
    if lo > hi + TOL * (1.0 + hi.abs()) {
        return None;
    }
    if v > 0.0 {
        Some((hi.max(lo), act_hi))
    } else {
        Some((lo.min(hi), act_lo))
    }
}

/// t-range of `lo <= z + t d <= hi` intersected into (tlo, thi); false when infeasible
#[inline]
fn box_on_line(z: f64, d: f64, lo: f64, hi: f64, tlo: &mut f64, thi: &mut f64) -> bool {
    if d.abs() > 1e-14 {
        let (a, b) = ((lo - z) / d, (hi - z) / d);
        let (a, b) = if d > 0.0 { (a, b) } else { (b, a) };
        *tlo = tlo.max(a);
        *thi = thi.min(b);
        true
    } else {
        z >= lo - TOL && z <= hi + TOL
    }
}

/// maximise v . (u, x) subject to slabs[order[k]] and low <= (u, x) <= high (all bounds finite);
/// `order` lists the slabs to use, the warm-start slabs first. None when infeasible.
pub fn solve(v: [f64; 2], slabs: &[Slab], order: &[usize], low: [f64; 2], high: [f64; 2]) -> Option<LpSol> {
    for i in 0..2 {
        if low[i] > high[i] + TOL * (1.0 + high[i].abs()) {
            return None;
        }
    }
    let high = [high[0].max(low[0]), high[1].max(low[1])];
    // start at the best box corner; along a free axis (v_i = 0) at 0 when inside the box (any
    // point of that edge is optimal; 0 = no path acceleration violates fewer slabs)
    let start = |i: usize| if v[i] > 0.0 { high[i] } else if v[i] < 0.0 { low[i] } else { 0.0f64.clamp(low[i], high[i]) };
    let mut y = [start(0), start(1)];
    let mut active = [usize::MAX; 2];
    for (pos, &i) in order.iter().enumerate() {
        let s = &slabs[i];
        let val = s[0] * y[0] + s[1] * y[1];
        let tol = TOL * s[4];
        // the violated side becomes the line a u + b x = side
        let side = if val > s[3] + tol {
            s[3]
        } else if val < s[2] - tol {
            s[2]
        } else {
            continue;
        };
        let nn = s[0] * s[0] + s[1] * s[1];
        if !(nn > 0.0) {
            return None; // lo <= 0 <= hi fails
        }
        // the line: y = z + t d, z its point nearest the origin, d along it with |d|_1 = 1
        let inv = 1.0 / nn;
        let z = [side * s[0] * inv, side * s[1] * inv];
        let dn = 1.0 / s[4];
        let d = [-s[1] * dn, s[0] * dn];
        let (mut tlo, mut thi) = (f64::NEG_INFINITY, f64::INFINITY);
        if !box_on_line(z[0], d[0], low[0], high[0], &mut tlo, &mut thi) || !box_on_line(z[1], d[1], low[1], high[1], &mut tlo, &mut thi) {
            return None;
        }
        let earlier = order[..pos].iter().map(|&j| {
            let r = &slabs[j];
            (j, r[0] * d[0] + r[1] * d[1], r[0] * z[0] + r[1] * z[1], r[2], r[3], r[4])
        });
        let (t, act) = lp1d(v[0] * d[0] + v[1] * d[1], earlier, tlo, thi)?;
        y = [z[0] + t * d[0], z[1] + t * d[1]];
        active = [i, act];
    }
    Some(LpSol { y, active })
}

/// whether (u, x) = (0, 0) satisfies every slab (lo <= 0 <= hi within the slack): no
/// products, no branches
#[inline]
pub fn holds_at_rest(slabs: &[Slab]) -> bool {
    slabs.iter().fold(true, |ok, s| ok & (s[2] <= TOL * s[4]) & (s[3] >= -TOL * s[4]))
}

/// maximise (dir = 1) or minimise (dir = -1) u at fixed x subject to the slabs and lo <= u <= hi
pub fn solve_u(dir: f64, x: f64, slabs: &[Slab], lo: f64, hi: f64) -> Option<f64> {
    lp1d(dir, slabs.iter().enumerate().map(|(k, s)| (k, s[0], s[1] * x, s[2], s[3], s[4])), lo, hi).map(|(t, _)| t)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// brute force: the best vertex of all pairs of constraint lines (slab sides and box)
    fn brute(v: [f64; 2], slabs: &[Slab], low: [f64; 2], high: [f64; 2]) -> Option<f64> {
        // every side as a row a u + b x <= c
        let mut all: Vec<[f64; 3]> = Vec::new();
        for s in slabs {
            if s[3].is_finite() {
                all.push([s[0], s[1], s[3]]);
            }
            if s[2].is_finite() {
                all.push([-s[0], -s[1], -s[2]]);
            }
        }
        all.extend([[-1.0, 0.0, -low[0]], [1.0, 0.0, high[0]], [0.0, -1.0, -low[1]], [0.0, 1.0, high[1]]]);
        let mut best: Option<f64> = None;
        for i in 0..all.len() {
            for j in i + 1..all.len() {
                let (a, b) = (all[i], all[j]);
                let det = a[0] * b[1] - a[1] * b[0];
                if det.abs() < 1e-12 {
                    continue;
                }
                let y = [(a[2] * b[1] - b[2] * a[1]) / det, (a[0] * b[2] - b[0] * a[2]) / det];
                if all.iter().all(|r| r[0] * y[0] + r[1] * y[1] - r[2] <= 1e-9 * (1.0 + r[0].abs() + r[1].abs())) {
                    let f = v[0] * y[0] + v[1] * y[1];
                    best = Some(best.map_or(f, |g: f64| g.max(f)));
                }
            }
        }
        best
    }

    #[test]
    fn seidel_matches_vertex_enumeration() {
        // a fixed pseudo-random sequence (no rand dependency in the core)
        let mut seed = 12345u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut feasible = 0;
        for _ in 0..2000 {
            let m = 1 + ((rnd() + 1.0) * 6.0) as usize;
            // slabs of scales from 0.01 to 100 (the LP does not normalise them), some one-sided
            let slabs: Vec<Slab> = (0..m)
                .map(|_| {
                    let (a, b, c) = (rnd(), rnd(), rnd() * 0.5 + 0.2);
                    let k = 10f64.powf(2.0 * rnd());
                    let width = (rnd() + 1.0) * 2.0;
                    let lo = if rnd() > 0.3 { k * (c - width) } else { f64::NEG_INFINITY };
                    slab(k * a, k * b, lo, k * c)
                })
                .collect();
            let v = [rnd(), rnd()];
            let (low, high) = ([-2.0, -1.5], [1.0, 2.5]);
            let order: Vec<usize> = (0..m).collect();
            let got = solve(v, &slabs, &order, low, high);
            let want = brute(v, &slabs, low, high);
            match (got, want) {
                (Some(s), Some(w)) => {
                    feasible += 1;
                    let f = v[0] * s.y[0] + v[1] * s.y[1];
                    assert!((f - w).abs() < 1e-8, "optimum {f} vs {w}");
                    assert!(slabs.iter().all(|r| { let val = r[0] * s.y[0] + r[1] * s.y[1]; val <= r[3] + 1e-8 * r[4] && val >= r[2] - 1e-8 * r[4] }));
                }
                (None, None) => {}
                (g, w) => panic!("feasibility differs: {g:?} vs {w:?} for {slabs:?}"),
            }
        }
        assert!(feasible > 500, "{feasible}");
    }
}
