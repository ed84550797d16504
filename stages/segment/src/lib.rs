//! The segment stage (paper section 5): every feature of a layer is cut on
//! its own local square grid into pieces that fit the printer's bed, the
//! grid's rotation and translation chosen by an exhaustive search for the
//! lowest cost `Σ 1/a_i`, then neighbouring pieces are merged while they
//! still fit.
//!
//! * `unit.rs` — the features of a layer and one feature's grid, cut and pieces,
//! * `search.rs` — the configurations and the parallel search,
//! * `cost.rs` — the cost of one configuration without cutting,
//! * `cut.rs` — the exact cut of the chosen configuration, adjacency,
//! * `merge.rs` — post-processing (section 5.2) over the connectivity graph,
//! * `necks.rs` — pieces the fit offset would part, split,
//! * `code.rs` — one body per piece, and the pieces' codes,
//! * `fit.rs` — fit tests and placement on the bed,
//! * `slivers.rs` — thin and small parts of a layer given to a neighbour,
//! * `svg.rs` — the picture of the cut.
//!
//! Choices: a *feature* is a connected part of a layer (features of one
//! class that touch are one; the separate parts of a multipolygon or of a
//! road network are separate), each with its own grid
//! ([`GridMode::Feature`], the paper's local grids); [`GridMode::Layer`]
//! places one grid per layer instead. Cells are the largest square in the
//! bed less margin (rectangle: its shorter side; circle: diameter/√2).
//! Rotations `k·(π/2)/d`, `k = 0..d` (a square grid repeats every π/2; the
//! default d = 18 is every 5°, 30° and 60° included), translations
//! `(a/m, b/m)`, `a, b = 0..m`; configuration 0 is the plain grid at the
//! feature's corner. The cost counts the connected components inside each
//! cell (the physical parts). A feature whose convex hull fits the bed less
//! margin (rotation allowed) is not cut. Whole feature polygons below
//! `min_printable_area_mm2` are dropped and counted. Every piece is one
//! connected polygon.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod code;
mod cost;
mod cut;
mod fit;
mod geom;
mod layers;
mod merge;
mod necks;
mod search;
mod slivers;
mod svg;
mod unit;

pub use fit::Fit;
pub use layers::{run, SegmentOutput};
pub use search::{rotations, Grid};
pub use svg::svg;

use geo_types::MultiPolygon;
use geom::{from_multi, multi_area, Rings};
use landscaper_model::config::Bed;
use landscaper_model::ProgressSink;
use serde::{Deserialize, Serialize};

/// Format version of [`Segmented`]; bump when the output changes.
pub const VERSION: u32 = 8;

/// Parameters of the stage.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SegParams {
    /// The printer's bed, mm.
    pub bed: Bed,
    /// Kept free along the bed's edge, mm.
    pub margin_mm: f64,
    /// Rotations searched in `[0, π/2)`: every `90°/rotations` (default 18,
    /// every 5°; the paper searched d = 10 in `[0, π/4]`).
    pub rotations: u32,
    /// Translations searched along each grid axis in `[0, 1)` (paper: m = 10).
    pub translations: u32,
    /// Whole feature polygons smaller than this are dropped (and counted), mm².
    pub min_printable_area_mm2: f64,
    /// Per named layer, its minimum printed width and its clearance (mm):
    /// [`run`] removes the parts of the layer narrower than their sum
    /// before cutting it, and the parts of each piece that would print
    /// narrower after giving up half the clearance. Layers not named keep
    /// all their parts.
    #[serde(default)]
    pub min_width_mm: std::collections::BTreeMap<String, [f64; 2]>,
    /// Named layers that keep their outline: they take no slivers of their
    /// neighbours (buildings).
    #[serde(default)]
    pub keep_outline: std::collections::BTreeSet<String>,
    /// A local grid per feature (default) or one grid per layer.
    #[serde(default)]
    pub grid: GridMode,
    /// Also segment in the other [`GridMode`] and report its cost and
    /// pieces in [`LayerSummary::other`] (about doubles the search).
    #[serde(default)]
    pub compare: bool,
}

/// Where the grids are placed: the config's own type.
pub use landscaper_model::config::GridMode;

impl Default for SegParams {
    /// The paper's printer (MakerGear M2: 200 × 250 mm bed, 5 mm margin) and
    /// the config's defaults: 18 rotations × 10 × 10 translations, 1 mm²
    /// smallest printable part, a grid per feature.
    fn default() -> Self {
        SegParams {
            bed: Bed::Rectangle([200.0, 250.0]),
            margin_mm: 5.0,
            rotations: 18,
            translations: 10,
            min_printable_area_mm2: 1.0,
            min_width_mm: Default::default(),
            keep_outline: Default::default(),
            grid: GridMode::Feature,
            compare: false,
        }
    }
}

/// One layer to segment: a feature class's area or the base.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Layer {
    /// Class name, or "base".
    pub name: String,
    /// Short layer code, unique in the model (e.g. "W", "B"); starts piece codes.
    pub code: String,
    /// The layer's footprint in model mm: valid, outer rings counter-clockwise,
    /// holes clockwise (orientation is normalised anyway).
    pub area: MultiPolygon<f64>,
}

/// One printable piece: one connected polygon.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Piece {
    /// `<layer code><feature>-C<col>R<row>` of the home cell (the cell of
    /// the piece's largest part; columns and rows count from 1 at the
    /// feature's first cell), with a suffix `b`, `c`, … when a cell is home
    /// to several pieces. The feature number is left out when the layer has
    /// one feature, and the cell when the feature was not cut and is one
    /// piece (`BU17`).
    pub code: String,
    /// Index of the layer in the input.
    pub layer: usize,
    /// The feature's number in its layer, from 1, in reading order (top to
    /// bottom by the feature's centroid, then left to right).
    pub feature: u32,
    /// The home cell's column and row, from 1.
    pub home: [i32; 2],
    /// Whether the feature was not cut.
    pub whole: bool,
    /// The grid cells `[i, j]` the piece was made of, sorted (grid indices).
    pub cells: Vec<[i32; 2]>,
    /// Footprint in model mm: one polygon.
    pub area: MultiPolygon<f64>,
    /// Area in mm².
    pub area_mm2: f64,
    /// How it lies on the bed.
    pub fits: Fit,
}

/// The grid of one feature that was cut.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FeatureGrid {
    /// The feature's number in its layer (see [`Piece::feature`]).
    pub feature: u32,
    /// The feature's area in cell units.
    pub area_cells: f64,
    /// The chosen grid rotation, radians.
    pub rotation: f64,
    /// The chosen translation, cell units.
    pub translation: [f64; 2],
    /// The grid's origin in the rotated frame, mm (see [`Grid`]).
    pub grid_origin: [f64; 2],
    /// The lowest grid cell index used, per axis (column and row 1 in codes).
    pub first_cell: [i32; 2],
    /// `Σ 1/a_i` of the chosen configuration, before merging.
    pub cost: f64,
    /// The cost of the plain grid (r = 0, t = 0).
    pub plain_cost: f64,
    /// `⌈A⌉² / A`.
    pub lower_bound: f64,
    /// Pieces straight from the cut.
    pub pieces_before_merge: usize,
    /// Pieces after merging.
    pub pieces: usize,
}

/// The figures of a layer segmented in the other [`GridMode`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct OtherMode {
    /// The mode.
    pub grid: GridMode,
    /// `Σ 1/a_i` before merging.
    pub cost: f64,
    /// Pieces after merging (before [`run`] removes thin parts and splits
    /// what the fit offset would part, which the chosen mode's count
    /// includes).
    pub pieces: usize,
    /// Grids placed (features cut).
    pub grids: usize,
}

/// What happened to one layer.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LayerSummary {
    /// The layer's name.
    pub name: String,
    /// Area in cell units (mm² / cell²), after dropping unprintable features.
    pub area_cells: f64,
    /// Whether no feature of the layer was cut (each fits the bed as it is).
    pub whole: bool,
    /// The grid mode it was segmented in.
    pub grid: GridMode,
    /// Its features (connected parts in [`GridMode::Feature`], else 1).
    pub features: usize,
    /// The grids of the features that were cut (none: every feature fits
    /// the bed as it is).
    pub grids: Vec<FeatureGrid>,
    /// `Σ 1/a_i` of the chosen configurations (and of the uncut features'
    /// pieces), before merging.
    pub cost: f64,
    /// The cost of the plain grids (r = 0, t = 0).
    pub plain_cost: f64,
    /// `Σ ⌈A⌉² / A` over the features.
    pub lower_bound: f64,
    /// `cost / lower_bound` (1 is optimal).
    pub cost_ratio: f64,
    /// Pieces straight from the cut.
    pub pieces_before_merge: usize,
    /// Pieces after merging (each one body).
    pub pieces: usize,
    /// The smallest final piece, mm².
    pub smallest_piece_mm2: f64,
    /// Configurations searched (0 when no feature was cut).
    pub configurations: usize,
    /// Feature polygons dropped as smaller than the printable minimum.
    pub dropped_components: usize,
    /// Parts of the layer removed by [`run`] as narrower than its minimum
    /// width (necks, slivers at the region's edge), and their area in mm².
    #[serde(default)]
    pub thin_parts: usize,
    /// See `thin_parts`.
    #[serde(default)]
    pub thin_mm2: f64,
    /// Parts of the layer (too thin or too small) given to the neighbouring
    /// layer they shared the longest boundary with, and their area in mm².
    #[serde(default)]
    pub merged_parts: usize,
    /// See `merged_parts`.
    #[serde(default)]
    pub merged_mm2: f64,
    /// The same layer in the other grid mode, when asked for
    /// ([`SegParams::compare`]).
    #[serde(default)]
    pub other: Option<OtherMode>,
}

/// The stage's output.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Segmented {
    /// All pieces, layer by layer, by home cell, then by decreasing area.
    pub pieces: Vec<Piece>,
    /// One summary per input layer, in input order.
    pub layers: Vec<LayerSummary>,
    /// The grid cell side, mm.
    pub cell_mm: f64,
}

/// Why segmentation failed.
#[derive(Debug, thiserror::Error)]
pub enum SegError {
    /// The printer or search parameters make no sense.
    #[error("invalid segmentation parameters: {0}")]
    InvalidParams(String),
    /// A layer has a non-finite coordinate.
    #[error("layer {0:?} has a coordinate that is not a finite number")]
    NonFinite(String),
    /// Internal: a piece was made that does not fit the bed.
    #[error("piece {0} does not fit the bed (this is a bug)")]
    DoesNotFit(String),
}

fn printable(p: &SegParams) -> Result<(fit::Printable, f64), SegError> {
    let bad = |m: &str| Err(SegError::InvalidParams(m.to_string()));
    if !(p.margin_mm.is_finite() && p.margin_mm >= 0.0) {
        return bad("margin_mm must be a finite number ≥ 0");
    }
    if p.rotations == 0 || p.translations == 0 {
        return bad("rotations and translations must be at least 1");
    }
    if !p.min_printable_area_mm2.is_finite() {
        return bad("the minimum printable area must be finite");
    }
    let m2 = 2.0 * p.margin_mm;
    match p.bed {
        Bed::Rectangle([w, d]) => {
            let (w, d) = (w - m2, d - m2);
            if !(w.is_finite() && d.is_finite() && w > 0.0 && d > 0.0) {
                return bad("the bed less twice the margin must have positive width and depth");
            }
            Ok((fit::Printable::Rect(w, d), w.min(d)))
        }
        Bed::Circle(dia) => {
            let dia = dia - m2;
            if !(dia.is_finite() && dia > 0.0) {
                return bad("the bed's diameter less twice the margin must be positive");
            }
            Ok((fit::Printable::Circle(dia), dia / std::f64::consts::SQRT_2))
        }
    }
}

/// The side of the grid cells (mm): the largest square in the bed less
/// its margin.
pub fn cell_mm(p: &SegParams) -> Result<f64, SegError> {
    printable(p).map(|(_, cell)| cell)
}

/// Segments every layer, each feature on its own grid (or each layer on one,
/// see [`GridMode`]). Deterministic: the same input gives identical output.
pub fn segment(layers: &[Layer], p: &SegParams, progress: &dyn ProgressSink) -> Result<Segmented, SegError> {
    let (area, cell) = printable(p)?;
    let prepared: Vec<(Vec<Rings>, usize)> = layers.iter().map(|l| unit::prepare(l, p)).collect::<Result<_, _>>()?;
    let modes = if p.compare { vec![p.grid, p.grid.other()] } else { vec![p.grid] };
    let units: Vec<Vec<Vec<unit::Unit>>> =
        modes.iter().map(|&m| prepared.iter().map(|(polys, _)| unit::units(polys, m, area)).collect()).collect();
    let total: u64 = units.iter().flatten().flatten().map(|u| unit::configurations(u, p)).sum();
    progress.phase("segment", total);
    let ctx = unit::Ctx { area, cell, p, progress };
    let mut done: Vec<Vec<Vec<unit::Done>>> = units.iter().map(|u| unit::run_all(u, &ctx)).collect::<Result<_, _>>()?;
    let other = if done.len() > 1 { done.pop() } else { None };
    let chosen = done.pop().unwrap_or_default();
    let features: Vec<usize> = units[0].iter().map(|u| u.len()).collect();
    let mut pieces = Vec::new();
    let mut summaries = Vec::new();
    for (li, (l, d)) in layers.iter().zip(chosen).enumerate() {
        let mut s = summarise(l, p.grid, &d, prepared[li].1, multi_area(&prepared[li].0) / (cell * cell));
        s.other = other.as_ref().map(|o| other_mode(p.grid.other(), &o[li]));
        if prepared[li].1 > 0 {
            tracing::warn!(layer = %l.name, dropped = prepared[li].1, "dropped features smaller than the printable minimum");
        }
        pieces.extend(d.into_iter().flat_map(|d| d.pieces));
        summaries.push(s);
    }
    let mut pieces = code::split_bodies(pieces, area, p.margin_mm)?;
    code::assign(&mut pieces, layers, &features);
    let mut out = Segmented { pieces, layers: summaries, cell_mm: cell };
    recount(&mut out);
    Ok(out)
}

/// What happened to one layer of `a` cells' area whose features gave `d`.
fn summarise(l: &Layer, mode: GridMode, d: &[unit::Done], dropped: usize, a: f64) -> LayerSummary {
    let cost: f64 = d.iter().map(|d| d.cost).sum();
    let lower: f64 = d.iter().map(|d| d.lower).sum();
    LayerSummary {
        name: l.name.clone(),
        area_cells: a,
        whole: d.iter().all(|d| d.grid.is_none()),
        grid: mode,
        features: d.len(),
        grids: d.iter().filter_map(|d| d.grid.clone()).collect(),
        cost,
        plain_cost: d.iter().map(|d| d.plain).sum(),
        lower_bound: lower,
        cost_ratio: if lower > 0.0 { cost / lower } else { 1.0 },
        pieces_before_merge: d.iter().map(|d| d.raw).sum(),
        pieces: 0,
        smallest_piece_mm2: 0.0,
        configurations: d.iter().map(|d| d.configs).sum(),
        dropped_components: dropped,
        thin_parts: 0,
        thin_mm2: 0.0,
        merged_parts: 0,
        merged_mm2: 0.0,
        other: None,
    }
}

/// The figures of a layer in the other mode.
fn other_mode(grid: GridMode, d: &[unit::Done]) -> OtherMode {
    OtherMode {
        grid,
        cost: d.iter().map(|d| d.cost).sum(),
        pieces: d.iter().map(|d| d.pieces.iter().map(|p| p.area.0.len()).sum::<usize>()).sum(),
        grids: d.iter().filter(|d| d.grid.is_some()).count(),
    }
}

/// Sets the piece counts and smallest areas of the layers and their grids
/// from the pieces.
pub(crate) fn recount(s: &mut Segmented) {
    for (li, l) in s.layers.iter_mut().enumerate() {
        let own = || s.pieces.iter().filter(move |p| p.layer == li);
        l.pieces = own().count();
        l.smallest_piece_mm2 = own().map(|p| p.area_mm2).reduce(f64::min).unwrap_or(0.0);
        for g in &mut l.grids {
            g.pieces = own().filter(|p| p.feature == g.feature).count();
        }
    }
}

/// The pieces as `(code, layer name, footprint in model mm)`, for GeoJSON
/// output by the caller (who converts mm to lon/lat).
pub fn pieces_as_polygons(layers: &[Layer], s: &Segmented) -> Vec<(String, String, MultiPolygon<f64>)> {
    s.pieces
        .iter()
        .map(|p| {
            let name = layers.get(p.layer).map(|l| l.name.clone()).unwrap_or_default();
            (p.code.clone(), name, p.area.clone())
        })
        .collect()
}

/// Only for tests and benchmarks: the cost of one configuration as the
/// search evaluates it.
#[doc(hidden)]
pub fn configuration_cost(layer: &MultiPolygon<f64>, cell: f64, rotation: f64, t: [f64; 2]) -> f64 {
    let polys = from_multi(layer);
    let (prep, _) = search::prepare(&polys, rotation, cell);
    cost::cost(&prep, t).cost
}

/// Only for tests: the cost `Σ cell²/a` of the exact cut of one configuration.
#[doc(hidden)]
pub fn cut_cost(layer: &MultiPolygon<f64>, cell: f64, rotation: f64, t: [f64; 2]) -> f64 {
    let polys = from_multi(layer);
    let (_, origin) = search::prepare(&polys, rotation, cell);
    let grid = Grid { rotation, translation: t, origin, cell_mm: cell };
    cut::cut(&polys, &grid).iter().map(|r| r.area / (cell * cell)).filter(|&a| a > cost::SLIVER).map(|a| 1.0 / a).sum()
}
