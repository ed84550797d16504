//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub mod coast;
pub mod ocr;

/// The project root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `../shared/data/<rel>` if it exists. When it is missing the test is
/// skipped with a message, except in CI (`CI` set), where it fails loudly.
pub fn shared_data(rel: &str) -> Option<PathBuf> {
    let p = root().join("../shared/data").join(rel);
    if p.exists() {
        return Some(p);
    }
    landscaper_model::skip(&format!("missing test data {} (../shared/data beside the checkout)", p.display()));
    None
}

/// Runs the landscaper binary.
pub fn landscaper(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_landscaper")).args(args).env("NO_COLOR", "1").output().expect("run landscaper")
}

/// Stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Writes a config file into `dir` and returns its path.
pub fn write_config(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// A config reading the Andorra data from its absolute path, with extra top-level fields.
pub fn andorra_config(extra: &str) -> Option<String> {
    let dem = shared_data("andorra/andorra_srtm3.tif")?;
    let osm = shared_data("andorra/andorra.osm.pbf")?;
    Some(format!(
        r#"{{ "region": {{ "bbox": [1.56, 42.50, 1.62, 42.55] }}, "inputs": {{ "dem": [{:?}], "osm": [{:?}] }} {extra} }}"#,
        dem.display().to_string(),
        osm.display().to_string()
    ))
}

/// Whether an external tool is installed. When it is not, the test using it
/// is skipped with a note, except in CI (`CI` set), which installs it.
pub fn tool(name: &str) -> bool {
    if Command::new(name).arg("--help").output().is_ok() {
        return true;
    }
    landscaper_model::skip(&format!("`{name}` is not installed: its checks"));
    false
}

fn admesh_field(out: &str, key: &str) -> Option<i64> {
    out.lines().find(|l| l.trim_start().starts_with(key))?.split(':').nth(1)?.split_whitespace().next()?.parse().ok()
}

/// admesh finds no unmatched edges in `p` and fixes nothing.
fn admesh_check(p: &Path) {
    let out = Command::new("admesh").arg("--exact").arg(p).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}: {text}", p.display());
    for key in ["Total disconnected", "Degenerate facets", "Edges fixed", "Backwards edges", "Facets removed"] {
        assert_eq!(admesh_field(&text, key), Some(0), "admesh on {}: {key} in\n{text}", p.display());
    }
}

/// Runs `admesh` and `prusa-slicer --info` (where installed) on every STL
/// file given: admesh must find no unmatched edges and fix nothing, and
/// PrusaSlicer must say `manifold = yes` for each.
pub fn external_checks(stls: &[PathBuf]) {
    if tool("admesh") {
        // On two threads (admesh is single-threaded; CI has two cores).
        let half = stls.len().div_ceil(2).max(1);
        std::thread::scope(|scope| {
            for chunk in stls.chunks(half) {
                scope.spawn(move || {
                    for p in chunk {
                        admesh_check(p);
                    }
                });
            }
        });
    }
    if tool("prusa-slicer") {
        for chunk in stls.chunks(200) {
            let out = Command::new("prusa-slicer")
                .arg("--info")
                .args(chunk)
                .env("QT_QPA_PLATFORM", "offscreen")
                .output()
                .unwrap();
            let text = String::from_utf8_lossy(&out.stdout);
            assert_eq!(text.matches("manifold = yes").count(), chunk.len(), "prusa-slicer --info:\n{text}");
        }
    }
}

/// Every file under `dir` by relative path; `report.json` without its
/// per-stage cache records (hit or miss, seconds), which differ by design.
pub fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().map(|e| e.unwrap()) {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
            let mut bytes = std::fs::read(&p).unwrap();
            if rel == "report.json" {
                let mut v: serde_json::Value = serde_json::from_slice(&bytes).unwrap();
                v.as_object_mut().unwrap().remove("stages");
                bytes = serde_json::to_vec(&v).unwrap();
            }
            out.insert(rel, bytes);
        }
    }
    out
}

/// Temporary files (`.tmp*`) anywhere under `dir`.
pub fn temporaries(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else { continue };
        for e in rd.map(|e| e.unwrap()) {
            if e.path().is_dir() {
                stack.push(e.path());
            } else if e.file_name().to_string_lossy().starts_with(".tmp") {
                out.push(e.path().display().to_string());
            }
        }
    }
    out
}
