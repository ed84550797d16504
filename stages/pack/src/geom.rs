//! Plane geometry of the packer: rotations, convex hulls, the minimum-area
//! bounding rectangle and the minimum enclosing circle.

use geo_types::{Coord, LineString, MultiPolygon, Polygon};

/// A point `[x, y]` (mm).
pub type Pt = [f64; 2];

/// A rotation about the origin, counter-clockwise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rot {
    /// cos θ.
    pub c: f64,
    /// sin θ.
    pub s: f64,
}

impl Rot {
    /// The rotation by `deg` degrees; multiples of 90° are exact.
    pub fn deg(deg: f64) -> Rot {
        let d = deg.rem_euclid(360.0);
        let exact = [(0.0, 1.0, 0.0), (90.0, 0.0, 1.0), (180.0, -1.0, 0.0), (270.0, 0.0, -1.0)];
        if let Some(&(_, c, s)) = exact.iter().find(|e| e.0 == d) {
            return Rot { c, s };
        }
        let (s, c) = d.to_radians().sin_cos();
        Rot { c, s }
    }

    /// `R·p`.
    pub fn apply(&self, p: Pt) -> Pt {
        [self.c * p[0] - self.s * p[1], self.s * p[0] + self.c * p[1]]
    }
}

/// `R·p + t` applied to every coordinate of `mp`.
pub fn transform(mp: &MultiPolygon<f64>, r: Rot, t: Pt) -> MultiPolygon<f64> {
    let ring = |ls: &LineString<f64>| {
        LineString(
            ls.0.iter()
                .map(|c| {
                    let q = r.apply([c.x, c.y]);
                    Coord { x: q[0] + t[0], y: q[1] + t[1] }
                })
                .collect(),
        )
    };
    MultiPolygon(
        mp.0.iter().map(|p| Polygon::new(ring(p.exterior()), p.interiors().iter().map(ring).collect())).collect(),
    )
}

/// The axis-aligned bounding box `[min, max]` of points; `None` if there are none.
pub fn bbox(points: impl IntoIterator<Item = Pt>) -> Option<[Pt; 2]> {
    let mut b = [[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]];
    let mut any = false;
    for p in points {
        any = true;
        for k in 0..2 {
            b[0][k] = b[0][k].min(p[k]);
            b[1][k] = b[1][k].max(p[k]);
        }
    }
    any.then_some(b)
}

/// The exterior points of every polygon of `mp`.
pub fn outer_points(mp: &MultiPolygon<f64>) -> Vec<Pt> {
    mp.0.iter().flat_map(|p| p.exterior().0.iter().map(|c| [c.x, c.y])).collect()
}

/// The convex hull, counter-clockwise, without collinear points (the
/// segment stage's, which fits pieces to the bed the same way).
pub fn hull(p: Vec<Pt>) -> Vec<Pt> {
    landscaper_segment::fit::hull(p)
}

/// The angles (degrees, in [0, 90)) that lay each hull edge along the x axis.
pub fn edge_angles(hull: &[Pt]) -> Vec<f64> {
    let n = hull.len();
    (0..n)
        .map(|k| {
            let (p, q) = (hull[k], hull[(k + 1) % n]);
            (-(q[1] - p[1]).atan2(q[0] - p[0])).to_degrees().rem_euclid(90.0)
        })
        .collect()
}

/// The extents `[width, depth]` of the hull rotated by `r`.
pub fn rotated_size(hull: &[Pt], r: Rot) -> Pt {
    match bbox(hull.iter().map(|&p| r.apply(p))) {
        Some(b) => [b[1][0] - b[0][0], b[1][1] - b[0][1]],
        None => [0.0, 0.0],
    }
}

/// The rotation (degrees, in [0, 90)) of the minimum-area bounding rectangle
/// (a side of it lies on a hull edge); the first of equal ones.
pub fn min_area_rect_angle(hull: &[Pt]) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    for a in edge_angles(hull) {
        let s = rotated_size(hull, Rot::deg(a));
        let area = s[0] * s[1];
        if area < best.0 - 1e-9 {
            best = (area, a);
        }
    }
    best.1
}

/// The minimum enclosing circle `(centre, radius)` of points (the segment
/// stage's).
pub fn min_enclosing_circle(points: &[Pt]) -> (Pt, f64) {
    landscaper_segment::fit::enclosing_circle(points)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_and_rect() {
        let pts = vec![[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0], [1.0, 0.5]];
        let h = hull(pts);
        assert_eq!(h.len(), 4);
        assert_eq!(min_area_rect_angle(&h), 0.0);
        let r = Rot::deg(30.0);
        let rotated: Vec<Pt> = h.iter().map(|&p| r.apply(p)).collect();
        let a = min_area_rect_angle(&hull(rotated.clone()));
        let s = rotated_size(&rotated, Rot::deg(a));
        assert!((s[0] * s[1] - 2.0).abs() < 1e-9, "{s:?}");
    }

    #[test]
    fn circle() {
        let (c, r) = min_enclosing_circle(&[[0.0, 0.0], [4.0, 0.0], [2.0, 1.0], [2.0, -1.0]]);
        assert!((c[0] - 2.0).abs() < 1e-12 && c[1].abs() < 1e-12 && (r - 2.0).abs() < 1e-12);
        let (c, r) = min_enclosing_circle(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
        assert!((c[0] - 0.5).abs() < 1e-12 && (c[1] - 0.5).abs() < 1e-12 && (r - 0.5f64.sqrt()).abs() < 1e-12);
    }
}
