//! GJK distance between two cores (Gilbert, Johnson & Keerthi 1988), written for our shapes in
//! f64 with no allocation: the simplex's closest point to the origin by Voronoi regions
//! (Ericson, Real-Time Collision Detection, 2005, sect. 5.1.5 and 5.1.6), stopped on the duality
//! gap |v| - v.w/|v| <= tol (van den Bergen 2003, sect. 4.3.5), which bounds the distance's error.
//! Everything is in A's frame: B's support point is carried over by the relative pose.
use crate::collision::support::{Core, NO_HINT};
use crate::math::{Mat3, Vec3};

/// at most this many support points per query (far pairs of curved shapes need ~10-30 at 1e-12)
const MAX_ITERATIONS: usize = 96;

/// cores closer than this [m] are taken as touching (the caller's penetration path)
const OVERLAP: f64 = 1e-10;

/// GJK's answer for two cores, A's frame
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Gjk {
    /// the cores are apart: their distance, witness points (A's frame) and the duality gap that
    /// bounds the distance's error (distance - gap <= true distance <= distance)
    Separated {
        /// [m]
        distance: f64,
        /// closest point of A's core
        p_a: Vec3,
        /// closest point of B's core
        p_b: Vec3,
        /// upper minus lower bound of the distance [m]
        gap: f64,
        /// support points taken
        iterations: usize,
    },
    /// the cores touch or overlap (distance below 1e-10 m)
    Overlapping,
}

/// a support point of the Minkowski difference A - B, with its points on A and B
#[derive(Clone, Copy, Debug, Default)]
struct Vertex {
    w: Vec3,
    a: Vec3,
    b: Vec3,
}

/// up to 4 vertices and their barycentric weights in the closest point
#[derive(Clone, Copy, Debug, Default)]
struct Simplex {
    v: [Vertex; 4],
    lambda: [f64; 4],
    n: usize,
}

/// weights (1 - t, t) of the closest point of segment [a, b] to the origin
#[inline(always)]
fn segment_weights(a: &Vec3, b: &Vec3) -> [f64; 2] {
    let ab = b - a;
    let t = -a.dot(&ab);
    if t <= 0.0 {
        return [1.0, 0.0];
    }
    let l = ab.norm_squared();
    if t >= l {
        return [0.0, 1.0];
    }
    let t = t / l;
    [1.0 - t, t]
}

/// barycentric weights of the closest point of triangle abc to the origin (Ericson 5.1.5)
#[inline(always)]
fn triangle_weights(a: &Vec3, b: &Vec3, c: &Vec3) -> [f64; 3] {
    let (ab, ac) = (b - a, c - a);
    // vertex region a
    let (d1, d2) = (-ab.dot(a), -ac.dot(a));
    if d1 <= 0.0 && d2 <= 0.0 {
        return [1.0, 0.0, 0.0];
    }
    // vertex region b
    let (d3, d4) = (-ab.dot(b), -ac.dot(b));
    if d3 >= 0.0 && d4 <= d3 {
        return [0.0, 1.0, 0.0];
    }
    // edge region ab
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        let t = d1 / (d1 - d3);
        return [1.0 - t, t, 0.0];
    }
    // vertex region c
    let (d5, d6) = (-ab.dot(c), -ac.dot(c));
    if d6 >= 0.0 && d5 <= d6 {
        return [0.0, 0.0, 1.0];
    }
    // edge region ac
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        let t = d2 / (d2 - d6);
        return [1.0 - t, 0.0, t];
    }
    // edge region bc
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        let t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return [0.0, 1.0 - t, t];
    }
    // the face
    let s = 1.0 / (va + vb + vc);
    let (v, w) = (vb * s, vc * s);
    [1.0 - v - w, v, w]
}

/// barycentric weights of the closest point of tetrahedron abcd to the origin, None when the
/// origin is inside (Ericson 5.1.6: the best of the faces whose plane separates the origin from
/// the opposite vertex; every face for a flat tetrahedron)
#[inline(always)]
fn tetrahedron_weights(p: &[Vec3; 4]) -> Option<[f64; 4]> {
    // faces (i, j, k) and the opposite vertex l
    const FACES: [[usize; 4]; 4] = [[0, 1, 2, 3], [0, 2, 3, 1], [0, 3, 1, 2], [1, 3, 2, 0]];
    let vol = (p[1] - p[0]).dot(&(p[2] - p[0]).cross(&(p[3] - p[0])));
    // |vol| <= 1e-12 |e1| |e2| |e3|, squared (no square roots)
    let scale2 = (p[1] - p[0]).norm_squared() * (p[2] - p[0]).norm_squared() * (p[3] - p[0]).norm_squared();
    let flat = vol * vol <= 1e-24 * scale2;
    let mut best: Option<(f64, [f64; 4])> = None;
    for f in FACES {
        let (a, b, c, d) = (&p[f[0]], &p[f[1]], &p[f[2]], &p[f[3]]);
        let n = (b - a).cross(&(c - a));
        let (side_o, side_d) = (-a.dot(&n), (d - a).dot(&n));
        if !flat && side_o * side_d >= 0.0 {
            continue;
        }
        let t = triangle_weights(a, b, c);
        let x = a * t[0] + b * t[1] + c * t[2];
        let dd = x.norm_squared();
        if best.is_none_or(|(bd, _)| dd < bd) {
            let mut l = [0.0; 4];
            l[f[0]] = t[0];
            l[f[1]] = t[1];
            l[f[2]] = t[2];
            best = Some((dd, l));
        }
    }
    best.map(|(_, l)| l)
}

impl Simplex {
    /// the weights of the closest point of the simplex to the origin and that point (None: the
    /// origin is inside the tetrahedron); the simplex is left as it is
    #[inline(always)]
    fn closest(&self) -> Option<([f64; 4], Vec3)> {
        let w = |k: usize| self.v[k].w;
        let lambda: [f64; 4] = match self.n {
            1 => [1.0, 0.0, 0.0, 0.0],
            2 => {
                let l = segment_weights(&w(0), &w(1));
                [l[0], l[1], 0.0, 0.0]
            }
            3 => {
                let l = triangle_weights(&w(0), &w(1), &w(2));
                [l[0], l[1], l[2], 0.0]
            }
            _ => tetrahedron_weights(&[w(0), w(1), w(2), w(3)])?,
        };
        let mut x = Vec3::zeros();
        for k in 0..self.n {
            x += w(k) * lambda[k];
        }
        Some((lambda, x))
    }

    /// keep the vertices of positive weight, with their weights
    #[inline(always)]
    fn keep(&mut self, lambda: &[f64; 4]) {
        let mut kept = 0;
        for k in 0..self.n {
            if lambda[k] > 0.0 {
                self.v[kept] = self.v[k];
                self.lambda[kept] = lambda[k];
                kept += 1;
            }
        }
        self.n = kept;
    }

    /// true when `w` is (to rounding) one of the vertices
    #[inline(always)]
    fn holds(&self, w: &Vec3) -> bool {
        self.v[..self.n].iter().any(|x| (x.w - w).norm_squared() <= 1e-30 * (1.0 + w.norm_squared()))
    }

    /// the witness points on A and B
    #[inline(always)]
    fn witnesses(&self) -> (Vec3, Vec3) {
        let mut pa = Vec3::zeros();
        let mut pb = Vec3::zeros();
        for k in 0..self.n {
            pa += self.v[k].a * self.lambda[k];
            pb += self.v[k].b * self.lambda[k];
        }
        (pa, pb)
    }
}

/// the distance between core `a` (in its frame) and core `b` at pose (`r_ab`, `p_ab`) in A's
/// frame, starting from the direction `v0` (about p_a - p_b: a good guess saves iterations),
/// stopped when the duality gap is at most `tol` [m]
pub fn gjk_distance(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, tol: f64) -> Gjk {
    run(a, b, r_ab, p_ab, v0, tol, None)
}

/// true when the cores are closer than `t` [m] (touching counts): GJK stopped as soon as a
/// lower bound of the distance reaches `t` (a separating plane) or an upper bound falls below
pub fn gjk_closer_than(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, t: f64) -> bool {
    match run(a, b, r_ab, p_ab, v0, 1e-12, Some(t)) {
        Gjk::Overlapping => true,
        Gjk::Separated { distance, .. } => distance < t,
    }
}

crate::simd::dispatch! {
    /// GJK; with `decide` = Some(t) it returns once the distance is known to be >= t or < t (the
    /// whole loop compiled for the CPU's best level: the hull climbs' rows in AVX2 registers)
    fn run(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, tol: f64, decide: Option<f64>) -> Gjk = run_kernel, max = crate::simd::Level::Avx2
}

/// `run` at lanes W (unused: the rows are four wide) and fused multiply-adds F
#[inline(always)]
fn run_kernel<const W: usize, const F: bool>(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, tol: f64, decide: Option<f64>) -> Gjk {
    run_with::<F>(a, b, r_ab, p_ab, v0, tol, decide).0
}

/// B's support point in A's frame, with A's: a vertex of the Minkowski difference
#[inline(always)]
fn cso<const F: bool>(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, d: &Vec3, ha: &mut u32, hb: &mut u32) -> Vertex {
    let pa = a.support_with::<F>(d, ha);
    let pb = p_ab + r_ab * b.support_with::<F>(&(r_ab.tr_mul(&(-d))), hb);
    Vertex { w: pa - pb, a: pa, b: pb }
}

/// GJK, with its last simplex (a tetrahedron holding the origin when the cores overlap)
#[inline(always)]
fn run_with<const F: bool>(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, tol: f64, decide: Option<f64>) -> (Gjk, Simplex) {
    let (mut ha, mut hb) = (NO_HINT, NO_HINT);
    let mut support = |d: &Vec3| cso::<F>(a, b, r_ab, p_ab, d, &mut ha, &mut hb);
    let mut s = Simplex::default();
    let mut v = if v0.norm_squared() > 0.0 { *v0 } else { Vec3::x() };
    let mut vv = f64::INFINITY;
    // the last duality gap as (|v|^2 - v.w, |v|^2)
    let mut gap = (f64::INFINITY, 1.0);
    let mut it = 0;
    while it < MAX_ITERATIONS {
        it += 1;
        let x = support(&-v);
        // a separating plane: the distance is at least v.w/|v|
        if let Some(t) = decide {
            let n = v.norm();
            if v.dot(&x.w) >= t * n {
                return (Gjk::Separated { distance: vv.sqrt().max(t), p_a: x.a, p_b: x.b, gap: f64::INFINITY, iterations: it }, s);
            }
        }
        if s.n > 0 {
            // the duality gap |v| - v.w/|v| (upper minus lower bound of the distance), compared
            // squared (its square root and division only once, at the end)
            let num = vv - v.dot(&x.w);
            gap = (num, vv);
            if num <= 0.0 || num * num <= tol * tol * vv {
                break;
            }
        }
        // the new vertex joins; its simplex's closest point is the next v (the simplex is
        // reduced to the vertices that carry it only once that point is known to be nearer)
        let (mut lambda, mut next) = ([1.0, 0.0, 0.0, 0.0], x.w);
        let mut progress = false;
        if !s.holds(&x.w) {
            s.v[s.n] = x;
            s.n += 1;
            let Some((l, c)) = s.closest() else { return (Gjk::Overlapping, s) };
            (lambda, next) = (l, c);
            progress = next.norm_squared() < vv;
            if !progress {
                s.n -= 1;
            }
        }
        // a repeated vertex or no strict progress while the gap is open: the simplex has lost
        // its closest point to rounding (a nearly flat triangle or tetrahedron); GJK restarts
        // from the segment between its closest point (a point of A - B, with its points on A
        // and B) and x, whose closest point is strictly nearer while v.x < |v|^2
        if !progress && s.n > 0 {
            let (pa, pb) = s.witnesses();
            s.v[0] = Vertex { w: v, a: pa, b: pb };
            s.v[1] = x;
            s.n = 2;
            (lambda, next) = s.closest().unwrap_or(([1.0, 0.0, 0.0, 0.0], v));
            if next.norm_squared() >= vv {
                s.n = 1;
                s.lambda[0] = 1.0;
                break;
            }
        }
        let nn = next.norm_squared();
        if nn <= OVERLAP * OVERLAP {
            return (Gjk::Overlapping, s);
        }
        s.keep(&lambda);
        v = next;
        vv = nn;
        // an upper bound below the threshold decides
        if decide.is_some_and(|t| vv < t * t) {
            break;
        }
    }
    let (p_a, p_b) = s.witnesses();
    (Gjk::Separated { distance: vv.sqrt(), p_a, p_b, gap: (gap.0 / gap.1.sqrt()).max(0.0), iterations: it }, s)
}

/// EPA's most vertices and faces (a stack buffer; past them the caller falls back to parry)
const EPA_VERTICES: usize = 80;
const EPA_FACES: usize = 2 * EPA_VERTICES;

/// a face of EPA's polytope: vertex indexes (counter-clockwise seen from outside), outward unit
/// normal and distance from the origin
#[derive(Clone, Copy, Debug, Default)]
struct Face {
    v: [usize; 3],
    n: Vec3,
    d: f64,
}

/// the face through vertices `v` of `w` (None when it has no area)
#[inline(always)]
fn face(w: &[Vertex], v: [usize; 3]) -> Option<Face> {
    let n = (w[v[1]].w - w[v[0]].w).cross(&(w[v[2]].w - w[v[0]].w));
    let l = n.norm();
    if !(l > 1e-300) {
        return None;
    }
    let n = n / l;
    Some(Face { v, n, d: n.dot(&w[v[0]].w) })
}

/// the penetration of two overlapping cores by EPA (the expanding polytope, van den Bergen
/// 2003, sect. 4.3.8) from GJK's tetrahedron, stopped when the depth is known to `tol` [m]:
/// (depth >= 0, witness on A, witness on B, unit normal along which B leaves A), A's frame.
/// None where GJK ended on a smaller simplex (touching cores) or the polytope degenerates or
/// outgrows its buffer: the caller then asks parry.
pub fn epa_penetration(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, tol: f64) -> Option<(f64, Vec3, Vec3, Vec3)> {
    epa(a, b, r_ab, p_ab, v0, tol)
}

crate::simd::dispatch! {
    /// `epa_penetration` compiled for the CPU's best level
    fn epa(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, tol: f64) -> Option<(f64, Vec3, Vec3, Vec3)> = epa_kernel, max = crate::simd::Level::Avx2
}

/// `epa_penetration` at lanes W (unused) and fused multiply-adds F
#[inline(always)]
fn epa_kernel<const W: usize, const F: bool>(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, tol: f64) -> Option<(f64, Vec3, Vec3, Vec3)> {
    let (Gjk::Overlapping, s) = run_with::<F>(a, b, r_ab, p_ab, v0, GJK_FOR_EPA, None) else { return None };
    epa_from::<F>(a, b, r_ab, p_ab, &s, tol)
}

/// the signed distance of two cores (A's frame): GJK, and where the cores overlap EPA from GJK's
/// last tetrahedron in the same run (no second GJK)
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Signed {
    /// apart or overlapping: the signed distance (minus the depth for overlapping cores), the
    /// witness points and the unit normal along which B leaves A (or moves away from it)
    Resolved {
        /// [m]
        distance: f64,
        /// A's witness point
        p_a: Vec3,
        /// B's witness point
        p_b: Vec3,
        /// unit normal from A to B
        normal: Vec3,
    },
    /// the cores touch, or EPA could not grow its polytope: the caller asks another method
    Unresolved,
}

/// GJK to the duality gap `tol`, then, where the cores overlap and `epa_tol` is given, EPA to
/// `epa_tol` from GJK's tetrahedron (`gjk_distance` and `epa_penetration` in one run)
pub fn gjk_signed(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, tol: f64, epa_tol: Option<f64>) -> Signed {
    signed(a, b, r_ab, p_ab, v0, tol, epa_tol)
}

crate::simd::dispatch! {
    /// `gjk_signed` compiled for the CPU's best level
    fn signed(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, tol: f64, epa_tol: Option<f64>) -> Signed = signed_kernel, max = crate::simd::Level::Avx2
}

/// `gjk_signed` at lanes W (unused) and fused multiply-adds F
#[inline(always)]
fn signed_kernel<const W: usize, const F: bool>(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, v0: &Vec3, tol: f64, epa_tol: Option<f64>) -> Signed {
    match run_with::<F>(a, b, r_ab, p_ab, v0, tol, None) {
        // apart: the normal along the witness points
        (Gjk::Separated { distance, p_a, p_b, .. }, _) => Signed::Resolved { distance, p_a, p_b, normal: (p_b - p_a) / distance },
        // overlapping: EPA from the tetrahedron
        (Gjk::Overlapping, s) => match epa_tol.and_then(|t| epa_from::<F>(a, b, r_ab, p_ab, &s, t)) {
            Some((depth, p_a, p_b, normal)) => Signed::Resolved { distance: -depth, p_a, p_b, normal },
            None => Signed::Unresolved,
        },
    }
}

/// EPA from GJK's last simplex `s` (None unless a tetrahedron), stopped at `tol` [m]
#[inline(always)]
fn epa_from<const F: bool>(a: &Core, b: &Core, r_ab: &Mat3, p_ab: &Vec3, s: &Simplex, tol: f64) -> Option<(f64, Vec3, Vec3, Vec3)> {
    if s.n != 4 {
        return None;
    }
    let mut w = [Vertex::default(); EPA_VERTICES];
    w[..4].copy_from_slice(&s.v);
    let mut nw = 4;
    let mut faces = [Face::default(); EPA_FACES];
    let mut nf = 0;
    // the tetrahedron's faces, turned outward
    let centre = (w[0].w + w[1].w + w[2].w + w[3].w) / 4.0;
    for v in [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]] {
        let mut f = face(&w, v)?;
        if f.n.dot(&(w[v[0]].w - centre)) < 0.0 {
            f = face(&w, [v[0], v[2], v[1]])?;
        }
        faces[nf] = f;
        nf += 1;
    }
    let (mut ha, mut hb) = (NO_HINT, NO_HINT);
    let mut horizon = [[0usize; 2]; EPA_FACES];
    for _ in 0..EPA_VERTICES {
        // the face nearest the origin, and the support point beyond it
        let k = (0..nf).min_by(|&i, &j| faces[i].d.total_cmp(&faces[j].d))?;
        let best = faces[k];
        let x = cso::<F>(a, b, r_ab, p_ab, &best.n, &mut ha, &mut hb);
        if x.w.dot(&best.n) - best.d <= tol || nw == EPA_VERTICES {
            if nw == EPA_VERTICES && x.w.dot(&best.n) - best.d > tol {
                return None;
            }
            // the origin's projection on that face's plane, in barycentric weights of the face,
            // or of a coplanar one that holds it (a flat facet of A - B is several triangles)
            let foot = best.n * best.d;
            let mut pick = (f64::INFINITY, best, [1.0, 0.0, 0.0]);
            for f in faces[..nf].iter().filter(|f| f.d <= best.d + COPLANAR && f.n.dot(&best.n) >= 1.0 - COPLANAR) {
                let l = triangle_weights(&(w[f.v[0]].w - foot), &(w[f.v[1]].w - foot), &(w[f.v[2]].w - foot));
                let off = ((0..3).map(|i| w[f.v[i]].w * l[i]).sum::<Vec3>() - foot).norm_squared();
                if off < pick.0 {
                    pick = (off, *f, l);
                }
            }
            let (_, f, l) = pick;
            let pa: Vec3 = (0..3).map(|i| w[f.v[i]].a * l[i]).sum();
            let pb: Vec3 = (0..3).map(|i| w[f.v[i]].b * l[i]).sum();
            return Some((best.d.max(0.0), pa, pb, best.n));
        }
        // the faces the new point sees go; the edges between a gone face and a kept one (the
        // horizon) are joined to the new point
        w[nw] = x;
        let mut nh = 0;
        let mut kept = 0;
        for i in 0..nf {
            let f = faces[i];
            // (n . (x - w0) > 0 with n . w0 = d: no load of w0; a face that x is in the plane
            // of, to rounding, stays: removing it alone would leave a hole with a broken rim)
            if f.n.dot(&x.w) > f.d {
                for e in [[f.v[0], f.v[1]], [f.v[1], f.v[2]], [f.v[2], f.v[0]]] {
                    // an edge seen from both of its faces is inside the hole
                    if let Some(j) = (0..nh).find(|&j| horizon[j] == [e[1], e[0]]) {
                        horizon[j] = horizon[nh - 1];
                        nh -= 1;
                    } else {
                        horizon[nh] = e;
                        nh += 1;
                    }
                }
            } else {
                faces[kept] = f;
                kept += 1;
            }
        }
        nf = kept;
        if nh == 0 || nf + nh > EPA_FACES {
            return None;
        }
        for e in &horizon[..nh] {
            faces[nf] = face(&w, [e[0], e[1], nw])?;
            nf += 1;
        }
        nw += 1;
    }
    None
}

/// faces of EPA's polytope this close [m] to the nearest one's plane (offset and normal) are
/// taken as coplanar with it
const COPLANAR: f64 = 1e-12;

/// GJK's tolerance when it only has to find the tetrahedron for EPA
const GJK_FOR_EPA: f64 = 1e-12;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinders_side_by_side_and_crossed() {
        let c = Core::Cylinder { radius: 0.2, half_length: 0.5 };
        // parallel, 2 m apart: 1.6 m between the sides
        let r = gjk_distance(&c, &c, &Mat3::identity(), &Vec3::new(2.0, 0.0, 0.0), &Vec3::new(-1.0, 0.0, 0.0), 1e-12);
        let Gjk::Separated { distance, gap, .. } = r else { panic!("apart") };
        assert!((distance - 1.6).abs() < 1e-12 && gap <= 1e-12, "{distance} {gap}");
        // end to end along z, 0.3 m between the faces
        let r = gjk_distance(&c, &c, &Mat3::identity(), &Vec3::new(0.0, 0.0, 1.3), &Vec3::new(0.0, 0.1, -1.0), 1e-12);
        let Gjk::Separated { distance, .. } = r else { panic!("apart") };
        assert!((distance - 0.3).abs() < 1e-12, "{distance}");
        // overlapping
        let r = gjk_distance(&c, &c, &Mat3::identity(), &Vec3::new(0.1, 0.0, 0.2), &Vec3::x(), 1e-12);
        assert_eq!(r, Gjk::Overlapping);
    }

    #[test]
    fn no_stall_on_random_cylinder_and_box_pairs() {
        // flat faces and rims: GJK ends on its duality gap, or within 1e-9 m of it where a step
        // towards a far vertex of a flat face is below rounding (4e-10 m the largest seen; before
        // the restart, a stall left up to 1.7e-5 m here)
        let mut rnd = crate::collision::uniform_sequence(0x2545_f491_4f6c_dd1d);
        let mut worst = 0.0f64;
        for k in 0..20_000 {
            let mut core = |kind: usize| {
                let (x, y, z) = (0.05 + 0.45 * rnd(), 0.05 + 0.45 * rnd(), 0.05 + 0.45 * rnd());
                if kind == 0 {
                    Core::Cylinder { radius: x, half_length: y }
                } else {
                    Core::Box { half: Vec3::new(x, y, z) }
                }
            };
            let (a, b) = (core(k % 2), core((k / 2) % 2));
            let rot = nalgebra::Rotation3::from_euler_angles(6.4 * rnd(), 6.4 * rnd(), 6.4 * rnd()).into_inner();
            let p = Vec3::new(3.0 * rnd() - 1.5, 3.0 * rnd() - 1.5, 3.0 * rnd() - 1.5);
            if let Gjk::Separated { gap, .. } = gjk_distance(&a, &b, &rot, &p, &-p, 1e-12) {
                worst = worst.max(gap);
            }
        }
        assert!(worst <= 1e-9, "largest duality gap at the end {worst:e}");
    }

    /// a hull of points on an ellipsoid of half axes `s`
    fn hull(s: [f64; 3], n: usize) -> crate::collision::Shape {
        let pts: Vec<Vec3> = (0..n)
            .map(|k| {
                let (t, f) = (k as f64 * 2.399963, (1.0 - 2.0 * (k as f64 + 0.5) / n as f64).acos());
                Vec3::new(s[0] * f.sin() * t.cos(), s[1] * f.sin() * t.sin(), s[2] * f.cos())
            })
            .collect();
        crate::collision::Shape::convex(&pts).unwrap()
    }

    #[test]
    fn signed_is_gjk_then_epa_at_both_levels() {
        // hull and box pairs at random poses, apart and overlapping: `gjk_signed` (one run, both
        // kernels: plain and fused) against `gjk_distance` and `epa_penetration` run apart
        let mut rnd = crate::collision::uniform_sequence(0x9e37_79b9_7f4a_7c15);
        let (h1, h2) = (hull([0.12, 0.08, 0.2], 150), hull([0.05, 0.1, 0.07], 100));
        let bx = Core::Box { half: Vec3::new(0.01, 0.02, 0.03) };
        let (mut apart, mut deep) = (0, 0);
        for k in 0..600 {
            let (a, b) = match k % 3 { 0 => (h1.core(), h2.core()), 1 => (h1.core(), &bx), _ => (&bx, h2.core()) };
            let r = nalgebra::Rotation3::from_euler_angles(6.3 * rnd(), 6.3 * rnd(), 6.3 * rnd()).into_inner();
            let p = Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5) * 0.3;
            let v0 = a.centre() - (p + r * b.centre());
            let want = match gjk_distance(a, b, &r, &p, &v0, 1e-12) {
                Gjk::Separated { distance, p_a, p_b, .. } => Some((distance, p_a, p_b)),
                Gjk::Overlapping => epa_penetration(a, b, &r, &p, &v0, 1e-6).map(|(d, pa, pb, _)| (-d, pa, pb)),
            };
            for got in [signed_kernel::<4, false>(a, b, &r, &p, &v0, 1e-12, Some(1e-6)), signed_kernel::<4, true>(a, b, &r, &p, &v0, 1e-12, Some(1e-6))] {
                let (Some((d, pa, pb)), Signed::Resolved { distance, p_a, p_b, normal }) = (want, got) else { panic!("case {k}: {want:?} vs {got:?}") };
                // the fused kernel rounds differently: within 1e-9 m of the plain one (EPA's
                // witness points on touching faces are not unique: its depth alone is compared)
                assert!((distance - d).abs() < 1e-9, "case {k}: {distance} vs {d}");
                assert!(d < 0.0 || ((p_a - pa).norm() < 1e-6 && (p_b - pb).norm() < 1e-6), "case {k}: witnesses");
                assert!((normal.norm() - 1.0).abs() < 1e-12);
                // p_b - p_a = distance n, apart and overlapping (EPA's witnesses were up to 1.2e-2 m
                // off that line here when the nearest face was one of several coplanar triangles
                // and the origin's projection lay in another)
                assert!((p_b - p_a - normal * distance).norm() < 1e-9, "case {k}: the normal joins the witnesses: {:e}", (p_b - p_a - normal * distance).norm());
            }
            if d_sign(want) { apart += 1 } else { deep += 1 }
        }
        assert!(apart > 60 && deep > 60, "both kinds seen: {apart} apart, {deep} overlapping");
    }

    fn d_sign(w: Option<(f64, Vec3, Vec3)>) -> bool {
        w.is_some_and(|(d, _, _)| d > 0.0)
    }

    #[test]
    fn segments_and_points_match_the_closed_form() {
        use crate::collision::closed_form::segment_closest_points;
        let s = Core::Segment { half_length: 0.4 };
        let rot = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1).into_inner();
        let p = Vec3::new(0.2, 0.5, -0.3);
        let z = rot.column(2).into_owned() * 0.4;
        let (ca, cb) = segment_closest_points(&Vec3::new(0.0, 0.0, -0.4), &Vec3::new(0.0, 0.0, 0.4), &(p - z), &(p + z));
        let Gjk::Separated { distance, p_a, p_b, .. } = gjk_distance(&s, &s, &rot, &p, &Vec3::x(), 1e-13) else { panic!("apart") };
        assert!((distance - (cb - ca).norm()).abs() < 1e-13);
        assert!((p_a - ca).norm() < 1e-9 && (p_b - cb).norm() < 1e-9);
        let Gjk::Separated { distance, .. } = gjk_distance(&Core::Point, &Core::Point, &rot, &p, &Vec3::x(), 1e-13) else { panic!("apart") };
        assert!((distance - p.norm()).abs() < 1e-15);
    }
}
