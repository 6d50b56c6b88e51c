//! One sin/cos and one angle wrap for the whole crate.
//!
//! `sin_cos_lanes_f` is the branch-free kernel every fast path uses, on N angles side by side
//! (one per SIMD lane once inlined into a vector build): Cody–Waite reduction by pi/2 and the
//! fdlibm kernel polynomials (__kernel_sin / __kernel_cos), about 1 ulp for |x| < 1e5.

/// a * b + c, fused when `F` (the builds compiled with FMA)
#[inline(always)]
fn mul_add_if<const F: bool>(a: f64, b: f64, c: f64) -> f64 {
    if F {
        a.mul_add(b, c)
    } else {
        a * b + c
    }
}

/// c - a * b, fused when `F`
#[inline(always)]
fn neg_mul_add_if<const F: bool>(a: f64, b: f64, c: f64) -> f64 {
    if F {
        (-a).mul_add(b, c)
    } else {
        c - a * b
    }
}

/// the constants of `sin_cos_lanes_f` (also read by its AVX2 twin in `kinematics::fk_batch`):
/// pi/2 in three parts (Cody–Waite), the fdlibm kernel polynomials of sin and cos, 1.5 * 2^52
#[allow(clippy::excessive_precision)]
pub(crate) mod sc_consts {
    pub(crate) const PIO2_1: f64 = 1.570_796_326_734_125_614_17;
    pub(crate) const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
    pub(crate) const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
    pub(crate) const S: [f64; 6] = [-1.666_666_666_666_663_243_48e-1, 8.333_333_333_322_489_461_24e-3, -1.984_126_982_985_794_931_34e-4, 2.755_731_370_707_006_767_89e-6, -2.505_076_025_340_686_341_95e-8, 1.589_690_995_211_550_102_21e-10];
    pub(crate) const C: [f64; 6] = [4.166_666_666_666_660_190_37e-2, -1.388_888_888_887_410_957_49e-3, 2.480_158_728_947_672_941_78e-5, -2.755_731_435_139_066_330_35e-7, 2.087_572_321_298_174_827_90e-9, -1.135_964_755_778_819_482_65e-11];
    pub(crate) const MAGIC: f64 = 6_755_399_441_055_744.0;
}

/// sin and cos of N angles, branch-free: Cody–Waite reduction by pi/2 (round to nearest by the
/// 1.5 * 2^52 trick) and the fdlibm kernel polynomials, about 1 ulp for |x| < 1e5, libm's for the
/// lanes beyond (and NaN); `F`: fused multiply-adds (only in builds compiled with FMA)
#[inline(always)]
#[allow(clippy::excessive_precision, clippy::needless_range_loop)]
pub fn sin_cos_lanes_f<const N: usize, const F: bool>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    use sc_consts::{C, MAGIC, PIO2_1, PIO2_2, PIO2_2T, S};
    let (fm, fnm) = (mul_add_if::<F>, neg_mul_add_if::<F>);
    let mut s_out = [0.0; N];
    let mut c_out = [0.0; N];
    for l in 0..N {
        let xl = x[l];
        // quadrant k (its low bits in the mantissa of t) and the reduced argument r in [-pi/4, pi/4]
        let t = fm(xl, std::f64::consts::FRAC_2_PI, MAGIC);
        let kb = t.to_bits();
        let k = t - MAGIC;
        let r = fnm(k, PIO2_2T, fnm(k, PIO2_2, fnm(k, PIO2_1, xl)));
        let z = r * r;
        // with FMA on single states (4 lanes: latency-bound): Estrin's scheme, a shorter dependency
        // chain; else Horner's (fewer operations), fused where the build has FMA
        let z2 = z * z;
        let (sp, cp) = if F && N <= 4 {
            let z4 = z2 * z2;
            let sp = fm(z4, fm(z, S[5], S[4]), fm(z2, fm(z, S[3], S[2]), fm(z, S[1], S[0])));
            let cp = fm(z4, fm(z, C[5], C[4]), fm(z2, fm(z, C[3], C[2]), fm(z, C[1], C[0])));
            (sp, cp)
        } else {
            let sp = fm(z, fm(z, fm(z, fm(z, fm(z, S[5], S[4]), S[3]), S[2]), S[1]), S[0]);
            let cp = fm(z, fm(z, fm(z, fm(z, fm(z, C[5], C[4]), C[3]), C[2]), C[1]), C[0]);
            (sp, cp)
        };
        let sr = fm(r * z, sp, r);
        let cr = fm(z2, cp, fnm(0.5, z, 1.0));
        // (sin, cos) of r + k pi / 2: swap for odd k, sin negated for k = 2, 3, cos for k = 1, 2 (mod 4)
        let swap = 0u64.wrapping_sub(kb & 1);
        let (sb, cb) = (sr.to_bits(), cr.to_bits());
        let s0 = (sb & !swap) | (cb & swap);
        let c0 = (cb & !swap) | (sb & swap);
        s_out[l] = f64::from_bits(s0 ^ ((kb & 2) << 62));
        c_out[l] = f64::from_bits(c0 ^ ((kb.wrapping_add(1) & 2) << 62));
    }
    // beyond |x| < 1e5 the reduction loses digits: those (rare) lanes from libm
    if x.iter().any(|v| !(v.abs() < 1e5)) {
        for l in 0..N {
            if !(x[l].abs() < 1e5) {
                (s_out[l], c_out[l]) = x[l].sin_cos();
            }
        }
    }
    (s_out, c_out)
}

/// `sin_cos_lanes_f` without fused multiply-adds (any CPU)
#[inline(always)]
pub fn sin_cos_lanes<const N: usize>(x: [f64; N]) -> ([f64; N], [f64; N]) {
    sin_cos_lanes_f::<N, false>(x)
}

/// sin and cos of q into `sin`, `cos` (at least q.len() rounded up to 4 long), four at a time
#[inline(always)]
pub(crate) fn fill_sin_cos_f<const F: bool>(q: &[f64], sin: &mut [f64], cos: &mut [f64]) {
    let n = q.len();
    let mut k = 0;
    while k < n {
        let mut l = [0.0; 4];
        let m = (n - k).min(4);
        l[..m].copy_from_slice(&q[k..k + m]);
        let (s, c) = sin_cos_lanes_f::<4, F>(l);
        sin[k..k + 4].copy_from_slice(&s);
        cos[k..k + 4].copy_from_slice(&c);
        k += 4;
    }
}

/// sin and cos together, about twice as fast as libm's for the joint angles we see: the
/// branch-free `sin_cos_lanes` on one lane (error below 2 ulp for |x| < 1e5), libm beyond
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if !(x.abs() < 1e5) {
        return x.sin_cos();
    }
    let (s, c) = sin_cos_lanes([x]);
    (s[0], c[0])
}

/// angle wrapped into (-pi, pi]
///
/// ```
/// use robodyn::math::wrap;
/// assert!((wrap(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
/// assert!((wrap(-0.5 - 4.0 * std::f64::consts::PI) + 0.5).abs() < 1e-12);
/// ```
#[inline]
pub fn wrap(x: f64) -> f64 {
    use std::f64::consts::PI;
    // x - 2 pi round(x / 2 pi) for ordinary angles (no fmod call), fmod beyond
    let mut y = if x.abs() < 1e6 {
        const MAGIC: f64 = 6_755_399_441_055_744.0;
        let k = (x * (0.5 / PI) + MAGIC) - MAGIC;
        x - k * (2.0 * PI)
    } else {
        x % (2.0 * PI)
    };
    if y > PI {
        y -= 2.0 * PI
    } else if y <= -PI {
        y += 2.0 * PI
    }
    y
}

#[cfg(test)]
mod tests {
    #[test]
    fn sin_cos_matches_libm() {
        let mut worst: f64 = 0.0;
        let mut x = -1000.0;
        while x < 1000.0 {
            let (s, c) = super::sin_cos(x);
            worst = worst.max((s - x.sin()).abs()).max((c - x.cos()).abs());
            x += 0.000937;
        }
        assert!(worst < 4e-16, "worst error {worst:e}");
        for x in [0.0, -0.0, 1e-300, std::f64::consts::FRAC_PI_4, std::f64::consts::PI, 1e6, -3e7] {
            let (s, c) = super::sin_cos(x);
            assert!((s - x.sin()).abs() < 1e-15 && (c - x.cos()).abs() < 1e-15, "{x}");
        }
    }

    #[test]
    fn lanes_beyond_the_reduction_range_are_libm_exact() {
        // one large angle among ordinary ones: that lane from libm, the others unchanged
        for big in [1e5, -2.5e6, 1e12, 3e300, f64::INFINITY] {
            let x = [0.3, big, -1.2, 7.0];
            for (s, c) in [super::sin_cos_lanes_f::<4, false>(x), super::sin_cos_lanes_f::<4, true>(x)] {
                assert_eq!((s[1].to_bits(), c[1].to_bits()), (big.sin().to_bits(), big.cos().to_bits()), "{big}");
                for l in [0, 2, 3] {
                    assert!((s[l] - x[l].sin()).abs() < 4e-16 && (c[l] - x[l].cos()).abs() < 4e-16);
                }
            }
        }
        let (s, _) = super::sin_cos_lanes([f64::NAN, 0.5]);
        assert!(s[0].is_nan() && (s[1] - 0.5f64.sin()).abs() < 4e-16);
    }

    #[test]
    fn wrap_lands_in_half_open_interval() {
        use std::f64::consts::PI;
        for k in -5..=5 {
            for x in [0.3, -0.3, PI, -PI + 1e-9, 2.9] {
                let y = super::wrap(x + 2.0 * PI * k as f64);
                assert!(y > -PI && y <= PI, "{x} + 2 pi {k} -> {y}");
                assert!((super::sin_cos(y).0 - x.sin()).abs() < 1e-9 && (y.cos() - x.cos()).abs() < 1e-9);
            }
        }
        assert_eq!(super::wrap(-PI), PI);
        assert!((super::wrap(1e7) - (1e7f64).sin().atan2((1e7f64).cos())).abs() < 1e-6);
    }
}
