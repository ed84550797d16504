//! Offsets of polygons by a clearance: round joins that circumscribe the
//! true circles, so a clearance is at least what was asked for everywhere.
//! The fit offset of design and segment's test of what it will part use
//! these same functions, so the two agree to the bit.

use geo::algorithm::buffer::{BufferStyle, LineCap, LineJoin};
use geo::{Area, Buffer};
use geo_types::{MultiPolygon, Polygon};

/// Polygons smaller than this (mm²) left by an offset are dropped as slivers.
pub const SLIVER_MM2: f64 = 0.01;

/// The angle (radians) each segment of a round join or cap spans.
const ARC_STEP: f64 = 0.05;

/// The buffer style for a clearance of `d` mm: round joins and caps whose
/// polygons circumscribe the true circles (their chords touch them), so the
/// clearance is at least `d` everywhere and at most `d / cos(0.025)`, i.e.
/// 0.13 µm more at 0.4 mm.
pub fn clearance_style(d: f64) -> BufferStyle<f64> {
    let r = d.abs() / (ARC_STEP / 2.0).cos();
    BufferStyle::new(r.copysign(d)).line_join(LineJoin::Round(ARC_STEP)).line_cap(LineCap::Round(ARC_STEP))
}

/// Shrinks `mp` by `d` mm (a negative buffer: holes grow, round joins at
/// reflex corners): every point left is at least `d` from the boundary, and
/// every point of the new boundary at most 0.04 % more.
///
/// ```
/// use geo::Area;
/// use geo_types::{polygon, MultiPolygon};
/// let square = MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 4.0), (x: 0.0, y: 4.0)]]);
/// let a = landscaper_geom::shrink(&square, 1.0).unsigned_area();
/// assert!((a - 4.0).abs() < 1e-2, "{a}"); // (the arcs circumscribe: 0.06 % further in)
/// ```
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

/// The polygons of `mp` of at least [`SLIVER_MM2`], and how many were dropped.
pub fn drop_slivers(mp: MultiPolygon<f64>) -> (MultiPolygon<f64>, usize) {
    let before = mp.0.len();
    let kept: Vec<Polygon<f64>> = mp.0.into_iter().filter(|p| p.unsigned_area() >= SLIVER_MM2).collect();
    let dropped = before - kept.len();
    (MultiPolygon(kept), dropped)
}
