//! Offsets of polygons by a clearance: round joins that circumscribe the
//! true circles, so a clearance is at least what was asked for everywhere.
//! The fit offset of design and segment's test of what it will part use
//! these same functions, so the two agree to the bit.

use geo::algorithm::buffer::{BufferStyle, LineCap, LineJoin};
use geo::{Area, Buffer, Centroid, Contains};
use geo_types::{LineString, MultiPolygon, Polygon};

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

/// `mp` without the pinholes boolean operations leave: holes smaller than
/// [`SLIVER_MM2`] (micrometre triangles where two outlines nearly meet)
/// that lie inside `within`, the area `mp` was cut from; its own holes
/// stay. A shrink would grow each into a hole of the full offset's radius,
/// which no bed has a peg for.
///
/// ```
/// use geo_types::{polygon, MultiPolygon};
/// let square = polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 4.0), (x: 0.0, y: 4.0)];
/// let p = polygon!(
///     exterior: [(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 4.0), (x: 0.0, y: 4.0)],
///     interiors: [
///         [(x: 1.0, y: 1.0), (x: 1.00001, y: 1.0), (x: 1.0, y: 1.00001)],
///         [(x: 2.0, y: 2.0), (x: 3.0, y: 2.0), (x: 3.0, y: 3.0)],
///     ],
/// );
/// let filled = landscaper_geom::fill_pinholes(MultiPolygon(vec![p]), &MultiPolygon(vec![square]));
/// assert_eq!(filled.0[0].interiors().len(), 1); // the 0.5 mm² hole stays
/// ```
pub fn fill_pinholes(mp: MultiPolygon<f64>, within: &MultiPolygon<f64>) -> MultiPolygon<f64> {
    let keep = |h: &LineString<f64>| {
        let hole = Polygon::new(h.clone(), Vec::new());
        hole.unsigned_area() >= SLIVER_MM2 || hole.centroid().is_none_or(|c| !within.contains(&c))
    };
    let fill = |p: Polygon<f64>| {
        let (ext, holes) = p.into_inner();
        Polygon::new(ext, holes.into_iter().filter(keep).collect())
    };
    MultiPolygon(mp.0.into_iter().map(fill).collect())
}

/// The polygons of `mp` of at least [`SLIVER_MM2`], and how many were dropped.
pub fn drop_slivers(mp: MultiPolygon<f64>) -> (MultiPolygon<f64>, usize) {
    let before = mp.0.len();
    let kept: Vec<Polygon<f64>> = mp.0.into_iter().filter(|p| p.unsigned_area() >= SLIVER_MM2).collect();
    let dropped = before - kept.len();
    (MultiPolygon(kept), dropped)
}
