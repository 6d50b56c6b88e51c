//! Timing and GJK iteration counts of the narrow phase on Panda-like cylinder pairs (radius
//! 0.05-0.09 m, length 0.03-0.28 m) at random poses 0.05-0.6 m apart, and on sphere pairs:
//! `cargo run --release -p robodyn --example collision_timing`. Times under load vary; the
//! iteration histogram does not.
use robodyn::collision::distance::pair_distance;
use robodyn::collision::gjk::{gjk_distance, Gjk};
use robodyn::collision::Shape;
use robodyn::math::{Se3, Vec3};
use std::time::Instant;

/// a small deterministic generator (xorshift), values in [0, 1)
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pose(&mut self, spread: f64) -> Se3 {
        let r = nalgebra::Rotation3::from_euler_angles(6.3 * self.next(), 6.3 * self.next(), 6.3 * self.next()).into_inner();
        Se3::new(r, Vec3::new(self.next() - 0.5, self.next() - 0.5, self.next() - 0.5) * spread)
    }
}

fn main() {
    let mut rng = Rng(0x2545F4914F6CDD1D);
    let n = 20_000;
    let cases: Vec<(Shape, Se3, Shape, Se3)> = (0..n)
        .map(|_| {
            let a = Shape::cylinder(0.05 + 0.04 * rng.next(), 0.03 + 0.25 * rng.next()).unwrap();
            let b = Shape::cylinder(0.05 + 0.04 * rng.next(), 0.03 + 0.25 * rng.next()).unwrap();
            (a, rng.pose(0.0), b, rng.pose(1.0))
        })
        .collect();
    // the iteration histogram of GJK on the cylinder cores
    let mut hist = [0usize; 8];
    let mut worst = 0;
    let mut overlap = 0;
    for (a, xa, b, xb) in &cases {
        let r_ab = xa.r.tr_mul(&xb.r);
        let p_ab = xa.r.tr_mul(&(xb.p - xa.p));
        match gjk_distance(a.core(), b.core(), &r_ab, &p_ab, &-p_ab, 1e-12) {
            Gjk::Separated { iterations, .. } => {
                hist[(iterations / 8).min(7)] += 1;
                worst = worst.max(iterations);
            }
            Gjk::Overlapping => overlap += 1,
        }
    }
    println!("GJK on {n} cylinder pairs ({overlap} overlapping): iterations 0-7, 8-15, ..., 56+: {hist:?}, worst {worst}");
    // GJK alone, and the overlapping pairs (EPA) alone
    let t = Instant::now();
    let mut sum = 0.0;
    for (a, xa, b, xb) in &cases {
        let (r_ab, p_ab) = (xa.r.tr_mul(&xb.r), xa.r.tr_mul(&(xb.p - xa.p)));
        if let Gjk::Separated { distance, .. } = gjk_distance(a.core(), b.core(), &r_ab, &p_ab, &-p_ab, 1e-12) {
            sum += distance;
        }
    }
    println!("GJK alone: {:.3} us per pair (checksum {sum:.3})", t.elapsed().as_secs_f64() * 1e6 / n as f64);
    let deep: Vec<_> = cases.iter().filter(|(a, xa, b, xb)| pair_distance(a, xa, b, xb).unwrap().distance < 0.0).collect();
    let t = Instant::now();
    for (a, xa, b, xb) in &deep {
        sum += pair_distance(a, xa, b, xb).unwrap().distance;
    }
    println!("{} penetrating pairs (EPA): {:.3} us per pair (checksum {sum:.3})", deep.len(), t.elapsed().as_secs_f64() * 1e6 / deep.len().max(1) as f64);
    for (what, pick) in [("cylinder pairs (pair_distance)", 0usize), ("sphere pairs", 1)] {
        let s = Shape::sphere(0.08).unwrap();
        let t = Instant::now();
        let mut sum = 0.0;
        for (a, xa, b, xb) in &cases {
            let (a, b) = if pick == 0 { (a, b) } else { (&s, &s) };
            sum += pair_distance(a, xa, b, xb).unwrap().distance;
        }
        println!("{what}: {:.3} us per pair (checksum {sum:.3})", t.elapsed().as_secs_f64() * 1e6 / n as f64);
    }
}
