//! Timing of `read_osm` on the shared extracts, next to `osmium export` on
//! the same file. Not a pass/fail test; run it in release mode:
//!
//! ```text
//! cargo test --release -p landscaper-ingest --test osm_timing -- --ignored --nocapture
//! ```

mod common_osm;

use std::time::{Duration, Instant};

use common_osm::{data_file, osmium_available};
use landscaper_ingest::osm::{read_osm, ReadOptions};

fn best_of<F: FnMut()>(n: usize, mut f: F) -> Duration {
    (0..n)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed()
        })
        .min()
        .unwrap_or_default()
}

#[test]
#[ignore = "timing; run with --release -- --ignored --nocapture"]
fn time_read_osm_vs_osmium() {
    for (file, bbox) in [
        ("andorra/andorra.osm.pbf", [1.422, 42.435, 1.780, 42.657]),
        ("bayreuth/north-bayreuth.osm.pbf", [11.399, 49.883, 11.675, 50.096]),
    ] {
        let Some(path) = data_file(file) else {
            continue;
        };
        let opts = ReadOptions { bbox, ..ReadOptions::default() };
        let mut kept = 0;
        let ours = best_of(5, || kept = read_osm(&path, &opts).unwrap().0.len());
        let theirs = osmium_available().then(|| {
            let dir = tempfile::tempdir().unwrap();
            let out = dir.path().join("x.geojsonseq");
            best_of(5, || {
                let s = std::process::Command::new("osmium")
                    .args(["export", "-f", "geojsonseq", "-O", "-o"])
                    .arg(&out)
                    .arg(&path)
                    .status()
                    .unwrap();
                assert!(s.success());
            })
        });
        eprintln!(
            "{file}: read_osm {:.1} ms ({kept} objects, {} threads), osmium export {}",
            ours.as_secs_f64() * 1e3,
            rayon::current_num_threads(),
            theirs.map_or("n/a".to_string(), |d| format!("{:.1} ms", d.as_secs_f64() * 1e3))
        );
    }
}
