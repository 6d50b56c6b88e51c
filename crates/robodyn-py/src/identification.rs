//! Identification methods of `Model`: regressor, regressor_slotine_li, _identification_parameters.
//!
//! One state (n,) answers (n, p); a batch (N, n) answers (N, n, p), computed in parallel (rayon)
//! with the GIL released, one `RegressorWork` per worker.
use crate::convert::{chunk_rows, fast_vec as fast_vector, joint_rows as read_joint_input, output, Rows as JointInput};
use crate::{array_data, as_array, err, PyModel};
use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use rayon::prelude::*;
use robodyn::identification::{param_count, regressor, regressor_rows, regressor_slotine_li_rows, standard_parameters, CoulombLaw, RegressorOptions, RegressorWork};
use robodyn::math::Vec3;
use robodyn::Model;

thread_local! {
    /// the work buffers of single-state calls on this thread (remade when the joint count changes)
    static WORK: std::cell::RefCell<Option<RegressorWork>> = const { std::cell::RefCell::new(None) };
}

/// gravity argument: None -> the model's gravity, else 3 finite values (base/world frame)
fn gravity_of(model: &Model, g: Option<&Bound<'_, PyAny>>) -> PyResult<Vec3> {
    match g {
        Some(o) if !o.is_none() => {
            let a = as_array(o, "gravity")?;
            let (d, shape) = array_data(&a);
            if shape.as_slice() != [3] {
                return Err(crate::errors::shape("gravity", "(3,)", format!("{shape:?}"), format!("gravity: expected shape (3,) (a base-frame vector in m/s^2), got {shape:?}")));
            }
            if let Some(i) = d.iter().position(|v| !v.is_finite()) {
                return Err(crate::errors::non_finite("gravity", i, d[i], format!("gravity[{i}] is {} (values must be finite)", d[i])));
            }
            Ok(Vec3::new(d[0], d[1], d[2]))
        }
        _ => Ok(model.gravity),
    }
}

/// the Coulomb law: None -> the model's own (sign-dependent when any joint has Tc+ != -Tc-),
/// "sign", "asymmetric", or a float eps > 0 for tanh(qd / eps)
fn coulomb_of(model: &Model, c: Option<&Bound<'_, PyAny>>) -> PyResult<CoulombLaw> {
    let auto = || if model.joints.iter().any(|j| j.coulomb_asym != 0.0) { CoulombLaw::Asymmetric } else { CoulombLaw::Sign };
    let Some(o) = c.filter(|o| !o.is_none()) else { return Ok(auto()) };
    if let Ok(s) = o.extract::<String>() {
        return match s.as_str() {
            "auto" => Ok(auto()),
            "sign" => Ok(CoulombLaw::Sign),
            "asymmetric" => Ok(CoulombLaw::Asymmetric),
            _ => Err(crate::errors::err(robodyn::Error::Unknown { what: "coulomb".into(), got: s.to_string(), expected: "'sign', 'asymmetric', 'auto' or a float eps > 0 (tanh(qd / eps))".into() })),
        };
    }
    match o.extract::<f64>() {
        Ok(e) if e > 0.0 && e.is_finite() => Ok(CoulombLaw::Smooth(e)),
        _ => Err(crate::errors::what::<crate::errors::RangeError>("coulomb", format!("coulomb: expected 'sign', 'asymmetric', 'auto' or a float eps > 0 (tanh(qd / eps)), got {o}"))),
    }
}

fn options(model: &Model, gravity: Option<&Bound<'_, PyAny>>, friction: bool, armature: bool, coulomb: Option<&Bound<'_, PyAny>>) -> PyResult<RegressorOptions> {
    Ok(RegressorOptions { gravity: gravity_of(model, gravity)?, friction: if friction { Some(coulomb_of(model, coulomb)?) } else { None }, armature })
}

/// the regressor for one state or a batch: `f(model, work, m, inputs, cols, out)` fills the m
/// states' (n, pc) blocks (`robodyn::identification::regressor_rows`); inputs must all be (n,)
/// or all (N, n); `cols`: keep only these columns (in this order); `out`: the caller's array
#[allow(clippy::too_many_arguments)]
fn run<'py, F>(py: Python<'py>, model: &Model, names: &[&str], inputs: &[&JointInput<'_>], p: usize, cols: Option<&[usize]>, out: Option<Bound<'py, PyAny>>, f: F) -> PyResult<Bound<'py, PyAny>>
where
    F: Fn(&Model, &mut RegressorWork, usize, &[&[f64]], Option<&[usize]>, &mut [f64]) -> robodyn::Result<()> + Sync,
{
    let rows = inputs[0].rows;
    for (name, i) in names.iter().zip(inputs).skip(1) {
        if i.rows != rows {
            let show = |r: Option<usize>| r.map_or(format!("({},)", model.nv()), |r| format!("({r}, {})", model.nv()));
            let (expected, got) = (show(rows), show(i.rows));
            return Err(crate::errors::shape(name, expected.clone(), got.clone(), format!("{name}: expected shape {expected} to match {}, got {got}", names[0])));
        }
    }
    if let Some(c) = cols {
        if let Some(&bad) = c.iter().find(|&&k| k >= p) {
            return Err(crate::errors::what::<crate::errors::RangeError>("columns", format!("columns: index {bad} is out of range for {p} regressor columns")));
        }
    }
    let n = model.nv();
    let pc = cols.map_or(p, |c| c.len());
    let ins: Vec<Option<&JointInput<'_>>> = inputs.iter().map(|&i| Some(i)).collect();
    let (obj, o) = output(py, out, rows, &[n, pc], &ins)?;
    // the states r0..r0 + m of every input
    let states = |r0: usize, m: usize| -> [&[f64]; 4] {
        let mut a: [&[f64]; 4] = [&[]; 4];
        for (s, x) in a.iter_mut().zip(inputs) {
            *s = x.rows_from(r0, m).0;
        }
        a
    };
    match rows {
        None => f(model, &mut RegressorWork::new(model), 1, &states(0, 1), cols, o).map_err(err)?,
        Some(_) if n * pc == 0 => {}
        Some(r) => {
            // rows per parallel task: a multiple of the 4 / 8 lanes of the chain kernel
            let chunk = chunk_rows(r, 64, 8192, 8);
            let done = crate::convert::interruptible(py, |stop| {
                o.par_chunks_mut(chunk * n * pc).enumerate().try_for_each_init(
                    || RegressorWork::new(model),
                    |work, (c, ok)| {
                        if crate::convert::stopped(stop) {
                            return Ok(());
                        }
                        let m = ok.len() / (n * pc);
                        f(model, work, m, &states(c * chunk, m), cols, ok)
                    },
                )
            });
            match done {
                Ok(Ok(())) => {}
                Ok(Err(e)) => {
                    crate::convert::spoil(o);
                    return Err(err(e));
                }
                Err(e) => {
                    crate::convert::spoil(o);
                    return Err(e);
                }
            }
        }
    }
    Ok(obj)
}

#[pymethods]
impl PyModel {
    /// Joint-torque regressor Y(q, qd, qdd) (link-frame Newton–Euler; Khalil & Dombre ch. 12):
    /// ``regressor(q, qd, qdd) @ dynamic_parameters(friction=..., armature=...)`` equals
    /// ``inverse_dynamics(q, qd, qdd)`` with the same switches. One state (n,) -> (n, p); a batch
    /// (N, n) -> (N, n, p), in parallel without the GIL.
    ///
    /// Columns: 10 per link ``[XX, XY, XZ, YY, YZ, ZZ, mx, my, mz, m]`` (about the link-frame
    /// origin, link-frame axes; kg m^2, kg m, kg), then with ``friction`` viscous ``Fv`` (n),
    /// Coulomb (n columns sign(qd) for ``coulomb="sign"``, tanh(qd / eps) for a float eps, or 2n
    /// columns [qd > 0], [qd < 0] for ``coulomb="asymmetric"``; default: the robot's own law),
    /// offset ``Fo`` (n); then with ``armature`` ``Ia`` (n). ``gravity``: (3,) in the base frame.
    /// ``columns``: a list of column indices to return only those (e.g. the base parameters'),
    /// without making the full (N, n, p) array. ``out``: a C-ordered float64 array of the answer's
    /// shape to write into (returned), instead of a new one.
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> r = rd.models.planar2r()
    /// >>> q, qd, qdd = [0.3, -0.4], [0.5, 0.1], [1.0, -2.0]
    /// >>> Y = r.regressor(q, qd, qdd)
    /// >>> Y.shape                                    # 2 joints: 20 rigid + 3 x 2 friction + 2 armature
    /// (2, 28)
    /// >>> pi = r.dynamic_parameters(friction=True, armature=True)
    /// >>> bool(np.allclose(Y @ pi, r.inverse_dynamics(q, qd, qdd)))
    /// True
    /// >>> r.regressor(np.zeros((5, 2)), np.zeros((5, 2)), np.zeros((5, 2)), friction=False, armature=False).shape
    /// (5, 2, 20)
    /// >>> out = np.empty((5, 2, 28))                # written in place, e.g. reused across calls
    /// >>> r.regressor(np.zeros((5, 2)), np.ones((5, 2)), np.zeros((5, 2)), out=out) is out
    /// True
    #[pyo3(signature = (q, qd, qdd, friction=true, armature=true, gravity=None, coulomb=None, columns=None, out=None))]
    #[allow(clippy::too_many_arguments)]
    fn regressor<'py>(
        &self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, qdd: &Bound<'py, PyAny>, friction: bool, armature: bool,
        gravity: Option<&Bound<'py, PyAny>>, coulomb: Option<&Bound<'py, PyAny>>, columns: Option<&Bound<'py, PyAny>>, out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        crate::convert::answer("regressor", || {
            let model_ref = self.model()?;
            let model: &Model = &model_ref;
            let n = model.nv();
            let opts = options(model, gravity, friction, armature, coulomb)?;
            let p = param_count(n, &opts);
            let columns = crate::convert::indices(columns, "columns", p)?;
            // one state given as float64 vectors: read in place, no conversion
            if columns.is_none() && out.is_none() {
                if let (Some(a), Some(b), Some(c)) = (fast_vector(q, n), fast_vector(qd, n), fast_vector(qdd, n)) {
                    let (out, o) = crate::convert::reused_raw(py, &[n, p])?;
                    WORK.with(|cell| {
                        let mut slot = cell.borrow_mut();
                        if slot.as_ref().is_none_or(|w| w.len() != n) {
                            *slot = Some(RegressorWork::new(model));
                        }
                        regressor(model, slot.as_mut().unwrap(), a, b, c, &opts, o)
                    })
                    .map_err(err)?;
                    return Ok(out);
                }
            }
            let (aq, aqd, aqdd) = (as_array(q, "q")?, as_array(qd, "qd")?, as_array(qdd, "qdd")?);
            let (qi, qdi, qddi) = (read_joint_input(&aq, "q", model)?, read_joint_input(&aqd, "qd", model)?, read_joint_input(&aqdd, "qdd", model)?);
            run(py, model, &["q", "qd", "qdd"], &[&qi, &qdi, &qddi], p, columns.as_deref(), out, |m, w, rows, x, cols, o| regressor_rows(m, w, rows, x[0], x[1], x[2], &opts, cols, o))
        })
    }

    /// Slotine–Li regressor Y(q, qd, qd_r, qdd_r) for adaptive control:
    /// ``Y @ dynamic_parameters(armature=...) == mass_matrix(q) @ qdd_r + coriolis_matrix(q, qd)
    /// @ qd_r + gravity_torques(q)`` (Niemeyer–Slotine recursion; C is the Christoffel-symbol
    /// matrix of :meth:`coriolis_matrix`). Same columns and shapes as :meth:`regressor`; friction
    /// columns (off by default) are evaluated at qd_r. With qd_r = qd, qdd_r = qdd it is the
    /// Newton–Euler regressor. ``out``: an array of the answer's shape to write into.
    ///
    /// >>> import numpy as np, robodyn as rd
    /// >>> r = rd.models.planar2r()
    /// >>> q, qd, qdr, qddr = np.array([0.3, -0.4]), np.array([0.5, 0.1]), np.array([0.2, 0.3]), np.array([1.0, -2.0])
    /// >>> Y = r.regressor_slotine_li(q, qd, qdr, qddr)
    /// >>> want = r.mass_matrix(q) @ qddr + r.coriolis_matrix(q, qd) @ qdr + r.gravity_torques(q)
    /// >>> bool(np.allclose(Y @ r.dynamic_parameters(armature=True), want))
    /// True
    #[pyo3(signature = (q, qd, qd_r, qdd_r, friction=false, armature=true, gravity=None, coulomb=None, out=None))]
    #[allow(clippy::too_many_arguments)]
    fn regressor_slotine_li<'py>(
        &self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, qd_r: &Bound<'py, PyAny>, qdd_r: &Bound<'py, PyAny>, friction: bool, armature: bool,
        gravity: Option<&Bound<'py, PyAny>>, coulomb: Option<&Bound<'py, PyAny>>, out: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        crate::convert::answer("regressor_slotine_li", || {
            let model_ref = self.model()?;
            let model: &Model = &model_ref;
            let n = model.nv();
            let opts = options(model, gravity, friction, armature, coulomb)?;
            let arrs = [as_array(q, "q")?, as_array(qd, "qd")?, as_array(qd_r, "qd_r")?, as_array(qdd_r, "qdd_r")?];
            let names = ["q", "qd", "qd_r", "qdd_r"];
            let ins = [read_joint_input(&arrs[0], names[0], model)?, read_joint_input(&arrs[1], names[1], model)?, read_joint_input(&arrs[2], names[2], model)?, read_joint_input(&arrs[3], names[3], model)?];
            let p = param_count(n, &opts);
            run(py, model, &names, &[&ins[0], &ins[1], &ins[2], &ins[3]], p, None, out, |m, w, rows, x, cols, o| regressor_slotine_li_rows(m, w, rows, x[0], x[1], x[2], x[3], &opts, cols, o))
        })
    }

    /// the (p - 10 n,) friction and armature parameters of the regressor's columns with these
    /// switches (Fv, Coulomb, Fo, Ia), from the model (used by ``dynamic_parameters``)
    #[pyo3(signature = (friction, armature, coulomb=None))]
    fn _identification_extras<'py>(&self, py: Python<'py>, friction: bool, armature: bool, coulomb: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let model_ref = self.model()?;
        let model: &Model = &model_ref;
        let opts = options(model, None, friction, armature, coulomb)?;
        let pi = standard_parameters(model, &opts);
        let n = model.nv();
        Ok(numpy::PyArray1::from_slice(py, &pi[10 * n..]).to_dyn().clone())
    }

    /// the column names of the regressor with these switches (joints and links numbered from 1):
    /// per link the 10 inertial parameters (XX, XY, XZ, YY, YZ, ZZ [kg m^2], MX, MY, MZ [kg m],
    /// M [kg]), then per joint the friction (Fv, Fc or Fc+/Fc-, Fo) and armature (Ia) columns
    ///
    /// >>> import robodyn as rd
    /// >>> r = rd.models.planar2r()
    /// >>> names = r.regressor_names()
    /// >>> len(names), names[:4], names[-4:]
    /// (28, ['XX1', 'XY1', 'XZ1', 'YY1'], ['Fo1', 'Fo2', 'Ia1', 'Ia2'])
    /// >>> len(r.regressor_names(friction=False, armature=False)) == r.regressor(r.qz, r.qz, r.qz).shape[1] - 8
    /// True
    #[pyo3(signature = (friction=None, armature=None, coulomb=None))]
    fn regressor_names(&self, friction: Option<&Bound<'_, PyAny>>, armature: Option<&Bound<'_, PyAny>>, coulomb: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
        let (friction, armature) = (crate::convert::flag(friction, "friction", true)?, crate::convert::flag(armature, "armature", true)?);
        let model_ref = self.model()?;
        let model: &Model = &model_ref;
        let opts = options(model, None, friction, armature, coulomb)?;
        let n = model.nv();
        let mut names = Vec::with_capacity(param_count(n, &opts));
        for i in 1..=n {
            for s in ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"] {
                names.push(format!("{s}{i}"));
            }
        }
        let mut block = |s: &str| (1..=n).for_each(|i| names.push(format!("{s}{i}")));
        if let Some(law) = opts.friction {
            block("Fv");
            if law == CoulombLaw::Asymmetric {
                block("Fc+");
                block("Fc-");
            } else {
                block("Fc");
            }
            block("Fo");
        }
        if opts.armature {
            block("Ia");
        }
        Ok(names)
    }
}
