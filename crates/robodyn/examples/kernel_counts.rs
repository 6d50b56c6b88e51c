//! A fixed workload through every fast path, for instruction counts under callgrind (load-proof
//! before/after comparisons): `valgrind --tool=callgrind target/release/examples/kernel_counts`.
//! Each section runs `REPS` calls on the Puma 560 (standard DH), the Panda (modified DH) and a
//! chain with a prismatic joint (the general packed path); prints a checksum.
use robodyn::dynamics::{aba::forward_dynamics, crba::mass_matrix, rnea::inverse_dynamics};
use robodyn::kinematics::{fk_batch::fk_chain_batch, jacobian::{jacobian_row_major, Frame}};
use robodyn::math::{Mat3, Se3, Vec3};
use robodyn::model::dh::{model_from_dh, Convention, DhLink};
use robodyn::dynamics::options::DynOptions;
use robodyn::{Data, JointType, Model};

const REPS: usize = 2000;

fn arm(name: &str, rows: &[(f64, f64, f64)], conv: Convention, prismatic: Option<usize>) -> Model {
    let links: Vec<DhLink> = rows
        .iter()
        .enumerate()
        .map(|(i, &(a, al, d))| {
            let mut l = DhLink::revolute(a, al, d, 0.0);
            if prismatic == Some(i) {
                l.jtype = JointType::Prismatic;
                l.q_lower = -1.0;
                l.q_upper = 1.0;
            }
            l.mass = 1.0 + i as f64;
            l.com = Vec3::new(0.01 * i as f64, -0.02, 0.05);
            l.inertia = Mat3::new(0.02, 0.001, 0.0, 0.001, 0.03, 0.002, 0.0, 0.002, 0.025);
            l.viscous = 0.1;
            l.coulomb = 0.2;
            l.motor_inertia = 1e-4;
            l.gear_ratio = 50.0;
            l
        })
        .collect();
    model_from_dh(name, &links, conv, Se3::identity(), Se3::from_translation(Vec3::new(0.0, 0.0, 0.1))).unwrap()
}

/// batched inverse dynamics of the rows of `qs` (qd = qdd = q) the way the bindings run it
fn rnea_rows(model: &Model, data: &mut Data, qs: &[f64], opts: &DynOptions, out: &mut [f64]) {
    use robodyn::dynamics::rnea_batch::{inverse_dynamics_batch, States};
    let n = model.nv();
    inverse_dynamics_batch(model, data, States { q: qs, qd: Some((qs, n)), qdd: Some((qs, n)) }, opts, out);
}

fn main() {
    let p = std::f64::consts::FRAC_PI_2;
    let puma = [(0.0, p, 0.6718), (0.4318, 0.0, 0.0), (0.0203, -p, 0.15005), (0.0, p, 0.4318), (0.0, -p, 0.0), (0.0, 0.0, 0.0)];
    let panda = [(0.0, 0.0, 0.333), (0.0, -p, 0.0), (0.0, p, 0.316), (0.0825, p, 0.0), (-0.0825, -p, 0.384), (0.0, p, 0.0), (0.088, p, 0.0)];
    let models = [arm("puma", &puma, Convention::Standard, None), arm("panda", &panda, Convention::Modified, None), arm("rprrrr", &puma, Convention::Standard, Some(2))];
    let only = std::env::args().nth(1).unwrap_or_default();
    let mut sum = 0.0;
    for model in &models {
        let n = model.nv();
        let mut data = Data::new(model);
        let opts = DynOptions::new(model);
        let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * i as f64).collect();
        let qd: Vec<f64> = (0..n).map(|i| 0.5 - 0.2 * i as f64).collect();
        let qdd: Vec<f64> = (0..n).map(|i| -0.4 + 0.15 * i as f64).collect();
        let mut tau = vec![0.0; n];
        let mut jac = vec![0.0; 6 * n];
        let run = |what: &str| only.is_empty() || only == what;
        for k in 0..REPS {
            let dq = k as f64 * 1e-4;
            let qk: Vec<f64> = q.iter().map(|v| v + dq).collect();
            if run("rnea") {
                inverse_dynamics(model, &mut data, &qk, &qd, &qdd, &opts, None, &mut tau);
                sum += tau[0];
            }
            if run("crba") {
                mass_matrix(model, &mut data, &qk, true);
                sum += data.mass[(0, 0)];
            }
            if run("fd") {
                forward_dynamics(model, &mut data, &qk, &qd, &qdd, &opts, None, &mut tau).unwrap();
                sum += tau[0];
            }
            if run("jac") {
                jacobian_row_major(model, &mut data, &qk, Frame::Base, &mut jac);
                sum += jac[0];
            }
        }
        // batches of 64 configurations
        let rows = 64;
        let qs: Vec<f64> = (0..rows * n).map(|i| ((i * 7919) % 1000) as f64 * 0.006 - 3.0).collect();
        let mut out = vec![0.0; rows * 16];
        let mut tb = vec![0.0; rows * n];
        for _ in 0..REPS / 20 {
            if run("fkb") {
                fk_chain_batch(model, &qs, &mut out);
                sum += out[3];
            }
            if run("rneab") {
                rnea_rows(model, &mut data, &qs, &opts, &mut tb);
                sum += tb[1];
            }
        }
    }
    println!("checksum {sum:.9e}");
}
