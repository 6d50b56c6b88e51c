//! Dynamics methods of `Model`: inverse_dynamics, forward_dynamics, mass_matrix,
//! mass_matrix_inverse, gravity_torques, bias_torques, coriolis_matrix, mass_matrix_dot,
//! kinetic_energy, potential_energy.
//!
//! One configuration (n,) takes a fast path (the arrays are read in place, the answer is written
//! into a fresh uninitialised array); a batch (N, n) runs in parallel with the GIL released.
//! Arguments, outputs and batches go through `convert.rs`.
use crate::convert::{self, as_array, chunk_rows, fast_q, fast_vec, output, reused_raw, run, same_rows, Rows};
use crate::errors::err;
use crate::{ModelRef, PyModel};
use pyo3::prelude::*;
use rayon::prelude::*;
use robodyn::dynamics::coriolis::{coriolis_matrix, mass_matrix_dot};
use robodyn::dynamics::energy::{kinetic_energy, potential_energy};
use robodyn::dynamics::minv::mass_matrix_inverse;
use robodyn::dynamics::rnea::{bias_torques, gravity_torques, inverse_dynamics};
use robodyn::dynamics::options::DynOptions;
use robodyn::{Data, Model};

/// gravity argument: None -> the model's gravity, else 3 finite values (base/world frame)
fn gravity_arg(model: &Model, g: Option<&Bound<'_, PyAny>>) -> PyResult<robodyn::math::Vec3> {
    convert::vec3_arg(g, "gravity", model.gravity, "a base-frame vector in m/s^2")
}

/// the tool wrench (6,) or (N, 6) matching the batch of q; None or Python None -> None
fn read_wrench<'a>(arr: Option<&'a numpy::PyReadonlyArrayDyn<'_, f64>>, q_rows: Option<usize>) -> PyResult<Option<Rows<'a>>> {
    arr.map(|a| convert::fixed_rows(a, "f_tool", 6, q_rows, "[force; moment] in the base frame")).transpose()
}

/// the wrench of row k as the core takes it
#[inline]
fn wrench_row(w: &Option<Rows<'_>>, k: usize) -> Option<[f64; 6]> {
    w.as_ref().map(|w| {
        let r = w.row(k);
        [r[0], r[1], r[2], r[3], r[4], r[5]]
    })
}

/// batched inverse dynamics without a tool wrench (`rnea_batch::inverse_dynamics_batch`: the
/// chain kernel or four states per lane RNEA), in parallel with the GIL released; a small batch
/// runs on this thread (waking the pool would cost more than the work); `vel` / `acc` false:
/// qd / qdd are zero
#[allow(clippy::too_many_arguments)]
fn rnea_batch(py: Python<'_>, model: &ModelRef, rows: usize, q: &Rows<'_>, qd: &Rows<'_>, qdd: &Rows<'_>, opts: &DynOptions, vel: bool, acc: bool, out: &mut [f64]) -> PyResult<()> {
    use robodyn::dynamics::rnea_batch::{inverse_dynamics_batch, States};
    let n = model.nv();
    let block = |data: &mut Data, r0: usize, o: &mut [f64]| {
        let m = o.len() / n;
        let x = States { q: q.rows_from(r0, m).0, qd: vel.then(|| qd.rows_from(r0, m)), qdd: acc.then(|| qdd.rows_from(r0, m)) };
        inverse_dynamics_batch(model, data, x, opts, o);
    };
    // rows one thread does before the pool pays off, and rows per parallel chunk (the chain
    // kernel is about 4x cheaper a row)
    let (small, chunk) = match model.rz_chain() {
        Some(_) => (1024, chunk_rows(rows, 64, 8192, 8)),
        None => (64, chunk_rows(rows, 16, 4096, 4)),
    };
    if rows <= small {
        block(&mut model.data(), 0, out);
        return Ok(());
    }
    convert::interruptible(py, |stop| out.par_chunks_mut(n * chunk).enumerate().for_each_init(|| model.data(), |data, (c, o)| if !convert::stopped(stop) { block(data, c * chunk, o) }))
        .inspect_err(|_| convert::spoil(out))
}

/// an (n, n) matrix function of (q, qd) for one state or a batch: `f(model, data, q, qd, out)`
fn q_qd_square<'py, F>(m: &PyModel, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, out: Option<Bound<'py, PyAny>>, f: F) -> PyResult<Bound<'py, PyAny>>
where
    F: Fn(&Model, &mut Data, &[f64], &[f64], &mut [f64]) + Sync,
{
    let model = m.model()?;
    let n = model.nv();
    let (aq, aqd) = (as_array(q, "q")?, as_array(qd, "qd")?);
    let (qi, qdi) = (m.q_rows(&aq, "q", &model)?, convert::joint_rows(&aqd, "qd", &model)?);
    let rows = same_rows(&["q", "qd"], &[&qi, &qdi])?;
    run(py, &model, rows, &[n, n], out, &[Some(&qi), Some(&qdi)], |m, d, k, o| {
        f(m, d, qi.row(k), qdi.row(k), o);
        Ok(())
    })
}

/// the three joint-space inputs of inverse / forward dynamics, checked and of one batch size
fn three<'a>(m: &PyModel, model: &Model, arrs: [&'a numpy::PyReadonlyArrayDyn<'_, f64>; 3], names: [&str; 3]) -> PyResult<(Rows<'a>, Rows<'a>, Rows<'a>, Option<usize>)> {
    let a = m.q_rows(arrs[0], names[0], model)?;
    let b = convert::joint_rows(arrs[1], names[1], model)?;
    let c = convert::joint_rows(arrs[2], names[2], model)?;
    let rows = same_rows(&names, &[&a, &b, &c])?;
    Ok((a, b, c, rows))
}

#[pymethods]
impl PyModel {
    /// Inverse dynamics (recursive Newton–Euler): joint torques for q, qd, qdd.
    ///
    /// ``tau = M(q) qdd + C(q, qd) qd + g(q) + F_v qd + F_c sign(qd) + offset + J(q)^T f_tool``
    /// with the armature ``Jm G^2`` on the diagonal of M. ``gravity`` (3,) is the gravity
    /// acceleration in the base (world) frame, default ``robot.gravity`` = (0, 0, -9.81).
    /// ``f_tool`` (6,) or (N, 6) is the wrench [force; moment about the tool point] that the robot
    /// exerts ON the environment, in the base frame. ``friction=False`` / ``armature=False``
    /// switch those terms off (rigid-body textbook dynamics). q, qd, qdd: (n,) or (N, n).
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> r = rd.models.planar2r()
    /// >>> np.round(r.inverse_dynamics([0.0, 0.0], [0.0, 0.0], [0.0, 0.0]), 4)  # g(q): 2 m g l
    /// array([19.62 ,  4.905])
    #[pyo3(signature = (q, qd, qdd, gravity=None, f_tool=None, friction=true, armature=true, out=None))]
    #[allow(clippy::too_many_arguments)]
    fn inverse_dynamics<'py>(
        &self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, qdd: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>, f_tool: Option<&Bound<'py, PyAny>>, friction: bool, armature: bool, out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("inverse_dynamics", || {
            let mut lease = self.lease()?;
            let n = lease.model().nv();
            let opts = DynOptions { gravity: gravity_arg(lease.model(), gravity)?, friction, armature };
            let f_tool = f_tool.filter(|o| !o.is_none());
            if f_tool.is_none() && out.is_none() {
                let (model, data) = lease.split();
                if let (Some(a), Some(b), Some(c)) = (fast_q(q, model, self.enforce()), fast_vec(qd, n), fast_vec(qdd, n)) {
                    let (arr, o) = reused_raw(py, &[n])?;
                    inverse_dynamics(model, data, a, b, c, &opts, None, o);
                    return Ok(arr);
                }
            }
            let model = lease.model().clone();
            drop(lease);
            let (aq, aqd, aqdd) = (as_array(q, "q")?, as_array(qd, "qd")?, as_array(qdd, "qdd")?);
            let (qi, qdi, qddi, rows) = three(self, &model, [&aq, &aqd, &aqdd], ["q", "qd", "qdd"])?;
            let af = f_tool.map(|o| as_array(o, "f_tool")).transpose()?;
            let wi = read_wrench(af.as_ref(), rows)?;
            if let (Some(r), None) = (rows, &wi) {
                // a batch without tool wrench: several states per SIMD register
                let (arr, o) = output(py, out, rows, &[n], &[Some(&qi), Some(&qdi), Some(&qddi)])?;
                rnea_batch(py, &model, r, &qi, &qdi, &qddi, &opts, true, true, o)?;
                return Ok(arr);
            }
            run(py, &model, rows, &[n], out, &[Some(&qi), Some(&qdi), Some(&qddi), wi.as_ref()], |m, d, k, o| {
                inverse_dynamics(m, d, qi.row(k), qdi.row(k), qddi.row(k), &opts, wrench_row(&wi, k).as_ref(), o);
                Ok(())
            })
        })
    }

    /// Forward dynamics: joint accelerations for torques tau.
    ///
    /// Same model and options as :meth:`inverse_dynamics`, of which it is the inverse:
    /// ``forward_dynamics(q, qd, inverse_dynamics(q, qd, qdd)) == qdd``. q, qd, tau: (n,) or (N, n).
    /// ``method="aba"`` always runs the articulated-body algorithm (Featherstone 2008, Table 7.1);
    /// ``method="auto"`` (default) solves ``M qdd = tau - C qd - g`` by the CRBA and a Cholesky
    /// factorisation on revolute DH chains without a tool wrench (faster for 6-7 joints) and runs the
    /// ABA everywhere else. Both give the same accelerations to round-off. A `robodyn.SingularError`
    /// when a joint moves no inertia.
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> r = rd.models.planar2r()
    /// >>> q, qd = np.array([0.3, -0.5]), np.array([0.1, 0.2])
    /// >>> tau = r.inverse_dynamics(q, qd, [1.0, 2.0])
    /// >>> np.round(r.forward_dynamics(q, qd, tau), 12)
    /// array([1., 2.])
    #[pyo3(signature = (q, qd, tau, gravity=None, f_tool=None, friction=true, armature=true, method="auto", out=None))]
    #[allow(clippy::too_many_arguments)]
    fn forward_dynamics<'py>(
        &self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, tau: &Bound<'py, PyAny>,
        gravity: Option<&Bound<'py, PyAny>>, f_tool: Option<&Bound<'py, PyAny>>, friction: bool, armature: bool, method: &str, out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("forward_dynamics", || {
            // the algorithm: the fastest one, or the articulated-body algorithm itself
            let forward_dynamics = match method {
                "auto" => robodyn::dynamics::aba::forward_dynamics,
                "aba" => robodyn::dynamics::aba::aba,
                _ => return Err(err(robodyn::Error::Unknown { what: "method".into(), got: method.into(), expected: "'auto', 'aba'".into() })),
            };
            let mut lease = self.lease()?;
            let n = lease.model().nv();
            let opts = DynOptions { gravity: gravity_arg(lease.model(), gravity)?, friction, armature };
            let f_tool = f_tool.filter(|o| !o.is_none());
            if f_tool.is_none() && out.is_none() {
                let (model, data) = lease.split();
                if let (Some(a), Some(b), Some(c)) = (fast_q(q, model, self.enforce()), fast_vec(qd, n), fast_vec(tau, n)) {
                    let (arr, o) = reused_raw(py, &[n])?;
                    forward_dynamics(model, data, a, b, c, &opts, None, o).map_err(err)?;
                    return Ok(arr);
                }
            }
            let model = lease.model().clone();
            drop(lease);
            let (aq, aqd, at) = (as_array(q, "q")?, as_array(qd, "qd")?, as_array(tau, "tau")?);
            let (qi, qdi, ti, rows) = three(self, &model, [&aq, &aqd, &at], ["q", "qd", "tau"])?;
            let af = f_tool.map(|o| as_array(o, "f_tool")).transpose()?;
            let wi = read_wrench(af.as_ref(), rows)?;
            run(py, &model, rows, &[n], out, &[Some(&qi), Some(&qdi), Some(&ti), wi.as_ref()], |m, d, k, o| forward_dynamics(m, d, qi.row(k), qdi.row(k), ti.row(k), &opts, wrench_row(&wi, k).as_ref(), o))
        })
    }

    /// Joint-space inertia matrix M(q) (composite-rigid-body algorithm): (n, n), or (N, n, n).
    /// ``armature=True`` adds ``Jm G^2`` on the diagonal.
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> np.round(rd.models.planar2r().mass_matrix([0.0, 0.0]), 4)  # uniform rods, l = m = 1
    /// array([[2.6667, 0.8333],
    ///        [0.8333, 0.3333]])
    #[pyo3(signature = (q, armature=true, out=None))]
    fn mass_matrix<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, armature: bool, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("mass_matrix", || {
            let mut lease = self.lease()?;
            let n = lease.model().nv();
            if out.is_none() {
                let (model, data) = lease.split();
                if let Some(a) = fast_q(q, model, self.enforce()) {
                    let (arr, o) = reused_raw(py, &[n, n])?;
                    robodyn::dynamics::crba::mass_matrix_row_major(model, data, a, armature, o);
                    return Ok(arr);
                }
            }
            let model = lease.model().clone();
            drop(lease);
            let aq = as_array(q, "q")?;
            let qi = self.q_rows(&aq, "q", &model)?;
            run(py, &model, qi.rows, &[n, n], out, &[Some(&qi)], |m, d, k, o| {
                robodyn::dynamics::crba::mass_matrix_row_major(m, d, qi.row(k), armature, o);
                Ok(())
            })
        })
    }

    /// Inverse of the joint-space inertia matrix, M(q)^-1: (n, n) or (N, n, n). A
    /// `robodyn.SingularError` when M is singular (a joint that moves no mass, without armature).
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> r = rd.models.puma560()
    /// >>> bool(np.allclose(r.mass_matrix_inverse(r.qn) @ r.mass_matrix(r.qn), np.eye(6)))
    /// True
    #[pyo3(signature = (q, armature=true, out=None))]
    fn mass_matrix_inverse<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, armature: bool, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("mass_matrix_inverse", || {
            let model = self.model()?;
            let n = model.nv();
            let aq = as_array(q, "q")?;
            let qi = self.q_rows(&aq, "q", &model)?;
            run(py, &model, qi.rows, &[n, n], out, &[Some(&qi)], |m, d, k, o| {
                mass_matrix_inverse(m, d, qi.row(k), armature)?;
                convert::write_row_major(&d.mass_inv, o);
                Ok(())
            })
        })
    }

    /// Gravity torques g(q) = inverse_dynamics(q, 0, 0) without friction: (n,) or (N, n).
    /// ``gravity`` (3,) in the base (world) frame, default ``robot.gravity``.
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> np.round(rd.models.planar2r().gravity_torques([np.pi / 2, 0.0]), 12)  # arm straight up
    /// array([0., 0.])
    #[pyo3(signature = (q, gravity=None, out=None))]
    fn gravity_torques<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, gravity: Option<&Bound<'py, PyAny>>, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("gravity_torques", || {
            let mut lease = self.lease()?;
            let n = lease.model().nv();
            let g = gravity_arg(lease.model(), gravity)?;
            if out.is_none() {
                let (model, data) = lease.split();
                if let Some(a) = fast_q(q, model, self.enforce()) {
                    let (arr, o) = reused_raw(py, &[n])?;
                    gravity_torques(model, data, a, &g, o);
                    return Ok(arr);
                }
            }
            let model = lease.model().clone();
            drop(lease);
            let aq = as_array(q, "q")?;
            let qi = self.q_rows(&aq, "q", &model)?;
            if let Some(r) = qi.rows {
                // a batch: the SIMD RNEA with qd = qdd = 0
                let z = Rows::zeros(n);
                let opts = DynOptions { gravity: g, friction: false, armature: false };
                let (arr, o) = output(py, out, qi.rows, &[n], &[Some(&qi)])?;
                rnea_batch(py, &model, r, &qi, &z, &z, &opts, false, false, o)?;
                return Ok(arr);
            }
            run(py, &model, None, &[n], out, &[Some(&qi)], |m, d, _, o| {
                gravity_torques(m, d, &qi.data, &g, o);
                Ok(())
            })
        })
    }

    /// Bias torques C(q, qd) qd + g(q) (+ friction F_v qd + F_c sign(qd) + offset when
    /// ``friction=True``) = inverse_dynamics(q, qd, 0): (n,) or (N, n).
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> r = rd.models.planar2r()
    /// >>> np.round(r.bias_torques([0.0, 0.5], [1.0, 1.0], gravity=[0, 0, 0]), 4)  # -h (2 qd1 qd2 + qd2^2), h qd1^2
    /// array([-0.7191,  0.2397])
    #[pyo3(signature = (q, qd, gravity=None, friction=true, out=None))]
    fn bias_torques<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, gravity: Option<&Bound<'py, PyAny>>, friction: bool, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("bias_torques", || {
            let model = self.model()?;
            let n = model.nv();
            let opts = DynOptions { gravity: gravity_arg(&model, gravity)?, friction, armature: false };
            let (aq, aqd) = (as_array(q, "q")?, as_array(qd, "qd")?);
            let (qi, qdi) = (self.q_rows(&aq, "q", &model)?, convert::joint_rows(&aqd, "qd", &model)?);
            let rows = same_rows(&["q", "qd"], &[&qi, &qdi])?;
            if let Some(r) = rows {
                // a batch: the SIMD RNEA with qdd = 0
                let z = Rows::zeros(n);
                let (arr, o) = output(py, out, rows, &[n], &[Some(&qi), Some(&qdi)])?;
                rnea_batch(py, &model, r, &qi, &qdi, &z, &opts, true, false, o)?;
                return Ok(arr);
            }
            run(py, &model, rows, &[n], out, &[Some(&qi), Some(&qdi)], |m, d, k, o| {
                bias_torques(m, d, qi.row(k), qdi.row(k), &opts, o);
                Ok(())
            })
        })
    }

    /// Coriolis/centrifugal matrix C(q, qd): (n, n) or (N, n, n). ``C @ qd`` is the vector of
    /// Coriolis and centrifugal torques and ``mass_matrix_dot(q, qd) - 2 C`` is skew-symmetric
    /// (C is the Christoffel-symbol matrix, built as in Echeandia & Wensing 2021).
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> r = rd.models.planar2r()
    /// >>> q, qd = np.array([0.3, 0.7]), np.array([1.0, -2.0])
    /// >>> C = r.coriolis_matrix(q, qd)
    /// >>> bool(np.allclose(C @ qd, r.bias_torques(q, qd, gravity=[0, 0, 0], friction=False)))
    /// True
    #[pyo3(signature = (q, qd, out=None))]
    fn coriolis_matrix<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("coriolis_matrix", || {
            q_qd_square(self, py, q, qd, out, |m, d, q, qd, o| {
                coriolis_matrix(m, d, q, qd);
                convert::write_row_major(&d.coriolis, o);
            })
        })
    }

    /// Time derivative of the mass matrix along qd, dM/dt = C + C^T: (n, n) or (N, n, n).
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> r, q, qd = rd.models.planar2r(), np.array([0.3, 0.7]), np.array([1.0, -2.0])
    /// >>> h = 1e-6
    /// >>> fd = (r.mass_matrix(q + h * qd) - r.mass_matrix(q - h * qd)) / (2 * h)
    /// >>> bool(np.allclose(r.mass_matrix_dot(q, qd), fd, atol=1e-8))
    /// True
    #[pyo3(signature = (q, qd, out=None))]
    fn mass_matrix_dot<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("mass_matrix_dot", || {
            q_qd_square(self, py, q, qd, out, |m, d, q, qd, o| {
                mass_matrix_dot(m, d, q, qd);
                convert::write_row_major(&d.mass, o);
            })
        })
    }

    /// Kinetic energy 1/2 qd^T M(q) qd [J]: a float, or (N,) for a batch.
    ///
    /// >>> import robodyn as rd
    /// >>> round(rd.models.planar2r().kinetic_energy([0.0, 0.0], [1.0, 0.0]), 4)  # 1/2 M11
    /// 1.3333
    #[pyo3(signature = (q, qd, armature=true, out=None))]
    fn kinetic_energy<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, armature: bool, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("kinetic_energy", || {
            let model = self.model()?;
            let (aq, aqd) = (as_array(q, "q")?, as_array(qd, "qd")?);
            let (qi, qdi) = (self.q_rows(&aq, "q", &model)?, convert::joint_rows(&aqd, "qd", &model)?);
            let rows = same_rows(&["q", "qd"], &[&qi, &qdi])?;
            run(py, &model, rows, &[], out, &[Some(&qi), Some(&qdi)], |m, d, k, o| {
                o[0] = kinetic_energy(m, d, qi.row(k), qdi.row(k), armature);
                Ok(())
            })
        })
    }

    /// Potential energy -sum_i m_i g^T p_ci [J] (p_ci world COM positions; zero for every COM at
    /// the world origin): a float, or (N,) for a batch. gradient = gravity_torques.
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> round(rd.models.planar2r().potential_energy([np.pi / 2, 0.0]), 4)  # arm up: m g (0.5 + 1.5)
    /// 19.62
    #[pyo3(signature = (q, gravity=None, out=None))]
    fn potential_energy<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, gravity: Option<&Bound<'py, PyAny>>, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
        convert::answer("potential_energy", || {
            let model = self.model()?;
            let g = gravity_arg(&model, gravity)?;
            let aq = as_array(q, "q")?;
            let qi = self.q_rows(&aq, "q", &model)?;
            run(py, &model, qi.rows, &[], out, &[Some(&qi)], |m, d, k, o| {
                o[0] = potential_energy(m, d, qi.row(k), &g);
                Ok(())
            })
        })
    }
}
