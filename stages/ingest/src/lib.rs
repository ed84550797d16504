//! The ingest stage: DEMs and OpenStreetMap data, read offline, projected to a
//! local metric CRS and classified into the config's feature classes.
//!
//! * [`dem`] reads GeoTIFF rasters (pure Rust; every GDAL format with the
//!   `gdal` feature), mosaics several files, fills voids.
//! * [`proj`] is the map projection: WGS84 geographic and UTM.
//! * [`osm`] reads OSM PBF and XML and assembles ways and multipolygon
//!   relations into polygons with holes.
mod classify;
pub mod dem;
mod geojson;
pub mod osm;
pub mod proj;
mod stage;

pub use geojson::{geojson, multipolygon as geojson_multipolygon};
pub use stage::{
    backends, run, summary, ClassSelect, ClassSummary, IngestError, IngestParams, IngestSummary, Ingested, VERSION,
};
