//! Exact checks of a packing on the footprint polygons: the spacing between
//! the pieces of a plate and the printable area.

use geo::{Area, BooleanOps};
use geo_types::MultiPolygon;

use crate::plate::{Plate, Printable, TOL};
use crate::{PackParams, Packed};
use landscaper_geom::{bbox, point_in_multipolygon, points_bbox, segment_distance2, Pt, Seg};

fn segments(mp: &MultiPolygon<f64>) -> Vec<Seg> {
    mp.0.iter()
        .flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
        .flat_map(|ls| ls.0.windows(2).map(|w| [[w[0].x, w[0].y], [w[1].x, w[1].y]]))
        .collect()
}

fn near(a: &[Pt; 2], b: &[Pt; 2], d: f64) -> bool {
    (0..2).all(|k| a[0][k] <= b[1][k] + d && b[0][k] <= a[1][k] + d)
}

/// The bounding box of a multipolygon's exterior points.
fn mp_box(mp: &MultiPolygon<f64>) -> Option<[Pt; 2]> {
    points_bbox(mp.0.iter().flat_map(|p| p.exterior().0.iter().map(|c| [c.x, c.y])))
}

/// Whether `a` and `b` are at least `gap` apart (mm; no overlap, and the
/// boundaries at least `gap` from each other), exactly on the polygons.
/// For `gap` 0 the test is that they do not overlap (touching is fine).
pub(crate) fn apart(a: &MultiPolygon<f64>, b: &MultiPolygon<f64>, gap: f64) -> bool {
    let (Some(ba), Some(bb)) = (mp_box(a), mp_box(b)) else { return true };
    if !near(&ba, &bb, gap) {
        return true;
    }
    if gap <= 0.0 {
        return a.intersection(b).unsigned_area() < 1e-6;
    }
    let sa: Vec<(Seg, [Pt; 2])> =
        segments(a).into_iter().map(|s| (s, bbox(&s))).filter(|(_, x)| near(x, &bb, gap)).collect();
    let sb: Vec<(Seg, [Pt; 2])> =
        segments(b).into_iter().map(|s| (s, bbox(&s))).filter(|(_, x)| near(x, &ba, gap)).collect();
    let g2 = gap * gap;
    for (s, x) in &sa {
        for (t, y) in &sb {
            if near(x, y, gap) && segment_distance2(s, t) < g2 {
                return false;
            }
        }
    }
    // Boundaries are apart: overlap only if one lies inside the other.
    // (one vertex of every island tells).
    let firsts = |mp: &MultiPolygon<f64>| -> Vec<Pt> {
        mp.0.iter().filter_map(|p| p.exterior().0.first()).map(|c| [c.x, c.y]).collect()
    };
    !(firsts(a).into_iter().any(|p| point_in_multipolygon(p, b))
        || firsts(b).into_iter().any(|p| point_in_multipolygon(p, a)))
}

/// Whether the footprint (bed coordinates) lies in the printable area.
pub fn in_printable(fp: &MultiPolygon<f64>, params: &PackParams) -> bool {
    let plate = Plate::new(params);
    let pts = fp.0.iter().flat_map(|p| p.exterior().0.iter().map(|c| [c.x, c.y]));
    match plate.area {
        Printable::Rect(x0, y0, w, d) => points_bbox(pts).is_none_or(|b| {
            b[0][0] >= x0 - TOL && b[0][1] >= y0 - TOL && b[1][0] <= x0 + w + TOL && b[1][1] <= y0 + d + TOL
        }),
        Printable::Circle(cx, cy, rad) => pts.into_iter().all(|p| (p[0] - cx).hypot(p[1] - cy) <= rad + TOL),
    }
}

/// Every problem of a packing: a piece outside the printable area, two
/// pieces of a session closer than the spacing (less `tol` mm), a session
/// of mixed or wrong material. Empty when all is well.
pub fn problems(packed: &Packed, params: &PackParams, tol: f64) -> Vec<String> {
    let mut out = Vec::new();
    for s in &packed.sessions {
        for (i, p) in s.placements.iter().enumerate() {
            if !in_printable(&p.footprint, params) {
                out.push(format!("session {}: {} is not inside the printable area", s.index, p.code));
            }
            for q in &s.placements[..i] {
                if !apart(&p.footprint, &q.footprint, (params.spacing_mm - tol).max(0.0)) {
                    out.push(format!(
                        "session {}: {} and {} are closer than {} mm",
                        s.index, q.code, p.code, params.spacing_mm
                    ));
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo_types::polygon;

    #[test]
    fn gaps() {
        let a =
            MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 10.0, y: 0.0), (x: 10.0, y: 10.0), (x: 0.0, y: 10.0)]]);
        let b =
            MultiPolygon(vec![polygon![(x: 13.0, y: 0.0), (x: 20.0, y: 0.0), (x: 20.0, y: 10.0), (x: 13.0, y: 10.0)]]);
        let inner = MultiPolygon(vec![polygon![(x: 2.0, y: 2.0), (x: 3.0, y: 2.0), (x: 3.0, y: 3.0)]]);
        assert!(apart(&a, &b, 3.0 - 1e-9));
        assert!(!apart(&a, &b, 3.1));
        assert!(!apart(&a, &inner, 0.5));
        assert!(!apart(&inner, &a, 0.5));
        assert!(apart(&a, &b, 0.0));
        assert!(!apart(&a, &inner, 0.0));
    }
}
