//! Time the core kinematics without Python: `cargo run --release --example kinematics_timing [robot.urdf ...]`.
//!
//! The Puma 560 (standard DH, no tool) single-call FK, Jacobian and sin/cos, then the batched FK
//! kernel on one core for the Puma and every URDF given (e.g. the UR5 and Panda of
//! example-robot-data: `benches/bench_urdf.py` runs the same kernel from Python on 200,000 rows).
use robodyn::kinematics::fk::tool_pose;
use robodyn::kinematics::fk_batch::{fk_chain_rows, Stores};
use robodyn::kinematics::jacobian::Frame;
use robodyn::math::Se3;
use robodyn::model::dh::{model_from_dh, Convention, DhLink};
use robodyn::{Data, Model};
use std::time::Instant;

/// batched FK on one core: `rows` configurations at once (memory-bound when large), then 8192
/// configurations that stay in cache, repeated; ns per configuration
fn time_batch(name: &str, model: &Model, rows: usize) {
    let n = model.nv();
    let qs: Vec<f64> = (0..rows * n).map(|i| ((i * 7919) % 1000) as f64 * 0.006 - 3.0).collect();
    let mut out = vec![0.0; rows * 16];
    // best of `k`: the least disturbed by other jobs
    let best_of = |k: usize, f: &mut dyn FnMut()| (0..k).map(|_| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64()
    }).fold(f64::INFINITY, f64::min);
    let big = best_of(5, &mut || assert!(fk_chain_rows(model, &qs, &mut out, Stores::Streaming))) / rows as f64;
    // a short call many times: its best is the kernel undisturbed
    let m = 8192.min(rows);
    let small = best_of(50, &mut || assert!(fk_chain_rows(model, &qs[..n * m], &mut out[..16 * m], Stores::Cached))) / m as f64;
    println!("fk batch {name:>10} (one core, {n} joints): {:.1} ns/config on {rows} rows, {:.1} ns/config on {m} in cache ({:.6})", big * 1e9, small * 1e9, out[3]);
}

fn main() {
    // `--batch`: the batched kernel only, on fewer rows (for instruction counts under callgrind)
    let batch_only = std::env::args().nth(1).as_deref() == Some("--batch");
    let rows_batch = if batch_only { 8192 } else { 200_000 };
    let pi = std::f64::consts::PI;
    let rows = [(0.0, pi / 2.0, 0.6718), (0.4318, 0.0, 0.0), (0.0203, -pi / 2.0, 0.15005), (0.0, pi / 2.0, 0.4318), (0.0, -pi / 2.0, 0.0), (0.0, 0.0, 0.0)];
    let links: Vec<DhLink> = rows.iter().map(|&(a, al, d)| DhLink::revolute(a, al, d, 0.0)).collect();
    let model = model_from_dh("puma", &links, Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
    if !batch_only {
        single_calls(&model);
    }
    time_batch("puma", &model, rows_batch);
    for path in std::env::args().skip(1).filter(|a| a != "--batch") {
        let xml = std::fs::read_to_string(&path).expect("a readable URDF file");
        let model = robodyn::model::urdf::model_from_urdf(&xml, None, None).expect("a URDF robot");
        let name = std::path::Path::new(&path).file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        time_batch(&name, &model, rows_batch);
    }
}

/// single calls on the Puma: tool pose, Jacobian, one sin/cos
fn single_calls(model: &Model) {
    let mut data = Data::new(model);
    let n = 2_000_000;
    let qs: Vec<f64> = (0..n * 6).map(|i| ((i * 7919) % 1000) as f64 * 0.006 - 3.0).collect();
    let mut acc = 0.0;
    let t = Instant::now();
    for k in 0..n {
        acc += tool_pose(model, &mut data, &qs[6 * k..6 * k + 6]).p.x;
    }
    println!("fk (tool pose): {:.1} ns/call ({acc:.3})", t.elapsed().as_secs_f64() / n as f64 * 1e9);
    let mut jac = [0.0; 36];
    let t = Instant::now();
    for k in 0..n {
        robodyn::kinematics::jacobian::jacobian_row_major(model, &mut data, &qs[6 * k..6 * k + 6], Frame::Base, &mut jac);
        acc += jac[0];
    }
    println!("jacobian: {:.1} ns/call ({acc:.3})", t.elapsed().as_secs_f64() / n as f64 * 1e9);
    let t = Instant::now();
    for k in 0..n {
        let (s, c) = robodyn::math::sin_cos(qs[6 * k]);
        acc += s + c;
    }
    println!("one sin_cos: {:.1} ns ({acc:.3})", t.elapsed().as_secs_f64() / n as f64 * 1e9);
}
