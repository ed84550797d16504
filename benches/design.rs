//! Runs the design stage on a synthetic 400 × 300 mm region (lakes, a forest
//! with clearings, a village of buildings, roads), checks every piece and
//! reports the time.
//!
//! `cargo bench --bench design` (no arguments).

use std::time::Instant;

use geo_types::{MultiPolygon, Polygon};
use landscaper_design::{check, design, DesignParams, LayerStyle};
use landscaper_mark::{mark, MarkParams};
use landscaper_model::NoProgress;
use landscaper_segment::{run, SegParams};
use landscaper_triangulate::synthetic::{bumpy, grid, poly, rect, terrain};
use landscaper_triangulate::{triangulate, TriParams};

fn mp(p: Polygon<f64>) -> MultiPolygon<f64> {
    MultiPolygon(vec![p])
}

fn main() {
    let g = grid(105, 80, 4.0, [-8.0, -8.0], |x, y| 2.0 * bumpy(x, y, 0.2) + 1.0);
    let mut features = vec![
        (0, mp(rect(30.0, 30.0, 110.0, 90.0))),
        (0, mp(rect(250.0, 200.0, 300.0, 260.0))),
        (
            2,
            mp(poly(
                &[[150.0, 150.0], [390.0, 150.0], [390.0, 190.0], [320.0, 190.0], [320.0, 290.0], [150.0, 290.0]],
                &[&[[180.0, 180.0], [180.0, 220.0], [230.0, 220.0], [230.0, 180.0]]],
            )),
        ),
        (3, mp(rect(0.0, 120.0, 400.0, 128.0))),
        (3, mp(rect(130.0, 0.0, 138.0, 120.0))),
    ];
    for i in 0..6 {
        for j in 0..4 {
            let (x, y) = (150.0 + i as f64 * 25.0, 20.0 + j as f64 * 24.0);
            features.push((1, mp(rect(x, y, x + 12.0, y + 10.0))));
        }
    }
    let t = terrain(rect(0.0, 0.0, 400.0, 300.0), g, &["water", "buildings", "forest", "roads"], features);
    let t0 = Instant::now();
    let tri = triangulate(&t, &TriParams::default(), &NoProgress).unwrap();
    let m = mark(&t, &tri, &MarkParams::default(), &NoProgress).unwrap();
    let sp = SegParams::default();
    let seg = run(&t, &tri, &m, &sp, &NoProgress).unwrap();
    println!(
        "inputs: {} TIN triangles, {} pieces, {:.2} s",
        tri.mesh.triangles.len(),
        seg.segmented.pieces.len(),
        t0.elapsed().as_secs_f64()
    );
    let p = DesignParams {
        fit_offset_mm: 0.4,
        min_volume_mm3: 0.5,
        styles: vec![
            LayerStyle::new("base", "PLA white", [240, 240, 240]),
            LayerStyle::new("water", "PLA blue", [40, 90, 200]),
            LayerStyle { thickness_mm: 3.0, ..LayerStyle::new("buildings", "PLA red", [200, 40, 40]) },
            LayerStyle::new("forest", "PLA green", [30, 140, 50]),
            LayerStyle::new("roads", "PLA grey", [120, 120, 120]),
        ],
        max_height_mm: 250.0,
        bed: [200.0, 250.0],
        min_thickness_mm: 0.5,
        labels: Some(landscaper_design::LabelParams::default()),
        pillars: landscaper_design::PillarParams::default(),
        title: None,
        trees: None,
        roofs: None,
        min_bed_wall_mm: 1.2,
    };
    let t1 = Instant::now();
    let d = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    let dt = t1.elapsed().as_secs_f64();
    for piece in &d.pieces {
        if let Err(e) = check(&piece.solid).is_printable([1000.0; 3]) {
            panic!("{}: {e}", piece.code);
        }
    }
    println!("design: {} pieces, {} triangles, {dt:.3} s; all pass the checker", d.pieces.len(), d.summary.triangles);
    println!("{:#?}", d.summary);
}
