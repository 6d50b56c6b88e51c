//! Motion-timing bindings: `_time_optimal` (TOPP-RA on a piecewise-cubic path, GIL released)
//! and `_time_optimal_sample` (the timed path at given times). `robodyn.trajectory.time_optimal`
//! builds the arguments (path coefficients, grid, limits) and wraps the result.
use crate::convert::{array_data, as_array};
use crate::{err, PyModel};
use numpy::{IntoPyArray, PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use robodyn::dynamics::options::DynOptions;
use robodyn::motion::path::CubicPath;
use robodyn::motion::spline::{cubic_spline, Boundary, EndCondition};
use robodyn::motion::toppra::{self, Bounds, Limits, Options, Robot, Scheme, Solution, ToolSpeed, UserRows};
use robodyn::Error;

/// the values of an array argument, flattened
fn values(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<f64>> {
    let a = as_array(obj, what)?;
    Ok(array_data(&a).0.into_owned())
}

/// a (2, n) limit array as bounds; None stays None
fn bounds(obj: Option<&Bound<'_, PyAny>>, what: &str, n: usize) -> PyResult<Option<Bounds>> {
    let Some(o) = obj.filter(|o| !o.is_none()) else { return Ok(None) };
    let v = values(o, what)?;
    if v.len() != 2 * n {
        return Err(err(Error::Dimension { what: what.into(), expected: format!("(2, {n}): a lower and an upper row"), got: format!("{} values", v.len()) }));
    }
    Ok(Some(Bounds { lo: v[..n].to_vec(), hi: v[n..].to_vec() }))
}

/// user rows from a tuple (a, b, c, lo, hi) of (N+1, m) arrays; None stays None
fn user_rows(obj: Option<&Bound<'_, PyAny>>, np: usize) -> PyResult<Option<UserRows>> {
    let Some(o) = obj.filter(|o| !o.is_none()) else { return Ok(None) };
    let parts: Vec<Bound<'_, PyAny>> = o.try_iter()?.collect::<PyResult<_>>()?;
    if parts.len() != 5 {
        return Err(err(Error::Dimension { what: "constraints".into(), expected: "(a, b, c, lo, hi)".into(), got: format!("{} arrays", parts.len()) }));
    }
    let names = ["constraint a", "constraint b", "constraint c", "constraint lo", "constraint hi"];
    let v: Vec<Vec<f64>> = parts.iter().zip(names).map(|(p, w)| values(p, w)).collect::<PyResult<_>>()?;
    let m = v[0].len().checked_div(np).unwrap_or(0);
    let [a, b, c, lo, hi]: [Vec<f64>; 5] = v.try_into().expect("five arrays");
    Ok(Some(UserRows { m, a, b, c, lo, hi }))
}

/// the path from breakpoints (K + 1,) and coefficients (K, n, 4), ascending powers
fn path_of(breaks: &Bound<'_, PyAny>, coef: &Bound<'_, PyAny>, n: usize) -> PyResult<CubicPath> {
    CubicPath::new(values(breaks, "path breakpoints")?, values(coef, "path coefficients")?, n).map_err(err)
}

/// Time-optimal parameterisation (TOPP-RA) of the cubic path; a dict of arrays (grid, x, u, t,
/// k_lo, k_hi, mvc: empty unless `mvc`) and figures (rounds, worst, seconds = [dynamics, lps, check]).
#[pyfunction]
#[pyo3(signature = (breaks, coef, n, grid, vlim=None, alim=None, tau_limits=None, robot=None, scheme="interpolation", sd_start=0.0, sd_end=0.0, friction=true, check_points=6, tol=1e-6, tool_speed=None, tool_point=None, constraints=None, mvc=true))]
#[allow(clippy::too_many_arguments)]
fn _time_optimal<'py>(py: Python<'py>, breaks: &Bound<'py, PyAny>, coef: &Bound<'py, PyAny>, n: usize, grid: &Bound<'py, PyAny>, vlim: Option<&Bound<'py, PyAny>>, alim: Option<&Bound<'py, PyAny>>, tau_limits: Option<&Bound<'py, PyAny>>, robot: Option<PyRef<'py, PyModel>>, scheme: &str, sd_start: f64, sd_end: f64, friction: bool, check_points: usize, tol: f64, tool_speed: Option<f64>, tool_point: Option<&Bound<'py, PyAny>>, constraints: Option<&Bound<'py, PyAny>>, mvc: bool) -> PyResult<Bound<'py, PyDict>> {
    crate::errors::guarded("time_optimal", || {
        let path = path_of(breaks, coef, n)?;
        let grid = values(grid, "gridpoints")?;
        let point = match tool_point.filter(|o| !o.is_none()) {
            None => [0.0; 3],
            Some(o) => {
                let v = values(o, "tool point")?;
                <[f64; 3]>::try_from(v.as_slice()).map_err(|_| err(Error::Dimension { what: "tool point".into(), expected: "3 values [m]".into(), got: format!("{} values", v.len()) }))?
            }
        };
        let lim = Limits {
            vel: bounds(vlim, "vlim", n)?,
            acc: bounds(alim, "alim", n)?,
            tau: bounds(tau_limits, "tau_limits", n)?,
            tool_speed: tool_speed.map(|vmax| ToolSpeed { vmax, point }),
            user: user_rows(constraints, grid.len())?,
        };
        let scheme = match scheme {
            "interpolation" => Scheme::Interpolation,
            "collocation" => Scheme::Collocation,
            other => return Err(err(Error::Unknown { what: "scheme".into(), got: other.into(), expected: "'interpolation', 'collocation'".into() })),
        };
        let opts = Options { scheme, sd_start, sd_end, check_points, tol, mvc, ..Options::default() };
        // the robot's pooled Data (no allocation per call)
        let mut lease = robot.map(|r| r.lease()).transpose()?;
        let sol = py.detach(|| {
            let mut rb = lease.as_mut().map(|l| {
                let (m, d) = l.split();
                Robot { model: m, data: d, opts: DynOptions { friction, ..DynOptions::new(m) } }
            });
            toppra::time_optimal(&path, rb.as_mut(), &lim, &grid, &opts)
        });
        drop(lease);
        let sol = sol.map_err(err)?;
        let d = PyDict::new(py);
        for (k, v) in [("grid", &sol.grid), ("x", &sol.x), ("u", &sol.u), ("t", &sol.t), ("k_lo", &sol.k_lo), ("k_hi", &sol.k_hi), ("mvc", &sol.mvc)] {
            d.set_item(k, v.clone().into_pyarray(py))?;
        }
        d.set_item("rounds", sol.rounds)?;
        d.set_item("worst", sol.worst)?;
        d.set_item("seconds", sol.seconds.to_vec())?;
        Ok(d)
    })
}

/// The timed path at times `t`: (s, sd, sdd) each (T,) and (q, qd, qdd) each (T, n).
#[pyfunction]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn _time_optimal_sample<'py>(py: Python<'py>, breaks: &Bound<'py, PyAny>, coef: &Bound<'py, PyAny>, n: usize, grid: &Bound<'py, PyAny>, x: &Bound<'py, PyAny>, u: &Bound<'py, PyAny>, tg: &Bound<'py, PyAny>, t: &Bound<'py, PyAny>) -> PyResult<Vec<Bound<'py, PyAny>>> {
    crate::errors::guarded("time_optimal sample", || {
        let path = path_of(breaks, coef, n)?;
        let sol = Solution { grid: values(grid, "grid")?, x: values(x, "x")?, u: values(u, "u")?, t: values(tg, "t")?, ..Default::default() };
        let m = sol.grid.len();
        if m < 2 || sol.x.len() != m || sol.u.len() != m || sol.t.len() != m {
            return Err(err(Error::Dimension { what: "time_optimal sample".into(), expected: format!("grid, x, u, t of {m} >= 2 values each"), got: format!("{}, {}, {}", sol.x.len(), sol.u.len(), sol.t.len()) }));
        }
        let tv = values(t, "t")?;
        robodyn::error::check_finite("t", &tv).map_err(err)?;
        let nt = tv.len();
        let (mut s, mut sd, mut sdd) = (vec![0.0; nt], vec![0.0; nt], vec![0.0; nt]);
        let (mut q, mut qd, mut qdd) = (vec![0.0; nt * n], vec![0.0; nt * n], vec![0.0; nt * n]);
        py.detach(|| toppra::sample(&path, &sol, &tv, &mut s, &mut sd, &mut sdd, &mut q, &mut qd, &mut qdd));
        let mut out: Vec<Bound<'py, PyAny>> = [s, sd, sdd].into_iter().map(|v| PyArray1::from_vec(py, v).into_any()).collect();
        for v in [q, qd, qdd] {
            out.push(PyArray1::from_vec(py, v).reshape([nt, n])?.into_any());
        }
        Ok(out)
    })
}

/// one end condition: None (not-a-knot) or (order 1 or 2, n values)
fn end_condition(obj: Option<&Bound<'_, PyAny>>) -> PyResult<EndCondition> {
    let Some(o) = obj.filter(|o| !o.is_none()) else { return Ok(EndCondition::NotAKnot) };
    let (order, v): (usize, Bound<'_, PyAny>) = o.extract()?;
    let v = values(&v, "spline end derivative")?;
    match order {
        1 => Ok(EndCondition::FirstDerivative(v)),
        2 => Ok(EndCondition::SecondDerivative(v)),
        other => Err(err(Error::OutOfRange { what: "spline end condition".into(), detail: format!("expected a derivative order 1 or 2, got {other}") })),
    }
}

/// The C2 cubic spline through waypoints `y` (m, n) at `x` (m,): (breaks (m,), coef (m-1, n, 4)
/// ascending powers); `start`/`end` None (not-a-knot) or (order, values), or `periodic`.
#[pyfunction]
#[pyo3(signature = (x, y, n, start=None, end=None, periodic=false))]
fn _cubic_spline<'py>(py: Python<'py>, x: &Bound<'py, PyAny>, y: &Bound<'py, PyAny>, n: usize, start: Option<&Bound<'py, PyAny>>, end: Option<&Bound<'py, PyAny>>, periodic: bool) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyAny>)> {
    crate::errors::guarded("spline_path", || {
        let bc = if periodic { Boundary::Periodic } else { Boundary::Ends(end_condition(start)?, end_condition(end)?) };
        let p = cubic_spline(&values(x, "s")?, &values(y, "waypoints")?, n, &bc).map_err(err)?;
        let k = p.breaks.len() - 1;
        Ok((p.breaks.into_pyarray(py), PyArray1::from_vec(py, p.coef).reshape([k, n, 4])?.into_any()))
    })
}

/// The automatic grid: at least `min_points` points, every breakpoint of the path among them.
#[pyfunction]
fn _toppra_grid<'py>(py: Python<'py>, breaks: &Bound<'py, PyAny>, min_points: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let b = values(breaks, "path breakpoints")?;
    let coef = vec![0.0; (b.len().max(2) - 1) * 4];
    let path = CubicPath::new(b, coef, 1).map_err(err)?;
    Ok(toppra::auto_grid(&path, min_points).into_pyarray(py))
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_toppra_grid, m)?)?;
    m.add_function(wrap_pyfunction!(_cubic_spline, m)?)?;
    m.add_function(wrap_pyfunction!(_time_optimal, m)?)?;
    m.add_function(wrap_pyfunction!(_time_optimal_sample, m)?)?;
    Ok(())
}
