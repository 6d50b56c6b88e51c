//! The C2 cubic spline through waypoints (de Boor, "A practical guide to splines", ch. IV; the
//! construction of scipy's `CubicSpline`, so the same arguments give the same coefficients to
//! rounding): the slopes s_k at the waypoints solve one tridiagonal system per joint,
//!
//!   dx_k s_{k-1} + 2 (dx_{k-1} + dx_k) s_k + dx_{k-1} s_{k+1} = 3 (dx_k m_{k-1} + dx_{k-1} m_k)
//!
//! (m_k the chord slopes, dx_k the knot steps) with one end row per end condition, and each
//! segment is the cubic Hermite piece of its end values and slopes.
use super::path::CubicPath;
use crate::error::{check_finite, Error, Result};

/// the condition at one end of the spline
#[derive(Clone, Debug, PartialEq)]
pub enum EndCondition {
    /// the third derivative is continuous at the second (last but one) waypoint
    NotAKnot,
    /// q' at the end (one value per joint): `clamped` is all zeros
    FirstDerivative(Vec<f64>),
    /// q'' at the end (one value per joint): `natural` is all zeros
    SecondDerivative(Vec<f64>),
}

/// the boundary conditions of the spline
#[derive(Clone, Debug, PartialEq)]
pub enum Boundary {
    /// a condition at each end
    Ends(EndCondition, EndCondition),
    /// q, q' and q'' equal at both ends (the first and last waypoints must be equal)
    Periodic,
}

/// a tridiagonal matrix factored by Gaussian elimination with partial pivoting (LAPACK's
/// `dgttrf` / `dgtts2`): `dl`, `d`, `du` its sub-, main and super-diagonals, `du2` the fill-in
struct Tridiagonal {
    dl: Vec<f64>,
    d: Vec<f64>,
    du: Vec<f64>,
    du2: Vec<f64>,
    swap: Vec<bool>,
}

impl Tridiagonal {
    /// factor in place; Err when singular
    fn factor(mut dl: Vec<f64>, mut d: Vec<f64>, mut du: Vec<f64>) -> Result<Tridiagonal> {
        let n = d.len();
        let mut du2 = vec![0.0; n.saturating_sub(2)];
        let mut swap = vec![false; n];
        for i in 0..n - 1 {
            if d[i].abs() >= dl[i].abs() {
                // no row interchange: eliminate dl[i]
                if d[i] != 0.0 {
                    let f = dl[i] / d[i];
                    dl[i] = f;
                    d[i + 1] -= f * du[i];
                }
            } else {
                // interchange rows i and i + 1, then eliminate
                let f = d[i] / dl[i];
                d[i] = dl[i];
                dl[i] = f;
                let t = du[i];
                du[i] = d[i + 1];
                d[i + 1] = t - f * d[i + 1];
                if i + 2 < n {
                    du2[i] = du[i + 1];
                    du[i + 1] = -f * du[i + 1];
                }
                swap[i] = true;
            }
        }
        if d.iter().any(|&v| v == 0.0 || !v.is_finite()) {
            return Err(Error::OutOfRange { what: "spline".into(), detail: "the spline's system is singular (check the path parameters s)".into() });
        }
        Ok(Tridiagonal { dl, d, du, du2, swap })
    }

    /// solve A x = b in place
    fn solve(&self, b: &mut [f64]) {
        let n = self.d.len();
        // L y = P b
        for i in 0..n - 1 {
            let (bi, bn) = if self.swap[i] { (b[i + 1], b[i]) } else { (b[i], b[i + 1]) };
            b[i] = bi;
            b[i + 1] = bn - self.dl[i] * bi;
        }
        // U x = y
        b[n - 1] /= self.d[n - 1];
        if n > 1 {
            b[n - 2] = (b[n - 2] - self.du[n - 2] * b[n - 1]) / self.d[n - 2];
        }
        for i in (0..n.saturating_sub(2)).rev() {
            b[i] = (b[i] - self.du[i] * b[i + 1] - self.du2[i] * b[i + 2]) / self.d[i];
        }
    }
}

/// the slopes of one end row (diagonal, off-diagonal, right-hand side) for joint j
#[allow(clippy::too_many_arguments)]
fn end_row(c: &EndCondition, j: usize, dx0: f64, dx1: f64, d: f64, dy0: f64, m0: f64, m1: f64, start: bool) -> (f64, f64, f64) {
    match c {
        // start: dx1 s0 + (x2 - x0) s1 = ((dx0 + 2 d) dx1 m0 + dx0^2 m1) / d (dx0 the end step)
        EndCondition::NotAKnot => (dx1, d, ((dx0 + 2.0 * d) * dx1 * m0 + dx0 * dx0 * m1) / d),
        EndCondition::FirstDerivative(v) => (1.0, 0.0, v[j]),
        // start: 2 dx0 s0 + dx0 s1 = 3 (y1 - y0) - q''0 dx0^2 / 2 (the end: + q''N dx^2 / 2)
        EndCondition::SecondDerivative(v) => {
            let sign = if start { -1.0 } else { 1.0 };
            (2.0 * dx0, dx0, sign * 0.5 * v[j] * dx0 * dx0 + 3.0 * dy0)
        }
    }
}

/// the spline's slopes at the waypoints, (m, n) row-major, for the general case (m >= 3 or
/// derivative ends)
fn slopes_general(x: &[f64], y: &[f64], n: usize, c0: &EndCondition, c1: &EndCondition, dx: &[f64], m: &[f64]) -> Result<Vec<f64>> {
    let np = x.len();
    let k = np - 1;
    let (mut dl, mut dd, mut du) = (vec![0.0; np - 1], vec![0.0; np], vec![0.0; np - 1]);
    for i in 1..k {
        dd[i] = 2.0 * (dx[i - 1] + dx[i]);
        du[i] = dx[i - 1];
        dl[i - 1] = dx[i];
    }
    // the end rows depend on the joint only through their right-hand side
    let (d_start, d_end) = if np >= 3 { (x[2] - x[0], x[k] - x[k - 2]) } else { (0.0, 0.0) };
    let dx1 = if k >= 2 { dx[1] } else { 0.0 };
    let dxm = if k >= 2 { dx[k - 2] } else { 0.0 };
    (dd[0], du[0], _) = end_row(c0, 0, dx[0], dx1, d_start, 0.0, 0.0, 0.0, true);
    (dd[k], dl[k - 1], _) = end_row(c1, 0, dx[k - 1], dxm, d_end, 0.0, 0.0, 0.0, false);
    let lu = Tridiagonal::factor(dl, dd, du)?;
    let mut s = vec![0.0; np * n];
    let mut b = vec![0.0; np];
    for j in 0..n {
        let mj = |i: usize| m[i * n + j];
        for i in 1..k {
            b[i] = 3.0 * (dx[i] * mj(i - 1) + dx[i - 1] * mj(i));
        }
        let (m_1, m_k2) = if k >= 2 { (mj(1), mj(k - 2)) } else { (0.0, 0.0) };
        b[0] = end_row(c0, j, dx[0], dx1, d_start, y[n + j] - y[j], mj(0), m_1, true).2;
        // the end row mirrored: the end step first, the chord slopes swapped
        b[k] = end_row(c1, j, dx[k - 1], dxm, d_end, y[k * n + j] - y[(k - 1) * n + j], mj(k - 1), m_k2, false).2;
        lu.solve(&mut b);
        (0..np).for_each(|i| s[i * n + j] = b[i]);
    }
    Ok(s)
}

/// the slopes of a periodic spline (m >= 4): the cyclic system reduced to two tridiagonal
/// solves of size m - 2 (Sherman–Morrison by the last unknown, scipy's scheme)
fn slopes_periodic(np: usize, n: usize, dx: &[f64], m: &[f64]) -> Result<Vec<f64>> {
    let k = np - 1; // unknowns s_0..s_{k-1}, s_k = s_0
    let r = k - 1; // the condensed size
    let (mut dl, mut dd, mut du) = (vec![0.0; r - 1], vec![0.0; r], vec![0.0; r - 1]);
    dd[0] = 2.0 * (dx[k - 1] + dx[0]);
    if r > 1 {
        du[0] = dx[k - 1];
    }
    for i in 1..r {
        dd[i] = 2.0 * (dx[i - 1] + dx[i]);
        dl[i - 1] = dx[i];
        if i + 1 < r {
            du[i] = dx[i - 1];
        }
    }
    let lu = Tridiagonal::factor(dl, dd, du)?;
    let mut s2 = vec![0.0; r];
    s2[0] = -dx[0];
    s2[r - 1] -= dx[k - 3];
    lu.solve(&mut s2);
    let mut s = vec![0.0; np * n];
    let mut b = vec![0.0; r];
    for j in 0..n {
        let mj = |i: usize| m[i * n + j];
        b[0] = 3.0 * (dx[0] * mj(k - 1) + dx[k - 1] * mj(0));
        for i in 1..r {
            b[i] = 3.0 * (dx[i] * mj(i - 1) + dx[i - 1] * mj(i));
        }
        let b_last = 3.0 * (dx[k - 1] * mj(k - 2) + dx[k - 2] * mj(k - 1));
        lu.solve(&mut b);
        let last = (b_last - dx[k - 2] * b[0] - dx[k - 1] * b[r - 1]) / (2.0 * (dx[k - 1] + dx[k - 2]) + dx[k - 2] * s2[0] + dx[k - 1] * s2[r - 1]);
        for i in 0..r {
            s[i * n + j] = b[i] + last * s2[i];
        }
        s[r * n + j] = last;
        s[k * n + j] = s[j];
    }
    Ok(s)
}

/// The C2 cubic spline through `y` ((m, n) row-major, m >= 2) at the increasing path parameters
/// `x` (m,), as a [`CubicPath`]: the spline of scipy's `CubicSpline(x, y, bc_type=...)`.
///
/// ```
/// use robodyn::motion::spline::{cubic_spline, Boundary, EndCondition::NotAKnot};
/// // four points on q = s^3 (a cubic: not-a-knot reproduces it exactly)
/// let x = [0.0, 1.0, 2.0, 3.0];
/// let y: Vec<f64> = x.iter().map(|s| s * s * s).collect();
/// let p = cubic_spline(&x, &y, 1, &Boundary::Ends(NotAKnot, NotAKnot)).unwrap();
/// let (mut q, mut dq, mut ddq) = ([0.0], [0.0], [0.0]);
/// p.eval(1.5, &mut q, &mut dq, &mut ddq);
/// assert!((q[0] - 3.375).abs() < 1e-12 && (dq[0] - 6.75).abs() < 1e-12 && (ddq[0] - 9.0).abs() < 1e-12);
/// ```
pub fn cubic_spline(x: &[f64], y: &[f64], n: usize, bc: &Boundary) -> Result<CubicPath> {
    let np = x.len();
    if np < 2 || n == 0 || y.len() != np * n {
        return Err(Error::Dimension { what: "spline waypoints".into(), expected: format!("(m, n) with m >= 2 points, n >= 1 joints and one s per point ({np})"), got: format!("{} values", y.len()) });
    }
    check_finite("spline path parameters s", x)?;
    check_finite("spline waypoints", y)?;
    if let Some(i) = (0..np - 1).find(|&i| x[i + 1] <= x[i]) {
        return Err(Error::OutOfRange { what: "spline path parameters s".into(), detail: format!("expected increasing values, got s{} = {} after s{} = {}", i + 2, x[i + 1], i + 1, x[i]) });
    }
    let k = np - 1;
    let dx: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    let m: Vec<f64> = (0..k * n).map(|r| (y[r + n] - y[r]) / dx[r / n]).collect();
    let slopes = match bc {
        Boundary::Periodic => {
            if let Some(j) = (0..n).find(|&j| (y[k * n + j] - y[j]).abs() > 1e-15 + 1e-15 * y[j].abs()) {
                return Err(Error::OutOfRange { what: "spline bc_type 'periodic'".into(), detail: format!("the first and last waypoints must be equal, got q{} = {} and {}", j + 1, y[j], y[k * n + j]) });
            }
            match np {
                // a constant
                2 => vec![0.0; np * n],
                // one slope for all three points: sum(m_k / dx_k) / sum(1 / dx_k)
                3 => (0..np * n).map(|r| (m[r % n] / dx[0] + m[n + r % n] / dx[1]) / (1.0 / dx[0] + 1.0 / dx[1])).collect(),
                _ => slopes_periodic(np, n, &dx, &m)?,
            }
        }
        Boundary::Ends(c0, c1) => {
            for c in [c0, c1] {
                if let EndCondition::FirstDerivative(v) | EndCondition::SecondDerivative(v) = c {
                    crate::error::check_vector("spline end derivative", v, n)?;
                }
            }
            let chord = || EndCondition::FirstDerivative((0..n).map(|j| m[j]).collect());
            match (c0, c1) {
                // two points: not-a-knot is the straight line (scipy's convention)
                (_, _) if np == 2 => {
                    let f = |c: &EndCondition| if *c == EndCondition::NotAKnot { chord() } else { c.clone() };
                    slopes_general(x, y, n, &f(c0), &f(c1), &dx, &m)?
                }
                // three points, not-a-knot at both ends: the parabola through them
                (EndCondition::NotAKnot, EndCondition::NotAKnot) if np == 3 => slopes_parabola(n, &dx, &m)?,
                _ => slopes_general(x, y, n, c0, c1, &dx, &m)?,
            }
        }
    };
    Ok(hermite(x, y, n, &dx, &m, &slopes))
}

/// the parabola through three points: s0 + s1 = 2 m0, dx1 s0 + 2 (dx0 + dx1) s1 + dx0 s2 =
/// 3 (dx0 m1 + dx1 m0), s1 + s2 = 2 m1
fn slopes_parabola(n: usize, dx: &[f64], m: &[f64]) -> Result<Vec<f64>> {
    let lu = Tridiagonal::factor(vec![dx[1], 1.0], vec![1.0, 2.0 * (dx[0] + dx[1]), 1.0], vec![1.0, dx[0]])?;
    let mut s = vec![0.0; 3 * n];
    for j in 0..n {
        let mut b = [2.0 * m[j], 3.0 * (dx[0] * m[n + j] + dx[1] * m[j]), 2.0 * m[n + j]];
        lu.solve(&mut b);
        (0..3).for_each(|i| s[i * n + j] = b[i]);
    }
    Ok(s)
}

/// the cubic Hermite pieces of values y, slopes s: with t = (s_k + s_{k+1} - 2 m_k) / dx_k,
/// q = y_k + s_k h + ((m_k - s_k) / dx_k - t) h^2 + t / dx_k h^3
fn hermite(x: &[f64], y: &[f64], n: usize, dx: &[f64], m: &[f64], s: &[f64]) -> CubicPath {
    let k = x.len() - 1;
    let mut coef = vec![0.0; k * n * 4];
    for seg in 0..k {
        for j in 0..n {
            let r = seg * n + j;
            let t = (s[r] + s[r + n] - 2.0 * m[r]) / dx[seg];
            coef[r * 4..r * 4 + 4].copy_from_slice(&[y[r], s[r], (m[r] - s[r]) / dx[seg] - t, t / dx[seg]]);
        }
    }
    CubicPath { breaks: x.to_vec(), coef, n }
}
