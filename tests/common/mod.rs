//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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
    if std::env::var_os("CI").is_some() {
        panic!("missing test data {} (CI must see ../shared/data beside the checkout)", p.display());
    }
    eprintln!("skipped: missing test data {}", p.display());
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
