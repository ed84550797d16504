//! Shared model types of Landscaper.
//!
//! * [`config`]: the model config (one JSON file per model) and its defaults.
//! * [`classes`]: feature classes and their OSM tag rules.
//! * [`terrain`]: what ingest hands to the later stages.
//! * [`width`]: the parts of an area too narrow to print.
pub mod classes;
pub mod config;
pub mod limits;
pub mod terrain;
pub mod width;

pub use classes::{FeatureClass, FeatureKind, TagRule};
pub use config::{Config, ConfigError};
pub use terrain::{Feature, Frame, HeightGrid, SourceRef, Terrain};
pub mod progress;
pub use progress::{NoProgress, ProgressSink};
