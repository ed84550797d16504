//! The segment stage (paper section 5): every layer is cut on its own local
//! square grid into pieces that fit the printer's bed, the grid's rotation
//! and translation chosen by an exhaustive search for the lowest cost
//! `Σ 1/a_i`, then neighbouring pieces are merged while they still fit.
//!
//! * `search.rs` — the configurations and the parallel search,
//! * `cost.rs` — the cost of one configuration without cutting,
//! * `cut.rs` — the exact cut of the chosen configuration, adjacency,
//! * `merge.rs` — post-processing (section 5.2) and grouping of small pieces,
//! * `fit.rs` — fit tests and placement on the bed,
//! * `slivers.rs` — thin and small parts of a layer given to a neighbour,
//! * `svg.rs` — the picture of the cut.
//!
//! Choices: cells are the largest square in the bed less margin (rectangle:
//! its shorter side; circle: diameter/√2). Rotations `k·(π/4)/(d−1)`,
//! `k = 0..d` (both ends of `[0, π/4]`), translations `(a/m, b/m)`,
//! `a, b = 0..m`; configuration 0 is the plain grid at the layer's corner.
//! The cost counts the connected components inside each cell (the physical
//! parts). A layer whose convex hull fits the bed less margin (rotation
//! allowed) is not cut. Whole feature polygons below `min_printable_area_mm2`
//! are dropped and counted.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod cost;
mod cut;
mod fit;
mod geom;
mod layers;
mod merge;
mod search;
mod slivers;
mod svg;

pub use fit::Fit;
pub use layers::{run, SegmentOutput};
pub use search::{rotations, Grid};
pub use svg::svg;

use geo_types::MultiPolygon;
use geom::{from_multi, rings_area, to_multi, Rings};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;
use landscaper_model::config::Bed;
use landscaper_model::ProgressSink;
use serde::{Deserialize, Serialize};

/// Format version of [`Segmented`]; bump when the output changes.
pub const VERSION: u32 = 6;

/// Parameters of the stage.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SegParams {
    /// The printer's bed, mm.
    pub bed: Bed,
    /// Kept free along the bed's edge, mm.
    pub margin_mm: f64,
    /// Rotations searched in `[0, π/4]` (paper: d = 10).
    pub rotations: u32,
    /// Translations searched along each grid axis in `[0, 1)` (paper: m = 10).
    pub translations: u32,
    /// Pieces are merged or grouped until at least this large, unless the
    /// feature itself is smaller, mm².
    pub min_piece_area_mm2: f64,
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
}

impl Default for SegParams {
    /// The paper's printer (MakerGear M2: 200 × 250 mm bed, 5 mm margin) and
    /// the config's defaults: 10 rotations × 10 × 10 translations, 25 mm²
    /// smallest piece, 1 mm² smallest printable part.
    fn default() -> Self {
        SegParams {
            bed: Bed::Rectangle([200.0, 250.0]),
            margin_mm: 5.0,
            rotations: 10,
            translations: 10,
            min_piece_area_mm2: 25.0,
            min_printable_area_mm2: 1.0,
            min_width_mm: Default::default(),
            keep_outline: Default::default(),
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

/// One printable piece.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Piece {
    /// `<layer code>-C<col>R<row>` of the home cell (the cell of the piece's
    /// largest part; columns and rows count from 1 at the layer's first cell),
    /// with a suffix `b`, `c`, … when a cell is home to several pieces.
    pub code: String,
    /// Index of the layer in the input.
    pub layer: usize,
    /// The grid cells `[i, j]` the piece was made of, sorted (grid indices;
    /// the code's column is `i − first_cell[0] + 1`).
    pub cells: Vec<[i32; 2]>,
    /// Footprint in model mm: normally one polygon; several for a group of
    /// small features of one cell.
    pub area: MultiPolygon<f64>,
    /// Area in mm².
    pub area_mm2: f64,
    /// How it lies on the bed.
    pub fits: Fit,
}

/// What happened to one layer.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LayerSummary {
    /// The layer's name.
    pub name: String,
    /// Area in cell units (mm² / cell²), after dropping unprintable features.
    pub area_cells: f64,
    /// Whether the layer fits the bed as it is and was not cut.
    pub whole: bool,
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
    /// `cost / lower_bound` (1 is optimal).
    pub cost_ratio: f64,
    /// Pieces straight from the cut.
    pub pieces_before_merge: usize,
    /// Pieces after merging and grouping.
    pub pieces: usize,
    /// The smallest final piece, mm².
    pub smallest_piece_mm2: f64,
    /// Configurations searched (0 for a whole layer).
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
    if !(p.min_piece_area_mm2.is_finite() && p.min_printable_area_mm2.is_finite()) {
        return bad("minimum areas must be finite");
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

/// Segments every layer. Deterministic: the same input gives identical output.
pub fn segment(layers: &[Layer], p: &SegParams, progress: &dyn ProgressSink) -> Result<Segmented, SegError> {
    let (area, cell) = printable(p)?;
    let mut prepared: Vec<(Vec<Rings>, usize, bool)> = Vec::new();
    let mut total = 0u64;
    for l in layers {
        let finite = l.area.0.iter().all(|poly| {
            std::iter::once(poly.exterior())
                .chain(poly.interiors())
                .all(|r| r.0.iter().all(|c| c.x.is_finite() && c.y.is_finite()))
        });
        if !finite {
            return Err(SegError::NonFinite(l.name.clone()));
        }
        let all = from_multi(&l.area);
        let n = all.len();
        let keep: Vec<Rings> = all
            .into_iter()
            .filter(|r| rings_area(r) >= p.min_printable_area_mm2.max(0.0) && rings_area(r) > 0.0)
            .collect();
        let dropped = n - keep.len();
        let h = landscaper_geom::convex_hull(keep.iter().flat_map(|r| r[0].iter().copied()));
        let whole = fit::fits(&h, area);
        if !whole {
            total += (search::rotations(p.rotations).len() * (p.translations as usize).pow(2)) as u64;
        }
        prepared.push((keep, dropped, whole));
    }
    progress.phase("segment", total);
    let mut pieces = Vec::new();
    let mut summaries = Vec::new();
    for (li, (l, (polys, dropped, whole))) in layers.iter().zip(prepared).enumerate() {
        let (ps, s) = one_layer(li, l, &polys, whole, dropped, area, cell, p, progress)?;
        pieces.extend(ps);
        summaries.push(s);
    }
    Ok(Segmented { pieces, layers: summaries, cell_mm: cell })
}

/// Cuts (unless `whole`), merges and codes one layer.
#[allow(clippy::too_many_arguments)]
fn one_layer(
    li: usize,
    l: &Layer,
    polys: &[Rings],
    whole: bool,
    dropped: usize,
    area: fit::Printable,
    cell: f64,
    p: &SegParams,
    progress: &dyn ProgressSink,
) -> Result<(Vec<Piece>, LayerSummary), SegError> {
    let c2 = cell * cell;
    let total = geom::multi_area(polys);
    let c = if whole { uncut(polys, cell) } else { cut_layer(polys, cell, p, progress) };
    let adj = if whole { Vec::new() } else { cut::adjacency(&c.raw, cell) };
    let groups = merge::merge(&c.raw, &adj, area, p.min_piece_area_mm2);
    let raw = &c.raw;
    let first = [raw.iter().map(|r| r.cell[0]).min().unwrap_or(0), raw.iter().map(|r| r.cell[1]).min().unwrap_or(0)];
    let out = build_pieces(li, l, &c, &groups, first, area, p.margin_mm)?;
    let summary = summarise(l, whole, dropped, total / c2, &c, first, &out);
    if dropped > 0 {
        tracing::warn!(layer = %l.name, dropped, "dropped features smaller than the printable minimum");
    }
    Ok((out, summary))
}

/// A layer cut on its chosen grid.
struct LayerCut {
    /// The chosen grid.
    grid: Grid,
    /// The pieces of the cut.
    raw: Vec<cut::RawPiece>,
    /// `Σ 1/a_i` of the chosen grid, and of the plain one.
    cost: f64,
    /// See `cost`.
    plain: f64,
    /// Configurations searched.
    configs: usize,
}

/// A layer that fits the bed as it is: every polygon one piece, no search.
fn uncut(polys: &[Rings], cell: f64) -> LayerCut {
    let c2 = cell * cell;
    let grid = Grid { rotation: 0.0, translation: [0.0, 0.0], origin: [0.0, 0.0], cell_mm: cell };
    let raw: Vec<cut::RawPiece> =
        polys.iter().map(|r| cut::RawPiece { cell: [0, 0], rings: r.clone(), area: rings_area(r) }).collect();
    let c: f64 = raw.iter().map(|r| c2 / r.area).sum();
    LayerCut { grid, raw, cost: c, plain: c, configs: 0 }
}

/// Searches the best grid for a layer and cuts it there.
fn cut_layer(polys: &[Rings], cell: f64, p: &SegParams, progress: &dyn ProgressSink) -> LayerCut {
    let best = search::search(polys, cell, p.rotations, p.translations, progress);
    let raw = cut::cut(polys, &best.grid);
    LayerCut { grid: best.grid, raw, cost: best.cost, plain: best.plain_cost, configs: best.configurations }
}

/// The layer's final pieces, one per group of raw pieces, coded by their
/// home cell (the cell of the largest member) counted from `first`.
fn build_pieces(
    li: usize,
    l: &Layer,
    c: &LayerCut,
    groups: &[Vec<usize>],
    first: [i32; 2],
    area: fit::Printable,
    margin_mm: f64,
) -> Result<Vec<Piece>, SegError> {
    let raw = &c.raw;
    let mut out: Vec<Piece> = Vec::with_capacity(groups.len());
    let mut last_home: Option<[i32; 2]> = None;
    let mut k = 0usize;
    for members in groups {
        let big = members
            .iter()
            .copied()
            .max_by(|&a, &b| raw[a].area.total_cmp(&raw[b].area).then(b.cmp(&a)))
            .unwrap_or(members[0]);
        let home = raw[big].cell;
        k = if last_home == Some(home) { k + 1 } else { 0 };
        last_home = Some(home);
        let code = format!(
            "{}-C{}R{}{}",
            l.code,
            home[0] - first[0] + 1,
            home[1] - first[1] + 1,
            if k == 0 { String::new() } else { letters(k) }
        );
        let (shapes, grid) = (union(raw, members), &c.grid);
        let model: Vec<Rings> = shapes
            .iter()
            .map(|r| r.iter().map(|ring| ring.iter().map(|&q| grid.from_grid(q)).collect()).collect())
            .collect();
        let h = landscaper_geom::convex_hull(model.iter().flat_map(|r| r[0].iter().copied()));
        let fits = fit::place(&h, area, margin_mm, &[-grid.rotation, 0.0])
            .ok_or_else(|| SegError::DoesNotFit(code.clone()))?;
        let mut cells: Vec<[i32; 2]> = members.iter().map(|&m| raw[m].cell).collect();
        cells.sort_unstable();
        cells.dedup();
        out.push(Piece { code, layer: li, cells, area_mm2: geom::multi_area(&model), area: to_multi(&model), fits });
    }
    Ok(out)
}

/// What happened to one layer of `a` cells' area.
fn summarise(
    l: &Layer,
    whole: bool,
    dropped: usize,
    a: f64,
    c: &LayerCut,
    first: [i32; 2],
    out: &[Piece],
) -> LayerSummary {
    let lower = if a > 0.0 { a.ceil().powi(2) / a } else { 0.0 };
    let summary = LayerSummary {
        name: l.name.clone(),
        area_cells: a,
        whole,
        rotation: c.grid.rotation,
        translation: c.grid.translation,
        grid_origin: c.grid.origin,
        first_cell: first,
        cost: c.cost,
        plain_cost: c.plain,
        lower_bound: lower,
        cost_ratio: if lower > 0.0 { c.cost / lower } else { 1.0 },
        pieces_before_merge: c.raw.len(),
        pieces: out.len(),
        smallest_piece_mm2: out.iter().map(|p| p.area_mm2).fold(f64::INFINITY, f64::min),
        configurations: c.configs,
        dropped_components: dropped,
        thin_parts: 0,
        thin_mm2: 0.0,
        merged_parts: 0,
        merged_mm2: 0.0,
    };
    LayerSummary { smallest_piece_mm2: if out.is_empty() { 0.0 } else { summary.smallest_piece_mm2 }, ..summary }
}

/// The union of some raw pieces (grid frame); pieces of one cut share their
/// edges exactly, so the union removes the cuts between them.
fn union(raw: &[cut::RawPiece], members: &[usize]) -> Vec<Rings> {
    if members.len() == 1 {
        return vec![raw[members[0]].rings.clone()];
    }
    let subj: Vec<Rings> = members.iter().map(|&m| raw[m].rings.clone()).collect();
    let none: Vec<Rings> = Vec::new();
    subj.overlay_as::<i64>(&none, OverlayRule::Union, FillRule::NonZero)
}

/// Suffix letters: 1 → "b", 25 → "z", 26 → "aa", …
fn letters(mut k: usize) -> String {
    let mut s = Vec::new();
    loop {
        s.push(b'a' + (k % 26) as u8);
        if k < 26 {
            break;
        }
        k = k / 26 - 1;
    }
    s.reverse();
    String::from_utf8(s).unwrap_or_default()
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
