//! Distances in the plane.

/// The distance from `p` to the nearest edge of `ring` (closed or not: its
/// last point joins its first).
///
/// ```
/// let sq = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]];
/// assert_eq!(landscaper_geom::point_ring_distance([1.0, 0.5], &sq), 0.5);
/// ```
pub fn point_ring_distance(p: [f64; 2], ring: &[[f64; 2]]) -> f64 {
    let n = ring.len();
    (0..n).map(|i| point_segment_distance2(p, &[ring[i], ring[(i + 1) % n]])).fold(f64::INFINITY, f64::min).sqrt()
}

/// The Euclidean distance from `p` to the segment `s`.
///
/// ```
/// assert_eq!(landscaper_geom::point_segment_distance([1.0, 2.0], &[[0.0, 0.0], [4.0, 0.0]]), 2.0);
/// ```
pub fn point_segment_distance(p: [f64; 2], s: &[[f64; 2]; 2]) -> f64 {
    point_segment_distance2(p, s).sqrt()
}

/// The squared distance from `p` to the segment `s`.
pub fn point_segment_distance2(p: [f64; 2], s: &[[f64; 2]; 2]) -> f64 {
    let d = [s[1][0] - s[0][0], s[1][1] - s[0][1]];
    let w = [p[0] - s[0][0], p[1] - s[0][1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 { ((w[0] * d[0] + w[1] * d[1]) / l2).clamp(0.0, 1.0) } else { 0.0 };
    let q = [w[0] - t * d[0], w[1] - t * d[1]];
    q[0] * q[0] + q[1] * q[1]
}

/// The squared distance between two segments (0 where they cross).
///
/// ```
/// use landscaper_geom::segment_distance2;
/// assert_eq!(segment_distance2(&[[0.0, 0.0], [2.0, 2.0]], &[[0.0, 2.0], [2.0, 0.0]]), 0.0);
/// assert_eq!(segment_distance2(&[[0.0, 0.0], [2.0, 0.0]], &[[3.0, 0.0], [3.0, 5.0]]), 1.0);
/// ```
pub fn segment_distance2(a: &[[f64; 2]; 2], b: &[[f64; 2]; 2]) -> f64 {
    let o = crate::predicates::cross;
    let (o1, o2) = (o(a[0], a[1], b[0]), o(a[0], a[1], b[1]));
    let (o3, o4) = (o(b[0], b[1], a[0]), o(b[0], b[1], a[1]));
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return 0.0;
    }
    let d = point_segment_distance2;
    d(a[0], b).min(d(a[1], b)).min(d(b[0], a)).min(d(b[1], a))
}
