//! Planar predicates: which side of a line a point lies on.

/// Twice the signed area of the triangle `a, b, c` in plain floating point:
/// positive if `c` is left of `a -> b` (counter-clockwise). Its magnitude is
/// meaningful (divided by `|b - a|` it is `c`'s distance from the line), but
/// its sign can be wrong when the three points are nearly collinear: use
/// [`orient2d`] where only the sign matters.
///
/// ```
/// assert_eq!(landscaper_geom::cross([0.0, 0.0], [2.0, 0.0], [1.0, 3.0]), 6.0);
/// ```
pub fn cross(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// The orientation of `a, b, c` with an exact sign (Shewchuk's adaptive
/// predicate): positive if counter-clockwise, negative if clockwise, zero
/// exactly when the points are collinear. The magnitude approximates
/// [`cross`].
///
/// ```
/// use landscaper_geom::orient2d;
/// // Collinear in exact arithmetic, though the naive formula says otherwise.
/// let (a, b, c) = ([0.1, 0.1], [0.3, 0.3], [0.7, 0.7]);
/// assert_eq!(orient2d(a, b, c), 0.0);
/// assert!(orient2d([0.0, 0.0], [1.0, 0.0], [0.0, 1e-300]) > 0.0);
/// ```
pub fn orient2d(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    let p = |q: [f64; 2]| robust::Coord { x: q[0], y: q[1] };
    robust::orient2d(p(a), p(b), p(c))
}

/// Whether `p` is inside the closed `ring` (its first point need not be
/// repeated at the end) by the crossing rule: a ray from `p` towards +x
/// crosses the ring an odd number of times. Points exactly on the boundary
/// may fall either way.
///
/// ```
/// let square = [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]];
/// assert!(landscaper_geom::point_in_ring([1.0, 2.0], &square));
/// assert!(!landscaper_geom::point_in_ring([5.0, 2.0], &square));
/// ```
pub fn point_in_ring(p: [f64; 2], ring: &[[f64; 2]]) -> bool {
    let n = ring.len();
    (0..n).filter(|&k| crosses_ray(p, ring[k], ring[(k + 1) % n])).count() % 2 == 1
}

/// Whether `p` is inside `mp` by the even-odd rule over all its rings (the
/// holes of a valid multipolygon make this its interior).
///
/// ```
/// use geo_types::{polygon, MultiPolygon};
/// let mp = MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: 4.0, y: 0.0), (x: 4.0, y: 4.0)]]);
/// assert!(landscaper_geom::point_in_multipolygon([3.0, 1.0], &mp));
/// assert!(!landscaper_geom::point_in_multipolygon([1.0, 3.0], &mp));
/// ```
pub fn point_in_multipolygon(p: [f64; 2], mp: &geo_types::MultiPolygon<f64>) -> bool {
    let rings = mp.0.iter().flat_map(|poly| std::iter::once(poly.exterior()).chain(poly.interiors()));
    let crossings: usize =
        rings.map(|r| r.lines().filter(|l| crosses_ray(p, [l.start.x, l.start.y], [l.end.x, l.end.y])).count()).sum();
    crossings % 2 == 1
}

/// Whether the edge `a -> b` crosses the ray from `p` towards +x (an end
/// exactly at `p`'s height counts as above it).
pub(crate) fn crosses_ray(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> bool {
    (a[1] > p[1]) != (b[1] > p[1]) && a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]) > p[0]
}
