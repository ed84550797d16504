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
    // The gable ends: vertices on the end walls near the ridge stand at the ridge's height.
    let gable = q.solid.vertices.iter().filter(|v| v[0] < 45.3 && (v[1] - 25.0).abs() < 0.01).count();
    assert!(gable >= 2, "the ridge reaches the end wall");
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
