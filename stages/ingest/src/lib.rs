//! The ingest stage (paper §3, §4.1.1, §6.1): DEMs and OpenStreetMap data,
//! read offline, projected to a local metric CRS and classified into the
//! config's feature classes.
//!
//! * [`dem`] reads GeoTIFF rasters (pure Rust; every GDAL format with the
//!   `gdal` feature), mosaics several files, fills voids.
//! * [`proj`] is the map projection: WGS84 geographic and UTM.
//! * [`osm`] reads OSM PBF and XML and assembles ways and multipolygon
//!   relations into polygons with holes.
//! * [`forests`] reads what the vegetation stage needs, apart from the rest.
//! * [`run`] is the stage: [`IngestParams`] in, [`Ingested`] out.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod apart;
mod bridges;
mod buildings;
mod classify;
pub mod dem;
mod error;
mod forests;
mod geojson;
pub mod osm;
mod output;
mod params;
pub mod proj;
mod sea;
mod stage;
mod title;
mod water;
mod widths;

pub use buildings::{buildings, BuildingParams, BUILDINGS_VERSION};
pub use classify::{IN_RIVER_AREA, UNDERGROUND};
pub use error::IngestError;
pub use forests::{forests, ForestParams, FORESTS_VERSION};
pub use geojson::{geojson, multipolygon as geojson_multipolygon};
pub use output::{summary, ClassSummary, IngestSummary, Ingested};
pub use params::{backends, ClassSelect, IngestParams};
pub use stage::{run, VERSION};
pub use water::flowing;
