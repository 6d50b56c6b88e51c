//! Where the time goes on the Panda's convex hulls (issue 20): `panda.urdf`'s STL meshes as
//! hulls, its 44 pairs, 200 configurations; per configuration the poses (forward kinematics and
//! placing), every pair's distance (GJK, EPA for penetrating pairs), GJK alone, and the boolean
//! check on collision-free configurations, with GJK's iterations per pair.
//!
//! The model comes from a text dump written by Python (the meshes are read there):
//! `python benches/bench_collision.py --dump-hulls FILE`, then
//! `cargo run --release -p robodyn --example hull_timing -- FILE`.
use robodyn::collision::distance::{closer_than, in_collision, pair_distance, update_poses};
use robodyn::collision::gjk::{epa_penetration, gjk_distance, Gjk};
use robodyn::collision::{compute_distances, GeometryModel, GeometryObject, Shape, DISTANCE_LEN};
use robodyn::math::{Se3, Vec3};
use robodyn::model::urdf::model_from_urdf;
use robodyn::Data;
use std::sync::Arc;
use std::time::Instant;

/// the dump: URDF path, objects (kind, body, placement, sizes, points), pairs, configurations
/// with the distances Python computed
struct Dump {
    urdf: String,
    objects: Vec<(Option<usize>, Se3, Shape)>,
    pairs: Vec<(usize, usize)>,
    qs: Vec<Vec<f64>>,
    want: Vec<Vec<f64>>,
}

fn floats(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|t| t.parse().unwrap()).collect()
}

fn read(path: &str) -> Dump {
    let text = std::fs::read_to_string(path).expect("the dump file");
    let mut lines = text.lines();
    let urdf = lines.next().unwrap().to_string();
    let n: usize = lines.next().unwrap().trim().parse().unwrap();
    let mut objects = Vec::new();
    for _ in 0..n {
        let line = lines.next().unwrap();
        let mut it = line.splitn(4, ' ');
        let (kind, body, m) = (it.next().unwrap(), it.next().unwrap().parse::<i64>().unwrap(), it.next().unwrap().parse::<usize>().unwrap());
        let v = floats(it.next().unwrap_or(""));
        let x = Se3::from_row_major(&v[..16]).unwrap();
        let pts: Vec<Vec3> = (0..m).map(|_| { let p = floats(lines.next().unwrap()); Vec3::new(p[0], p[1], p[2]) }).collect();
        let s = match kind {
            "convex" => Shape::convex(&pts).unwrap(),
            "box" => Shape::cuboid(Vec3::new(v[16], v[17], v[18])).unwrap(),
            "sphere" => Shape::sphere(v[16]).unwrap(),
            "cylinder" => Shape::cylinder(v[16], v[17]).unwrap(),
            "capsule" => Shape::capsule(v[16], v[17]).unwrap(),
            k => panic!("kind {k}"),
        };
        objects.push((usize::try_from(body).ok(), x, s));
    }
    let np: usize = lines.next().unwrap().trim().parse().unwrap();
    let pairs = (0..np).map(|_| { let v = floats(lines.next().unwrap()); (v[0] as usize, v[1] as usize) }).collect();
    let nq: usize = lines.next().unwrap().trim().parse().unwrap();
    let (mut qs, mut want) = (Vec::new(), Vec::new());
    for _ in 0..nq {
        qs.push(floats(lines.next().unwrap()));
        want.push(floats(lines.next().unwrap()));
    }
    Dump { urdf, objects, pairs, qs, want }
}

/// median over 7 passes of the mean time per call of `f` over `n` items [us]
fn time(n: usize, mut f: impl FnMut(usize)) -> f64 {
    let mut t: Vec<f64> = (0..7)
        .map(|_| {
            let s = Instant::now();
            for k in 0..n {
                f(k);
            }
            s.elapsed().as_secs_f64() * 1e6 / n as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[3]
}

fn main() {
    let path = std::env::args().nth(1).expect("usage: hull_timing DUMP (see the doc comment)");
    let d = read(&path);
    let model = model_from_urdf(&std::fs::read_to_string(&d.urdf).unwrap(), None, None).unwrap();
    let mut geom = GeometryModel::new();
    for (k, (body, x, s)) in d.objects.iter().enumerate() {
        let o = GeometryObject { name: format!("o{k}"), link: String::new(), body: *body, placement: *x, in_body: *x, shape: Arc::new(s.clone()) };
        geom.add(&model, o).unwrap();
    }
    geom.set_pairs(d.pairs.clone()).unwrap();
    let mut data = Data::new(&model);
    let mut poses = Vec::new();
    let p = geom.pairs.len();
    let mut out = vec![0.0; p * DISTANCE_LEN];
    // the same distances as Python's
    let mut worst = 0.0f64;
    for (q, w) in d.qs.iter().zip(&d.want) {
        compute_distances(&model, &mut data, &geom, q, &mut poses, &mut out).unwrap();
        for k in 0..p {
            worst = worst.max((out[k * DISTANCE_LEN] - w[k]).abs());
        }
    }
    println!("{} objects, {p} pairs, {} configurations; largest difference to the dump {worst:.1e} m", geom.objects.len(), d.qs.len());
    // every pair's shapes and poses, configuration by configuration
    let mut cases: Vec<(usize, Se3, Se3, bool)> = Vec::new();
    for q in &d.qs {
        update_poses(&model, &mut data, &geom, q, &mut poses);
        for (k, &(a, b)) in geom.pairs.iter().enumerate() {
            let r = pair_distance(&geom.objects[a].shape, &poses[a], &geom.objects[b].shape, &poses[b]).unwrap();
            cases.push((k, poses[a], poses[b], r.distance < 0.0));
        }
    }
    let shapes = |k: usize| (&*geom.objects[geom.pairs[k].0].shape, &*geom.objects[geom.pairs[k].1].shape);
    let nq = d.qs.len();
    // `-- FILE PART`: only PART (distances, gjk, epa, bool), 100 passes, for `perf stat`
    if let Some(part) = std::env::args().nth(2) {
        let mut sink = 0.0;
        for _ in 0..100 {
            for i in 0..nq {
                match part.as_str() {
                    "distances" => compute_distances(&model, &mut data, &geom, &d.qs[i], &mut poses, &mut out).unwrap(),
                    "setup" => {}
                    "bool" => sink += in_collision(&model, &mut data, &geom, &d.qs[i], 0.0, &mut poses).unwrap().map_or(0.0, |k| k as f64),
                    _ => {
                        for k in 0..p {
                            let (_, xa, xb, pen) = &cases[i * p + k];
                            let (a, b) = shapes(k);
                            if *pen == (part == "epa") {
                                sink += pair_distance(a, xa, b, xb).unwrap().distance;
                            }
                        }
                    }
                }
            }
        }
        println!("{part}: 100 passes over {nq} configurations (checksum {sink:.3})");
        return;
    }
    let t_all = time(nq, |i| compute_distances(&model, &mut data, &geom, &d.qs[i], &mut poses, &mut out).unwrap());
    let t_pose = time(nq, |i| update_poses(&model, &mut data, &geom, &d.qs[i], &mut poses));
    let sep: Vec<usize> = (0..cases.len()).filter(|&i| !cases[i].3).collect();
    let pen: Vec<usize> = (0..cases.len()).filter(|&i| cases[i].3).collect();
    let mut sink = 0.0;
    let mut pd = |i: usize| {
        let (k, xa, xb, _) = &cases[i];
        let (a, b) = shapes(*k);
        sink += pair_distance(a, xa, b, xb).unwrap().distance;
    };
    let t_sep = time(sep.len(), |j| pd(sep[j]));
    let t_pen = time(pen.len(), |j| pd(pen[j]));
    // GJK alone on the separated pairs, started from the centres, with its iteration count
    let gjk = |i: usize| {
        let (k, xa, xb, _) = &cases[i];
        let (a, b) = shapes(*k);
        let (r_ab, p_ab) = (xa.r.tr_mul(&xb.r), xa.r.tr_mul(&(xb.p - xa.p)));
        let v0 = a.core().centre() - (p_ab + r_ab * b.core().centre());
        gjk_distance(a.core(), b.core(), &r_ab, &p_ab, &v0, 1e-12)
    };
    // the penetrating pairs that our EPA leaves to parry
    let to_parry = pen
        .iter()
        .filter(|&&i| {
            let (k, xa, xb, _) = &cases[i];
            let (a, b) = shapes(*k);
            let (r_ab, p_ab) = (xa.r.tr_mul(&xb.r), xa.r.tr_mul(&(xb.p - xa.p)));
            let v0 = a.core().centre() - (p_ab + r_ab * b.core().centre());
            epa_penetration(a.core(), b.core(), &r_ab, &p_ab, &v0, 1e-6).is_none()
        })
        .count();
    // EPA alone (with its own GJK) on the penetrating pairs
    let t_epa = time(pen.len(), |j| {
        let (k, xa, xb, _) = &cases[pen[j]];
        let (a, b) = shapes(*k);
        let (r_ab, p_ab) = (xa.r.tr_mul(&xb.r), xa.r.tr_mul(&(xb.p - xa.p)));
        let v0 = a.core().centre() - (p_ab + r_ab * b.core().centre());
        sink += epa_penetration(a.core(), b.core(), &r_ab, &p_ab, &v0, 1e-6).map_or(0.0, |r| r.0);
    });
    let t_gjk_pen = time(pen.len(), |j| {
        if let Gjk::Separated { distance, .. } = gjk(pen[j]) {
            sink += distance
        }
    });
    let mut iters = 0;
    let mut hist = [0usize; 8];
    for &i in &sep {
        if let Gjk::Separated { iterations, .. } = gjk(i) {
            iters += iterations;
            hist[(iterations / 2).min(7)] += 1;
        }
    }
    let t_gjk = time(sep.len(), |j| {
        if let Gjk::Separated { distance, .. } = gjk(sep[j]) {
            sink += distance
        }
    });
    // the boolean check on the collision-free configurations, and its narrow phase alone
    let free: Vec<usize> = (0..nq).filter(|&i| in_collision(&model, &mut data, &geom, &d.qs[i], 0.0, &mut poses).unwrap().is_none()).collect();
    let t_bool = time(free.len().max(1), |j| {
        if let Some(&i) = free.get(j) {
            sink += in_collision(&model, &mut data, &geom, &d.qs[i], 0.0, &mut poses).unwrap().map_or(0.0, |k| k as f64);
        }
    });
    let free_cases: Vec<usize> = free.iter().flat_map(|&i| (i * p)..(i * p + p)).collect();
    let near = free_cases
        .iter()
        .filter(|&&i| {
            let (k, xa, xb, _) = &cases[i];
            let (a, b) = shapes(*k);
            (xa.act(&a.bounding_centre) - xb.act(&b.bounding_centre)).norm() - a.bounding_radius - b.bounding_radius < 0.0
        })
        .count();
    let t_closer = time(free_cases.len().max(1), |j| {
        if let Some(&i) = free_cases.get(j) {
            let (k, xa, xb, _) = &cases[i];
            let (a, b) = shapes(*k);
            sink += f64::from(u8::from(closer_than(a, xa, b, xb, 0.0).unwrap()));
        }
    });
    println!("all pair distances: {t_all:.2} us per configuration; of which poses (FK, placing) {t_pose:.2} us");
    println!(
        "  {} separated pairs {t_sep:.3} us each (GJK alone {t_gjk:.3} us, {:.2} iterations on average, histogram by 2: {hist:?}); {} penetrating pairs {t_pen:.3} us each (EPA; {to_parry} left to parry)",
        sep.len(),
        iters as f64 / sep.len() as f64,
        pen.len()
    );
    println!("  penetrating pairs: GJK alone {t_gjk_pen:.3} us, EPA with its GJK {t_epa:.3} us");
    println!(
        "  per configuration: separated {:.2} us, penetrating {:.2} us",
        t_sep * sep.len() as f64 / nq as f64,
        t_pen * pen.len() as f64 / nq as f64
    );
    println!(
        "boolean check: {t_bool:.2} us per free configuration ({} of {nq}); closer_than alone {t_closer:.3} us per pair; {near} of {} pairs pass the bounding balls",
        free.len(),
        free_cases.len()
    );
    println!("(checksum {sink:.3})");
}
