//! Helpers the test files share.
#![allow(dead_code)]

use landscaper_skeleton::{skeleton, Options, Skeleton};

/// The skeleton of the polygon, which must succeed and validate.
pub fn run(outer: &[[f64; 2]], holes: &[Vec<[f64; 2]>]) -> Skeleton {
    let s = skeleton(outer, holes, &Options::default()).unwrap_or_else(|e| panic!("{e} for {outer:?} {holes:?}"));
    s.validate().expect("validates");
    s
}

/// The number of ring vertices (the nodes before the inner ones).
pub fn ring_vertices(s: &Skeleton) -> usize {
    s.rings.iter().map(Vec::len).sum()
}

/// The inner nodes as (x, y, t).
pub fn inner(s: &Skeleton) -> Vec<[f64; 3]> {
    s.nodes[ring_vertices(s)..].iter().map(|n| [n.p[0], n.p[1], n.t]).collect()
}

/// Whether some inner node is at `p` with time `t` (within `tol`).
pub fn has_node(s: &Skeleton, p: [f64; 2], t: f64, tol: f64) -> bool {
    inner(s).iter().any(|n| (n[0] - p[0]).abs() < tol && (n[1] - p[1]).abs() < tol && (n[2] - t).abs() < tol)
}

/// A tiny deterministic PRNG (xorshift64*), uniform in [0, 1).
pub struct Prng(pub u64);

impl Prng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The regular n-gon of circumradius `r` around `c`.
pub fn regular(n: usize, r: f64, c: [f64; 2], phase: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|i| {
            let a = phase + std::f64::consts::TAU * i as f64 / n as f64;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect()
}

/// A star-shaped polygon of n vertices with radii in [r0, r1).
pub fn star(n: usize, r0: f64, r1: f64, seed: u64) -> Vec<[f64; 2]> {
    let mut rng = Prng(seed);
    (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            let r = r0 + (r1 - r0) * rng.next();
            [r * a.cos(), r * a.sin()]
        })
        .collect()
}

/// The polygon's area (outer minus holes).
pub fn area(s: &Skeleton) -> f64 {
    s.rings
        .iter()
        .map(|r| {
            let n = r.len();
            0.5 * (0..n).map(|i| r[i][0] * r[(i + 1) % n][1] - r[(i + 1) % n][0] * r[i][1]).sum::<f64>()
        })
        .sum()
}
