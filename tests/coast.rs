//! The sea from coastline ways and water at one level, on the synthetic
//! coastal region of `common::coast`: exact areas and heights.

mod common;

use common::coast::{self, COAST_X, LAKE, SCALE, Y0};
use geo::{Area, Contains};
use geo_types::{Coord, MultiPolygon, Point};
use landscaper_ingest::Ingested;
use landscaper_model::{Config, NoProgress};

/// Model mm² per m².
const MM2: f64 = (1000.0 / SCALE) * (1000.0 / SCALE);

fn ingest(rect: Option<[f64; 4]>, extra: &str) -> Ingested {
    let dir = tempfile::tempdir().unwrap();
    let cfg = match rect {
        Some(r) => coast::write_rect(dir.path(), r, extra),
        None => coast::write(dir.path(), extra),
    };
    let cfg = Config::load(&cfg).unwrap();
    landscaper_ingest::run(&landscaper_ingest::IngestParams::from_config(&cfg), &NoProgress).unwrap()
}

/// The features of class `name`, as one multipolygon.
fn class_area(i: &Ingested, name: &str) -> MultiPolygon<f64> {
    let ci = i.terrain.classes.iter().position(|c| c == name).unwrap();
    MultiPolygon(i.terrain.features.iter().filter(|f| f.class as usize == ci).flat_map(|f| f.area.0.clone()).collect())
}

/// A map point in model mm.
fn model(i: &Ingested, x: f64, y: f64) -> (f64, f64) {
    let [x, y] = i.terrain.frame.to_model(x, y);
    (x, y)
}

/// Points on a 0.37 mm lattice inside `area`.
fn lattice(area: &MultiPolygon<f64>) -> Vec<Coord<f64>> {
    use geo::BoundingRect;
    let b = area.bounding_rect().unwrap();
    let mut out = Vec::new();
    let mut y = b.min().y + 0.01;
    while y < b.max().y {
        let mut x = b.min().x + 0.01;
        while x < b.max().x {
            if area.contains(&Point::new(x, y)) {
                out.push(Coord { x, y });
            }
            x += 0.37;
        }
        y += 0.37;
    }
    out
}

#[test]
fn the_sea_is_walked_from_the_coastline_around_its_island_and_mole() {
    let i = ingest(None, "");
    let sea = class_area(&i, "sea");
    assert_eq!(sea.0.len(), 1, "one sea");
    assert_eq!(sea.0[0].interiors().len(), 1, "the island is a hole in it");
    let want = coast::sea_m2() * MM2;
    assert!((sea.unsigned_area() - want).abs() < 1e-3, "{} mm² vs {want}", sea.unsigned_area());
    assert_eq!(i.summary.classes["sea"].sources, 3, "three coastline ways");
    let lake = class_area(&i, "water");
    assert!((lake.unsigned_area() - 300.0 * 300.0 * MM2).abs() < 1e-3);
    assert_eq!(i.summary.levelled, 2, "the sea and the lake");
}

#[test]
fn the_sea_lies_at_0_m_the_lake_at_its_lowest_shore_and_the_land_eases_down() {
    let i = ingest(None, "");
    let (h, f) = (&i.terrain.heights, &i.terrain.frame);
    let z0 = f.z_mm(0.0);
    assert_eq!(f.datum_m, 0.0);
    let sea = class_area(&i, "sea");
    let pts = lattice(&sea);
    assert!(pts.len() > 10_000, "{}", pts.len());
    for p in &pts {
        assert!((h.height(p.x, p.y) - z0).abs() < 1e-6, "sea at {p:?}: {} vs {z0}", h.height(p.x, p.y));
    }
    // The lake's lowest shore is its south-west corner.
    let level = f.z_mm(coast::height(LAKE[0], LAKE[1]));
    let lake = class_area(&i, "water");
    for p in lattice(&lake) {
        assert!((h.height(p.x, p.y) - level).abs() < 1e-4, "lake at {p:?}: {} vs {level}", h.height(p.x, p.y));
    }
    // Farther than the band (100 m) from the coast, the land is the DEM's.
    for (x, y) in [(403_500.0, 4_703_000.0), (COAST_X + 150.0, 4_701_000.0), (402_300.0, 4_700_500.0)] {
        let (mx, my) = model(&i, x, y);
        let want = f.z_mm(coast::height(x, y));
        assert!((h.height(mx, my) - want).abs() < 1e-3, "land at {x} {y}: {} vs {want}", h.height(mx, my));
    }
    // Within it, it rises from the sea.
    let z = |x: f64| {
        let (mx, my) = model(&i, x, 4_701_000.0);
        h.height(mx, my)
    };
    assert!(z(COAST_X + 30.0) < z(COAST_X + 60.0) && z(COAST_X + 60.0) < z(COAST_X + 90.0));
    assert!(z(COAST_X + 30.0) < f.z_mm(coast::height(COAST_X + 30.0, 4_701_000.0)) - 0.05);
    // With no band the shore keeps its 4 m step.
    let i = ingest(None, r#""coast_band_m": 0,"#);
    let (mx, my) = model(&i, COAST_X + 60.0, 4_701_000.0);
    let want = i.terrain.frame.z_mm(coast::height(COAST_X + 60.0, 4_701_000.0));
    assert!((i.terrain.heights.height(mx, my) - want).abs() < 1e-3);
}

#[test]
fn a_region_around_an_island_is_sea_and_open_sea_is_sea() {
    // The island and the sea around it; no coastline crosses the region.
    let i = ingest(Some([400_100.0, 4_701_500.0, 401_000.0, 4_702_500.0]), "");
    let sea = class_area(&i, "sea");
    assert!((sea.unsigned_area() - (900.0 * 1000.0 - 300.0 * 300.0) * MM2).abs() < 1e-3);
    // No coastline at all, the DEM at 0 m throughout: all sea.
    let i = ingest(Some([400_100.0, 4_700_100.0, 400_500.0, 4_700_500.0]), "");
    assert!((class_area(&i, "sea").unsigned_area() - 400.0 * 400.0 * MM2).abs() < 1e-3);
    // On land: no sea.
    let i = ingest(Some([402_100.0, 4_700_100.0, 403_000.0, 4_701_000.0]), "");
    assert_eq!(class_area(&i, "sea").0.len(), 0);
    assert_eq!(i.summary.levelled, 0);
}

#[test]
fn a_coastline_ending_inside_the_region_is_left_out_and_counted() {
    let i = ingest(Some([401_000.0, Y0 - 240.0, 402_000.0, Y0 + 300.0]), "");
    assert_eq!(class_area(&i, "sea").0.len(), 0);
    assert_eq!(i.summary.osm_issues["skipped: coastline ending inside the region"], 1);
}
