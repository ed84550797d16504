//! Times triangulate and mark on a real config (ingest first), or on a
//! synthetic grid.
//!
//! `cargo bench --bench mark -- CONFIG.json`
//! `cargo bench --bench mark -- --synthetic [SIDE]` (default 2550: 6.5 M samples)
//!
//! Without arguments (as in a plain `cargo bench`) it prints this usage and
//! times nothing.

use std::time::Instant;

use geo_types::MultiPolygon;
use landscaper_mark::{mark, MarkParams};
use landscaper_model::{Config, NoProgress, Terrain};
use landscaper_triangulate::synthetic::{bumpy, grid, rect, terrain};
use landscaper_triangulate::{triangulate, TriParams};

fn synthetic(side: usize) -> Terrain {
    let spacing = 3.0;
    let extent = (side - 5) as f64 * spacing;
    let g = grid(side, side, spacing, [-2.0 * spacing, -2.0 * spacing], |x, y| 10.0 * bumpy(x / 40.0, y / 40.0, 0.005));
    let mut features = Vec::new();
    // Nested, overlapping and crossing boxes of three classes.
    for k in 0..400usize {
        let (x, y) = ((k % 20) as f64 * extent / 20.0 + 3.0, (k / 20) as f64 * extent / 20.0 + 3.0);
        let s = extent / 14.0;
        features.push(((k % 3) as u16, MultiPolygon(vec![rect(x, y, (x + s).min(extent), (y + s * 0.7).min(extent))])));
        features.push((2, MultiPolygon(vec![rect(x + s * 0.2, y + s * 0.2, x + s * 0.4, y + s * 0.4)])));
    }
    terrain(rect(0.0, 0.0, extent, extent), g, &["a", "b", "c"], features)
}

fn main() {
    // `cargo bench` passes `--bench` to every bench: not one of ours.
    let args: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    if args.len() < 2 {
        eprintln!("usage: cargo bench --bench mark -- CONFIG.json | --synthetic [SIDE]");
        return;
    }
    let t0 = Instant::now();
    let t = if args.get(1).map(String::as_str) == Some("--synthetic") {
        synthetic(args.get(2).and_then(|s| s.parse().ok()).unwrap_or(2550))
    } else {
        let path = args.get(1).expect("CONFIG.json or --synthetic SIDE");
        let cfg = Config::load(std::path::Path::new(path)).expect("config");
        let p = landscaper_ingest::IngestParams::from_config(&cfg);
        landscaper_ingest::run(&p, &NoProgress).expect("ingest").terrain
    };
    let g = &t.heights;
    println!(
        "input: {}×{} = {} samples at {:.3} mm, {} features ({:.2?})",
        g.nx,
        g.ny,
        g.nx * g.ny,
        g.spacing,
        t.features.len(),
        t0.elapsed()
    );
    let t1 = Instant::now();
    let tri = triangulate(&t, &TriParams::default(), &NoProgress).expect("triangulate");
    let dt = t1.elapsed();
    println!("triangulate: {dt:.2?}\n{:#?}", tri.summary);
    let t2 = Instant::now();
    let m = mark(&t, &tri, &MarkParams::default(), &NoProgress).expect("mark");
    let dm = t2.elapsed();
    let s = &m.summary;
    println!(
        "mark: {dm:.2?}: {} triangles, {} states, tree depth {}, overlaps: {} by boundary, {} by priority, {} tiny; {} submeshes; inconsistent {}",
        s.triangles,
        s.states,
        s.tree_depth,
        s.overlaps_by_boundary,
        s.overlaps_by_priority,
        s.tiny_overlaps_dropped,
        m.submeshes.len(),
        s.inconsistent_crossings
    );
}
