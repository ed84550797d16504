//! Fit offsets of piece footprints (paper §7): layer pieces shrink away from
//! their bed walls and from their neighbours, base pieces only along the cuts
//! between them, never along the region's outer boundary.

use geo::algorithm::buffer::{BufferStyle, LineCap, LineJoin};
use geo::{Area, BooleanOps, Buffer};
use geo_types::{LineString, MultiLineString, MultiPolygon, Polygon};

use landscaper_geom::{Seg, SegGrid};

/// Polygons smaller than this (mm²) left by an offset are dropped as slivers.
pub const SLIVER_MM2: f64 = 0.01;

/// A piece edge counts as on the region boundary if both its ends and its
/// midpoint are this close (mm) to it.
const ON_BOUNDARY_MM: f64 = 1e-4;

/// The polygons of `mp` of at least [`SLIVER_MM2`], and how many were dropped.
pub fn drop_slivers(mp: MultiPolygon<f64>) -> (MultiPolygon<f64>, usize) {
    let before = mp.0.len();
    let kept: Vec<Polygon<f64>> = mp.0.into_iter().filter(|p| p.unsigned_area() >= SLIVER_MM2).collect();
    let dropped = before - kept.len();
    (MultiPolygon(kept), dropped)
}

/// The angle (radians) each segment of a round join or cap spans.
const ARC_STEP: f64 = 0.05;

/// The buffer style for a clearance of `d` mm: round joins and caps whose
/// polygons circumscribe the true circles (their chords touch them), so the
/// clearance is at least `d` everywhere and at most `d / cos(0.025)`, i.e.
/// 0.13 µm more at 0.4 mm.
fn clearance_style(d: f64) -> BufferStyle<f64> {
    let r = d.abs() / (ARC_STEP / 2.0).cos();
    BufferStyle::new(r.copysign(d)).line_join(LineJoin::Round(ARC_STEP)).line_cap(LineCap::Round(ARC_STEP))
}

/// Shrinks `mp` by `d` mm (a negative buffer: holes grow, round joins at
/// reflex corners): every point left is at least `d` from the boundary, and
/// every point of the new boundary at most 0.04 % more.
pub fn shrink(mp: &MultiPolygon<f64>, d: f64) -> MultiPolygon<f64> {
    if d <= 0.0 {
        return mp.clone();
    }
    mp.buffer_with_style(clearance_style(-d))
}

/// Grows `mp` by `d` mm (round joins that circumscribe the true circle):
/// every point within `d` of `mp` is in the result.
pub fn grow(mp: &MultiPolygon<f64>, d: f64) -> MultiPolygon<f64> {
    if d <= 0.0 || mp.0.is_empty() {
        return mp.clone();
    }
    mp.buffer_with_style(clearance_style(d))
}

/// The footprint of a layer piece with total clearance `clearance`: the
/// piece shrunk by half of it all round, from its layer's outline, from its
/// cuts to the pieces next to it and from the boundaries it shares with
/// other layers. Its bed reaches the other half beyond the layer's outline
/// (`base/beds.rs`), and each neighbour gives up its own half, so whatever
/// the piece meets is `clearance` away. Returns the footprint and the
/// number of slivers dropped.
pub fn layer_footprint(piece: &MultiPolygon<f64>, clearance: f64) -> (MultiPolygon<f64>, usize) {
    drop_slivers(shrink(piece, clearance / 2.0))
}

/// The parts of the boundary of `piece` that are not on the boundary of
/// `region`: the cuts to neighbouring pieces.
pub fn cut_lines(piece: &MultiPolygon<f64>, region: &Polygon<f64>) -> MultiLineString<f64> {
    let mut region_segs: Vec<Seg> = Vec::new();
    for ls in std::iter::once(region.exterior()).chain(region.interiors()) {
        for l in ls.lines() {
            region_segs.push([[l.start.x, l.start.y], [l.end.x, l.end.y]]);
        }
    }
    let grid = SegGrid::new(region_segs);
    let mut scratch = Vec::new();
    let mut on = |p: [f64; 2]| grid.distance_within(p, ON_BOUNDARY_MM, &mut scratch).is_some();
    let mut lines = Vec::new();
    for p in &piece.0 {
        for ls in std::iter::once(p.exterior()).chain(p.interiors()) {
            for l in ls.lines() {
                let (a, b) = ([l.start.x, l.start.y], [l.end.x, l.end.y]);
                let m = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0];
                if a != b && !(on(a) && on(b) && on(m)) {
                    lines.push(LineString::from(vec![(a[0], a[1]), (b[0], b[1])]));
                }
            }
        }
    }
    MultiLineString(lines)
}

/// The footprint of a base piece: the piece less a band of half the fit
/// offset along its cuts to other base pieces; along the region boundary it
/// is unchanged. Returns the footprint and the number of slivers dropped.
pub fn base_footprint(piece: &MultiPolygon<f64>, region: &Polygon<f64>, fit_offset: f64) -> (MultiPolygon<f64>, usize) {
    let cuts = cut_lines(piece, region);
    if cuts.0.is_empty() || fit_offset <= 0.0 {
        return drop_slivers(piece.clone());
    }
    let band = cuts.buffer_with_style(clearance_style(fit_offset / 2.0));
    drop_slivers(piece.difference(&band))
}
