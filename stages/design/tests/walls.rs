//! The base keeps a minimum wall between neighbouring beds: where two beds
//! would leave less than `min_bed_wall_mm` of base between them at the
//! terrain, they merge into one.

mod common;

use common::world::{params, stages};
use geo_types::MultiPolygon;
use landscaper_design::{check, design, Designed, Surface, TinSurface};
use landscaper_model::config::Bed;
use landscaper_model::{NoProgress, Terrain};
use landscaper_segment::SegmentOutput;
use landscaper_triangulate::synthetic::{bumpy, grid, rect, terrain};
use landscaper_triangulate::Triangulated;

/// A lake (indent 1 mm) with two woods to its east: one 1.0 mm away, one
/// 2.0 mm away. With a 0.4 mm offset the beds reach 0.2 mm beyond each, so
/// the walls left between them are 0.6 and 1.6 mm.
fn walls_world() -> (Terrain, Triangulated, SegmentOutput) {
    let g = grid(30, 30, 4.0, [-8.0, -8.0], |x, y| bumpy(x, y, 0.05) + 2.0);
    let mp = |p| MultiPolygon(vec![p]);
    let t = terrain(
        rect(0.0, 0.0, 100.0, 100.0),
        g,
        &["water", "buildings", "forest"],
        vec![
            (0, mp(rect(20.0, 20.0, 40.0, 80.0))),
            (2, mp(rect(41.0, 20.0, 60.0, 50.0))),
            (2, mp(rect(42.0, 55.0, 60.0, 80.0))),
        ],
    );
    stages(t, Bed::Rectangle([200.0, 250.0]))
}

/// The upward faces of the base pieces, as triangles of points.
fn base_tops(d: &Designed) -> Vec<[[f64; 3]; 3]> {
    let mut out = Vec::new();
    for piece in d.pieces.iter().filter(|x| x.layer == "base") {
        for t in &piece.solid.triangles {
            let v = t.map(|i| piece.solid.vertices[i as usize]);
            let area2 = (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[2][0] - v[0][0]) * (v[1][1] - v[0][1]);
            if area2 > 1e-12 && v.iter().any(|p| p[2] > 0.0) {
                out.push(v);
            }
        }
    }
    out
}

/// The height of the highest of `tops` over `q`.
fn top_at(tops: &[[[f64; 3]; 3]], q: [f64; 2]) -> Option<f64> {
    let mut best: Option<f64> = None;
    for v in tops {
        let area2 = (v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[2][0] - v[0][0]) * (v[1][1] - v[0][1]);
        let w = |a: [f64; 3], b: [f64; 3]| ((b[0] - a[0]) * (q[1] - a[1]) - (q[0] - a[0]) * (b[1] - a[1])) / area2;
        let (l0, l1, l2) = (w(v[1], v[2]), w(v[2], v[0]), w(v[0], v[1]));
        if l0 >= -1e-12 && l1 >= -1e-12 && l2 >= -1e-12 {
            let z = l0 * v[0][2] + l1 * v[1][2] + l2 * v[2][2];
            best = Some(best.map_or(z, |b: f64| b.max(z)));
        }
    }
    best
}

/// The widths (mm) of the runs of base top at the terrain along the line
/// `y` from `x0` to `x1` that have a bed on both sides.
fn walls_along(d: &Designed, tin: &TinSurface, y: f64, x0: f64, x1: f64) -> Vec<f64> {
    let tops = base_tops(d);
    let step = 0.01;
    let (mut walls, mut run, mut after_bed) = (Vec::new(), 0.0, false);
    let n = ((x1 - x0) / step) as usize;
    for i in 0..=n {
        let x = x0 + i as f64 * step;
        match top_at(&tops, [x, y]) {
            Some(z) if (z - tin.height(x, y)).abs() < 1e-4 => run += step,
            Some(_) => {
                if after_bed && run > 0.0 {
                    walls.push(run);
                }
                (run, after_bed) = (0.0, true);
            }
            None => (run, after_bed) = (0.0, false),
        }
    }
    walls
}

#[test]
fn walls_thinner_than_the_minimum_merge_the_beds() {
    let (t, tri, seg) = walls_world();
    let tin = TinSurface::new(&tri.mesh);
    let p = params(0.4);
    let d = design(&t, &tri, &seg, &p, &NoProgress).unwrap();
    for piece in &d.pieces {
        let r = check(&piece.solid);
        if let Err(e) = r.is_printable([1000.0; 3]) {
            panic!("{}: {e}\n{r:?}", piece.code);
        }
    }
    // Across the 1.0 mm gap: no wall at all, the base is at the lake's floor.
    for y in [25.0, 35.0, 45.0] {
        let walls = walls_along(&d, &tin, y, 35.0, 45.0);
        assert!(walls.is_empty(), "y = {y}: walls {walls:?} between the lake and the near wood");
        let z = top_at(&base_tops(&d), [40.5, y]).unwrap();
        assert!((z - (tin.height(40.5, y) - 1.0)).abs() < 1e-4, "y = {y}: {z} in the merged gap");
    }
    // Across the 2.0 mm gap: one wall of 2.0 - 0.4 = 1.6 mm.
    for y in [60.0, 70.0] {
        let walls = walls_along(&d, &tin, y, 35.0, 45.0);
        assert_eq!(walls.len(), 1, "y = {y}: walls {walls:?}");
        assert!((walls[0] - 1.6).abs() < 0.03, "y = {y}: wall {} mm", walls[0]);
        println!("y = {y}: the wall across the 2.0 mm gap is {:.2} mm", walls[0]);
    }
    // Without a minimum the 0.6 mm wall stays.
    let p0 = landscaper_design::DesignParams { min_bed_wall_mm: 0.0, ..p };
    let d0 = design(&t, &tri, &seg, &p0, &NoProgress).unwrap();
    let walls = walls_along(&d0, &tin, 35.0, 35.0, 45.0);
    assert_eq!(walls.len(), 1, "{walls:?}");
    assert!((walls[0] - 0.6).abs() < 0.03, "wall {} mm", walls[0]);
    println!("without a minimum the wall across the 1.0 mm gap is {:.2} mm", walls[0]);
}
