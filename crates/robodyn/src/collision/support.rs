//! Support maps of the shapes' cores for our GJK: a shape is its core (a point, a segment, a
//! cylinder, a box, a convex hull) grown by a radius (a sphere's, a capsule's; 0 otherwise), as
//! in van den Bergen, Collision Detection in Interactive 3D Environments, 2003, sect. 4.3.
//! Everything is in the shape's own frame; `Hull` keeps its vertex graph, so its support point
//! is found by hill climbing from the last one (coal's way) instead of a scan of every vertex.
use crate::math::Vec3;
use crate::simd::{fm, Lanes, Ln};

/// four neighbours of a hull vertex side by side (structure of arrays, one AVX2 register per
/// coordinate); a vertex's last row is padded with the vertex itself, which never beats it
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
struct Row {
    /// the neighbours' coordinates [m]
    x: Lanes<4>,
    y: Lanes<4>,
    z: Lanes<4>,
    /// their vertex indexes (as f64: exact, and blended in the same registers as the dot products)
    id: Lanes<4>,
}

/// the vertices of a convex hull and their neighbours (the edges of the hull), in rows of four
#[derive(Clone, Debug, PartialEq)]
pub struct HullGraph {
    /// the hull's vertices, in the shape's frame [m]
    pub points: Vec<Vec3>,
    /// rows of vertex i: `rows[first[i]..first[i + 1]]` (first has points + 1 entries)
    first: Vec<u32>,
    /// the neighbours of every vertex, four to a row
    rows: Vec<Row>,
    /// the mean of the vertices (a point inside, GJK's first guess)
    pub centre: Vec3,
    /// the vertex farthest along the centre direction of each cell of a cube map (6 faces of
    /// CELLS x CELLS cells; face 2 k + s is the axis k, + for s = 0): the climb's start
    starts: Vec<u32>,
}

/// cells per edge of a face of the cube map of climb starts
const CELLS: usize = 8;

/// the cube map's cell of direction u (u non-zero): face 2 k + s, then row, column
#[inline(always)]
fn cell(u: &Vec3) -> usize {
    let (ax, ay, az) = (u.x.abs(), u.y.abs(), u.z.abs());
    let (k, m) = if ax >= ay && ax >= az { (0, ax) } else if ay >= az { (1, ay) } else { (2, az) };
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    // floor((c / m + 1) CELLS / 2) below CELLS, without a division: the cell edges c passes
    let at = |c: f64| (1..CELLS).filter(|&j| c >= (2.0 * j as f64 / CELLS as f64 - 1.0) * m).count();
    let face = 2 * k + usize::from(u[k] < 0.0);
    (face * CELLS + at(u[i])) * CELLS + at(u[j])
}

/// the centre direction of cube-map cell `c`
fn cell_direction(c: usize) -> Vec3 {
    let (face, row, col) = (c / (CELLS * CELLS), (c / CELLS) % CELLS, c % CELLS);
    let (k, sign) = (face / 2, if face % 2 == 0 { 1.0 } else { -1.0 });
    let mid = |t: usize| (t as f64 + 0.5) / CELLS as f64 * 2.0 - 1.0;
    let mut u = Vec3::zeros();
    u[k] = sign;
    u[(k + 1) % 3] = mid(row);
    u[(k + 2) % 3] = mid(col);
    u
}

/// a hint that names no vertex: the climb starts from the cube map's vertex for u
pub const NO_HINT: u32 = u32::MAX;

/// u . p as every climb step computes it (the same rounding for a vertex wherever it is read,
/// so each step strictly increases it and the climb ends)
#[inline(always)]
fn dot<const F: bool>(p: &Vec3, u: &Vec3) -> f64 {
    fm::<f64, F>(p.x, u.x, fm::<f64, F>(p.y, u.y, p.z * u.z))
}

impl HullGraph {
    /// the graph of `points` with the undirected `edges` (vertex index pairs)
    pub fn new(points: Vec<Vec3>, edges: &[[u32; 2]]) -> HullGraph {
        let n = points.len();
        // each vertex's neighbours
        let mut adjacent = vec![Vec::new(); n];
        for e in edges {
            adjacent[e[0] as usize].push(e[1]);
            adjacent[e[1] as usize].push(e[0]);
        }
        // in rows of four, the last padded with the vertex itself
        let mut first = Vec::with_capacity(n + 1);
        let mut rows = Vec::new();
        for (i, nb) in adjacent.iter().enumerate() {
            first.push(rows.len() as u32);
            for chunk in nb.chunks(4) {
                let mut r = Row::default();
                for k in 0..4 {
                    let j = chunk.get(k).map_or(i, |&j| j as usize);
                    (r.x[k], r.y[k], r.z[k], r.id[k]) = (points[j].x, points[j].y, points[j].z, j as f64);
                }
                rows.push(r);
            }
        }
        first.push(rows.len() as u32);
        let centre = points.iter().sum::<Vec3>() / n.max(1) as f64;
        let starts = (0..6 * CELLS * CELLS)
            .map(|c| {
                let d = cell_direction(c);
                (0..n).max_by(|&i, &j| points[i].dot(&d).total_cmp(&points[j].dot(&d))).unwrap_or(0) as u32
            })
            .collect();
        HullGraph { points, first, rows, centre, starts }
    }

    /// the climb's start for direction `u` without a hint: the cube map's vertex for u
    #[inline(always)]
    fn start(&self, u: &Vec3) -> usize {
        if !(u.x != 0.0 || u.y != 0.0 || u.z != 0.0) {
            return 0;
        }
        self.starts[cell(u)] as usize
    }

    /// the vertex farthest along `u`, climbing from the better of vertex `*hint` (updated;
    /// `NO_HINT`: none) and the cube map's vertex for u: on a convex polytope a vertex with no better neighbour is the
    /// best of all (the simplex method's argument); each step goes to the best neighbour
    #[inline]
    pub fn support(&self, u: &Vec3, hint: &mut u32) -> Vec3 {
        self.support_with::<false>(u, hint)
    }

    /// `support` with fused multiply-adds where `F` (the kernels' twin for AVX2 + FMA: the four
    /// neighbours of a row in one register)
    #[inline(always)]
    pub fn support_with<const F: bool>(&self, u: &Vec3, hint: &mut u32) -> Vec3 {
        // the start: the better of the hint and the cube map's vertex for u (a hint from a far
        // direction, as EPA's faces give, would climb a long way)
        let mut i = self.start(u);
        let mut best = dot::<F>(&self.points[i], u);
        if let Some(p) = self.points.get(*hint as usize) {
            let d = dot::<F>(p, u);
            if d > best {
                (i, best) = (*hint as usize, d);
            }
        }
        let (ux, uy, uz) = (Lanes::<4>::splat(u.x), Lanes::<4>::splat(u.y), Lanes::<4>::splat(u.z));
        loop {
            // the largest u . p of i's neighbours, lane by lane over its rows (no branch)
            let rows = &self.rows[self.first[i] as usize..self.first[i + 1] as usize];
            let row_dot = |r: &Row| fm::<_, F>(r.x, ux, fm::<_, F>(r.y, uy, r.z * uz));
            let mut m = Lanes::<4>::splat(best);
            for r in rows {
                let d = row_dot(r);
                m = Lanes(std::array::from_fn(|k| if d[k] > m[k] { d[k] } else { m[k] }));
            }
            let top = m[0].max(m[1]).max(m[2].max(m[3]));
            // none better than i: i is the support vertex
            if !(top > best) {
                break;
            }
            // the neighbour that has it (the same dot products again, bit for bit)
            i = rows.iter().find_map(|r| {
                let d = row_dot(r);
                (0..4).find(|&k| d[k] == top).map(|k| r.id[k] as usize)
            }).unwrap_or(i);
            best = top;
        }
        *hint = i as u32;
        self.points[i]
    }
}

/// the core of a shape (the shape less its radius), in the shape's frame
#[derive(Clone, Debug, PartialEq)]
pub enum Core {
    /// the origin (a sphere's centre)
    Point,
    /// the segment z in [-half_length, half_length] (a capsule's axis)
    Segment {
        /// [m]
        half_length: f64,
    },
    /// a solid cylinder along z
    Cylinder {
        /// [m]
        radius: f64,
        /// [m]
        half_length: f64,
    },
    /// a box |x_i| <= half_i
    Box {
        /// [m]
        half: Vec3,
    },
    /// a convex hull with its vertex graph
    Hull(HullGraph),
    /// no support map (a half-space)
    None,
}

/// +a where s >= 0, -a otherwise
#[inline]
fn signed(a: f64, s: f64) -> f64 {
    if s >= 0.0 {
        a
    } else {
        -a
    }
}

impl Core {
    /// the point of the core farthest along `u` (shape frame); `hint` is the hull's last vertex
    #[inline]
    pub fn support(&self, u: &Vec3, hint: &mut u32) -> Vec3 {
        self.support_with::<false>(u, hint)
    }

    /// `support`, with fused multiply-adds in a hull's climb where `F` (`HullGraph::support_with`)
    #[inline(always)]
    pub fn support_with<const F: bool>(&self, u: &Vec3, hint: &mut u32) -> Vec3 {
        match self {
            Core::Point | Core::None => Vec3::zeros(),
            Core::Segment { half_length } => Vec3::new(0.0, 0.0, signed(*half_length, u.z)),
            Core::Cylinder { radius, half_length } => {
                let l = (u.x * u.x + u.y * u.y).sqrt();
                let z = signed(*half_length, u.z);
                if l > 0.0 {
                    let k = radius / l;
                    Vec3::new(u.x * k, u.y * k, z)
                } else {
                    Vec3::new(0.0, 0.0, z)
                }
            }
            Core::Box { half } => Vec3::new(signed(half.x, u.x), signed(half.y, u.y), signed(half.z, u.z)),
            Core::Hull(g) => g.support_with::<F>(u, hint),
        }
    }

    /// a point inside the core (its centre), the start of GJK's search
    #[inline]
    pub fn centre(&self) -> Vec3 {
        match self {
            Core::Hull(g) => g.centre,
            _ => Vec3::zeros(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_climb_finds_the_scan_best() {
        // a hull of points on an ellipsoid (parry's hull for its edges), against a full scan
        let pts: Vec<Vec3> = (0..300)
            .map(|k| {
                let (t, f) = (k as f64 * 2.399963, (1.0 - 2.0 * (k as f64 + 0.5) / 300.0).acos());
                Vec3::new(0.3 * f.sin() * t.cos(), 0.1 * f.sin() * t.sin(), 0.2 * f.cos())
            })
            .collect();
        let s = crate::collision::Shape::convex(&pts).unwrap();
        let Core::Hull(g) = s.core() else { panic!("a hull") };
        let mut hint = NO_HINT;
        for k in 0..500 {
            if k % 7 == 0 {
                hint = NO_HINT;
            }
            let u = Vec3::new((k as f64 * 0.37).sin(), (k as f64 * 0.91).cos(), (k as f64 * 0.13).sin() - 0.2);
            let p = g.support(&u, &mut hint);
            let best = g.points.iter().map(|q| q.dot(&u)).fold(f64::MIN, f64::max);
            assert!(best - p.dot(&u) < 1e-15, "direction {k}");
        }
    }

    /// the hull of `pts` as a graph
    fn graph(pts: &[Vec3]) -> HullGraph {
        let s = crate::collision::Shape::convex(pts).unwrap();
        let Core::Hull(g) = s.core() else { panic!("a hull") };
        g.clone()
    }

    #[test]
    fn both_climbs_find_the_scan_best_from_any_hint() {
        // a cone: its apex has 48 neighbours (12 rows of four), the base vertices 3 or more; the
        // scalar climb and its fused twin, from every vertex as the hint and from none
        let mut pts: Vec<Vec3> = (0..48).map(|k| { let t = k as f64 * std::f64::consts::TAU / 48.0; Vec3::new(0.2 * t.cos(), 0.2 * t.sin(), 0.0) }).collect();
        pts.push(Vec3::new(0.01, -0.02, 0.5));
        let g = graph(&pts);
        let apex = g.points.iter().position(|p| p.z > 0.4).unwrap();
        assert_eq!(g.first[apex + 1] - g.first[apex], 12, "the apex's rows");
        for k in 0..200 {
            let u = Vec3::new((k as f64 * 0.37).sin(), (k as f64 * 0.91).cos(), (k as f64 * 0.13).sin() - 0.3);
            let best = g.points.iter().map(|q| q.dot(&u)).fold(f64::MIN, f64::max);
            for start in (0..g.points.len() as u32).chain([NO_HINT, 10_000]) {
                let (mut h0, mut h1) = (start, start);
                let (p0, p1) = (g.support_with::<false>(&u, &mut h0), g.support_with::<true>(&u, &mut h1));
                assert!(best - p0.dot(&u) < 1e-15 && best - p1.dot(&u) < 1e-15, "direction {k}, hint {start}");
                assert_eq!(g.points[h0 as usize], p0, "the hint names the support vertex");
                assert_eq!(g.points[h1 as usize], p1);
            }
        }
    }

    #[test]
    fn every_row_holds_the_neighbours_and_pads_with_the_vertex() {
        let pts: Vec<Vec3> = (0..40).map(|k| { let (t, f) = (k as f64 * 2.399963, (1.0 - 2.0 * (k as f64 + 0.5) / 40.0).acos()); Vec3::new(f.sin() * t.cos(), f.sin() * t.sin(), f.cos()) }).collect();
        let g = graph(&pts);
        for i in 0..g.points.len() {
            let rows = &g.rows[g.first[i] as usize..g.first[i + 1] as usize];
            let ids: Vec<usize> = rows.iter().flat_map(|r| (0..4).map(|k| r.id[k] as usize)).collect();
            // 3 or more neighbours on a closed triangulated hull, the padding (i itself) last
            let n = ids.iter().filter(|&&j| j != i).count();
            assert!(n >= 3 && ids[n..].iter().all(|&j| j == i) && ids.len() - n < 4, "vertex {i}: {ids:?}");
            for r in rows {
                for k in 0..4 {
                    assert_eq!(Vec3::new(r.x[k], r.y[k], r.z[k]), g.points[r.id[k] as usize]);
                }
            }
        }
    }

    #[test]
    fn cube_map_cells_hold_their_directions() {
        // the cell of each cell's centre direction is that cell, and a direction's cell start
        // vertex is the best along that cell's centre
        for c in 0..6 * CELLS * CELLS {
            assert_eq!(cell(&(cell_direction(c) * 3.0)), c);
        }
        assert_eq!(cell(&Vec3::new(1.0, 1.0, 1.0)), cell(&Vec3::new(2.0, 2.0, 2.0)));
        assert!(cell(&Vec3::new(1.0, -1.0, 1.0)) < 6 * CELLS * CELLS);
    }

    #[test]
    fn cylinder_and_box_supports() {
        let mut h = 0;
        let c = Core::Cylinder { radius: 0.2, half_length: 0.5 };
        assert_eq!(c.support(&Vec3::new(3.0, 4.0, -1.0), &mut h), Vec3::new(0.12, 0.16, -0.5));
        let b = Core::Box { half: Vec3::new(1.0, 2.0, 3.0) };
        assert_eq!(b.support(&Vec3::new(-1.0, 0.5, -0.1), &mut h), Vec3::new(-1.0, 2.0, -3.0));
    }
}
