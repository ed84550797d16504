//! Geometric invariants of the triangulate stage on synthetic terrains.

use geo_types::{MultiPolygon, Polygon};
use landscaper_model::{NoProgress, Terrain};
use landscaper_triangulate::synthetic::{bumpy, grid, poly, rect, terrain};
use landscaper_triangulate::{triangulate, Mesh, TriError, TriParams, Triangulated, REGION};

fn mp(p: Polygon<f64>) -> MultiPolygon<f64> {
    MultiPolygon(vec![p])
}

fn run(t: &Terrain, p: &TriParams) -> Triangulated {
    triangulate(t, p, &NoProgress).expect("triangulates")
}

fn area2(m: &Mesh, t: &[u32; 3]) -> f64 {
    let [a, b, c] = t.map(|k| m.vertices[k as usize]);
    (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
}

/// A 100 × 80 mm region with crossing, coincident, nested and edge-touching features.
fn busy(h: impl Fn(f64, f64) -> f64) -> Terrain {
    let g = grid(60, 50, 2.0, [-5.0, -5.0], h);
    let features = vec![
        (0, mp(rect(10.0, 10.0, 50.0, 50.0))), // A
        (1, mp(rect(30.0, 30.0, 70.0, 60.0))), // B crosses A
        (1, mp(rect(50.0, 10.0, 90.0, 30.0))), // C shares x=50 with A
        (2, mp(rect(0.0, 60.0, 40.0, 80.0))),  // D touches the region edge
        (
            2,
            mp(poly(
                &[[60.0, 40.0], [95.0, 40.0], [95.0, 75.0], [60.0, 75.0]],
                &[&[[70.0, 50.0], [70.0, 65.0], [85.0, 65.0], [85.0, 50.0]]],
            )),
        ), // E with a hole
        (3, mp(rect(10.0, 10.0, 50.0, 50.0))), // F = A, other class
        (0, mp(poly(&[[5.0, 5.0], [95.0, 45.0], [94.0, 46.0], [4.0, 6.0]], &[]))), // G a thin diagonal sliver crossing all
    ];
    terrain(rect(0.0, 0.0, 100.0, 80.0), g, &["a", "b", "c", "d"], features)
}

fn rings(t: &Terrain) -> Vec<(u32, Vec<[f64; 2]>)> {
    let mut out = Vec::new();
    let mut push = |f: u32, p: &Polygon<f64>| {
        let ring = |ls: &geo_types::LineString<f64>| ls.0.iter().map(|c| [c.x, c.y]).collect::<Vec<_>>();
        out.push((f, ring(p.exterior())));
        for h in p.interiors() {
            out.push((f, ring(h)));
        }
    };
    push(REGION, &t.region);
    for (k, f) in t.features.iter().enumerate() {
        for p in &f.area.0 {
            push(k as u32, p);
        }
    }
    out
}

#[test]
fn triangles_are_ccw_inside_and_cover_the_region() {
    let t = busy(|x, y| bumpy(x, y, 0.3));
    let r = run(&t, &TriParams::default());
    let m = &r.mesh;
    assert!(m.triangles.len() > 100);
    let mut total = 0.0;
    for tri in &m.triangles {
        let a = area2(m, tri) / 2.0;
        assert!(a > 0.0, "triangle {tri:?} is not CCW");
        total += a;
        let c = tri.map(|k| m.vertices[k as usize]);
        let (cx, cy) = ((c[0][0] + c[1][0] + c[2][0]) / 3.0, (c[0][1] + c[1][1] + c[2][1]) / 3.0);
        assert!((0.0..=100.0).contains(&cx) && (0.0..=80.0).contains(&cy), "centroid outside the region");
    }
    assert!((total - 8000.0).abs() < 8000.0 * 1e-6, "covered area {total}");
    assert_eq!(r.summary.unrecovered_segments, 0);
    // z is the bilinear height.
    for v in &m.vertices {
        assert!((v[2] - t.heights.height(v[0], v[1])).abs() < 1e-9);
    }
}

#[test]
fn every_ring_segment_is_covered_with_its_direction() {
    let t = busy(|x, y| bumpy(x, y, 0.0));
    let r = run(&t, &TriParams::default());
    let m = &r.mesh;
    let mut keys: Vec<(u32, u32)> = m.constraints.iter().map(|c| (c.a, c.b)).collect();
    let sorted = keys.clone();
    keys.sort();
    assert_eq!(keys, sorted, "constraints sorted by (a, b)");
    for c in &m.constraints {
        assert!(c.a < c.b);
    }
    for (f, ring) in rings(&t) {
        let n = ring.len() - 1;
        for k in 0..n {
            let (p, q) = (ring[k], ring[k + 1]);
            let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
            let len = (dx * dx + dy * dy).sqrt();
            let mut covered = 0.0;
            for c in &m.constraints {
                let (va, vb) = (m.vertices[c.a as usize], m.vertices[c.b as usize]);
                let on = |v: [f64; 3]| {
                    let d = ((v[0] - p[0]) * dy - (v[1] - p[1]) * dx).abs() / len;
                    let t = ((v[0] - p[0]) * dx + (v[1] - p[1]) * dy) / (len * len);
                    d < 1e-6 && (-1e-9..=1.0 + 1e-9).contains(&t)
                };
                if !(on(va) && on(vb)) {
                    continue;
                }
                let along = ((vb[0] - va[0]) * dx + (vb[1] - va[1]) * dy) / len;
                // Edge a→b runs along the segment if `along > 0`.
                for b in c.boundaries.iter().filter(|b| b.feature == f) {
                    assert_eq!(b.forward, along > 0.0, "feature {f} segment {k}: wrong direction");
                }
                if c.boundaries.iter().any(|b| b.feature == f && b.forward == (along > 0.0)) {
                    covered += along.abs();
                }
            }
            assert!((covered - len).abs() < 1e-6, "feature {f} segment {k}: covered {covered} of {len}");
        }
    }
}

#[test]
fn coincident_boundaries_carry_both_features() {
    let t = busy(|_, _| 1.0);
    let m = run(&t, &TriParams::default()).mesh;
    // A (0) and F (5) are identical: every edge with one has the other, same direction.
    let mut n = 0;
    for c in &m.constraints {
        let a: Vec<bool> = c.boundaries.iter().filter(|b| b.feature == 0).map(|b| b.forward).collect();
        let f: Vec<bool> = c.boundaries.iter().filter(|b| b.feature == 5).map(|b| b.forward).collect();
        assert_eq!(a, f);
        n += a.len();
    }
    assert!(n >= 4);
    // A's east side (x = 50, 10..30) is C's west side, in the opposite direction.
    let shared = m.constraints.iter().filter(|c| {
        let has = |f: u32| c.boundaries.iter().any(|b| b.feature == f);
        has(0) && has(2)
    });
    let mut len = 0.0;
    for c in shared {
        let (va, vb) = (m.vertices[c.a as usize], m.vertices[c.b as usize]);
        assert!((va[0] - 50.0).abs() < 1e-9 && (vb[0] - 50.0).abs() < 1e-9);
        let fa = c.boundaries.iter().find(|b| b.feature == 0).unwrap().forward;
        let fc = c.boundaries.iter().find(|b| b.feature == 2).unwrap().forward;
        assert_ne!(fa, fc);
        len += (vb[1] - va[1]).abs();
    }
    assert!((len - 20.0).abs() < 1e-6, "shared length {len}");
    // D's south-west corner side along x = 0 carries the region outline too.
    assert!(m.constraints.iter().any(|c| {
        let has = |f: u32| c.boundaries.iter().any(|b| b.feature == f);
        has(3) && has(REGION)
    }));
}

#[test]
fn error_bound_holds_on_a_bumpy_grid_and_beats_a_regular_grid() {
    let g = grid(120, 100, 1.0, [-2.0, -2.0], |x, y| bumpy(x, y, 0.2));
    let t = terrain(rect(0.0, 0.0, 110.0, 90.0), g, &[], vec![]);
    let p = TriParams { max_error_mm: 0.05, max_edge_mm: None };
    let r = run(&t, &p);
    let s = &r.summary;
    assert!(s.max_error_mm <= 0.05 + 1e-9, "{s:?}");
    assert!(s.rms_error_mm > 0.0 && s.rms_error_mm < s.max_error_mm);
    assert_eq!(s.dem_samples_in_region, 111 * 91);
    // Independent check: every sample against the triangle containing it.
    let m = &r.mesh;
    let mut worst: f64 = 0.0;
    for tri in &m.triangles {
        let [a, b, c] = tri.map(|k| m.vertices[k as usize]);
        let d = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        let (x0, x1) = (a[0].min(b[0]).min(c[0]), a[0].max(b[0]).max(c[0]));
        let (y0, y1) = (a[1].min(b[1]).min(c[1]), a[1].max(b[1]).max(c[1]));
        for j in (y0 + 2.0).ceil() as usize..=(y1 + 2.0).floor() as usize {
            for i in (x0 + 2.0).ceil() as usize..=(x1 + 2.0).floor() as usize {
                let (x, y) = (i as f64 - 2.0, j as f64 - 2.0);
                let l1 = ((b[0] - x) * (c[1] - y) - (c[0] - x) * (b[1] - y)) / d;
                let l2 = ((c[0] - x) * (a[1] - y) - (a[0] - x) * (c[1] - y)) / d;
                let l3 = 1.0 - l1 - l2;
                if l1 < -1e-12 || l2 < -1e-12 || l3 < -1e-12 {
                    continue;
                }
                let z = l1 * a[2] + l2 * b[2] + l3 * c[2];
                worst = worst.max((z - t.heights.at(i, j)).abs());
            }
        }
    }
    assert!(worst <= 0.05 + 1e-9, "independent max error {worst}");
    assert!(s.triangles < s.regular_grid_triangles_at_same_error, "{s:?}");
    // The edge limit (4 × spacing) holds.
    for tri in &m.triangles {
        for k in 0..3 {
            let (a, b) = (m.vertices[tri[k] as usize], m.vertices[tri[(k + 1) % 3] as usize]);
            assert!(((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt() <= 4.0 * (1.0 + 1e-6));
        }
    }
}

#[test]
fn deterministic() {
    let t = busy(|x, y| bumpy(x, y, 0.3));
    let p = TriParams { max_error_mm: 0.02, max_edge_mm: Some(5.0) };
    assert_eq!(run(&t, &p), run(&t, &p));
}

#[test]
fn invalid_input_is_an_error() {
    let g = grid(10, 10, 1.0, [0.0, 0.0], |_, _| 0.0);
    let t = terrain(rect(1.0, 1.0, 1.0, 5.0), g.clone(), &[], vec![]);
    assert!(matches!(triangulate(&t, &TriParams::default(), &NoProgress), Err(TriError::EmptyRegion)));
    let t = terrain(rect(1.0, 1.0, 5.0, 5.0), g, &[], vec![]);
    let p = TriParams { max_error_mm: 0.0, max_edge_mm: None };
    let e = triangulate(&t, &p, &NoProgress).unwrap_err();
    assert!(e.to_string().contains("max_error_mm"), "{e}");
}

#[test]
fn messy_boundaries_do_not_break_recovery() {
    // Many random crossing polygons with near-duplicate vertices.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut features = Vec::new();
    for _ in 0..40 {
        let (cx, cy, r) = (5.0 + rnd() * 90.0, 5.0 + rnd() * 70.0, 2.0 + rnd() * 20.0);
        let n = 3 + (rnd() * 8.0) as usize;
        let pts: Vec<[f64; 2]> = (0..n)
            .map(|k| {
                let a = k as f64 / n as f64 * std::f64::consts::TAU;
                let rr = r * (0.5 + 0.5 * rnd());
                [(cx + rr * a.cos()).clamp(0.0, 100.0), (cy + rr * a.sin()).clamp(0.0, 80.0)]
            })
            .collect();
        let mut pts2 = pts.clone();
        pts2.insert(1, [pts[0][0] + 1e-9, pts[0][1]]); // a near-duplicate vertex
        features.push((0u16, mp(poly(&pts2, &[]))));
    }
    let g = grid(60, 50, 2.0, [-5.0, -5.0], |x, y| bumpy(x, y, 0.1));
    let t = terrain(rect(0.0, 0.0, 100.0, 80.0), g, &["x"], features);
    let r = run(&t, &TriParams::default());
    assert_eq!(r.summary.unrecovered_segments, 0);
    let total: f64 = r.mesh.triangles.iter().map(|t| area2(&r.mesh, t) / 2.0).sum();
    assert!((total - 8000.0).abs() < 8000.0 * 1e-6);
}
