//! Where the all-pair distances of a collision model go: forward kinematics and object poses,
//! then the narrow phase per pair kind (sphere-sphere, sphere-cylinder, cylinder-cylinder, and
//! among those the penetrating ones), from a dump of the model and configurations written by
//! `benches/collision_dump.py` (example-robot-data's panda_collision.urdf with panda.srdf):
//! `cargo run --release -p robodyn --example collision_breakdown -- /tmp/panda_collision.txt`.
//! The dump's last rows (coal-free: robodyn's own answer at the first configuration, from
//! Python) are checked first, so the timing is of the same model.
use robodyn::collision::distance::{compute_distances, pair_distance, update_poses};
use robodyn::collision::{GeometryModel, GeometryObject, Shape, DISTANCE_LEN};
use robodyn::math::Se3;
use robodyn::model::data::Data;
use robodyn::model::urdf::model_from_urdf;
use std::sync::Arc;
use std::time::Instant;

/// seconds per call of `f`, the best of 5 runs of `reps` calls (short runs, the best of many:
/// on a shared machine a long one is mostly the time others had the core)
fn time(reps: usize, f: impl FnMut()) -> f64 {
    time_runs(5, reps, f)
}

/// seconds per call of `f`, the best of `runs` runs of `reps` calls
fn time_runs(runs: usize, reps: usize, mut f: impl FnMut()) -> f64 {
    (0..runs)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..reps {
                f();
            }
            t.elapsed().as_secs_f64() / reps as f64
        })
        .fold(f64::MAX, f64::min)
}

fn main() {
    let path = std::env::args().nth(1).expect("usage: collision_breakdown DUMP (written by benches/collision_dump.py)");
    let text = std::fs::read_to_string(&path).expect("the dump");
    let mut lines = text.lines();
    let urdf = std::fs::read_to_string(lines.next().unwrap()).expect("the URDF the dump names");
    let head: Vec<usize> = lines.next().unwrap().split_whitespace().map(|v| v.parse().unwrap()).collect();
    let (n_obj, n_pairs, n_q, nq) = (head[0], head[1], head[2], head[3]);
    let model = model_from_urdf(&urdf, None, None).unwrap();
    let mut data = Data::new(&model);
    let mut geom = GeometryModel::new();
    // the objects: kind, body (-1 none), sizes, placement (16, row-major)
    for k in 0..n_obj {
        let f: Vec<&str> = lines.next().unwrap().split_whitespace().collect();
        let v: Vec<f64> = f[2..].iter().map(|s| s.parse().unwrap()).collect();
        let (shape, rest) = match f[0] {
            "sphere" => (Shape::sphere(v[0]).unwrap(), &v[1..]),
            "cylinder" => (Shape::cylinder(v[0], v[1]).unwrap(), &v[2..]),
            other => panic!("kind {other} not in this breakdown"),
        };
        let body: i64 = f[1].parse().unwrap();
        let placement = Se3::from_row_major(rest).unwrap();
        let obj = GeometryObject { name: format!("o{k}"), link: "l".into(), body: (body >= 0).then_some(body as usize), placement, in_body: placement, shape: Arc::new(shape) };
        geom.add(&model, obj).unwrap();
    }
    let pairs: Vec<(usize, usize)> = (0..n_pairs)
        .map(|_| {
            let v: Vec<usize> = lines.next().unwrap().split_whitespace().map(|s| s.parse().unwrap()).collect();
            (v[0], v[1])
        })
        .collect();
    geom.set_pairs(pairs.clone()).unwrap();
    let qs: Vec<Vec<f64>> = (0..n_q).map(|_| lines.next().unwrap().split_whitespace().map(|s| s.parse().unwrap()).collect()).collect();
    assert!(qs.iter().all(|q| q.len() == nq));
    // the same model as Python's: the first configuration's answer agrees
    let mut poses = Vec::new();
    let mut out = vec![0.0; n_pairs * DISTANCE_LEN];
    compute_distances(&model, &mut data, &geom, &qs[0], &mut poses, &mut out).unwrap();
    let want: Vec<f64> = lines.flat_map(|l| l.split_whitespace().map(|s| s.parse::<f64>().unwrap())).collect();
    let worst = out.iter().zip(&want).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!("{n_obj} objects, {n_pairs} pairs, {n_q} configurations; largest difference to Python's answer {worst:.1e}");
    // `-- DUMP spin`: whole calls for 3 s and nothing else (for a profiler)
    if std::env::args().nth(2).as_deref() == Some("spin") {
        let t = Instant::now();
        let mut k = 0;
        while t.elapsed().as_secs_f64() < 3.0 {
            compute_distances(&model, &mut data, &geom, &qs[k % n_q], &mut poses, &mut out).unwrap();
            k += 1;
        }
        println!("{:.2} us per call", 3e6 / k as f64);
        return;
    }
    // whole calls, then forward kinematics and the object poses alone
    let mut k = 0;
    let t_all = time_runs(40, n_q, || {
        compute_distances(&model, &mut data, &geom, &qs[k % n_q], &mut poses, &mut out).unwrap();
        k += 1;
    });
    let t_fk = time_runs(200, 100, || {
        update_poses(&model, &mut data, &geom, &qs[k % n_q], &mut poses);
        k += 1;
    });
    println!("compute_distances {:.2} us per configuration; forward kinematics + poses {:.2} us", t_all * 1e6, t_fk * 1e6);
    // every configuration's poses, then the narrow phase per pair kind over all of them
    let all_poses: Vec<Vec<Se3>> = qs
        .iter()
        .map(|q| {
            update_poses(&model, &mut data, &geom, q, &mut poses);
            poses.clone()
        })
        .collect();
    let kind = |i: usize| if matches!(geom.objects[i].shape.kind, robodyn::collision::shape::ShapeKind::Sphere { .. }) { 's' } else { 'c' };
    let mut total = 0.0;
    for (name, ka, kb, deep) in [("sphere-sphere", 's', 's', false), ("sphere-cylinder", 's', 'c', false), ("cylinder-cylinder apart", 'c', 'c', false), ("cylinder-cylinder penetrating", 'c', 'c', true)] {
        // the (configuration, pair) cases of this kind
        let cases: Vec<(usize, usize)> = (0..n_q)
            .flat_map(|c| (0..n_pairs).map(move |p| (c, p)))
            .filter(|&(c, p)| {
                let (a, b) = pairs[p];
                let (x, y) = (kind(a), kind(b));
                let same = (x == ka && y == kb) || (x == kb && y == ka);
                same && (ka != 'c' || kb != 'c' || {
                    let d = pair_distance(&geom.objects[a].shape, &all_poses[c][a], &geom.objects[b].shape, &all_poses[c][b]).unwrap().distance;
                    (d < 0.0) == deep
                })
            })
            .collect();
        let mut sum = 0.0;
        let t = time(1, || {
            for &(c, p) in &cases {
                let (a, b) = pairs[p];
                sum += pair_distance(&geom.objects[a].shape, &all_poses[c][a], &geom.objects[b].shape, &all_poses[c][b]).unwrap().distance;
            }
        });
        let per_q = t / n_q as f64;
        total += per_q;
        println!("{name:30} {:6.1} pairs per configuration, {:7.3} us per pair, {:6.2} us per configuration (checksum {sum:.3})", cases.len() as f64 / n_q as f64, t * 1e6 / cases.len().max(1) as f64, per_q * 1e6);
    }
    println!("narrow phase in all {:.2} us per configuration", total * 1e6);
    classify(&geom, &pairs, &all_poses);
}

/// the cylinder pairs by the path they take (capsules on the sides, certified rims and faces,
/// GJK, capsules touching), timed per path
fn classify(geom: &GeometryModel, pairs: &[(usize, usize)], all_poses: &[Vec<Se3>]) {
    use robodyn::collision::closed_form::swept_balls;
    use robodyn::collision::cylinder_pair::{cylinder_pair, Cylinder};
    use robodyn::collision::shape::ShapeKind;
    use robodyn::math::Mat3;
    let mut groups: [Vec<(usize, usize, usize)>; 4] = Default::default();
    for (c, poses) in all_poses.iter().enumerate() {
        for &(a, b) in pairs {
            let (ShapeKind::Cylinder { radius: ra, half_length: ha }, ShapeKind::Cylinder { radius: rb, half_length: hb }) = (&geom.objects[a].shape.kind, &geom.objects[b].shape.kind) else { continue };
            let (xa, xb) = (&poses[a], &poses[b]);
            let seg = |x: &Se3, h: f64| (x.p - x.r.column(2) * h, x.p + x.r.column(2) * h);
            let ((a0, a1), (b0, b1)) = (seg(xa, *ha), seg(xb, *hb));
            let (d, pa, pb, _) = swept_balls(&a0, &a1, *ra, &b0, &b1, *rb);
            let side = |x: &Se3, h: f64, q: &robodyn::math::Vec3| (q - x.p).dot(&x.r.column(2)).abs() <= h + 1e-12;
            let g = if d <= 0.0 { 3 } else if side(xa, *ha, &pa) && side(xb, *hb, &pb) { 0 } else {
                let ca = Cylinder { radius: *ra, half_length: *ha, r: Mat3::identity(), p: robodyn::math::Vec3::zeros() };
                let cb = Cylinder { radius: *rb, half_length: *hb, r: xa.r.tr_mul(&xb.r), p: xa.r.tr_mul(&(xb.p - xa.p)) };
                if cylinder_pair(&ca, &cb, &xa.r.tr_mul(&(pa - xa.p)), &xa.r.tr_mul(&(pb - xa.p)), 1e-12).is_some() { 1 } else { 2 }
            };
            groups[g].push((c, a, b));
        }
    }
    // how many of the capsule-touching pairs really penetrate (EPA) and which pairs they are
    let deep = groups[3].iter().filter(|&&(c, a, b)| pair_distance(&geom.objects[a].shape, &all_poses[c][a], &geom.objects[b].shape, &all_poses[c][b]).unwrap().distance < 0.0).count();
    let mut which: Vec<(usize, usize)> = groups[3].iter().map(|&(_, a, b)| (a, b)).collect();
    which.sort();
    which.dedup();
    println!("capsules touching: {deep} of {} cylinder pairs penetrate (objects {which:?})", groups[3].len());
    // the features GJK's witness points lie on, for the uncertified pairs
    let feature = |s: &Shape, x: &Se3, p: &robodyn::math::Vec3| {
        let ShapeKind::Cylinder { radius, half_length } = s.kind else { return "?" };
        let l = x.r.tr_mul(&(p - x.p));
        let (rho, z) = ((l.x * l.x + l.y * l.y).sqrt(), l.z.abs());
        match (rho > radius - 1e-9, z > half_length - 1e-9) { (true, true) => "rim", (true, false) => "side", (false, true) => "face", _ => "inside" }
    };
    let mut hist = std::collections::BTreeMap::new();
    for &(c, a, b) in &groups[2] {
        let (sa, sb) = (&geom.objects[a].shape, &geom.objects[b].shape);
        let r = pair_distance(sa, &all_poses[c][a], sb, &all_poses[c][b]).unwrap();
        let za = all_poses[c][a].r.column(2).dot(&all_poses[c][b].r.column(2));
        let k = format!("{}-{} {}", feature(sa, &all_poses[c][a], &r.p_a), feature(sb, &all_poses[c][b], &r.p_b), if za.abs() > 0.999 { "parallel" } else { "" });
        *hist.entry(k).or_insert(0) += 1;
    }
    println!("uncertified by feature: {hist:?}");
    // `-- DUMP spin-cylinders` / `spin-touching`: the certified cylinder pairs, or those whose
    // capsules touch, for 3 s (for a profiler)
    let spin = std::env::args().nth(2);
    if let Some(k) = spin.as_deref().and_then(|s| ["spin-cylinders", "spin-touching"].iter().position(|n| *n == s)) {
        let t = Instant::now();
        let mut sum = 0.0;
        while t.elapsed().as_secs_f64() < 3.0 {
            for &(c, a, b) in &groups[[1, 3][k]] {
                sum += pair_distance(&geom.objects[a].shape, &all_poses[c][a], &geom.objects[b].shape, &all_poses[c][b]).unwrap().distance;
            }
        }
        println!("{sum}");
        return;
    }
    for (name, g) in ["capsules on the sides", "rim/face certified", "GJK (uncertified)", "capsules touching (GJK/EPA)"].iter().zip(&groups) {
        let mut sum = 0.0;
        let t = time(1, || {
            for &(c, a, b) in g {
                sum += pair_distance(&geom.objects[a].shape, &all_poses[c][a], &geom.objects[b].shape, &all_poses[c][b]).unwrap().distance;
            }
        });
        println!("  {name:30} {:6.2} per configuration, {:7.3} us per pair, {:6.2} us per configuration", g.len() as f64 / all_poses.len() as f64, t * 1e6 / g.len().max(1) as f64, t * 1e6 / all_poses.len() as f64);
    }
}
