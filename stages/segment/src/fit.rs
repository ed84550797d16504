//! Does a piece fit the printable area, and where does it go on the bed?
//!
//! Only the convex hull matters. A rectangle is tried at the hull's edge
//! directions (the minimum-area rectangle has a side on one), at the caller's
//! hints (the grid's orientation) and every half degree; a circle compares
//! the hull's minimum enclosing circle with the printable circle.

use landscaper_geom::{enclosing_circle, points_bbox, Pt, Rot};
use serde::{Deserialize, Serialize};

/// Slack allowed by the fit test, mm (rounding of cut coordinates).
const TOL: f64 = 1e-6;

/// The printable area: the bed less the margin along its edge.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Printable {
    /// Width (x) and depth (y) in mm.
    Rect(f64, f64),
    /// Diameter in mm.
    Circle(f64),
}

/// Where a piece lies on the bed: `bed = R(rotation)·p + offset` for a model
/// point `p` (mm). Bed coordinates have the bed's lower-left corner (of its
/// bounding square, for a circle) at the origin; the placed piece lies inside
/// the bed less the margin, centred.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fit {
    /// Rotation about z, radians, counter-clockwise.
    pub rotation: f64,
    /// Translation after the rotation, mm.
    pub offset: [f64; 2],
}

fn angles(hull: &[Pt], hints: &[f64]) -> Vec<f64> {
    let mut a: Vec<f64> = hints.to_vec();
    let n = hull.len();
    for k in 0..n {
        let (p, q) = (hull[k], hull[(k + 1) % n]);
        let e = -(q[1] - p[1]).atan2(q[0] - p[0]);
        a.push(e);
        a.push(e + std::f64::consts::FRAC_PI_2);
    }
    a.extend((0..360).map(|k| (k as f64 * 0.5).to_radians()));
    a
}

fn extent(hull: &[Pt], theta: f64) -> [Pt; 2] {
    let r = Rot::radians(theta);
    points_bbox(hull.iter().map(|&p| r.apply(p))).unwrap_or([[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]])
}

/// Whether a convex hull fits the printable area (rotation allowed).
pub(crate) fn fits(hull: &[Pt], area: Printable) -> bool {
    match area {
        Printable::Circle(dia) => enclosing_circle(hull).1 * 2.0 <= dia + TOL,
        Printable::Rect(w, d) => angles(hull, &[0.0]).into_iter().any(|t| {
            let b = extent(hull, t);
            b[1][0] - b[0][0] <= w + TOL && b[1][1] - b[0][1] <= d + TOL
        }),
    }
}

/// Places a hull (model mm) on the bed: the fitting rotation with the most
/// slack (hints first on ties), centred in the printable area. `None` when
/// it does not fit.
pub(crate) fn place(hull: &[Pt], area: Printable, margin: f64, hints: &[f64]) -> Option<Fit> {
    match area {
        Printable::Circle(dia) => {
            let (c, r) = enclosing_circle(hull);
            if r * 2.0 > dia + TOL {
                return None;
            }
            let theta = hints.first().copied().unwrap_or(0.0);
            let c = Rot::radians(theta).apply(c);
            let centre = margin + dia / 2.0;
            Some(Fit { rotation: theta, offset: [centre - c[0], centre - c[1]] })
        }
        Printable::Rect(w, d) => {
            let mut best: Option<(f64, f64, [Pt; 2])> = None;
            for t in angles(hull, hints) {
                let b = extent(hull, t);
                let slack = (w - (b[1][0] - b[0][0])).min(d - (b[1][1] - b[0][1]));
                if slack >= -TOL && best.is_none_or(|x| slack > x.0 + 1e-9) {
                    best = Some((slack, t, b));
                }
            }
            best.map(|(_, t, b)| {
                let (ex, ey) = (b[1][0] - b[0][0], b[1][1] - b[0][1]);
                Fit { rotation: t, offset: [margin + (w - ex) / 2.0 - b[0][0], margin + (d - ey) / 2.0 - b[0][1]] }
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotated_rectangle_fits_only_rotated() {
        // A 20 × 5 bar at 30°: does not fit axis-aligned in 21 × 6, but rotated.
        let r = Rot::radians(0.5);
        let pts: Vec<Pt> = [[0.0, 0.0], [20.0, 0.0], [20.0, 5.0], [0.0, 5.0]].iter().map(|&p| r.apply(p)).collect();
        let h = landscaper_geom::convex_hull(pts);
        assert!(fits(&h, Printable::Rect(21.0, 6.0)));
        assert!(fits(&h, Printable::Rect(6.0, 21.0)));
        assert!(!fits(&h, Printable::Rect(19.0, 6.0)));
        let f = place(&h, Printable::Rect(21.0, 6.0), 2.0, &[]).unwrap();
        for p in &h {
            let q = Rot::radians(f.rotation).apply(*p);
            let q = [q[0] + f.offset[0], q[1] + f.offset[1]];
            assert!(q[0] >= 2.0 - 1e-6 && q[0] <= 23.0 + 1e-6);
            assert!(q[1] >= 2.0 - 1e-6 && q[1] <= 8.0 + 1e-6);
        }
    }

    #[test]
    fn enclosing_circle_of_square() {
        let (c, r) = enclosing_circle(&[[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0], [1.0, 1.0]]);
        assert!((c[0] - 1.0).abs() < 1e-12 && (c[1] - 1.0).abs() < 1e-12);
        assert!((r - 2f64.sqrt()).abs() < 1e-12);
    }
}
