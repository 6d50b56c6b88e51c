//! Sampled signals on a uniform time grid t_k = k h, k = 0..rows-1, held at their last sample
//! after the end. A `Reference` carries q_d, qd_d, qdd_d: q_d is interpolated by cubic Hermite
//! with qd_d as its slope, qd_d by cubic Hermite with qdd_d, qdd_d linearly, so a reference
//! sampled at the integrator's stage times is read back exactly.
use crate::error::{check_finite, Error, Result};

/// where t falls on the grid: sample i and the fraction s in [0, 1) towards sample i + 1
#[inline]
fn locate(h: f64, rows: usize, t: f64) -> (usize, f64) {
    if rows <= 1 || t <= 0.0 {
        return (0, 0.0);
    }
    let u = t / h;
    // floor(u) by truncation (u > 0), without a libm call
    let i = u as usize;
    let f = u - i as f64;
    // on a sample (to rounding): read it exactly
    let tol = 1e-9 * u.max(1.0);
    if f < tol || 1.0 - f < tol {
        return ((i + usize::from(f >= tol)).min(rows - 1), 0.0);
    }
    if i >= rows - 1 {
        return (rows - 1, 0.0);
    }
    (i, f)
}

fn check_grid(what: &str, h: f64, rows: usize, n: usize, lens: &[usize]) -> Result<()> {
    if rows == 0 {
        return Err(Error::Dimension { what: what.into(), expected: "at least one sample".into(), got: "none".into() });
    }
    if rows > 1 && !(h > 0.0 && h.is_finite()) {
        return Err(Error::OutOfRange { what: what.into(), detail: format!("sample period must be > 0, got {h}") });
    }
    for &l in lens {
        if l != rows * n {
            return Err(Error::Dimension { what: what.into(), expected: format!("{rows} x {n} values"), got: format!("{l} values") });
        }
    }
    Ok(())
}

/// a vector signal (rows x n, row-major), linearly interpolated
#[derive(Clone, Debug)]
pub struct Signal {
    pub h: f64,
    pub rows: usize,
    pub n: usize,
    pub v: Vec<f64>,
}

impl Signal {
    pub fn new(what: &str, h: f64, n: usize, v: Vec<f64>) -> Result<Signal> {
        let rows = if n == 0 { 0 } else { v.len() / n };
        check_grid(what, h, rows, n, &[v.len()])?;
        check_finite(what, &v)?;
        Ok(Signal { h, rows, n, v })
    }

    /// a constant signal
    pub fn constant(x: &[f64]) -> Signal {
        Signal { h: 1.0, rows: 1, n: x.len(), v: x.to_vec() }
    }

    /// x(t) into `out`
    #[inline]
    pub fn eval(&self, t: f64, out: &mut [f64]) {
        let n = self.n;
        let (i, s) = locate(self.h, self.rows, t);
        let a = &self.v[i * n..(i + 1) * n];
        if s == 0.0 {
            out[..n].copy_from_slice(a);
            return;
        }
        let b = &self.v[(i + 1) * n..(i + 2) * n];
        for k in 0..n {
            out[k] = a[k] + s * (b[k] - a[k]);
        }
    }
}

/// a joint-space reference q_d, qd_d, qdd_d (rows x n each)
#[derive(Clone, Debug)]
pub struct Reference {
    pub h: f64,
    pub rows: usize,
    pub n: usize,
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    pub qdd: Vec<f64>,
}

/// cubic Hermite between (x0, m0) and (x1, m1) over an interval h, at fraction s
#[inline(always)]
fn hermite(x0: f64, m0: f64, x1: f64, m1: f64, h: f64, s: f64) -> f64 {
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * x0 + (s3 - 2.0 * s2 + s) * h * m0 + (-2.0 * s3 + 3.0 * s2) * x1 + (s3 - s2) * h * m1
}

impl Reference {
    pub fn new(h: f64, n: usize, q: Vec<f64>, qd: Vec<f64>, qdd: Vec<f64>) -> Result<Reference> {
        let rows = if n == 0 { 0 } else { q.len() / n };
        check_grid("reference", h, rows, n, &[q.len(), qd.len(), qdd.len()])?;
        check_finite("reference q", &q)?;
        check_finite("reference qd", &qd)?;
        check_finite("reference qdd", &qdd)?;
        Ok(Reference { h, rows, n, q, qd, qdd })
    }

    /// a constant set-point q_d (qd_d = qdd_d = 0)
    pub fn setpoint(q: &[f64]) -> Reference {
        let n = q.len();
        Reference { h: 1.0, rows: 1, n, q: q.to_vec(), qd: vec![0.0; n], qdd: vec![0.0; n] }
    }

    /// q_d(t), qd_d(t), qdd_d(t)
    #[inline]
    pub fn eval(&self, t: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let n = self.n;
        let (i, s) = locate(self.h, self.rows, t);
        if s == 0.0 {
            let r0 = i * n;
            q[..n].copy_from_slice(&self.q[r0..r0 + n]);
            qd[..n].copy_from_slice(&self.qd[r0..r0 + n]);
            qdd[..n].copy_from_slice(&self.qdd[r0..r0 + n]);
            return;
        }
        self.between(i, s, q, qd, qdd);
    }

    /// q_d(t), qd_d(t), qdd_d(t): the rows themselves when t is on the grid (no copy), else
    /// interpolated into `q`, `qd`, `qdd`
    #[inline]
    pub fn at<'a>(&'a self, t: f64, q: &'a mut [f64], qd: &'a mut [f64], qdd: &'a mut [f64]) -> (&'a [f64], &'a [f64], &'a [f64]) {
        let n = self.n;
        let (i, s) = locate(self.h, self.rows, t);
        if s == 0.0 {
            let r0 = i * n;
            return (&self.q[r0..r0 + n], &self.qd[r0..r0 + n], &self.qdd[r0..r0 + n]);
        }
        self.between(i, s, q, qd, qdd);
        (&q[..n], &qd[..n], &qdd[..n])
    }

    /// the interpolation at fraction s between samples i and i + 1
    fn between(&self, i: usize, s: f64, q: &mut [f64], qd: &mut [f64], qdd: &mut [f64]) {
        let n = self.n;
        let (r0, r1) = (i * n, (i + 1) * n);
        for k in 0..n {
            q[k] = hermite(self.q[r0 + k], self.qd[r0 + k], self.q[r1 + k], self.qd[r1 + k], self.h, s);
            qd[k] = hermite(self.qd[r0 + k], self.qdd[r0 + k], self.qd[r1 + k], self.qdd[r1 + k], self.h, s);
            qdd[k] = self.qdd[r0 + k] + s * (self.qdd[r1 + k] - self.qdd[r0 + k]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn hermite_is_exact_on_cubics_and_samples() {
        // q = t^3 sampled at h = 0.5: Hermite with the exact slope reproduces it between samples
        let h = 0.5;
        let ts: Vec<f64> = (0..5).map(|k| k as f64 * h).collect();
        let q: Vec<f64> = ts.iter().map(|t| t * t * t).collect();
        let qd: Vec<f64> = ts.iter().map(|t| 3.0 * t * t).collect();
        let qdd: Vec<f64> = ts.iter().map(|t| 6.0 * t).collect();
        let r = Reference::new(h, 1, q, qd, qdd).unwrap();
        let (mut a, mut b, mut c) = ([0.0], [0.0], [0.0]);
        r.eval(0.8, &mut a, &mut b, &mut c);
        assert!((a[0] - 0.512).abs() < 1e-12 && (b[0] - 1.92).abs() < 1e-12 && (c[0] - 4.8).abs() < 1e-12);
        r.eval(1.5, &mut a, &mut b, &mut c);
        assert_eq!(a[0], 3.375);
        r.eval(9.0, &mut a, &mut b, &mut c);
        assert_eq!(a[0], 8.0);
        assert!(Reference::new(0.5, 2, vec![0.0; 3], vec![0.0; 3], vec![0.0; 3]).is_err());
    }
}
