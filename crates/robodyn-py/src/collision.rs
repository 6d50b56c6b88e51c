//! Bindings of the collision layer: `_core.CollisionModel` (a core `GeometryModel`: objects,
//! pairs) and its queries against a `_core.Model` (distances, the boolean check, the distance
//! Jacobian), one configuration or a batch in parallel without the GIL. `robodyn.collision`
//! (Python) builds it from URDF, shapes and scenes.
use crate::convert::{self, as_array, array_data, fast_q, new_raw, read_pose};
use crate::errors::{self, err, guarded};
use crate::PyModel;
use numpy::PyArrayMethods;
use pyo3::prelude::*;
use robodyn::collision::{compute_distances, distance_jacobian, in_collision, GeometryModel, GeometryObject, Shape, DISTANCE_LEN};
use robodyn::math::{Se3, Vec3};
use robodyn::{Data, Model};
use std::cell::RefCell;
use std::sync::Arc;

thread_local! {
    /// this thread's object poses and distances (the work buffers of the queries)
    static WORK: RefCell<(Vec<Se3>, Vec<f64>)> = const { RefCell::new((Vec::new(), Vec::new())) };
}

/// collision objects (shapes on bodies or in the world) and the pairs to check
#[pyclass(module = "robodyn._core", name = "CollisionModel")]
#[derive(Clone, Default)]
pub(crate) struct PyCollisionModel {
    inner: Arc<GeometryModel>,
}

/// a shape from its kind and sizes ("sphere" [r], "capsule" [r, length], "cylinder" [r, length],
/// "box" [x, y, z], "convex" (points), "halfspace" [nx, ny, nz, offset])
fn make_shape(kind: &str, params: &[f64], points: Option<&Bound<'_, PyAny>>) -> PyResult<Shape> {
    let need = |k: usize| -> PyResult<()> {
        if params.len() != k {
            return Err(errors::shape(kind, format!("{k} sizes"), params.len().to_string(), format!("{kind}: expected {k} sizes, got {}", params.len())));
        }
        Ok(())
    };
    let s = match kind {
        "sphere" => need(1).and_then(|_| Shape::sphere(params[0]).map_err(err)),
        "capsule" => need(2).and_then(|_| Shape::capsule(params[0], params[1]).map_err(err)),
        "cylinder" => need(2).and_then(|_| Shape::cylinder(params[0], params[1]).map_err(err)),
        "box" => need(3).and_then(|_| Shape::cuboid(Vec3::new(params[0], params[1], params[2])).map_err(err)),
        "halfspace" => need(4).and_then(|_| Shape::half_space(Vec3::new(params[0], params[1], params[2]), params[3]).map_err(err)),
        "convex" => {
            let p = points.ok_or_else(|| errors::what::<errors::RangeError>("convex", "convex: points (M, 3) are needed".into()))?;
            let a = as_array(p, "points")?;
            let (d, shape) = array_data(&a);
            if shape.len() != 2 || shape[1] != 3 {
                return Err(errors::shape("points", "(M, 3)", format!("{shape:?}"), format!("points: expected (M, 3), got {shape:?}")));
            }
            let pts: Vec<Vec3> = d.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect();
            Shape::convex(&pts).map_err(err)
        }
        _ => Err(errors::what::<errors::UnknownNameError>("shape", format!("unknown shape kind '{kind}' (sphere, capsule, cylinder, box, convex, halfspace)"))),
    }?;
    Ok(s)
}

impl PyCollisionModel {
    /// `f` at q into an array of `dims` per configuration (a float for no dims), a batch in
    /// parallel without the GIL; one configuration the fast way where it can: this thread's Data
    /// (no allocation), q read in place (a list, or values to check and report, go the general way)
    fn answer<'py, F>(&self, py: Python<'py>, model: &PyModel, q: &Bound<'py, PyAny>, dims: &[usize], f: F) -> PyResult<Bound<'py, PyAny>>
    where
        F: Fn(&Model, &mut Data, &GeometryModel, &[f64], &mut [f64]) -> robodyn::Result<()> + Sync,
    {
        {
            let mut lease = model.lease()?;
            let (m, data) = lease.split();
            if let Some(qs) = fast_q(q, m, model.enforce()) {
                let g = self.checked(m)?;
                if dims.is_empty() {
                    let mut o = [0.0];
                    f(m, data, &g, qs, &mut o).map_err(err)?;
                    return Ok(o[0].into_pyobject(py)?.into_any());
                }
                let (arr, o) = new_raw(py, dims)?;
                f(m, data, &g, qs, o).map_err(err)?;
                return Ok(arr);
            }
        }
        let m = model.model()?;
        let g = self.checked(&m)?;
        let arr = as_array(q, "q")?;
        let qi = model.q_rows(&arr, "q", &m)?;
        convert::run(py, &m, qi.rows, dims, None, &[Some(&qi)], |mm, d, k, o| f(mm, d, &g, qi.row(k), o))
    }

    /// check that the objects' bodies exist in `model` (the robot may have been rebuilt)
    pub(crate) fn checked(&self, model: &robodyn::Model) -> PyResult<Arc<GeometryModel>> {
        let n = model.nv();
        if let Some(o) = self.inner.objects.iter().find(|o| o.body.is_some_and(|b| b >= n)) {
            return Err(errors::what::<errors::ModelError>("collision", format!("collision object '{}' sits on body {} but the robot has {n} joints", o.name, o.body.unwrap_or(0))));
        }
        Ok(self.inner.clone())
    }
}

#[pymethods]
impl PyCollisionModel {
    #[new]
    fn new() -> Self {
        PyCollisionModel::default()
    }

    /// add an object: name, link name, body (joint index; None for the base or, with link
    /// "world", the world), placement (4, 4), shape kind, sizes, points (convex); its index
    #[pyo3(signature = (model, name, link, body, placement, kind, params, points=None))]
    #[allow(clippy::too_many_arguments)]
    fn add(&mut self, model: &PyModel, name: &str, link: &str, body: Option<usize>, placement: &Bound<'_, PyAny>, kind: &str, params: Vec<f64>, points: Option<Bound<'_, PyAny>>) -> PyResult<usize> {
        guarded("CollisionModel.add", || {
            let m = model.model()?;
            let shape = Arc::new(make_shape(kind, &params, points.as_ref())?);
            let placement = read_pose(placement, "pose", "one pose per object")?;
            let obj = GeometryObject { name: name.into(), link: link.into(), body, placement, in_body: placement, shape };
            Arc::make_mut(&mut self.inner).add(&m, obj).map_err(err)
        })
    }

    /// move object `index` to `placement` (4, 4)
    fn set_placement(&mut self, model: &PyModel, index: usize, placement: &Bound<'_, PyAny>) -> PyResult<()> {
        let x = read_pose(placement, "pose", "one pose per object")?;
        let m = model.model()?;
        Arc::make_mut(&mut self.inner).set_placement(&m, index, x).map_err(err)
    }

    /// the candidate pairs (different, non-adjacent links) and the dropped ones with reasons
    fn candidate_pairs(&self, model: &PyModel) -> PyResult<(Vec<(usize, usize)>, Vec<(usize, usize, String)>)> {
        let m = model.model()?;
        let (keep, drop) = self.inner.candidate_pairs(&m);
        Ok((keep, drop.into_iter().map(|d| (d.a, d.b, d.reason)).collect()))
    }

    /// set the pairs to check
    fn set_pairs(&mut self, pairs: Vec<(usize, usize)>) -> PyResult<()> {
        Arc::make_mut(&mut self.inner).set_pairs(pairs).map_err(err)
    }

    /// the pairs checked (object indexes)
    #[getter]
    fn pairs(&self) -> Vec<(usize, usize)> {
        self.inner.pairs.clone()
    }

    /// the objects' names
    #[getter]
    fn names(&self) -> Vec<String> {
        self.inner.objects.iter().map(|o| o.name.clone()).collect()
    }

    /// the objects' link names
    #[getter]
    fn links(&self) -> Vec<String> {
        self.inner.objects.iter().map(|o| o.link.clone()).collect()
    }

    /// the objects' bodies (None: base or world)
    #[getter]
    fn bodies(&self) -> Vec<Option<usize>> {
        self.inner.objects.iter().map(|o| o.body).collect()
    }

    /// the objects' placements (K, 4, 4) as row-major lists
    #[getter]
    fn placements(&self) -> Vec<Vec<f64>> {
        self.inner.objects.iter().map(|o| { let mut v = vec![0.0; 16]; o.placement.write_row_major(&mut v); v }).collect()
    }

    /// the objects' shapes as (kind, sizes, vertices)
    #[getter]
    fn shapes(&self) -> Vec<(String, Vec<f64>, Vec<[f64; 3]>)> {
        use robodyn::collision::shape::ShapeKind as K;
        self.inner.objects.iter().map(|o| match &o.shape.kind {
            K::Sphere { radius } => ("sphere".into(), vec![*radius], vec![]),
            K::Capsule { radius, half_length } => ("capsule".into(), vec![*radius, 2.0 * half_length], vec![]),
            K::Cylinder { radius, half_length } => ("cylinder".into(), vec![*radius, 2.0 * half_length], vec![]),
            K::Box { half } => ("box".into(), (half * 2.0).as_slice().to_vec(), vec![]),
            K::Convex { points } => ("convex".into(), vec![], points.iter().map(|p| [p.x, p.y, p.z]).collect()),
            K::HalfSpace { normal, offset } => ("halfspace".into(), vec![normal.x, normal.y, normal.z, *offset], vec![]),
        }).collect()
    }

    /// this model with the world objects of `scene` added and every robot object paired with
    /// each of them (after the robot's own pairs)
    fn with_obstacles(&self, model: &PyModel, scene: &PyCollisionModel) -> PyResult<PyCollisionModel> {
        let m = model.model()?;
        let mut g = (*self.inner).clone();
        let robot = g.objects.len();
        let mut pairs = g.pairs.clone();
        for o in &scene.inner.objects {
            let k = g.add(&m, o.clone()).map_err(err)?;
            pairs.extend((0..robot).map(|a| (a, k)));
        }
        g.set_pairs(pairs).map_err(err)?;
        Ok(PyCollisionModel { inner: Arc::new(g) })
    }

    /// every pair's [d, p_a (3), p_b (3), normal (3)] at q: (P, 10), a batch (N, P, 10)
    fn distances<'py>(&self, py: Python<'py>, model: &PyModel, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        guarded("distances", || {
            let p = self.inner.pairs.len();
            let one = |m: &Model, d: &mut Data, g: &GeometryModel, qs: &[f64], o: &mut [f64]| WORK.with_borrow_mut(|(poses, _)| compute_distances(m, d, g, qs, poses, o));
            self.answer(py, model, q, &[p, DISTANCE_LEN], one)
        })
    }

    /// the index of the first pair closer than `margin` at q, -1 when none: an int, a batch (N,)
    #[pyo3(signature = (model, q, margin=0.0))]
    fn first_collision<'py>(&self, py: Python<'py>, model: &PyModel, q: &Bound<'py, PyAny>, margin: f64) -> PyResult<Bound<'py, PyAny>> {
        guarded("in_collision", || {
            if !margin.is_finite() {
                return Err(errors::what::<errors::RangeError>("margin", format!("margin: must be finite, got {margin}")));
            }
            let one = |m: &Model, d: &mut Data, g: &GeometryModel, qs: &[f64], o: &mut [f64]| {
                let hit = WORK.with_borrow_mut(|(poses, _)| in_collision(m, d, g, qs, margin, poses))?;
                o[0] = hit.map_or(-1.0, |h| h as f64);
                Ok(())
            };
            self.answer(py, model, q, &[], one)
        })
    }

    /// the distance Jacobian d(d_k)/dq at q: (P, n), a batch (N, P, n)
    fn distance_jacobian<'py>(&self, py: Python<'py>, model: &PyModel, q: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        guarded("distance_jacobian", || {
            let p = self.inner.pairs.len();
            let rows = |m: &Model, d: &mut Data, g: &GeometryModel, qs: &[f64], o: &mut [f64]| {
                WORK.with_borrow_mut(|(poses, dist)| {
                    dist.resize(p * DISTANCE_LEN, 0.0);
                    compute_distances(m, d, g, qs, poses, dist)?;
                    distance_jacobian(m, d, g, dist, o);
                    Ok(())
                })
            };
            let n = model.lease()?.model().nv();
            self.answer(py, model, q, &[p, n], rows)
        })
    }

    /// distances and Jacobians in one pass: ((P, 10), (P, n)) at one q
    fn distances_and_jacobian<'py>(&self, py: Python<'py>, model: &PyModel, q: &Bound<'py, PyAny>) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        guarded("distance_jacobian", || {
            let m = model.model()?;
            let g = self.checked(&m)?;
            let arr = as_array(q, "q")?;
            let qi = model.q_rows(&arr, "q", &m)?;
            if qi.rows.is_some() {
                return Err(errors::shape("q", "(n,)", "a batch", "distances_and_jacobian: one configuration (n,)".into()));
            }
            let (p, n) = (g.pairs.len(), m.nv());
            let da = convert::new_array(py, Some(p), &[DISTANCE_LEN]);
            let ja = convert::new_array(py, Some(p), &[n]);
            {
                let mut dw = da.readwrite();
                let mut jw = ja.readwrite();
                let (ds, js) = (dw.as_slice_mut().map_err(|e| errors::what::<errors::InternalError>("out", e.to_string()))?, jw.as_slice_mut().map_err(|e| errors::what::<errors::InternalError>("out", e.to_string()))?);
                let mut data = m.data();
                WORK.with_borrow_mut(|(poses, _)| compute_distances(&m, &mut data, &g, qi.row(0), poses, ds)).map_err(err)?;
                distance_jacobian(&m, &data, &g, ds, js);
            }
            Ok((da.into_any(), ja.into_any()))
        })
    }
}

/// add the class to the module
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyCollisionModel>()
}
