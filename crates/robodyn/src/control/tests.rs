//! Core tests of the closed loop: the computed-torque error ODE, PD + g set-points, zero-order
//! hold, delay, divergence, shared dynamics and argument errors.
use super::*;
use crate::math::{Mat3, Se3, Vec3};
use crate::model::dh::{model_from_dh, Convention, DhLink};
use crate::dynamics::options::DynOptions;
use crate::{Data, Model};

fn arm() -> Model {
    let rod = || {
        let mut l = DhLink::revolute(1.0, 0.0, 0.0, 0.0);
        l.mass = 1.0;
        l.com = Vec3::new(-0.5, 0.0, 0.0);
        l.inertia = Mat3::from_diagonal(&Vec3::new(0.0, 1.0 / 12.0, 1.0 / 12.0));
        l
    };
    let mut m = model_from_dh("2R", &[rod(), rod()], Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
    m.gravity = Vec3::new(0.0, -9.81, 0.0);
    m
}

fn run(law: Law, setup: &SimSetup, r: &Reference, q0: &[f64]) -> Result<SimOutput, crate::Error> {
    let m = arm();
    let mut ctrl = BuiltIn::new(m.clone(), DynOptions::rigid(&m), law)?;
    let mut d = Data::new(&m);
    let mut out = SimOutput::default();
    simulate(&m, &mut d, &mut ctrl, r, setup, q0, &[0.0, 0.0], &mut out).map(|_| out)
}

#[test]
fn computed_torque_error_is_critically_damped() {
    let m = arm();
    let mut s = SimSetup::new(&m, 1e-3, 1000);
    s.opts = DynOptions::rigid(&m);
    let law = Law::ComputedTorque { kp: Gain::scalar(100.0, 2), kd: Gain::scalar(20.0, 2), ki: Gain::scalar(0.0, 2) };
    let out = run(law, &s, &Reference::setpoint(&[0.5, -0.3]), &[0.0, 0.0]).unwrap();
    // e(t) = e0 (1 + 10 t) exp(-10 t)
    for k in [100, 500, 1000] {
        let t = out.t[k];
        for (j, e0) in [0.5, -0.3].iter().enumerate() {
            let e = out.q_ref[2 * k + j] - out.q[2 * k + j];
            assert!((e - e0 * (1.0 + 10.0 * t) * (-10.0 * t).exp()).abs() < 1e-9);
        }
    }
}

#[test]
fn pd_gravity_reaches_the_setpoint_and_zoh_holds_the_torque() {
    let m = arm();
    let mut s = SimSetup::new(&m, 1e-3, 4000);
    s.opts = DynOptions::rigid(&m);
    s.hold = 5;
    s.method = Method::SemiImplicitEuler;
    let law = Law::PdGravity { kp: Gain::scalar(50.0, 2), kd: Gain::scalar(10.0, 2), gravity: true };
    let out = run(law, &s, &Reference::setpoint(&[0.4, 0.2]), &[0.0, 0.0]).unwrap();
    assert!((out.q[2 * 4000] - 0.4).abs() < 1e-3 && (out.q[2 * 4000 + 1] - 0.2).abs() < 1e-3, "{:?}", &out.q[8000..]);
    for k in 0..5 {
        assert_eq!(out.tau[2 * k], out.tau[0]);
    }
    assert_ne!(out.tau[10], out.tau[0]);
}

#[test]
fn a_delay_feeds_old_measurements() {
    let m = arm();
    let mut s = SimSetup::new(&m, 1e-3, 50);
    s.opts = DynOptions::rigid(&m);
    s.hold = 1;
    s.delay = 3;
    let law = Law::PdGravity { kp: Gain::scalar(100.0, 2), kd: Gain::scalar(0.0, 2), gravity: false };
    let out = run(law, &s, &Reference::setpoint(&[0.0, 0.0]), &[0.1, 0.0]).unwrap();
    // the first four samples see the initial state
    for k in 0..4 {
        assert!((out.tau[2 * k] + 10.0).abs() < 1e-12);
    }
    assert!((out.tau[8] + 10.0).abs() > 1e-9);
}

#[test]
fn divergence_stops_with_the_time_and_joint() {
    let m = arm();
    let mut s = SimSetup::new(&m, 1e-2, 500);
    s.opts = DynOptions::rigid(&m);
    s.method = Method::ExplicitEuler;
    let law = Law::PdGravity { kp: Gain::scalar(1e6, 2), kd: Gain::scalar(10.0, 2), gravity: true };
    let e = run(law, &s, &Reference::setpoint(&[0.5, 0.2]), &[0.0, 0.0]).unwrap_err().to_string();
    assert!(e.starts_with("simulation diverged at t = ") && e.contains("joint q"), "{e}");
}

#[test]
fn bad_arguments_are_errors() {
    assert!(Gain::new("kp", &[1.0, -2.0], 2, true).is_err());
    assert!(Gain::new("kp", &[1.0, 2.0, 3.0], 2, true).is_err());
    assert!(Gain::new("kp", &[1.0, 2.0, 2.0, 1.0], 2, true).is_err()); // indefinite
    let m = arm();
    let mut s = SimSetup::new(&m, 1e-3, 10);
    s.delay = 2; // without a sampled controller
    let law = Law::PdGravity { kp: Gain::scalar(1.0, 2), kd: Gain::scalar(1.0, 2), gravity: true };
    assert!(run(law.clone(), &s, &Reference::setpoint(&[0.0, 0.0]), &[0.0, 0.0]).is_err());
    let s = SimSetup::new(&m, 1e-3, 10);
    assert!(run(law.clone(), &s, &Reference::setpoint(&[0.0, 0.0, 0.0]), &[0.0, 0.0]).is_err());
    assert!(run(law, &s, &Reference::setpoint(&[0.0, 0.0]), &[f64::NAN, 0.0]).is_err());
    assert!(BuiltIn::new(m.clone(), DynOptions::rigid(&m), Law::SlidingMode { lam: Gain::scalar(1.0, 2), k: vec![1.0, -1.0], phi: vec![0.1, 0.1] }).is_err());
}

/// a 3R chain with offsets and inertias off the axes, gravity along -y, friction and armature
fn arm3() -> Model {
    arm3_with(1.0)
}

/// `arm3` with a last link of mass m3 [kg]
fn arm3_with(m3: f64) -> Model {
    let link = |a: f64, alpha: f64, d: f64, m: f64| {
        let mut l = DhLink::revolute(a, alpha, d, 0.1);
        l.mass = m;
        l.com = Vec3::new(-0.3 * a, 0.02, 0.05);
        l.inertia = Mat3::new(0.05, 0.001, 0.002, 0.001, 0.04, 0.003, 0.002, 0.003, 0.03);
        l.viscous = 0.4;
        l.coulomb = 0.3;
        // armature G^2 J_m = 0.08 kg m^2
        l.motor_inertia = 2e-4;
        l.gear_ratio = 20.0;
        l
    };
    let mut m = model_from_dh("3R", &[link(0.4, 0.5, 0.1, 3.0), link(0.5, -1.2, 0.0, 2.0), link(0.3, 0.7, 0.05, m3)], Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
    m.gravity = Vec3::new(0.0, -9.81, 0.0);
    // on its modified-DH frames, where the chain kernels (and the sharing) apply
    let m = crate::model::canonical::on_fast_kernels(m);
    assert!(m.rz_chain().is_some() && (m.joints[1].armature() - 0.08).abs() < 1e-12);
    m
}

/// the same run with and without sharing M and b between the controller and the plant
fn shared_pair(law: Law, plant: &Model, tweak: impl Fn(&mut SimSetup)) -> (SimOutput, SimOutput) {
    let m = arm3();
    let mut s = SimSetup::new(plant, 1e-3, 800);
    tweak(&mut s);
    let n = 3;
    let (h, rows) = (5e-4, 1601);
    let (mut q, mut qd, mut qdd) = (vec![0.0; rows * n], vec![0.0; rows * n], vec![0.0; rows * n]);
    for k in 0..rows {
        let t = k as f64 * h;
        for j in 0..n {
            let w = 2.0 + j as f64;
            q[k * n + j] = 0.4 * (w * t).sin();
            qd[k * n + j] = 0.4 * w * (w * t).cos();
            qdd[k * n + j] = -0.4 * w * w * (w * t).sin();
        }
    }
    let r = Reference::new(h, n, q, qd, qdd).unwrap();
    let outs: Vec<SimOutput> = [true, false]
        .iter()
        .map(|&share| {
            let mut ctrl = BuiltIn::new(m.clone(), DynOptions { gravity: m.gravity, friction: false, armature: true }, law.clone()).unwrap();
            let mut d = Data::new(plant);
            let mut out = SimOutput::default();
            let mut s = s.clone();
            s.share = share;
            simulate(plant, &mut d, &mut ctrl, &r, &s, &[0.1, -0.2, 0.3], &[0.0, 0.5, -0.5], &mut out).unwrap();
            out
        })
        .collect();
    let [a, b]: [SimOutput; 2] = outs.try_into().unwrap();
    (a, b)
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn shared_dynamics_equal_the_controllers_own_rnea() {
    // tau = M a + b0 from the plant's CRBA and bias RNEA is the controller's RNEA(q, qd, a), and
    // the plant's Cholesky solve its forward dynamics, to rounding: with plant friction the
    // controller does not compensate, for computed torque, sliding mode and robust control
    let m = arm3();
    let laws = [
        Law::ComputedTorque { kp: Gain::scalar(100.0, 3), kd: Gain::scalar(20.0, 3), ki: Gain::scalar(0.0, 3) },
        Law::SlidingMode { lam: Gain::scalar(10.0, 3), k: vec![2.0, 3.0, 4.0], phi: vec![0.05; 3] },
        Law::Robust { kp: Gain::scalar(100.0, 3), kd: Gain::scalar(20.0, 3), bp: (0..18).map(|i| 0.1 * i as f64).collect(), rho: 2.0, eps: 0.05 },
    ];
    for law in laws {
        let (a, b) = shared_pair(law, &m, |s| s.opts.friction = true);
        assert!(a.shared && !b.shared);
        assert!(max_diff(&a.q, &b.q) < 1e-12 && max_diff(&a.qd, &b.qd) < 1e-11, "{} {}", max_diff(&a.q, &b.q), max_diff(&a.qd, &b.qd));
        assert!(max_diff(&a.tau, &b.tau) < 1e-10 * a.tau.iter().fold(1.0, |x: f64, y| x.max(y.abs())));
        // the friction makes the runs track imperfectly: the comparison is not of two zeros
        assert!(max_diff(&a.q, &a.q_ref) > 1e-4);
    }
}

#[test]
fn sharing_needs_the_same_model_and_the_true_state() {
    let ct = Law::ComputedTorque { kp: Gain::scalar(100.0, 3), kd: Gain::scalar(20.0, 3), ki: Gain::scalar(0.0, 3) };
    // a plant with a heavier last link
    assert!(!shared_pair(ct.clone(), &arm3_with(1.5), |_| {}).0.shared);
    assert!(!shared_pair(ct.clone(), &arm3(), |s| s.noise_q = vec![1e-4; 3]).0.shared);
    assert!(!shared_pair(ct.clone(), &arm3(), |s| s.hold = 2).0.shared);
    assert!(!shared_pair(ct.clone(), &arm3(), |s| s.opts.armature = false).0.shared);
    assert!(shared_pair(ct, &arm3(), |s| s.noise_q = vec![0.0; 3]).0.shared);
    // laws that do not end in inverse dynamics compute their own
    let pd = Law::PdGravity { kp: Gain::scalar(50.0, 3), kd: Gain::scalar(10.0, 3), gravity: true };
    assert!(!shared_pair(pd, &arm3(), |_| {}).0.shared);
}

/// the terms the loop shares (M and b0 = C qd + g on the chain kernels, `shared.rs`) equal the
/// general CRBA and RNEA (the same model without its chain constants) to 1e-12 on random states,
/// with and without armature; models off the chain kernels (prismatic joints, a tree) share
/// nothing. The closed loop on the shared terms follows the loop whose law runs its own RNEA.
#[test]
fn shared_terms_equal_the_general_crba_and_rnea() {
    use crate::dynamics::{crba::mass_matrix, rnea::bias_torques};
    use crate::tests::dynamics::{close, models, rvec};
    use crate::tests::kinematics::Rng;
    use super::shared::SharedTerms;
    let (mut on, mut off) = (0, 0);
    for (k, model) in models().into_iter().enumerate() {
        let n = model.nv();
        let mut rng = Rng::new(40 + k as u64);
        for arm in [true, false] {
            let opts = DynOptions { gravity: model.gravity, friction: false, armature: arm };
            let sh = SharedTerms::new(&model, &opts, Some((&model, &opts)));
            if model.rz_chain().is_none() {
                assert!(sh.is_none(), "{}: shared terms off the chain kernels", model.name);
                off += 1;
                continue;
            }
            let mut sh = sh.expect("a revolute-z chain shares its terms");
            on += 1;
            let mut general = model.clone();
            general.derived.rz = None;
            let (mut d1, mut d2) = (Data::new(&model), Data::new(&general));
            for _ in 0..8 {
                let (q, qd) = (rvec(&mut rng, n, 3.0), rvec(&mut rng, n, 2.0));
                sh.compute(&model, &mut d1, &q, &qd);
                mass_matrix(&general, &mut d2, &q, arm);
                let mut b = vec![0.0; n];
                bias_torques(&general, &mut d2, &q, &qd, &opts, &mut b);
                for i in 0..n {
                    assert!(close(sh.b0[i], b[i], 1e-12), "{} {n}: b0 {i}: {} vs {}", model.name, sh.b0[i], b[i]);
                    for j in 0..n {
                        assert!(close(sh.m[i * n + j], d2.mass[(i, j)], 1e-12), "{} {n}: M {i} {j}", model.name);
                    }
                }
            }
        }
        // 0.3 s of computed torque, sharing and not (rigid model, the same reference)
        let opts = DynOptions::rigid(&model);
        let reference = Reference::setpoint(&vec![0.2; n]);
        let law = || Law::ComputedTorque { kp: Gain::scalar(100.0, n), kd: Gain::scalar(20.0, n), ki: Gain::scalar(0.0, n) };
        let mut outs = Vec::new();
        for share in [true, false] {
            let mut s = SimSetup::new(&model, 1e-3, 300);
            s.opts = opts;
            s.share = share;
            let mut ctrl = BuiltIn::new(model.clone(), opts, law()).unwrap();
            let (mut d, mut out) = (Data::new(&model), SimOutput::default());
            simulate(&model, &mut d, &mut ctrl, &reference, &s, &vec![0.0; n], &vec![0.0; n], &mut out).unwrap();
            assert_eq!(out.shared, share && model.rz_chain().is_some(), "{}", model.name);
            outs.push(out);
        }
        // e(t) = e0 (1 + 10 t) exp(-10 t) on both
        let t = 0.3;
        let e = 0.2 * (1.0 + 10.0 * t) * (-10.0f64 * t).exp();
        for o in &outs {
            for i in 0..n {
                assert!((o.q_ref[300 * n + i] - o.q[300 * n + i] - e).abs() < 1e-8, "{}: joint {i}", model.name);
            }
        }
        assert!(outs[0].q.iter().zip(&outs[1].q).all(|(a, b)| (a - b).abs() < 1e-10), "{}: shared vs own RNEA", model.name);
    }
    assert!(on >= 4 && off >= 4, "{on} chain and {off} other models");
}
