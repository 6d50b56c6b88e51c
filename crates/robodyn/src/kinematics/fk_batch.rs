//! Batched tool poses of a serial chain, several configurations per SIMD register.
//!
//! Each scalar of the pose (R: 9, p: 3) is held as `Lanes<W>`, one configuration per lane, so
//! every product is one vector instruction; the kernel is compiled by `simd::dispatch!` for
//! AVX-512 (W = 8), AVX2 + FMA (W = 4) or any CPU (W = 4), picked at run time. DH-like joints take
//! the fused step `simd::rx_rz`. At level avx2 the chains of revolute-z joints run the intrinsics
//! twin `avx2::Plan` (the same values as the lane kernel), which checks the angles as it reads them
//! and writes large outputs by streaming stores (`Stores`).
use crate::math::{Mat3, Se3};
use crate::model::{JointType, Model};
use crate::simd::{fm, rx_rz, rz, Lanes, Ln};

#[inline(always)]
fn splat<const W: usize>(v: f64) -> Lanes<W> {
    Lanes::splat(v)
}

/// one block of W configurations: q (W rows of n, row-major) -> out (W rows of 16)
#[inline(always)]
fn block<const W: usize>(model: &Model, q: &[f64], out: &mut [f64]) {
    let n = model.nv();
    let b = &model.base;
    // pose lanes: r[i][j], p[i]
    let mut r: [[Lanes<W>; 3]; 3] = [[splat(0.0); 3]; 3];
    let mut p: [Lanes<W>; 3] = [splat(0.0); 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = splat(b.r[(i, j)]);
        }
        p[i] = splat(b.p[i]);
    }
    let mut qj = [0.0; W];
    for (k, jt) in model.joints.iter().enumerate().take(model.tool_body + 1) {
        for l in 0..W {
            qj[l] = q[l * n + k];
        }
        // x <- x * x_tree
        let xt = &jt.x_tree;
        for i in 0..3 {
            for l in 0..W {
                p[i][l] += r[i][0][l] * xt.p[0] + r[i][1][l] * xt.p[1] + r[i][2][l] * xt.p[2];
            }
        }
        if let Some((ca, sa)) = jt.x_tree_rotx {
            // r <- r Rx(alpha): columns 1 and 2 mix
            for i in 0..3 {
                for l in 0..W {
                    let a1 = r[i][1][l];
                    let a2 = r[i][2][l];
                    r[i][1][l] = a1 * ca + a2 * sa;
                    r[i][2][l] = a2 * ca - a1 * sa;
                }
            }
        } else {
            let mut r2: [[Lanes<W>; 3]; 3] = [[splat(0.0); 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    for l in 0..W {
                        r2[i][j][l] = r[i][0][l] * xt.r[(0, j)] + r[i][1][l] * xt.r[(1, j)] + r[i][2][l] * xt.r[(2, j)];
                    }
                }
            }
            r = r2;
        }
        // x <- x * motion(q)
        let a = jt.axis;
        match jt.jtype {
            JointType::Prismatic => {
                for i in 0..3 {
                    for l in 0..W {
                        p[i][l] += (r[i][0][l] * a.x + r[i][1][l] * a.y + r[i][2][l] * a.z) * qj[l];
                    }
                }
            }
            JointType::Revolute if jt.axis_kind == crate::model::AxisKind::Z => {
                // r <- r Rz(q): only columns 0 and 1 mix
                let (s, c) = Lanes(qj).sin_cos::<false>();
                for row in r.iter_mut() {
                    (row[0], row[1]) = rz::<Lanes<W>, false>(row[0], row[1], c, s);
                }
            }
            JointType::Revolute => {
                let (s, c) = crate::math::sin_cos_lanes(qj);
                // Rodrigues in lanes: M = c I + s S(a) + (1 - c) a a^T, then r <- r M
                let mut m: [[Lanes<W>; 3]; 3] = [[splat(0.0); 3]; 3];
                let av = [a.x, a.y, a.z];
                for i in 0..3 {
                    for j in 0..3 {
                        for l in 0..W {
                            let v = 1.0 - c[l];
                            let skew = match (i, j) {
                                (0, 1) => -av[2],
                                (0, 2) => av[1],
                                (1, 0) => av[2],
                                (1, 2) => -av[0],
                                (2, 0) => -av[1],
                                (2, 1) => av[0],
                                _ => 0.0,
                            };
                            m[i][j][l] = if i == j { c[l] } else { 0.0 } + s[l] * skew + v * av[i] * av[j];
                        }
                    }
                }
                let mut r3: [[Lanes<W>; 3]; 3] = [[splat(0.0); 3]; 3];
                for i in 0..3 {
                    for j in 0..3 {
                        for l in 0..W {
                            r3[i][j][l] = r[i][0][l] * m[0][j][l] + r[i][1][l] * m[1][j][l] + r[i][2][l] * m[2][j][l];
                        }
                    }
                }
                r = r3;
            }
        }
    }
    // tool: x <- x * frame_post * tool
    let t = model.joints[model.tool_body].frame_post.mul(&model.tool);
    for l in 0..W {
        let o = &mut out[16 * l..16 * l + 16];
        for i in 0..3 {
            for j in 0..3 {
                o[4 * i + j] = r[i][0][l] * t.r[(0, j)] + r[i][1][l] * t.r[(1, j)] + r[i][2][l] * t.r[(2, j)];
            }
            o[4 * i + 3] = p[i][l] + r[i][0][l] * t.p[0] + r[i][1][l] * t.p[1] + r[i][2][l] * t.p[2];
        }
        o[12] = 0.0;
        o[13] = 0.0;
        o[14] = 0.0;
        o[15] = 1.0;
    }
}

/// a joint of the fast kernel: revolute z with placement rotation Rx(alpha)
#[derive(Clone, Copy, Default)]
struct FastJoint {
    ca: f64,
    sa: f64,
    /// theta offset: the joint turns by Rz(q + theta)
    theta: f64,
    t: [f64; 3],
}

impl FastJoint {
    /// the placement Rx(alpha) (cos, sin) and translation t, each constant within round-off of an
    /// exact value taken as that value (`snap_unit`, `snap_zero`)
    fn new(ca: f64, sa: f64, theta: f64, t: [f64; 3]) -> Self {
        let scale = t[0].hypot(t[1]).hypot(t[2]);
        FastJoint { ca: snap_unit(ca), sa: snap_unit(sa), theta, t: t.map(|x| snap_zero(x, scale)) }
    }
}

/// round-off (relative) below which a placement constant is taken as exactly 0 or +-1
const SNAP: f64 = 1e-15;

/// `x`, or 0 when |x| <= 1e-15 `scale`: a translation's round-off (the 1e-28 m or 6e-18 m that an
/// rpy origin leaves in the canonical form's offsets), which then costs no product
fn snap_zero(x: f64, scale: f64) -> f64 {
    if x.abs() <= SNAP * scale { 0.0 } else { x }
}

/// `x`, or 0 / +-1 when within 1e-15 of it: cos and sin of an alpha that is a right angle to
/// rounding (cos(pi/2) is 6.1e-17 in floating point). Moves a pose by 1e-15 at most, and lets the
/// AVX2 twin copy an entry where it would multiply by 0 and 1 (`avx2::Twist`)
fn snap_unit(x: f64) -> f64 {
    let x = snap_zero(x, 1.0);
    if (x.abs() - 1.0).abs() <= SNAP { 1f64.copysign(x) } else { x }
}

/// the joints of the tool's chain when every one is a revolute z joint placed by Rx(alpha) and a
/// translation (every DH robot without offsets), else None
fn fast_joints(model: &Model) -> Option<Vec<FastJoint>> {
    model.joints.iter().take(model.tool_body + 1).map(|j| match (j.jtype, j.axis_kind, j.x_tree_xz) {
        (JointType::Revolute, crate::model::AxisKind::Z, Some(xz)) => Some(FastJoint::new(xz.ca, xz.sa, xz.theta, [xz.p.x, xz.p.y, xz.p.z])),
        _ => None,
    }).collect()
}

/// fold the tool's rotation into the fast joints: post.r = Rz(g) Rx(b) Rz(d) (ZXZ Euler angles),
/// Rz(g) joins the last joint's theta and Rx(b) Rz(d), with the translation Rz(-g) post.p before
/// it, becomes one more fused step (q = 0): one lane step per block instead of a 3x3 product per
/// configuration. Answers what is left of the tool (the identity, or the tool itself when its
/// angles are ill-conditioned: b near 0 or pi but not exactly)
fn fold_tool(js: &mut Vec<FastJoint>, post: &Se3) -> Se3 {
    let r = &post.r;
    if *r == Mat3::identity() || js.is_empty() {
        return *post;
    }
    let sb = r[(2, 0)].hypot(r[(2, 1)]);
    let (g, cb, sb, d) = if sb < 1e-15 {
        // a turn about z only (b = 0), or about z then Rx(pi)
        (r[(1, 0)].atan2(r[(0, 0)]), r[(2, 2)].signum(), 0.0, 0.0)
    } else if sb > 1e-6 {
        (r[(0, 2)].atan2(-r[(1, 2)]), r[(2, 2)], sb, r[(2, 0)].atan2(r[(2, 1)]))
    } else {
        return *post;
    };
    let last = js.len() - 1;
    js[last].theta += g;
    let t = crate::math::rotz(-g) * post.p;
    js.push(FastJoint::new(cb, sb, d, [t.x, t.y, t.z]));
    Se3::identity()
}

/// one block of W configurations through the fast kernel: per joint and row, p += R t, then
/// R <- R Rx(alpha) Rz(q) fused in registers
#[inline(always)]
fn block_fast<const W: usize, const F: bool>(js: &[FastJoint], tool_sc: (f64, f64), base: &crate::math::Se3, post: &crate::math::Se3, n: usize, q: &[f64], out: &mut [f64]) {
    let mut r: [[Lanes<W>; 3]; 3] = [[splat(0.0); 3]; 3];
    let mut p: [Lanes<W>; 3] = [splat(0.0); 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = splat(base.r[(i, j)]);
        }
        p[i] = splat(base.p[i]);
    }
    for (k, jt) in js.iter().enumerate() {
        // joint k turns by q_k + theta; the folded tool step (k = n) by its fixed theta
        let (s, c) = if k < n { Lanes(std::array::from_fn(|l| q[l * n + k] + jt.theta)).sin_cos::<F>() } else { (splat(tool_sc.0), splat(tool_sc.1)) };
        let (ca, sa) = (splat(jt.ca), splat(jt.sa));
        let t: [Lanes<W>; 3] = [splat(jt.t[0]), splat(jt.t[1]), splat(jt.t[2])];
        for (ri, pi) in r.iter_mut().zip(p.iter_mut()) {
            *pi = fm::<_, F>(ri[0], t[0], fm::<_, F>(ri[1], t[1], fm::<_, F>(ri[2], t[2], *pi)));
            *ri = rx_rz::<_, F>(*ri, ca, sa, c, s);
        }
    }
    write_poses(&r, &p, post, out);
}

/// the W poses x * post as rows of 16 (row-major 4x4) into `out`; apart from the kernels (not
/// inlined) so that their code does not change with this one's
#[inline(never)]
fn write_poses<const W: usize>(r: &[[Lanes<W>; 3]; 3], p: &[Lanes<W>; 3], post: &crate::math::Se3, out: &mut [f64]) {
    // tool: x <- x * post (a pure translation, or none, for most DH tools)
    let post_turns = post.r != crate::math::Mat3::identity();
    for l in 0..W {
        let o = &mut out[16 * l..16 * l + 16];
        for i in 0..3 {
            for j in 0..3 {
                o[4 * i + j] = if post_turns { r[i][0][l] * post.r[(0, j)] + r[i][1][l] * post.r[(1, j)] + r[i][2][l] * post.r[(2, j)] } else { r[i][j][l] };
            }
            o[4 * i + 3] = p[i][l] + r[i][0][l] * post.p[0] + r[i][1][l] * post.p[1] + r[i][2][l] * post.p[2];
        }
        o[12] = 0.0;
        o[13] = 0.0;
        o[14] = 0.0;
        o[15] = 1.0;
    }
}

/// the rows of `qs` in blocks of W, the last rows one at a time
#[inline(always)]
fn run<const W: usize, const F: bool>(model: &Model, qs: &[f64], out: &mut [f64]) {
    let n = model.nv();
    let full = qs.len() / n / W * W;
    let (qf, qt) = qs.split_at(full * n);
    let (of, ot) = out.split_at_mut(full * 16);
    if let Some(mut js) = fast_joints(model) {
        let post = fold_tool(&mut js, &model.tool_in_body);
        let tool_sc = tool_sin_cos(&js, n);
        for (qb, ob) in qf.chunks_exact(W * n).zip(of.chunks_exact_mut(W * 16)) {
            block_fast::<W, F>(&js, tool_sc, &model.base_xz, &post, n, qb, ob);
        }
    } else {
        for (qb, ob) in qf.chunks_exact(W * n).zip(of.chunks_exact_mut(W * 16)) {
            block::<W>(model, qb, ob);
        }
    }
    for (qb, ob) in qt.chunks_exact(n).zip(ot.chunks_exact_mut(16)) {
        block::<1>(model, qb, ob);
    }
}

/// sin and cos of the folded tool step's theta (the step after the n joints, if any), once for
/// all blocks
fn tool_sin_cos(js: &[FastJoint], n: usize) -> (f64, f64) {
    js.get(n).map_or((0.0, 1.0), |jt| (jt.theta.sin(), jt.theta.cos()))
}

/// true when every value of `qs` is below 1e5 in magnitude (so finite), at the CPU's vector width
#[inline(always)]
fn small<const W: usize, const F: bool>(qs: &[f64]) -> bool {
    // a branch-free fold vectorises (`all` stops early and does not)
    qs.iter().fold(true, |ok, v| ok & (v.abs() < 1e5))
}

crate::simd::dispatch! {
    /// `run` compiled for the CPU: 8 configurations per AVX-512 register, 4 per AVX2 register
    fn run_rows(model: &Model, qs: &[f64], out: &mut [f64]) = run
}

crate::simd::dispatch! {
    /// `small` compiled for the CPU (apart from `run_rows`: inlined there, it changed the
    /// kernel's code and cost the UR5 a quarter more time)
    fn all_small(qs: &[f64]) -> bool = small
}

/// how the batched kernels write the poses (the AVX2 twin; the other levels take plain stores)
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stores {
    /// plain stores: the poses stay in cache for a caller that reads them next (small batches)
    Cached,
    /// streaming (non-temporal) stores: an output larger than the cache goes to memory without
    /// each line being read first, half the memory traffic of plain stores (`avx2::Sink`)
    Streaming,
}

/// true when `fk_chain_batch` applies: a serial chain and every revolute angle below 1e5 rad
pub fn applies(model: &Model, qs: &[f64]) -> bool {
    model.is_chain && all_small(qs)
}

/// `fk_chain_batch` when it applies (a serial chain, every value of `qs` below 1e5 in magnitude):
/// true; else false, and `out` may be partly written (the caller computes these rows another way
/// or reports the bad value). The AVX2 twin checks the values as it reads them; the other levels
/// scan `qs` first, at the CPU's vector width
pub fn fk_chain_rows(model: &Model, qs: &[f64], out: &mut [f64], stores: Stores) -> bool {
    let n = model.nv();
    let rows = qs.len() / n.max(1);
    debug_assert!(out.len() == rows * 16);
    if n == 0 || !model.is_chain {
        return false;
    }
    let (qs, out) = (&qs[..rows * n], &mut out[..rows * 16]);
    #[cfg(target_arch = "x86_64")]
    if let Some(ok) = twin(model, qs, out, stores) {
        return ok;
    }
    let _ = stores;
    if !all_small(qs) {
        return false;
    }
    run_rows(model, qs, out);
    true
}

/// tool poses (16 values each, row-major 4x4) of the configurations in `qs` (rows of n);
/// requires `applies(model, qs)`
pub fn fk_chain_batch(model: &Model, qs: &[f64], out: &mut [f64]) {
    let n = model.nv();
    let rows = qs.len() / n;
    debug_assert!(out.len() == rows * 16);
    let (qs, out) = (&qs[..rows * n], &mut out[..rows * 16]);
    #[cfg(target_arch = "x86_64")]
    if let Some(ok) = twin(model, qs, out, Stores::Cached) {
        debug_assert!(ok, "fk_chain_batch: requires applies()");
        return;
    }
    run_rows(model, qs, out);
}

/// the rows through the AVX2 twin when level avx2 runs and the chain takes the fast kernel:
/// Some(every value of `qs` below 1e5 in magnitude), else None (another level or kernel)
#[cfg(target_arch = "x86_64")]
fn twin(model: &Model, qs: &[f64], out: &mut [f64], stores: Stores) -> Option<bool> {
    if crate::simd::level() != crate::simd::Level::Avx2 {
        return None;
    }
    let mut js = fast_joints(model)?;
    let post = fold_tool(&mut js, &model.tool_in_body);
    let n = model.nv();
    let full = qs.len() / n / 4 * 4;
    let (qf, qt) = qs.split_at(full * n);
    let (of, ot) = out.split_at_mut(full * 16);
    let plan = avx2::Plan::new(&js, tool_sin_cos(&js, n), &model.base_xz, &post, n);
    // SAFETY: level avx2 runs only on a CPU with AVX2 and FMA (`simd::level`)
    let ok = unsafe { plan.run(qf, of, stores == Stores::Streaming) } & small::<4, true>(qt);
    for (qb, ob) in qt.chunks_exact(n).zip(ot.chunks_exact_mut(16)) {
        block::<1>(model, qb, ob);
    }
    Some(ok)
}

/// The AVX2 + FMA twin of `block_fast` (4 configurations per register), written with intrinsics:
/// the lane code of `block_fast` left the compiler 16 ymm registers for 12 pose lanes, sin, cos
/// and the joint constants, so it spilled, and it wrote the poses out with 64 scalar extracts and
/// stores per block. Here each block first takes sin / cos of every joint (`sin_cos`, the same
/// operations as `math::sin_cos_lanes_f::<4, true>`, so bit for bit its values) and checks the
/// angles' range on the way (`Plan::run`), then runs the three rows of [R | p] through the steps
/// together (12 registers; sin, cos and the step constants as memory operands), each step's
/// products by the exact 0 and 1 of a right-angle alpha, an unturned tool step and a zero
/// translation entry left out (`Step`): the same operations as `block_fast::<4, true>` on what is
/// left, so its values bit for bit (a zero's sign aside). The rows of the 4 poses go out by 4x4
/// transposes (4 unpacks, 4 lane-half permutes) through `Sink`.
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::FastJoint;
    use crate::math::{Mat3, Se3};
    use std::arch::x86_64::*;

    /// -x (the sign bit flipped, as the lanes' negation)
    #[inline(always)]
    unsafe fn neg(x: __m256d) -> __m256d {
        _mm256_xor_pd(x, _mm256_set1_pd(-0.0))
    }

    /// sin and cos of 4 angles below 1e5 rad in magnitude (`Plan::run` checks it): the
    /// reduction, polynomials (Estrin) and quadrant fix-up of `math::sin_cos_lanes_f::<4, true>`
    #[cfg(test)]
    #[inline(always)]
    pub(super) unsafe fn sin_cos(x: __m256d) -> (__m256d, __m256d) {
        let [[s, c]] = sin_cos_k([x]);
        (s, c)
    }

    /// `sin_cos` of K vectors at once, [sin, cos] each, every stage for all K before the next:
    /// one sin / cos is a chain of about 30 dependent operations, and the CPU's scheduler sees
    /// only a few dozen operations ahead, so K chains side by side keep its multiply-add units
    /// busy where one chain at a time left them waiting (`Plan::run` takes three joints at a
    /// time: 15 % less time than one at a time on the AVX2 EPYC, two: 7 %). Loops over K, not closures: a closure does not
    /// take the caller's target features, and the intrinsics in it would be calls
    #[inline(always)]
    unsafe fn sin_cos_k<const K: usize>(x: [__m256d; K]) -> [[__m256d; 2]; K] {
        use crate::math::trig::sc_consts::{C, MAGIC, PIO2_1, PIO2_2, PIO2_2T, S};
        let v = _mm256_set1_pd;
        let z0 = _mm256_setzero_pd();
        let (mut t, mut k, mut r) = ([z0; K], [z0; K], [z0; K]);
        for i in 0..K {
            t[i] = _mm256_fmadd_pd(x[i], v(std::f64::consts::FRAC_2_PI), v(MAGIC));
        }
        tie(&mut t);
        for i in 0..K {
            k[i] = _mm256_sub_pd(t[i], v(MAGIC));
        }
        for i in 0..K {
            r[i] = _mm256_fnmadd_pd(k[i], v(PIO2_1), x[i]);
        }
        for i in 0..K {
            r[i] = _mm256_fnmadd_pd(k[i], v(PIO2_2), r[i]);
        }
        for i in 0..K {
            r[i] = _mm256_fnmadd_pd(k[i], v(PIO2_2T), r[i]);
        }
        tie(&mut r);
        let (mut z, mut z2, mut z4) = ([z0; K], [z0; K], [z0; K]);
        for i in 0..K {
            z[i] = _mm256_mul_pd(r[i], r[i]);
        }
        for i in 0..K {
            z2[i] = _mm256_mul_pd(z[i], z[i]);
        }
        for i in 0..K {
            z4[i] = _mm256_mul_pd(z2[i], z2[i]);
        }
        tie(&mut z4);
        // Estrin: p0 + p1 z + z2 (p2 + p3 z) + z4 (p4 + p5 z), for sin (S) and cos (C)
        let (mut sp, mut cp) = ([z0; K], [z0; K]);
        for (p, o) in [(&S, &mut sp), (&C, &mut cp)] {
            let (mut e0, mut e1, mut e2) = ([z0; K], [z0; K], [z0; K]);
            for i in 0..K {
                e0[i] = _mm256_fmadd_pd(z[i], v(p[1]), v(p[0]));
                e1[i] = _mm256_fmadd_pd(z[i], v(p[3]), v(p[2]));
                e2[i] = _mm256_fmadd_pd(z[i], v(p[5]), v(p[4]));
            }
            for i in 0..K {
                o[i] = _mm256_fmadd_pd(z4[i], e2[i], _mm256_fmadd_pd(z2[i], e1[i], e0[i]));
            }
        }
        tie(&mut sp);
        let mut out = [[z0; 2]; K];
        for i in 0..K {
            let sr = _mm256_fmadd_pd(_mm256_mul_pd(r[i], z[i]), sp[i], r[i]);
            let cr = _mm256_fmadd_pd(z2[i], cp[i], _mm256_fnmadd_pd(v(0.5), z[i], v(1.0)));
            // odd quadrant: swap (the blend reads the sign bit, here bit 0 of k); sin negated for
            // k = 2, 3 and cos for k = 1, 2 (mod 4)
            let kb = _mm256_castpd_si256(t[i]);
            let odd = _mm256_castsi256_pd(_mm256_slli_epi64::<63>(kb));
            let (s0, c0) = (_mm256_blendv_pd(sr, cr, odd), _mm256_blendv_pd(cr, sr, odd));
            // (bit 1 of k for sin, bit 0 xor bit 1 for cos, moved to the sign bit)
            let ss = _mm256_and_pd(_mm256_castsi256_pd(_mm256_slli_epi64::<62>(kb)), _mm256_set1_pd(-0.0));
            let cs = _mm256_xor_pd(odd, ss);
            out[i] = [_mm256_xor_pd(s0, ss), _mm256_xor_pd(c0, cs)];
        }
        out
    }

    /// an empty instruction that takes the K values and gives them back: the compiler's
    /// scheduler must have all K before any use after it, so the K chains of `sin_cos_k` stay
    /// side by side in the code (left alone, it lays them out one after the other, to save
    /// registers, and the CPU then sees one chain at a time)
    #[inline]
    #[target_feature(enable = "avx")]
    unsafe fn tie<const K: usize>(x: &mut [__m256d; K]) {
        if K == 2 {
            let (mut a, mut b) = (x[0], x[1]);
            std::arch::asm!("/* {0} {1} */", inout(ymm_reg) a, inout(ymm_reg) b, options(pure, nomem, nostack, preserves_flags));
            (x[0], x[1]) = (a, b);
        } else if K == 3 {
            let (mut a, mut b, mut c) = (x[0], x[1], x[2]);
            std::arch::asm!("/* {0} {1} {2} */", inout(ymm_reg) a, inout(ymm_reg) b, inout(ymm_reg) c, options(pure, nomem, nostack, preserves_flags));
            (x[0], x[1], x[2]) = (a, b, c);
        }
    }

    /// how a step's Rx(alpha) mixes entries 1 and 2 of a row of R (d1, d2 of `simd::rx_rz`):
    /// alpha = 0, +pi/2 or -pi/2 exactly (cos and sin in {0, +-1}, as `fast_joints` snaps them: the
    /// entries copied, one negated), or any other alpha (two products each)
    #[derive(Clone, Copy, PartialEq, Eq, Debug)]
    enum Twist {
        Zero,
        Plus,
        Minus,
        Any,
    }

    /// one step of the chain as the twin runs it: p += R t (the non-zero entries of t, the last
    /// first as `block_fast` adds them), then R <- R Rx(alpha) Rz(angle), the angle joint k's
    /// q_k + theta, or the folded tool step's fixed theta
    struct Step {
        twist: Twist,
        /// false: the fixed Rz(0) of a folded tool step (sin 0, cos 1: nothing turns)
        turns: bool,
        /// t[k] != 0
        moves: [bool; 3],
        /// cos alpha, sin alpha, t[0], t[1], t[2], theta in every lane
        v: [__m256d; 6],
    }

    /// the steps of a chain and the constants around them, made once per call
    pub(super) struct Plan {
        steps: Vec<Step>,
        /// sin and cos of the folded tool step's fixed angle (every lane)
        tool_sc: [__m256d; 2],
        /// rows of the base rotation and its translation (every lane)
        base: [[__m256d; 4]; 3],
        /// the rest of the tool: rotation (None: identity) and translation (its zero entries
        /// left out as a step's)
        post_r: Option<[[__m256d; 3]; 3]>,
        post_p: [__m256d; 3],
        post_moves: [bool; 3],
        /// joints (angles per row of q)
        n: usize,
    }

    impl Plan {
        pub(super) fn new(js: &[FastJoint], tool_sc: (f64, f64), base: &Se3, post: &Se3, n: usize) -> Plan {
            // SAFETY: _mm256_set1_pd needs AVX, which every caller's CPU has (level avx2)
            let v = |x: f64| unsafe { _mm256_set1_pd(x) };
            let twist = |ca: f64, sa: f64| match (ca, sa) {
                (1.0, 0.0) => Twist::Zero,
                (0.0, 1.0) => Twist::Plus,
                (0.0, -1.0) => Twist::Minus,
                _ => Twist::Any,
            };
            let steps = js.iter().enumerate().map(|(k, j)| Step {
                twist: twist(j.ca, j.sa),
                turns: k < n || tool_sc != (0.0, 1.0),
                moves: j.t.map(|x| x != 0.0),
                v: [v(j.ca), v(j.sa), v(j.t[0]), v(j.t[1]), v(j.t[2]), v(j.theta)],
            }).collect();
            Plan {
                steps,
                tool_sc: [v(tool_sc.0), v(tool_sc.1)],
                base: [0, 1, 2].map(|i| [v(base.r[(i, 0)]), v(base.r[(i, 1)]), v(base.r[(i, 2)]), v(base.p[i])]),
                post_r: (post.r != Mat3::identity()).then(|| [0, 1, 2].map(|k| [0, 1, 2].map(|j| v(post.r[(k, j)])))),
                post_p: [v(post.p[0]), v(post.p[1]), v(post.p[2])],
                post_moves: [0, 1, 2].map(|k| post.p[k] != 0.0),
                n,
            }
        }

        /// the tool poses of the rows of `q` (a multiple of 4 rows of n) into `out` (16 values a
        /// row), by streaming stores if `stream`; false when a value of `q` is 1e5 or more in
        /// magnitude or not finite (`out` then holds no meaningful poses)
        #[target_feature(enable = "avx2,fma")]
        pub(super) unsafe fn run(&self, q: &[f64], out: &mut [f64], stream: bool) -> bool {
            let n = self.n;
            let rows = q.len() / n;
            assert!(rows % 4 == 0 && out.len() >= rows * 16 && self.steps.len() >= n);
            let mut sc: Vec<[__m256d; 2]> = vec![self.tool_sc; self.steps.len()];
            let sp = sc.as_mut_ptr();
            // the largest |q| so far, as the high 32 bits of each lane (the order of |x| as
            // bits): NaN and inf are above 1e5 too
            let mut big = _mm256_setzero_si256();
            let mut sink = Sink::new(out.as_mut_ptr(), stream);
            for b in 0..rows / 4 {
                // the block's 4 rows of q
                let qb = q.as_ptr().add(4 * b * n);
                let rq = [qb, qb.add(n), qb.add(2 * n), qb.add(3 * n)];
                // three joints at a time, two where three would leave one
                let mut k = 0;
                while n - k >= 3 && n - k != 4 {
                    let x = [self.angle(rq, k, &mut big), self.angle(rq, k + 1, &mut big), self.angle(rq, k + 2, &mut big)];
                    [*sp.add(k), *sp.add(k + 1), *sp.add(k + 2)] = sin_cos_k(x);
                    k += 3;
                }
                while n - k >= 2 {
                    let x = [self.angle(rq, k, &mut big), self.angle(rq, k + 1, &mut big)];
                    [*sp.add(k), *sp.add(k + 1)] = sin_cos_k(x);
                    k += 2;
                }
                if k < n {
                    [*sp.add(k)] = sin_cos_k([self.angle(rq, k, &mut big)]);
                }
                let mut rw = self.base;
                for (st, [s, c]) in self.steps.iter().zip(sc.iter()) {
                    rw = step(rw, st, *c, *s);
                }
                sink.row(b, 0, transpose(self.post_row(rw[0])));
                sink.row(b, 1, transpose(self.post_row(rw[1])));
                sink.row(b, 2, transpose(self.post_row(rw[2])));
                let last = _mm256_set_pd(1.0, 0.0, 0.0, 0.0);
                sink.row(b, 3, [last; 4]);
                sink.block_done(b);
            }
            sink.finish(rows / 4);
            // a lane's high half (bytes 4-7) at or above that of 1e5 (0x40F86A00_00000000)
            let over = _mm256_cmpgt_epi32(big, _mm256_set1_epi32(0x40F8_69FF));
            _mm256_movemask_epi8(over) as u32 & 0xF0F0_F0F0 == 0
        }
    }

    impl Plan {
        /// joint k's angles q_k + theta_k in the 4 rows `rq` (as `block_fast` forms them), |q_k|
        /// folded into `big`
        #[inline(always)]
        unsafe fn angle(&self, rq: [*const f64; 4], k: usize, big: &mut __m256i) -> __m256d {
            let a = _mm256_set_pd(*rq[3].add(k), *rq[2].add(k), *rq[1].add(k), *rq[0].add(k));
            let abs = _mm256_castsi256_pd(_mm256_set1_epi64x(i64::MAX));
            *big = _mm256_max_epu32(*big, _mm256_castpd_si256(_mm256_and_pd(a, abs)));
            _mm256_add_pd(a, self.steps.get_unchecked(k).v[5])
        }

        /// row i of x * post from row i of x, as `write_poses` forms it (products and sums
        /// apart, left to right; a translation's zero entries left out)
        #[inline(always)]
        unsafe fn post_row(&self, row: [__m256d; 4]) -> [__m256d; 4] {
            let [a0, a1, a2, mut p] = row;
            for k in 0..3 {
                if self.post_moves[k] {
                    p = _mm256_add_pd(p, _mm256_mul_pd(row[k], self.post_p[k]));
                }
            }
            let mut out = [a0, a1, a2, p];
            if let Some(r) = &self.post_r {
                for (j, o) in out.iter_mut().take(3).enumerate() {
                    *o = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a0, r[0][j]), _mm256_mul_pd(a1, r[1][j])), _mm256_mul_pd(a2, r[2][j]));
                }
            }
            out
        }
    }

    /// one step on the three rows [R_i | p_i]: p_i += (R t)_i, R_i <- R_i Rx(alpha) Rz(angle)
    /// (`simd::rx_rz`), (c, s) the angle's cos and sin (the rows by value, each entry by a
    /// constant index, so that they stay in registers)
    #[inline(always)]
    unsafe fn step(rw: [[__m256d; 4]; 3], st: &Step, c: __m256d, s: __m256d) -> [[__m256d; 4]; 3] {
        let rw = moved::<2>(moved::<1>(moved::<0>(rw, st), st), st);
        match (st.twist, st.turns) {
            (Twist::Zero, true) => turn::<0, true>(rw, st, c, s),
            (Twist::Plus, true) => turn::<1, true>(rw, st, c, s),
            (Twist::Minus, true) => turn::<2, true>(rw, st, c, s),
            (Twist::Any, true) => turn::<3, true>(rw, st, c, s),
            (Twist::Zero, false) => rw,
            (Twist::Plus, false) => turn::<1, false>(rw, st, c, s),
            (Twist::Minus, false) => turn::<2, false>(rw, st, c, s),
            (Twist::Any, false) => turn::<3, false>(rw, st, c, s),
        }
    }

    /// p_i += R_ik t_k on the three rows when t_k != 0 (k = 2, 1, 0 in turn: `block_fast`'s
    /// order of the sum)
    #[inline(always)]
    unsafe fn moved<const K: usize>(rw: [[__m256d; 4]; 3], st: &Step) -> [[__m256d; 4]; 3] {
        let k = 2 - K;
        if !st.moves[k] {
            return rw;
        }
        let (t, mut rw) = (st.v[2 + k], rw);
        // (loops, not closures: a closure does not take the caller's target features, and the
        // intrinsics in it would be calls)
        for row in rw.iter_mut() {
            row[3] = _mm256_fmadd_pd(row[k], t, row[3]);
        }
        rw
    }

    /// R_i <- R_i Rx(alpha) Rz(angle) on the three rows, alpha's kind `TW` (a `Twist` as 0..3),
    /// Rz(angle) the identity unless `TURNS`
    #[inline(always)]
    unsafe fn turn<const TW: u8, const TURNS: bool>(rw: [[__m256d; 4]; 3], st: &Step, c: __m256d, s: __m256d) -> [[__m256d; 4]; 3] {
        let mut rw = rw;
        for row in rw.iter_mut() {
            let [a0, a1, a2, p] = *row;
            // d1 = a1 ca + a2 sa, d2 = a2 ca - a1 sa
            let (d1, d2) = match TW {
                0 => (a1, a2),
                1 => (a2, neg(a1)),
                2 => (neg(a2), a1),
                _ => (_mm256_fmadd_pd(a1, st.v[0], _mm256_mul_pd(a2, st.v[1])), _mm256_fmadd_pd(a2, st.v[0], neg(_mm256_mul_pd(a1, st.v[1])))),
            };
            // (a0, d1) <- (a0 c + d1 s, d1 c - a0 s) (`simd::rz`)
            *row = if TURNS { [_mm256_fmadd_pd(a0, c, _mm256_mul_pd(d1, s)), _mm256_fmadd_pd(d1, c, neg(_mm256_mul_pd(a0, s))), d2, p] } else { [a0, d1, d2, p] };
        }
        rw
    }

    /// 4 rows of lanes as 4 lanes of rows: out[l] = (r0[l], r1[l], r2[l], r3[l])
    #[inline(always)]
    unsafe fn transpose(r: [__m256d; 4]) -> [__m256d; 4] {
        let t0 = _mm256_unpacklo_pd(r[0], r[1]);
        let t1 = _mm256_unpackhi_pd(r[0], r[1]);
        let t2 = _mm256_unpacklo_pd(r[2], r[3]);
        let t3 = _mm256_unpackhi_pd(r[2], r[3]);
        [_mm256_permute2f128_pd::<0x20>(t0, t2), _mm256_permute2f128_pd::<0x20>(t1, t3), _mm256_permute2f128_pd::<0x31>(t0, t2), _mm256_permute2f128_pd::<0x31>(t1, t3)]
    }

    /// a block's 64 values (4 poses of 16), staged so that whole 64-byte lines are cut from them
    #[repr(C, align(64))]
    struct Stage([f64; 72]);

    /// where the poses go: plain stores, or streaming stores of whole 64-byte lines (a streaming
    /// store skips the read of the line a plain store makes first; whole lines, since a partial
    /// line written past the cache costs a read at the memory). When the output starts on a line,
    /// a block's rows go straight out; else (numpy aligns to 16 bytes) through `stage`, each
    /// block's lines cut from the part of the last line the block before left (`m` values) and
    /// its own 64, its last `m` values carried to the next; the partial lines at the two ends of
    /// the run take plain stores (the rest of those lines belongs to the neighbouring rows)
    struct Sink {
        o: *mut f64,
        stream: bool,
        /// values from the output's start to its first line boundary's left (0..8)
        m: usize,
        stage: Stage,
    }

    impl Sink {
        fn new(o: *mut f64, stream: bool) -> Sink {
            Sink { o, stream, m: (o as usize % 64) / 8, stage: Stage([0.0; 72]) }
        }

        /// row i of the 4 poses of block b (v[l]: pose l's values 4i..4i + 4)
        #[inline(always)]
        unsafe fn row(&mut self, b: usize, i: usize, v: [__m256d; 4]) {
            for (l, x) in v.into_iter().enumerate() {
                match (self.stream, self.m) {
                    (false, _) => _mm256_storeu_pd(self.o.add(64 * b + 16 * l + 4 * i), x),
                    (true, 0) => _mm256_stream_pd(self.o.add(64 * b + 16 * l + 4 * i), x),
                    (true, _) => _mm256_store_pd(self.stage.0.as_mut_ptr().add(8 + 16 * l + 4 * i), x),
                }
            }
        }

        /// block b is complete: stream the lines it ends, carry what it leaves of the next
        #[inline(always)]
        unsafe fn block_done(&mut self, b: usize) {
            let m = self.m;
            if !self.stream || m == 0 {
                return;
            }
            let st = self.stage.0.as_mut_ptr();
            // stage[8 - m..72 - m] = output values 64 b - m.. 64 b + 64 - m: 8 whole lines, the first
            // of which begins before the run for b = 0 (plain stores of its values of this run)
            let first = if b == 0 {
                std::ptr::copy_nonoverlapping(st.add(8), self.o, 8 - m);
                1
            } else {
                0
            };
            // (m values before block b's first: before the run's output for b = 0, not written)
            let line = self.o.wrapping_add(64 * b).wrapping_sub(m);
            for j in first * 2..16 {
                _mm256_stream_pd(line.wrapping_add(4 * j), _mm256_loadu_pd(st.add(8 - m + 4 * j)));
            }
            // the last m values (64 b + 64 - m..) begin the next block's first line
            _mm256_store_pd(st, _mm256_load_pd(st.add(64)));
            _mm256_store_pd(st.add(4), _mm256_load_pd(st.add(68)));
        }

        /// after `blocks` blocks: the carried part of the last line, and the streaming stores
        /// made visible before the rows are handed back
        #[inline(always)]
        unsafe fn finish(&mut self, blocks: usize) {
            if !self.stream {
                return;
            }
            let m = self.m;
            if m != 0 && blocks > 0 {
                std::ptr::copy_nonoverlapping(self.stage.0.as_ptr().add(8 - m), self.o.add(64 * blocks - m), m);
            }
            _mm_sfence();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::data::Data;
    use crate::model::dh::Convention;
    use crate::kinematics::fk::tool_pose;
    use crate::math::{rotx, rotz, rpy, Se3, Vec3};
    use crate::model::dh::{model_from_dh, DhLink};
    use crate::tests::kinematics::random_model;

    /// a Puma-like DH chain (right-angle and zero alphas, no offsets: the fused revolute-z
    /// kernel), the base turned and moved, the given tool; `alphas` replace the table's alphas
    fn dh_chain(conv: Convention, tool: Se3, alphas: Option<[f64; 6]>) -> Model {
        let p = std::f64::consts::FRAC_PI_2;
        let rows = [(0.0, p, 0.6718), (0.4318, 0.0, 0.0), (0.0203, -p, 0.15005), (0.0, p, 0.4318), (0.0, -p, 0.0), (0.0, 0.0, 0.0)];
        let links: Vec<DhLink> = rows.iter().enumerate().map(|(k, &(a, al, d))| DhLink::revolute(a, alphas.map_or(al, |x| x[k]), d, 0.0)).collect();
        let base = Se3::new(rotx(0.3), Vec3::new(0.1, -0.2, 0.3));
        let model = model_from_dh("puma", &links, conv, base, tool).unwrap();
        assert!(fast_joints(&model).is_some());
        model
    }

    fn dh_model(conv: Convention, tool: Se3) -> Model {
        dh_chain(conv, tool, None)
    }

    /// turned tools (folded into the joints: a general turn, about z only, about z then by pi
    /// about x), one too near a turn about z alone to fold (kept as the post rotation), a pure
    /// translation and none (no final rotation)
    fn tools() -> [Se3; 7] {
        let p0 = Vec3::new(0.01, 0.02, 0.1);
        [
            Se3::new(rotx(-0.7), p0),
            Se3::new(rpy(0.3, -1.1, 2.0), p0),
            Se3::new(rotz(0.8), p0),
            Se3::new(rotz(-2.5) * rotx(std::f64::consts::PI), p0),
            Se3::new(rotz(0.4) * rotx(1e-9), p0),
            Se3::from_translation(Vec3::new(0.0, 0.0, 0.107)),
            Se3::identity(),
        ]
    }

    #[test]
    fn fast_kernel_equals_scalar_fk() {
        for (conv, tool) in [Convention::Standard, Convention::Modified].into_iter().flat_map(|c| tools().into_iter().map(move |t| (c, t))) {
            let model = dh_model(conv, tool);
            let rows = 45;
            let qs: Vec<f64> = (0..rows * 6).map(|i| ((i * 7919) % 1000) as f64 * 0.013 - 6.5).collect();
            let mut out = vec![0.0; rows * 16];
            fk_chain_batch(&model, &qs, &mut out);
            let mut data = Data::new(&model);
            for k in 0..rows {
                let mut expect = [0.0; 16];
                tool_pose(&model, &mut data, &qs[k * 6..(k + 1) * 6]).write_row_major(&mut expect);
                for e in 0..16 {
                    assert!((out[k * 16 + e] - expect[e]).abs() < 1e-12, "row {k} elem {e}");
                }
            }
        }
    }

    #[test]
    fn right_angles_are_snapped_to_exact_and_nothing_else() {
        // cos(pi/2) in floating point is 6.1e-17: taken as 0; a sin of 1 - 1e-16 as 1
        let p = std::f64::consts::FRAC_PI_2;
        assert_eq!((snap_unit(p.cos()), snap_unit(p.sin()), snap_unit(-p.sin()), snap_unit((-p).cos())), (0.0, 1.0, -1.0, 0.0));
        assert_eq!(snap_unit(1.0 - 1e-16), 1.0);
        for x in [1e-14, 0.3, -0.999_999_999, 1.0 - 1e-14] {
            assert_eq!(snap_unit(x), x);
        }
        // an offset's round-off against the link's length, not against a metre
        assert_eq!(FastJoint::new(1.0, 0.0, 0.0, [0.425, 7.8e-45, 1.3e-28]).t, [0.425, 0.0, 0.0]);
        assert_eq!(FastJoint::new(1.0, 0.0, 0.0, [1e-20, 0.0, 3e-20]).t, [1e-20, 0.0, 3e-20]);
        assert_eq!(FastJoint::new(1.0, 0.0, 0.0, [0.5, 1e-13, 0.0]).t, [0.5, 1e-13, 0.0]);
    }

    /// the AVX2 twin (4 poses a block) against `block_fast::<4, true>`, the lane code it is the
    /// twin of, on the DH chains of `dh_chain` with every tool of `tools`, their right-angle
    /// alphas and general ones, and random chains of 1 to 8 joints: equal value for value (`==`: where the twin leaves out a product
    /// by 0 or 1, a zero's sign may differ), by plain and by streaming stores at every alignment
    /// of the output to a 64-byte line, nothing written outside it
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_twin_is_the_lane_kernel_bit_for_bit() {
        if !(std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")) {
            return; // no AVX2 here: the twin never runs
        }
        let general = [0.3, -1.2, 2.5, 0.0, std::f64::consts::PI, -0.01];
        let dh = [None, Some(general)].into_iter().flat_map(|al| [Convention::Standard, Convention::Modified].into_iter().flat_map(move |c| tools().into_iter().map(move |t| (format!("{c:?} tool {t:?} alphas {al:?}"), dh_chain(c, t, al)))));
        // 1 to 8 joints (sin / cos three, two and one joints at a time), random DH tables
        let random = (1..=8).map(|n| (format!("random, {n} joints"), random_model(n as u64, &"R".repeat(n), Convention::Modified)));
        for (name, model) in dh.chain(random) {
            {
                let n = model.nv();
                let mut js = fast_joints(&model).unwrap();
                let post = fold_tool(&mut js, &model.tool_in_body);
                let tool_sc = tool_sin_cos(&js, n);
                // blocks of 4 rows, angles over many turns, right angles in the first row
                let rows = 4 * 13;
                let mut qs: Vec<f64> = (0..rows * n).map(|i| ((i * 7919) % 1000) as f64 * 0.029 - 14.5).collect();
                for (k, q) in qs.iter_mut().take(n).enumerate() {
                    *q = k as f64 * std::f64::consts::FRAC_PI_2 - 3.0 * std::f64::consts::FRAC_PI_2;
                }
                let mut lane = vec![0.0; rows * 16];
                for (qb, ob) in qs.chunks_exact(4 * n).zip(lane.chunks_exact_mut(64)) {
                    block_fast::<4, true>(&js, tool_sc, &model.base_xz, &post, n, qb, ob);
                }
                let plan = avx2::Plan::new(&js, tool_sc, &model.base_xz, &post, n);
                let mut buf = vec![7.0; rows * 16 + 16];
                let line = (buf.as_ptr() as usize % 64) / 8;
                for (stream, m) in [false, true].into_iter().flat_map(|s| (0..8).map(move |m| (s, m))) {
                    // the output starts m values after a line boundary
                    let off = (8 + m - line) % 8;
                    buf.fill(7.0);
                    // SAFETY: the CPU has AVX2 and FMA (checked above)
                    assert!(unsafe { plan.run(&qs, &mut buf[off..off + rows * 16], stream) });
                    let what = format!("{name}: stream {stream} line offset {m}");
                    for (e, (a, b)) in buf[off..off + rows * 16].iter().zip(&lane).enumerate() {
                        assert!(a == b && (a.to_bits() == b.to_bits() || *a == 0.0), "{what}: value {e}: {a:e} vs {b:e}");
                    }
                    assert!(buf[..off].iter().chain(&buf[off + rows * 16..]).all(|&v| v == 7.0), "{what}: written outside the output");
                }
            }
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_sin_cos_is_the_lane_sin_cos_bit_for_bit() {
        if !(std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")) {
            return; // no AVX2 here: the twin never runs (the lane code is tested by the others)
        }
        let p = std::f64::consts::FRAC_PI_4;
        // quadrant boundaries (k pi / 4 and beside), signed zeros, small and large angles
        let mut xs: Vec<f64> = (-40..=40).flat_map(|k| [k as f64 * p, k as f64 * p + 1e-12, k as f64 * p - 1e-9]).collect();
        xs.extend([0.0, -0.0, 1e-300, -3e-8, 123.456, -9.9e4, 99_999.9, 0.5, 2.0, -6.283185307179586]);
        xs.extend((0..400).map(|i| ((i * 7919) % 2000) as f64 * 0.37 - 370.0));
        while xs.len() % 4 != 0 {
            xs.push(1.0);
        }
        for x in xs.chunks_exact(4) {
            let x = [x[0], x[1], x[2], x[3]];
            let (s, c) = crate::math::sin_cos_lanes_f::<4, true>(x);
            // SAFETY: the CPU has AVX2 and FMA (checked above)
            let (ts, tc) = unsafe { avx2_sin_cos_lanes(x) };
            for l in 0..4 {
                assert_eq!((ts[l].to_bits(), tc[l].to_bits()), (s[l].to_bits(), c[l].to_bits()), "x = {}", x[l]);
            }
        }
    }

    /// the twin's sin / cos of 4 angles, as arrays
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn avx2_sin_cos_lanes(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
        use std::arch::x86_64::*;
        let (s, c) = avx2::sin_cos(_mm256_loadu_pd(x.as_ptr()));
        let (mut so, mut co) = ([0.0; 4], [0.0; 4]);
        _mm256_storeu_pd(so.as_mut_ptr(), s);
        _mm256_storeu_pd(co.as_mut_ptr(), c);
        (so, co)
    }

    #[test]
    fn checked_rows_refuse_what_the_lanes_cannot_take() {
        for model in [random_model(4, "RRRRRR", Convention::Modified), dh_model(Convention::Standard, Se3::identity())] {
            let qs: Vec<f64> = (0..21 * 6).map(|i| ((i * 7919) % 1000) as f64 * 0.01 - 5.0).collect();
            let mut a = vec![0.0; 21 * 16];
            fk_chain_batch(&model, &qs, &mut a);
            for stores in [Stores::Cached, Stores::Streaming] {
                let mut b = vec![0.0; 21 * 16];
                assert!(fk_chain_rows(&model, &qs, &mut b, stores));
                assert_eq!(a, b, "{stores:?}");
            }
            // a bad value in a block of 4 (row 9), in the rows after the last block (row 20), each
            // joint; the largest value taken and the smallest refused; NaN, inf
            for (row, joint, bad) in [(9, 4, f64::NAN), (9, 0, f64::INFINITY), (20, 5, -2e5), (3, 2, 1e5), (3, 2, -1e5), (17, 1, f64::NEG_INFINITY)] {
                let mut q = qs.clone();
                q[row * 6 + joint] = bad;
                for stores in [Stores::Cached, Stores::Streaming] {
                    assert!(!fk_chain_rows(&model, &q, &mut vec![7.0; 21 * 16], stores), "{bad} at row {row}");
                }
            }
            let mut q = qs.clone();
            q[9 * 6 + 3] = 99_999.99;
            q[20 * 6] = -99_999.99;
            assert!(fk_chain_rows(&model, &q, &mut vec![7.0; 21 * 16], Stores::Streaming), "below 1e5 is taken");
        }
    }

    #[test]
    fn batch_equals_scalar_fk() {
        for (seed, pattern, conv) in [(1, "RRRRRR", Convention::Standard), (2, "RPRRPRR", Convention::Modified), (3, "PPR", Convention::Standard)] {
            let model = random_model(seed, pattern, conv);
            let n = model.nv();
            let rows = 37;
            let qs: Vec<f64> = (0..rows * n).map(|i| ((i * 7919) % 1000) as f64 * 0.01 - 5.0).collect();
            let mut out = vec![0.0; rows * 16];
            assert!(applies(&model, &qs));
            fk_chain_batch(&model, &qs, &mut out);
            let mut data = Data::new(&model);
            for k in 0..rows {
                let mut expect = [0.0; 16];
                tool_pose(&model, &mut data, &qs[k * n..(k + 1) * n]).write_row_major(&mut expect);
                for e in 0..16 {
                    assert!((out[k * 16 + e] - expect[e]).abs() < 1e-12, "{pattern} row {k} elem {e}");
                }
            }
        }
    }
}
