//! The design stage function: every piece of the segment stage becomes a
//! closed solid placed where it sits in the assembled model.

use std::collections::BTreeMap;

use geo::{Area, BooleanOps};
use geo_types::{MultiPolygon, Polygon};
use landscaper_model::{ProgressSink, Terrain};
use landscaper_segment::{Piece, SegmentOutput};
use landscaper_triangulate::Triangulated;
use rayon::prelude::*;

use crate::base::{Bed, Beds};
use crate::kernel::tin::TinSurface;
use crate::offset::{base_footprint, layer_footprint};
use crate::piece::{build, Built, Ctx};
use crate::roofs::Roofs;
use crate::trees::{Crown, Crowns};
use crate::types::{DesignParams, DesignSummary, Designed, DesignedPiece, LayerStyle, PieceKind, SkippedPiece};
use crate::DesignError;
use landscaper_model::buildings::Roof;

/// Format version of [`Designed`]; bump when the output changes.
pub const VERSION: u32 = 20;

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
        if keep.len() > 1 {
            let areas: Vec<String> = keep.iter().map(|q| format!("{:.3}", q.unsigned_area())).collect();
            tracing::debug!(piece = %piece.code, islands = %areas.join(" "), "the offset leaves several islands");
        }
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
/// were crumbs (what each piece's foot gave up), reaching half the layer's clearance
/// beyond it.
fn bed_areas(seg: &SegmentOutput, pieces: &[Piece], feet: &[Foot]) -> Vec<MultiPolygon<f64>> {
    let mut gone: Vec<Vec<Polygon<f64>>> = vec![Vec::new(); seg.layers.len()];
    for (piece, f) in pieces.iter().zip(feet) {
        gone[piece.layer].extend(f.gone.iter().cloned());
    }
    seg.layers
        .par_iter()
        .zip(&gone)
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
    design_with_trees(t, tri, seg, &BTreeMap::new(), p, progress)
}

/// [`design`] with trees: `crowns` by layer name, printed on the layers
/// [`DesignParams::trees`] names.
pub fn design_with_trees(
    t: &Terrain,
    tri: &Triangulated,
    seg: &SegmentOutput,
    crowns: &BTreeMap<String, Vec<Crown>>,
    p: &DesignParams,
    progress: &dyn ProgressSink,
) -> Result<Designed, DesignError> {
    design_with(t, tri, seg, &Extras { crowns, roofs: &[] }, p, progress)
}

/// What the nodes beside the six add to the design: trees and roofs.
#[derive(Clone, Copy)]
pub struct Extras<'a> {
    /// The crowns by layer name, printed on the layers [`DesignParams::trees`] names.
    pub crowns: &'a BTreeMap<String, Vec<Crown>>,
    /// Every building's walls and roof, printed on the layers
    /// [`DesignParams::roofs`] names.
    pub roofs: &'a [Roof],
}

/// [`design`] with trees and roofs.
pub fn design_with(
    t: &Terrain,
    tri: &Triangulated,
    seg: &SegmentOutput,
    extras: &Extras,
    p: &DesignParams,
    progress: &dyn ProgressSink,
) -> Result<Designed, DesignError> {
    let styles = styles(seg, p)?;
    let pieces = &seg.segmented.pieces;
    let feet: Vec<Foot> = pieces.par_iter().map(|piece| foot(piece, t, styles[piece.layer], p)).collect();
    let areas = bed_areas(seg, pieces, &feet);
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
    let beds = Beds::new(&beds, p.min_bed_wall_mm);
    let tin = TinSurface::new(&tri.mesh);
    let layer_names: Vec<String> = seg.layers.iter().map(|l| l.name.clone()).collect();
    let layer_crowns = layer_crowns(&layer_names, extras.crowns, p);
    let roofs = p.roofs.as_ref().map(|r| Roofs::new(extras.roofs, &tin, r.min_wall_mm));
    let layer_roofs = layer_roofs(&layer_names, roofs.as_ref(), p);
    let ctx = Ctx {
        tin: &tin,
        beds: &beds,
        p,
        styles: &styles,
        layer_names: &layer_names,
        diag: p.bed[0].hypot(p.bed[1]),
        max_indent_mm: styles.iter().skip(1).map(|s| s.indent_mm).fold(0.0, f64::max),
        crowns: &layer_crowns,
        roofs: &layer_roofs,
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
        if f.crumbs + b.crumbs > 0 || gone > 0.0 {
            let c = summary.crumbs_per_layer.entry(layer_names[piece.layer].clone()).or_default();
            // (A piece left out whole is counted as a piece, not by its islands.)
            c.0 += if b.pieces.is_empty() { 0 } else { f.crumbs + b.crumbs };
            c.1 += gone;
        }
        if b.pieces.is_empty() {
            summary.skipped.push(SkippedPiece { code: piece.code.clone(), reason: crumb_reason(piece, &styles, p) });
            continue;
        }
        count_trees(&mut summary, &b);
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

/// The crowns of each layer that carries trees, indexed.
fn layer_crowns(names: &[String], crowns: &BTreeMap<String, Vec<Crown>>, p: &DesignParams) -> Vec<Option<Crowns>> {
    let tree_layers = p.trees.as_ref().map_or(&[][..], |t| &t.layers[..]);
    names
        .iter()
        .map(|n| crowns.get(n).filter(|c| !c.is_empty() && tree_layers.contains(n)).map(|c| Crowns::new(c.clone())))
        .collect()
}

/// The roofs of each layer of buildings: every building on every such
/// layer (a building belongs to the pieces it lies under).
fn layer_roofs<'a>(names: &[String], roofs: Option<&'a Roofs<'a>>, p: &DesignParams) -> Vec<Option<&'a Roofs<'a>>> {
    let layers = p.roofs.as_ref().map_or(&[][..], |r| &r.layers[..]);
    names.iter().map(|n| roofs.filter(|_| layers.contains(n))).collect()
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

/// Adds a built piece's trees to the summary's figures.
fn count_trees(summary: &mut DesignSummary, b: &Built) {
    let [printed, shrunk, left_out, raised] = b.trees;
    summary.buildings_raised += raised;
    if raised > 0 {
        summary.building_piece_triangles += b.pieces.iter().map(|(d, _)| d.solid.triangles.len()).sum::<usize>();
    }
    summary.trees += printed;
    summary.trees_shrunk += shrunk;
    summary.trees_left_out += left_out;
    if printed > 0 {
        summary.tree_piece_triangles += b.pieces.iter().map(|(d, _)| d.solid.triangles.len()).sum::<usize>();
    }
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
            let r = crate::kernel::check::check(&l.solid);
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
