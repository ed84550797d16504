//! Shared helpers of the design tests.
#![allow(dead_code)]

pub mod world;

use landscaper_design::{check, Solid};
use landscaper_triangulate::Mesh;
use spade::{DelaunayTriangulation, Point2, Triangulation};

/// A bumpy TIN over `[0, size]²`: an `n × n` grid of jittered points
/// (Delaunay), heights from `landscaper_triangulate::synthetic::bumpy`.
pub fn bumpy_tin(n: usize, size: f64) -> Mesh {
    let mut pts = Vec::with_capacity(n * n);
    let h = size / (n - 1) as f64;
    for j in 0..n {
        for i in 0..n {
            let jitter = |k: f64| {
                if i == 0 || j == 0 || i == n - 1 || j == n - 1 {
                    0.0
                } else {
                    ((k * 12.9898).sin() * 43758.5453).fract() * 0.3 * h
                }
            };
            let x = i as f64 * h + jitter((i * 7 + j * 131) as f64);
            let y = j as f64 * h + jitter((i * 31 + j * 17 + 5) as f64);
            pts.push(Point2::new(x, y));
        }
    }
    let dt: DelaunayTriangulation<Point2<f64>> = DelaunayTriangulation::bulk_load_stable(pts).unwrap();
    let vertices = dt
        .vertices()
        .map(|v| {
            let p = v.position();
            [p.x, p.y, landscaper_triangulate::synthetic::bumpy(p.x, p.y, 0.5)]
        })
        .collect();
    let triangles = dt.inner_faces().map(|f| f.vertices().map(|v| v.fix().index() as u32)).collect();
    Mesh { vertices, triangles, constraints: Vec::new() }
}

/// Asserts the project's checker finds the solid printable in a 1 m³ volume.
pub fn assert_printable(s: &Solid) -> landscaper_design::MeshReport {
    let r = check(s);
    if let Err(e) = r.is_printable([1000.0; 3]) {
        panic!("{e}\n{r:?}");
    }
    r
}

/// A ring as polygon coordinates.
pub fn poly(outer: &[[f64; 2]], holes: &[&[[f64; 2]]]) -> geo_types::Polygon<f64> {
    landscaper_triangulate::synthetic::poly(outer, holes)
}
