//! The input side: coordinates normalised to unit size, rings cleaned of
//! repeated and collinear vertices, oriented, and checked to be a simple
//! polygon with holes.

use crate::geom::{bbox, cross, dist, mid, mul, point_in_ring, segment_distance, signed_area, sub, P};
use crate::{Options, SkeletonError};

/// The cleaned rings in normalised coordinates and the map back.
pub(crate) struct Prepared {
    /// Ring 0 the outer (counter-clockwise), then the holes (clockwise).
    pub rings: Vec<Vec<P>>,
    /// The original coordinates of the normalised origin.
    pub centre: P,
    /// The original length of one normalised unit.
    pub scale: f64,
}

impl Prepared {
    /// A normalised point in original coordinates.
    pub fn unmap(&self, p: P) -> P {
        [p[0] * self.scale + self.centre[0], p[1] * self.scale + self.centre[1]]
    }
}

/// Normalises, cleans, orients and checks the input polygon.
pub(crate) fn prepare(outer: &[P], holes: &[Vec<P>], opts: &Options) -> Result<Prepared, SkeletonError> {
    let finite = |r: &[P]| r.iter().all(|p| p[0].is_finite() && p[1].is_finite());
    if !finite(outer) || !holes.iter().all(|h| finite(h)) {
        return Err(SkeletonError::Invalid("a coordinate is not finite".into()));
    }
    if outer.len() < 3 || holes.iter().any(|h| h.len() < 3) {
        return Err(SkeletonError::TooFewVertices);
    }
    let [lo, hi] = bbox(outer);
    let centre = mid(lo, hi);
    let scale = 0.5 * (hi[0] - lo[0]).max(hi[1] - lo[1]);
    if !(scale > 0.0 && scale.is_finite()) {
        return Err(SkeletonError::TooFewVertices);
    }
    let tol = opts.tolerance.max(0.0);
    let sin_tol = opts.collinear_angle.max(0.0).sin();
    let mut rings = Vec::with_capacity(1 + holes.len());
    for ring in std::iter::once(outer).chain(holes.iter().map(|h| h.as_slice())) {
        let normal: Vec<P> = ring.iter().map(|&p| mul(sub(p, centre), 1.0 / scale)).collect();
        let r = clean_ring(&normal, tol, sin_tol);
        if r.len() < 3 {
            return Err(SkeletonError::TooFewVertices);
        }
        rings.push(r);
    }
    check_simple(&rings, tol)?;
    for (k, r) in rings.iter_mut().enumerate() {
        let area = signed_area(r);
        if area.abs() <= tol {
            return Err(SkeletonError::TooFewVertices);
        }
        if (k == 0) != (area > 0.0) {
            r.reverse();
        }
    }
    Ok(Prepared { rings, centre, scale })
}

/// Whether `b` adds nothing between `a` and `c`: it repeats a neighbour, its
/// two edges are collinear (straight on or folding back) within the angle
/// tolerance, or it lies within `tol` of the line `a c`.
fn degenerate(a: P, b: P, c: P, tol: f64, sin_tol: f64) -> bool {
    let (ab, bc) = (sub(b, a), sub(c, b));
    let (lab, lbc) = (dist(a, b), dist(b, c));
    if lab <= tol || lbc <= tol {
        return true;
    }
    if cross(ab, bc).abs() <= sin_tol * lab * lbc {
        return true;
    }
    let lac = dist(a, c);
    lac > 0.0 && (cross(sub(c, a), ab) / lac).abs() <= tol
}

/// The ring without repeated vertices (closing one included) and without
/// vertices that do not turn.
fn clean_ring(ring: &[P], tol: f64, sin_tol: f64) -> Vec<P> {
    let mut pts: Vec<P> = Vec::with_capacity(ring.len());
    for &p in ring {
        if pts.last().is_none_or(|&q| dist(p, q) > tol) {
            pts.push(p);
        }
    }
    while pts.len() > 1 && pts.last().is_some_and(|&q| dist(q, pts[0]) <= tol) {
        pts.pop();
    }
    loop {
        let mut removed = false;
        let mut i = 0;
        while pts.len() >= 3 && i < pts.len() {
            let n = pts.len();
            if degenerate(pts[(i + n - 1) % n], pts[i], pts[(i + 1) % n], tol, sin_tol) {
                pts.remove(i);
                removed = true;
            } else {
                i += 1;
            }
        }
        if !removed || pts.len() < 3 {
            return pts;
        }
    }
}

/// `NotSimple` unless no two edges that are not neighbours in a ring come
/// within `tol` of each other, every hole is inside the outer ring and no
/// hole is inside another.
fn check_simple(rings: &[Vec<P>], tol: f64) -> Result<(), SkeletonError> {
    let mut segs: Vec<(usize, usize, P, P, [P; 2])> = Vec::new();
    for (r, ring) in rings.iter().enumerate() {
        let n = ring.len();
        for i in 0..n {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            let [lo, hi] = bbox([a, b].iter());
            segs.push((r, i, a, b, [[lo[0] - tol, lo[1] - tol], [hi[0] + tol, hi[1] + tol]]));
        }
    }
    segs.sort_by(|x, y| x.4[0][0].total_cmp(&y.4[0][0]));
    for (k, s) in segs.iter().enumerate() {
        for t in &segs[k + 1..] {
            if t.4[0][0] > s.4[1][0] {
                break;
            }
            if t.4[0][1] > s.4[1][1] || t.4[1][1] < s.4[0][1] {
                continue;
            }
            let n = rings[s.0].len();
            let neighbours = s.0 == t.0 && ((s.1 + 1) % n == t.1 || (t.1 + 1) % n == s.1);
            if !neighbours && segment_distance(s.2, s.3, t.2, t.3) <= tol {
                return Err(SkeletonError::NotSimple);
            }
        }
    }
    for (h, hole) in rings.iter().enumerate().skip(1) {
        if !point_in_ring(hole[0], &rings[0]) {
            return Err(SkeletonError::NotSimple);
        }
        if rings.iter().enumerate().skip(1).any(|(o, other)| o != h && point_in_ring(hole[0], other)) {
            return Err(SkeletonError::NotSimple);
        }
    }
    Ok(())
}
