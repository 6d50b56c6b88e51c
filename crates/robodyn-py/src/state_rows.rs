//! One state or a batch of states through a per-row function, for the bindings files that mirror
//! `kinematics::com`, `kinematics::hessian` and `dynamics::derivatives` (com.rs, hessian.rs,
//! derivatives.rs): `state_run` (the fast path for float64 vectors, else `state_eval`), per-thread
//! `Scratch` buffers, `gravity_of`, `tuple`. A batch runs in parallel with the GIL released.
use crate::convert::{fast_vec as fast_vector, joint_rows as read_joint_input, new_array, Rows as JointInput};
use crate::errors;
use crate::{array_data, as_array, err, PyModel};
use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;
use rayon::prelude::*;
use robodyn::dynamics::derivatives::DerivWork;
use robodyn::math::Vec3;
use robodyn::{Data, Model};
use std::cell::RefCell;
use std::sync::Mutex;

/// per-thread scratch of these algorithms, sized for one model (reused across calls)
pub(crate) struct Scratch {
    pub(crate) n: usize,
    pub(crate) work: DerivWork,
    pub(crate) v3: Vec<Vec3>,
    pub(crate) m: Vec<f64>,
    pub(crate) jac: Vec<f64>,
    pub(crate) hess: Vec<f64>,
}

impl Scratch {
    fn new(model: &Model) -> Scratch {
        let n = model.nv();
        Scratch { n, work: DerivWork::new(model), v3: vec![Vec3::zeros(); n], m: vec![0.0; n], jac: vec![0.0; 6 * n], hess: vec![0.0; 6 * n * n] }
    }
}

thread_local! {
    static SCRATCH: RefCell<Option<Scratch>> = const { RefCell::new(None) };
}

/// run `f` with this thread's scratch for `model`
fn with_scratch<R>(model: &Model, f: impl FnOnce(&mut Scratch) -> R) -> R {
    SCRATCH.with(|c| {
        let mut g = c.borrow_mut();
        if g.as_ref().map(|s| s.n) != Some(model.nv()) {
            *g = Some(Scratch::new(model));
        }
        f(g.as_mut().unwrap())
    })
}

/// the per-row evaluation: inputs (one slice per argument), outputs (one slice per result)
pub(crate) type RowFn<'a> = dyn Fn(&Model, &mut Data, &mut Scratch, &[&[f64]], &mut [&mut [f64]]) -> robodyn::Result<()> + Sync + 'a;

/// evaluate `f` on one state or a batch of states: `inputs` are joint-space arguments of equal
/// batch size, `shapes` the per-row shape of each result; answers one array per result
fn eval<'py>(py: Python<'py>, model: &Model, data: &mut Data, inputs: &[JointInput<'_>], names: &[&str], shapes: &[&[usize]], f: &RowFn<'_>) -> PyResult<Vec<Bound<'py, PyArrayDyn<f64>>>> {
    let n = model.nv();
    let rows = inputs[0].rows;
    for (i, x) in inputs.iter().enumerate().skip(1) {
        if x.rows != rows {
            let show = |r: Option<usize>| r.map_or(format!("({n},)"), |r| format!("({r}, {n})"));
            let (expected, got) = (show(rows), show(x.rows));
            return Err(crate::errors::shape(names[i], expected.clone(), got.clone(), format!("{}: expected shape {expected} to match {}, got {got}", names[i], names[0])));
        }
    }
    let lens: Vec<usize> = shapes.iter().map(|s| s.iter().product()).collect();
    let outs: Vec<Bound<'py, PyArrayDyn<f64>>> = shapes.iter().map(|s| new_array(py, rows, s)).collect();
    match rows {
        None => {
            let mut views: Vec<_> = outs.iter().map(|o| unsafe { o.as_array_mut() }).collect();
            let mut slices: Vec<&mut [f64]> = views.iter_mut().map(|v| v.as_slice_mut().unwrap()).collect();
            let ins: Vec<&[f64]> = inputs.iter().map(|x| &x.data[..]).collect();
            with_scratch(model, |s| f(model, data, s, &ins, &mut slices)).map_err(err)?;
        }
        Some(r) => {
            // rows written straight into the arrays in parallel (GIL released), chunks of rows so
            // that each task makes its Data once; the rows of different tasks are disjoint
            let ptrs: Vec<usize> = outs.iter().map(|o| o.data() as usize).collect();
            let first: Mutex<Option<(usize, robodyn::Error)>> = Mutex::new(None);
            let chunk = (r / (4 * rayon::current_num_threads().max(1))).clamp(8, 1024);
            let nchunks = r.div_ceil(chunk);
            crate::convert::interruptible(py, |stop| {
                (0..nchunks).into_par_iter().for_each_init(
                    || Data::new(model),
                    |d, c| {
                        for k in c * chunk..((c + 1) * chunk).min(r) {
                            if crate::convert::stopped(stop) {
                                return;
                            }
                            let ins: [&[f64]; 3] = std::array::from_fn(|a| if a < inputs.len() { &inputs[a].data[k * n..(k + 1) * n] } else { &[][..] });
                            // SAFETY: row k of output a is lens[a] values inside that array, written by this task only
                            let mut parts: [&mut [f64]; 3] = std::array::from_fn(|a| {
                                if a < lens.len() {
                                    unsafe { std::slice::from_raw_parts_mut((ptrs[a] as *mut f64).add(k * lens[a]), lens[a]) }
                                } else {
                                    <&mut [f64]>::default()
                                }
                            });
                            if let Err(e) = with_scratch(model, |s| f(model, d, s, &ins[..inputs.len()], &mut parts[..lens.len()])) {
                                let mut g = first.lock().unwrap();
                                if g.as_ref().is_none_or(|(r, _)| k < *r) {
                                    *g = Some((k, e));
                                }
                            }
                        }
                    },
                )
            })?;
            if let Some((k, e)) = first.into_inner().unwrap() {
                return Err(errors::at_row(e, k));
            }
        }
    }
    Ok(outs)
}

/// gravity argument: None -> the model's gravity
pub(crate) fn gravity_of(model: &Model, g: Option<&Bound<'_, PyAny>>) -> PyResult<Vec3> {
    match g {
        Some(o) if !o.is_none() => {
            let a = as_array(o, "gravity")?;
            let (d, shape) = array_data(&a);
            if shape != [3] || d.iter().any(|v| !v.is_finite()) {
                return Err(errors::shape("gravity", "3 finite values", format!("{shape:?}"), format!("gravity: expected 3 finite values (base frame, m/s^2), got shape {shape:?}")));
            }
            Ok(Vec3::new(d[0], d[1], d[2]))
        }
        _ => Ok(model.gravity),
    }
}

/// two arrays as a Python tuple
pub(crate) fn tuple<'py>(py: Python<'py>, v: Vec<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
    Ok(pyo3::types::PyTuple::new(py, v)?.into_any())
}

/// one state whose arguments are float64 vectors read in place: no batch machinery
fn single<'py, const I: usize, const O: usize>(py: Python<'py>, model: &Model, data: &mut Data, ins: [&[f64]; I], shapes: [&[usize]; O], f: &RowFn<'_>) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let mut objs: [Option<Bound<'py, PyAny>>; O] = std::array::from_fn(|_| None);
    let mut outs: [&mut [f64]; O] = std::array::from_fn(|_| <&mut [f64]>::default());
    for k in 0..O {
        let (o, d) = crate::convert::reused_raw(py, shapes[k])?;
        objs[k] = Some(o);
        outs[k] = d;
    }
    with_scratch(model, |s| f(model, data, s, &ins, &mut outs)).map_err(err)?;
    Ok(objs.into_iter().map(|o| o.unwrap()).collect())
}

impl PyModel {
    /// one state or a batch: the fast path when every argument is a float64 vector of n values
    pub(crate) fn state_run<'py, const I: usize, const O: usize>(&self, py: Python<'py>, args: [(&Bound<'py, PyAny>, &str); I], shapes: [&[usize]; O], f: &RowFn<'_>) -> PyResult<Vec<Bound<'py, PyAny>>> {
        if !self.enforce() {
            // this thread's pooled Data without the model's lock (`PyModel::lease`)
            let mut lease = self.lease()?;
            let (model_ref, data) = lease.split();
            let model: &Model = model_ref;
            let n = model.nv();
            let fast: [Option<&[f64]>; I] = std::array::from_fn(|k| fast_vector(args[k].0, n));
            if fast.iter().all(|x| x.is_some()) {
                return single(py, model, data, fast.map(|x| x.unwrap()), shapes, f);
            }
        }
        Ok(self.state_eval(py, &args, &shapes, f)?.into_iter().map(|a| a.into_any()).collect())
    }

    /// read joint-space arguments and run `eval`
    pub(crate) fn state_eval<'py>(&self, py: Python<'py>, args: &[(&Bound<'py, PyAny>, &str)], shapes: &[&[usize]], f: &RowFn<'_>) -> PyResult<Vec<Bound<'py, PyArrayDyn<f64>>>> {
        let enforce = self.enforce();
        let model_ref = self.model()?;
        let model: &Model = &model_ref;
        let mut data_guard = model_ref.data();
        let data: &mut Data = &mut data_guard;
        let n = model.nv();
        let arrays = args.iter().map(|(a, name)| as_array(a, name)).collect::<PyResult<Vec<_>>>()?;
        let inputs = arrays.iter().zip(args).map(|(a, (_, name))| read_joint_input(a, name, model)).collect::<PyResult<Vec<_>>>()?;
        if enforce {
            for row in inputs[0].data.chunks(n) {
                model.check_prismatic_limits(row).map_err(err)?;
            }
        }
        let names: Vec<&str> = args.iter().map(|a| a.1).collect();
        eval(py, model, data, &inputs, &names, shapes, f)
    }
}
