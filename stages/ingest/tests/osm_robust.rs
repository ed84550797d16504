//! Robustness: truncated and corrupted PBF and XML input never panics; it
//! reads fine or returns an error.

mod common_osm;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use common_osm::{data_file, fixture};
use landscaper_ingest::osm::{read_osm, ReadOptions};

/// A small deterministic generator (xorshift64*), so failures reproduce.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

/// Writes each variant of `original` to a temp file named like the original
/// and reads it; collects the cases that panicked.
fn run_cases(name: &str, original: &[u8], seed: u64, flips: usize) -> (usize, usize, Vec<String>) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    let mut cases: Vec<(String, Vec<u8>)> = Vec::new();
    // 20 truncation lengths spread over the file, plus the empty file.
    for k in 0..20 {
        let len = original.len() * k / 20 + (k * 7919) % 97;
        let len = len.min(original.len() - 1);
        cases.push((format!("truncated at {len}"), original[..len].to_vec()));
    }
    // Pseudo-random byte flips: one per case, then a few per case.
    let mut rng = Rng(seed);
    for i in 0..flips {
        let mut data = original.to_vec();
        let n = 1 + (i % 4);
        let mut what = Vec::new();
        for _ in 0..n {
            let pos = (rng.next() % data.len() as u64) as usize;
            let bit = 1u8 << (rng.next() % 8);
            data[pos] ^= bit;
            what.push(format!("{pos}^{bit:#04x}"));
        }
        cases.push((format!("flip {}", what.join(",")), data));
    }
    let (mut ok, mut err) = (0, 0);
    let mut panicked = Vec::new();
    let opts = ReadOptions { points: true, ..ReadOptions::default() };
    for (label, data) in cases {
        std::fs::write(&path, &data).unwrap();
        match catch_unwind(AssertUnwindSafe(|| read_osm(&path, &opts))) {
            Ok(Ok(_)) => ok += 1,
            Ok(Err(e)) => {
                let msg = e.to_string();
                assert!(msg.contains(name), "error does not name the file: {msg}");
                err += 1;
            }
            Err(_) => panicked.push(format!("{name}: {label}")),
        }
    }
    (ok, err, panicked)
}

fn check(path: &Path, seed: u64) {
    let data = std::fs::read(path).unwrap();
    let name = path.file_name().unwrap().to_str().unwrap();
    let (ok, err, panicked) = run_cases(name, &data, seed, 200);
    eprintln!("{name}: {ok} read, {err} errors, {} panics", panicked.len());
    assert!(panicked.is_empty(), "read_osm panicked on: {panicked:#?}");
    assert!(err > 0, "corrupt input was never reported");
}

#[test]
fn corrupt_pbf_andorra() {
    if let Some(p) = data_file("andorra/andorra.osm.pbf") {
        check(&p, 0x0A0D_0BBA);
    }
}

#[test]
fn corrupt_pbf_bayreuth() {
    if let Some(p) = data_file("bayreuth/north-bayreuth.osm.pbf") {
        check(&p, 0xBA1_2E07);
    }
}

#[test]
fn corrupt_xml_fixtures() {
    for (i, f) in ["multipolygons.osm", "ways.osm"].iter().enumerate() {
        check(&fixture(f), 77 + i as u64);
    }
}

/// Zlib blobs carry a checksum, so flips in compressed PBF are mostly caught
/// by zlib. An uncompressed copy (made with osmium, when it is installed)
/// lets the flips reach the protobuf and element decoding.
#[test]
fn corrupt_uncompressed_pbf() {
    let Some(src) = data_file("andorra/andorra.osm.pbf") else {
        return;
    };
    if !common_osm::osmium_available() {
        landscaper_model::skip("osmium is not on PATH (apt-get install osmium-tool)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let raw = dir.path().join("andorra-raw.osm.pbf");
    let status = std::process::Command::new("osmium")
        .args(["cat", "-f", "pbf,pbf_compression=none", "-o"])
        .arg(&raw)
        .arg(&src)
        .status()
        .unwrap();
    assert!(status.success());
    let data = std::fs::read(&raw).unwrap();
    let (ok, err, panicked) = run_cases("andorra-raw.osm.pbf", &data, 0x5EED, 60);
    eprintln!("andorra-raw.osm.pbf: {ok} read, {err} errors, {} panics", panicked.len());
    assert!(panicked.is_empty(), "read_osm panicked on: {panicked:#?}");
}
