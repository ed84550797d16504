//! The skeletons of shapes whose roofs are known.

mod common;

use common::{has_node, inner, regular, ring_vertices, run, star};
use landscaper_skeleton::{skeleton, Options, SkeletonError};

#[test]
fn rectangle_has_a_ridge_at_half_the_width() {
    let s = run(&[[0.0, 0.0], [10.0, 0.0], [10.0, 4.0], [0.0, 4.0]], &[]);
    assert_eq!(inner(&s).len(), 2, "{:?}", inner(&s));
    assert!(has_node(&s, [2.0, 2.0], 2.0, 1e-9));
    assert!(has_node(&s, [8.0, 2.0], 2.0, 1e-9));
    assert_eq!(s.faces[0].nodes.len(), 4);
    assert_eq!(s.faces[1].nodes.len(), 3);
}

#[test]
fn square_has_one_inner_node() {
    let s = run(&[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]], &[]);
    assert_eq!(inner(&s), vec![[1.0, 1.0, 1.0]]);
    assert!(s.faces.iter().all(|f| f.nodes.len() == 3));
}

#[test]
fn regular_polygons_meet_at_the_centre() {
    for n in 3..=64 {
        let r = 5.0;
        let s = run(&regular(n, r, [100.0, -50.0], 0.3), &[]);
        let apothem = r * (std::f64::consts::PI / n as f64).cos();
        assert_eq!(inner(&s).len(), 1, "n = {n}: {:?}", inner(&s));
        assert!(has_node(&s, [100.0, -50.0], apothem, 1e-9), "n = {n}: {:?}", inner(&s));
    }
}

#[test]
fn star_of_1000_vertices() {
    let outer = star(1000, 50.0, 100.0, 7);
    let t = std::time::Instant::now();
    let s = run(&outer, &[]);
    println!("1000-vertex star: {} nodes in {:?}", s.nodes.len(), t.elapsed());
    assert_eq!(ring_vertices(&s), 1000);
}

#[test]
fn bow_tie_is_not_simple() {
    let e = skeleton(&[[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]], &[], &Options::default());
    assert_eq!(e, Err(SkeletonError::NotSimple));
}

#[test]
fn l_shape() {
    // Two 2-wide arms: the ridges run down their middles and meet at the
    // corner square's centre; the reflex vertex's arc ends there too.
    let s = run(&[[0.0, 0.0], [6.0, 0.0], [6.0, 2.0], [2.0, 2.0], [2.0, 6.0], [0.0, 6.0]], &[]);
    assert!(has_node(&s, [1.0, 1.0], 1.0, 1e-9), "{:?}", inner(&s));
    assert!(has_node(&s, [5.0, 1.0], 1.0, 1e-9), "{:?}", inner(&s));
    assert!(has_node(&s, [1.0, 5.0], 1.0, 1e-9), "{:?}", inner(&s));
    assert_eq!(inner(&s).len(), 3, "{:?}", inner(&s));
}

#[test]
fn t_shape() {
    // A 10 x 2 bar with a 2 x 4 stem below its middle.
    let outer = [[0.0, 4.0], [4.0, 4.0], [4.0, 0.0], [6.0, 0.0], [6.0, 4.0], [10.0, 4.0], [10.0, 6.0], [0.0, 6.0]];
    let s = run(&outer, &[]);
    for p in [[1.0, 5.0], [9.0, 5.0], [5.0, 1.0], [5.0, 5.0]] {
        assert!(has_node(&s, p, 1.0, 1e-9), "{p:?}: {:?}", inner(&s));
    }
    assert!(inner(&s).iter().all(|n| (n[2] - 1.0).abs() < 1e-9));
}

#[test]
fn u_shape() {
    let outer = [[0.0, 0.0], [8.0, 0.0], [8.0, 6.0], [6.0, 6.0], [6.0, 2.0], [2.0, 2.0], [2.0, 6.0], [0.0, 6.0]];
    let s = run(&outer, &[]);
    for p in [[1.0, 1.0], [7.0, 1.0], [1.0, 5.0], [7.0, 5.0]] {
        assert!(has_node(&s, p, 1.0, 1e-9), "{p:?}: {:?}", inner(&s));
    }
    assert_eq!(inner(&s).len(), 4, "{:?}", inner(&s));
}

#[test]
fn courtyard() {
    // A 10 x 10 square with a 6 x 6 hole: a ring 2 wide, ridge at t = 1.
    let outer = [[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
    let hole = vec![[2.0, 2.0], [8.0, 2.0], [8.0, 8.0], [2.0, 8.0]];
    let s = run(&outer, &[hole]);
    assert_eq!(s.faces.len(), 8);
    assert!(inner(&s).iter().all(|n| (n[2] - 1.0).abs() < 1e-9), "{:?}", inner(&s));
    for p in [[1.0, 1.0], [9.0, 1.0], [9.0, 9.0], [1.0, 9.0]] {
        assert!(has_node(&s, p, 1.0, 1e-9), "{p:?}: {:?}", inner(&s));
    }
    assert!((common::area(&s) - 64.0).abs() < 1e-9);
}

#[test]
fn off_centre_hole() {
    let outer = regular(12, 20.0, [0.0, 0.0], 0.1);
    let hole: Vec<[f64; 2]> = regular(5, 3.0, [6.0, 2.0], 0.4).into_iter().rev().collect();
    let s = run(&outer, std::slice::from_ref(&hole));
    assert_eq!(s.faces.len(), 17);
    // The hole's ring keeps its vertices, clockwise.
    assert_eq!(s.rings[1].len(), 5);
    // Given counter-clockwise, the hole is turned round.
    let ccw: Vec<[f64; 2]> = hole.into_iter().rev().collect();
    assert_eq!(run(&outer, &[ccw]).rings[1], s.rings[1]);
}

#[test]
fn skew_quadrilaterals() {
    let quads = [
        vec![[0.0, 0.0], [10.0, 0.0], [8.0, 5.0], [1.0, 4.0]],
        vec![[0.0, 0.0], [10.0, 1.0], [11.0, 6.0], [-2.0, 3.0]],
        vec![[0.0, 0.0], [20.0, 0.3], [20.2, 5.1], [0.1, 5.0]],
        vec![[0.0, 0.0], [5.0, -1.0], [6.0, 7.0], [2.0, 3.0]],
    ];
    for q in quads {
        let s = run(&q, &[]);
        assert!(!inner(&s).is_empty() && inner(&s).len() <= 2, "{q:?}: {:?}", inner(&s));
    }
}

#[test]
fn comb_with_many_reflex_vertices() {
    // A 2-high spine with 20 teeth 1 wide, 5 long and 1 apart.
    let mut outer = vec![[0.0, 0.0], [40.0, 0.0], [40.0, 2.0]];
    for k in (0..20).rev() {
        let x = 2.0 * k as f64;
        outer.extend([[x + 1.0, 2.0], [x + 1.0, 7.0], [x, 7.0], [x, 2.0]]);
    }
    outer.dedup();
    outer.pop(); // [0, 2] is kept, the tooth's corner.
    outer.push([0.0, 2.0]);
    let s = run(&outer, &[]);
    // Each tooth's ridge ends half its width from its tip.
    for k in 0..20 {
        let x = 2.0 * k as f64 + 0.5;
        assert!(has_node(&s, [x, 6.5], 0.5, 1e-9), "tooth {k}: {:?}", inner(&s));
    }
}

#[test]
fn near_collinear_vertices_on_long_sides() {
    for &off in &[1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4] {
        let size = 20.0;
        let mut outer = vec![[0.0, 0.0]];
        for k in 1..10 {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            outer.push([2.0 * k as f64, sign * off * size]);
        }
        outer.extend([[20.0, 0.0], [20.0, 6.0]]);
        for k in (1..10).rev() {
            outer.push([2.0 * k as f64, 6.0 + off * size * (k % 3) as f64]);
        }
        outer.push([0.0, 6.0]);
        let s = run(&outer, &[]);
        // Near a rectangle 20 x 6: the ridge at height ~3 from x ~3 to ~17.
        let top = inner(&s).iter().map(|n| n[2]).fold(0.0, f64::max);
        assert!((top - 3.0).abs() < 10.0 * off * size + 1e-9, "offset {off}: top {top}");
        assert!(has_node(&s, [3.0, 3.0], 3.0, 100.0 * off * size + 1e-9), "offset {off}: {:?}", inner(&s));
    }
}

#[test]
fn repeated_vertices_and_closing_vertex() {
    let outer = [[0.0, 0.0], [0.0, 0.0], [10.0, 0.0], [10.0, 4.0], [10.0, 4.0], [0.0, 4.0], [0.0, 0.0]];
    let s = run(&outer, &[]);
    assert_eq!(s.rings[0].len(), 4);
    assert_eq!(inner(&s).len(), 2);
    assert!(has_node(&s, [8.0, 2.0], 2.0, 1e-9));
    // Clockwise input is turned round.
    let cw: Vec<[f64; 2]> = outer.iter().rev().copied().collect();
    assert_eq!(run(&cw, &[]).rings[0].len(), 4);
}

#[test]
fn collinear_vertices_are_cleaned() {
    let s = run(&[[0.0, 0.0], [5.0, 0.0], [10.0, 0.0], [10.0, 4.0], [0.0, 4.0], [0.0, 2.0]], &[]);
    assert_eq!(s.rings[0].len(), 4);
}

#[test]
fn errors() {
    let o = Options::default();
    assert_eq!(skeleton(&[[0.0, 0.0], [1.0, 0.0]], &[], &o), Err(SkeletonError::TooFewVertices));
    assert_eq!(skeleton(&[], &[], &o), Err(SkeletonError::TooFewVertices));
    assert_eq!(skeleton(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], &[], &o), Err(SkeletonError::TooFewVertices));
    assert_eq!(skeleton(&[[1.0, 1.0]; 5], &[], &o), Err(SkeletonError::TooFewVertices));
    let nan = skeleton(&[[0.0, 0.0], [f64::NAN, 0.0], [1.0, 1.0]], &[], &o);
    assert!(matches!(nan, Err(SkeletonError::Invalid(_))));
    let sq = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
    // A hole outside, one crossing the outer ring, and two crossing holes.
    let outside = vec![[5.0, 5.0], [6.0, 5.0], [6.0, 6.0]];
    assert_eq!(skeleton(&sq, &[outside], &o), Err(SkeletonError::NotSimple));
    let crossing = vec![[3.0, 1.0], [5.0, 1.0], [5.0, 2.0]];
    assert_eq!(skeleton(&sq, &[crossing], &o), Err(SkeletonError::NotSimple));
    let (h1, h2) = (vec![[1.0, 1.0], [3.0, 1.0], [3.0, 2.0]], vec![[2.0, 0.5], [2.5, 3.0], [1.5, 3.0]]);
    assert_eq!(skeleton(&sq, &[h1, h2], &o), Err(SkeletonError::NotSimple));
    // A vertex touching another edge.
    let touch = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [2.0, 0.0], [0.0, 4.0]];
    assert_eq!(skeleton(&touch, &[], &o), Err(SkeletonError::NotSimple));
    // Too small a cap.
    let capped = skeleton(&star(100, 5.0, 10.0, 3), &[], &Options { max_events: 10, ..o });
    assert_eq!(capped, Err(SkeletonError::EventCap(10)));
}

#[test]
fn deterministic_and_serialisable() {
    let outer = star(200, 5.0, 10.0, 11);
    let a = run(&outer, &[]);
    let b = run(&outer, &[]);
    let (ja, jb) = (serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap());
    assert_eq!(ja, jb);
    // JSON keeps the structure exactly and the numbers to their last bits or so.
    let back: landscaper_skeleton::Skeleton = serde_json::from_str(&ja).unwrap();
    assert_eq!(back.faces, a.faces);
    assert_eq!(back.nodes.len(), a.nodes.len());
    for (x, y) in back.nodes.iter().zip(&a.nodes) {
        assert!((x.p[0] - y.p[0]).abs() < 1e-12 && (x.p[1] - y.p[1]).abs() < 1e-12 && (x.t - y.t).abs() < 1e-12);
    }
    back.validate().unwrap();
}

#[test]
fn face_points_are_the_roof() {
    let s = run(&[[0.0, 0.0], [10.0, 0.0], [10.0, 4.0], [0.0, 4.0]], &[]);
    let pts: Vec<[f64; 3]> = s.face_points(0).collect();
    assert_eq!(pts.len(), 4);
    assert_eq!(&pts[..2], &[[0.0, 0.0, 0.0], [10.0, 0.0, 0.0]]);
    assert!(pts[2..].iter().all(|p| (p[2] - 2.0).abs() < 1e-9 && (p[1] - 2.0).abs() < 1e-9));
    assert_eq!(s.face_points(99).count(), 0);
}

#[test]
fn broken_skeletons_do_not_validate() {
    let s = run(&[[0.0, 0.0], [10.0, 0.0], [10.0, 4.0], [0.0, 4.0]], &[]);
    let mut t = s.clone();
    t.nodes[4].t += 0.1;
    assert!(t.validate().is_err());
    let mut f = s.clone();
    f.faces[1].nodes.pop();
    assert!(f.validate().is_err());
    let mut g = s.clone();
    g.faces[0].nodes.push(99);
    assert!(g.validate().is_err());
    let mut h = s;
    h.faces.pop();
    assert!(h.validate().is_err());
}

#[test]
fn convex_polygons_match_the_half_plane_roof() {
    // In a convex polygon the roof height is the least distance to an edge
    // line: every inner node must be at that height and no higher.
    let mut rng = common::Prng(31);
    for k in 0..200 {
        let n = 3 + k % 20;
        let mut angles: Vec<f64> = (0..n).map(|_| rng.next() * std::f64::consts::TAU).collect();
        angles.sort_by(f64::total_cmp);
        let (rx, ry) = (1.0 + 9.0 * rng.next(), 1.0 + 9.0 * rng.next());
        let outer: Vec<[f64; 2]> = angles.iter().map(|a| [rx * a.cos(), ry * a.sin()]).collect();
        let s = run(&outer, &[]);
        let ring = &s.rings[0];
        let m = ring.len();
        for node in inner(&s) {
            let least = (0..m)
                .map(|i| {
                    let (a, b) = (ring[i], ring[(i + 1) % m]);
                    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                    (dx * (node[1] - a[1]) - dy * (node[0] - a[0])) / dx.hypot(dy)
                })
                .fold(f64::INFINITY, f64::min);
            assert!((least - node[2]).abs() < 1e-9 * rx.max(ry), "polygon {k}: node {node:?}, least distance {least}");
        }
    }
}

#[test]
fn vertex_events_and_slivers() {
    // A plus sign: four reflex vertices meet the arms' ridges at the centre.
    let plus = [
        [1.0, 0.0],
        [2.0, 0.0],
        [2.0, 1.0],
        [3.0, 1.0],
        [3.0, 2.0],
        [2.0, 2.0],
        [2.0, 3.0],
        [1.0, 3.0],
        [1.0, 2.0],
        [0.0, 2.0],
        [0.0, 1.0],
        [1.0, 1.0],
    ];
    let s = run(&plus, &[]);
    assert!(has_node(&s, [1.5, 1.5], 0.5, 1e-9), "{:?}", inner(&s));
    // An H: two bars joined by a corridor as wide as they are.
    let h = [
        [0.0, 0.0],
        [1.0, 0.0],
        [1.0, 1.0],
        [2.0, 1.0],
        [2.0, 0.0],
        [3.0, 0.0],
        [3.0, 3.0],
        [2.0, 3.0],
        [2.0, 2.0],
        [1.0, 2.0],
        [1.0, 3.0],
        [0.0, 3.0],
    ];
    let s = run(&h, &[]);
    assert!(inner(&s).iter().all(|n| (n[2] - 0.5).abs() < 1e-9), "{:?}", inner(&s));
    // A sliver 1000 x 0.01, a needle triangle, a tiny edge, and a diamond
    // with a square hole turned against it.
    let s = run(&[[0.0, 0.0], [1000.0, 0.0], [1000.0, 0.01], [0.0, 0.01]], &[]);
    assert_eq!(inner(&s).len(), 2, "{:?}", inner(&s));
    assert!(has_node(&s, [0.005, 0.005], 0.005, 1e-7) && has_node(&s, [999.995, 0.005], 0.005, 1e-7));
    run(&[[0.0, 0.0], [100.0, 0.0], [100.0, 0.001]], &[]);
    run(&[[0.0, 0.0], [10.0, 0.0], [10.0, 1e-6], [10.0 + 1e-6, 5.0], [0.0, 5.0]], &[]);
    let diamond = [[0.0, -10.0], [10.0, 0.0], [0.0, 10.0], [-10.0, 0.0]];
    let s = run(&diamond, &[vec![[-2.0, -2.0], [2.0, -2.0], [2.0, 2.0], [-2.0, 2.0]]]);
    assert_eq!(s.faces.len(), 8);
}
