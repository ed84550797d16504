//! Shared model types of Landscaper: the config (one JSON file per model)
//! and the data that flows between the stages (paper §3, §4: the terrain a
//! DEM and OpenStreetMap make, the feature classes that become layers).
//!
//! * [`config`]: the model config and its defaults, validated.
//! * [`FeatureClass`]: feature classes and their OSM tag rules.
//! * [`Terrain`]: what ingest hands to the later stages.
//! * [`buildings`]: the `buildings` section, footprints and roofs.
//! * [`vegetation`]: the `vegetation` section and the forests ingest hands on.
//! * [`width`]: the parts of an area too narrow to print.
//! * [`ProgressSink`]: how stages report progress.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod buildings;
mod classes;
pub mod config;
mod fields;
mod labels;
mod limits;
mod printer;
mod progress;
mod region;
mod terrain;
pub mod title;
pub mod vegetation;
pub mod width;

pub use classes::{default_feature_classes, is_underground, FeatureClass, FeatureKind, TagRule};
pub use config::{Config, ConfigError};
pub use progress::{NoProgress, ProgressSink};
pub use terrain::{Feature, Frame, HeightGrid, SourceRef, Terrain};

/// Whether this runs in CI: `CI` set to anything but `""`, `0` or `false`.
/// Tests ask it so that in CI a missing data file or external tool fails
/// instead of being skipped.
pub fn is_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && !v.eq_ignore_ascii_case("false"))
}

/// How many checks [`skip`] has skipped in this process.
static SKIPPED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// A test's check that cannot run here (`what`: the missing data file or
/// tool). In CI it is a failure (a panic naming it); elsewhere it is said on
/// stderr past the test harness's capture, so it shows in a passing run,
/// with the count so far in this test binary.
pub fn skip(what: &str) {
    assert!(!is_ci(), "{what}, and CI must have it (.ci/run installs the tools; ../shared/data holds the data)");
    let n = SKIPPED.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "skipped: {what} (outside CI; {n} check(s) skipped in this test binary)");
}
