//! Python bindings of the robodyn core, compiled into `robodyn._core`.
//!
//! `Model` (Python name; `PyModel` here, subclassed by `robodyn.Robot`) holds a read-only core
//! `Model` shared between threads (`shared::ModelRef`) and no work buffers: each call borrows
//! this thread's `Data` for that model from a small thread-local pool. Every method takes
//! `&self`, so one robot can be used from several Python threads at once. Each area adds its
//! methods in its own file with its own `#[pymethods]` block; every argument goes through
//! `convert.rs`, every error through `errors.rs`. Batched calls release the GIL.
//!
//! How a new bindings file gets the model and a Data (add `mod myarea;` below):
//! ```ignore
//! use crate::{convert, errors, PyModel};
//!
//! #[pymethods]
//! impl PyModel {
//!     /// Docstring with a runnable example.
//!     #[pyo3(signature = (q, out=None))]
//!     fn my_algo<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, out: Option<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
//!         errors::guarded("my_algo", || {
//!             let model = self.model()?;                   // ModelRef: derefs to &robodyn::Model
//!             let arr = convert::as_array(q, "q")?;
//!             let qi = self.q_rows(&arr, "q", &model)?;    // (n,) or (N, n), checked, limits
//!             let n = model.nv();
//!             convert::run(py, &model, qi.rows, &[n], out, &[Some(&qi)], |m, d, k, o| {
//!                 robodyn::my_algo(m, d, qi.row(k), o)     // d: this thread's &mut Data
//!             })
//!         })
//!     }
//! }
//! ```
//! Outside `convert::run`, `let mut data = model.data();` lends this thread's `Data` (`&mut data`
//! derefs to `&mut robodyn::Data`) until it is dropped. A method that changes the model builds a
//! new one and installs it with `set_model` (the old one lives on in calls still running).
use pyo3::prelude::*;
use robodyn::Model;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::RwLock;

mod builders;
mod canonical;
mod com;
mod collision;
mod control;
pub(crate) mod convert;
mod derivatives;
mod dynamics;
pub(crate) mod errors;
mod hessian;
mod identification;
mod ik;
mod kinematics;
mod motion;
mod pickle;
mod screws;
pub(crate) mod shared;
mod spatial;
mod state_rows;

// the names the area files use (`crate::err`, `crate::as_array`, `crate::ModelRef`)
#[allow(unused_imports)]
pub(crate) use convert::{array_data, as_array};
#[allow(unused_imports)]
pub(crate) use errors::err;
pub(crate) use shared::ModelRef;

/// a robot model shared read-only between threads; subclassed by `robodyn.Robot`
#[pyclass(subclass, frozen, module = "robodyn._core", name = "Model")]
pub struct PyModel {
    /// the current model (replaced, never mutated in place; locked only to clone the Arc)
    core: RwLock<Option<ModelRef>>,
    /// the id of the current model (0: none), read without a lock by `lease`
    current: AtomicU64,
    /// when true, prismatic joint values outside their limits are rejected
    enforce: AtomicBool,
}

impl PyModel {
    /// a Python `Model` around a core model (used by the builders, and by pickling)
    pub(crate) fn from_model(model: Model) -> PyModel {
        let m = ModelRef::new(model);
        PyModel { current: AtomicU64::new(m.id()), core: RwLock::new(Some(m)), enforce: AtomicBool::new(false) }
    }

    /// the model (a cheap shared handle), or an error if this object was never given one
    #[inline]
    pub(crate) fn model(&self) -> PyResult<ModelRef> {
        let g = self.core.read().unwrap_or_else(|p| p.into_inner());
        match g.as_ref() {
            Some(m) => Ok(m.clone()),
            None => Err(errors::what::<errors::ModelError>(
                "robot",
                "this robot has no model yet: build it with Robot.from_dh, Robot.from_urdf or robodyn.models".into(),
            )),
        }
    }

    /// this thread's Data for the current model, with the model: from the thread's pool without
    /// a lock or a shared counter when it holds one (the single-call fast path), else through
    /// `model()`
    #[inline]
    pub(crate) fn lease(&self) -> PyResult<shared::DataGuard> {
        match shared::lease(self.current.load(Ordering::Acquire)) {
            Some(g) => Ok(g),
            None => Ok(self.model()?.data()),
        }
    }

    /// install a model (calls already running finish with the old one)
    pub(crate) fn install(&self, m: ModelRef) {
        let mut g = self.core.write().unwrap_or_else(|p| p.into_inner());
        self.current.store(m.id(), Ordering::Release);
        *g = Some(m);
    }

    /// install a new model (calls already running finish with the old one)
    pub(crate) fn set_model(&self, model: Model) {
        self.install(ModelRef::new(model));
    }

    /// whether prismatic limits are enforced
    #[inline]
    pub(crate) fn enforce(&self) -> bool {
        self.enforce.load(Ordering::Relaxed)
    }

    /// a joint-space argument (n,) or (N, n), checked, and within the limits when enforced
    pub(crate) fn q_rows<'a>(&self, arr: &'a numpy::PyReadonlyArrayDyn<'_, f64>, what: &str, model: &Model) -> PyResult<convert::Rows<'a>> {
        let qi = convert::joint_shape(arr, what, model)?;
        convert::check_joint_values(what, &qi, model, self.enforce())?;
        Ok(qi)
    }
}

#[pymethods]
impl PyModel {
    #[new]
    #[pyo3(signature = (*_args, **_kwargs))]
    fn py_new(_args: &Bound<'_, pyo3::types::PyTuple>, _kwargs: Option<&Bound<'_, pyo3::types::PyDict>>) -> Self {
        PyModel { core: RwLock::new(None), current: AtomicU64::new(0), enforce: AtomicBool::new(false) }
    }

    /// when True, prismatic joint values outside their limits raise a `robodyn.LimitError`
    /// (default False; revolute joints are never checked here)
    ///
    /// >>> import robodyn as rd
    /// >>> r = rd.models.get("cartesian")
    /// >>> r.enforce_limits
    /// False
    /// >>> r.enforce_limits = True
    /// >>> r.fk([0.5, 0.5, 0.5])[:3, 3]  # m, inside the 1 m axes
    /// array([0.5, 0.5, 0.5])
    /// >>> r.fk([2.0, 0.0, 0.0])
    /// Traceback (most recent call last):
    /// ...
    /// robodyn.LimitError: q1 (prismatic joint 'x'): expected a value in [0, 1] m, got 2 m
    #[getter]
    fn get_enforce_limits(&self) -> bool {
        self.enforce()
    }

    #[setter]
    fn set_enforce_limits(&self, v: bool) {
        self.enforce.store(v, Ordering::Relaxed);
    }

    /// the Python call floor of a single-configuration method (hidden; benches/bench_levels.py):
    /// the same argument parsing, checks, Data lease and (n,) answer (`convert::reused_raw`, as
    /// every single-call fast path) as `fk`'s fast path, and no kernel (the answer is a copy of q)
    fn _noop_q<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        errors::guarded("_noop_q", || {
            let mut lease = self.lease()?;
            let (model, _data) = lease.split();
            let a = convert::fast_q(q, model, self.enforce()).ok_or_else(|| pyo3::exceptions::PyValueError::new_err("_noop_q: q must be a finite float64 (n,) array"))?;
            let (arr, o) = convert::reused_raw(py, &[a.len()])?;
            o.copy_from_slice(a);
            Ok(arr)
        })
    }

    /// the floor of a (q, qd, qdd) method (hidden; benches/bench_levels.py): three argument
    /// parses and checks, the Data lease and an (n,) answer (a copy of qdd), no kernel
    fn _noop_q3<'py>(&self, py: Python<'py>, q: &Bound<'py, PyAny>, qd: &Bound<'py, PyAny>, qdd: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        errors::guarded("_noop_q3", || {
            let mut lease = self.lease()?;
            let (model, _data) = lease.split();
            let n = model.nv();
            match (convert::fast_q(q, model, self.enforce()), convert::fast_vec(qd, n), convert::fast_vec(qdd, n)) {
                (Some(_), Some(_), Some(c)) => {
                    let (arr, o) = convert::reused_raw(py, &[n])?;
                    o.copy_from_slice(c);
                    Ok(arr)
                }
                _ => Err(pyo3::exceptions::PyValueError::new_err("_noop_q3: q, qd, qdd must be finite float64 (n,) arrays")),
            }
        })
    }

    /// the kernel alone of a single-configuration method (hidden; benches/bench_levels.py): the
    /// best of 5 rounds of `reps` back-to-back core calls on this thread's Data, in ns per call,
    /// with the default options of the Python method. `method`: "fk", "jacobian",
    /// "inverse_dynamics", "mass_matrix" or "forward_dynamics"; also "rnea_derivatives" and
    /// "regressor" (rigid bodies: friction off, as benches/bench_levels.py calls them); q, qd,
    /// qdd: (n,) float64
    #[pyo3(signature = (method, q, qd, qdd, reps=20000))]
    fn _kernel_ns(&self, method: &str, q: Vec<f64>, qd: Vec<f64>, qdd: Vec<f64>, reps: usize) -> PyResult<f64> {
        use robodyn::dynamics::options::DynOptions;
        errors::guarded("_kernel_ns", || {
            let model = self.model()?;
            let n = model.nv();
            if q.len() != n || qd.len() != n || qdd.len() != n {
                return Err(pyo3::exceptions::PyValueError::new_err(format!("_kernel_ns: q, qd, qdd: expected ({n},) each")));
            }
            let mut data = model.data();
            let opts = DynOptions::new(&model);
            let rigid = robodyn::identification::RegressorOptions::rigid(&model);
            let mut reg_work = robodyn::identification::RegressorWork::new(&model);
            let mut deriv_work = robodyn::dynamics::derivatives::DerivWork::new(&model);
            let deriv_opts = DynOptions { friction: false, ..DynOptions::new(&model) };
            let p = robodyn::identification::param_count(n, &rigid);
            let mut out = vec![0.0; (6 * n + n * n + 16).max(2 * n * n).max(n * p)];
            let mut call = |o: &mut [f64]| -> PyResult<()> {
                match method {
                    "fk" => robodyn::kinematics::fk::tool_pose(&model, &mut data, &q).write_row_major(&mut o[..16]),
                    "jacobian" => robodyn::kinematics::jacobian::jacobian_row_major(&model, &mut data, &q, robodyn::kinematics::jacobian::Frame::Base, &mut o[..6 * n]),
                    "inverse_dynamics" => robodyn::dynamics::rnea::inverse_dynamics(&model, &mut data, &q, &qd, &qdd, &opts, None, &mut o[..n]),
                    "mass_matrix" => robodyn::dynamics::crba::mass_matrix_row_major(&model, &mut data, &q, true, &mut o[..n * n]),
                    "forward_dynamics" => robodyn::dynamics::aba::forward_dynamics(&model, &mut data, &q, &qd, &qdd, &opts, None, &mut o[..n]).map_err(errors::err)?,
                    "rnea_derivatives" => {
                        let (a, b) = o[..2 * n * n].split_at_mut(n * n);
                        robodyn::dynamics::derivatives::rnea_derivatives(&model, &mut data, &mut deriv_work, &q, &qd, &qdd, &deriv_opts, a, b, None)
                    }
                    "regressor" => robodyn::identification::regressor(&model, &mut reg_work, &q, &qd, &qdd, &rigid, &mut o[..n * p]).map_err(errors::err)?,
                    _ => return Err(pyo3::exceptions::PyValueError::new_err(format!("_kernel_ns: unknown method {method:?}"))),
                }
                Ok(())
            };
            let mut best = f64::INFINITY;
            for _ in 0..5 {
                let t0 = std::time::Instant::now();
                for _ in 0..reps.max(1) {
                    call(std::hint::black_box(&mut out))?;
                }
                best = best.min(t0.elapsed().as_secs_f64() * 1e9 / reps.max(1) as f64);
            }
            Ok(best)
        })
    }

    /// take the model of another `Model` object (shared: models are read-only)
    fn _set_core(&self, other: PyRef<'_, PyModel>) -> PyResult<()> {
        self.install(other.model()?);
        Ok(())
    }

    /// a copy of the core model as a new `_core.Model`
    fn _core_copy(&self) -> PyResult<PyModel> {
        Ok(PyModel::from_model((*self.model()?).clone()))
    }
}

/// The SIMD level the numerical kernels run at: ``"avx512"``, ``"avx2"`` or ``"scalar"``.
///
/// The best level this CPU has (AVX-512 F/DQ/VL: 8 lanes; AVX2 + FMA: 4 lanes; otherwise the
/// portable 4-lane code without fused multiply-adds, which is also what ARM builds run), capped by
/// the environment variable ``ROBODYN_SIMD=scalar|avx2|avx512``, read once when the first kernel
/// runs (set it before starting Python). A level above the CPU's runs the CPU's; any other value
/// is ignored with a warning on stderr naming the accepted values. Results agree between levels
/// to round-off (fused multiply-adds round once, so the levels may differ in the last bits).
///
/// >>> import robodyn as rd
/// >>> rd.simd_level() in ("scalar", "avx2", "avx512")
/// True
#[pyfunction]
fn simd_level() -> &'static str {
    robodyn::simd::level().name()
}

/// Stop every robodyn batch call running now, on any thread: each raises KeyboardInterrupt at its
/// next check (within about 20 ms plus one chunk). Calls started afterwards run normally.
/// robodyn.distributed's SIGINT hook calls it, so Ctrl-C also stops the Dask workers' blocks.
#[pyfunction]
fn _cancel_running() {
    convert::cancel_running()
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyModel>()?;
    errors::register(m)?;
    spatial::register(m)?;
    builders::register(m)?;
    pickle::register(m)?;
    screws::register(m)?;
    control::register(m)?;
    m.add_function(wrap_pyfunction!(simd_level, m)?)?;
    m.add_function(wrap_pyfunction!(_cancel_running, m)?)?;
    collision::register(m)?;
    motion::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
