//! Many random polygons, degenerate ones in particular: every skeleton that
//! comes out validates, and (almost) all come out.

mod common;

use common::{regular, star, Prng};
use landscaper_skeleton::{skeleton, Options};

/// A polygon: outer ring and holes.
type Poly = (Vec<[f64; 2]>, Vec<Vec<[f64; 2]>>);

/// Runs the polygons, returns how many failed (each must fail with an
/// error, and each result validates).
fn count_failures(polys: &[Poly], name: &str) -> usize {
    let mut failed = 0;
    for (outer, holes) in polys {
        match skeleton(outer, holes, &Options::default()) {
            Ok(s) => s.validate().expect("validates"),
            Err(e) => {
                if failed < 5 {
                    println!("{name}: {e} for {outer:?} {holes:?}");
                }
                failed += 1;
            }
        }
    }
    println!("{name}: {failed} of {} failed", polys.len());
    failed
}

/// A histogram: bars of random integer heights on a unit grid, a rectilinear
/// polygon with many simultaneous events.
fn histogram(rng: &mut Prng, bars: usize) -> Vec<[f64; 2]> {
    let mut pts = vec![[0.0, 0.0], [bars as f64, 0.0]];
    for i in (0..bars).rev() {
        let h = 1.0 + (rng.next() * 4.0).floor();
        pts.push([(i + 1) as f64, h]);
        pts.push([i as f64, h]);
    }
    pts
}

#[test]
fn histograms() {
    let mut rng = Prng(5);
    let polys: Vec<_> = (0..300).map(|k| (histogram(&mut rng, 2 + k % 12), vec![])).collect();
    assert_eq!(count_failures(&polys, "histograms"), 0);
}

#[test]
fn random_stars() {
    let polys: Vec<_> = (0..300).map(|k| (star(5 + k % 40, 2.0, 10.0, k as u64 + 1), vec![])).collect();
    assert_eq!(count_failures(&polys, "stars"), 0);
}

#[test]
fn grids_with_holes() {
    // A square with a grid of square holes: all at once in every corridor.
    let mut polys = Vec::new();
    for n in 1..5 {
        for w in [1.0, 2.0, 0.5] {
            let side = n as f64 * (1.0 + w) + w;
            let outer = vec![[0.0, 0.0], [side, 0.0], [side, side], [0.0, side]];
            let mut holes = Vec::new();
            for i in 0..n {
                for j in 0..n {
                    let (x, y) = (w + i as f64 * (1.0 + w), w + j as f64 * (1.0 + w));
                    holes.push(vec![[x, y], [x, y + 1.0], [x + 1.0, y + 1.0], [x + 1.0, y]]);
                }
            }
            polys.push((outer, holes));
        }
    }
    let mut rng = Prng(9);
    for k in 0..100 {
        let outer = regular(8 + k % 9, 20.0, [0.0, 0.0], rng.next());
        let holes = vec![
            regular(3 + k % 5, 3.0, [-6.0, 0.0], rng.next()),
            regular(4 + k % 3, 2.0 + rng.next(), [6.0, 1.0], rng.next()),
        ];
        polys.push((outer, holes));
    }
    assert_eq!(count_failures(&polys, "holes"), 0);
}

#[test]
fn rotated_and_scaled_rectilinear_shapes() {
    let mut rng = Prng(17);
    let mut polys = Vec::new();
    for k in 0..200 {
        let (a, s) = (rng.next() * 6.3, 10f64.powf(rng.next() * 8.0 - 3.0));
        let (c, si) = (a.cos(), a.sin());
        let shape = histogram(&mut rng, 2 + k % 6);
        let off = [rng.next() * 1e6 * s, rng.next() * 1e6 * s];
        let moved = shape.iter().map(|p| [off[0] + s * (c * p[0] - si * p[1]), off[1] + s * (si * p[0] + c * p[1])]);
        polys.push((moved.collect(), vec![]));
    }
    assert_eq!(count_failures(&polys, "rotated"), 0);
}

#[test]
fn random_junk_never_panics() {
    // Random vertices: mostly self-crossing, some not; every answer is an
    // error or a valid skeleton.
    let mut rng = Prng(23);
    let mut ok = 0;
    for k in 0..2000 {
        let n = 3 + k % 9;
        let grid = if k % 2 == 0 { 4.0 } else { 1e6 };
        let outer: Vec<[f64; 2]> = (0..n).map(|_| [(rng.next() * grid).floor(), (rng.next() * grid).floor()]).collect();
        if let Ok(s) = skeleton(&outer, &[], &Options::default()) {
            s.validate().expect("validates");
            ok += 1;
        }
    }
    println!("junk: {ok} of 2000 had a skeleton");
    assert!(ok > 0);
}

#[test]
fn snapped_stars_with_parallel_edges() {
    // Stars snapped to a coarse grid: parallel and collinear edges, equal
    // lengths, simultaneous events everywhere.
    let mut polys = Vec::new();
    for k in 0..300 {
        let s = star(6 + k % 30, 4.0, 12.0, 1000 + k as u64);
        let mut snapped: Vec<[f64; 2]> = s.iter().map(|p| [p[0].round(), p[1].round()]).collect();
        snapped.dedup();
        polys.push((snapped, vec![]));
    }
    let failed = count_failures(&polys, "snapped");
    // Snapping can make a star touch itself (NotSimple); nothing else may fail.
    let not_simple = polys
        .iter()
        .filter(|(o, h)| {
            matches!(
                skeleton(o, h, &Options::default()),
                Err(landscaper_skeleton::SkeletonError::NotSimple | landscaper_skeleton::SkeletonError::TooFewVertices)
            )
        })
        .count();
    assert_eq!(failed, not_simple);
}

#[test]
fn three_lines_through_one_event_point() {
    // A snapped star where a reflex vertex meets two edge lines at one
    // point: once re-split the same vertex back and forth until the cap.
    let outer = vec![
        [8.0, 0.0],
        [11.0, 1.0],
        [4.0, 1.0],
        [10.0, 4.0],
        [10.0, 5.0],
        [5.0, 3.0],
        [6.0, 6.0],
        [5.0, 6.0],
        [3.0, 4.0],
        [6.0, 10.0],
        [1.0, 3.0],
        [2.0, 6.0],
        [1.0, 4.0],
        [0.0, 7.0],
        [-1.0, 10.0],
        [-1.0, 5.0],
        [-3.0, 9.0],
        [-4.0, 7.0],
        [-5.0, 8.0],
        [-2.0, 3.0],
        [-6.0, 6.0],
        [-8.0, 6.0],
        [-10.0, 6.0],
        [-4.0, 2.0],
        [-5.0, 2.0],
        [-3.0, 1.0],
        [-5.0, 0.0],
        [-11.0, -1.0],
        [-10.0, -2.0],
        [-4.0, -1.0],
        [-8.0, -3.0],
        [-8.0, -5.0],
        [-6.0, -5.0],
        [-7.0, -6.0],
        [-4.0, -5.0],
        [-6.0, -9.0],
        [-4.0, -8.0],
        [-3.0, -9.0],
        [-1.0, -5.0],
        [-0.0, -3.0],
        [0.0, -6.0],
        [1.0, -6.0],
        [3.0, -11.0],
        [5.0, -11.0],
        [3.0, -6.0],
        [5.0, -7.0],
        [5.0, -5.0],
        [7.0, -6.0],
        [3.0, -2.0],
        [6.0, -3.0],
        [6.0, -2.0],
        [11.0, -3.0],
        [10.0, -1.0],
    ];
    let s = skeleton(&outer, &[], &Options::default()).expect("a skeleton");
    s.validate().unwrap();
}
