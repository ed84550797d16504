//! What ingest hands on: the terrain and the figures the report shows.

use std::collections::BTreeMap;

use landscaper_model::Terrain;
use serde::{Deserialize, Serialize};

/// Per-class figures of the summary.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct ClassSummary {
    /// Features (areas) of the class.
    pub areas: u64,
    /// OSM objects that went into them.
    pub sources: u64,
    /// Total area in model mm².
    pub area_mm2: f64,
    /// Objects dropped, by reason.
    pub skipped: BTreeMap<String, u64>,
    /// Buildings narrower than the class's minimum outline, grown to it.
    #[serde(default)]
    pub widened: u64,
    /// Parts of areas narrower than the class's minimum outline (its
    /// minimum printed width plus its clearance), widened to it, and their
    /// area before (mm²).
    #[serde(default)]
    pub thin_parts: u64,
    /// See `thin_parts`.
    #[serde(default)]
    pub thin_mm2: f64,
    /// Features (or layers of a path class) cut under a bridge deck of
    /// another class.
    #[serde(default)]
    pub under_decks: u64,
}

/// The ingest summary in `report.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IngestSummary {
    /// DEM files read.
    pub dem_files: usize,
    /// Size of the (mosaicked) source DEM in pixels.
    pub dem_size: [usize; 2],
    /// CRS of the source DEM.
    pub dem_crs: String,
    /// The source DEM's pixel centres' extent `[x_min, y_min, x_max, y_max]`
    /// in its CRS (degrees for a geographic DEM).
    pub dem_bounds: [f64; 4],
    /// The region's `[lon_min, lat_min, lon_max, lat_max]`.
    pub region_lon_lat: [f64; 4],
    /// Local metric CRS of the model.
    pub crs: String,
    /// The source DEM's own spacing in metres.
    pub dem_spacing_m: f64,
    /// Grid spacing in metres: the DEM's own, or `dem_resolution_mm` at
    /// scale where that is coarser.
    pub spacing_m: f64,
    /// Size of the resampled height grid.
    pub grid: [usize; 2],
    /// Lowest and highest elevation inside the region (m).
    pub elevation_m: [f64; 2],
    /// Void pixels filled in the source DEM.
    pub voids_filled: usize,
    /// Isolated spikes and pits clamped to their neighbours' median.
    pub outliers_clamped: usize,
    /// The scale denominator: `scale`, or derived from `model_width_mm`.
    pub scale: f64,
    /// Model footprint in mm (the region's projected extent times the scale).
    pub model_size_mm: [f64; 2],
    /// Highest model z (mm).
    pub max_z_mm: f64,
    /// OSM objects read (nodes, ways, relations) and kept by the tag rules.
    pub osm: BTreeMap<String, u64>,
    /// OSM objects skipped or repaired while assembling, by reason.
    pub osm_issues: BTreeMap<String, u64>,
    /// Water areas laid flat at their level (lakes, reservoirs, the sea).
    #[serde(default)]
    pub levelled: usize,
    /// Per class.
    pub classes: BTreeMap<String, ClassSummary>,
}

/// The output of ingest: the terrain and the figures about it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Ingested {
    /// What later stages use.
    pub terrain: Terrain,
    /// What the report shows.
    pub summary: IngestSummary,
}

/// The summary as JSON for the report.
pub fn summary(i: &Ingested) -> serde_json::Value {
    serde_json::to_value(&i.summary).unwrap_or_default()
}
