//! What the design stage hands on: the pieces (their solids, what they
//! are, how they lie for printing), the stage's figures, and its parameters.

use std::collections::BTreeMap;

use geo_types::MultiPolygon;
use serde::{Deserialize, Serialize};

use crate::codes::LabelParams;
use crate::kernel::measure::Measures;
use crate::kernel::solid::Solid;
use crate::shell::PillarParams;

/// How one layer is printed and built.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LayerStyle {
    /// The layer's name (as in the segment stage's layers).
    pub name: String,
    /// The material (filament) name, e.g. "PLA blue".
    pub material: String,
    /// The colour (sRGB).
    pub color: [u8; 3],
    /// Thickness of the layer's pieces (mm); unused for the base.
    pub thickness_mm: f64,
    /// Depth of the layer's bed in the base (mm); unused for the base.
    pub indent_mm: f64,
    /// The layer's own total clearance (mm), instead of the model's
    /// `fit_offset_mm`; unused for the base.
    pub clearance_mm: Option<f64>,
    /// The narrowest the layer's pieces print (mm): islands of a footprint
    /// smaller than a square of this side are crumbs; unused for the base.
    pub min_width_mm: f64,
}

impl LayerStyle {
    /// The layer's total clearance (mm) in a model whose own is `global`.
    pub fn clearance(&self, global: f64) -> f64 {
        self.clearance_mm.unwrap_or(global)
    }

    /// A style with the default thickness (1 mm), indent (0.6 mm), the
    /// model's clearance and a 0.8 mm minimum width.
    pub fn new(name: &str, material: &str, color: [u8; 3]) -> LayerStyle {
        LayerStyle {
            name: name.into(),
            material: material.into(),
            color,
            thickness_mm: 1.0,
            indent_mm: 0.6,
            clearance_mm: None,
            min_width_mm: 0.8,
        }
    }
}

/// Parameters of the design stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignParams {
    /// Total clearance (mm) between two things that meet: a layer piece and
    /// its bed wall, two neighbouring pieces, two base pieces at a cut, a
    /// pillar and its socket. Each of the two gives up half. A layer's own
    /// [`LayerStyle::clearance_mm`] replaces it for that layer's pieces and beds.
    pub fit_offset_mm: f64,
    /// Footprint islands of layer pieces with less volume than this (mm³)
    /// are crumbs: removed with their beds and counted.
    pub min_volume_mm3: f64,
    /// Styles by layer name; every layer of the segment output needs one.
    pub styles: Vec<LayerStyle>,
    /// The printer's maximum height (mm): taller pieces are reported.
    pub max_height_mm: f64,
    /// The printer's bed (mm): pieces whose footprint does not fit in its
    /// diagonal are reported.
    pub bed: [f64; 2],
    /// The thinnest a piece may be anywhere (mm).
    pub min_thickness_mm: f64,
    /// The thinnest wall of base (mm) left at the terrain between two beds;
    /// beds closer than that merge into one. Only with a fit offset (without
    /// one the beds are the layers' areas).
    pub min_bed_wall_mm: f64,
    /// How piece codes are engraved into the bottoms; `None`: not at all.
    pub labels: Option<LabelParams>,
    /// Shells on pillars for tall base pieces.
    pub pillars: PillarParams,
    /// The title plate's layer and text, if the model has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub title: Option<TitlePlate>,
    /// How the trees of the forest layers print (none: no layer has trees).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trees: Option<crate::trees::TreeStyle>,
    /// How the buildings print at their heights with roofs (none: flat
    /// layers of their thickness).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roofs: Option<crate::roofs::RoofStyle>,
}

/// What the title plate says and how it is engraved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TitlePlate {
    /// The plate's layer name.
    pub layer: String,
    /// The lines, top to bottom; a north arrow follows the second.
    pub lines: Vec<String>,
    /// Letter height (mm).
    pub letter_mm: f64,
    /// Stroke width (mm).
    pub stroke_mm: f64,
    /// How deep the letters are cut (mm).
    pub depth_mm: f64,
}

/// The layer name of pillars: their own step in the assembly guide, before
/// the base they carry.
pub const PILLAR_LAYER: &str = "pillars";

/// What a piece is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PieceKind {
    /// A solid piece: a layer piece, or a base piece from z = 0 up.
    Solid,
    /// A base piece printed as a thin shell (paper §7.2).
    Shell,
    /// A pillar carrying a shell; its code is the shell's and `-P<n>`.
    Pillar,
}

/// The solid base piece a shell and its pillars replace.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Replaced {
    /// Its volume (mm³).
    pub volume_mm3: f64,
    /// Its measures, for print estimates.
    pub measures: Measures,
}

/// Where and how a piece's code is engraved into its bottom.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Engraving {
    /// Letter height (mm).
    pub height_mm: f64,
    /// Stroke width (mm).
    pub stroke_mm: f64,
    /// The lines the code is written on (one or two).
    pub lines: Vec<String>,
    /// The centre of the letters (model mm).
    pub centre: [f64; 2],
    /// Their direction (degrees, counter-clockwise, as read from below).
    pub angle_deg: f64,
}

/// One printable piece.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignedPiece {
    /// The piece's code (from the segment stage).
    pub code: String,
    /// Its layer's name.
    pub layer: String,
    /// Its layer's material.
    pub material: String,
    /// Its layer's colour.
    pub color: [u8; 3],
    /// The closed solid in model mm (one shell per footprint island).
    pub solid: Solid,
    /// Bounding box extents `[x, y, z]` (mm).
    pub size_mm: [f64; 3],
    /// Enclosed volume (mm³).
    pub volume_mm3: f64,
    /// The offset footprint actually extruded.
    pub footprint: MultiPolygon<f64>,
    /// How much more than the fit offset (mm) some island of the footprint
    /// was shrunk so that a point where its boundary touched itself opens
    /// (0 for almost every piece; at most 0.04 mm).
    pub pinch_shrink_mm: f64,
    /// The code as it is engraved into the bottom, if it is.
    pub label: Option<Engraving>,
    /// Solid, shell or pillar.
    pub kind: PieceKind,
    /// For a shell: the solid base piece it and its pillars replace.
    pub replaces: Option<Replaced>,
    /// For a pillar: the piece as it is printed, lying on its side (so its
    /// length is limited by the bed, not the printer's height).
    pub lying: Option<Box<Lying>>,
}

/// A piece turned to lie on its side for printing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lying {
    /// The solid as printed (lowest point at z = 0).
    pub solid: Solid,
    /// Its shadow on the bed.
    pub footprint: MultiPolygon<f64>,
}

impl DesignedPiece {
    /// The solid and its shadow on the bed as the piece is printed: lying
    /// down for a pillar, else as it sits in the model.
    pub fn printed(&self) -> (&Solid, &MultiPolygon<f64>) {
        match &self.lying {
            Some(l) => (&l.solid, &l.footprint),
            None => (&self.solid, &self.footprint),
        }
    }
}

/// A piece left out, and why.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SkippedPiece {
    /// The piece's code.
    pub code: String,
    /// Why it was left out.
    pub reason: String,
}

/// The stage's figures.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DesignSummary {
    /// Pieces built per layer name.
    pub pieces_per_layer: BTreeMap<String, usize>,
    /// Triangles of all pieces.
    pub triangles: usize,
    /// Volume (mm³) per material.
    pub volume_per_material: BTreeMap<String, f64>,
    /// Pieces left out on purpose: crumbs (nothing printable left after the
    /// offset); their beds are not cut.
    pub skipped: Vec<SkippedPiece>,
    /// Per layer: islands of kept pieces dropped as crumbs, and the area
    /// (mm², before the offset) of all crumbs, whole pieces included.
    pub crumbs_per_layer: BTreeMap<String, (usize, f64)>,
    /// Footprint slivers (< 0.01 mm²) dropped after offsetting.
    pub slivers_dropped: usize,
    /// Codes of pieces taller than the printer's maximum height.
    pub too_tall: Vec<String>,
    /// Codes of pieces whose footprint is larger than the bed's diagonal.
    pub too_wide: Vec<String>,
    /// Pieces the mesh checker does not find closed and manifold, and what
    /// it found. Known cause: two beds of the same indent touching at a
    /// single vertex (the base then touches itself along a vertical edge).
    pub not_manifold: Vec<SkippedPiece>,
    /// Pieces whose code is not engraved, and why.
    pub not_engraved: Vec<SkippedPiece>,
    /// Base pieces built as shells on pillars.
    pub shells: usize,
    /// Pillars under them.
    pub pillars: usize,
    /// Volume (mm³) of the solid base pieces the shells replace, and of the
    /// shells and their pillars.
    pub shelled_volume_mm3: [f64; 2],
    /// Base pieces that were to be shells (tall enough, or too tall for the
    /// printer) but stay solid, and why.
    pub not_shelled: Vec<SkippedPiece>,
    /// Trees printed as cones.
    pub trees: usize,
    /// Of them, crowns shrunk to fit inside their piece (at a cut or the
    /// fit offset).
    pub trees_shrunk: usize,
    /// Crowns inside a piece left out: no room for the minimum crown.
    pub trees_left_out: usize,
    /// Triangles of the pieces with trees.
    pub tree_piece_triangles: usize,
    /// Building pieces' islands standing at their buildings' heights.
    pub buildings_raised: usize,
    /// Triangles of the building pieces.
    pub building_piece_triangles: usize,
}

/// The output of the design stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Designed {
    /// The pieces, in the segment stage's order (skipped ones left out).
    pub pieces: Vec<DesignedPiece>,
    /// The figures.
    pub summary: DesignSummary,
}
