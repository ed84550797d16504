//! The printer section of the model config.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// The printer: bed shape, height and nozzle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Printer {
    /// The printable bed.
    #[serde(default)]
    pub bed: Bed,
    /// Maximum printable height in mm.
    #[serde(default = "d_height")]
    pub max_height_mm: f64,
    /// Nozzle diameter in mm.
    #[serde(default = "d_nozzle")]
    pub nozzle_mm: f64,
    /// Margin kept free along the bed's edge, in mm.
    #[serde(default = "d_margin")]
    pub margin_mm: f64,
    /// Elephant's-foot compensation in mm: the slicer insets each piece's
    /// first layer by this much, where the squashed first layer would
    /// otherwise spread out and close the fit offset at the bottom (written
    /// into every session's 3MF as PrusaSlicer's
    /// `elefant_foot_compensation`; set it in your slicer for STL files).
    /// 0: the slicer's own setting stays.
    #[serde(default)]
    pub elephant_foot_mm: f64,
}

impl Default for Printer {
    /// The paper's MakerGear M2: 200 × 250 mm bed, 200 mm high, 0.4 mm nozzle.
    fn default() -> Self {
        Printer {
            bed: Bed::default(),
            max_height_mm: d_height(),
            nozzle_mm: d_nozzle(),
            margin_mm: d_margin(),
            elephant_foot_mm: 0.0,
        }
    }
}

/// The bed's printable shape.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum Bed {
    /// `[width, depth]` in mm.
    Rectangle([f64; 2]),
    /// Diameter in mm.
    Circle(f64),
}

impl Default for Bed {
    fn default() -> Self {
        Bed::Rectangle([200.0, 250.0])
    }
}

fn d_height() -> f64 {
    200.0
}
fn d_nozzle() -> f64 {
    0.4
}
fn d_margin() -> f64 {
    5.0
}
