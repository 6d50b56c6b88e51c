//! Batched tool poses of a serial chain, several configurations per SIMD register.
//!
//! Each scalar of the pose (R: 9, p: 3) is held as `Lanes<W>`, one configuration per lane, so
//! every product is one vector instruction; the kernel is compiled by `simd::dispatch!` for
//! AVX-512 (W = 8), AVX2 + FMA (W = 4) or any CPU (W = 4), picked at run time. DH-like joints take
//! the fused step `simd::rx_rz`.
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

/// the joints of the tool's chain when every one is a revolute z joint placed by Rx(alpha) and a
/// translation (every DH robot without offsets), else None
fn fast_joints(model: &Model) -> Option<Vec<FastJoint>> {
    model.joints.iter().take(model.tool_body + 1).map(|j| match (j.jtype, j.axis_kind, j.x_tree_xz) {
        (JointType::Revolute, crate::model::AxisKind::Z, Some(xz)) => Some(FastJoint { ca: xz.ca, sa: xz.sa, theta: xz.theta, t: [xz.p.x, xz.p.y, xz.p.z] }),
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
    js.push(FastJoint { ca: cb, sa: sb, theta: d, t: [t.x, t.y, t.z] });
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
        // sin and cos of the folded tool step's theta, once for all blocks
        let tool_sc = js.get(n).map_or((0.0, 1.0), |jt| (jt.theta.sin(), jt.theta.cos()));
        #[cfg(target_arch = "x86_64")]
        if W == 4 && F {
            // SAFETY: F with W = 4 is the AVX2 + FMA build of `dispatch!`, run on a CPU that has them
            unsafe { avx2::run_fast(&js, tool_sc, &model.base_xz, &post, n, qf, of) };
            for (qb, ob) in qt.chunks_exact(n).zip(ot.chunks_exact_mut(16)) {
                block::<1>(model, qb, ob);
            }
            return;
        }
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

/// true when `fk_chain_batch` applies: a serial chain and every revolute angle below 1e5 rad
pub fn applies(model: &Model, qs: &[f64]) -> bool {
    model.is_chain && all_small(qs)
}

/// `fk_chain_batch` when it applies (`applies(model, qs)`, the scan at the CPU's vector width,
/// on rows then hot in cache): true; else false, and `out` is left as it was
pub fn fk_chain_rows(model: &Model, qs: &[f64], out: &mut [f64]) -> bool {
    let n = model.nv();
    let rows = qs.len() / n.max(1);
    debug_assert!(out.len() == rows * 16);
    if n == 0 || !applies(model, qs) {
        return false;
    }
    run_rows(model, &qs[..rows * n], &mut out[..rows * 16]);
    true
}

/// tool poses (16 values each, row-major 4x4) of the configurations in `qs` (rows of n);
/// requires `applies(model, qs)`
pub fn fk_chain_batch(model: &Model, qs: &[f64], out: &mut [f64]) {
    let n = model.nv();
    let rows = qs.len() / n;
    debug_assert!(out.len() == rows * 16);
    run_rows(model, &qs[..rows * n], &mut out[..rows * 16]);
}

/// The AVX2 + FMA twin of `block_fast` (4 configurations per register), written with intrinsics:
/// the lane code of `block_fast` left the compiler 16 ymm registers for 12 pose lanes, sin, cos
/// and the joint constants, so it spilled, and it wrote the poses out with 64 scalar extracts and
/// stores per block. Here each block first takes sin / cos of every joint (`sin_cos`, the same
/// operations as `math::sin_cos_lanes_f::<4, true>`, so bit for bit its values), then runs each
/// row of [R | p] through the joints on its own (the rows of R Rx Rz and of p + R t need their
/// own row only: 4 registers, the joint constants as memory operands), and stores each row of
/// the 4 poses by a 4x4 transpose (4 unpacks, 4 lane-half permutes, 4 stores).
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

    /// sin and cos of 4 angles below 1e5 rad in magnitude (`fk_chain_rows` checks it): the
    /// reduction, polynomials (Estrin) and quadrant fix-up of `math::sin_cos_lanes_f::<4, true>`
    #[inline(always)]
    pub(super) unsafe fn sin_cos(x: __m256d) -> (__m256d, __m256d) {
        use crate::math::trig::sc_consts::{C, MAGIC, PIO2_1, PIO2_2, PIO2_2T, S};
        let v = _mm256_set1_pd;
        let t = _mm256_fmadd_pd(x, v(std::f64::consts::FRAC_2_PI), v(MAGIC));
        let kb = _mm256_castpd_si256(t);
        let k = _mm256_sub_pd(t, v(MAGIC));
        let r = _mm256_fnmadd_pd(k, v(PIO2_2T), _mm256_fnmadd_pd(k, v(PIO2_2), _mm256_fnmadd_pd(k, v(PIO2_1), x)));
        let z = _mm256_mul_pd(r, r);
        let z2 = _mm256_mul_pd(z, z);
        let z4 = _mm256_mul_pd(z2, z2);
        let poly = |p: &[f64; 6]| _mm256_fmadd_pd(z4, _mm256_fmadd_pd(z, v(p[5]), v(p[4])), _mm256_fmadd_pd(z2, _mm256_fmadd_pd(z, v(p[3]), v(p[2])), _mm256_fmadd_pd(z, v(p[1]), v(p[0]))));
        let (sp, cp) = (poly(&S), poly(&C));
        let sr = _mm256_fmadd_pd(_mm256_mul_pd(r, z), sp, r);
        let cr = _mm256_fmadd_pd(z2, cp, _mm256_fnmadd_pd(v(0.5), z, v(1.0)));
        // odd quadrant: swap (the blend reads the sign bit, here bit 0 of k); sin negated for
        // k = 2, 3 and cos for k = 1, 2 (mod 4)
        let odd = _mm256_castsi256_pd(_mm256_slli_epi64::<63>(kb));
        let (s0, c0) = (_mm256_blendv_pd(sr, cr, odd), _mm256_blendv_pd(cr, sr, odd));
        let two = _mm256_set1_epi64x(2);
        let ss = _mm256_castsi256_pd(_mm256_slli_epi64::<62>(_mm256_and_si256(kb, two)));
        let cs = _mm256_castsi256_pd(_mm256_slli_epi64::<62>(_mm256_and_si256(_mm256_add_epi64(kb, _mm256_set1_epi64x(1)), two)));
        (_mm256_xor_pd(s0, ss), _mm256_xor_pd(c0, cs))
    }

    /// rows r0..r3 (lanes) stored transposed: out[l * 16..l * 16 + 4] = (r0[l], r1[l], r2[l], r3[l])
    #[inline(always)]
    unsafe fn store_t(r: [__m256d; 4], out: *mut f64) {
        let t0 = _mm256_unpacklo_pd(r[0], r[1]);
        let t1 = _mm256_unpackhi_pd(r[0], r[1]);
        let t2 = _mm256_unpacklo_pd(r[2], r[3]);
        let t3 = _mm256_unpackhi_pd(r[2], r[3]);
        _mm256_storeu_pd(out, _mm256_permute2f128_pd::<0x20>(t0, t2));
        _mm256_storeu_pd(out.add(16), _mm256_permute2f128_pd::<0x20>(t1, t3));
        _mm256_storeu_pd(out.add(32), _mm256_permute2f128_pd::<0x31>(t0, t2));
        _mm256_storeu_pd(out.add(48), _mm256_permute2f128_pd::<0x31>(t1, t3));
    }

    /// the tool poses of the rows of `q` (a multiple of 4 rows of n) into `out` (16 values a row)
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn run_fast(js: &[FastJoint], tool_sc: (f64, f64), base: &Se3, post: &Se3, n: usize, q: &[f64], out: &mut [f64]) {
        let rows = q.len() / n;
        assert!(rows % 4 == 0 && out.len() >= rows * 16 && js.len() >= n);
        let v = _mm256_set1_pd;
        // per joint: cos alpha, sin alpha, t, theta; then sin and cos of a block's angles
        let sj: Vec<[__m256d; 6]> = js.iter().map(|j| [v(j.ca), v(j.sa), v(j.t[0]), v(j.t[1]), v(j.t[2]), v(j.theta)]).collect();
        let mut sc: Vec<[__m256d; 2]> = vec![[v(tool_sc.0), v(tool_sc.1)]; js.len()];
        let post_r = (post.r != Mat3::identity()).then(|| [0, 1, 2].map(|k| [0, 1, 2].map(|j| v(post.r[(k, j)]))));
        let post_p = [v(post.p[0]), v(post.p[1]), v(post.p[2])];
        for b in 0..rows / 4 {
            let qb = q.as_ptr().add(4 * b * n);
            for (k, (x, o)) in sj.iter().zip(sc.iter_mut()).take(n).enumerate() {
                let a = _mm256_set_pd(*qb.add(3 * n + k), *qb.add(2 * n + k), *qb.add(n + k), *qb.add(k));
                let (s, c) = sin_cos(_mm256_add_pd(a, x[5]));
                *o = [s, c];
            }
            let ob = out.as_mut_ptr().add(64 * b);
            for i in 0..3 {
                let (mut a0, mut a1, mut a2, mut p) = (v(base.r[(i, 0)]), v(base.r[(i, 1)]), v(base.r[(i, 2)]), v(base.p[i]));
                for (x, [s, c]) in sj.iter().zip(sc.iter()) {
                    // p_i += (R t)_i; R_i <- R_i Rx(alpha) Rz(q) (`simd::rx_rz`)
                    p = _mm256_fmadd_pd(a0, x[2], _mm256_fmadd_pd(a1, x[3], _mm256_fmadd_pd(a2, x[4], p)));
                    let d1 = _mm256_fmadd_pd(a1, x[0], _mm256_mul_pd(a2, x[1]));
                    let d2 = _mm256_fmadd_pd(a2, x[0], neg(_mm256_mul_pd(a1, x[1])));
                    let n0 = _mm256_fmadd_pd(a0, *c, _mm256_mul_pd(d1, *s));
                    let n1 = _mm256_fmadd_pd(d1, *c, neg(_mm256_mul_pd(a0, *s)));
                    (a0, a1, a2) = (n0, n1, d2);
                }
                // row i of x * post
                let tp = _mm256_fmadd_pd(a0, post_p[0], _mm256_fmadd_pd(a1, post_p[1], _mm256_fmadd_pd(a2, post_p[2], p)));
                let row = match &post_r {
                    Some(r) => {
                        let col = |j: usize| _mm256_fmadd_pd(a0, r[0][j], _mm256_fmadd_pd(a1, r[1][j], _mm256_mul_pd(a2, r[2][j])));
                        [col(0), col(1), col(2), tp]
                    }
                    None => [a0, a1, a2, tp],
                };
                store_t(row, ob.add(4 * i));
            }
            let last = _mm256_set_pd(1.0, 0.0, 0.0, 0.0);
            for l in 0..4 {
                _mm256_storeu_pd(ob.add(16 * l + 12), last);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::data::Data;
    use crate::model::dh::Convention;
    use crate::kinematics::fk::tool_pose;
    use crate::tests::kinematics::random_model;

    #[test]
    fn fast_kernel_equals_scalar_fk() {
        // DH tables without offsets take the fused revolute-z kernel
        use crate::model::dh::{model_from_dh, DhLink};
        use crate::math::{rotx, rotz, rpy, Se3, Vec3};
        let p = std::f64::consts::FRAC_PI_2;
        let rows = [(0.0, p, 0.6718), (0.4318, 0.0, 0.0), (0.0203, -p, 0.15005), (0.0, p, 0.4318), (0.0, -p, 0.0), (0.0, 0.0, 0.0)];
        let links: Vec<DhLink> = rows.iter().map(|&(a, al, d)| DhLink::revolute(a, al, d, 0.0)).collect();
        // turned tools (folded into the joints: a general turn, about z only, about z then by pi
        // about x), a pure translation and none (no final rotation)
        let p0 = Vec3::new(0.01, 0.02, 0.1);
        let tools = [
            Se3::new(rotx(-0.7), p0),
            Se3::new(rpy(0.3, -1.1, 2.0), p0),
            Se3::new(rotz(0.8), p0),
            Se3::new(rotz(-2.5) * rotx(std::f64::consts::PI), p0),
            Se3::from_translation(Vec3::new(0.0, 0.0, 0.107)),
            Se3::identity(),
        ];
        for (conv, tool) in [Convention::Standard, Convention::Modified].into_iter().flat_map(|c| tools.iter().map(move |t| (c, *t))) {
            let base = Se3::new(rotx(0.3), Vec3::new(0.1, -0.2, 0.3));
            let model = model_from_dh("puma", &links, conv, base, tool).unwrap();
            assert!(fast_joints(&model).is_some());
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
        let model = random_model(4, "RRRRRR", Convention::Modified);
        let qs: Vec<f64> = (0..21 * 6).map(|i| ((i * 7919) % 1000) as f64 * 0.01 - 5.0).collect();
        let (mut a, mut b) = (vec![0.0; 21 * 16], vec![0.0; 21 * 16]);
        fk_chain_batch(&model, &qs, &mut a);
        assert!(fk_chain_rows(&model, &qs, &mut b));
        assert_eq!(a, b);
        for bad in [f64::NAN, f64::INFINITY, -2e5] {
            let mut q = qs.clone();
            q[17 * 6 + 4] = bad;
            let mut c = vec![7.0; 21 * 16];
            assert!(!fk_chain_rows(&model, &q, &mut c), "{bad}");
            assert!(c.iter().all(|&v| v == 7.0), "{bad}: nothing written");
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
