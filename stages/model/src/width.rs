//! Minimum widths: the parts of an area too narrow to print, found by a
//! morphological opening (paper section 6.1 asks for pieces at least
//! 0.5 mm wide). Ingest widens them on every area feature (a thin river or
//! a building's narrow wing grows to the width, as map generalisation
//! does); segment removes what the overlaps between features leave too
//! thin, so no bed is cut under what cannot be printed.

use geo::algorithm::buffer::{BufferStyle, LineCap, LineJoin};
use geo::{Area, BooleanOps, Buffer};
use geo_types::MultiPolygon;

/// How much narrower than its minimum width (mm) a part of a layer may be
/// and stay: the tolerance of the polygonised arcs of path buffers.
const THIN_TOLERANCE_MM: f64 = 0.01;

/// Parts of the difference between a layer and its opening up to this many
/// times the opening radius squared are corners the opening rounded (a
/// right angle loses 0.21 r², a 30° wedge 2.4 r²) and stay.
const CORNER_AREA_R2: f64 = 2.5;

/// What [`remove_thin`] took away, or [`widen_thin`] widened.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Thinned {
    /// Separate parts.
    pub parts: usize,
    /// Their area before, mm².
    pub area_mm2: f64,
}

fn round(d: f64) -> BufferStyle<f64> {
    BufferStyle::new(d).line_join(LineJoin::Round(0.1)).line_cap(LineCap::Round(0.1))
}

/// The parts of `area` narrower than `min_width_mm` (less
/// `THIN_TOLERANCE_MM`): those a disc of that diameter cannot reach (a
/// morphological opening), except the convex corners the opening rounds.
pub fn thin_parts(area: &MultiPolygon<f64>, min_width_mm: f64) -> MultiPolygon<f64> {
    let r = min_width_mm / 2.0 - THIN_TOLERANCE_MM;
    if r <= 0.0 || area.0.is_empty() {
        return MultiPolygon(Vec::new());
    }
    // Polygon by polygon: the buffer of several at once found a part too
    // thin that none of them has alone (a forest piece of 7 islands over
    // 94 mm at 1:50000), and a width must not depend on what else a piece
    // holds.
    let lost = area.0.iter().flat_map(|p| {
        let p = MultiPolygon(vec![p.clone()]);
        let opened = p.buffer_with_style(round(-r)).buffer_with_style(round(r));
        p.difference(&opened).0
    });
    MultiPolygon(lost.filter(|p| p.unsigned_area() > CORNER_AREA_R2 * r * r).collect())
}

/// The parts of `area` that print narrower than `min_width_mm` once it has
/// given up half of `clearance_mm` all round (as a layer piece does): the
/// [`thin_parts`] of the shrunk area, grown back by that half (and a
/// micrometre) within `area`.
pub fn printed_thin(area: &MultiPolygon<f64>, min_width_mm: f64, clearance_mm: f64) -> MultiPolygon<f64> {
    let half = clearance_mm / 2.0;
    let shrunk = if half > 0.0 { area.buffer_with_style(round(-half)) } else { area.clone() };
    let thin = thin_parts(&shrunk, min_width_mm);
    if thin.0.is_empty() {
        return thin;
    }
    thin.buffer_with_style(round(half + 1e-3)).intersection(area)
}

/// `area` without its [`thin_parts`].
pub fn remove_thin(area: &MultiPolygon<f64>, min_width_mm: f64) -> (MultiPolygon<f64>, Thinned) {
    let thin = thin_parts(area, min_width_mm);
    if thin.0.is_empty() {
        return (area.clone(), Thinned::default());
    }
    let t = Thinned { parts: thin.0.len(), area_mm2: thin.unsigned_area() };
    (area.difference(&thin), t)
}

/// `area` with each of its parts that print too thin ([`printed_thin`]
/// with `min_width_mm` and `clearance_mm`, the test the pieces must pass)
/// grown to their sum: by half the difference between that and the part's
/// mean width (twice its area over its perimeter, exact for a long strip),
/// plus the tolerance. What stays too thin (odd shapes) segment removes
/// later.
pub fn widen_thin(area: &MultiPolygon<f64>, min_width_mm: f64, clearance_mm: f64) -> (MultiPolygon<f64>, Thinned) {
    let mut thin = printed_thin(area, min_width_mm, clearance_mm);
    let t = Thinned { parts: thin.0.len(), area_mm2: thin.unsigned_area() };
    let mut area = area.clone();
    // The mean width is exact for a strip, short for a taper: what is still
    // too thin is grown again.
    for _ in 0..WIDEN_ROUNDS {
        if thin.0.is_empty() {
            break;
        }
        area = area.union(&grow(&thin, min_width_mm + clearance_mm));
        thin = printed_thin(&area, min_width_mm, clearance_mm);
    }
    (area, t)
}

/// How many times [`widen_thin`] grows what is still too thin.
const WIDEN_ROUNDS: usize = 3;

/// Each of the `thin` parts grown by half the difference between
/// `min_width_mm` and its mean width, plus the tolerance.
fn grow(thin: &MultiPolygon<f64>, min_width_mm: f64) -> MultiPolygon<f64> {
    use geo::{Euclidean, Length};
    let grown = thin.0.iter().flat_map(|p| {
        let perimeter = Euclidean.length(p.exterior()) + p.interiors().iter().map(|r| Euclidean.length(r)).sum::<f64>();
        let mean = if perimeter > 0.0 { 2.0 * p.unsigned_area() / perimeter } else { 0.0 };
        let d = ((min_width_mm - mean) / 2.0).max(0.0) + THIN_TOLERANCE_MM;
        MultiPolygon(vec![p.clone()]).buffer_with_style(round(d)).0
    });
    MultiPolygon(grown.collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo_types::{LineString, Polygon};

    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon<f64> {
        Polygon::new(LineString::from(vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]), vec![])
    }

    /// A 10 mm square with a 0.6 mm wide, 5 mm long strip on its side.
    fn flag() -> MultiPolygon<f64> {
        MultiPolygon(vec![rect(0.0, 0.0, 10.0, 10.0)]).union(&MultiPolygon(vec![rect(10.0, 4.0, 15.0, 4.6)]))
    }

    #[test]
    fn corners_stay_and_strips_go() {
        let square = MultiPolygon(vec![rect(0.0, 0.0, 10.0, 10.0)]);
        assert!(thin_parts(&square, 1.2).0.is_empty(), "the rounded corners are not thin parts");
        let (kept, t) = remove_thin(&flag(), 1.2);
        assert_eq!(t.parts, 1);
        assert!((t.area_mm2 - 3.0).abs() < 0.05, "{t:?}");
        assert!((kept.unsigned_area() - 100.0).abs() < 0.05);
        // At 0.5 mm the strip is wide enough.
        assert!(thin_parts(&flag(), 0.5).0.is_empty());
    }

    /// A wedge 6 mm long, 1.3 mm wide at its base and 0.1 mm at its tip,
    /// on a square: the mean width of its thin part is more than the taper's
    /// narrow end, so one growth is not enough.
    #[test]
    fn tapers_widen_until_they_print() {
        let taper = Polygon::new(
            LineString::from(vec![(10.0, 4.0), (16.0, 4.6), (16.0, 4.7), (10.0, 5.3), (10.0, 4.0)]),
            vec![],
        );
        let area = MultiPolygon(vec![rect(0.0, 0.0, 10.0, 10.0)]).union(&MultiPolygon(vec![taper]));
        assert!(!printed_thin(&area, 0.8, 0.4).0.is_empty());
        let (wide, t) = widen_thin(&area, 0.8, 0.4);
        assert_eq!(t.parts, 1);
        assert!(printed_thin(&wide, 0.8, 0.4).0.is_empty(), "{:?}", printed_thin(&wide, 0.8, 0.4).unsigned_area());
    }

    #[test]
    fn thin_strips_widen_to_the_minimum() {
        let (wide, t) = widen_thin(&flag(), 0.8, 0.4);
        assert_eq!(t.parts, 1);
        assert!(wide.unsigned_area() > 100.0 + 5.0 * 1.2 - 0.1, "{}", wide.unsigned_area());
        assert!(thin_parts(&wide, 1.2).unsigned_area() < 0.01, "nothing is too thin any more");
    }
}
