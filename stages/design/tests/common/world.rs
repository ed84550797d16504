//! The synthetic world of the design-stage tests: a terrain with a few
//! features, triangulated, marked and segmented by the real stages.

use geo_types::{MultiPolygon, Polygon};
use landscaper_design::{DesignParams, LayerStyle};
use landscaper_mark::{mark, MarkParams};
use landscaper_model::config::Bed;
use landscaper_model::{NoProgress, Terrain};
use landscaper_segment::{run, SegParams, SegmentOutput};
use landscaper_triangulate::synthetic::{bumpy, grid, poly, rect, terrain};
use landscaper_triangulate::{triangulate, TriParams, Triangulated};

fn mp(p: Polygon<f64>) -> MultiPolygon<f64> {
    MultiPolygon(vec![p])
}

/// A 100 × 100 mm region: water with a building touching it (three levels
/// meet), a forest with a hole reaching the region's edge (steps meet the
/// outer wall) and large enough to be cut, a small field.
pub fn world() -> (Terrain, Triangulated, SegmentOutput) {
    world_at(2.0)
}

/// [`world`] raised 40 mm: tall enough for shells on pillars.
pub fn tall_world() -> (Terrain, Triangulated, SegmentOutput) {
    world_at(40.0)
}

/// [`world`] with its terrain `lift` mm above the base's bottom.
fn world_at(lift: f64) -> (Terrain, Triangulated, SegmentOutput) {
    let g = grid(30, 30, 4.0, [-8.0, -8.0], |x, y| bumpy(x, y, 0.05) + lift);
    let forest = poly(
        &[[5.0, 55.0], [100.0, 55.0], [100.0, 95.0], [5.0, 95.0]],
        &[&[[30.0, 65.0], [30.0, 80.0], [45.0, 80.0], [45.0, 65.0]]],
    );
    let t = terrain(
        rect(0.0, 0.0, 100.0, 100.0),
        g,
        &["water", "buildings", "forest"],
        vec![(0, mp(rect(20.0, 20.0, 45.0, 45.0))), (1, mp(rect(45.0, 20.0, 55.0, 30.0))), (2, mp(forest))],
    );
    stages(t, Bed::Rectangle([60.0, 60.0]))
}

pub fn params(offset: f64) -> DesignParams {
    let mut water = LayerStyle::new("water", "PLA blue", [40, 90, 200]);
    water.indent_mm = 1.0;
    water.thickness_mm = 1.2;
    DesignParams {
        fit_offset_mm: offset,
        min_volume_mm3: 0.5,
        styles: vec![
            LayerStyle::new("base", "PLA white", [240, 240, 240]),
            water,
            LayerStyle::new("buildings", "PLA red", [200, 40, 40]),
            LayerStyle::new("forest", "PLA green", [30, 140, 50]),
        ],
        max_height_mm: 250.0,
        bed: [60.0, 60.0],
        min_thickness_mm: 0.5,
        labels: Some(landscaper_design::LabelParams::default()),
        pillars: landscaper_design::PillarParams::default(),
        title: None,
        trees: None,
        roofs: None,
        min_bed_wall_mm: 1.2,
    }
}

/// [`world`] on a slope rising 0.6 mm per mm towards +x, from 2 to 62 mm.
pub fn sloped_world() -> (Terrain, Triangulated, SegmentOutput) {
    let g = grid(30, 30, 4.0, [-8.0, -8.0], |x, y| bumpy(x, y, 0.05) + 2.0 + 0.6 * x.clamp(0.0, 100.0));
    let t = terrain(
        rect(0.0, 0.0, 100.0, 100.0),
        g,
        &["water", "buildings", "forest"],
        vec![
            (0, mp(rect(20.0, 20.0, 45.0, 45.0))),
            (1, mp(rect(45.0, 20.0, 55.0, 30.0))),
            (2, mp(rect(60.0, 60.0, 90.0, 90.0))),
        ],
    );
    stages(t, Bed::Rectangle([60.0, 60.0]))
}

/// Two beds of the same indent (buildings, forest) touching at one corner,
/// (60, 40), and a third bed (water, deeper) touching the forest at (40, 60).
pub fn pinched_world() -> (Terrain, Triangulated, SegmentOutput) {
    let g = grid(30, 30, 4.0, [-8.0, -8.0], |x, y| bumpy(x, y, 0.05) + 2.0);
    let t = terrain(
        rect(0.0, 0.0, 100.0, 100.0),
        g,
        &["water", "buildings", "forest"],
        vec![
            (1, mp(rect(40.0, 20.0, 60.0, 40.0))),
            (2, mp(rect(60.0, 40.0, 80.0, 60.0))),
            (0, mp(rect(20.0, 60.0, 40.0, 80.0))),
            (2, mp(rect(40.0, 40.0, 45.0, 60.0))),
        ],
    );
    stages(t, Bed::Rectangle([200.0, 250.0]))
}

/// [`world`] with a lake of 1.1 × 1.1 mm: after giving up half the 0.4 mm
/// clearance on every side it is 0.7 mm wide, less than the minimum 0.8 mm
/// square, a crumb.
pub fn crumb_world() -> (Terrain, Triangulated, SegmentOutput) {
    let g = grid(30, 30, 4.0, [-8.0, -8.0], |x, y| bumpy(x, y, 0.05) + 2.0);
    let t = terrain(
        rect(0.0, 0.0, 100.0, 100.0),
        g,
        &["water", "buildings", "forest"],
        vec![(0, mp(rect(20.0, 20.0, 45.0, 45.0))), (0, mp(rect(70.0, 20.0, 71.1, 21.1)))],
    );
    stages(t, Bed::Rectangle([200.0, 250.0]))
}

/// Triangulate, mark and segment a test terrain (3 × 3 configurations, so the tests stay fast).
pub fn stages(t: Terrain, bed: Bed) -> (Terrain, Triangulated, SegmentOutput) {
    let tri = triangulate(&t, &TriParams::default(), &NoProgress).unwrap();
    let m = mark(&t, &tri, &MarkParams::default(), &NoProgress).unwrap();
    let sp = SegParams { bed, rotations: 3, translations: 3, ..SegParams::default() };
    let seg = run(&t, &tri, &m, &sp, &NoProgress).unwrap();
    (t, tri, seg)
}
