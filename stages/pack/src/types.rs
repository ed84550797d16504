//! What the pack stage hands on: the print sessions, the pieces left out and
//! the figures.

use geo_types::MultiPolygon;
use serde::{Deserialize, Serialize};

/// Where one piece lies on the bed: `bed = R(angle)·p + translate` for a
/// point `p` of the piece in model mm, `R` the rotation about the z axis
/// through the model origin (counter-clockwise seen from above).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// The piece's code.
    pub code: String,
    /// Rotation about z (degrees, counter-clockwise).
    pub angle_deg: f64,
    /// Translation after the rotation (mm); z drops the piece's lowest point to 0.
    pub translate: [f64; 3],
    /// The piece's footprint on the bed (bed coordinates, mm).
    pub footprint: MultiPolygon<f64>,
}

/// One print session: one material, one plate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Session {
    /// 1-based number of the session.
    pub index: usize,
    /// The material printed.
    pub material: String,
    /// The material's colour (sRGB).
    pub color: [u8; 3],
    /// File name stem, e.g. `01-pla-blue`: the two-digit index and the material's slug.
    pub file_stem: String,
    /// The pieces on the plate, in placement order.
    pub placements: Vec<Placement>,
    /// Footprint area of the pieces over the bed's area.
    pub bed_fill: f64,
    /// Volume of the pieces (mm³).
    pub volume_mm3: f64,
    /// Estimated filament (g), supports included.
    pub filament_g: f64,
    /// Estimated filament (m of the filament diameter).
    pub filament_m: f64,
    /// Estimated print time (minutes), setup included.
    pub print_minutes: f64,
    /// Height of the tallest piece (mm).
    pub height_mm: f64,
}

/// A piece that is in no session, and why.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Unplaced {
    /// The piece's code.
    pub code: String,
    /// Why it was not placed.
    pub reason: String,
}

/// The figures of one material.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MaterialCount {
    /// The material.
    pub material: String,
    /// Pieces placed.
    pub pieces: usize,
    /// Sessions.
    pub sessions: usize,
    /// The number of its first session (they follow on; 0 if none).
    pub first_session: usize,
    /// Estimated filament (g).
    pub filament_g: f64,
    /// Filament to buy (kg): the estimate and the margin, rounded up to 0.1 kg.
    pub buy_kg: f64,
    /// Estimated print time (minutes).
    pub print_minutes: f64,
}

/// The stage's figures.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PackSummary {
    /// Print sessions.
    pub sessions: usize,
    /// Pieces placed.
    pub pieces: usize,
    /// Sessions if every piece were printed alone (= pieces placed).
    pub one_piece_per_session: usize,
    /// `1 − sessions / one_piece_per_session` (0 when nothing is placed).
    pub session_reduction: f64,
    /// Pieces in no session.
    pub unplaced: usize,
    /// Estimated filament of all sessions (g).
    pub filament_g: f64,
    /// Estimated filament of all sessions (m).
    pub filament_m: f64,
    /// Estimated print time of all sessions (minutes).
    pub print_minutes: f64,
    /// Per material, in order of first appearance in the design output.
    pub per_material: Vec<MaterialCount>,
    /// What the shells on pillars save against solid base pieces, if any
    /// piece is one.
    pub shells: Option<ShellSavings>,
    /// Pieces that alone take longer than the longest session allowed: each
    /// is its own session.
    pub long_pieces: Vec<String>,
}

/// Shells on pillars against the solid base pieces they replace, estimated
/// alike (each piece by itself: no session setup or layer changes).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ShellSavings {
    /// Base pieces built as shells.
    pub shells: usize,
    /// Pillars under them.
    pub pillars: usize,
    /// Filament (g) and print time (minutes) of the solid pieces.
    pub solid_g: f64,
    /// See `solid_g`.
    pub solid_minutes: f64,
    /// Filament (g) and print time (minutes) of the shells and pillars.
    pub shelled_g: f64,
    /// See `shelled_g`.
    pub shelled_minutes: f64,
}

/// The output of the pack stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Packed {
    /// The sessions, materials in order of first appearance, then as packed.
    pub sessions: Vec<Session>,
    /// Pieces not placed (failed mesh check, too tall, too large), with why.
    pub unplaced: Vec<Unplaced>,
    /// The figures.
    pub summary: PackSummary,
}
