//! Any bytes given as a GeoTIFF must give a raster or an error, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("input.tif");
    std::fs::write(&path, data).unwrap();
    let _ = landscaper_ingest::dem::read_dem(&path);
});
