//! The regressor on revolute-z / Rx(alpha) chains (`model::rz_chain`: every revolute DH arm,
//! e.g. the Puma 560, the Panda, the UR5), written once over the lane type: one state (`f64`)
//! or W states side by side (`Lanes<W>`, one state per SIMD lane) for the batches.
//!
//! - forward, as the chain RNEA (`dynamics::kernels::rnea`, Featherstone 2008 Table 5.1) in the
//!   body frames: v_i = X_i v_p + e_z qd_i, w_r,i = R_i^T w_r,p + e_z qd_r,i,
//!   a_i = X_i a_p + e_z qdd_r,i + v_i x e_z qd_r,i (a_root = -g);
//! - each body's 10 columns in its link frame (`frame_post`), written out with the structural
//!   zeros left out (the Newton–Euler model linear in the parameters, Khalil & Dombre 2002 ch. 9 and 12): with d = dw, beta = dv + w x v and
//!   P = w w^T (Newton–Euler), or the Slotine–Li polarisation d = dw - 1/2 w x w_r,
//!   beta = dv + w_r x v, P = 1/2 (w w_r^T + w_r w^T), the inertia columns are the pure moments
//!   E_c d + [w x E_c w] (P in place of w w^T), the first-moment columns (e_c x beta,
//!   (S(d) + P - tr(P) 1) e_c) and the mass column (0, beta);
//! - each column carried down the chain to every ancestor k (f_p = R f, n_p = R n + p x f_p
//!   through R = Rx(alpha) Rz(q), `chain_step::rot_out`), where Y[k, 10 i + c] is its n_z.
//!
//! Every rigid-body entry of the (n, p) block is written once (the zeros of the rows below a
//! body included); the friction and armature columns are `regressor::extra_columns`.
use crate::dynamics::kernels::chain_step::{add_cross, rot_in, rot_out, sub_cross};
use crate::math::{sin_cos_lanes_f, Se3};
use crate::model::rz_chain::{RzLink, MAX_DOF};
use crate::model::Joint;
use crate::simd::{fm, fnm, Lanes, Ln, V3};

/// a link frame in its body frame (`frame_post`) as constants: rotation rows and offset
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Post {
    r: [[f64; 3]; 3],
    p: [f64; 3],
}

impl Post {
    /// None for the identity (the link frame is the body frame)
    pub(crate) fn new(x: &Se3) -> Option<Post> {
        if *x == Se3::identity() {
            return None;
        }
        let r = std::array::from_fn(|i| std::array::from_fn(|j| x.r[(i, j)]));
        Some(Post { r, p: [x.p.x, x.p.y, x.p.z] })
    }
    /// R u
    #[inline(always)]
    fn rot<T: Ln, const F: bool>(&self, u: V3<T>) -> V3<T> {
        let r = &self.r;
        V3 { x: dot3::<T, F>(r[0][0], r[0][1], r[0][2], u), y: dot3::<T, F>(r[1][0], r[1][1], r[1][2], u), z: dot3::<T, F>(r[2][0], r[2][1], r[2][2], u) }
    }
    /// R^T u
    #[inline(always)]
    fn rot_t<T: Ln, const F: bool>(&self, u: V3<T>) -> V3<T> {
        let r = &self.r;
        V3 { x: dot3::<T, F>(r[0][0], r[1][0], r[2][0], u), y: dot3::<T, F>(r[0][1], r[1][1], r[2][1], u), z: dot3::<T, F>(r[0][2], r[1][2], r[2][2], u) }
    }
    /// a motion (w, v) into the link frame: (R^T w, R^T (v - p x w))
    #[inline(always)]
    fn motion_in<T: Ln, const F: bool>(&self, w: V3<T>, v: V3<T>) -> (V3<T>, V3<T>) {
        (self.rot_t::<T, F>(w), self.rot_t::<T, F>(sub_cross::<T, F>(v, V3::splat(&self.p), w)))
    }
    /// a force (n, f) of the link frame into the body frame: (R n + p x R f, R f)
    #[inline(always)]
    fn force_out<T: Ln, const F: bool>(&self, n: V3<T>, f: V3<T>) -> (V3<T>, V3<T>) {
        let f = self.rot::<T, F>(f);
        (add_cross::<T, F>(self.rot::<T, F>(n), V3::splat(&self.p), f), f)
    }
}

/// (a, b, c) . u for constants a, b, c
#[inline(always)]
fn dot3<T: Ln, const F: bool>(a: f64, b: f64, c: f64, u: V3<T>) -> T {
    fm::<T, F>(T::splat(a), u.x, fm::<T, F>(T::splat(b), u.y, T::splat(c) * u.z))
}

/// a lane type the kernel reads and writes: lane k of a value is state k of the group
pub(crate) trait Pack: Ln {
    /// states per value
    const LANES: usize;
    /// element i of the group's rows of `x` (row stride `stride`)
    fn load(x: &[f64], stride: usize, i: usize) -> Self;
    /// lane k into `out[k * stride + idx]`; the caller guarantees idx < stride and
    /// out.len() >= LANES * stride (`chain_k` checks the length once, its indices are k p + c
    /// with k < n, c < p)
    fn store(self, out: &mut [f64], stride: usize, idx: usize);
    /// (sin, cos) per lane, as `sin_cos_lanes_f::<W, F>` computes them (the one-state instance
    /// the same roundings as a state of a W-lane group)
    fn sin_cos_f<const W: usize, const F: bool>(self) -> (Self, Self);
    /// body i's columns (six pure moments from `col`, then four forces) carried down the chain
    /// into `io.out`: one column at a time (`carry_moment`, `carry_force`)
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn carry_body<const F: bool>(links: &[RzLink], cs: &[(Self, Self)], i: usize, mom: [V3<Self>; 6], frc: [(V3<Self>, V3<Self>); 4], io: &mut GroupIo<'_>, col: usize) {
        for (c, m) in mom.into_iter().enumerate() {
            carry_moment::<Self, F>(links, cs, i, m, io, col + c);
        }
        for (c, (m, f)) in frc.into_iter().enumerate() {
            carry_force::<Self, F>(links, cs, i, m, f, io, col + 6 + c);
        }
    }
}

impl Pack for f64 {
    const LANES: usize = 1;
    #[inline(always)]
    fn load(x: &[f64], _: usize, i: usize) -> f64 {
        x[i]
    }
    #[inline(always)]
    fn store(self, out: &mut [f64], stride: usize, idx: usize) {
        debug_assert!(idx < stride && out.len() >= stride);
        // SAFETY: idx < stride <= out.len() (the caller's guarantee, checked once by chain_k)
        unsafe { *out.get_unchecked_mut(idx) = self };
    }
    #[inline(always)]
    fn sin_cos_f<const W: usize, const F: bool>(self) -> (f64, f64) {
        let (s, c) = sin_cos_lanes_f::<W, F>([self; W]);
        (s[0], c[0])
    }
    /// one state: the columns side by side in four lanes (moments 1-4, moments 5-6, the four
    /// forces), so that each transfer down the chain moves four columns in one vector
    /// operation; each lane makes the operations of `carry_moment` / `carry_force` in their
    /// order, so every entry is bit for bit that of the column-by-column walk (and of its lane
    /// in a batch group)
    #[inline(always)]
    fn carry_body<const F: bool>(links: &[RzLink], cs: &[(f64, f64)], i: usize, mom: [V3<f64>; 6], frc: [(V3<f64>, V3<f64>); 4], io: &mut GroupIo<'_>, col: usize) {
        // up to four columns into the lanes (zeros beyond)
        let pack = |v: &[V3<f64>]| -> V3<Lanes<4>> {
            let mut o = V3 { x: Lanes::<4>::splat(0.0), y: Lanes::<4>::splat(0.0), z: Lanes::<4>::splat(0.0) };
            for (j, u) in v.iter().enumerate().take(4) {
                (o.x.0[j], o.y.0[j], o.z.0[j]) = (u.x, u.y, u.z);
            }
            o
        };
        carry_packed::<F>(links, cs, i, pack(&mom[..4]), None, io, col, 4);
        carry_packed::<F>(links, cs, i, pack(&mom[4..]), None, io, col + 4, 2);
        let (fm_, ff) = ([frc[0].0, frc[1].0, frc[2].0, frc[3].0], [frc[0].1, frc[1].1, frc[2].1, frc[3].1]);
        carry_packed::<F>(links, cs, i, pack(&fm_), Some(pack(&ff)), io, col + 6, 4);
    }
}


/// `width` columns of one state side by side in four lanes, from `col`: pure moments m (f None,
/// as `carry_moment`) or forces (m, f) (as `carry_force`), row k getting lane j's z in
/// out[k p + col + j]; joint k's (cos, sin) splat to the lanes where used (a table of them
/// splat per body, zeroed for MAX_DOF joints, was 1 kB of memset per body: 5 % of a UR5 call)
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn carry_packed<const F: bool>(links: &[RzLink], cs: &[(f64, f64)], i: usize, mut m: V3<Lanes<4>>, mut f: Option<V3<Lanes<4>>>, io: &mut GroupIo<'_>, col: usize, width: usize) {
    let p = io.p;
    let mut store = |k: usize, z: Lanes<4>| {
        for (o, v) in io.out[k * p + col..k * p + col + width].iter_mut().zip(z.0) {
            *o = v;
        }
    };
    let mut k = i;
    loop {
        store(k, m.z);
        if k == 0 {
            break;
        }
        let csk = (Lanes::splat(cs[k].0), Lanes::splat(cs[k].1));
        match f {
            Some(fk) => {
                let (a, b) = force_up::<Lanes<4>, F>(&links[k], csk, m, fk);
                (m, f) = (a, Some(b));
            }
            None => m = moment_up::<Lanes<4>, F>(&links[k], csk, m),
        }
        k -= 1;
    }
}

impl<const N: usize> Pack for Lanes<N> {
    const LANES: usize = N;
    #[inline(always)]
    fn load(x: &[f64], stride: usize, i: usize) -> Self {
        Lanes::gather(x, stride, i)
    }
    #[inline(always)]
    fn store(self, out: &mut [f64], stride: usize, idx: usize) {
        debug_assert!(idx < stride && out.len() >= N * stride);
        for k in 0..N {
            // SAFETY: k * stride + idx < N * stride <= out.len() (the caller's guarantee)
            unsafe { *out.get_unchecked_mut(k * stride + idx) = self.0[k] };
        }
    }
    #[inline(always)]
    fn sin_cos_f<const W: usize, const F: bool>(self) -> (Self, Self) {
        self.sin_cos::<F>()
    }
}

/// the inputs and the output of one group of states: rows of n values (q, qd, qd_r, qdd_r; the
/// Newton–Euler form reads qd_r = qd) and the group's (n, p) blocks, one after the other
pub(crate) struct GroupIo<'a> {
    pub(crate) q: &'a [f64],
    pub(crate) qd: &'a [f64],
    pub(crate) qd_r: &'a [f64],
    pub(crate) qdd_r: &'a [f64],
    /// theta offsets (empty when all zero)
    pub(crate) theta: &'a [f64],
    pub(crate) p: usize,
    pub(crate) out: &'a mut [f64],
}

/// the rigid-body block of the regressor for the group of states in `io` (lanes of `T`; W: the
/// lane count of the build, whose sin/cos roundings the one-state instance repeats)
#[inline(always)]
pub(crate) fn chain_k<T: Pack, const W: usize, const F: bool, const SL: bool>(links: &[RzLink], joints: &[Joint], g0: [f64; 3], io: &mut GroupIo<'_>) {
    let n = links.len();
    assert!(n <= MAX_DOF && joints.len() == n);
    let zero = T::splat(0.0);
    // row k carries no column of the bodies before k: zeros, written once per state
    let (p, stride) = (io.p, n * io.p);
    assert!(p >= 10 * n && io.out.len() >= T::LANES * stride, "the group's (n, p) blocks");
    for blk in io.out[..T::LANES * stride].chunks_mut(stride) {
        for k in 1..n {
            blk[k * p..k * p + 10 * k].fill(0.0);
        }
    }
    // (cos q, sin q) of every joint, for the backward transfers
    let mut cs = [(zero, zero); MAX_DOF];
    // body velocity (w, v), reference angular velocity w_r (the reference linear velocity does
    // not enter the columns), acceleration (dw, dv); the root's parent moves with a = -g
    let (mut w, mut v, mut wr, mut dw) = (V3::<T>::zero(), V3::<T>::zero(), V3::<T>::zero(), V3::<T>::zero());
    let mut dv: V3<T> = V3::splat(&[-g0[0], -g0[1], -g0[2]]);
    for (i, l) in links.iter().enumerate() {
        // forward step: X = (Rx(alpha) Rz(q + theta), p) of body i in its parent
        let mut qi = T::load(io.q, n, i);
        if let Some(&t) = io.theta.get(i) {
            qi = qi + T::splat(t);
        }
        let (s, c) = qi.sin_cos_f::<W, F>();
        cs[i] = (c, s);
        let (ca, sa) = (T::splat(l.ca), T::splat(l.sa));
        let lp: V3<T> = V3::splat(&l.p);
        let qd = T::load(io.qd, n, i);
        let qd_r = if SL { T::load(io.qd_r, n, i) } else { qd };
        let (mut w1, v1) = (rot_in::<T, F>(l.kind, ca, sa, c, s, w), rot_in::<T, F>(l.kind, ca, sa, c, s, sub_cross::<T, F>(v, lp, w)));
        w1.z = w1.z + qd;
        let (mut dw1, mut dv1) = (rot_in::<T, F>(l.kind, ca, sa, c, s, dw), rot_in::<T, F>(l.kind, ca, sa, c, s, sub_cross::<T, F>(dv, lp, dw)));
        dw1.z = dw1.z + T::load(io.qdd_r, n, i);
        // + v_i x e_z qd_r: (w_y, -w_x, 0; v_y, -v_x, 0) qd_r
        dw1.x = fm::<T, F>(w1.y, qd_r, dw1.x);
        dw1.y = fnm::<T, F>(w1.x, qd_r, dw1.y);
        dv1.x = fm::<T, F>(v1.y, qd_r, dv1.x);
        dv1.y = fnm::<T, F>(v1.x, qd_r, dv1.y);
        if SL {
            wr = rot_in::<T, F>(l.kind, ca, sa, c, s, wr);
            wr.z = wr.z + qd_r;
        }
        (w, v, dw, dv) = (w1, v1, dw1, dv1);
        // the motions in the link frame
        let post = Post::new(&joints[i].frame_post);
        let (lw, lv, ldw, ldv, lwr) = match &post {
            Some(x) => {
                let (a, b) = x.motion_in::<T, F>(w, v);
                let (c2, d2) = x.motion_in::<T, F>(dw, dv);
                (a, b, c2, d2, if SL { x.rot_t::<T, F>(wr) } else { a })
            }
            None => (w, v, dw, dv, if SL { wr } else { w }),
        };
        let (mom, frc) = body_columns::<T, F, SL>(lw, lv, ldw, ldv, lwr);
        // each column in the body frame, then down the chain (one column at a time: a few
        // registers), row k getting its n_z in body frame k
        // (in-place loops: `array::map` is not inlined, and its closure, compiled without the
        // build's target features, called libm's fma for every multiply-add)
        let (mut mom, mut frc) = (mom, frc);
        if let Some(x) = &post {
            for m in mom.iter_mut() {
                *m = x.rot::<T, F>(*m);
            }
            for mf in frc.iter_mut() {
                *mf = x.force_out::<T, F>(mf.0, mf.1);
            }
        }
        T::carry_body::<F>(links, &cs[..n], i, mom, frc, io, 10 * i);
    }
}

/// X^T of body k's placement (Rx(alpha) Rz(q), p) on a pure moment: R m
#[inline(always)]
fn moment_up<T: Ln, const F: bool>(l: &RzLink, (c, s): (T, T), m: V3<T>) -> V3<T> {
    rot_out::<T, F>(l.kind, T::splat(l.ca), T::splat(l.sa), c, s, m)
}

/// X^T of body k's placement on a force: (R n + p x R f, R f)
#[inline(always)]
fn force_up<T: Ln, const F: bool>(l: &RzLink, (c, s): (T, T), n: V3<T>, f: V3<T>) -> (V3<T>, V3<T>) {
    let f = rot_out::<T, F>(l.kind, T::splat(l.ca), T::splat(l.sa), c, s, f);
    (add_cross::<T, F>(moment_up::<T, F>(l, (c, s), n), V3::splat(&l.p), f), f)
}

/// column `col` of body i, a pure moment m in body frame i, carried down to joint 1: row k gets
/// m_z in body frame k (the last step made for its z component only)
#[inline(always)]
fn carry_moment<T: Pack, const F: bool>(links: &[RzLink], cs: &[(T, T)], i: usize, mut m: V3<T>, io: &mut GroupIo<'_>, col: usize) {
    let (p, stride) = (io.p, links.len() * io.p);
    let mut k = i;
    while k > 1 {
        m.z.store(io.out, stride, k * p + col);
        m = moment_up::<T, F>(&links[k], cs[k], m);
        k -= 1;
    }
    if i > 0 {
        m.z.store(io.out, stride, p + col);
        m = moment_up::<T, F>(&links[1], cs[1], m);
    }
    m.z.store(io.out, stride, col);
}

/// column `col` of body i, a force (n, f) in body frame i, carried down as `carry_moment`
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn carry_force<T: Pack, const F: bool>(links: &[RzLink], cs: &[(T, T)], i: usize, mut n: V3<T>, mut f: V3<T>, io: &mut GroupIo<'_>, col: usize) {
    let (p, stride) = (io.p, links.len() * io.p);
    let mut k = i;
    while k > 1 {
        n.z.store(io.out, stride, k * p + col);
        (n, f) = force_up::<T, F>(&links[k], cs[k], n, f);
        k -= 1;
    }
    if i > 0 {
        n.z.store(io.out, stride, p + col);
        n = force_up::<T, F>(&links[1], cs[1], n, f).0;
    }
    n.z.store(io.out, stride, col);
}

/// body i's 10 columns in its link frame from its velocity (w, v), acceleration (dw, dv) and
/// reference angular velocity w_r (= w in the Newton–Euler form): the six inertia columns as
/// pure moments, the first-moment and mass columns as forces (n, f)
#[inline(always)]
#[allow(clippy::type_complexity)]
fn body_columns<T: Ln, const F: bool, const SL: bool>(w: V3<T>, v: V3<T>, dw: V3<T>, dv: V3<T>, wr: V3<T>) -> ([V3<T>; 6], [(V3<T>, V3<T>); 4]) {
    let half = T::splat(0.5);
    // d, beta and the symmetric products P (xx, yy, zz, xy, xz, yz)
    let (d, beta, pp) = if SL {
        let d = sub_cross::<T, F>(dw, w, wr.scale(half));
        let pp = [w.x * wr.x, w.y * wr.y, w.z * wr.z, fm::<T, F>(w.x, wr.y, wr.x * w.y) * half, fm::<T, F>(w.x, wr.z, wr.x * w.z) * half, fm::<T, F>(w.y, wr.z, wr.y * w.z) * half];
        (d, add_cross::<T, F>(dv, wr, v), pp)
    } else {
        (dw, add_cross::<T, F>(dv, w, v), [w.x * w.x, w.y * w.y, w.z * w.z, w.x * w.y, w.x * w.z, w.y * w.z])
    };
    let [xx, yy, zz, xy, xz, yz] = pp;
    let z = T::splat(0.0);
    let mom = [
        V3 { x: d.x, y: xz, z: -xy },
        V3 { x: d.y - xz, y: d.x + yz, z: xx - yy },
        V3 { x: d.z + xy, y: zz - xx, z: d.x - yz },
        V3 { x: -yz, y: d.y, z: xy },
        V3 { x: yy - zz, y: d.z - xy, z: d.y + xz },
        V3 { x: yz, y: -xz, z: d.z },
    ];
    let frc = [
        (V3 { x: z, y: -beta.z, z: beta.y }, V3 { x: -(yy + zz), y: d.z + xy, z: xz - d.y }),
        (V3 { x: beta.z, y: z, z: -beta.x }, V3 { x: xy - d.z, y: -(xx + zz), z: d.x + yz }),
        (V3 { x: -beta.y, y: beta.x, z }, V3 { x: d.y + xz, y: yz - d.x, z: -(xx + yy) }),
        (V3 { x: z, y: z, z }, beta),
    ];
    (mom, frc)
}
