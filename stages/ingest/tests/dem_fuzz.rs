//! The DEM reader must never panic: every shared DEM is read truncated at 20
//! lengths and with 200 deterministic pseudo-random byte corruptions, and
//! each case must return (Ok or Err) without any panic, not even one caught
//! inside the reader. A panic is reported with the file and the case. Every
//! truncation must be an error; a flipped byte may be undetectable (inside
//! raw samples, or a tag nobody reads), so corruptions may read.

mod common_data;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Mutex, Once};
use std::time::Instant;

use common_data::data_file;
use landscaper_ingest::dem::{read_dem, DemError};

static PANICS: AtomicUsize = AtomicUsize::new(0);
static CURRENT: Mutex<String> = Mutex::new(String::new());
static HOOK: Once = Once::new();

/// Counts every panic (also those caught inside the library) and names the case.
fn install_hook() {
    HOOK.call_once(|| {
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            PANICS.fetch_add(1, Ordering::SeqCst);
            let case = CURRENT.lock().map(|c| c.clone()).unwrap_or_default();
            eprintln!("PANIC while reading {case}");
            default(info);
        }));
    });
}

/// splitmix64: a small deterministic generator.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Runs one case; returns "ok" or the error variant name.
fn run_case(dir: &Path, file_name: &str, name: &str, bytes: &[u8]) -> &'static str {
    // Same file name as the original: the .hgt reader needs it.
    let path = dir.join(file_name);
    std::fs::write(&path, bytes).unwrap();
    *CURRENT.lock().unwrap() = name.to_string();
    let before = PANICS.load(Ordering::SeqCst);
    let result = catch_unwind(AssertUnwindSafe(|| read_dem(&path)));
    let after = PANICS.load(Ordering::SeqCst);
    assert!(result.is_ok() && after == before, "read_dem panicked on {name}");
    match result.unwrap() {
        Ok(r) => {
            assert_eq!(r.data.len(), r.width * r.height, "{name}");
            "ok"
        }
        Err(e) => {
            // Every message names the file.
            assert!(e.to_string().contains(file_name), "{name}: {e}");
            match e {
                DemError::Io { .. } => "Io",
                DemError::NotTiff { .. } => "NotTiff",
                DemError::Corrupt { .. } => "Corrupt",
                DemError::UnsupportedTiff { .. } => "UnsupportedTiff",
                DemError::NoGeoreference { .. } => "NoGeoreference",
                DemError::UnsupportedGeoreference { .. } => "UnsupportedGeoreference",
                DemError::UnsupportedCrs { .. } => "UnsupportedCrs",
                DemError::UnsupportedSampleFormat { .. } => "UnsupportedSampleFormat",
                DemError::InvalidHgt { .. } => "InvalidHgt",
                _ => "other",
            }
        }
    }
}

fn fuzz_file(rel: &str, seed: u64) {
    install_hook();
    let Some(path) = data_file(rel) else { return };
    let t = Instant::now();
    let orig = std::fs::read(&path).unwrap();
    let file_name = path.file_name().unwrap().to_str().unwrap().to_string();
    let dir = tempfile::tempdir().unwrap();
    let mut rng = Rng(seed);
    let mut outcomes = std::collections::BTreeMap::<&str, usize>::new();
    // 20 truncation lengths: the header region densely, the rest evenly.
    let mut lengths = vec![0, 1, 2, 4, 7, 8, 12, 16, 64, 200];
    for k in 1..=10 {
        lengths.push(orig.len() * k / 11);
    }
    for len in lengths {
        let name = format!("{rel} truncated to {len} bytes");
        let outcome = run_case(dir.path(), &file_name, &name, &orig[..len]);
        // Truncation breaks the structure (header, directory, strips or
        // tiles, the .hgt size): it is always an error, never a raster.
        assert_ne!(outcome, "ok", "{name} was read as a raster");
        *outcomes.entry(outcome).or_default() += 1;
    }
    // 200 corruptions of 1-4 bytes; even cases hit the first 2 KiB (header,
    // IFD and tag values), odd cases anywhere.
    for case in 0..200 {
        let mut b = orig.clone();
        let span = if case % 2 == 0 { b.len().min(2048) } else { b.len() };
        let mut what = Vec::new();
        for _ in 0..1 + rng.below(4) {
            let pos = rng.below(span);
            let x = 1 + rng.below(255) as u8;
            b[pos] ^= x;
            what.push(format!("{pos}^{x:#04x}"));
        }
        let name = format!("{rel} corruption #{case} ({})", what.join(", "));
        *outcomes.entry(run_case(dir.path(), &file_name, &name, &b)).or_default() += 1;
    }
    eprintln!("{rel}: {outcomes:?} in {:.1} s", t.elapsed().as_secs_f64());
}

#[test]
fn fuzz_andorra() {
    fuzz_file("andorra/andorra_srtm3.tif", 1);
    fuzz_file("andorra/andorra_srtm3_tiled_lzw.tif", 2);
    fuzz_file("andorra/andorra_utm31n_f32_tiled.tif", 3);
    fuzz_file("andorra/N42E001.hgt", 4);
}

#[test]
fn fuzz_bayreuth() {
    fuzz_file("bayreuth/bayreuth_srtm3.tif", 5);
    fuzz_file("bayreuth/bayreuth_south_srtm3.tif", 6);
    fuzz_file("bayreuth/bayreuth_north_srtm3.tif", 7);
}

#[test]
fn fuzz_juan_de_fuca() {
    fuzz_file("juan_de_fuca/N48W125_south_srtm1.tif", 8);
    fuzz_file("juan_de_fuca/N48W125_srtm1.tif", 9);
}
