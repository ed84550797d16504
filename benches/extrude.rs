//! Extrudes a 200 × 200 mm footprint with holes over a ~100k-triangle TIN and
//! reports the time.
//!
//! `cargo bench --bench extrude` (no arguments).

use std::time::Instant;

use landscaper_design::{check, extrude, ExtrudeOptions, Flat, Offset, TinSurface};
use landscaper_triangulate::synthetic::{bumpy, poly};
use landscaper_triangulate::Mesh;
use spade::{DelaunayTriangulation, Point2, Triangulation};

fn main() {
    // 225 × 225 jittered grid over 224 mm: ~100k Delaunay triangles.
    let n = 225;
    let h = 1.0;
    let mut pts = Vec::with_capacity(n * n);
    for j in 0..n {
        for i in 0..n {
            let r = |k: usize| ((k as f64 * 12.9898).sin() * 43758.5453).fract() * 0.3 * h;
            pts.push(Point2::new(i as f64 * h + r(i * 7 + j * 131), j as f64 * h + r(i * 31 + j * 17 + 5)));
        }
    }
    let dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::bulk_load_stable(pts).unwrap();
    let mesh = Mesh {
        vertices: dt
            .vertices()
            .map(|v| [v.position().x, v.position().y, bumpy(v.position().x, v.position().y, 0.5)])
            .collect(),
        triangles: dt.inner_faces().map(|f| f.vertices().map(|v| v.fix().index() as u32)).collect(),
        constraints: Vec::new(),
    };
    let t0 = Instant::now();
    let tin = TinSurface::new(&mesh);
    let t_index = t0.elapsed();
    let circle = |c: [f64; 2], r: f64, m: usize| -> Vec<[f64; 2]> {
        (0..m)
            .rev()
            .map(|i| i as f64 / m as f64 * std::f64::consts::TAU)
            .map(|a| [c[0] + r * a.cos(), c[1] + r * a.sin()])
            .collect()
    };
    let (h1, h2, h3) =
        (circle([60.0, 60.0], 20.0, 200), circle([150.0, 80.0], 30.0, 300), circle([100.0, 160.0], 15.0, 100));
    let fp = poly(&[[10.3, 10.7], [210.3, 10.7], [210.3, 210.7], [10.3, 210.7]], &[&h1, &h2, &h3]);
    let o = ExtrudeOptions::default();
    for (name, top, bottom) in [
        (
            "base (TIN top, flat bottom)",
            &tin as &dyn landscaper_design::Surface,
            &Flat(-2.0) as &dyn landscaper_design::Surface,
        ),
        ("layer (TIN top, TIN bed)", &Offset(&tin, 0.5), &Offset(&tin, -1.0)),
    ] {
        let t = Instant::now();
        let s = extrude(&fp, top, bottom, &o).unwrap();
        let dt = t.elapsed();
        let t = Instant::now();
        let r = check(&s);
        let dc = t.elapsed();
        println!(
            "{name}: {} TIN triangles (index {:.1} ms) -> {} solid triangles in {:.1} ms; check {:.1} ms; printable: {:?}",
            tin.len(),
            t_index.as_secs_f64() * 1e3,
            s.triangles.len(),
            dt.as_secs_f64() * 1e3,
            dc.as_secs_f64() * 1e3,
            r.is_printable([1000.0; 3])
        );
    }
}
