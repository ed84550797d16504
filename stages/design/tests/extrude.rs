//! Extrusion tests: every solid passes the checker and has the right volume.

mod common;

use common::{assert_printable, bumpy_tin, poly};
use geo::{Area, BooleanOps};
use landscaper_design::{extrude, DesignError, ExtrudeOptions, Flat, Offset, Solid, Surface, TinSurface};
use landscaper_triangulate::synthetic::rect;

fn opts() -> ExtrudeOptions {
    ExtrudeOptions { min_thickness_mm: 0.5 }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn circle(c: [f64; 2], r: f64, n: usize, cw: bool) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            [c[0] + r * a.cos(), c[1] + r * a.sin()]
        })
        .collect();
    if cw {
        v.reverse();
    }
    v
}

#[test]
fn square_flat_volume_and_triangle_count() {
    let s = extrude(&rect(0.0, 0.0, 10.0, 20.0), &Flat(5.0), &Flat(0.0), &opts()).unwrap();
    let r = assert_printable(&s);
    assert_eq!(s.triangles.len(), 2 + 2 + 8);
    assert!(rel(r.volume_mm3, 1000.0) < 1e-12, "{}", r.volume_mm3);
    assert_eq!(r.bbox, [[0.0, 0.0, 0.0], [10.0, 20.0, 5.0]]);
}

#[test]
fn polygon_with_holes_volume() {
    let hole1 = [[2.0, 2.0], [2.0, 4.0], [4.0, 4.0], [4.0, 2.0]];
    let hole2 = circle([12.0, 6.0], 2.0, 40, true);
    let p = poly(&[[0.0, 0.0], [20.0, 0.0], [20.0, 10.0], [0.0, 10.0]], &[&hole1, &hole2]);
    let s = extrude(&p, &Flat(3.0), &Flat(1.0), &opts()).unwrap();
    let r = assert_printable(&s);
    assert!(rel(r.volume_mm3, p.unsigned_area() * 2.0) < 1e-6, "{} vs {}", r.volume_mm3, p.unsigned_area() * 2.0);
    // Holes given counter-clockwise are fixed up too.
    let mut h2 = hole2.clone();
    h2.reverse();
    let q = poly(&[[0.0, 0.0], [0.0, 10.0], [20.0, 10.0], [20.0, 0.0]], &[&hole1, &h2]);
    let s2 = extrude(&q, &Flat(3.0), &Flat(1.0), &opts()).unwrap();
    assert!(rel(assert_printable(&s2).volume_mm3, r.volume_mm3) < 1e-12);
}

#[test]
fn concave_polygons_volume() {
    let star: Vec<[f64; 2]> = (0..20)
        .map(|i| {
            let a = i as f64 / 20.0 * std::f64::consts::TAU;
            let r = if i % 2 == 0 { 10.0 } else { 3.0 };
            [r * a.cos(), r * a.sin()]
        })
        .collect();
    let comb = [
        [0.0, 0.0],
        [9.0, 0.0],
        [9.0, 5.0],
        [7.0, 5.0],
        [7.0, 1.0],
        [5.0, 1.0],
        [5.0, 5.0],
        [3.0, 5.0],
        [3.0, 1.0],
        [1.0, 1.0],
        [1.0, 5.0],
        [0.0, 5.0],
    ];
    for outer in [star, comb.to_vec()] {
        let p = poly(&outer, &[]);
        let s = extrude(&p, &Flat(2.5), &Flat(-1.0), &opts()).unwrap();
        let r = assert_printable(&s);
        assert!(rel(r.volume_mm3, p.unsigned_area() * 3.5) < 1e-6);
    }
}

#[test]
fn near_duplicate_and_near_collinear_points_are_cleaned() {
    let outer = [
        [0.0, 0.0],
        [1e-9, 0.0],
        [5.0, 1e-7],
        [10.0, 0.0],
        [10.0, 0.0],
        [10.0, 10.0],
        [10.0 - 1e-8, 10.0 + 1e-9],
        [5.0, 10.0],
        [0.0, 10.0],
        [0.0, 5.0],
        [0.0, 5.0 + 1e-10],
    ];
    let hole = [[3.0, 3.0], [3.0, 6.0], [3.0 + 1e-12, 6.0], [6.0, 6.0], [6.0, 3.0], [6.0, 3.0 + 1e-11]];
    let s = extrude(&poly(&outer, &[&hole]), &Flat(1.0), &Flat(0.0), &opts()).unwrap();
    let r = assert_printable(&s);
    assert!(rel(r.volume_mm3, 100.0 - 9.0) < 1e-6, "{}", r.volume_mm3);
    // 4 + 4 corners: 8 ring segments, 8 + 8 cap triangles, 16 wall triangles.
    assert_eq!(s.triangles.len(), 32);
}

#[test]
fn self_touching_footprint_is_an_error() {
    let bowtie = poly(&[[0.0, 0.0], [10.0, 10.0], [10.0, 0.0], [0.0, 10.0]], &[]);
    assert!(matches!(extrude(&bowtie, &Flat(1.0), &Flat(0.0), &opts()), Err(DesignError::BadFootprint(_))));
    let touching =
        poly(&[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]], &[&[[0.0, 5.0], [5.0, 7.0], [5.0, 3.0]]]);
    assert!(matches!(extrude(&touching, &Flat(1.0), &Flat(0.0), &opts()), Err(DesignError::BadFootprint(_))));
}

#[test]
fn too_thin_is_an_error() {
    let e = extrude(&rect(0.0, 0.0, 5.0, 5.0), &Flat(1.2), &Flat(1.0), &opts()).unwrap_err();
    assert!(matches!(e, DesignError::TooThin { .. }), "{e}");
    let tin = TinSurface::new(&bumpy_tin(30, 60.0));
    // The bumpy surface dips below 4 mm: a flat bottom at 4 mm is not below it everywhere.
    assert!(matches!(
        extrude(&rect(1.0, 1.0, 59.0, 59.0), &tin, &Flat(4.0), &opts()),
        Err(DesignError::TooThin { .. })
    ));
}

/// The volume of the TIN above z = `base` over `footprint`, by clipping every
/// TIN triangle with it (geo boolean ops): independent of the extrusion code.
fn tin_volume(mesh: &landscaper_triangulate::Mesh, footprint: &geo_types::Polygon<f64>, base: f64) -> f64 {
    let mut v = 0.0;
    for t in &mesh.triangles {
        let p = t.map(|i| mesh.vertices[i as usize]);
        let tri = poly(&[[p[0][0], p[0][1]], [p[1][0], p[1][1]], [p[2][0], p[2][1]]], &[]);
        for piece in tri.intersection(footprint).0 {
            let a = piece.unsigned_area();
            if a == 0.0 {
                continue;
            }
            use geo::Centroid;
            let c = piece.centroid().unwrap();
            let det = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
            let l1 = ((c.x() - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (c.y() - p[0][1])) / det;
            let l2 = ((p[1][0] - p[0][0]) * (c.y() - p[0][1]) - (c.x() - p[0][0]) * (p[1][1] - p[0][1])) / det;
            let z = (1.0 - l1 - l2) * p[0][2] + l1 * p[1][2] + l2 * p[2][2];
            v += a * (z - base);
        }
    }
    v
}

/// The height of the top cap above (x, y): the highest upward-facing triangle there.
fn cap_height(s: &Solid, x: f64, y: f64) -> Option<f64> {
    let mut best: Option<f64> = None;
    for t in &s.triangles {
        let p = t.map(|i| s.vertices[i as usize]);
        let det = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (p[1][1] - p[0][1]);
        if det <= 0.0 {
            continue;
        }
        let l1 = ((x - p[0][0]) * (p[2][1] - p[0][1]) - (p[2][0] - p[0][0]) * (y - p[0][1])) / det;
        let l2 = ((p[1][0] - p[0][0]) * (y - p[0][1]) - (x - p[0][0]) * (p[1][1] - p[0][1])) / det;
        let l0 = 1.0 - l1 - l2;
        if l0 < -1e-12 || l1 < -1e-12 || l2 < -1e-12 {
            continue;
        }
        let z = l0 * p[0][2] + l1 * p[1][2] + l2 * p[2][2];
        best = Some(best.map_or(z, |b: f64| b.max(z)));
    }
    best
}

fn footprints() -> Vec<geo_types::Polygon<f64>> {
    vec![
        rect(3.3, 4.7, 41.1, 37.9),
        poly(
            &circle([30.0, 30.0], 17.3, 97, false),
            &[&circle([27.0, 31.0], 6.1, 31, true), &[[38.0, 22.0], [38.0, 26.0], [42.0, 24.0]]],
        ),
        poly(&[[5.0, 50.0], [55.0, 45.0], [50.0, 55.0], [30.0, 51.0], [12.0, 58.0]], &[]),
        // Whole TIN cells: boundary along the TIN's outer edges and vertices.
        rect(0.0, 0.0, 60.0, 60.0),
    ]
}

#[test]
fn footprints_cut_across_a_bumpy_tin_follow_it_exactly() {
    let mesh = bumpy_tin(41, 60.0);
    let tin = TinSurface::new(&mesh);
    for (k, fp) in footprints().iter().enumerate() {
        let s = extrude(fp, &tin, &Flat(0.0), &opts()).unwrap();
        let r = assert_printable(&s);
        let want = tin_volume(&mesh, fp, 0.0);
        assert!(rel(r.volume_mm3, want) < 1e-6, "footprint {k}: {} vs {want}", r.volume_mm3);
        // Many more top triangles than footprint corners: the TIN's vertices are in.
        assert!(s.triangles.len() > 200, "footprint {k}: {} triangles", s.triangles.len());
        // Heights of the top cap equal the TIN's at sample points.
        let mut n = 0;
        for i in 0..40 {
            for j in 0..40 {
                let (x, y) = (0.37 + i as f64 * 1.5013, 0.41 + j as f64 * 1.4987);
                use geo::Contains;
                if !fp.contains(&geo_types::Point::new(x, y)) {
                    continue;
                }
                let z = cap_height(&s, x, y).expect("a cap triangle above every inside point");
                // Vertices are snapped to single precision (what the files hold), and
                // terrain vertices closer than 0.2 µm to another merge into it.
                assert!(
                    (z - tin.height(x, y)).abs() < 1e-5,
                    "footprint {k} at ({x}, {y}): {z} vs {}",
                    tin.height(x, y)
                );
                n += 1;
            }
        }
        assert!(n > 50, "footprint {k}: only {n} samples");
    }
}

#[test]
fn layer_in_a_bed_follows_the_tin_top_and_bottom() {
    let mesh = bumpy_tin(31, 60.0);
    let tin = TinSurface::new(&mesh);
    for fp in footprints() {
        let (top, bed) = (Offset(&tin, 0.8), Offset(&tin, -1.2));
        let s = extrude(&fp, &top, &bed, &opts()).unwrap();
        let r = assert_printable(&s);
        assert!(rel(r.volume_mm3, fp.unsigned_area() * 2.0) < 1e-6, "{} vs {}", r.volume_mm3, fp.unsigned_area() * 2.0);
        // Base under the bed: from z = -5 up to the bed, sharing the bed's surface.
        let b = extrude(&fp, &bed, &Flat(-5.0), &opts()).unwrap();
        assert!(rel(assert_printable(&b).volume_mm3, tin_volume(&mesh, &fp, -3.8)) < 1e-6);
    }
}

#[test]
fn real_triangulate_stage_output() {
    use landscaper_triangulate::{synthetic, triangulate, TriParams};
    let g = synthetic::grid(41, 41, 1.0, [-2.0, -2.0], |x, y| synthetic::bumpy(x, y, 0.3));
    let lake = synthetic::poly(&circle([16.0, 18.0], 7.0, 40, false), &[]);
    let t = synthetic::terrain(
        rect(0.0, 0.0, 36.0, 36.0),
        g,
        &["water"],
        vec![(0, geo_types::MultiPolygon(vec![lake.clone()]))],
    );
    let tri = triangulate(&t, &TriParams { max_error_mm: 0.05, max_edge_mm: Some(3.0) }, &landscaper_model::NoProgress)
        .unwrap();
    let tin = TinSurface::new(&tri.mesh);
    // The lake footprint coincides with TIN constraint edges.
    for fp in [lake, rect(0.0, 0.0, 36.0, 36.0), rect(5.5, 6.5, 30.25, 20.125)] {
        let s = extrude(&fp, &tin, &Flat(0.0), &opts()).unwrap();
        let r = assert_printable(&s);
        let want = tin_volume(&tri.mesh, &fp, 0.0);
        assert!(rel(r.volume_mm3, want) < 1e-6, "{} vs {want}", r.volume_mm3);
    }
}

#[test]
fn extrusion_is_deterministic() {
    let tin = TinSurface::new(&bumpy_tin(21, 60.0));
    let fp = &footprints()[1];
    let a = extrude(fp, &tin, &Flat(0.0), &opts()).unwrap();
    let b = extrude(fp, &tin, &Flat(0.0), &opts()).unwrap();
    assert_eq!(a, b);
}
