//! Shared model types of Landscaper.
//!
//! * [`config`]: the model config (one JSON file per model) and its defaults.
//! * [`classes`]: feature classes and their OSM tag rules.
//! * [`terrain`]: what ingest hands to the later stages.
//! * [`width`]: the parts of an area too narrow to print.
pub mod classes;
pub mod config;
mod fields;
pub mod limits;
pub mod terrain;
pub mod width;

pub use classes::{FeatureClass, FeatureKind, TagRule};
pub use config::{Config, ConfigError};
pub use terrain::{Feature, Frame, HeightGrid, SourceRef, Terrain};
pub mod progress;
pub use progress::{NoProgress, ProgressSink};

/// Whether this runs in CI: `CI` set to anything but `""`, `0` or `false`.
/// Tests ask it so that in CI a missing data file or external tool fails
/// instead of being skipped.
pub fn is_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "0" && !v.eq_ignore_ascii_case("false"))
}
