//! Buildings on their roofs' heights: closed solids, the roof over the
//! footprint only, a gable's ridge where the roofs node put it, no wall top
//! under the ground on a slope.

mod common;
use common::assert_printable;
use common::world::{params, sloped_world, world};

use std::collections::BTreeMap;

use geo_types::{LineString, Polygon};
use landscaper_design::{design_with, DesignParams, Extras, RoofStyle, Surface, TinSurface};
use landscaper_model::buildings::{Roof, RoofShape};
use landscaper_model::{NoProgress, SourceRef};

/// The world's building, 45..55 × 20..30 mm, as a gable house with its
/// ridge along x at y = 25, 3 mm walls and a 2 mm rise.
fn gable_house() -> Roof {
    let (x0, x1, y0, y1, ym, h) = (45.0, 55.0, 20.0, 30.0, 25.0, 2.0);
    let outline = Polygon::new(LineString::from(vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1)]), vec![]);
    let triangles = vec![
        [[x0, y0, 0.0], [x1, y0, 0.0], [x1, ym, h]],
        [[x0, y0, 0.0], [x1, ym, h], [x0, ym, h]],
        [[x0, ym, h], [x1, ym, h], [x1, y1, 0.0]],
        [[x0, ym, h], [x1, y1, 0.0], [x0, y1, 0.0]],
    ];
    Roof {
        source: SourceRef { kind: "way".into(), id: 1 },
        outline,
        walls_mm: 3.0,
        shape: RoofShape::Gabled,
        triangles,
    }
}

fn roof_params() -> DesignParams {
    DesignParams { roofs: Some(RoofStyle { layers: vec!["buildings".into()], min_wall_mm: 0.6 }), ..params(0.4) }
}

#[test]
fn a_gable_house_prints_closed_with_its_ridge_inside_its_outline() {
    let (t, tri, seg) = world();
    let roofs = [gable_house()];
    let extras = Extras { crowns: &BTreeMap::new(), roofs: &roofs };
    let d = design_with(&t, &tri, &seg, &extras, &roof_params(), &NoProgress).unwrap();
    let house: Vec<_> = d.pieces.iter().filter(|q| q.layer == "buildings").collect();
    assert_eq!(house.len(), 1);
    assert_eq!(d.summary.buildings_raised, 1);
    let q = house[0];
    assert_printable(&q.solid);
    let tin = TinSurface::new(&tri.mesh);
    // The wall top: the mean ground under the footprint plus the walls.
    let mut mean = 0.0;
    for i in 0..16 {
        for j in 0..16 {
            mean += tin.height(45.0 + (i as f64 + 0.5) * 10.0 / 16.0, 20.0 + (j as f64 + 0.5) * 10.0 / 16.0);
        }
    }
    let eaves = mean / 256.0 + 3.0;
    let top = q.solid.vertices.iter().fold(f64::MIN, |m, v| m.max(v[2]));
    assert!((top - (eaves + 2.0)).abs() < 0.02, "the ridge at {top}, wanted {}", eaves + 2.0);
    for v in &q.solid.vertices {
        assert!(v[0] > 45.0 && v[0] < 55.0 && v[1] > 20.0 && v[1] < 30.0, "{v:?} outside the footprint");
        // Each vertex of the top lies on the roof: eaves + 2 mm × (1 − |y − 25| / 5).
        if v[2] > eaves - 0.5 {
            let want = eaves + 2.0 * (1.0 - (v[1] - 25.0).abs() / 5.0);
            assert!((v[2] - want).abs() < 0.02, "{v:?}: the roof there is at {want}");
        }
    }
    // The bottom is the bed floor exactly: every bottom triangle lies on the
    // terrain less the indent (the terrain's edges are edges of the piece
    // even where they cross the roof's).
    let indent = roof_params().styles.iter().find(|s| s.name == "buildings").unwrap().indent_mm;
    let on_floor = |p: &[f64; 3]| (p[2] - (tin.height(p[0], p[1]) - indent)).abs() < 1e-4;
    let mut bottom = 0;
    for t in &q.solid.triangles {
        let v = t.map(|i| q.solid.vertices[i as usize]);
        if v.iter().all(on_floor) {
            bottom += 1;
            let c = [0, 1, 2].map(|k| (v[0][k] + v[1][k] + v[2][k]) / 3.0);
            assert!(on_floor(&c), "a bottom triangle at {c:?} leaves the floor: a terrain edge is missing");
        }
    }
    assert!(bottom > 10, "{bottom} bottom triangles");
    // The gable ends: vertices on the end walls near the ridge stand at the ridge's height.
    let gable = q.solid.vertices.iter().filter(|v| v[0] < 45.3 && (v[1] - 25.0).abs() < 0.01).count();
    assert!(gable >= 2, "the ridge reaches the end wall");
}

/// Two touching houses of different wall heights in one piece: each roof
/// at its own height up to 0.05 mm from the shared wall.
#[test]
fn touching_houses_keep_their_heights_up_to_the_shared_wall() {
    let (t, tri, seg) = world();
    let (mut west, mut east) = (gable_house(), gable_house());
    let rect =
        |x0: f64, x1: f64| Polygon::new(LineString::from(vec![(x0, 20.0), (x1, 20.0), (x1, 30.0), (x0, 30.0)]), vec![]);
    (west.outline, east.outline) = (rect(45.0, 50.0), rect(50.0, 55.0));
    (west.triangles, east.triangles) = (Vec::new(), Vec::new());
    (west.shape, east.shape) = (RoofShape::Flat, RoofShape::Flat);
    (west.walls_mm, east.walls_mm) = (2.0, 4.0);
    east.source.id = 2;
    let roofs = [west, east];
    let extras = Extras { crowns: &BTreeMap::new(), roofs: &roofs };
    let d = design_with(&t, &tri, &seg, &extras, &roof_params(), &NoProgress).unwrap();
    let q = d.pieces.iter().find(|q| q.layer == "buildings").unwrap();
    assert_printable(&q.solid);
    let top_at = |x0: f64, x1: f64| {
        q.solid.vertices.iter().filter(|v| v[0] > x0 && v[0] < x1).fold(f64::MIN, |m, v| m.max(v[2]))
    };
    let tin = TinSurface::new(&tri.mesh);
    let mean = |x0: f64| {
        let n = 16;
        let s: f64 = (0..n * n)
            .map(|k| {
                tin.height(
                    x0 + ((k % n) as f64 + 0.5) * 5.0 / n as f64,
                    20.0 + ((k / n) as f64 + 0.5) * 10.0 / n as f64,
                )
            })
            .sum();
        s / (n * n) as f64
    };
    let low = q.solid.vertices.iter().filter(|v| v[0] < 49.9).fold(f64::MIN, |m, v| m.max(v[2]));
    let high = top_at(50.0, 56.0);
    assert!((low - mean(45.0) - 2.0).abs() < 0.05, "the west walls at {low}, the ground {}", mean(45.0));
    assert!((high - mean(50.0) - 4.0).abs() < 0.05, "the east walls at {high}, the ground {}", mean(50.0));
    let ramp = q.solid.vertices.iter().filter(|v| v[2] > low + 0.01 && v[0] < 50.0 - 1e-6).map(|v| 50.0 - v[0]);
    assert!(ramp.fold(0.0f64, f64::max) <= 0.05 + 1e-6, "the step is at most 0.05 mm wide");
}

#[test]
fn no_wall_top_is_under_the_ground_on_a_slope() {
    let (t, tri, seg) = sloped_world();
    let mut low = gable_house();
    low.walls_mm = 0.2;
    low.triangles.clear();
    low.shape = RoofShape::Flat;
    let roofs = [low];
    let extras = Extras { crowns: &BTreeMap::new(), roofs: &roofs };
    let d = design_with(&t, &tri, &seg, &extras, &roof_params(), &NoProgress).unwrap();
    let q = d.pieces.iter().find(|q| q.layer == "buildings").unwrap();
    assert_printable(&q.solid);
    let tin = TinSurface::new(&tri.mesh);
    let top = q.solid.vertices.iter().fold(f64::MIN, |m, v| m.max(v[2]));
    let highest_ground = (0..=20).map(|i| tin.height(45.0 + i as f64 * 0.5, 25.0)).fold(f64::MIN, f64::max);
    assert!(
        top >= highest_ground + 0.6 - 1e-6,
        "the flat top {top} is 0.6 mm over the highest ground {highest_ground}"
    );
}
