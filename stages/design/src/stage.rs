//! The design stage function: every piece of the segment stage becomes a
//! closed solid placed where it sits in the assembled model.

use std::collections::BTreeMap;

use geo::{Area, BooleanOps};
use geo_types::{MultiPolygon, Polygon};
use landscaper_model::{ProgressSink, Terrain};
use landscaper_segment::{Piece, SegmentOutput};
use landscaper_triangulate::Triangulated;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::beds::{Bed, Beds};
use crate::engrave::LabelParams;
use crate::measure::Measures;
use crate::offset::{base_footprint, layer_footprint};
use crate::piece::{build, Built, Ctx};
use crate::shell::PillarParams;
use crate::solid::Solid;
use crate::tin::TinSurface;
use crate::DesignError;

/// Format version of [`Designed`]; bump when the output changes.
pub const VERSION: u32 = 11;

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
    /// How piece codes are engraved into the bottoms; `None`: not at all.
    pub labels: Option<LabelParams>,
    /// Shells on pillars for tall base pieces.
    pub pillars: PillarParams,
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
    /// The height (mm) of the code's letters engraved into the bottom, if it is.
    pub label_mm: Option<f64>,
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
}

/// The output of the design stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Designed {
    /// The pieces, in the segment stage's order (skipped ones left out).
    pub pieces: Vec<DesignedPiece>,
    /// The figures.
    pub summary: DesignSummary,
}

impl LayerStyle {
    /// The layer's total clearance (mm) in a model whose own is `global`.
    pub fn clearance(&self, global: f64) -> f64 {
        self.clearance_mm.unwrap_or(global)
    }
}

/// The style of every segment layer, checked.
fn styles<'a>(seg: &SegmentOutput, p: &'a DesignParams) -> Result<Vec<&'a LayerStyle>, DesignError> {
    if !(p.fit_offset_mm >= 0.0 && p.fit_offset_mm.is_finite()) {
        return Err(DesignError::BadParams(format!("fit_offset_mm must be ≥ 0, not {}", p.fit_offset_mm)));
    }
    let styles: Vec<&LayerStyle> = seg
        .layers
        .iter()
        .map(|l| p.styles.iter().find(|s| s.name == l.name).ok_or_else(|| DesignError::NoStyle(l.name.clone())))
        .collect::<Result<_, _>>()?;
    for (i, s) in styles.iter().enumerate().skip(1) {
        let c = s.clearance(p.fit_offset_mm);
        let ok = s.indent_mm >= 0.0
            && s.thickness_mm - s.indent_mm > 0.0
            && s.thickness_mm >= p.min_thickness_mm
            && c >= 0.0
            && c.is_finite();
        if !ok {
            return Err(DesignError::BadParams(format!(
                "layer {}: need indent ≥ 0, thickness > indent, thickness ≥ the minimum thickness and a \
                 clearance ≥ 0 (thickness {} mm, indent {} mm, clearance {c} mm)",
                seg.layers[i].name, s.thickness_mm, s.indent_mm
            )));
        }
    }
    Ok(styles)
}

/// A piece's footprint after the offset, less its crumbs.
struct Foot {
    footprint: MultiPolygon<f64>,
    slivers: usize,
    /// Islands dropped as crumbs (those of `gone` included).
    crumbs: usize,
    /// The polygons of the piece (before the offset) nothing printable is
    /// left of: their beds are not cut.
    gone: Vec<Polygon<f64>>,
}

/// The footprint of `piece` after its offset. A layer piece's parts that
/// print narrower than the layer's minimum width, and its islands smaller
/// than a square of that width or with less volume than
/// `p.min_volume_mm3`, are crumbs and dropped.
fn foot(piece: &Piece, t: &Terrain, style: &LayerStyle, p: &DesignParams) -> Foot {
    if piece.layer == 0 {
        let (footprint, slivers) = base_footprint(&piece.area, &t.region, p.fit_offset_mm);
        return Foot { footprint, slivers, crumbs: 0, gone: Vec::new() };
    }
    let c = style.clearance(p.fit_offset_mm);
    let min_area = style.min_width_mm * style.min_width_mm;
    let mut f = Foot { footprint: MultiPolygon(Vec::new()), slivers: 0, crumbs: 0, gone: Vec::new() };
    for poly in &piece.area.0 {
        let (parts, slivers) = layer_footprint(&MultiPolygon(vec![poly.clone()]), c);
        f.slivers += slivers;
        // What still prints too thin (segment removed almost all of it from
        // the outlines; the rest is a few micrometres off) is a crumb too.
        let (parts, thin) = landscaper_model::width::remove_thin(&parts, style.min_width_mm);
        let (keep, crumbs): (Vec<_>, Vec<_>) = parts.0.into_iter().partition(|q| {
            let a = q.unsigned_area();
            a >= min_area && a * style.thickness_mm >= p.min_volume_mm3
        });
        if keep.is_empty() {
            f.gone.push(poly.clone());
            f.crumbs += 1;
        } else {
            f.crumbs += crumbs.len() + thin.parts;
        }
        f.footprint.0.extend(keep);
    }
    f
}

/// The beds of the layers: each layer's area less the parts of it that
/// were crumbs (`gone`, per layer), reaching half the layer's clearance
/// beyond it.
fn bed_areas(seg: &SegmentOutput, gone: &[Vec<Polygon<f64>>]) -> Vec<MultiPolygon<f64>> {
    seg.layers
        .par_iter()
        .zip(gone)
        .skip(1)
        .map(|(l, g)| if g.is_empty() { l.area.clone() } else { l.area.difference(&MultiPolygon(g.clone())) })
        .collect()
}

/// Runs the design stage: layer pieces extruded between the terrain lowered
/// by their indent and raised by their thickness less it, base pieces from
/// z = 0 up to the terrain with their beds indented.
pub fn design(
    t: &Terrain,
    tri: &Triangulated,
    seg: &SegmentOutput,
    p: &DesignParams,
    progress: &dyn ProgressSink,
) -> Result<Designed, DesignError> {
    let styles = styles(seg, p)?;
    let pieces = &seg.segmented.pieces;
    let feet: Vec<Foot> = pieces.par_iter().map(|piece| foot(piece, t, styles[piece.layer], p)).collect();
    let mut gone: Vec<Vec<Polygon<f64>>> = vec![Vec::new(); seg.layers.len()];
    for (piece, f) in pieces.iter().zip(&feet) {
        gone[piece.layer].extend(f.gone.iter().cloned());
    }
    let areas = bed_areas(seg, &gone);
    let beds: Vec<Bed> = seg
        .layers
        .iter()
        .zip(&styles)
        .skip(1)
        .zip(&areas)
        .map(|((l, s), area)| Bed {
            layer: &l.name,
            area,
            indent_mm: s.indent_mm,
            grow_mm: s.clearance(p.fit_offset_mm) / 2.0,
        })
        .collect();
    let beds = Beds::new(&beds);
    let tin = TinSurface::new(&tri.mesh);
    let layer_names: Vec<String> = seg.layers.iter().map(|l| l.name.clone()).collect();
    let ctx = Ctx {
        tin: &tin,
        beds: &beds,
        p,
        styles: &styles,
        layer_names: &layer_names,
        diag: p.bed[0].hypot(p.bed[1]),
        max_indent_mm: styles.iter().skip(1).map(|s| s.indent_mm).fold(0.0, f64::max),
    };
    progress.phase("design", pieces.len() as u64);
    let built: Vec<Result<Built, DesignError>> = pieces
        .par_iter()
        .zip(&feet)
        .map(|(piece, f)| {
            let b = build(&ctx, piece, &f.footprint);
            progress.inc(1);
            b
        })
        .collect();
    let mut summary = DesignSummary::default();
    let mut out = Vec::with_capacity(pieces.len());
    for ((piece, f), b) in pieces.iter().zip(&feet).zip(built) {
        let b = b?;
        summary.slivers_dropped += f.slivers;
        let gone: f64 = f.gone.iter().map(|g| g.unsigned_area()).sum();
        if f.crumbs > 0 || gone > 0.0 {
            let c = summary.crumbs_per_layer.entry(layer_names[piece.layer].clone()).or_default();
            // (A piece left out whole is counted as a piece, not by its islands.)
            c.0 += if b.pieces.is_empty() { 0 } else { f.crumbs };
            c.1 += gone;
        }
        if b.pieces.is_empty() {
            summary.skipped.push(SkippedPiece { code: piece.code.clone(), reason: crumb_reason(piece, &styles, p) });
            continue;
        }
        summary.not_engraved.extend(b.not_engraved);
        if let Some(reason) = b.not_shelled {
            summary.not_shelled.push(SkippedPiece { code: piece.code.clone(), reason });
        }
        for (d, problem) in b.pieces {
            count(&mut summary, &d, problem, p, ctx.diag);
            out.push(d);
        }
    }
    Ok(Designed { pieces: out, summary })
}

/// Why nothing of `piece` is printed.
fn crumb_reason(piece: &Piece, styles: &[&LayerStyle], p: &DesignParams) -> String {
    let s = styles[piece.layer];
    format!(
        "a crumb: nothing of its {:.2} mm² is left after giving up half the {} mm clearance but islands smaller \
         than {:.2} mm² ({} mm square) or {} mm³; it is left out with its bed",
        piece.area.unsigned_area(),
        s.clearance(p.fit_offset_mm),
        s.min_width_mm * s.min_width_mm,
        s.min_width_mm,
        p.min_volume_mm3
    )
}

/// Adds a built piece to the summary's figures.
fn count(summary: &mut DesignSummary, d: &DesignedPiece, problem: Option<String>, p: &DesignParams, diag: f64) {
    if let Some(reason) = problem {
        summary.not_manifold.push(SkippedPiece { code: d.code.clone(), reason });
    }
    match d.kind {
        PieceKind::Shell => {
            summary.shells += 1;
            summary.shelled_volume_mm3[0] += d.replaces.map_or(0.0, |r| r.volume_mm3);
            summary.shelled_volume_mm3[1] += d.volume_mm3;
        }
        PieceKind::Pillar => {
            summary.pillars += 1;
            summary.shelled_volume_mm3[1] += d.volume_mm3;
        }
        PieceKind::Solid => {}
    }
    *summary.pieces_per_layer.entry(d.layer.clone()).or_default() += 1;
    summary.triangles += d.solid.triangles.len();
    *summary.volume_per_material.entry(d.material.clone()).or_default() += d.volume_mm3;
    let size_mm = match &d.lying {
        Some(l) => {
            let r = crate::check::check(&l.solid);
            [0, 1, 2].map(|k| r.bbox[1][k] - r.bbox[0][k])
        }
        None => d.size_mm,
    };
    if size_mm[2] > p.max_height_mm {
        summary.too_tall.push(d.code.clone());
    }
    if size_mm[0].hypot(size_mm[1]) > diag {
        summary.too_wide.push(d.code.clone());
    }
}
