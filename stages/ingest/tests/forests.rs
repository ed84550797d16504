//! What the vegetation stage reads: forests drawn over each other grow one
//! stand, paths are their centrelines with half their real width, buildings
//! their outlines, tunnels nothing; and none of it depends on the fit
//! offset or the DEM.

use std::path::Path;

use geo::{Area, BooleanOps};
use landscaper_ingest::{forests, ForestParams};
use landscaper_model::{Config, NoProgress};

/// Two forests overlapping by half (a wood tagged broadleaved drawn over a
/// forest), a track through both, a building inside the first, a path in a
/// tunnel; no DEM file needed.
const OSM: &str = include_str!("fixtures/osm/forests.osm");

fn config(dir: &Path, extra: &str) -> Config {
    let path = dir.join("forests.osm");
    std::fs::write(&path, OSM).unwrap();
    let text = format!(
        r#"{{ "region": {{ "bbox": [1.50, 42.50, 1.52, 42.51] }},
             "inputs": {{ "dem": ["none.tif"], "osm": [{:?}] }} {extra} }}"#,
        path.display().to_string()
    );
    Config::parse(&text, Path::new("m.json")).unwrap()
}

#[test]
fn forests_drawn_over_each_other_grow_one_stand() {
    let dir = tempfile::tempdir().unwrap();
    let f = forests(&ForestParams::from_config(&config(dir.path(), "")), &NoProgress).unwrap();
    assert_eq!(f.forests.len(), 2);
    let (a, b) = (&f.forests[0], &f.forests[1]);
    assert_eq!((a.source.id, b.source.id), (100, 101));
    assert_eq!(b.leaf_type.as_deref(), Some("broadleaved"));
    assert!(a.area.intersection(&b.area).unsigned_area() < 1e-6, "the second forest is cut where the first lies");
    // 0.008° × 0.006° and 0.004° of it left of the overlap: the second keeps half its area.
    let ratio = b.area.unsigned_area() / a.area.unsigned_area();
    assert!((ratio - 0.5).abs() < 0.01, "{ratio}");
    // The track (3 m wide by default: 0.15 mm a side at 1:10000); the tunnel is left out.
    assert_eq!(f.clear_lines.len(), 1);
    assert!((f.clear_lines[0].half_width_mm - 0.15).abs() < 1e-9, "{}", f.clear_lines[0].half_width_mm);
    assert_eq!(f.clear_areas.0.len(), 1, "the building");
    assert!((f.mm_per_m - 0.1).abs() < 1e-12);
}

#[test]
fn the_forests_do_not_read_the_fit_offset_or_the_dem() {
    let dir = tempfile::tempdir().unwrap();
    let key = |extra: &str| serde_json::to_string(&ForestParams::from_config(&config(dir.path(), extra))).unwrap();
    assert_eq!(key(""), key(r#", "fit_offset_mm": 0.6, "base_thickness_mm": 5, "vertical_exaggeration": 3"#));
    assert_ne!(key(""), key(r#", "scale": 5000"#));
    assert_ne!(key(""), key(r#", "priorities": ["water", "forest"]"#), "the classes to keep clear of");
    // Without a tree class there is nothing to read.
    let none = ForestParams::from_config(&config(dir.path(), r#", "vegetation": { "enabled": false }"#));
    assert!(none.files().is_empty() && none.forest.is_empty());
}
