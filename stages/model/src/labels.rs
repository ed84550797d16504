//! The `labels` section of the config: how piece codes are engraved.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Piece codes engraved (mirrored) into the flat bottom of each piece.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Labels {
    /// Engrave codes at all.
    #[serde(default = "d_true")]
    pub engrave: bool,
    /// Depth of the engraving in mm.
    #[serde(default = "d_label_depth")]
    pub depth_mm: f64,
    /// Stroke width of the letters in mm, at the largest (letters under
    /// 3.6 mm get thinner strokes, 0.225 × their height).
    #[serde(default = "d_label_stroke")]
    pub stroke_mm: f64,
    /// The thinnest stroke in mm (about a nozzle's width).
    #[serde(default = "d_label_min_stroke")]
    pub min_stroke_mm: f64,
    /// Smallest letter height in mm; pieces without room for it get no code
    /// (and are listed in the guide).
    #[serde(default = "d_label_min")]
    pub min_height_mm: f64,
    /// Largest letter height in mm.
    #[serde(default = "d_label_max")]
    pub max_height_mm: f64,
    /// Clearance between the letters and the piece's edge in mm.
    #[serde(default = "d_label_margin")]
    pub margin_mm: f64,
    /// The smallest clearance between the letters and the edge in mm, for
    /// pieces too small for `margin_mm`.
    #[serde(default = "d_label_min_margin")]
    pub min_margin_mm: f64,
}

fn d_true() -> bool {
    true
}
fn d_label_depth() -> f64 {
    0.6
}
fn d_label_stroke() -> f64 {
    0.8
}
fn d_label_min() -> f64 {
    2.0
}
fn d_label_min_stroke() -> f64 {
    0.45
}
fn d_label_min_margin() -> f64 {
    0.45
}
fn d_label_max() -> f64 {
    8.0
}
fn d_label_margin() -> f64 {
    1.5
}

impl Default for Labels {
    fn default() -> Self {
        Labels {
            engrave: true,
            depth_mm: d_label_depth(),
            stroke_mm: d_label_stroke(),
            min_stroke_mm: d_label_min_stroke(),
            min_height_mm: d_label_min(),
            max_height_mm: d_label_max(),
            margin_mm: d_label_margin(),
            min_margin_mm: d_label_min_margin(),
        }
    }
}
