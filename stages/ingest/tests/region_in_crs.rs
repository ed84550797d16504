//! A region given as a rectangle in the model's CRS is exactly that
//! rectangle at scale, and `model_width_mm` sets the scale from it: the
//! Andorra DEM (real SRTM) in Lambert-93 (EPSG:2154).

mod common_data;

use std::path::Path;

use common_data::data_file;
use landscaper_ingest::proj::Crs;
use landscaper_model::{Config, NoProgress};

/// A 4 × 3 km rectangle of Lambert-93 around Andorra la Vella, `sizing`
/// being `"scale": N` or `"model_width_mm": W`.
fn ingest(dem: &Path, sizing: &str) -> landscaper_ingest::Ingested {
    let (x, y) = Crs::parse("EPSG:2154").unwrap().from_lonlat(1.52, 42.51);
    let (x, y) = (x.round(), y.round());
    let text = format!(
        r#"{{ "region": {{ "rect": [{}, {}, {}, {}] }}, "crs": "EPSG:2154", {sizing},
             "inputs": {{ "dem": [{:?}] }} }}"#,
        x - 2000.0,
        y - 1500.0,
        x + 2000.0,
        y + 1500.0,
        dem.display().to_string()
    );
    let cfg = Config::parse(&text, Path::new("m.json")).unwrap();
    landscaper_ingest::run(&landscaper_ingest::IngestParams::from_config(&cfg), &NoProgress).unwrap()
}

/// The region's extent in model mm.
fn extent(i: &landscaper_ingest::Ingested) -> [f64; 4] {
    use geo::BoundingRect;
    let b = i.terrain.region.bounding_rect().unwrap();
    [b.min().x, b.min().y, b.max().x, b.max().y]
}

#[test]
fn a_rectangle_in_lambert_93_is_the_model_at_scale() {
    let Some(dem) = data_file("andorra/N42E001.hgt") else { return };
    let i = ingest(&dem, r#""scale": 10000"#);
    let [x0, y0, x1, y1] = extent(&i);
    for (got, want) in [(x0, 0.0), (y0, 0.0), (x1, 400.0), (y1, 300.0)] {
        assert!((got - want).abs() < 1e-3, "the model spans {x0} {y0} {x1} {y1} mm, not 0 0 400 300");
    }
    assert_eq!(i.terrain.region.exterior().0.len(), 5, "a rectangle, not a curved outline");
    assert_eq!(i.summary.crs, "EPSG:2154 (RGF93 / Lambert-93)");
    let [lon0, lat0, lon1, lat1] = i.summary.region_lon_lat;
    assert!(lon0 < 1.52 && 1.52 < lon1 && lat0 < 42.51 && 42.51 < lat1, "{:?}", i.summary.region_lon_lat);

    let w = ingest(&dem, r#""model_width_mm": 200"#);
    assert!((w.summary.scale - 20000.0).abs() < 1e-6, "{}", w.summary.scale);
    let [x0, y0, x1, y1] = extent(&w);
    assert!((x1 - x0 - 200.0).abs() < 1e-3 && (y1 - y0 - 150.0).abs() < 1e-3, "{x0} {y0} {x1} {y1}");
}
