//! Helpers shared by the `osm_*` integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use landscaper_ingest::osm::{read_osm, OsmGeometry, OsmObject, OsmStats, ReadOptions};

/// The shared real-data file `rel` (e.g. `"andorra/andorra.osm.pbf"`), or
/// `None` after printing "skipped: missing <path>" when it is absent. With
/// the `CI` environment variable set, a missing file is a failure.
pub fn data_file(rel: &str) -> Option<PathBuf> {
    let path = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/")).join(rel);
    if path.is_file() {
        return Some(path);
    }
    landscaper_model::skip(&format!("missing test data {} (the shared/ folder beside the checkout)", path.display()));
    None
}

/// A hand-written fixture under `tests/fixtures/osm/`.
pub fn fixture(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/osm")).join(name)
}

/// Reads `path` with every tagged object wanted, whole world, no points.
pub fn read_all(path: &std::path::Path) -> (Vec<OsmObject>, OsmStats) {
    read_osm(path, &ReadOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// Whether an object is an area.
pub fn is_area(o: &OsmObject) -> bool {
    matches!(o.geometry, OsmGeometry::Area(_))
}

/// Whether an object is a line.
pub fn is_line(o: &OsmObject) -> bool {
    matches!(o.geometry, OsmGeometry::Line(_))
}

/// Whether the object has tag `key` (any value when `value` is `"*"`).
pub fn has(o: &OsmObject, key: &str, value: &str) -> bool {
    o.tag(key).is_some_and(|v| value == "*" || v == value)
}

/// Whether `osmium` can be run.
pub fn osmium_available() -> bool {
    std::process::Command::new("osmium").arg("--version").output().is_ok_and(|o| o.status.success())
}
