//! Random nested and overlapping polygons: each triangle's containing set from
//! region growing equals a point-in-polygon test of its centroid.

use geo::{Area, Contains};
use geo_types::{MultiPolygon, Point};
use landscaper_mark::Adjacency;
use landscaper_mark::{mark, winding_numbers, MarkParams};
use landscaper_model::NoProgress;
use landscaper_triangulate::synthetic::{bumpy, grid, poly, rect, terrain};
use landscaper_triangulate::{triangulate, TriParams};

struct Rng(u64);
impl Rng {
    fn f(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn star(r: &mut Rng, c: [f64; 2], r0: f64, r1: f64, n: usize, lattice: bool) -> Vec<[f64; 2]> {
    (0..n)
        .map(|k| {
            let a = (k as f64 + 0.3 * r.f()) / n as f64 * std::f64::consts::TAU;
            let rr = r0 + (r1 - r0) * r.f();
            let p = [(c[0] + rr * a.cos()).clamp(0.0, 100.0), (c[1] + rr * a.sin()).clamp(0.0, 100.0)];
            if lattice {
                p.map(|x| (x / 5.0).round() * 5.0)
            } else {
                p
            }
        })
        .collect()
}

#[test]
fn containing_sets_match_point_in_polygon() {
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut checked = 0;
    for case in 0..50 {
        let mut features: Vec<(u16, MultiPolygon<f64>)> = Vec::new();
        for _ in 0..20 {
            let class = (rng.f() * 4.0) as u16;
            if !features.is_empty() && rng.f() < 0.15 {
                // The same geometry again, in another class.
                let k = (rng.f() * features.len() as f64) as usize;
                let g = features[k].1.clone();
                features.push(((features[k].0 + 1) % 4, g));
                continue;
            }
            if rng.f() < 0.2 {
                // Axis-aligned boxes on a 10 mm lattice: shared and collinear boundaries.
                let (x, y) = ((rng.f() * 8.0).floor() * 10.0, (rng.f() * 8.0).floor() * 10.0);
                let (w, h) = (10.0 + (rng.f() * 3.0).floor() * 10.0, 10.0 + (rng.f() * 3.0).floor() * 10.0);
                features.push((class, MultiPolygon(vec![rect(x, y, (x + w).min(100.0), (y + h).min(100.0))])));
                continue;
            }
            let c = [10.0 + rng.f() * 80.0, 10.0 + rng.f() * 80.0];
            let n = 3 + (rng.f() * 9.0) as usize;
            let lattice = rng.f() < 0.3;
            let outer = star(&mut rng, c, 12.0, 30.0, n, lattice);
            let hole = if rng.f() < 0.4 && !lattice {
                let hn = 3 + (rng.f() * 4.0) as usize;
                let mut h = star(&mut rng, c, 2.0, 5.0, hn, false);
                h.reverse();
                Some(h)
            } else {
                None
            };
            let holes: Vec<&[[f64; 2]]> = hole.iter().map(|h| h.as_slice()).collect();
            let p = poly(&outer, &holes);
            if p.unsigned_area() > 1.0 {
                features.push((class, MultiPolygon(vec![p])));
            }
        }
        let g = grid(28, 28, 4.0, [-4.0, -4.0], |x, y| bumpy(x, y, 0.1));
        let t = terrain(rect(0.0, 0.0, 100.0, 100.0), g, &["a", "b", "c", "d"], features);
        let tri = triangulate(&t, &TriParams::default(), &NoProgress).unwrap();
        assert_eq!(tri.summary.unrecovered_segments, 0, "case {case}");
        assert_eq!(tri.summary.failed_constraints, 0, "case {case}");
        assert!(tri.summary.max_boundary_deviation_mm < 1e-6, "case {case}: {:?}", tri.summary);
        assert!(tri.summary.max_error_mm <= 0.05 + 1e-9, "case {case}: {:?}", tri.summary);
        let mesh = &tri.mesh;
        let adj = Adjacency::new(mesh).unwrap();
        let w = winding_numbers(mesh, &adj);
        assert_eq!(w.inconsistent, 0, "case {case}");
        let m = mark(&t, &tri, &MarkParams::default(), &NoProgress).unwrap();
        let (mut mismatches, mut slivers, mut sliver_area) = (0, 0, 0.0);
        for (k, tr) in mesh.triangles.iter().enumerate() {
            let v = tr.map(|i| mesh.vertices[i as usize]);
            let c = Point::new((v[0][0] + v[1][0] + v[2][0]) / 3.0, (v[0][1] + v[1][1] + v[2][1]) / 3.0);
            let ar = ((v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[2][0] - v[0][0]) * (v[1][1] - v[0][1])) / 2.0;
            if ar < 1e-9 {
                // A sliver along a boundary (spade's split points are rounded):
                // its centroid is on the boundary within rounding, so a
                // point-in-polygon test cannot decide it.
                slivers += 1;
                sliver_area += ar;
                continue;
            }
            let expect: Vec<u32> =
                (0..t.features.len() as u32).filter(|&f| t.features[f as usize].area.contains(&c)).collect();
            let got: Vec<u32> = w.states[w.of[k] as usize].iter().map(|x| x.0).collect();
            if got != expect {
                mismatches += 1;
                eprintln!("case {case} triangle {k} at {c:?} area {ar:.3e}: got {got:?}, expected {expect:?}");
                continue;
            }
            // f_t is one of them, and the one with the smallest polygon area
            // unless two areas are within 1 %.
            if let Some(&s) = expect.iter().min_by(|&&a, &&b| {
                t.features[a as usize].area.unsigned_area().total_cmp(&t.features[b as usize].area.unsigned_area())
            }) {
                let a = |f: u32| t.features[f as usize].area.unsigned_area();
                assert!(expect.contains(&m.smallest[k]));
                assert!(m.smallest[k] == s || (a(m.smallest[k]) - a(s)).abs() < 0.01 * a(s));
                assert!(expect.contains(&m.visible[k]));
            } else {
                assert_eq!(m.smallest[k], u32::MAX);
                assert_eq!(m.visible[k], u32::MAX);
            }
            checked += 1;
        }
        eprintln!(
            "case {case}: {mismatches} mismatches, {slivers} slivers ({sliver_area:.1e} mm²) of {}",
            mesh.triangles.len()
        );
        assert!(sliver_area < 1e-6);
        assert_eq!(mismatches, 0, "case {case}");
        // The tree: a parent's submesh contains the child's.
        for (f, p) in m.parent.iter().enumerate() {
            if let Some(p) = p {
                for (k, s) in w.of.iter().enumerate() {
                    let set = &w.states[*s as usize];
                    if set.iter().any(|x| x.0 == f as u32) {
                        assert!(
                            set.iter().any(|x| x.0 == *p),
                            "case {case}: triangle {k} in {f} but not in its parent {p}"
                        );
                    }
                }
            }
        }
    }
    assert!(checked > 50_000, "{checked}");
}
