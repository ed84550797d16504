//! Why ingest failed.

use crate::{dem, osm};

/// Why ingest failed. Every variant is about the user's input.
#[derive(Debug, thiserror::Error)]
pub enum IngestError {
    /// A DEM could not be read.
    #[error(transparent)]
    Dem(#[from] dem::DemError),
    /// An OSM file could not be read.
    #[error(transparent)]
    Osm(#[from] osm::OsmError),
    /// The CRS in the config is not supported.
    #[error("config `crs`: {0}")]
    Crs(#[from] crate::proj::ProjError),
    /// The region and the DEM do not fit together.
    #[error("{0}")]
    Region(String),
}

impl IngestError {
    /// Whether the user can fix this (exit code 2); ingest only fails on input.
    pub fn is_input_error(&self) -> bool {
        true
    }
}
