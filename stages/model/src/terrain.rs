//! What ingest hands to the later stages: one metric picture of the region in
//! model millimetres.

use std::collections::BTreeMap;

use geo_types::{MultiPolygon, Polygon};
use serde::{Deserialize, Serialize};

/// How map coordinates and elevations become model millimetres.
///
/// `x_mm = (x_map - origin[0]) * 1000 / scale`, likewise y; and
/// `z_mm = base_mm + (h - datum_m) * 1000 * exaggeration / scale`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    /// EPSG code of the local metric CRS (a UTM zone).
    pub epsg: u32,
    /// Map coordinates (metres) of the model origin (the region's south-west corner).
    pub origin: [f64; 2],
    /// The scale denominator N of 1:N.
    pub scale: f64,
    /// Vertical exaggeration.
    pub exaggeration: f64,
    /// The elevation (metres) that maps to `z = base_mm`: the lowest point of the region.
    pub datum_m: f64,
    /// Base thickness below the lowest point, in mm.
    pub base_mm: f64,
}

impl Frame {
    /// Map metres to model millimetres.
    pub fn to_model(&self, x: f64, y: f64) -> [f64; 2] {
        let k = 1000.0 / self.scale;
        [(x - self.origin[0]) * k, (y - self.origin[1]) * k]
    }

    /// Model millimetres to map metres.
    pub fn to_map(&self, x_mm: f64, y_mm: f64) -> [f64; 2] {
        let k = self.scale / 1000.0;
        [x_mm * k + self.origin[0], y_mm * k + self.origin[1]]
    }

    /// An elevation in metres to model z in mm.
    pub fn z_mm(&self, h: f64) -> f64 {
        self.base_mm + (h - self.datum_m) * 1000.0 * self.exaggeration / self.scale
    }

    /// Real-world metres to model millimetres (horizontal).
    pub fn mm(&self, metres: f64) -> f64 {
        metres * 1000.0 / self.scale
    }
}

/// A regular height grid in model millimetres. Sample (i, j) sits at
/// `(origin[0] + i * spacing, origin[1] + j * spacing)`; row j = 0 is the south row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HeightGrid {
    /// Model position of sample (0, 0), mm.
    pub origin: [f64; 2],
    /// Sample spacing, mm.
    pub spacing: f64,
    /// Samples per row.
    pub nx: usize,
    /// Rows.
    pub ny: usize,
    /// Heights z (mm), row-major from the south row; every value is finite.
    pub z: Vec<f32>,
}

impl HeightGrid {
    /// The height at sample (i, j).
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.z[j * self.nx + i] as f64
    }

    /// Bilinear height at a model position, clamped to the grid.
    pub fn height(&self, x: f64, y: f64) -> f64 {
        let fx = ((x - self.origin[0]) / self.spacing).clamp(0.0, (self.nx - 1) as f64);
        let fy = ((y - self.origin[1]) / self.spacing).clamp(0.0, (self.ny - 1) as f64);
        let (i, j) = ((fx as usize).min(self.nx.saturating_sub(2)), (fy as usize).min(self.ny.saturating_sub(2)));
        let (tx, ty) = (fx - i as f64, fy - j as f64);
        if self.nx < 2 || self.ny < 2 {
            return self.at(i, j);
        }
        let a = self.at(i, j) * (1.0 - tx) + self.at(i + 1, j) * tx;
        let b = self.at(i, j + 1) * (1.0 - tx) + self.at(i + 1, j + 1) * tx;
        a * (1.0 - ty) + b * ty
    }
}

/// Where a feature came from.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub struct SourceRef {
    /// `"node"`, `"way"` or `"relation"`.
    pub kind: String,
    /// The OSM id.
    pub id: i64,
}

/// One classified feature: an area in model mm. Paths are already buffered,
/// and each path class is one unioned area.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Feature {
    /// Index into [`Terrain::classes`].
    pub class: u16,
    /// The area: outer rings counter-clockwise, holes clockwise, clipped to the region.
    pub area: MultiPolygon<f64>,
    /// The OSM objects it was made from.
    pub sources: Vec<SourceRef>,
    /// Tags kept for design (e.g. `height`, `building:levels`, `roof:shape`).
    pub attrs: BTreeMap<String, String>,
}

/// The output of ingest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Terrain {
    /// Map ↔ model transform.
    pub frame: Frame,
    /// The region outline in model mm (counter-clockwise).
    pub region: Polygon<f64>,
    /// Heights over the region plus a margin, in model mm.
    pub heights: HeightGrid,
    /// Class names, indexed by [`Feature::class`].
    pub classes: Vec<String>,
    /// The features, sorted by class then by first source.
    pub features: Vec<Feature>,
}
