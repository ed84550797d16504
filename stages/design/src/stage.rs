//! The design stage function: every piece of the segment stage becomes a
//! closed solid placed where it sits in the assembled model.

use std::collections::BTreeMap;

use geo::Area;
use geo_types::{MultiPolygon, Polygon};
use landscaper_model::{ProgressSink, Terrain};
use landscaper_segment::SegmentOutput;
use landscaper_triangulate::Triangulated;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::engrave::{place, Label, LabelParams};
use crate::measure::{measure, Measures};
use crate::offset::{base_footprint, layer_footprint, shrink};
use crate::shell::{PillarParams, ShellJob};
use crate::solid::{extrude_with_pockets, ExtrudeOptions, Offset, Solid};
use crate::stepped::{extrude_stepped_labelled, Bed};
use crate::tin::TinSurface;
use crate::DesignError;

/// Format version of [`Designed`]; bump when the output changes.
pub const VERSION: u32 = 9;

/// A print layer (mm), the unit of the engraving depth of thin pieces.
const LAYER_MM: f64 = 0.2;

/// How far a footprint island whose boundary touches itself is shrunk, in
/// turn, so that the pinch opens (mm): each far below print resolution.
const PINCH_SHRINK_MM: [f64; 3] = [0.002, 0.01, 0.04];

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
}

impl LayerStyle {
    /// A style with the default thickness (1 mm) and indent (0.6 mm).
    pub fn new(name: &str, material: &str, color: [u8; 3]) -> LayerStyle {
        LayerStyle { name: name.into(), material: material.into(), color, thickness_mm: 1.0, indent_mm: 0.6 }
    }
}

/// Parameters of the design stage.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DesignParams {
    /// Total clearance (mm) between a layer piece and its bed wall, and
    /// between two neighbouring pieces of one layer (each side gives half).
    pub fit_offset_mm: f64,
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

/// `s` (a pillar) turned about the y axis to lie on its +x face: (x, y, z)
/// → (z, y, x_max − x), a proper rotation, so the orientation of the
/// triangles is kept.
fn lie_down(s: &Solid) -> Lying {
    let face = s.vertices.iter().map(|v| v[0]).fold(f64::NEG_INFINITY, f64::max);
    let vertices: Vec<[f64; 3]> = s.vertices.iter().map(|v| [v[2], v[1], face - v[0]]).collect();
    let shadow = geo::ConvexHull::convex_hull(&geo_types::MultiPoint::from(
        vertices.iter().map(|v| geo_types::Point::new(v[0], v[1])).collect::<Vec<_>>(),
    ));
    Lying { solid: Solid { vertices, triangles: s.triangles.clone() }, footprint: MultiPolygon(vec![shadow]) }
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
    /// Pieces left out (nothing left after the offset).
    pub skipped: Vec<SkippedPiece>,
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

/// The pillars' side is at least this fraction of the piece's height.
const PILLAR_SLENDERNESS: f64 = 1.0 / 20.0;

/// A shell's lowest point (its sockets' bottoms) is at least this high (mm).
const SHELL_FLOOR_MM: f64 = 1.0;

/// What one segment piece became.
#[derive(Default)]
struct Built {
    /// Its pieces (one, or a shell and its pillars; none if nothing was
    /// left after the offset), each with its mesh problem if it has one.
    pieces: Vec<(DesignedPiece, Option<String>)>,
    /// Slivers dropped after offsetting.
    slivers: usize,
    /// Pieces whose code is not engraved, and why.
    not_engraved: Vec<SkippedPiece>,
    /// Why it was to be a shell but is not.
    not_shelled: Option<String>,
}

/// Welds what a print file cannot tell apart (it stores single precision),
/// rounds to what it stores, and checks exactly that: the solid, the
/// checker's report, and the mesh problem if there is one.
fn finish(solid: Solid) -> (Solid, crate::MeshReport, Option<String>) {
    let mut solid = crate::weld::weld(&solid, crate::weld::WELD_MM);
    for v in &mut solid.vertices {
        *v = v.map(|c| c as f32 as f64);
    }
    let r = crate::check::check(&solid);
    let closed = r.boundary_edges + r.non_manifold_edges + r.inconsistent_edges + r.degenerate_triangles == 0;
    let problem = (!closed).then(|| {
        format!(
            "{} boundary, {} non-manifold, {} inconsistent edges, {} degenerate triangles",
            r.boundary_edges, r.non_manifold_edges, r.inconsistent_edges, r.degenerate_triangles
        )
    });
    (solid, r, problem)
}

/// The solid base piece `d` as a shell on pillars: the shell (with its code
/// on a plate where it fits, if `labels`) first, then its pillars.
/// `Err((too low, why))` if it cannot be, every piece closed and manifold.
fn shelled(
    d: &DesignedPiece,
    job: &ShellJob,
    labels: Option<&LabelParams>,
) -> Result<Vec<DesignedPiece>, (bool, String)> {
    let mut shell = Solid { vertices: Vec::new(), triangles: Vec::new() };
    let mut feet = Vec::new();
    let mut label_mm = None;
    // The code goes under the largest island.
    let largest = d
        .footprint
        .0
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.unsigned_area().total_cmp(&b.1.unsigned_area()))
        .map(|(i, _)| i);
    for (i, poly) in d.footprint.0.iter().enumerate() {
        let label = labels.filter(|_| Some(i) == largest).map(|lp| (d.code.as_str(), lp));
        let n = d.footprint.0.len();
        let (s, h) = crate::shell::build(poly, job, label)
            .map_err(|(low, why)| (low, if n > 1 { format!("island {} of {n}: {why}", i + 1) } else { why }))?;
        label_mm = label_mm.or(h);
        append(&mut shell, s.shell);
        feet.extend(s.pillars);
    }
    let (shell, r, problem) = finish(shell);
    if let Some(p) = problem {
        return Err((false, format!("the shell is not closed and manifold: {p}")));
    }
    let size = |r: &crate::MeshReport| [0, 1, 2].map(|k| r.bbox[1][k] - r.bbox[0][k]);
    let mut out = vec![DesignedPiece {
        solid: shell,
        size_mm: size(&r),
        volume_mm3: r.volume_mm3,
        kind: PieceKind::Shell,
        replaces: Some(Replaced { volume_mm3: d.volume_mm3, measures: measure(&d.solid) }),
        label_mm,
        lying: None,
        ..d.clone()
    }];
    for (k, (foot, s)) in feet.into_iter().enumerate() {
        let (solid, r, problem) = finish(s);
        if let Some(p) = problem {
            return Err((false, format!("a pillar is not closed and manifold: {p}")));
        }
        let lying = Some(Box::new(lie_down(&solid)));
        out.push(DesignedPiece {
            lying,
            code: format!("{}-P{}", d.code, k + 1),
            layer: PILLAR_LAYER.to_string(),
            material: d.material.clone(),
            color: d.color,
            size_mm: size(&r),
            volume_mm3: r.volume_mm3,
            solid,
            footprint: MultiPolygon(vec![foot]),
            pinch_shrink_mm: 0.0,
            label_mm: None,
            kind: PieceKind::Pillar,
            replaces: None,
        });
    }
    Ok(out)
}

/// Appends `s` to `acc` as another shell.
fn append(acc: &mut Solid, s: Solid) {
    let off = acc.vertices.len() as u32;
    acc.vertices.extend(s.vertices);
    acc.triangles.extend(s.triangles.into_iter().map(|t| t.map(|v| v + off)));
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
    if !(p.fit_offset_mm >= 0.0 && p.fit_offset_mm.is_finite()) {
        return Err(DesignError::BadParams(format!("fit_offset_mm must be ≥ 0, not {}", p.fit_offset_mm)));
    }
    let styles: Vec<&LayerStyle> = seg
        .layers
        .iter()
        .map(|l| p.styles.iter().find(|s| s.name == l.name).ok_or_else(|| DesignError::NoStyle(l.name.clone())))
        .collect::<Result<_, _>>()?;
    for (i, s) in styles.iter().enumerate().skip(1) {
        if !(s.indent_mm >= 0.0 && s.thickness_mm - s.indent_mm > 0.0 && s.thickness_mm >= p.min_thickness_mm) {
            return Err(DesignError::BadParams(format!(
                "layer {}: need indent ≥ 0, thickness > indent and thickness ≥ the minimum thickness \
                 (thickness {} mm, indent {} mm)",
                seg.layers[i].name, s.thickness_mm, s.indent_mm
            )));
        }
    }
    let tin = TinSurface::new(&tri.mesh);
    let beds: Vec<Bed> = seg
        .layers
        .iter()
        .zip(&styles)
        .skip(1)
        .map(|(l, s)| Bed { layer: &l.name, area: &l.area, indent_mm: s.indent_mm })
        .collect();
    let shrunk: Vec<MultiPolygon<f64>> = seg
        .layers
        .iter()
        .enumerate()
        .map(|(i, l)| if i == 0 { MultiPolygon(vec![]) } else { shrink(&l.area, p.fit_offset_mm) })
        .collect();
    let pieces = &seg.segmented.pieces;
    progress.phase("design", pieces.len() as u64);
    let opts = ExtrudeOptions { min_thickness_mm: p.min_thickness_mm };
    let diag = p.bed[0].hypot(p.bed[1]);
    let max_indent_mm = styles.iter().skip(1).map(|s| s.indent_mm).fold(0.0, f64::max);
    let built: Vec<Result<Built, DesignError>> = pieces
        .par_iter()
        .map(|piece| {
            let style = styles[piece.layer];
            let (footprint, slivers) = if piece.layer == 0 {
                base_footprint(&piece.area, &t.region, p.fit_offset_mm)
            } else {
                layer_footprint(&piece.area, &shrunk[piece.layer], p.fit_offset_mm)
            };
            let mut solid = Solid { vertices: Vec::new(), triangles: Vec::new() };
            // The code goes into the bottom of the largest island.
            let largest = footprint
                .0
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.unsigned_area().total_cmp(&b.1.unsigned_area()))
                .map(|(i, _)| i);
            let label: Result<Option<Label>, String> = match (&p.labels, largest) {
                (None, _) | (_, None) => Ok(None),
                (Some(lp), Some(i)) => place(&piece.code, &footprint.0[i], lp).map(Some),
            };
            // Layer pieces are thin: leave the minimum thickness and a layer more above the code.
            let depth = p.labels.as_ref().map_or(0.0, |l| {
                if piece.layer == 0 {
                    l.depth_mm
                } else {
                    l.depth_mm.min(style.thickness_mm - p.min_thickness_mm - LAYER_MM)
                }
            });
            let label = if depth < LAYER_MM / 2.0 && label.as_ref().is_ok_and(|l| l.is_some()) {
                Err(format!("the piece is too thin ({} mm) for an engraving", style.thickness_mm))
            } else {
                label
            };
            let letters = label.as_ref().ok().and_then(|l| l.as_ref()).map(|l| (&l.letters, depth));
            let cut_label = std::cell::Cell::new(false);
            let one = |poly: &Polygon<f64>, with_label: bool| {
                if piece.layer == 0 {
                    let want = if with_label { letters } else { None };
                    let (s, cut) = extrude_stepped_labelled(poly, &tin, &beds, p.min_thickness_mm, want)?;
                    if cut {
                        cut_label.set(true);
                    }
                    Ok(s)
                } else {
                    let top = Offset(&tin, style.thickness_mm - style.indent_mm);
                    let bottom = Offset(&tin, -style.indent_mm);
                    let want = if with_label { letters } else { None };
                    let (s, cut) = extrude_with_pockets(poly, &top, &bottom, &opts, want)?;
                    if cut {
                        cut_label.set(true);
                    }
                    Ok(s)
                }
            };
            let mut islands_skipped = Vec::new();
            // What is actually extruded, and the most any island was shrunk.
            let mut extruded: Vec<Polygon<f64>> = Vec::with_capacity(footprint.0.len());
            let mut shrunk_mm = 0.0f64;
            for (k, poly) in footprint.0.iter().enumerate() {
                match one(poly, Some(k) == largest) {
                    Ok(s) => {
                        append(&mut solid, s);
                        extruded.push(poly.clone());
                    }
                    // A boundary that touches itself (a pinch left by the boolean
                    // operations) opens up when shrunk by a micrometre or two.
                    Err(DesignError::BadFootprint(why)) => {
                        let mut left = vec![poly.clone()];
                        for d in PINCH_SHRINK_MM {
                            let mut still = Vec::new();
                            for part in shrink(&MultiPolygon(left), d).0 {
                                match one(&part, false) {
                                    Ok(s) => {
                                        append(&mut solid, s);
                                        extruded.push(part);
                                        shrunk_mm = shrunk_mm.max(d);
                                    }
                                    Err(DesignError::BadFootprint(_)) => still.push(part),
                                    Err(e) => return Err(e),
                                }
                            }
                            left = still;
                            if left.is_empty() {
                                break;
                            }
                        }
                        if !left.is_empty() {
                            islands_skipped.push(why.clone());
                        }
                    }
                    Err(e) => return Err(e),
                }
            }
            progress.inc(1);
            if solid.triangles.is_empty() {
                return Ok(Built::default());
            }
            let (solid, r, mut problem) = finish(solid);
            if !islands_skipped.is_empty() {
                let note = format!("{} island(s) left out: {}", islands_skipped.len(), islands_skipped.join("; "));
                problem = Some(problem.map_or(note.clone(), |p| format!("{p}; {note}")));
            }
            let size_mm = [0, 1, 2].map(|k| r.bbox[1][k] - r.bbox[0][k]);
            let mut not_engraved = Vec::new();
            let label_note = match &label {
                Err(why) => Some(why.clone()),
                Ok(Some(_)) if !cut_label.get() => Some(format!(
                    "the piece is thinner than the {depth} mm engraving plus the minimum thickness where the \
                     code would go"
                )),
                Ok(_) => None,
            };
            let placed = label.as_ref().ok().and_then(|l| l.as_ref());
            let d = DesignedPiece {
                code: piece.code.clone(),
                layer: seg.layers[piece.layer].name.clone(),
                material: style.material.clone(),
                color: style.color,
                solid,
                size_mm,
                volume_mm3: r.volume_mm3,
                footprint: MultiPolygon(extruded),
                pinch_shrink_mm: shrunk_mm,
                label_mm: placed.filter(|_| cut_label.get()).map(|l| l.height_mm),
                kind: PieceKind::Solid,
                replaces: None,
                lying: None,
            };
            let too_tall = size_mm[2] > p.max_height_mm;
            let mut not_shelled = None;
            if piece.layer == 0 && (p.pillars.enabled || too_tall) && problem.is_none() {
                let job = ShellJob {
                    tin: &tin,
                    beds: &beds,
                    min_thickness_mm: p.min_thickness_mm,
                    max_indent_mm,
                    fit_offset_mm: p.fit_offset_mm,
                    params: &p.pillars,
                    max_height_mm: p.max_height_mm,
                    max_length_mm: diag,
                    floor_mm: if too_tall { SHELL_FLOOR_MM } else { p.pillars.min_height_mm.max(SHELL_FLOOR_MM) },
                    side_mm: p.pillars.size_mm.max(size_mm[2] * PILLAR_SLENDERNESS),
                };
                match shelled(&d, &job, p.labels.as_ref()) {
                    Ok(pieces) => {
                        for pillar in &pieces[1..] {
                            not_engraved.push(SkippedPiece {
                                code: pillar.code.clone(),
                                reason: format!(
                                    "a pillar is too narrow for its code; it stands in the socket of {} that the \
                                     assembly guide shows",
                                    d.code
                                ),
                            });
                        }
                        if pieces[0].label_mm.is_none() && p.labels.is_some() {
                            not_engraved.push(SkippedPiece {
                                code: d.code.clone(),
                                reason: "no room for the code between the pillar sockets under the shell".into(),
                            });
                        }
                        let pieces = pieces.into_iter().map(|d| (d, None)).collect();
                        return Ok(Built { pieces, slivers, not_engraved, not_shelled: None });
                    }
                    // Too low to be worth a shell is the usual case: said only if it had to be one.
                    Err((low, why)) => not_shelled = (too_tall || !low).then_some(why),
                }
            }
            if let Some(n) = label_note {
                not_engraved.push(SkippedPiece { code: d.code.clone(), reason: n });
            }
            Ok(Built { pieces: vec![(d, problem)], slivers, not_engraved, not_shelled })
        })
        .collect();
    let mut summary = DesignSummary::default();
    let mut out = Vec::with_capacity(pieces.len());
    for (piece, b) in pieces.iter().zip(built) {
        let b = b?;
        summary.slivers_dropped += b.slivers;
        if b.pieces.is_empty() {
            let reason = format!(
                "nothing is left of its {:.3} mm² after the {} mm fit offset: it is nowhere wider than the \
                 offset (for a path layer, raise the class's min_width_mm above it)",
                piece.area.unsigned_area(),
                p.fit_offset_mm
            );
            summary.skipped.push(SkippedPiece { code: piece.code.clone(), reason });
            continue;
        }
        summary.not_engraved.extend(b.not_engraved);
        if let Some(reason) = b.not_shelled {
            summary.not_shelled.push(SkippedPiece { code: piece.code.clone(), reason });
        }
        for (d, problem) in b.pieces {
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
            let size = |k: usize| size_mm[k];
            if size(2) > p.max_height_mm {
                summary.too_tall.push(d.code.clone());
            }
            if size(0).hypot(size(1)) > diag {
                summary.too_wide.push(d.code.clone());
            }
            out.push(d);
        }
    }
    Ok(Designed { pieces: out, summary })
}
