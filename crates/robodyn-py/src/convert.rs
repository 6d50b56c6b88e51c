//! The one conversion layer between Python objects and the core: every method reads its
//! arguments, makes its output arrays and runs its batches through these functions.
//!
//! - inputs: `fast_vec` (a float64 vector read in place, the single-call fast path),
//!   `as_array` + `array_data` (anything numpy converts), `joint_rows` / `fixed_rows` (one row
//!   `(len,)` or a batch `(N, len)`, shape and finiteness checked), `opt_vec`, `vec3_arg`,
//!   `se3_arg`, `read_poses`, `read_pose`;
//! - outputs: `new_raw` (a fresh uninitialised array), `reused_raw` (the same, or a kept array
//!   the caller has dropped: the single-call fast paths), `output` (a fresh array or the caller's
//!   `out=`), `write_row_major`;
//! - batches: `par_rows` (rows in parallel with the GIL released, pooled `Data` per worker, the
//!   error of the lowest failing row), `run` (one row here, a batch in parallel);
//! - `check_limits` for `enforce_limits`.
//!
//! Errors are the typed exceptions of `errors.rs`; joints are named q1..qn in messages, array
//! positions as numpy indexes them (`q[1, 3]`).
use crate::errors::{self, err};
use crate::shared::ModelRef;
use numpy::{npyffi, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::prelude::*;
use rayon::prelude::*;
use robodyn::math::{Se3, Vec3};
use robodyn::{Data, Error, Model};
use std::borrow::Cow;
use std::sync::atomic::{AtomicBool, AtomicPtr, AtomicU64, Ordering};
use std::sync::Mutex;

// ---------------------------------------------------------------- numpy handles

/// numpy's ndarray type and the float64 dtype, looked up once (the dtype is a singleton that
/// numpy never frees)
static ARRAY_TYPE: AtomicPtr<pyo3::ffi::PyTypeObject> = AtomicPtr::new(std::ptr::null_mut());
static F64_DESCR: AtomicPtr<npyffi::PyArray_Descr> = AtomicPtr::new(std::ptr::null_mut());

#[inline(always)]
fn array_type(py: Python<'_>) -> *mut pyo3::ffi::PyTypeObject {
    let t = ARRAY_TYPE.load(Ordering::Relaxed);
    if !t.is_null() {
        return t;
    }
    let t = unsafe { npyffi::PY_ARRAY_API.get_type_object(py, npyffi::NpyTypes::PyArray_Type) };
    ARRAY_TYPE.store(t, Ordering::Relaxed);
    t
}

#[inline(always)]
fn f64_descr(py: Python<'_>) -> *mut npyffi::PyArray_Descr {
    let d = F64_DESCR.load(Ordering::Relaxed);
    if !d.is_null() {
        return d;
    }
    // a new reference, kept for the life of the process
    let d = unsafe { npyffi::PY_ARRAY_API.PyArray_DescrFromType(py, npyffi::NPY_TYPES::NPY_DOUBLE as std::os::raw::c_int) };
    F64_DESCR.store(d, Ordering::Relaxed);
    d
}

// ---------------------------------------------------------------- inputs

/// a C-contiguous, aligned, native float64 ndarray (exactly that type) of shape (len,) with
/// finite values, read in place (None: use the general path, which also reports the errors).
/// The checks read numpy's array struct directly. Safe: the GIL is held and the slice is dropped
/// before the call returns (callers that release the GIL copy first).
#[inline(always)]
pub(crate) fn fast_vec<'a>(obj: &'a Bound<'_, PyAny>, len: usize) -> Option<&'a [f64]> {
    let p = obj.as_ptr();
    unsafe {
        if pyo3::ffi::Py_TYPE(p) != array_type(obj.py()) {
            return None;
        }
        let a = p as *const npyffi::PyArrayObject;
        const NEED: std::os::raw::c_int = npyffi::NPY_ARRAY_C_CONTIGUOUS | npyffi::NPY_ARRAY_ALIGNED;
        if (*a).nd != 1 || *(*a).dimensions != len as npyffi::npy_intp || (*a).flags & NEED != NEED {
            return None;
        }
        let d = (*a).descr;
        if (*d).type_num != npyffi::NPY_TYPES::NPY_DOUBLE as std::os::raw::c_int || (*d).byteorder == b'>' as std::os::raw::c_char {
            return None;
        }
        let s = std::slice::from_raw_parts((*a).data as *const f64, len);
        if s.iter().all(|v| v.is_finite()) {
            Some(s)
        } else {
            None
        }
    }
}

/// the fast path for one configuration, also within the prismatic limits when `enforce`
#[inline(always)]
pub(crate) fn fast_q<'a>(obj: &'a Bound<'_, PyAny>, model: &Model, enforce: bool) -> Option<&'a [f64]> {
    let s = fast_vec(obj, model.nv())?;
    if enforce && model.check_prismatic_limits(s).is_err() {
        return None; // the general path reports the error
    }
    Some(s)
}

/// an f64 array view of `obj` (numpy array or anything numpy can convert to numbers); None, a
/// string, a ragged list, complex numbers and non-numeric objects are a `ShapeError` naming `what`
pub(crate) fn as_array<'py>(obj: &Bound<'py, PyAny>, what: &str) -> PyResult<PyReadonlyArrayDyn<'py, f64>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(a.readonly());
    }
    let py = obj.py();
    let got = describe(obj);
    let bad = |why: &str| errors::shape(what, "an array of numbers", got.clone(), format!("{what}: expected an array of numbers, got {got}{why}"));
    if obj.is_none() || obj.is_instance_of::<pyo3::types::PyString>() || obj.is_instance_of::<pyo3::types::PyBytes>() {
        return Err(bad(""));
    }
    let np = py.import("numpy")?;
    // first as numpy reads it (a ragged list fails here), then by the kind of its values
    let conv = np.call_method1("asarray", (obj,)).map_err(|_| bad(" (rows of different lengths, or values that are not numbers)"))?;
    let kind: String = conv.getattr("dtype")?.getattr("kind")?.extract()?;
    match kind.as_str() {
        // complex input: numpy would drop the imaginary parts silently
        "c" => return Err(errors::shape(what, "real numbers", "a complex array", format!("{what}: expected real numbers, got a complex array"))),
        "b" | "i" | "u" | "f" | "O" => {}
        _ => return Err(bad(&format!(" (values of numpy kind '{kind}', not numbers)"))),
    }
    let conv = conv.call_method1("astype", (np.getattr("float64")?,)).map_err(|_| bad(" (values that are not numbers)"))?;
    let arr = conv.cast_into::<PyArrayDyn<f64>>().map_err(|_| bad(" (could not convert to a float array)"))?;
    Ok(arr.readonly())
}

/// what a person calls a Python value in a message: "None", "a str 'abc'", "a list"
pub(crate) fn describe(obj: &Bound<'_, PyAny>) -> String {
    if obj.is_none() {
        return "None".into();
    }
    let t = obj.get_type().name().map(|s| s.to_string()).unwrap_or_default();
    match obj.cast::<pyo3::types::PyString>() {
        Ok(s) => {
            let s = s.to_string();
            let short: String = s.chars().take(20).collect();
            format!("a str '{short}{}'", if s.chars().count() > 20 { "..." } else { "" })
        }
        Err(_) => format!("a {t}"),
    }
}

/// a real number (a Python int or float, a numpy scalar or 0-d array), inf and NaN included:
/// None, strings and anything else are a `ShapeError` naming `what`
pub(crate) fn number(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    let v = if obj.is_none() || obj.is_instance_of::<pyo3::types::PyString>() || obj.is_instance_of::<pyo3::types::PyBytes>() {
        None
    } else {
        obj.extract::<f64>().ok()
    };
    v.ok_or_else(|| {
        let got = describe(obj);
        errors::shape(what, "a number", got.clone(), format!("{what}: expected a number, got {got}"))
    })
}

/// a finite real number (`number`; NaN and inf a `NonFiniteError` naming `what`)
pub(crate) fn real(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<f64> {
    let v = number(obj, what)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(errors::non_finite(what, 0, v, format!("{what} must be finite, got {v}")))
    }
}

/// a whole number in `lo..=hi` (a Python int or numpy integer): a float, None or a string is a
/// `ShapeError`, an integer outside the range (however large) a `RangeError` naming `what` and the
/// range
pub(crate) fn count(obj: &Bound<'_, PyAny>, what: &str, lo: u64, hi: u64) -> PyResult<u64> {
    let range = || errors::what::<errors::RangeError>(what, format!("{what}: expected a whole number in [{lo}, {hi}], got {}", obj.str().map(|s| s.to_string()).unwrap_or_default()));
    let not_whole = || {
        let got = describe(obj);
        errors::shape(what, "a whole number", got.clone(), format!("{what}: expected a whole number in [{lo}, {hi}], got {got}"))
    };
    if obj.is_instance_of::<pyo3::types::PyBool>() || obj.is_instance_of::<pyo3::types::PyFloat>() || obj.is_none() || obj.is_instance_of::<pyo3::types::PyString>() {
        return Err(not_whole());
    }
    match obj.extract::<i128>() {
        Ok(v) if v >= lo as i128 && v <= hi as i128 => Ok(v as u64),
        Ok(_) => Err(range()),
        // an int beyond i128 (OverflowError), or something without __index__
        Err(e) if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) => Err(range()),
        Err(_) => Err(not_whole()),
    }
}

/// a finite real number in `[lo, hi]` (`real`, then the range: a `RangeError` naming it)
pub(crate) fn real_in(obj: &Bound<'_, PyAny>, what: &str, lo: f64, hi: f64, unit: &str) -> PyResult<f64> {
    let v = real(obj, what)?;
    if v >= lo && v <= hi {
        Ok(v)
    } else {
        Err(errors::what::<errors::RangeError>(what, format!("{what}: expected a value in [{lo:e}, {hi:e}]{unit}, got {v:e}{unit}")))
    }
}

/// a list of column indices, each in `0..len` (None -> None)
pub(crate) fn indices(obj: Option<&Bound<'_, PyAny>>, what: &str, len: usize) -> PyResult<Option<Vec<usize>>> {
    let Some(o) = obj.filter(|o| !o.is_none()) else { return Ok(None) };
    let not_list = || {
        let got = describe(o);
        errors::shape(what, "a list of whole numbers", got.clone(), format!("{what}: expected a list of whole numbers, got {got}"))
    };
    if o.is_instance_of::<pyo3::types::PyString>() {
        return Err(not_list());
    }
    let mut v = Vec::new();
    for x in o.try_iter().map_err(|_| not_list())? {
        let x = x?;
        if len == 0 {
            return Err(errors::what::<errors::RangeError>(what, format!("{what}: there are no columns to choose from, got index {}", x.str().map(|s| s.to_string()).unwrap_or_default())));
        }
        v.push(count(&x, what, 0, len as u64 - 1)? as usize);
    }
    Ok(Some(v))
}

/// a switch: True or False (Python or numpy bools); None or absent -> `default`; anything else is a
/// `ShapeError` naming `what`
pub(crate) fn flag(obj: Option<&Bound<'_, PyAny>>, what: &str, default: bool) -> PyResult<bool> {
    match obj {
        None => Ok(default),
        Some(o) if o.is_none() => Ok(default),
        Some(o) => o.extract::<bool>().map_err(|_| {
            let got = describe(o);
            errors::shape(what, "True or False", got.clone(), format!("{what}: expected True or False, got {got}"))
        }),
    }
}

/// a vector of exactly `len` finite values (None is refused: see `opt_vec` for optional ones)
pub(crate) fn need_vec(obj: &Bound<'_, PyAny>, what: &str, len: usize) -> PyResult<Vec<f64>> {
    if obj.is_none() {
        return Err(errors::shape(what, format!("({len},)"), "None", format!("{what}: expected {len} numbers, got None")));
    }
    Ok(opt_vec(Some(obj), what, len)?.unwrap_or_default())
}

/// a contiguous copy or view of an array's data, with its shape
pub(crate) fn array_data<'a>(a: &'a PyReadonlyArrayDyn<'_, f64>) -> (Cow<'a, [f64]>, Vec<usize>) {
    let shape = a.shape().to_vec();
    // as_slice also accepts Fortran order (memory order): only a C-ordered array is used in place
    match a.as_slice() {
        Ok(s) if a.is_c_contiguous() => (Cow::Borrowed(s), shape),
        _ => (Cow::Owned(a.as_array().iter().copied().collect()), shape),
    }
}

/// an input of `len` values per row: one row (len,) -> rows None, or a batch (N, len)
pub(crate) struct Rows<'a> {
    pub data: Cow<'a, [f64]>,
    pub rows: Option<usize>,
    pub len: usize,
}

impl Rows<'_> {
    /// row k (the only row for a single input, whatever k)
    #[inline]
    pub fn row(&self, k: usize) -> &[f64] {
        match self.rows {
            None => &self.data,
            Some(_) => &self.data[k * self.len..(k + 1) * self.len],
        }
    }

    /// a single row of `len` zeros, used for every row of a batch
    pub fn zeros(len: usize) -> Rows<'static> {
        Rows { data: Cow::Owned(vec![0.0; len]), rows: None, len }
    }

    /// the rows r0..r0+m of a batch with their stride (stride 0: one row for all)
    #[inline]
    pub fn rows_from(&self, r0: usize, m: usize) -> (&[f64], usize) {
        match self.rows {
            Some(_) => (&self.data[r0 * self.len..(r0 + m) * self.len], self.len),
            None => (&self.data[..self.len], 0),
        }
    }
}

/// "(len,)" or "(rows, len)"
fn show_shape(rows: Option<usize>, len: usize) -> String {
    match rows {
        None => format!("({len},)"),
        Some(r) => format!("({r}, {len})"),
    }
}

/// the first non-finite value, reported as a person reads it: "q3 is NaN (q[2])", or
/// "q4 is inf in row 1 (q[1, 3])" for a batch; `label` false: "f_tool[1, 3] is inf"
fn check_rows_finite(what: &str, data: &[f64], len: usize, batched: bool, label: bool) -> PyResult<()> {
    // a branch-free (vectorised) scan first; the position only when something is wrong
    if all_finite(data) {
        return Ok(());
    }
    let i = data.iter().position(|v| !v.is_finite()).unwrap_or(0);
    let (r, c, v) = (i / len.max(1), i % len.max(1), data[i]);
    let v_text = if v.is_nan() { "NaN".to_string() } else { v.to_string() };
    let at = if batched { format!("{what}[{r}, {c}]") } else { format!("{what}[{c}]") };
    let msg = match (label, batched) {
        (true, false) => format!("{what}{} is {v_text} ({at}; values must be finite)", c + 1),
        (true, true) => format!("{what}{} is {v_text} in row {r} ({at}; values must be finite)", c + 1),
        (false, _) => format!("{at} is {v_text} (values must be finite)"),
    };
    Err(errors::non_finite(what, i, v, msg))
}

/// a joint-space argument (n,) or (N, n), shape and values checked
pub(crate) fn joint_rows<'a>(arr: &'a PyReadonlyArrayDyn<'_, f64>, what: &str, model: &Model) -> PyResult<Rows<'a>> {
    let r = joint_shape(arr, what, model)?;
    check_rows_finite(what, &r.data, r.len, r.rows.is_some(), true)?;
    Ok(r)
}

/// a joint-space argument (n,) or (N, n), its shape checked but not its values: for batches that
/// check them chunk by chunk as they run (`par_checked`)
pub(crate) fn joint_shape<'a>(arr: &'a PyReadonlyArrayDyn<'_, f64>, what: &str, model: &Model) -> PyResult<Rows<'a>> {
    let n = model.nv();
    let (data, shape) = array_data(arr);
    let rows = match shape.as_slice() {
        [k] if *k == n => None,
        [r, k] if *k == n => Some(*r),
        _ => {
            let expected = format!("({n},) or (N, {n})");
            return Err(errors::shape(what, expected.clone(), format!("{shape:?}"), format!("{what}: expected shape {expected} for this {n}-DOF robot, got {shape:?}")));
        }
    };
    Ok(Rows { data, rows, len: n })
}

/// the checks `joint_rows` and `check_limits` make on the values of a joint-space argument
/// (finite, then within the prismatic limits when `enforce`)
pub(crate) fn check_joint_values(what: &str, q: &Rows<'_>, model: &Model, enforce: bool) -> PyResult<()> {
    check_rows_finite(what, &q.data, q.len, q.rows.is_some(), true)?;
    check_limits(enforce, model, q)
}

/// an argument of `len` values per row (len,) or (N, len), a batch matching `q_rows`;
/// `meaning` explains the values in the shape error
pub(crate) fn fixed_rows<'a>(arr: &'a PyReadonlyArrayDyn<'_, f64>, what: &str, len: usize, q_rows: Option<usize>, meaning: &str) -> PyResult<Rows<'a>> {
    let (data, shape) = array_data(arr);
    let rows = match shape.as_slice() {
        [k] if *k == len => None,
        [r, k] if *k == len => Some(*r),
        _ => {
            let expected = format!("({len},) or (N, {len})");
            return Err(errors::shape(what, expected.clone(), format!("{shape:?}"), format!("{what}: expected shape {expected} ({meaning}), got {shape:?}")));
        }
    };
    check_rows_finite(what, &data, len, rows.is_some(), false)?;
    // a batch of these goes with a batch of states of the same length
    if let (Some(r), true) = (rows, rows != q_rows) {
        let expected = format!("({len},) or ({}, {len})", q_rows.map_or("N".into(), |r| r.to_string()));
        return Err(errors::shape(what, expected.clone(), format!("({r}, {len})"), format!("{what}: expected shape {expected} to match q, got ({r}, {len})")));
    }
    Ok(Rows { data, rows, len })
}

/// the common batch size of several inputs (None: all single); an error names the mismatch
pub(crate) fn same_rows(names: &[&str], inputs: &[&Rows<'_>]) -> PyResult<Option<usize>> {
    let first = inputs[0].rows;
    for (name, i) in names.iter().zip(inputs).skip(1) {
        if i.rows != first {
            let (expected, got) = (show_shape(first, i.len), show_shape(i.rows, i.len));
            return Err(errors::shape(name, expected.clone(), got.clone(), format!("{name}: expected shape {expected} to match {}, got {got}; inputs must have the same shape", names[0])));
        }
    }
    Ok(first)
}

/// check the prismatic limits on every row of q when `enforce` (a `LimitError` naming the row)
pub(crate) fn check_limits(enforce: bool, model: &Model, q: &Rows<'_>) -> PyResult<()> {
    if enforce {
        for (k, row) in q.data.chunks(model.nv()).enumerate() {
            model.check_prismatic_limits(row).map_err(|e| if q.rows.is_some() { errors::at_row(e, k) } else { err(e) })?;
        }
    }
    Ok(())
}

/// an optional vector of exactly `len` finite values (None or Python None -> None)
pub(crate) fn opt_vec(obj: Option<&Bound<'_, PyAny>>, what: &str, len: usize) -> PyResult<Option<Vec<f64>>> {
    let o = match obj {
        Some(o) if !o.is_none() => o,
        _ => return Ok(None),
    };
    if let Some(s) = fast_vec(o, len) {
        return Ok(Some(s.to_vec()));
    }
    let a = as_array(o, what)?;
    let (d, shape) = array_data(&a);
    if d.len() != len || shape.len() != 1 {
        return Err(errors::shape(what, format!("({len},)"), format!("{shape:?}"), format!("{what}: expected shape ({len},) ({len} values), got {shape:?}")));
    }
    check_rows_finite(what, &d, len, false, false)?;
    Ok(Some(d.into_owned()))
}

/// a vector argument of exactly `len` values, not checked for finiteness (limits may be
/// infinite); None or Python None -> `default` repeated
pub(crate) fn vec_or(obj: Option<&Bound<'_, PyAny>>, what: &str, len: usize, default: f64) -> PyResult<Vec<f64>> {
    let o = match obj {
        Some(o) if !o.is_none() => o,
        _ => return Ok(vec![default; len]),
    };
    let a = as_array(o, what)?;
    let (d, shape) = array_data(&a);
    if d.len() != len {
        return Err(errors::shape(what, format!("{len} values"), format!("{shape:?}"), format!("{what}: expected {len} values, got shape {shape:?}")));
    }
    Ok(d.into_owned())
}

/// a 3-vector argument (None -> `default`)
pub(crate) fn vec3_arg(obj: Option<&Bound<'_, PyAny>>, what: &str, default: Vec3, meaning: &str) -> PyResult<Vec3> {
    let o = match obj {
        Some(o) if !o.is_none() => o,
        _ => return Ok(default),
    };
    if let Some(s) = fast_vec(o, 3) {
        return Ok(Vec3::new(s[0], s[1], s[2]));
    }
    let a = as_array(o, what)?;
    let (d, shape) = array_data(&a);
    if d.len() != 3 || shape.len() != 1 {
        return Err(errors::shape(what, "(3,)", format!("{shape:?}"), format!("{what}: expected shape (3,) ({meaning}), got {shape:?}")));
    }
    check_rows_finite(what, &d, 3, false, false)?;
    Ok(Vec3::new(d[0], d[1], d[2]))
}

/// a homogeneous transform argument (None -> identity)
pub(crate) fn se3_arg(obj: Option<&Bound<'_, PyAny>>, what: &str) -> PyResult<Se3> {
    match obj {
        Some(o) if !o.is_none() => Ok(read_poses(o, what, false)?.0[0]),
        _ => Ok(Se3::identity()),
    }
}

/// a (4, 4) pose, or a (N, 4, 4) batch of poses when `batch_ok`, each checked to be rigid
pub(crate) fn read_poses(obj: &Bound<'_, PyAny>, what: &str, batch_ok: bool) -> PyResult<(Vec<Se3>, bool)> {
    let a = as_array(obj, what)?;
    let (d, shape) = array_data(&a);
    let (rows, batched) = match shape.as_slice() {
        [4, 4] => (1, false),
        [k, 4, 4] if batch_ok => (*k, true),
        _ => {
            let expected = if batch_ok { "(4, 4) or (N, 4, 4)" } else { "(4, 4)" };
            return Err(errors::shape(what, expected, format!("{shape:?}"), format!("{what}: expected a 4x4 homogeneous transform{}, got shape {shape:?}", if batch_ok { " or a batch (N, 4, 4)" } else { "" })));
        }
    };
    let mut out = Vec::with_capacity(rows);
    for k in 0..rows {
        let at = if batched { format!("[{k}]") } else { String::new() };
        check_rows_finite(&format!("{what}{at}"), &d[16 * k..16 * k + 16], 16, false, false)?;
        let t = Se3::from_row_major(&d[16 * k..16 * k + 16]).map_err(|e| {
            let msg = format!("{what}{at}: {e} (a rigid transform [R p; 0 0 0 1] with R a rotation is expected)");
            match e {
                Error::NotRotation { .. } => errors::what::<errors::RotationError>(what, msg),
                _ => errors::what::<errors::RangeError>(what, msg),
            }
        })?;
        out.push(t);
    }
    Ok((out, batched))
}

/// one pose: a C-contiguous float64 (4, 4) array read in place, else the checked general path;
/// `batch_hint` names the call to use for a batch
pub(crate) fn read_pose(obj: &Bound<'_, PyAny>, what: &str, batch_hint: &str) -> PyResult<Se3> {
    if let Ok(a) = obj.cast::<numpy::PyArray2<f64>>() {
        if a.is_c_contiguous() && a.shape() == [4, 4] {
            if let Some(t) = unsafe { a.as_slice() }.ok().and_then(|s| Se3::from_row_major(s).ok()) {
                return Ok(t);
            }
        }
    }
    let (ts, batched) = read_poses(obj, what, true)?;
    if batched {
        let shape = format!("({}, 4, 4)", ts.len());
        return Err(errors::shape(what, "(4, 4)", shape.clone(), format!("{what}: this call takes one pose (4, 4), got {shape}; {batch_hint}")));
    }
    Ok(ts[0])
}

// ---------------------------------------------------------------- outputs

/// a new uninitialised C-ordered float64 array of shape `dims` and its data
#[inline(always)]
pub(crate) fn new_raw<'py>(py: Python<'py>, dims: &[usize]) -> PyResult<(Bound<'py, PyAny>, &'py mut [f64])> {
    let mut d = [0 as npyffi::npy_intp; 8];
    for (k, x) in dims.iter().enumerate() {
        d[k] = *x as npyffi::npy_intp;
    }
    let len: usize = dims.iter().product();
    unsafe {
        let descr = f64_descr(py);
        pyo3::ffi::Py_INCREF(descr as *mut pyo3::ffi::PyObject); // PyArray_NewFromDescr steals it
        let ptr = npyffi::PY_ARRAY_API.PyArray_NewFromDescr(py, array_type(py), descr, dims.len() as std::os::raw::c_int, d.as_mut_ptr(), std::ptr::null_mut(), std::ptr::null_mut(), 0, std::ptr::null_mut());
        let obj = Bound::from_owned_ptr_or_err(py, ptr)?;
        let data = (*(ptr as *const npyffi::PyArrayObject)).data as *mut f64;
        Ok((obj, std::slice::from_raw_parts_mut(data, len)))
    }
}

/// output arrays of the single-call fast paths kept per thread for reuse (raw strong
/// references, never released: a few small arrays per thread, left to the process's end)
const KEEP: usize = 8;

thread_local! {
    static KEPT: std::cell::RefCell<([*mut pyo3::ffi::PyObject; KEEP], usize)> = const { std::cell::RefCell::new(([std::ptr::null_mut(); KEEP], 0)) };
}

/// whether the kept array `p` is no one else's (only the cache holds it, no weak reference, no
/// view of it) and still the fresh C-ordered, writeable float64 array of shape `dims` it was made
#[inline(always)]
unsafe fn free_for(py: Python<'_>, p: *mut pyo3::ffi::PyObject, dims: &[usize]) -> bool {
    if p.is_null() || pyo3::ffi::Py_REFCNT(p) != 1 || pyo3::ffi::Py_TYPE(p) != array_type(py) {
        return false;
    }
    let a = p as *const npyffi::PyArrayObject;
    const NEED: std::os::raw::c_int = npyffi::NPY_ARRAY_C_CONTIGUOUS | npyffi::NPY_ARRAY_ALIGNED | npyffi::NPY_ARRAY_WRITEABLE | npyffi::NPY_ARRAY_OWNDATA;
    if (*a).nd as usize != dims.len() || (*a).flags & NEED != NEED || (*a).descr != f64_descr(py) || !(*a).weakreflist.is_null() || !(*a).base.is_null() {
        return false;
    }
    dims.iter().enumerate().all(|(k, &x)| *(*a).dimensions.add(k) == x as npyffi::npy_intp)
}

/// a C-ordered float64 array of shape `dims` and its data (uninitialised) for a single-call
/// answer: one of this thread's kept arrays that the caller has dropped since (the common loop
/// `for q in qs: tau = robot.inverse_dynamics(q, ...)`), else a new one, kept in turn. Saves
/// numpy's allocation and deallocation (about a fifth of a call's fixed cost: numpy looks its
/// memory handler up in a context variable and checks the capsule's name on every allocation and
/// free). Nothing a caller can still reach is ever reused: an array is taken only when the cache
/// holds its only reference, no weak reference and no view exist, and its shape, dtype and flags
/// are as made. The GIL is held throughout (no other thread runs Python code meanwhile).
#[inline(always)]
pub(crate) fn reused_raw<'py>(py: Python<'py>, dims: &[usize]) -> PyResult<(Bound<'py, PyAny>, &'py mut [f64])> {
    let len: usize = dims.iter().product();
    let hit = KEPT.try_with(|k| {
        let k = k.try_borrow().ok()?;
        k.0.iter().copied().find(|&p| unsafe { free_for(py, p, dims) })
    });
    if let Ok(Some(p)) = hit {
        unsafe {
            pyo3::ffi::Py_INCREF(p);
            let data = (*(p as *const npyffi::PyArrayObject)).data as *mut f64;
            return Ok((Bound::from_owned_ptr(py, p), std::slice::from_raw_parts_mut(data, len)));
        }
    }
    let (obj, data) = new_raw(py, dims)?;
    let _ = KEPT.try_with(|k| {
        if let Ok(mut k) = k.try_borrow_mut() {
            // an empty slot or one the caller has dropped, else the oldest (the caller keeps it)
            let i = k.0.iter().position(|&p| p.is_null() || unsafe { pyo3::ffi::Py_REFCNT(p) } == 1).unwrap_or(k.1);
            k.1 = (i + 1) % KEEP;
            let old = std::mem::replace(&mut k.0[i], obj.as_ptr());
            unsafe {
                pyo3::ffi::Py_INCREF(obj.as_ptr());
                if !old.is_null() {
                    pyo3::ffi::Py_DECREF(old);
                }
            }
        }
    });
    Ok((obj, data))
}

/// `rows` (if batched) followed by `shape`
fn dims_of(rows: Option<usize>, shape: &[usize]) -> Vec<usize> {
    rows.into_iter().chain(shape.iter().copied()).collect()
}

/// the output array of `rows` x `shape`: a new one, or the caller's `out` (float64, C-ordered,
/// writeable, of exactly that shape), with its data
/// (`inputs`: the call's inputs, which `out` must not overlap: the answer would be written over the
/// values still to be read)
pub(crate) fn output<'py>(py: Python<'py>, out: Option<Bound<'py, PyAny>>, rows: Option<usize>, shape: &[usize], inputs: &[Option<&Rows<'_>>]) -> PyResult<(Bound<'py, PyAny>, &'py mut [f64])> {
    let dims = dims_of(rows, shape);
    let o = match out {
        Some(o) if !o.is_none() => o,
        _ => return new_raw(py, &dims),
    };
    let bad = |got: String| errors::shape("out", format!("{dims:?}"), got.clone(), format!("out: expected a writeable C-ordered float64 array of shape {dims:?}, got {got}"));
    let a = o.cast_into::<PyArrayDyn<f64>>().map_err(|e| bad(format!("a {}", e.into_inner().get_type().name().map(|s| s.to_string()).unwrap_or_default())))?;
    let writeable: bool = a.getattr("flags")?.getattr("writeable")?.extract()?;
    if a.shape() != dims.as_slice() || !a.is_c_contiguous() || !writeable {
        let why = if !a.is_c_contiguous() { " (not C-ordered)" } else if !writeable { " (read-only)" } else { "" };
        return Err(bad(format!("shape {:?}{why}", a.shape())));
    }
    let len = a.len();
    let data = unsafe { std::slice::from_raw_parts_mut(a.data(), len) };
    let span = data.as_ptr_range();
    for x in inputs.iter().flatten() {
        let r = x.data.as_ptr_range();
        if r.start < span.end && span.start < r.end {
            return Err(bad("an array sharing memory with an input (pass a separate array)".into()));
        }
    }
    Ok((a.into_any(), data))
}

/// write a column-major nalgebra matrix row-major into `out`
#[inline]
pub(crate) fn write_row_major(m: &nalgebra::DMatrix<f64>, out: &mut [f64]) {
    let c = m.ncols();
    for (r, row) in out.chunks_mut(c).take(m.nrows()).enumerate() {
        for (k, o) in row.iter_mut().enumerate() {
            *o = m[(r, k)];
        }
    }
}

// ---------------------------------------------------------------- finite answers (issue 19)
//
// Finite inputs can still overflow: qd = 1e155 squares to inf in the Coriolis terms, a torque of
// 1e308 plus gravity is inf. The numeric methods whose answers grow with their inputs return
// through `answer`, which scans the result once (a few ns for one configuration) and turns an
// inf or NaN into a `RangeError` "<call>: overflow: ..." instead of handing it back silently;
// an `out=` array that received it is then NaN (`spoil`).

/// run the method `call` (`errors::guarded`) and check that its answer (a float64 array, a
/// float, or a tuple of them) is finite
#[inline(always)]
pub(crate) fn answer<'py>(call: &str, f: impl FnOnce() -> PyResult<Bound<'py, PyAny>>) -> PyResult<Bound<'py, PyAny>> {
    let a = errors::guarded(call, f)?;
    check_answer(call, &a)?;
    Ok(a)
}

/// whether every value is finite: |v| < inf (false for a NaN), and-ed without a branch per
/// value (compare and and-not: vectorised, no dependency chain through floating-point adds as
/// the former sum of v * 0 had, which cost a 6-joint regressor's check 5 % of the call)
#[inline(always)]
fn all_finite(data: &[f64]) -> bool {
    data.iter().fold(true, |ok, v| ok & (v.abs() < f64::INFINITY))
}

/// the `answer` check on one result object
#[inline(always)]
fn check_answer(call: &str, a: &Bound<'_, PyAny>) -> PyResult<()> {
    let p = a.as_ptr();
    unsafe {
        if pyo3::ffi::Py_TYPE(p) == array_type(a.py()) {
            let arr = p as *const npyffi::PyArrayObject;
            let d = (*arr).descr;
            if (*d).type_num != npyffi::NPY_TYPES::NPY_DOUBLE as std::os::raw::c_int {
                return Ok(());
            }
            let len: usize = (0..(*arr).nd as usize).map(|k| *(*arr).dimensions.add(k) as usize).product();
            // the answers are C-ordered: new arrays, or an `out=` checked to be one
            let data = std::slice::from_raw_parts_mut((*arr).data as *mut f64, len);
            if all_finite(data) {
                return Ok(());
            }
            let e = overflow(call, data);
            spoil(data);
            return Err(e);
        }
        if pyo3::ffi::PyFloat_CheckExact(p) != 0 {
            let v = pyo3::ffi::PyFloat_AsDouble(p);
            return if v.is_finite() { Ok(()) } else { Err(overflow(call, &[v])) };
        }
    }
    if let Ok(t) = a.cast::<pyo3::types::PyTuple>() {
        for x in t.iter() {
            check_answer(call, &x)?;
        }
    }
    Ok(())
}

/// the overflow error of `call`, naming the first value that is not finite
#[cold]
fn overflow(call: &str, data: &[f64]) -> PyErr {
    let i = data.iter().position(|v| !v.is_finite()).unwrap_or(0);
    let v = if data[i].is_nan() { "NaN".to_string() } else { data[i].to_string() };
    errors::what::<errors::RangeError>(
        call,
        format!("{call}: overflow: the result is not finite (element {i} of the answer, flattened, is {v}) although every input is; the inputs are too large for float64 through this computation (velocities up to about 1e150, accelerations, torques and gravity up to about 1e300 stay finite on arms of ordinary size)"),
    )
}

// ---------------------------------------------------------------- batch sizes

/// rows per parallel task: enough to amortise a task, a multiple of `lanes`
#[inline]
pub(crate) fn chunk_rows(rows: usize, lo: usize, hi: usize, lanes: usize) -> usize {
    (rows / (4 * rayon::current_num_threads().max(1))).clamp(lo, hi).div_ceil(lanes) * lanes
}

// ---------------------------------------------------------------- Ctrl-C (issue 19)
//
// A long call runs its work on the rayon pool with the GIL released while the calling thread
// watches for Ctrl-C (`py.check_signals()` every `WATCH_MS`); an interrupt sets `stop`, which the
// workers read between rows or chunks (each well under 0.1 s), so they stop within about
// `WATCH_MS` + one chunk, and the call raises KeyboardInterrupt. Nothing is left half-written: a
// new answer is dropped, and the caller's `out=` is filled with NaN (`spoil`), as it is when a row
// fails. Python delivers signals to the main thread only, so a call from another thread (a Dask
// worker's block) also watches `CANCEL_EPOCH`: `cancel_running()` (robodyn.distributed's SIGINT
// hook calls it on the main thread) stops every call that started before it.

/// how often the calling thread checks for Ctrl-C while the workers run [ms]
const WATCH_MS: u64 = 20;

/// bumped by `cancel_running`: a call that sees it change since it started stops as at Ctrl-C
static CANCEL_EPOCH: AtomicU64 = AtomicU64::new(0);

/// stop every interruptible call running now, on any thread (each raises KeyboardInterrupt);
/// calls started afterwards run normally
pub(crate) fn cancel_running() {
    CANCEL_EPOCH.fetch_add(1, Ordering::SeqCst);
}

/// a pending signal on the main thread, or a `cancel_running` since `epoch` (any thread)
fn interrupted(epoch: u64) -> Option<PyErr> {
    if let Err(e) = Python::attach(|py| py.check_signals()) {
        return Some(e);
    }
    (CANCEL_EPOCH.load(Ordering::SeqCst) != epoch)
        .then(|| pyo3::exceptions::PyKeyboardInterrupt::new_err("cancelled: robodyn.distributed was interrupted (Ctrl-C)"))
}

/// run `work(stop)` with the GIL released on the rayon pool while this thread checks for Ctrl-C;
/// `work` returns early (any value) once `stop` is set. A KeyboardInterrupt (or another signal
/// handler's exception) when interrupted, else work's answer.
pub(crate) fn interruptible<R: Send, W: FnOnce(&AtomicBool) -> R + Send>(py: Python<'_>, work: W) -> PyResult<R> {
    let stop = AtomicBool::new(false);
    let epoch = CANCEL_EPOCH.load(Ordering::SeqCst);
    if rayon::current_thread_index().is_some() {
        // already on a pool thread (a nested call): waiting here could starve the pool
        return Ok(py.detach(|| work(&stop)));
    }
    let mut signal: Option<PyErr> = None;
    let pool = process_pool();
    let answer = py.detach(|| {
        let (tx, rx) = std::sync::mpsc::sync_channel::<R>(1);
        pool.in_place_scope(|s| {
            let stop = &stop;
            s.spawn(move |_| {
                let _ = tx.send(work(stop));
            });
            loop {
                match rx.recv_timeout(std::time::Duration::from_millis(WATCH_MS)) {
                    Ok(r) => return Some(r),
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) if signal.is_none() => {
                        if let Some(e) = interrupted(epoch) {
                            stop.store(true, Ordering::Relaxed);
                            signal = Some(e);
                        }
                    }
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
                    // the work panicked: the scope passes the panic on (to `errors::guarded`)
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => return None,
                }
            }
        })
    });
    match (signal, answer) {
        (Some(e), _) => Err(e),
        (None, Some(r)) => Ok(r),
        (None, None) => Err(errors::what::<errors::InternalError>("batch", "batch: a worker stopped without an answer; please report it".into())),
    }
}

// the worker pool of this process: rayon's global pool does not survive a fork (its threads stay
// in the parent, and a forked child that hands it work waits forever: a ProcessPoolExecutor worker
// on Linux), so the pool is built per process id, again in a child, and the parent's is left alone
static POOL: Mutex<Option<(u32, std::sync::Arc<rayon::ThreadPool>)>> = Mutex::new(None);

fn process_pool() -> std::sync::Arc<rayon::ThreadPool> {
    let pid = std::process::id();
    let mut slot = POOL.lock().unwrap_or_else(|e| e.into_inner());
    match slot.as_ref() {
        Some((p, pool)) if *p == pid => pool.clone(),
        _ => {
            // a pool inherited from the parent has no threads here: forget it, never join it
            if let Some(old) = slot.take() {
                std::mem::forget(old);
            }
            let pool = std::sync::Arc::new(rayon::ThreadPoolBuilder::new().build().expect("a rayon thread pool"));
            *slot = Some((pid, pool.clone()));
            pool
        }
    }
}

/// whether the watcher asked the workers to stop
#[inline(always)]
pub(crate) fn stopped(stop: &AtomicBool) -> bool {
    stop.load(Ordering::Relaxed)
}

/// an answer that could not be finished: NaN everywhere, so that no stale or partial row can be
/// taken for a result (the caller's `out=` after an error or an interrupt)
pub(crate) fn spoil(out: &mut [f64]) {
    out.fill(f64::NAN);
}

// ---------------------------------------------------------------- batches

/// split `out` into chunks of `chunk` rows of `out_len` values and run `f(first_row, out_chunk,
/// stop)` on each in parallel with the GIL released (`interruptible`; `f` checks `stop` between
/// its rows when they are slow); `f` answers the row that failed with its error, and the error of
/// the lowest failing row wins. After an error or an interrupt `out` is NaN (`spoil`).
fn par_chunks<E: Send, F>(py: Python<'_>, out: &mut [f64], out_len: usize, chunk: usize, f: F) -> PyResult<Option<(usize, E)>>
where
    F: Fn(usize, &mut [f64], &AtomicBool) -> Result<(), (usize, E)> + Sync,
{
    let first: Mutex<Option<(usize, E)>> = Mutex::new(None);
    let run = interruptible(py, |stop| {
        out.par_chunks_mut(out_len.max(1) * chunk).enumerate().for_each(|(c, o)| {
            if stopped(stop) {
                return;
            }
            if let Err((k, e)) = f(c * chunk, o, stop) {
                let mut g = first.lock().unwrap_or_else(|p| p.into_inner());
                if g.as_ref().is_none_or(|(r, _)| k < *r) {
                    *g = Some((k, e));
                }
            }
        })
    });
    let failed = first.into_inner().unwrap_or_else(|p| p.into_inner());
    if run.is_err() || failed.is_some() {
        spoil(out);
    }
    run.map(|_| failed)
}

/// evaluate `f(model, data, k, out_k)` for k in 0..rows in parallel (GIL released), this worker's
/// pooled Data for each chunk; the error of the lowest failing row wins
pub(crate) fn par_rows<F>(py: Python<'_>, model: &ModelRef, rows: usize, out: &mut [f64], out_len: usize, f: F) -> PyResult<()>
where
    F: Fn(&Model, &mut Data, usize, &mut [f64]) -> Result<(), Error> + Sync,
{
    let chunk = chunk_rows(rows, 16, 4096, 1);
    let out_len = out_len.max(1);
    let failed = par_chunks(py, out, out_len, chunk, |r0, o, stop| {
        let mut data = model.data();
        for (i, ok) in o.chunks_mut(out_len).enumerate() {
            if stopped(stop) {
                break;
            }
            f(model, &mut data, r0 + i, ok).map_err(|e| (r0 + i, e))?;
        }
        Ok(())
    })?;
    match failed {
        Some((k, e)) => Err(errors::at_row(e, k)),
        None => Ok(()),
    }
}

/// run `fast(model, q_chunk, out_chunk)` over chunks of `chunk` rows of the batch `q` in parallel
/// (GIL released), the values checked as the chunks are read instead of in a serial pass before:
/// `fast` checks its own range as it runs and answers false for a chunk it did not take (a value
/// out of its range, non-finite included); such a chunk is checked here (finite) and, if it passes,
/// goes to `slow`. With `enforce`, every row is checked against the prismatic limits first. A chunk
/// that fails is skipped, and the serial checks (`check_joint_values`) then name the first bad
/// value, as they would have before the call.
#[allow(clippy::too_many_arguments)]
pub(crate) fn par_checked<F, G>(py: Python<'_>, model: &ModelRef, what: &str, q: &Rows<'_>, enforce: bool, out: &mut [f64], out_len: usize, chunk: usize, fast: F, slow: G) -> PyResult<()>
where
    F: Fn(&ModelRef, &[f64], &mut [f64]) -> bool + Sync,
    G: Fn(&ModelRef, &[f64], &mut [f64]) + Sync,
{
    let n = q.len;
    // the prismatic limits, row by row, only where the model has a prismatic joint
    let limits = enforce && model.joints.iter().any(|j| j.jtype == robodyn::JointType::Prismatic);
    let failed = par_chunks(py, out, out_len, chunk, |r0, o, _| {
        let qc = &q.data[r0 * n..(r0 + o.len() / out_len.max(1)) * n];
        if limits && qc.chunks_exact(n).any(|row| model.check_prismatic_limits(row).is_err()) {
            return Err((r0, ()));
        }
        if fast(model, qc, o) {
            return Ok(());
        }
        // a branch-free (vectorised) scan
        if !all_finite(qc) {
            return Err((r0, ()));
        }
        slow(model, qc, o);
        Ok(())
    })?;
    if failed.is_some() {
        check_joint_values(what, q, model, enforce)?;
        return Err(errors::what::<errors::InternalError>(what, format!("{what}: a chunk of the batch failed its checks, the whole batch passed them; please report it")));
    }
    Ok(())
}

/// run `f` on one row (here, with this thread's Data) or a batch (in parallel); answer the
/// array of `rows` x `shape` (the caller's `out` if given, not overlapping `inputs`), or a float
/// for one scalar answer
pub(crate) fn run<'py, F>(py: Python<'py>, model: &ModelRef, rows: Option<usize>, shape: &[usize], out: Option<Bound<'py, PyAny>>, inputs: &[Option<&Rows<'_>>], f: F) -> PyResult<Bound<'py, PyAny>>
where
    F: Fn(&Model, &mut Data, usize, &mut [f64]) -> Result<(), Error> + Sync,
{
    let scalar = rows.is_none() && shape.is_empty() && out.as_ref().is_none_or(|o| o.is_none());
    let (arr, o) = output(py, out, rows, shape, inputs)?;
    match rows {
        None => f(model, &mut model.data(), 0, o).map_err(err)?,
        Some(r) => par_rows(py, model, r, o, shape.iter().product(), f)?,
    }
    if scalar {
        // a scalar answer as a Python float
        return Ok(o[0].into_pyobject(py)?.into_any());
    }
    Ok(arr)
}

/// a new uninitialised C-ordered float array of shape `(rows, *shape)` (or `shape` when `rows` is
/// None); the caller writes every element before Python sees it
pub(crate) fn new_array<'py>(py: Python<'py>, rows: Option<usize>, shape: &[usize]) -> Bound<'py, numpy::PyArrayDyn<f64>> {
    let mut dims: Vec<usize> = Vec::with_capacity(shape.len() + 1);
    dims.extend(rows);
    dims.extend_from_slice(shape);
    unsafe { numpy::PyArrayDyn::<f64>::new(py, dims, false) }
}
