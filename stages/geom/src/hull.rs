//! Hulls and enclosing shapes of point sets.

use geo::ConvexHull;
use geo_types::{Coord, MultiPoint, Point};

use crate::rotation::Rot;
use crate::segments::points_bbox;

/// The convex hull, counter-clockwise, without collinear or repeated points,
/// starting at the lowest point of the smallest x ([`geo::ConvexHull`]'s
/// quickhull with exact predicates). Fewer than three distinct points (or
/// all on a line) give the distinct extreme points.
///
/// ```
/// let h = landscaper_geom::convex_hull([[1.0, 1.0], [0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [0.0, 2.0]]);
/// assert_eq!(h, vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]);
/// ```
pub fn convex_hull(points: impl IntoIterator<Item = [f64; 2]>) -> Vec<[f64; 2]> {
    let mut p: Vec<[f64; 2]> = points.into_iter().collect();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let mp = MultiPoint(p.iter().map(|q| Point::new(q[0], q[1])).collect());
    let ring: Vec<Coord<f64>> = mp.convex_hull().exterior().0.clone();
    let mut h: Vec<[f64; 2]> = ring.iter().map(|c| [c.x, c.y]).collect();
    if h.len() > 1 && h.first() == h.last() {
        h.pop();
    }
    if h.len() < 3 {
        return vec![p[0], p[p.len() - 1]];
    }
    let start = (0..h.len()).min_by(|&i, &j| h[i][0].total_cmp(&h[j][0]).then(h[i][1].total_cmp(&h[j][1])));
    h.rotate_left(start.unwrap_or(0));
    h
}

/// The angles (degrees, in [0, 90)) that lay each hull edge along the x axis.
pub fn edge_angles(hull: &[[f64; 2]]) -> Vec<f64> {
    let n = hull.len();
    (0..n)
        .map(|k| {
            let (p, q) = (hull[k], hull[(k + 1) % n]);
            (-(q[1] - p[1]).atan2(q[0] - p[0])).to_degrees().rem_euclid(90.0)
        })
        .collect()
}

/// The axis-aligned extents `[width, depth]` of points turned by `r`.
pub fn rotated_size(points: &[[f64; 2]], r: Rot) -> [f64; 2] {
    match points_bbox(points.iter().map(|&p| r.apply(p))) {
        Some(b) => [b[1][0] - b[0][0], b[1][1] - b[0][1]],
        None => [0.0, 0.0],
    }
}

/// The rotation (degrees, in [0, 90)) that makes the minimum-area bounding
/// rectangle of a convex `hull` axis-aligned: a side of that rectangle lies
/// on a hull edge, and of edges giving equal areas (within 1e-9) the first.
///
/// ```
/// use landscaper_geom::{convex_hull, min_area_rect_angle, Rot};
/// let r = Rot::degrees(30.0);
/// let h = convex_hull([[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [0.0, 1.0]].map(|p| r.apply(p)));
/// assert!((min_area_rect_angle(&h) - 60.0).abs() < 1e-9);
/// ```
pub fn min_area_rect_angle(hull: &[[f64; 2]]) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    for a in edge_angles(hull) {
        let s = rotated_size(hull, Rot::degrees(a));
        let area = s[0] * s[1];
        if area < best.0 - 1e-9 {
            best = (area, a);
        }
    }
    best.1
}

/// The smallest circle containing the points: `(centre, radius)` (Welzl's
/// algorithm, in a fixed pseudo-random order so that it is deterministic).
///
/// ```
/// let (c, r) = landscaper_geom::enclosing_circle(&[[0.0, 0.0], [4.0, 0.0], [2.0, 1.0], [2.0, -1.0]]);
/// assert!((c[0] - 2.0).abs() < 1e-12 && c[1].abs() < 1e-12 && (r - 2.0).abs() < 1e-12);
/// ```
pub fn enclosing_circle(points: &[[f64; 2]]) -> ([f64; 2], f64) {
    if points.is_empty() {
        return ([0.0, 0.0], 0.0);
    }
    // A fixed pseudo-random order keeps the expected linear time and the
    // result deterministic.
    let mut p = points.to_vec();
    let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
    for i in (1..p.len()).rev() {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        p.swap(i, (s % (i as u64 + 1)) as usize);
    }
    let eps = 1e-9;
    let (mut c, mut r) = (p[0], 0.0);
    for i in 1..p.len() {
        if dist(p[i], c) > r + eps {
            c = p[i];
            r = 0.0;
            for j in 0..i {
                if dist(p[j], c) > r + eps {
                    (c, r) = circle2(p[i], p[j]);
                    for k in 0..j {
                        if dist(p[k], c) > r + eps {
                            (c, r) = circle3(p[i], p[j], p[k]);
                        }
                    }
                }
            }
        }
    }
    (c, r)
}

/// The distance between two points.
fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
}

/// The circle with `a`–`b` as diameter.
fn circle2(a: [f64; 2], b: [f64; 2]) -> ([f64; 2], f64) {
    ([(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0], dist(a, b) / 2.0)
}

/// The circle through `a`, `b` and `c`; for collinear points the widest
/// pair's.
fn circle3(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> ([f64; 2], f64) {
    let (bx, by, cx, cy) = (b[0] - a[0], b[1] - a[1], c[0] - a[0], c[1] - a[1]);
    let den = 2.0 * (bx * cy - by * cx);
    if den.abs() < 1e-300 {
        let cands = [circle2(a, b), circle2(a, c), circle2(b, c)];
        return *cands.iter().max_by(|x, y| x.1.total_cmp(&y.1)).unwrap_or(&cands[0]);
    }
    let (b2, c2) = (bx * bx + by * by, cx * cx + cy * cy);
    let ux = (cy * b2 - by * c2) / den;
    let uy = (bx * c2 - cx * b2) / den;
    ([a[0] + ux, a[1] + uy], (ux * ux + uy * uy).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Andrew's monotone chain with plain cross products: the hull the
    /// stages used before, which [`convex_hull`] must reproduce.
    fn monotone_chain(mut p: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
        p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
        p.dedup();
        if p.len() < 3 {
            return p;
        }
        let cross =
            |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
        let mut h: Vec<[f64; 2]> = Vec::new();
        for pass in 0..2 {
            let start = h.len();
            let pts: Vec<[f64; 2]> = if pass == 0 { p.clone() } else { p.iter().rev().copied().collect() };
            for q in pts {
                while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                    h.pop();
                }
                h.push(q);
            }
            h.pop();
        }
        h
    }

    #[test]
    fn the_hull_is_the_monotone_chains_on_random_and_gridded_points() {
        let mut s: u64 = 12345;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s % 10_000) as f64 / 100.0
        };
        for n in [3, 4, 10, 100, 1000] {
            for _ in 0..20 {
                let pts: Vec<[f64; 2]> = (0..n).map(|_| [next(), next()]).collect();
                assert_eq!(convex_hull(pts.clone()), monotone_chain(pts));
            }
        }
        // Many collinear points on the hull's edges.
        let grid: Vec<[f64; 2]> = (0..100).map(|k| [(k % 10) as f64, (k / 10) as f64]).collect();
        assert_eq!(convex_hull(grid.clone()), vec![[0.0, 0.0], [9.0, 0.0], [9.0, 9.0], [0.0, 9.0]]);
        assert_eq!(convex_hull(grid.clone()), monotone_chain(grid));
        let line: Vec<[f64; 2]> = (0..5).map(|k| [k as f64, 2.0 * k as f64]).collect();
        assert_eq!(convex_hull(line), vec![[0.0, 0.0], [4.0, 8.0]]);
    }

    #[test]
    fn min_area_rect_of_a_rectangle_and_its_turns() {
        let rect = [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]];
        assert_eq!(min_area_rect_angle(&convex_hull(rect)), 0.0);
        for deg in [10.0, 30.0, 45.0, 80.0] {
            let r = Rot::degrees(deg);
            let h = convex_hull(rect.map(|p| r.apply(p)));
            let s = rotated_size(&h, Rot::degrees(min_area_rect_angle(&h)));
            assert!((s[0] * s[1] - 2.0).abs() < 1e-9, "{deg}: {s:?}");
        }
    }

    #[test]
    fn circle_of_three_points() {
        let (c, r) = enclosing_circle(&[[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
        assert!((c[0] - 0.5).abs() < 1e-12 && (c[1] - 0.5).abs() < 1e-12 && (r - 0.5f64.sqrt()).abs() < 1e-12);
        assert_eq!(enclosing_circle(&[]), ([0.0, 0.0], 0.0));
        let (_, r) = enclosing_circle(&[[0.0, 0.0], [1.0, 0.0], [3.0, 0.0]]);
        assert_eq!(r, 1.5);
    }
}
