//! Building models (DH, joints, URDF) and reading their description back.
use crate::convert::{array_data, as_array, new_raw, se3_arg, vec_or as vec_arg};
use crate::errors::{self, err};
use crate::PyModel;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use robodyn::model::dh::{model_from_dh, Convention, DhLink};
use robodyn::model::{Inertia, Joint, JointType};
use robodyn::math::{Mat3, Se3, Vec3};
use robodyn::Model;

/// row-major 3x3 from 9 values
fn mat3(v: &[f64]) -> Mat3 {
    Mat3::new(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8])
}

fn parse_types(types: &str, n: usize) -> PyResult<Vec<JointType>> {
    let t: Vec<char> = types.chars().filter(|c| !c.is_whitespace()).collect();
    if t.len() != n {
        return Err(errors::shape("joint types", format!("{n} letters"), format!("{} letters", t.len()), format!("joint types: expected {n} letters, got '{types}'")));
    }
    t.iter().map(|c| JointType::parse(&c.to_string()).map_err(err)).collect()
}

/// qlim (2, n) -> (lower, upper); None -> unlimited
fn qlim_arg(obj: Option<&Bound<'_, PyAny>>, n: usize) -> PyResult<(Vec<f64>, Vec<f64>)> {
    match obj {
        Some(o) if !o.is_none() => {
            let a = as_array(o, "qlim")?;
            let (d, shape) = array_data(&a);
            if shape != [2, n] {
                return Err(errors::shape("qlim", format!("(2, {n})"), format!("{shape:?}"), format!("qlim: expected shape (2, {n}) (row 0 lower, row 1 upper), got {shape:?}")));
            }
            if d.iter().any(|v| v.is_nan()) {
                let i = d.iter().position(|v| v.is_nan()).unwrap_or(0);
                return Err(errors::non_finite("qlim", i, f64::NAN, "qlim: NaN is not a limit (use -inf/inf for none)".into()));
            }
            Ok((d[..n].to_vec(), d[n..].to_vec()))
        }
        _ => Ok((vec![f64::NEG_INFINITY; n], vec![f64::INFINITY; n])),
    }
}

/// Coulomb friction: (n,) symmetric Fc (Fc sign(qd)), or (n, 2) rows [Tc+, Tc-] (the torque for
/// qd > 0 and for qd < 0, as the Robotics Toolbox's Tc) -> (Fc, asymmetric part) per joint
fn coulomb_arg(obj: Option<&Bound<'_, PyAny>>, n: usize) -> PyResult<(Vec<f64>, Vec<f64>)> {
    let Some(o) = obj.filter(|o| !o.is_none()) else { return Ok((vec![0.0; n], vec![0.0; n])) };
    let a = as_array(o, "coulomb")?;
    let (d, shape) = array_data(&a);
    if shape.as_slice() == [n, 2] {
        if let Some(i) = (0..n).find(|&i| d[2 * i] < d[2 * i + 1]) {
            return Err(errors::what::<errors::RangeError>("coulomb", format!("coulomb: joint q{}: Tc+ = {} must be >= Tc- = {} (friction opposes the motion)", i + 1, d[2 * i], d[2 * i + 1])));
        }
        let (c, asym) = (0..n).map(|i| ((d[2 * i] - d[2 * i + 1]) / 2.0, (d[2 * i] + d[2 * i + 1]) / 2.0)).unzip();
        return Ok((c, asym));
    }
    if d.len() != n {
        return Err(errors::shape("coulomb", format!("({n},) or ({n}, 2)"), format!("{shape:?}"), format!("coulomb: expected {n} values (symmetric Fc) or shape ({n}, 2) (rows [Tc+, Tc-]), got shape {shape:?}")));
    }
    Ok((d.into_owned(), vec![0.0; n]))
}

/// per-joint limits, inertia and drive parameters common to every builder (arrays of length n)
struct JointParams {
    lo: Vec<f64>,
    hi: Vec<f64>,
    mass: Vec<f64>,
    com: Vec<f64>,
    inertia: Vec<f64>,
    viscous: Vec<f64>,
    coulomb: Vec<f64>,
    /// sign-dependent Coulomb part (Tc+ + Tc-) / 2 (0: symmetric)
    coulomb_asym: Vec<f64>,
    motor_inertia: Vec<f64>,
    gear_ratio: Vec<f64>,
    friction_offset: Vec<f64>,
    vmax: Vec<f64>,
    taumax: Vec<f64>,
}

type Arg<'a, 'py> = Option<&'a Bound<'py, PyAny>>;

impl JointParams {
    #[allow(clippy::too_many_arguments)]
    fn read(n: usize, qlim: Arg, mass: Arg, com: Arg, inertia: Arg, viscous: Arg, coulomb: Arg, motor_inertia: Arg,
            gear_ratio: Arg, friction_offset: Arg, vmax: Arg, taumax: Arg) -> PyResult<JointParams> {
        let (lo, hi) = qlim_arg(qlim, n)?;
        let (coulomb, coulomb_asym) = coulomb_arg(coulomb, n)?;
        Ok(JointParams {
            lo, hi,
            mass: vec_arg(mass, "mass", n, 0.0)?,
            com: vec_arg(com, "com", 3 * n, 0.0)?,
            inertia: vec_arg(inertia, "inertia", 9 * n, 0.0)?,
            viscous: vec_arg(viscous, "viscous", n, 0.0)?,
            coulomb,
            coulomb_asym,
            motor_inertia: vec_arg(motor_inertia, "motor_inertia", n, 0.0)?,
            gear_ratio: vec_arg(gear_ratio, "gear_ratio", n, 1.0)?,
            friction_offset: vec_arg(friction_offset, "friction_offset", n, 0.0)?,
            vmax: vec_arg(vmax, "vmax", n, f64::INFINITY)?,
            taumax: vec_arg(taumax, "taumax", n, f64::INFINITY)?,
        })
    }
    fn com(&self, i: usize) -> Vec3 {
        Vec3::new(self.com[3 * i], self.com[3 * i + 1], self.com[3 * i + 2])
    }
    fn i_com(&self, i: usize) -> Mat3 {
        mat3(&self.inertia[9 * i..9 * i + 9])
    }
    /// limits, friction and drive of joint i (the inertia is set by each builder in its frame)
    fn apply(&self, i: usize, j: &mut Joint) {
        j.q_lower = self.lo[i];
        j.q_upper = self.hi[i];
        j.viscous = self.viscous[i];
        j.coulomb = self.coulomb[i];
        j.coulomb_asym = self.coulomb_asym[i];
        j.motor_inertia = self.motor_inertia[i];
        j.gear_ratio = self.gear_ratio[i];
        j.friction_offset = self.friction_offset[i];
        j.v_max = self.vmax[i];
        j.tau_max = self.taumax[i];
    }
}

/// Build a serial model from a DH table (arrays of length n). Used by `Robot.from_dh`.
#[pyfunction]
#[pyo3(signature = (name, convention, a, alpha, d, theta, joint_types, offset=None, qlim=None, mass=None, com=None, inertia=None, viscous=None, coulomb=None, motor_inertia=None, gear_ratio=None, base=None, tool=None, friction_offset=None, vmax=None, taumax=None))]
#[allow(clippy::too_many_arguments)]
fn model_from_dh_table(
    name: &str, convention: &str,
    a: &Bound<'_, PyAny>, alpha: &Bound<'_, PyAny>, d: &Bound<'_, PyAny>, theta: &Bound<'_, PyAny>, joint_types: &str,
    offset: Option<&Bound<'_, PyAny>>, qlim: Option<&Bound<'_, PyAny>>, mass: Option<&Bound<'_, PyAny>>,
    com: Option<&Bound<'_, PyAny>>, inertia: Option<&Bound<'_, PyAny>>, viscous: Option<&Bound<'_, PyAny>>,
    coulomb: Option<&Bound<'_, PyAny>>, motor_inertia: Option<&Bound<'_, PyAny>>, gear_ratio: Option<&Bound<'_, PyAny>>,
    base: Option<&Bound<'_, PyAny>>, tool: Option<&Bound<'_, PyAny>>,
    friction_offset: Option<&Bound<'_, PyAny>>, vmax: Option<&Bound<'_, PyAny>>, taumax: Option<&Bound<'_, PyAny>>,
) -> PyResult<PyModel> {
    errors::guarded("Robot.from_dh", || {
        let conv = Convention::parse(convention).map_err(err)?;
        let a = vec_arg(Some(a), "a", as_array(a, "a")?.len()?, 0.0)?;
        let n = a.len();
        let alpha = vec_arg(Some(alpha), "alpha", n, 0.0)?;
        let d = vec_arg(Some(d), "d", n, 0.0)?;
        let theta = vec_arg(Some(theta), "theta", n, 0.0)?;
        let types = parse_types(joint_types, n)?;
        let offset = vec_arg(offset, "offset", n, 0.0)?;
        let jp = JointParams::read(n, qlim, mass, com, inertia, viscous, coulomb, motor_inertia, gear_ratio, friction_offset, vmax, taumax)?;
        // inertias are given in the DH link frames: model_from_dh moves them to the body frames
        let links: Vec<DhLink> = (0..n)
            .map(|i| DhLink {
                a: a[i], alpha: alpha[i], d: d[i], theta: theta[i], jtype: types[i], offset: offset[i],
                q_lower: jp.lo[i], q_upper: jp.hi[i], mass: jp.mass[i], com: jp.com(i), inertia: jp.i_com(i),
                viscous: jp.viscous[i], coulomb: jp.coulomb[i], motor_inertia: jp.motor_inertia[i], gear_ratio: jp.gear_ratio[i],
            })
            .collect();
        let mut model = model_from_dh(name, &links, conv, se3_arg(base, "base")?, se3_arg(tool, "tool")?).map_err(err)?;
        for (i, j) in model.joints.iter_mut().enumerate() {
            jp.apply(i, j);
        }
        Ok(PyModel::from_model(model))
    })
}

/// Build a model from joints: parents (-1 for a root), types 'R'/'P', axes (n,3) in the joint
/// frame, placements (n,4,4) parent body -> joint frame, frame_post (n,4,4) body -> link frame,
/// inertias in the body frame. A serial chain of revolute joints is rebuilt on its modified-DH
/// frames for the chain kernels (link frames kept) unless `fast=False`.
#[pyfunction]
#[pyo3(signature = (name, parents, joint_types, axes, placements, frame_post=None, mass=None, com=None, inertia=None, qlim=None, viscous=None, coulomb=None, motor_inertia=None, gear_ratio=None, friction_offset=None, vmax=None, taumax=None, active=None, names=None, base=None, tool=None, tool_body=None, fast=true))]
#[allow(clippy::too_many_arguments)]
fn model_from_joints(
    name: &str, parents: Vec<i64>, joint_types: &str, axes: &Bound<'_, PyAny>, placements: &Bound<'_, PyAny>,
    frame_post: Option<&Bound<'_, PyAny>>, mass: Option<&Bound<'_, PyAny>>, com: Option<&Bound<'_, PyAny>>,
    inertia: Option<&Bound<'_, PyAny>>, qlim: Option<&Bound<'_, PyAny>>, viscous: Option<&Bound<'_, PyAny>>,
    coulomb: Option<&Bound<'_, PyAny>>, motor_inertia: Option<&Bound<'_, PyAny>>, gear_ratio: Option<&Bound<'_, PyAny>>,
    friction_offset: Option<&Bound<'_, PyAny>>, vmax: Option<&Bound<'_, PyAny>>, taumax: Option<&Bound<'_, PyAny>>,
    active: Option<Vec<bool>>, names: Option<Vec<String>>, base: Option<&Bound<'_, PyAny>>, tool: Option<&Bound<'_, PyAny>>,
    tool_body: Option<usize>, fast: bool,
) -> PyResult<PyModel> {
    errors::guarded("Robot.from_joints", || {
        let n = parents.len();
        let types = parse_types(joint_types, n)?;
        let axes = vec_arg(Some(axes), "axes", 3 * n, 0.0)?;
        let pl = vec_arg(Some(placements), "placements", 16 * n, 0.0)?;
        let fp = match frame_post {
            Some(o) if !o.is_none() => Some(vec_arg(Some(o), "frame_post", 16 * n, 0.0)?),
            _ => None,
        };
        let jp = JointParams::read(n, qlim, mass, com, inertia, viscous, coulomb, motor_inertia, gear_ratio, friction_offset, vmax, taumax)?;
        let active = active.unwrap_or_else(|| vec![true; n]);
        let names = names.unwrap_or_else(|| (1..=n).map(|i| format!("q{i}")).collect());
        if active.len() != n || names.len() != n {
            return Err(errors::shape("active and names", format!("{n} entries each"), format!("{} and {}", active.len(), names.len()), format!("active and names: expected {n} entries each, got {} and {}", active.len(), names.len())));
        }
        let mut joints = Vec::with_capacity(n);
        for i in 0..n {
            let parent = match parents[i] {
                p if p < 0 => None,
                p => Some(p as usize),
            };
            let x = Se3::from_row_major(&pl[16 * i..16 * i + 16]).map_err(|e| errors::what::<errors::RotationError>("placements", format!("placements[{i}]: {e}")))?;
            let mut j = Joint::new(&names[i], types[i], Vec3::new(axes[3 * i], axes[3 * i + 1], axes[3 * i + 2]), parent, x);
            if let Some(fp) = &fp {
                j.frame_post = Se3::from_row_major(&fp[16 * i..16 * i + 16]).map_err(|e| errors::what::<errors::RotationError>("frame_post", format!("frame_post[{i}]: {e}")))?;
            }
            j.inertia = Inertia { mass: jp.mass[i], com: jp.com(i), i_com: jp.i_com(i) };
            jp.apply(i, &mut j);
            j.active = active[i];
            joints.push(j);
        }
        let model = Model::new(name, joints, se3_arg(base, "base")?, se3_arg(tool, "tool")?, tool_body).map_err(err)?;
        // a serial chain of revolute joints runs on the chain kernels through its modified-DH frames
        Ok(PyModel::from_model(if fast { robodyn::model::canonical::on_fast_kernels(model) } else { model }))
    })
}

/// Build a model from a URDF document (its text). `fast=False` keeps the URDF's own link frames
/// as body frames (the general algorithms, for cross-checks) instead of a serial chain's
/// modified-DH frames.
#[pyfunction]
#[pyo3(signature = (xml, base_link=None, tip_link=None, fast=true))]
fn model_from_urdf(xml: &str, base_link: Option<&str>, tip_link: Option<&str>, fast: bool) -> PyResult<PyModel> {
    errors::guarded("Robot.from_urdf", || {
        let build = if fast { robodyn::model::urdf::model_from_urdf } else { robodyn::model::urdf::model_from_urdf_frames };
        Ok(PyModel::from_model(build(xml, base_link, tip_link).map_err(err)?))
    })
}

fn se3_to_vec(x: &Se3) -> Vec<f64> {
    let mut v = vec![0.0; 16];
    x.write_row_major(&mut v);
    v
}

#[pymethods]
impl PyModel {
    /// number of degrees of freedom (moving joints)
    ///
    /// >>> import robodyn as rd
    /// >>> rd.models.puma560().dof, rd.models.planar2r().dof
    /// (6, 2)
    #[getter]
    fn dof(&self) -> PyResult<usize> {
        Ok(self.model()?.nv())
    }
    /// the model's name
    #[getter(_core_name)]
    fn core_name(&self) -> PyResult<String> {
        Ok(self.model()?.name.clone())
    }
    /// gravity in the base frame [m/s^2], default (0, 0, -9.81); settable (3 finite values)
    ///
    /// >>> import robodyn as rd
    /// >>> r = rd.models.planar2r()
    /// >>> r.gravity
    /// array([ 0.  ,  0.  , -9.81])
    /// >>> r.gravity = [0.0, 0.0, -1.62]  # the Moon
    /// >>> r.gravity_torques(r.qz)  # N m, arm stretched out horizontally
    /// array([3.24, 0.81])
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let g = self.model()?.gravity;
        let (out, o) = new_raw(py, &[3])?;
        o.copy_from_slice(g.as_slice());
        Ok(out)
    }
    #[setter]
    fn set_gravity(&self, g: &Bound<'_, PyAny>) -> PyResult<()> {
        let mut m = (*self.model()?).clone();
        m.gravity = crate::convert::vec3_arg(Some(g), "gravity", m.gravity, "a base-frame vector in m/s^2")?;
        self.set_model(m);
        Ok(())
    }

    /// the whole description as a dict of numpy arrays (used by the Python layer)
    fn _describe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let m = self.model()?;
        let n = m.nv();
        let dct = PyDict::new(py);
        let np = py.import("numpy")?;
        let arr = |v: Vec<f64>, shape: Vec<usize>| -> PyResult<Bound<'py, PyAny>> { np.call_method1("reshape", (np.call_method1("array", (v,))?, shape)) };
        // the joints as built (a chain run on its modified-DH frames describes its own frames)
        let built = robodyn::model::canonical::as_built(&m);
        let joints = &built;
        dct.set_item("name", m.name.clone())?;
        dct.set_item("parents", joints.iter().map(|j| j.parent.map(|p| p as i64).unwrap_or(-1)).collect::<Vec<_>>())?;
        dct.set_item("joint_types", joints.iter().map(|j| j.jtype.letter()).collect::<String>())?;
        dct.set_item("names", joints.iter().map(|j| j.name.clone()).collect::<Vec<_>>())?;
        dct.set_item("active", joints.iter().map(|j| j.active).collect::<Vec<_>>())?;
        dct.set_item("axes", arr(joints.iter().flat_map(|j| j.axis.iter().copied().collect::<Vec<_>>()).collect(), vec![n, 3])?)?;
        dct.set_item("placements", arr(joints.iter().flat_map(|j| se3_to_vec(&j.x_tree)).collect(), vec![n, 4, 4])?)?;
        dct.set_item("frame_post", arr(joints.iter().flat_map(|j| se3_to_vec(&j.frame_post)).collect(), vec![n, 4, 4])?)?;
        dct.set_item("mass", arr(joints.iter().map(|j| j.inertia.mass).collect(), vec![n])?)?;
        dct.set_item("com", arr(joints.iter().flat_map(|j| j.inertia.com.iter().copied().collect::<Vec<_>>()).collect(), vec![n, 3])?)?;
        dct.set_item("inertia", arr(joints.iter().flat_map(|j| j.inertia.i_com.transpose().iter().copied().collect::<Vec<_>>()).collect(), vec![n, 3, 3])?)?;
        let mut ql = joints.iter().map(|j| j.q_lower).collect::<Vec<_>>();
        ql.extend(joints.iter().map(|j| j.q_upper));
        dct.set_item("qlim", arr(ql, vec![2, n])?)?;
        for (key, f) in [
            ("viscous", (|j: &Joint| j.viscous) as fn(&Joint) -> f64),
            ("coulomb", |j: &Joint| j.coulomb),
            ("coulomb_asym", |j: &Joint| j.coulomb_asym),
            ("friction_offset", |j: &Joint| j.friction_offset),
            ("motor_inertia", |j: &Joint| j.motor_inertia),
            ("gear_ratio", |j: &Joint| j.gear_ratio),
            ("vmax", |j: &Joint| j.v_max),
            ("taumax", |j: &Joint| j.tau_max),
        ] {
            dct.set_item(key, arr(joints.iter().map(f).collect(), vec![n])?)?;
        }
        dct.set_item("base", arr(se3_to_vec(&m.base), vec![4, 4])?)?;
        dct.set_item("tool", arr(se3_to_vec(&m.tool), vec![4, 4])?)?;
        dct.set_item("tool_body", m.tool_body)?;
        dct.set_item("gravity", arr(m.gravity.iter().copied().collect(), vec![3])?)?;
        // the root link (fixed to the base; base frame): no algorithm moves it
        let root = &m.root_inertia;
        dct.set_item("root_mass", root.mass)?;
        dct.set_item("root_com", arr(root.com.iter().copied().collect(), vec![3])?)?;
        dct.set_item("root_inertia", arr(root.i_com.transpose().iter().copied().collect(), vec![3, 3])?)?;
        Ok(dct)
    }

    /// replace the root link's inertia (mass [kg], COM (3,) [m] and inertia about the COM (3, 3)
    /// [kg m^2], base frame), checked as a body's is; used by the Python layer's builders
    fn _set_root_inertia(&self, mass: f64, com: &Bound<'_, PyAny>, inertia: &Bound<'_, PyAny>) -> PyResult<()> {
        let c = vec_arg(Some(com), "root com", 3, 0.0)?;
        let i = vec_arg(Some(inertia), "root inertia", 9, 0.0)?;
        let root = Inertia { mass, com: Vec3::new(c[0], c[1], c[2]), i_com: mat3(&i) };
        let m = (*self.model()?).clone().with_root_inertia(root).map_err(err)?;
        self.set_model(m);
        Ok(())
    }
}

/// Panic inside the boundary guard (used by tests/test_errors.py to check that a Rust panic reaches
/// Python as a `robodyn.InternalError` naming the call, never as a crash).
#[pyfunction]
fn _check_panic_guard() -> PyResult<()> {
    errors::guarded("_check_panic_guard", || -> PyResult<()> { panic!("a deliberate panic") })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_check_panic_guard, m)?)?;
    m.add_function(wrap_pyfunction!(model_from_dh_table, m)?)?;
    m.add_function(wrap_pyfunction!(model_from_joints, m)?)?;
    m.add_function(wrap_pyfunction!(model_from_urdf, m)?)?;
    Ok(())
}
