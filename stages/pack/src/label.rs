//! Where a label goes: the pole of inaccessibility (the interior point
//! farthest from the boundary) of a piece's largest island.

use geo::Area;
use geo_types::MultiPolygon;

use landscaper_geom::{points_bbox, pole_of_inaccessibility, Pt};

/// The label point of a multipolygon: the pole of its polygon whose pole is
/// farthest from its boundary (the first of equal ones), and that distance.
pub(crate) fn label_point(mp: &MultiPolygon<f64>) -> (Pt, f64) {
    let mut best: Option<(Pt, f64)> = None;
    for p in &mp.0 {
        if p.unsigned_area() <= 0.0 {
            continue;
        }
        let b = points_bbox(p.exterior().0.iter().map(|c| [c.x, c.y])).unwrap_or([[0.0; 2]; 2]);
        let size = (b[1][0] - b[0][0]).max(b[1][1] - b[0][1]);
        let r = pole_of_inaccessibility(p, (size / 200.0).max(0.01), 4000);
        if best.is_none_or(|b| r.1 > b.1) {
            best = Some(r);
        }
    }
    best.unwrap_or(([0.0, 0.0], 0.0))
}
