//! Any bytes given as an OSM file (.osm) must give objects or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("input.osm");
    std::fs::write(&path, data).unwrap();
    let opts = landscaper_ingest::osm::ReadOptions::default();
    let _ = landscaper_ingest::osm::read_osm(&path, &opts);
});
