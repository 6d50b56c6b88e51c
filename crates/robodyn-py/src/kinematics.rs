//! Kinematics methods of `Model`: fk, fk_all, jacobian, jacobian_analytic, jacobian_dot_qd,
//! joint_axes_world. Arguments, outputs and batches go through `convert.rs`.
use crate::convert::{self, as_array, fast_q, reused_raw, run, same_rows};
use crate::errors::{err, guarded};
use crate::{ModelRef, PyModel};
use pyo3::prelude::*;
use robodyn::kinematics::fk_batch;
use robodyn::kinematics::fk::{forward_kinematics, link_frame, tool_pose};
use robodyn::kinematics::jacobian::{compute_jacobian_analytic, jacobian_dot_qd, jacobian_row_major, Frame, Rep};

/// batched tool poses of at least this many bytes (8 MB: 62,500 poses) are written by streaming
/// stores (`fk_batch::Stores`); smaller ones stay in the cache for the caller to read
const STREAM_BYTES: usize = 8 << 20;

#[pymethods]
impl PyModel {
    /// Tool pose: fk(q) -> (4, 4) homogeneous transform, or (N, 4, 4) for q of shape (N, n).
    ///
    /// ``out``: an optional C-ordered float64 array of the result's shape to write into (and return),
    /// which saves allocating (and page-faulting) a new array on every call in a loop.
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> r = rd.models.planar2r()
    /// >>> r.fk([0.0, 0.0])[:3, 3]
    /// array([2., 0., 0.])
    /// >>> buf = np.empty((3, 4, 4)); _ = r.fk(np.zeros((3, 2)), out=buf); buf[2, 0, 3]
    /// np.float64(2.0)
    #[pyo3(signature = (q, out=None))]
    fn fk<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        guarded("fk", || {
            let mut lease = self.lease()?;
            if out.is_none() {
                let (model, data) = lease.split();
                if let Some(qs) = fast_q(q, model, self.enforce()) {
                    let (arr, o) = reused_raw(py, &[4, 4])?;
                    tool_pose(model, data, qs).write_row_major(o);
                    return Ok(arr);
                }
            }
            let model = lease.model().clone();
            drop(lease);
            let aq = as_array(q, "q")?;
            let qi = convert::joint_shape(&aq, "q", &model)?;
            if let (Some(rows), true) = (qi.rows, model.is_chain) {
                // serial chain: SIMD lanes across configurations, rayon across chunks, each chunk
                // checked as it is read; angles too large for the lane sin/cos row by row
                let (arr, o) = convert::output(py, out, qi.rows, &[4, 4], &[Some(&qi)])?;
                let chunk = convert::chunk_rows(rows, 1024, 8192, 4);
                // an output larger than the cache goes to memory by streaming stores
                let stores = if rows * 16 * 8 >= STREAM_BYTES { fk_batch::Stores::Streaming } else { fk_batch::Stores::Cached };
                let slow = |m: &ModelRef, qb: &[f64], ob: &mut [f64]| {
                    let mut data = m.data();
                    for (qk, ok) in qb.chunks_exact(m.nv()).zip(ob.chunks_exact_mut(16)) {
                        tool_pose(m, &mut data, qk).write_row_major(ok);
                    }
                };
                convert::par_checked(py, &model, "q", &qi, self.enforce(), o, 16, chunk, |m, qb, ob| fk_batch::fk_chain_rows(m, qb, ob, stores), slow)?;
                return Ok(arr);
            }
            convert::check_joint_values("q", &qi, &model, self.enforce())?;
            run(py, &model, qi.rows, &[4, 4], out, &[Some(&qi)], |m, d, k, o| {
                tool_pose(m, d, qi.row(k)).write_row_major(o);
                Ok(())
            })
        })
    }

    /// Every frame: fk_all(q) -> (n+1, 4, 4): the base frame first, then link frame 1..n
    /// (DH frames for DH robots, the child-link frames for URDF robots); (N, n+1, 4, 4) for a batch.
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> T = rd.models.planar2r().fk_all([0.0, 0.0])
    /// >>> T.shape, T[2, 0, 3]
    /// ((3, 4, 4), np.float64(2.0))
    #[pyo3(signature = (q, out=None))]
    fn fk_all<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        guarded("fk_all", || {
            let model = self.model()?;
            let aq = as_array(q, "q")?;
            let qi = self.q_rows(&aq, "q", &model)?;
            let n = model.nv();
            run(py, &model, qi.rows, &[n + 1, 4, 4], out, &[Some(&qi)], |m, d, k, o| {
                forward_kinematics(m, d, qi.row(k));
                m.base.write_row_major(&mut o[0..16]);
                for (i, oi) in o[16..].chunks_mut(16).enumerate() {
                    link_frame(m, d, i).write_row_major(oi);
                }
                Ok(())
            })
        })
    }

    /// Geometric Jacobian of the tool, rows [v; omega]: jacobian(q, frame="base") -> (6, n);
    /// frame="tool" expresses both parts in the tool frame. (N, 6, n) for a batch.
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> J = rd.models.planar2r().jacobian([0.0, 0.0])  # an arm in the x-z plane, axes along -y
    /// >>> np.round(J[2], 12), np.round(J[4], 12)  # dz/dq and the y rates: [2, 1] m/rad, [-1, -1]
    /// (array([2., 1.]), array([-1., -1.]))
    #[pyo3(signature = (q, frame = "base", out=None))]
    fn jacobian<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, frame: &str, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        guarded("jacobian", || {
            let frame = Frame::parse(frame).map_err(err)?;
            let mut lease = self.lease()?;
            let n = lease.model().nv();
            if out.is_none() {
                let (model, data) = lease.split();
                if let Some(qs) = fast_q(q, model, self.enforce()) {
                    let (arr, o) = reused_raw(py, &[6, n])?;
                    jacobian_row_major(model, data, qs, frame, o);
                    return Ok(arr);
                }
            }
            let model = lease.model().clone();
            drop(lease);
            let aq = as_array(q, "q")?;
            let qi = self.q_rows(&aq, "q", &model)?;
            run(py, &model, qi.rows, &[6, n], out, &[Some(&qi)], |m, d, k, o| {
                jacobian_row_major(m, d, qi.row(k), frame, o);
                Ok(())
            })
        })
    }

    /// Analytical Jacobian [p_dot; phi_dot] = J_a(q) qd with phi the tool orientation as
    /// roll-pitch-yaw (rep="rpy") or ZYZ Euler angles (rep="zyz"): (6, n) or (N, 6, n). A
    /// `robodyn.SingularError` at a representation singularity (pitch = +-90 deg, or theta = 0 / pi).
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> np.round(rd.models.planar2r().jacobian_analytic([0.0, 0.0])[4], 12)  # pitch rate
    /// array([-1., -1.])
    #[pyo3(signature = (q, rep = "rpy", out=None))]
    fn jacobian_analytic<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, rep: &str, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        guarded("jacobian_analytic", || {
            let rep = Rep::parse(rep).map_err(err)?;
            let model = self.model()?;
            let aq = as_array(q, "q")?;
            let qi = self.q_rows(&aq, "q", &model)?;
            run(py, &model, qi.rows, &[6, model.nv()], out, &[Some(&qi)], |m, d, k, o| {
                compute_jacobian_analytic(m, d, qi.row(k), rep)?;
                convert::write_row_major(&d.jac, o);
                Ok(())
            })
        })
    }

    /// Bias acceleration of the tool J_dot(q, qd) qd -> (6,) or (N, 6), [a; alpha] in the base
    /// frame: the tool acceleration when qdd = 0 (used by resolved-acceleration control).
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> np.round(rd.models.planar2r().jacobian_dot_qd([0.0, 0.0], [1.0, 0.0]), 12)[:2]  # -2 qd1^2 x
    /// array([-2.,  0.])
    #[pyo3(signature = (q, qd, out=None))]
    fn jacobian_dot_qd<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("jacobian_dot_qd", || {
            let model = self.model()?;
            let (aq, aqd) = (as_array(q, "q")?, as_array(qd, "qd")?);
            let (qi, qdi) = (self.q_rows(&aq, "q", &model)?, convert::joint_rows(&aqd, "qd", &model)?);
            let rows = same_rows(&["q", "qd"], &[&qi, &qdi])?;
            run(py, &model, rows, &[6], out, &[Some(&qi), Some(&qdi)], |m, d, k, o| {
                o.copy_from_slice(&jacobian_dot_qd(m, d, qi.row(k), qdi.row(k)));
                Ok(())
            })
        })
    }

    /// Joint axes in the world frame: (n, 2, 3), for each joint [a point on its axis, unit
    /// direction]; (N, n, 2, 3) for a batch.
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> np.round(rd.models.planar2r().joint_axes_world([0.0, 0.0])[1], 12) + 0.0  # q2: at x = 1, along -y
    /// array([[ 1.,  0.,  0.],
    ///        [ 0., -1.,  0.]])
    #[pyo3(signature = (q, out=None))]
    fn joint_axes_world<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        guarded("joint_axes_world", || {
            let model = self.model()?;
            let aq = as_array(q, "q")?;
            let qi = self.q_rows(&aq, "q", &model)?;
            run(py, &model, qi.rows, &[model.nv(), 2, 3], out, &[Some(&qi)], |m, d, k, o| {
                forward_kinematics(m, d, qi.row(k));
                for ((j, x), oi) in m.joints.iter().zip(&d.kinematics.o_mi).zip(o.chunks_mut(6)) {
                    oi[..3].copy_from_slice(x.p.as_slice());
                    oi[3..].copy_from_slice((x.r * j.axis).as_slice());
                }
                Ok(())
            })
        })
    }
}

