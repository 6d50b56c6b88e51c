//! Closed-loop simulation bindings: `_control_simulate` (one run, built-in law with the GIL
//! released, or a Python callable called back with the GIL), `_control_simulate_batch` (many
//! runs over rayon, GIL released), `_ilc_update`. The Python package (`robodyn.control`) builds
//! the dictionaries these read; the core checks every size and value.
use crate::convert::{self, fast_vec, new_raw};
use std::sync::atomic::AtomicBool;
use crate::{array_data, as_array, PyModel};
use numpy::{npyffi, PyArray1, PyArrayMethods};

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use rayon::prelude::*;
use robodyn::control::controllers::{AntiWindup, OrientationError, Regressor};
use crate::collision::PyCollisionModel;
use robodyn::control::{simulate, BuiltIn, ObstacleTask, Controller, CtrlIn, Gain, Law, Method, Reference, Signal, SimOutput, SimSetup};
use robodyn::dynamics::options::DynOptions;
use robodyn::math::Vec3;
use robodyn::{Data, Model};

/// a setting of the dictionaries `robodyn.control` builds that the core cannot use (a RangeError)
fn bad_setting(msg: impl Into<String>) -> PyErr {
    crate::errors::what::<crate::errors::RangeError>("control", msg.into())
}

fn err(e: robodyn::Error) -> PyErr {
    crate::err(e)
}

/// d[key] as f64 values (any array shape, flattened), None when absent or None
fn vec_opt(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Option<Vec<f64>>> {
    match d.get_item(key)? {
        None => Ok(None),
        Some(o) if o.is_none() => Ok(None),
        Some(o) => {
            let a = as_array(&o, key)?;
            Ok(Some(array_data(&a).0.into_owned()))
        }
    }
}

fn vec_or(d: &Bound<'_, PyDict>, key: &str, default: Vec<f64>) -> PyResult<Vec<f64>> {
    Ok(vec_opt(d, key)?.unwrap_or(default))
}

fn need_vec(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Vec<f64>> {
    vec_opt(d, key)?.ok_or_else(|| bad_setting(format!("missing '{key}'")))
}

fn f64_or(d: &Bound<'_, PyDict>, key: &str, default: f64) -> PyResult<f64> {
    match d.get_item(key)? {
        Some(o) if !o.is_none() => convert::number(&o, key),
        _ => Ok(default),
    }
}

/// d[key], a whole number in [lo, hi] (`convert::count`)
fn count_or(d: &Bound<'_, PyDict>, key: &str, default: u64, lo: u64, hi: u64) -> PyResult<u64> {
    match d.get_item(key)? {
        Some(o) if !o.is_none() => convert::count(&o, key, lo, hi),
        _ => Ok(default),
    }
}

/// the most samples a simulation may record (steps + 1 rows of every signal: at n = 7 about 0.5 GB
/// per million steps), the most plant steps per sample, the most threads of a batch; a run
/// asking for more is refused before any work
pub(crate) const MAX_STEPS: u64 = 10_000_000;
pub(crate) const MAX_SUBSTEPS: u64 = 1_000;
pub(crate) const MAX_THREADS: u64 = 1_024;
/// the shortest step a simulation takes [s] (a nanosecond)
pub(crate) const MIN_DT: f64 = 1e-9;

fn bool_or(d: &Bound<'_, PyDict>, key: &str, default: bool) -> PyResult<bool> {
    match d.get_item(key)? {
        Some(o) if !o.is_none() => o.extract(),
        _ => Ok(default),
    }
}

fn str_or(d: &Bound<'_, PyDict>, key: &str, default: &str) -> PyResult<String> {
    match d.get_item(key)? {
        Some(o) if !o.is_none() => o.extract(),
        _ => Ok(default.to_string()),
    }
}

fn gain(d: &Bound<'_, PyDict>, key: &str, n: usize, default: Option<f64>) -> PyResult<Gain> {
    let v = match (vec_opt(d, key)?, default) {
        (Some(v), _) => v,
        (None, Some(x)) => vec![x],
        (None, None) => return Err(bad_setting(format!("missing gain '{key}'"))),
    };
    Gain::new(key, &v, n, true).map_err(err)
}

fn gravity(d: &Bound<'_, PyDict>, model: &Model) -> PyResult<Vec3> {
    match vec_opt(d, "gravity")? {
        None => Ok(model.gravity),
        Some(g) if g.len() == 3 => Ok(Vec3::new(g[0], g[1], g[2])),
        Some(g) => Err(bad_setting(format!("gravity: expected 3 values, got {}", g.len()))),
    }
}

/// a built-in law from its dictionary ("kind" and the gains)
fn law_from(d: &Bound<'_, PyDict>, model: &Model) -> PyResult<Law> {
    let n = model.nv();
    let kind = str_or(d, "kind", "")?;
    Ok(match kind.as_str() {
        "pid" => {
            let aw = match str_or(d, "anti_windup", "clamp")?.as_str() {
                "clamp" => AntiWindup::Clamp,
                "none" => AntiWindup::None,
                "back-calculation" => AntiWindup::BackCalculation(f64_or(d, "kb", 1.0)?),
                s => return Err(bad_setting(format!("anti_windup: expected 'clamp', 'back-calculation' or 'none', got '{s}'"))),
            };
            Law::Pid { kp: gain(d, "kp", n, None)?, ki: gain(d, "ki", n, Some(0.0))?, kd: gain(d, "kd", n, Some(0.0))?, tf: f64_or(d, "tf", 0.0)?, tau_max: vec_or(d, "tau_max", vec![])?, anti_windup: aw }
        }
        "pd_gravity" => Law::PdGravity { kp: gain(d, "kp", n, None)?, kd: gain(d, "kd", n, None)?, gravity: bool_or(d, "gravity_comp", true)? },
        "state_feedback" => Law::StateFeedback { k: need_vec(d, "k")?, u0: vec_or(d, "u0", vec![0.0; n])? },
        "computed_torque" => Law::ComputedTorque { kp: gain(d, "kp", n, None)?, kd: gain(d, "kd", n, None)?, ki: gain(d, "ki", n, Some(0.0))? },
        "resolved_acceleration" => {
            let rows = count_or(d, "task_rows", 6, 1, 6)? as usize;
            let orientation = match str_or(d, "orientation", "axis-angle")?.as_str() {
                "axis-angle" => OrientationError::AxisAngle,
                "quaternion" => OrientationError::Quaternion,
                s => return Err(bad_setting(format!("orientation: expected 'axis-angle' or 'quaternion', got '{s}'"))),
            };
            let cartesian = match vec_opt(d, "cartesian")? {
                None => None,
                Some(v) => Some(Signal::new("Cartesian reference", f64_or(d, "cartesian_h", 1.0)?, 19, v).map_err(err)?),
            };
            Law::ResolvedAcceleration {
                kp: gain(d, "kp", rows, None)?,
                kd: gain(d, "kd", rows, None)?,
                task_rows: rows,
                orientation,
                damping: f64_or(d, "damping", 0.0)?,
                null_kp: f64_or(d, "null_kp", 0.0)?,
                null_kd: f64_or(d, "null_kd", 0.0)?,
                posture: vec_or(d, "posture", vec![0.0; n])?,
                cartesian,
                obstacles: obstacles_from(d, model)?,
            }
        }
        "sliding_mode" => Law::SlidingMode { lam: gain(d, "lam", n, None)?, k: need_vec(d, "k")?, phi: need_vec(d, "boundary")? },
        "robust" => Law::Robust { kp: gain(d, "kp", n, None)?, kd: gain(d, "kd", n, None)?, bp: need_vec(d, "bp")?, rho: f64_or(d, "rho", 0.0)?, eps: f64_or(d, "eps", 1e-3)? },
        "adaptive" => {
            let regressor = match str_or(d, "regressor", "two-link")?.as_str() {
                "two-link" => Regressor::TwoLinkSlotineLi,
                "standard" => Regressor::Standard { armature: bool_or(d, "armature_params", false)? },
                s => return Err(bad_setting(format!("regressor: expected 'two-link' or 'standard', got '{s}'"))),
            };
            let p = regressor.n_params(n);
            Law::Adaptive { lam: gain(d, "lam", n, None)?, kd: gain(d, "kd", n, None)?, gamma: gain(d, "gamma", p, None)?, a0: vec_or(d, "a0", vec![0.0; p])?, regressor }
        }
        "ilc" => {
            let ff = need_vec(d, "ff")?;
            Law::Ilc { kp: gain(d, "kp", n, Some(0.0))?, kd: gain(d, "kd", n, Some(0.0))?, ff: Signal::new("ILC feedforward", f64_or(d, "ff_h", 1.0)?, n, ff).map_err(err)? }
        }
        k => return Err(bad_setting(format!("unknown controller kind '{k}'"))),
    })
}

/// the obstacle task of resolved-acceleration control: d["obstacles"] a `_core.CollisionModel`
/// (the robot's objects and the scene's, with their pairs), its damper settings beside it
fn obstacles_from(d: &Bound<'_, PyDict>, model: &Model) -> PyResult<Option<ObstacleTask>> {
    let Some(o) = d.get_item("obstacles")?.filter(|o| !o.is_none()) else { return Ok(None) };
    let cm = o.extract::<PyRef<'_, PyCollisionModel>>().map_err(|_| bad_setting("obstacles: expected a collision model (robodyn builds it from obstacles=scene)"))?;
    let geom = cm.checked(model)?;
    Ok(Some(ObstacleTask {
        geom,
        safety: f64_or(d, "safety", 0.02)?,
        influence: f64_or(d, "influence", 0.1)?,
        kp: f64_or(d, "obstacle_kp", 25.0)?,
        kd: f64_or(d, "obstacle_kd", 10.0)?,
        damping: f64_or(d, "obstacle_damping", 1e-4)?,
    }))
}

/// a built-in controller on (a copy of) `model`
fn builtin_from(model: &Model, d: &Bound<'_, PyDict>) -> PyResult<BuiltIn> {
    let opts = DynOptions { gravity: gravity(d, model)?, friction: bool_or(d, "friction", false)?, armature: bool_or(d, "armature", true)? };
    BuiltIn::new(model.clone(), opts, law_from(d, model)?).map_err(err)
}

fn reference_from(d: &Bound<'_, PyDict>, n: usize) -> PyResult<Reference> {
    Reference::new(f64_or(d, "h", 1.0)?, n, need_vec(d, "q")?, need_vec(d, "qd")?, need_vec(d, "qdd")?).map_err(err)
}

fn setup_from(d: &Bound<'_, PyDict>, plant: &Model) -> PyResult<SimSetup> {
    let dt = match d.get_item("dt")? {
        Some(o) if !o.is_none() => convert::real_in(&o, "dt", MIN_DT, f64::MAX, " s")?,
        _ => 1e-3,
    };
    let steps = count_or(d, "steps", 0, 0, MAX_STEPS)? as usize;
    let mut s = SimSetup::new(plant, dt, steps);
    s.substeps = count_or(d, "substeps", 1, 1, MAX_SUBSTEPS)? as usize;
    s.method = Method::parse(&str_or(d, "method", "rk4")?).map_err(err)?;
    // control_dt / dt samples per controller update: at most the run
    s.hold = count_or(d, "hold", 0, 0, MAX_STEPS)? as usize;
    s.opts = DynOptions { gravity: gravity(d, plant)?, friction: bool_or(d, "friction", true)?, armature: bool_or(d, "armature", true)? };
    s.tau_max = vec_or(d, "tau_max", vec![])?;
    s.viscous = vec_or(d, "viscous", vec![])?;
    s.coulomb = vec_or(d, "coulomb", vec![])?;
    s.noise_q = vec_or(d, "noise_q", vec![])?;
    s.noise_qd = vec_or(d, "noise_qd", vec![])?;
    s.seed = count_or(d, "seed", 0, 0, u64::MAX)?;
    s.quantum = vec_or(d, "quantum", vec![])?;
    s.delay = count_or(d, "delay", 0, 0, MAX_STEPS)? as usize;
    s.max_velocity = f64_or(d, "max_velocity", 1e4)?;
    if let Some(v) = vec_opt(d, "disturbance")? {
        s.disturbance = Some(Signal::new("disturbance", f64_or(d, "disturbance_h", 1.0)?, plant.nv(), v).map_err(err)?);
    }
    Ok(s)
}

/// the record as a dict of (rows, n) arrays: the run's buffers become the arrays (no copy)
fn output_dict(py: Python<'_>, o: SimOutput) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    let rows = o.rows;
    let mat = |v: Vec<f64>, c: usize| -> PyResult<Bound<'_, PyAny>> { Ok(PyArray1::from_vec(py, v).reshape([rows, c])?.into_any()) };
    d.set_item("t", PyArray1::from_vec(py, o.t))?;
    for (k, v) in [("q", o.q), ("qd", o.qd), ("qdd", o.qdd), ("tau", o.tau), ("q_ref", o.q_ref), ("qd_ref", o.qd_ref), ("qdd_ref", o.qdd_ref)] {
        d.set_item(k, mat(v, o.n)?)?;
    }
    d.set_item("task", mat(o.task, o.task_dim)?)?;
    d.set_item("states", mat(o.states, o.n_states)?)?;
    Ok(d)
}

/// a Python callable `f(t, q, qd, (q_d, qd_d, qdd_d)) -> tau` as a controller (GIL held)
struct PyLaw<'py> {
    py: Python<'py>,
    f: Bound<'py, PyAny>,
    n: usize,
    error: Option<PyErr>,
    /// the last reference tuple handed out (read-only arrays) and its values (3 n): the calls at
    /// the same reference sample (RK4's two mid stages, a step's last stage and the next record)
    /// share it
    ref_tuple: Option<Bound<'py, PyTuple>>,
    ref_vals: Vec<f64>,
}

/// a new float64 array holding `v`; read-only unless `writeable`
fn new_array<'py>(py: Python<'py>, v: &[f64], writeable: bool) -> PyResult<Bound<'py, PyAny>> {
    let (a, d) = new_raw(py, &[v.len()])?;
    d.copy_from_slice(v);
    if !writeable {
        // SAFETY: `a` is the numpy array just made (PyArray_CLEARFLAGS on its flags)
        unsafe { (*(a.as_ptr() as *mut npyffi::PyArrayObject)).flags &= !npyffi::NPY_ARRAY_WRITEABLE };
    }
    Ok(a)
}

impl<'py> PyLaw<'py> {
    fn new(py: Python<'py>, f: Bound<'py, PyAny>, n: usize) -> PyLaw<'py> {
        PyLaw { py, f, n, error: None, ref_tuple: None, ref_vals: vec![f64::NAN; 3 * n] }
    }

    /// (q_d, qd_d, qdd_d) as read-only arrays: the previous call's tuple when the values are the
    /// same (to the bit), a new one otherwise
    fn reference(&mut self, c: &CtrlIn<'_>) -> PyResult<Bound<'py, PyTuple>> {
        let n = self.n;
        let same = |v: &[f64], o: usize| v.iter().zip(&self.ref_vals[o..o + n]).all(|(a, b)| a.to_bits() == b.to_bits());
        if let Some(t) = &self.ref_tuple {
            if same(c.q_d, 0) && same(c.qd_d, n) && same(c.qdd_d, 2 * n) {
                return Ok(t.clone());
            }
        }
        let py = self.py;
        let t = PyTuple::new(py, [new_array(py, c.q_d, false)?, new_array(py, c.qd_d, false)?, new_array(py, c.qdd_d, false)?])?;
        for (o, v) in [(0, c.q_d), (n, c.qd_d), (2 * n, c.qdd_d)] {
            self.ref_vals[o..o + n].copy_from_slice(&v[..n]);
        }
        self.ref_tuple = Some(t.clone());
        Ok(t)
    }

    /// f(t, q, qd, ref) into `tau`: new writeable arrays q, qd (the callable may keep them); a
    /// C-ordered float64 answer read in place, anything else converted by numpy
    fn call(&mut self, c: &CtrlIn<'_>, tau: &mut [f64]) -> PyResult<()> {
        let (py, n) = (self.py, self.n);
        let r = self.reference(c)?;
        let out = self.f.call1((c.t, new_array(py, c.q, true)?, new_array(py, c.qd, true)?, r))?;
        if let Some(v) = fast_vec(&out, n) {
            tau[..n].copy_from_slice(v);
            return Ok(());
        }
        let a = as_array(&out, "controller output")?;
        let (v, shape) = array_data(&a);
        if v.len() != n {
            return Err(crate::errors::shape("controller output", format!("({n},)"), format!("{shape:?}"), format!("the controller returned shape {shape:?}, expected ({n},) torques")));
        }
        tau[..n].copy_from_slice(&v);
        Ok(())
    }
}

impl Controller for PyLaw<'_> {
    fn nv(&self) -> usize {
        self.n
    }
    fn eval(&mut self, c: &CtrlIn<'_>, _x: &[f64], tau: &mut [f64], _xdot: &mut [f64]) -> robodyn::Result<()> {
        self.call(c, tau).map_err(|e| {
            self.error = Some(e);
            robodyn::Error::OutOfRange { what: "controller".into(), detail: format!("the Python controller raised at t = {:.6} s", c.t) }
        })
    }
}

/// a law that ends the run with an error once `stop` is set (Ctrl-C: `convert::interruptible`);
/// one relaxed load per evaluation
struct Watched<'a, C: ?Sized> {
    inner: &'a mut C,
    stop: &'a AtomicBool,
}

impl<C: Controller + ?Sized> Controller for Watched<'_, C> {
    fn nv(&self) -> usize {
        self.inner.nv()
    }
    fn n_states(&self) -> usize {
        self.inner.n_states()
    }
    fn init_states(&self, x: &mut [f64]) {
        self.inner.init_states(x)
    }
    fn eval(&mut self, c: &CtrlIn<'_>, x: &[f64], tau: &mut [f64], xdot: &mut [f64]) -> robodyn::Result<()> {
        if convert::stopped(self.stop) {
            return Err(robodyn::Error::OutOfRange { what: "simulate".into(), detail: format!("interrupted at t = {:.6} s", c.t) });
        }
        self.inner.eval(c, x, tau, xdot)
    }
    fn task_dim(&self) -> usize {
        self.inner.task_dim()
    }
    fn task_record(&self, out: &mut [f64]) {
        self.inner.task_record(out)
    }
    fn shares_dynamics(&self) -> Option<(&Model, &DynOptions)> {
        self.inner.shares_dynamics()
    }
}

fn plant_parts(plant: &PyModel) -> PyResult<(Model, Data)> {
    let m = Model::clone(&*plant.model()?);
    let d = Data::new(&m);
    Ok((m, d))
}

fn init_state(d: &Bound<'_, PyDict>, key: &str, n: usize) -> PyResult<Vec<f64>> {
    vec_or(d, key, vec![0.0; n])
}

/// one closed-loop run: `law` a dict (built-in) or a callable; `run` holds q0, qd0
#[pyfunction]
#[pyo3(signature = (plant, controller_model, law, reference, setup, run))]
fn _control_simulate<'py>(py: Python<'py>, plant: &Bound<'py, PyModel>, controller_model: Option<&Bound<'py, PyModel>>, law: &Bound<'py, PyAny>, reference: &Bound<'py, PyDict>, setup: &Bound<'py, PyDict>, run: &Bound<'py, PyDict>) -> PyResult<Bound<'py, PyDict>> {
    // copies of the models: no borrow of the Python objects is held while a callback runs
    let (pm, mut pd) = plant_parts(&plant.borrow())?;
    let n = pm.nv();
    let r = reference_from(reference, n)?;
    let s = setup_from(setup, &pm)?;
    let (q0, qd0) = (init_state(run, "q0", n)?, init_state(run, "qd0", n)?);
    let mut out = SimOutput::default();
    if let Ok(d) = law.cast::<PyDict>() {
        let cm = match &controller_model {
            Some(c) => Model::clone(&*c.borrow().model()?),
            None => pm.clone(),
        };
        let mut ctrl = builtin_from(&cm, d)?;
        convert::interruptible(py, |stop| simulate(&pm, &mut pd, &mut Watched { inner: &mut ctrl, stop }, &r, &s, &q0, &qd0, &mut out))?.map_err(err)?;
    } else {
        let mut ctrl = PyLaw::new(py, law.clone(), n);
        let res = simulate(&pm, &mut pd, &mut ctrl, &r, &s, &q0, &qd0, &mut out);
        if let Some(e) = ctrl.error.take() {
            return Err(e);
        }
        res.map_err(err)?;
    }
    output_dict(py, out)
}

/// many runs in parallel (GIL released): `runs` a list of dicts with "plant", "model"
/// (controller model, default the plant), "law", "q0", "qd0"; one shared reference and setup.
/// Returns a list with a dict per run, or the error message of a run that failed.
#[pyfunction]
#[pyo3(signature = (runs, reference, setup, threads=None))]
fn _control_simulate_batch<'py>(py: Python<'py>, runs: &Bound<'py, PyList>, reference: &Bound<'py, PyDict>, setup: &Bound<'py, PyDict>, threads: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyList>> {
    let threads = threads.filter(|t| !t.is_none()).map_or(Ok(0), |t| convert::count(t, "threads", 0, MAX_THREADS))? as usize;
    let mut jobs: Vec<(Model, BuiltIn, Vec<f64>, Vec<f64>)> = Vec::with_capacity(runs.len());
    let mut shared: Option<(Reference, SimSetup)> = None;
    // the previous run's (plant, controller model, law) objects and what was built from them:
    // runs that repeat them (one controller for many initial states) copy instead of re-reading
    let mut last: Option<([usize; 3], Model, BuiltIn)> = None;
    for (i, item) in runs.iter().enumerate() {
        let d = item.cast::<PyDict>().map_err(|_| bad_setting(format!("run {i}: expected a dict")))?;
        let plant_obj = d.get_item("plant")?.ok_or_else(|| bad_setting(format!("run {i}: missing 'plant'")))?;
        let model_obj = d.get_item("model")?.filter(|o| !o.is_none());
        let law = d.get_item("law")?.ok_or_else(|| bad_setting(format!("run {i}: missing 'law'")))?;
        let key = [plant_obj.as_ptr() as usize, model_obj.as_ref().map_or(0, |o| o.as_ptr() as usize), law.as_ptr() as usize];
        let (pm, ctrl) = match &last {
            Some((k, pm, ctrl)) if *k == key => (pm.clone(), ctrl.clone()),
            _ => {
                let pm = Model::clone(&*plant_obj.extract::<PyRef<'_, PyModel>>()?.model()?);
                let cm = match &model_obj {
                    Some(o) => Model::clone(&*o.extract::<PyRef<'_, PyModel>>()?.model()?),
                    None => pm.clone(),
                };
                let law = law.cast::<PyDict>().map_err(|_| bad_setting(format!("run {i}: simulate_batch runs built-in controllers only (a Python callable cannot run in parallel)")))?;
                let ctrl = builtin_from(&cm, law)?;
                last = Some((key, pm.clone(), ctrl.clone()));
                (pm, ctrl)
            }
        };
        let n = pm.nv();
        if shared.is_none() {
            shared = Some((reference_from(reference, n)?, setup_from(setup, &pm)?));
        }
        jobs.push((pm, ctrl, init_state(d, "q0", n)?, init_state(d, "qd0", n)?));
    }
    let Some((r, s)) = shared else { return Ok(PyList::empty(py)) };
    let work = |jobs: &mut Vec<(Model, BuiltIn, Vec<f64>, Vec<f64>)>, stop: &AtomicBool| -> Vec<Result<SimOutput, String>> {
        jobs.par_iter_mut()
            .map(|(pm, ctrl, q0, qd0)| {
                let mut pd = Data::new(pm);
                let mut out = SimOutput::default();
                simulate(pm, &mut pd, &mut Watched { inner: ctrl, stop }, &r, &s, q0, qd0, &mut out).map(|_| out).map_err(|e| e.to_string())
            })
            .collect()
    };
    let results = convert::interruptible(py, |stop| -> Result<Vec<Result<SimOutput, String>>, String> {
        if threads > 0 {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| e.to_string())?;
            Ok(pool.install(|| work(&mut jobs, stop)))
        } else {
            Ok(work(&mut jobs, stop))
        }
    })?
    .map_err(bad_setting)?;
    let list = PyList::empty(py);
    for r in results {
        match r {
            Ok(o) => list.append(output_dict(py, o)?)?,
            Err(e) => list.append(e)?,
        }
    }
    Ok(list)
}

/// the ILC update u += L_p e(k + shift) + L_d e_dot(k + shift) on (rows, n) arrays; returns u
#[pyfunction]
#[pyo3(signature = (u, e, ed, lp, ld, shift=None))]
fn _ilc_update<'py>(py: Python<'py>, u: &Bound<'py, PyAny>, e: &Bound<'py, PyAny>, ed: &Bound<'py, PyAny>, lp: &Bound<'py, PyAny>, ld: &Bound<'py, PyAny>, shift: Option<&Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
    let shift = shift.filter(|t| !t.is_none()).map_or(Ok(0), |t| convert::count(t, "shift", 0, MAX_STEPS))? as usize;
    let ua = as_array(u, "u")?;
    let (uv, shape) = array_data(&ua);
    if shape.len() != 2 {
        return Err(crate::errors::shape("u", "(rows, n)", format!("{shape:?}"), format!("u: expected (rows, n), got {shape:?}")));
    }
    let n = shape[1];
    let mut uv = uv.into_owned();
    let (ea, eda) = (as_array(e, "e")?, as_array(ed, "e_dot")?);
    let (lpa, lda) = (as_array(lp, "lp")?, as_array(ld, "ld")?);
    let gp = Gain::new("lp", &array_data(&lpa).0, n, false).map_err(err)?;
    let gd = Gain::new("ld", &array_data(&lda).0, n, false).map_err(err)?;
    robodyn::control::ilc::ilc_update(&mut uv, &array_data(&ea).0, &array_data(&eda).0, n, &gp, &gd, shift).map_err(err)?;
    Ok(PyArray1::from_vec(py, uv).reshape([shape[0], n])?.into_any())
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_control_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(_control_simulate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(_ilc_update, m)?)?;
    // the bounds setup_from enforces, for the checks robodyn.control makes before it calls in
    m.add("_SIM_MAX_STEPS", MAX_STEPS)?;
    m.add("_SIM_MAX_SUBSTEPS", MAX_SUBSTEPS)?;
    m.add("_SIM_MIN_DT", MIN_DT)?;
    Ok(())
}
