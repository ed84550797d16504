//! Times the triangulate stage on a large synthetic grid.
//!
//! `cargo bench --bench triangulate [-- SIDE [MAX_ERROR_MM]]`
//! (default: 2550 × 2550 = 6.5 M samples at 3 mm, like the Juan de Fuca south half at 1:10 000).

use std::time::Instant;

use geo_types::MultiPolygon;
use landscaper_model::NoProgress;
use landscaper_triangulate::synthetic::{grid, rect, terrain};
use landscaper_triangulate::{triangulate, TriParams};

fn main() {
    // `cargo bench` passes `--bench` to every bench: not one of ours.
    let args: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    let side: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(2550);
    let max_error: f64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(0.05);
    let spacing = 3.0;
    let extent = (side - 5) as f64 * spacing;
    // Rolling hills with ridges, and a little hashed roughness: a DEM-like surface.
    let h = |x: f64, y: f64| {
        let n = ((x * 12.9898 + y * 78.233).sin() * 43758.5453).fract();
        30.0 * (x / 900.0).sin() * (y / 1300.0).cos()
            + 8.0 * ((x + 2.0 * y) / 170.0).sin().abs()
            + 2.0 * (x / 37.0).sin() * (y / 53.0).sin()
            + 0.05 * n
    };
    let t0 = Instant::now();
    let g = grid(side, side, spacing, [-2.0 * spacing, -2.0 * spacing], h);
    let mut features = Vec::new();
    for k in 0..200 {
        let (x, y) = ((k % 20) as f64 * extent / 20.0 + 5.0, (k / 20) as f64 * extent / 10.0 + 5.0);
        features.push(((k % 3) as u16, MultiPolygon(vec![rect(x, y, x + extent / 15.0, y + extent / 12.0)])));
    }
    let t = terrain(rect(0.0, 0.0, extent, extent), g, &["a", "b", "c"], features);
    println!("grid {side}×{side} = {} samples, built in {:.2?}", side * side, t0.elapsed());
    let p = TriParams { max_error_mm: max_error, max_edge_mm: None };
    let t1 = Instant::now();
    let r = triangulate(&t, &p, &NoProgress).expect("triangulates");
    println!("triangulate: {:.2?}", t1.elapsed());
    println!("{:#?}", r.summary);
}
