//! Known answers on synthetic terrains.

use geo_types::{MultiPolygon, Polygon};
use landscaper_mark::{ancestors, mark, MarkParams, Marked};
use landscaper_model::{NoProgress, Terrain};
use landscaper_triangulate::synthetic::{bumpy, grid, poly, rect, terrain};
use landscaper_triangulate::{triangulate, TriParams, Triangulated};

const NONE: u32 = u32::MAX;

fn mp(p: Polygon<f64>) -> MultiPolygon<f64> {
    MultiPolygon(vec![p])
}

fn world(classes: &[&str], features: Vec<(u16, MultiPolygon<f64>)>) -> Terrain {
    let g = grid(30, 30, 4.0, [-8.0, -8.0], |x, y| bumpy(x, y, 0.05));
    terrain(rect(0.0, 0.0, 100.0, 100.0), g, classes, features)
}

fn run(t: &Terrain, p: &MarkParams) -> (Triangulated, Marked) {
    let tri = triangulate(t, &TriParams::default(), &NoProgress).unwrap();
    let m = mark(t, &tri, p, &NoProgress).unwrap();
    assert_eq!(m.summary.inconsistent_crossings, 0);
    (tri, m)
}

fn centroid(tri: &Triangulated, k: usize) -> (f64, f64) {
    let v = tri.mesh.triangles[k].map(|i| tri.mesh.vertices[i as usize]);
    ((v[0][0] + v[1][0] + v[2][0]) / 3.0, (v[0][1] + v[1][1] + v[2][1]) / 3.0)
}

fn inr(p: (f64, f64), x0: f64, y0: f64, x1: f64, y1: f64) -> bool {
    p.0 > x0 && p.0 < x1 && p.1 > y0 && p.1 < y1
}

/// Checks `smallest` and `visible` of every triangle against `expect(centroid) -> (smallest, visible)`.
fn check(tri: &Triangulated, m: &Marked, expect: impl Fn((f64, f64)) -> (u32, u32)) {
    assert_eq!(m.smallest.len(), tri.mesh.triangles.len());
    for k in 0..tri.mesh.triangles.len() {
        let c = centroid(tri, k);
        let (s, v) = expect(c);
        assert_eq!(m.smallest[k], s, "smallest of triangle {k} at {c:?}");
        assert_eq!(m.visible[k], v, "visible of triangle {k} at {c:?}");
    }
}

fn loop_area(tri: &Triangulated, lp: &[u32]) -> f64 {
    let n = lp.len();
    (0..n)
        .map(|k| {
            let (a, b) = (tri.mesh.vertices[lp[k] as usize], tri.mesh.vertices[lp[(k + 1) % n] as usize]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        / 2.0
}

fn loop_areas(tri: &Triangulated, m: &Marked, feature: u32) -> Vec<f64> {
    let s = m.submeshes.iter().find(|s| s.feature == feature).expect("submesh");
    let mut a: Vec<f64> = s.boundary.iter().map(|l| (loop_area(tri, l) * 1e6).round() / 1e6).collect();
    a.sort_by(f64::total_cmp);
    a
}

#[test]
fn nested_three_deep() {
    let t = world(
        &["a", "b", "c"],
        vec![
            (0, mp(rect(10.0, 10.0, 90.0, 90.0))),
            (1, mp(rect(20.0, 20.0, 80.0, 80.0))),
            (2, mp(rect(30.0, 30.0, 70.0, 70.0))),
        ],
    );
    let (tri, m) = run(&t, &MarkParams::default());
    let f = |c| {
        let s = if inr(c, 30.0, 30.0, 70.0, 70.0) {
            2
        } else if inr(c, 20.0, 20.0, 80.0, 80.0) {
            1
        } else if inr(c, 10.0, 10.0, 90.0, 90.0) {
            0
        } else {
            NONE
        };
        (s, s)
    };
    check(&tri, &m, f);
    assert_eq!(m.parent, vec![None, Some(0), Some(1)]);
    assert_eq!(ancestors(&m, 2), vec![1, 0]);
    assert_eq!(m.summary.tree_depth, 3);
    assert!(m.empty.is_empty());
    assert_eq!(m.submeshes.iter().map(|s| s.feature).collect::<Vec<_>>(), vec![0, 1, 2, NONE]);
    assert_eq!(loop_areas(&tri, &m, 2), vec![1600.0]);
    assert_eq!(loop_areas(&tri, &m, 1), vec![-1600.0, 3600.0]);
    assert_eq!(loop_areas(&tri, &m, NONE), vec![-6400.0, 10000.0]);
}

#[test]
fn hole_inside_a_hole_and_a_hole_touching_its_outer_ring() {
    let a = poly(
        &[[10.0, 10.0], [90.0, 10.0], [90.0, 90.0], [10.0, 90.0]],
        &[&[[30.0, 30.0], [30.0, 70.0], [70.0, 70.0], [70.0, 30.0]]],
    );
    let b = poly(
        &[[40.0, 40.0], [60.0, 40.0], [60.0, 60.0], [40.0, 60.0]],
        &[&[[45.0, 45.0], [45.0, 55.0], [55.0, 55.0], [55.0, 45.0]]],
    );
    // A hole of C touches C's outer ring at (92, 50).
    let c =
        poly(&[[92.0, 20.0], [98.0, 20.0], [98.0, 80.0], [92.0, 80.0]], &[&[[92.0, 50.0], [96.0, 60.0], [96.0, 40.0]]]);
    let t = world(&["a", "b", "c"], vec![(0, mp(a)), (1, mp(b)), (2, mp(c))]);
    let (tri, m) = run(&t, &MarkParams::default());
    let in_tri = |p: (f64, f64)| {
        // Triangle (92,50), (96,60), (96,40).
        p.0 > 92.0 && p.0 < 96.0 && (p.1 - 50.0).abs() < (p.0 - 92.0) * 2.5
    };
    check(&tri, &m, |p| {
        let s = if inr(p, 45.0, 45.0, 55.0, 55.0) {
            NONE
        } else if inr(p, 40.0, 40.0, 60.0, 60.0) {
            1
        } else if inr(p, 30.0, 30.0, 70.0, 70.0) {
            NONE
        } else if inr(p, 10.0, 10.0, 90.0, 90.0) {
            0
        } else if inr(p, 92.0, 20.0, 98.0, 80.0) && !in_tri(p) {
            2
        } else {
            NONE
        };
        (s, s)
    });
    assert_eq!(m.parent, vec![None, None, None]);
    assert_eq!(loop_areas(&tri, &m, 1), vec![-100.0, 400.0]);
    // The touching hole makes C simply connected: one loop through (92, 50) twice.
    assert_eq!(loop_areas(&tri, &m, 2), vec![320.0]);
}

#[test]
fn shared_boundary_and_touching_the_region_edge() {
    let t = world(
        &["a", "b", "d"],
        vec![
            (0, mp(rect(10.0, 10.0, 50.0, 50.0))),
            (1, mp(rect(50.0, 10.0, 90.0, 50.0))),
            (2, mp(rect(0.0, 60.0, 40.0, 100.0))),
        ],
    );
    let (tri, m) = run(&t, &MarkParams::default());
    check(&tri, &m, |p| {
        let s = if inr(p, 10.0, 10.0, 50.0, 50.0) {
            0
        } else if inr(p, 50.0, 10.0, 90.0, 50.0) {
            1
        } else if inr(p, 0.0, 60.0, 40.0, 100.0) {
            2
        } else {
            NONE
        };
        (s, s)
    });
    assert_eq!(m.parent, vec![None, None, None]);
    assert_eq!(m.summary.overlaps_by_boundary + m.summary.overlaps_by_priority, 0);
    assert_eq!(loop_areas(&tri, &m, 2), vec![1600.0]);
}

/// Forest A, a road R crossing it edge to edge, and a field B overlapping A's east side.
fn crossing() -> Terrain {
    world(
        &["forest", "road", "field"],
        vec![
            (0, mp(rect(10.0, 10.0, 60.0, 60.0))),
            (1, mp(rect(0.0, 30.0, 100.0, 34.0))),
            (2, mp(rect(55.0, 40.0, 100.0, 50.0))),
        ],
    )
}

#[test]
fn crossing_features_without_priorities_longest_boundary_wins() {
    let (tri, m) = run(&crossing(), &MarkParams::default());
    check(&tri, &m, |p| {
        let (a, r, b) =
            (inr(p, 10.0, 10.0, 60.0, 60.0), inr(p, 0.0, 30.0, 100.0, 34.0), inr(p, 55.0, 40.0, 100.0, 50.0));
        match (a, r, b) {
            // R (400 mm²) is smaller than A; R's sides are 2 × 50 along the overlap, A's 2 × 4.
            (true, true, _) => (1, 1),
            // B (450 mm²) is smaller than A; along the overlap B has 5 + 10 + 5, A 10.
            (true, _, true) => (2, 2),
            (true, ..) => (0, 0),
            (_, true, _) => (1, 1),
            (_, _, true) => (2, 2),
            _ => (NONE, NONE),
        }
    });
    assert_eq!(m.parent, vec![None, None, None]);
    assert_eq!(m.summary.overlaps_by_boundary, 2);
    // The road's submesh is split by nothing: one loop of 400 mm².
    assert_eq!(loop_areas(&tri, &m, 1), vec![400.0]);
}

#[test]
fn crossing_features_with_priorities() {
    // Forest first, then field; roads unlisted.
    let p = MarkParams { priorities: vec![0, 2], min_overlap_mm2: 0.5 };
    let (tri, m) = run(&crossing(), &p);
    check(&tri, &m, |p| {
        let (a, r, b) =
            (inr(p, 10.0, 10.0, 60.0, 60.0), inr(p, 0.0, 30.0, 100.0, 34.0), inr(p, 55.0, 40.0, 100.0, 50.0));
        match (a, r, b) {
            (true, true, _) => (1, 0),
            (true, _, true) => (2, 0),
            (true, ..) => (0, 0),
            (_, true, _) => (1, 1),
            (_, _, true) => (2, 2),
            _ => (NONE, NONE),
        }
    });
    assert_eq!(m.summary.overlaps_by_priority, 2);
    // The road is cut in two by the forest: two loops of 40 and 160 mm².
    assert_eq!(loop_areas(&tri, &m, 1), vec![40.0, 160.0]);
}

#[test]
fn tiny_overlaps_are_dropped() {
    // B overlaps A by 0.2 × 1 mm = 0.2 mm².
    let t = world(&["a", "b"], vec![(0, mp(rect(10.0, 10.0, 50.0, 50.0))), (1, mp(rect(49.8, 20.0, 52.0, 21.0)))]);
    let (tri, m) = run(&t, &MarkParams::default());
    assert_eq!(m.summary.tiny_overlaps_dropped, 1);
    check(&tri, &m, |p| {
        if inr(p, 49.8, 20.0, 50.0, 21.0) {
            (1, 0)
        } else if inr(p, 10.0, 10.0, 50.0, 50.0) {
            (0, 0)
        } else if inr(p, 49.8, 20.0, 52.0, 21.0) {
            (1, 1)
        } else {
            (NONE, NONE)
        }
    });
}

#[test]
fn same_polygon_in_two_classes() {
    let t = world(
        &["park", "x", "garden"],
        vec![
            (0, mp(rect(10.0, 10.0, 50.0, 50.0))),
            (2, mp(rect(20.0, 20.0, 30.0, 30.0))),
            (2, mp(rect(10.0, 10.0, 50.0, 50.0))),
        ],
    );
    // No priorities: a tie in boundary length, the lower index wins.
    let (tri, m) = run(&t, &MarkParams::default());
    let f = |w: u32| {
        move |p| {
            if inr(p, 20.0, 20.0, 30.0, 30.0) {
                (1, 1)
            } else if inr(p, 10.0, 10.0, 50.0, 50.0) {
                (0, w)
            } else {
                (NONE, NONE)
            }
        }
    };
    check(&tri, &m, f(0));
    // Identical sets chain by index: 0 under 2; 1 under 0.
    assert_eq!(m.parent, vec![Some(2), Some(0), None]);
    assert_eq!(ancestors(&m, 1), vec![0, 2]);
    let p = MarkParams { priorities: vec![2], min_overlap_mm2: 0.5 };
    let (tri, m) = run(&t, &p);
    check(&tri, &m, f(2));
}

#[test]
fn empty_features_and_errors() {
    // A feature entirely outside the region is clipped away by ingest; here a
    // degenerate one (no area) gets no triangles.
    let t = world(&["a"], vec![(0, mp(rect(10.0, 10.0, 50.0, 50.0))), (0, mp(rect(60.0, 60.0, 60.0, 70.0)))]);
    let (_, m) = run(&t, &MarkParams::default());
    assert_eq!(m.empty, vec![1]);
    assert_eq!(m.parent[1], None);
    let tri = triangulate(&t, &TriParams::default(), &NoProgress).unwrap();
    let e = mark(&t, &tri, &MarkParams { priorities: vec![7], min_overlap_mm2: 0.5 }, &NoProgress).unwrap_err();
    assert!(e.to_string().contains("priority class 7"), "{e}");
    let mut fewer = t.clone();
    fewer.features.truncate(0);
    assert!(mark(&fewer, &tri, &MarkParams::default(), &NoProgress).is_err());
}

#[test]
fn deterministic() {
    let t = crossing();
    let (_, a) = run(&t, &MarkParams::default());
    let (_, b) = run(&t, &MarkParams::default());
    assert_eq!(a, b);
}
