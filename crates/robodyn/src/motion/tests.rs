//! Motion timing checked against closed forms: the trapezoid of one joint under v and a limits,
//! the controllable sets holding the solution, torque limits of a pendulum.
use super::path::CubicPath;
use super::toppra::{auto_grid, time_optimal, Bounds, Limits, Options, Robot, Scheme, UserRows};
use crate::dynamics::options::DynOptions;
use crate::math::{Se3, Vec3};
use crate::model::dh::{model_from_dh, Convention, DhLink};
use crate::Data;

fn sym(v: f64, n: usize) -> Bounds {
    Bounds { lo: vec![-v; n], hi: vec![v; n] }
}

/// one joint, q = L s on [0, 1] (a straight cubic)
fn line(l: f64) -> CubicPath {
    CubicPath::new(vec![0.0, 1.0], vec![0.0, l, 0.0, 0.0], 1).unwrap()
}

fn uniform(m: usize) -> Vec<f64> {
    (0..=m).map(|k| k as f64 / m as f64).collect()
}

/// the trapezoid (or triangle) time of a rest-to-rest move of length l
fn trapezoid_time(l: f64, v: f64, a: f64) -> f64 {
    if l * a > v * v {
        l / v + v / a
    } else {
        2.0 * (l / a).sqrt()
    }
}

#[test]
fn single_joint_is_the_trapezoid() {
    for &(l, v, a) in &[(2.0, 1.0, 2.0), (0.3, 1.0, 2.0), (5.0, 2.5, 0.7)] {
        for scheme in [Scheme::Interpolation, Scheme::Collocation] {
            let lim = Limits { vel: Some(sym(v, 1)), acc: Some(sym(a, 1)), tau: None, ..Limits::default() };
            let opts = Options { scheme, ..Options::default() };
            let sol = time_optimal(&line(l), None, &lim, &uniform(2000), &opts).unwrap();
            let want = trapezoid_time(l, v, a);
            // the grid error of TOPP-RA is O(Delta): well under 1 % at 2000 intervals
            assert!((sol.duration() - want).abs() < 2e-3 * want, "{scheme:?} l={l}: {} vs {want}", sol.duration());
            // the peak speed and the acceleration phases of the closed form
            let vmax = sol.x.iter().fold(0.0f64, |m, x| m.max(x.sqrt() * l));
            assert!((vmax - v.min((l * a).sqrt())).abs() < 1e-6 * v + 1e-9, "{vmax}");
            assert!(sol.u.iter().all(|u| (u * l).abs() <= a * (1.0 + 1e-9)));
            assert!(sol.x[0] == 0.0 && sol.x[sol.x.len() - 1] == 0.0);
        }
    }
}

#[test]
fn controllable_sets_hold_the_solution() {
    let path = CubicPath::new(vec![0.0, 0.5, 1.0], vec![0.0, 1.0, 2.0, -1.0, 0.0, 2.0, -3.0, 4.0, 0.25, 0.5, 0.3, 0.1, 0.1, -1.0, 1.0, 0.0], 2).unwrap();
    let lim = Limits { vel: Some(sym(1.5, 2)), acc: Some(sym(3.0, 2)), tau: None, ..Limits::default() };
    let grid = auto_grid(&path, 200);
    let sol = time_optimal(&path, None, &lim, &grid, &Options::default()).unwrap();
    for i in 0..grid.len() {
        assert!(sol.k_lo[i] <= sol.x[i] + 1e-12 && sol.x[i] <= sol.k_hi[i] + 1e-12, "{i}");
        assert!(sol.k_hi[i] <= sol.mvc[i] * (1.0 + 1e-9) + 1e-12);
    }
    // dense check passed: no limit exceeded by more than 1e-6 relative between gridpoints
    assert!(sol.worst <= 1e-6, "{}", sol.worst);
    assert!(grid.len() >= 200 && grid.contains(&0.5));
}

/// a horizontal-axis pendulum: m = 2 kg at 0.5 m, gravity along -y
fn pendulum() -> crate::Model {
    let mut l = DhLink::revolute(1.0, 0.0, 0.0, 0.0);
    l.mass = 2.0;
    l.com = Vec3::new(-0.5, 0.0, 0.0);
    let mut m = model_from_dh("1R", &[l], Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
    m.gravity = Vec3::new(0.0, -9.81, 0.0);
    m
}

#[test]
fn torque_limits_hold_and_infeasible_names_the_joint() {
    let model = pendulum();
    let mut data = Data::new(&model);
    let opts = DynOptions::rigid(&model);
    let path = line(std::f64::consts::PI);
    let lim = Limits { vel: Some(sym(3.0, 1)), acc: None, tau: Some(sym(12.0, 1)), ..Limits::default() };
    let mut rb = Robot { model: &model, data: &mut data, opts };
    let sol = time_optimal(&path, Some(&mut rb), &lim, &uniform(300), &Options::default()).unwrap();
    assert!(sol.worst <= 1e-6 && sol.duration() > 0.0);
    // gravity alone needs 9.81 N m at the horizontal: a 5 N m limit cannot hold it
    let weak = Limits { vel: None, acc: None, tau: Some(sym(5.0, 1)), ..Limits::default() };
    let e = time_optimal(&path, Some(&mut rb), &weak, &uniform(300), &Options::default()).unwrap_err().to_string();
    assert!(e.contains("joint q1") && e.contains("5") && e.contains("infeasible at s = "), "{e}");
}

#[test]
fn user_rows_are_limits_of_the_second_order_form() {
    // the row 1 u + 0 x + 0 in [-2, 2] on q = s is |qdd| <= 2: the triangle 2 sqrt(1 / 2)
    let grid = uniform(2000);
    let np = grid.len();
    let user = UserRows { m: 1, a: vec![1.0; np], b: vec![0.0; np], c: vec![0.0; np], lo: vec![-2.0; np], hi: vec![2.0; np] };
    let lim = Limits { user: Some(user), ..Limits::default() };
    let sol = time_optimal(&line(1.0), None, &lim, &grid, &Options::default()).unwrap();
    assert!((sol.duration() - trapezoid_time(1.0, 1e9, 2.0)).abs() < 2e-3, "{}", sol.duration());
    // one-sided rows (hi = inf) drop that side; lo > hi is refused
    let user = UserRows { m: 1, a: vec![0.0; np], b: vec![1.0; np], c: vec![0.0; np], lo: vec![f64::NEG_INFINITY; np], hi: vec![0.25; np] };
    let lim = Limits { acc: Some(sym(2.0, 1)), user: Some(user), ..Limits::default() };
    let sol = time_optimal(&line(1.0), None, &lim, &grid, &Options::default()).unwrap();
    assert!((sol.duration() - trapezoid_time(1.0, 0.5, 2.0)).abs() < 2e-3, "{}", sol.duration());
    let bad = UserRows { m: 1, a: vec![0.0; np], b: vec![1.0; np], c: vec![0.0; np], lo: vec![1.0; np], hi: vec![0.0; np] };
    let e = time_optimal(&line(1.0), None, &Limits { user: Some(bad), ..Limits::default() }, &grid, &Options::default()).unwrap_err();
    assert!(e.to_string().contains("lo <= hi"), "{e}");
}

#[test]
fn viscous_friction_is_exact() {
    // one joint about z (no gravity torque), I = 0.4, Fv = 2, Fc = 1.5, |tau| <= 6, 2 rad: the
    // bang-bang closed form of two exponentials, 1.1384797 s (tests/test_time_optimal_constraints.py)
    let mut l = DhLink::revolute(0.0, 0.0, 0.0, 0.0);
    l.mass = 1.0;
    l.inertia = crate::math::Mat3::from_diagonal(&Vec3::new(0.0, 0.0, 0.4));
    l.viscous = 2.0;
    l.coulomb = 1.5;
    let model = model_from_dh("1R", &[l], Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
    let mut data = Data::new(&model);
    let mut rb = Robot { model: &model, data: &mut data, opts: DynOptions::new(&model) };
    let lim = Limits { tau: Some(sym(6.0, 1)), ..Limits::default() };
    let sol = time_optimal(&line(2.0), Some(&mut rb), &lim, &uniform(4000), &Options::default()).unwrap();
    let want = 1.138_479_701_972_293;
    assert!(sol.duration() > want && sol.duration() < want * (1.0 + 1e-3), "{}", sol.duration());
    assert!(sol.worst <= 1e-6, "{}", sol.worst);
}

/// q, q', q'' of joint j of a path at s
fn at(p: &CubicPath, s: f64, j: usize) -> [f64; 3] {
    let (mut q, mut dq, mut ddq) = (vec![0.0; p.n], vec![0.0; p.n], vec![0.0; p.n]);
    p.eval(s, &mut q, &mut dq, &mut ddq);
    [q[j], dq[j], ddq[j]]
}

#[test]
fn spline_end_conditions_and_continuity() {
    use super::spline::{cubic_spline, Boundary, EndCondition::*};
    let x = [0.0, 0.4, 1.0, 1.7, 2.0, 3.1];
    let mut y: Vec<f64> = x.iter().flat_map(|&s: &f64| [s.sin(), (2.0 * s).cos()]).collect();
    let cases = [
        Boundary::Ends(NotAKnot, NotAKnot),
        Boundary::Ends(FirstDerivative(vec![0.0, 0.0]), FirstDerivative(vec![0.0, 0.0])),
        Boundary::Ends(SecondDerivative(vec![0.0, 0.0]), SecondDerivative(vec![1.0, -2.0])),
        Boundary::Ends(FirstDerivative(vec![0.5, -1.0]), NotAKnot),
        Boundary::Periodic,
    ];
    for bc in &cases {
        if *bc == Boundary::Periodic {
            y[10] = y[0];
            y[11] = y[1];
        }
        let p = cubic_spline(&x, &y, 2, bc).unwrap();
        for j in 0..2 {
            // through the waypoints, C2 at every interior knot
            for (k, &s) in x.iter().enumerate() {
                assert!((at(&p, s, j)[0] - y[k * 2 + j]).abs() < 1e-14);
            }
            for k in 1..x.len() - 1 {
                let (l, r) = (at(&p, x[k] - 1e-9, j), at(&p, x[k], j));
                assert!((l[1] - r[1]).abs() < 1e-7 && (l[2] - r[2]).abs() < 1e-6, "{bc:?} knot {k}");
            }
            let (a, b) = (at(&p, 0.0, j), at(&p, 3.1, j));
            match bc {
                Boundary::Ends(FirstDerivative(v), _) => assert!((a[1] - v[j]).abs() < 1e-13),
                Boundary::Ends(SecondDerivative(v), SecondDerivative(w)) => assert!((a[2] - v[j]).abs() < 1e-12 && (b[2] - w[j]).abs() < 1e-12),
                Boundary::Periodic => assert!((a[1] - b[1]).abs() < 1e-12 && (a[2] - b[2]).abs() < 1e-11),
                _ => {}
            }
        }
    }
    // not-a-knot through four points of a cubic is that cubic
    let c = |s: f64| 1.0 - s + 0.5 * s * s + 0.25 * s * s * s;
    let xs = [0.0, 0.5, 1.5, 2.0];
    let p = cubic_spline(&xs, &xs.map(c), 1, &Boundary::Ends(NotAKnot, NotAKnot)).unwrap();
    assert!((at(&p, 1.2, 0)[0] - c(1.2)).abs() < 1e-14);
    // bad input: decreasing s, NaN, a periodic spline with different ends, wrong sizes
    assert!(cubic_spline(&[0.0, 1.0, 0.5], &[0.0, 1.0, 2.0], 1, &Boundary::Ends(NotAKnot, NotAKnot)).is_err());
    assert!(cubic_spline(&[0.0, 1.0], &[0.0, f64::NAN], 1, &Boundary::Ends(NotAKnot, NotAKnot)).is_err());
    assert!(cubic_spline(&[0.0, 1.0, 2.0], &[0.0, 1.0, 2.0], 1, &Boundary::Periodic).is_err());
    assert!(cubic_spline(&[0.0, 1.0], &[0.0, 1.0], 1, &Boundary::Ends(FirstDerivative(vec![0.0, 0.0]), NotAKnot)).is_err());
}

/// the torque coefficients of the batched chain kernel and of one RNEA per gridpoint (the other
/// robots' path) equal toppra's definition a = RNEA(q, 0, q') - g, b = RNEA(q, q', q'') - g,
/// c = g = RNEA(q, 0, 0), armature included, on a 3-link arm at 9 gridpoints (two padded lanes)
#[test]
fn torque_coefficients_batched_and_one_by_one() {
    use crate::dynamics::rnea::inverse_dynamics;
    let links: Vec<DhLink> = (0..3)
        .map(|k| {
            let mut l = DhLink::revolute(0.3 + 0.1 * k as f64, [1.5707963267948966, 0.0, -1.5707963267948966][k], 0.05 * k as f64, 0.0);
            l.mass = 1.5 - 0.3 * k as f64;
            l.com = Vec3::new(-0.1, 0.02 * k as f64, 0.03);
            l.inertia = crate::math::Mat3::from_diagonal(&Vec3::new(0.02, 0.03, 0.01 + 0.01 * k as f64));
            l.motor_inertia = 0.01;
            l.gear_ratio = 5.0;
            l
        })
        .collect();
    let model = model_from_dh("3R", &links, Convention::Standard, Se3::identity(), Se3::identity()).unwrap();
    assert!(model.derived.rz.is_some());
    let mut single = model.clone();
    single.derived.rz = None;
    let (n, m) = (3, 9);
    let f = |k: usize, s: f64| (s * (k as f64 + 1.3)).sin();
    let q: Vec<f64> = (0..m * n).map(|r| f(r, 0.7 + 0.1 * (r / n) as f64)).collect();
    let dq: Vec<f64> = (0..m * n).map(|r| f(r + 5, 0.3 + 0.2 * (r / n) as f64)).collect();
    let ddq: Vec<f64> = (0..m * n).map(|r| f(r + 11, 0.9 - 0.1 * (r / n) as f64)).collect();
    let opts = DynOptions { friction: false, ..DynOptions::new(&model) };
    assert!(opts.armature);
    let mut want = [vec![0.0; m * n], vec![0.0; m * n], vec![0.0; m * n]];
    let mut data = Data::new(&model);
    let (zero, mut t0, mut t1) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for i in 0..m {
        let r = i * n..(i + 1) * n;
        let g = &mut want[2][r.clone()];
        let rest = DynOptions { armature: false, ..opts };
        inverse_dynamics(&model, &mut data, &q[r.clone()], &zero, &zero, &rest, None, g);
        inverse_dynamics(&model, &mut data, &q[r.clone()], &zero, &dq[r.clone()], &opts, None, &mut t0);
        inverse_dynamics(&model, &mut data, &q[r.clone()], &dq[r.clone()], &ddq[r.clone()], &opts, None, &mut t1);
        for j in 0..n {
            want[0][i * n + j] = t0[j] - want[2][i * n + j];
            want[1][i * n + j] = t1[j] - want[2][i * n + j];
        }
    }
    for md in [&model, &single] {
        let mut d = Data::new(md);
        let mut rb = Robot { model: md, data: &mut d, opts };
        let (mut ta, mut tb, mut tc) = (vec![0.0; m * n], vec![0.0; m * n], vec![0.0; m * n]);
        super::toppra::torque_coeffs(&mut rb, &q, &dq, &ddq, &mut ta, &mut tb, &mut tc);
        for (got, w) in [&ta, &tb, &tc].into_iter().zip(&want) {
            let err = got.iter().zip(w).fold(0.0f64, |e, (a, b)| e.max((a - b).abs()));
            assert!(err < 1e-12, "{err} (batched: {})", md.derived.rz.is_some());
        }
    }
}

/// a Panda-like arm (its modified-DH table, made-up inertias, viscous and Coulomb friction): a
/// revolute-z chain, so the dense check runs on the batched kernel
fn panda_like() -> crate::Model {
    let p = std::f64::consts::FRAC_PI_2;
    let rows = [(0.0, 0.0, 0.333), (0.0, -p, 0.0), (0.0, p, 0.316), (0.0825, p, 0.0), (-0.0825, -p, 0.384), (0.0, p, 0.0), (0.088, p, 0.0)];
    let links: Vec<DhLink> = rows
        .iter()
        .enumerate()
        .map(|(k, &(a, al, d))| {
            let mut l = DhLink::revolute(a, al, d, 0.0);
            l.mass = 4.0 - 0.45 * k as f64;
            l.com = Vec3::new(0.02 * k as f64, -0.03, 0.05 - 0.01 * k as f64);
            l.inertia = crate::math::Mat3::from_diagonal(&Vec3::new(0.03, 0.025 + 0.002 * k as f64, 0.01));
            l.viscous = 0.5 - 0.05 * k as f64;
            l.coulomb = 0.1 - 0.01 * k as f64;
            l
        })
        .collect();
    model_from_dh("panda-like", &links, Convention::Modified, Se3::identity(), Se3::identity()).unwrap()
}

/// the dense check with its torques batched through the chain kernel equals one RNEA per sample
/// (the path of every other robot) on random Panda paths under v, a and torque limits that
/// bind, friction on and off, with a tool-speed limit or a user row: each interval's excess to
/// 1e-12 and the whole parameterisation (tightening rounds, durations) alike
#[test]
fn dense_check_batched_equals_one_rnea_per_sample() {
    use super::spline::{cubic_spline, Boundary, EndCondition::NotAKnot};
    use super::toppra::{dense_check, time_optimal_with, CheckWork, ToolSpeed};
    use crate::dynamics::rnea::inverse_dynamics;
    let model = panda_like();
    assert!(model.derived.rz.is_some());
    let n = 7;
    let mut data = Data::new(&model);
    let mut general = model.clone();
    general.derived.rz = None;
    let mut general_data = Data::new(&general);
    let mut seed = 12345u64;
    let mut rnd = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let (mut tightened, mut cases) = (0, 0);
    for path_no in 0..4 {
        let y: Vec<f64> = (0..5 * n).map(|_| 1.5 * rnd()).collect();
        let s: Vec<f64> = (0..5).map(|k| k as f64 / 4.0).collect();
        let path = cubic_spline(&s, &y, n, &Boundary::Ends(NotAKnot, NotAKnot)).unwrap();
        let grid = uniform(150 + 50 * path_no);
        // torque limits 1.25 x the largest gravity torque on the path (+ 2 N m): they bind
        let mut g = vec![0.0f64; n];
        let (mut q, mut dq, mut ddq, mut t) = (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        let rest = DynOptions { friction: false, ..DynOptions::new(&model) };
        for &si in &grid {
            path.eval(si, &mut q, &mut dq, &mut ddq);
            inverse_dynamics(&model, &mut data, &q, &vec![0.0; n], &vec![0.0; n], &rest, None, &mut t);
            g.iter_mut().zip(&t).for_each(|(g, t)| *g = g.max(t.abs()));
        }
        let hi: Vec<f64> = g.iter().map(|g| 1.25 * g + 2.0).collect();
        let tau = Bounds { lo: hi.iter().map(|h| -h).collect(), hi };
        for friction in [false, true] {
            for extra in 0..3 {
                let np = grid.len();
                let user = (extra == 2).then(|| UserRows { m: 1, a: vec![0.3; np], b: vec![1.0; np], c: vec![0.0; np], lo: vec![-0.01; np], hi: vec![0.01; np] });
                let tool_speed = (extra == 1).then_some(ToolSpeed { vmax: 0.9, point: [0.0, 0.0, 0.1] });
                let lim = Limits { vel: Some(sym(2.0, n)), acc: Some(sym(6.0, n)), tau: Some(tau.clone()), tool_speed, user };
                let opts = DynOptions { friction, ..DynOptions::new(&model) };
                let what = format!("path {path_no}, friction {friction}, extra {extra}");
                let mut sols = Vec::new();
                for batched in [true, false] {
                    let mut rb = Robot { model: &model, data: &mut data, opts };
                    sols.push(time_optimal_with(&path, Some(&mut rb), &lim, &grid, &Options::default(), batched).unwrap_or_else(|e| panic!("{what}: {e}")));
                }
                let (a, b) = (&sols[0], &sols[1]);
                assert_eq!(a.rounds, b.rounds, "{what}");
                assert!((a.duration() - b.duration()).abs() <= 1e-12 * b.duration(), "{what}: {} {}", a.duration(), b.duration());
                assert!((a.worst - b.worst).abs() <= 1e-12, "{what}: {} {}", a.worst, b.worst);
                // each interval's excess at the first round's solution (no tightening: limits hit)
                let first = Options { max_rounds: 0, ..Options::default() };
                let mut rb = Robot { model: &model, data: &mut data, opts };
                let sol = time_optimal_with(&path, Some(&mut rb), &lim, &grid, &first, false).unwrap();
                // batched, one chain RNEA per sample, the general RNEA (the model without its chain)
                let mut ex = [vec![0.0; np - 1], vec![0.0; np - 1], vec![0.0; np - 1]];
                let mut wk = CheckWork::new(n, &lim, 6);
                for (k, e) in ex.iter_mut().enumerate() {
                    let (md, dd) = if k < 2 { (&model, &mut data) } else { (&general, &mut general_data) };
                    let mut rb = Robot { model: md, data: dd, opts };
                    dense_check(&path, &lim, Some(&mut rb), &grid, &sol.x, &sol.u, k == 0, &mut wk, e);
                }
                for k in [0, 2] {
                    let err = ex[k].iter().zip(&ex[1]).fold(0.0f64, |m, (p, q)| m.max((p - q).abs() / q.abs().max(1.0)));
                    assert!(err <= 1e-12, "{what} ({k}): {err:e}");
                }
                assert!(ex[1].iter().any(|&e| e > 0.0) || sol.worst == 0.0, "{what}");
                tightened += (a.rounds > 0) as usize;
                cases += 1;
            }
        }
    }
    // the tightening decisions were exercised, not only the quiet case
    assert!(tightened > 0 && tightened <= cases, "{tightened} of {cases}");
}
