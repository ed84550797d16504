//! Cleaning piece footprints before triangulation: snapping, duplicates,
//! near-collinear points, orientation, and a check that rings neither cross
//! nor touch.

use geo_types::{MultiPolygon, Polygon};

use crate::DesignError;
use landscaper_geom::{point_segment_distance, Seg, SegGrid};

/// Points closer than this (mm) to a segment or point count as on it. Larger
/// than the f32 resolution of STL coordinates up to 1 m (6e-5 mm), so no two
/// distinct vertices of a solid collapse in an STL file.
pub const EPS_MM: f64 = 2e-4;

/// A cleaned ring: not closed (the last point is not repeated), at least 3 points.
pub type Ring = Vec<[f64; 2]>;

/// Snaps a coordinate to the nearest single-precision value: what STL and
/// 3MF files store. Every planar vertex of a solid is snapped, so the files
/// hold exactly the triangulated positions, and a triangle with three distinct
/// snapped corners never collapses when written.
pub fn snap(v: f64) -> f64 {
    v as f32 as f64
}

/// [`snap`] of both coordinates.
pub fn snap2(p: [f64; 2]) -> [f64; 2] {
    [snap(p[0]), snap(p[1])]
}

/// Twice the signed area of a ring (positive = counter-clockwise).
pub fn signed_area2(r: &[[f64; 2]]) -> f64 {
    let n = r.len();
    (0..n)
        .map(|i| {
            let (a, b) = (r[i], r[(i + 1) % n]);
            (a[0] - r[0][0]) * (b[1] - r[0][1]) - (b[0] - r[0][0]) * (a[1] - r[0][1])
        })
        .sum()
}

/// The cleaned rings of a footprint: the outer ring first, counter-clockwise,
/// then the holes, clockwise. Holes that vanish when cleaned are dropped.
///
/// Errors if a coordinate is not finite, the outer ring has no area, or two
/// segments come closer than [`EPS_MM`] anywhere except at their shared vertex
/// (crossing or touching rings: boolean-op output is valid and never does this).
pub fn clean(poly: &Polygon<f64>) -> Result<Vec<Ring>, DesignError> {
    let mut rings = Vec::new();
    let all = std::iter::once(poly.exterior()).chain(poly.interiors());
    for (k, ls) in all.enumerate() {
        let mut pts = Vec::with_capacity(ls.0.len());
        for c in &ls.0 {
            if !c.x.is_finite() || !c.y.is_finite() {
                return Err(DesignError::BadFootprint(format!("a coordinate is not finite: ({}, {})", c.x, c.y)));
            }
            pts.push([snap(c.x), snap(c.y)]);
        }
        let r = simplify(pts);
        let area2 = if r.len() >= 3 { signed_area2(&r) } else { 0.0 };
        if area2.abs() <= EPS_MM * EPS_MM {
            if k == 0 {
                return Err(DesignError::BadFootprint("the outer ring has no area".into()));
            }
            continue;
        }
        let mut r = r;
        if (k == 0) != (area2 > 0.0) {
            r.reverse();
        }
        rings.push(r);
    }
    check_separation(&rings)?;
    Ok(rings)
}

/// Removes repeated points and points within [`EPS_MM`] of the line through
/// their neighbours (including spikes), until none is left.
fn simplify(mut pts: Vec<[f64; 2]>) -> Ring {
    loop {
        let before = pts.len();
        let mut out: Vec<[f64; 2]> = Vec::with_capacity(pts.len());
        for p in pts.iter().copied() {
            if out.last() == Some(&p) {
                continue;
            }
            while out.len() >= 2 && removable(out[out.len() - 2], out[out.len() - 1], p) {
                out.pop();
            }
            if out.last() != Some(&p) {
                out.push(p);
            }
        }
        while out.len() >= 2 && out.first() == out.last() {
            out.pop();
        }
        // Wrap around: the first points against the last ones.
        while out.len() >= 3 {
            let n = out.len();
            if removable(out[n - 2], out[n - 1], out[0]) {
                out.pop();
            } else if removable(out[n - 1], out[0], out[1]) {
                out.remove(0);
            } else {
                break;
            }
        }
        pts = out;
        if pts.len() == before || pts.len() < 3 {
            return pts;
        }
    }
}

/// True if `b` is within [`EPS_MM`] of the line through `a` and `c` (or `a == c`).
fn removable(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> bool {
    let d = [c[0] - a[0], c[1] - a[1]];
    let l = (d[0] * d[0] + d[1] * d[1]).sqrt();
    if l <= EPS_MM {
        return true;
    }
    let cross = d[0] * (b[1] - a[1]) - d[1] * (b[0] - a[0]);
    cross.abs() / l <= EPS_MM
}

/// The boundary segments of cleaned rings, in ring order.
pub fn segments(rings: &[Ring]) -> Vec<Seg> {
    rings.iter().flat_map(|r| (0..r.len()).map(move |i| [r[i], r[(i + 1) % r.len()]])).collect()
}

/// Errors if two non-adjacent segments come closer than [`EPS_MM`].
fn check_separation(rings: &[Ring]) -> Result<(), DesignError> {
    // (ring, index) of every segment, to recognise neighbours.
    let ids: Vec<(usize, usize, usize)> =
        rings.iter().enumerate().flat_map(|(k, r)| (0..r.len()).map(move |i| (k, i, r.len()))).collect();
    let grid = SegGrid::new(segments(rings));
    let mut near = Vec::new();
    for (i, s) in grid.segs.iter().enumerate() {
        let b = landscaper_geom::bbox(s);
        grid.query([[b[0][0] - EPS_MM, b[0][1] - EPS_MM], [b[1][0] + EPS_MM, b[1][1] + EPS_MM]], &mut near);
        for &j in &near {
            let j = j as usize;
            let ((ki, ii, n), (kj, ij, _)) = (ids[i], ids[j]);
            if j <= i || (ki == kj && ((ii + 1) % n == ij || (ij + 1) % n == ii)) {
                continue;
            }
            let t = &grid.segs[j];
            if let Some(p) = closest_approach(s, t) {
                return Err(DesignError::BadFootprint(format!(
                    "the boundary crosses or touches itself near ({:.4}, {:.4}) mm",
                    p[0], p[1]
                )));
            }
        }
    }
    Ok(())
}

/// A point where segments `s` and `t` cross or come within [`EPS_MM`], if any.
fn closest_approach(s: &Seg, t: &Seg) -> Option<[f64; 2]> {
    let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    let (d1, d2) = (orient(s[0], s[1], t[0]), orient(s[0], s[1], t[1]));
    let (d3, d4) = (orient(t[0], t[1], s[0]), orient(t[0], t[1], s[1]));
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return Some(s[0]);
    }
    for (p, seg) in [(t[0], s), (t[1], s), (s[0], t), (s[1], t)] {
        if point_segment_distance(p, seg) < EPS_MM {
            return Some(p);
        }
    }
    None
}

/// The rings of `mp` without their closing points: outer rings
/// counter-clockwise, holes clockwise.
pub(crate) fn oriented_rings(mp: &MultiPolygon<f64>) -> Vec<Vec<Ring>> {
    mp.0.iter()
        .map(|poly| {
            std::iter::once(poly.exterior())
                .chain(poly.interiors())
                .enumerate()
                .map(|(k, ls)| {
                    let mut r: Ring = ls.0.iter().map(|c| [c.x, c.y]).collect();
                    if r.len() > 1 && r.first() == r.last() {
                        r.pop();
                    }
                    if (k == 0) != (signed_area2(&r) > 0.0) {
                        r.reverse();
                    }
                    r
                })
                .collect()
        })
        .collect()
}

/// The outline segments of `mp` (every ring, closed).
pub(crate) fn outline_segments(mp: &MultiPolygon<f64>) -> Vec<Seg> {
    oriented_rings(mp).iter().flatten().flat_map(|r| (0..r.len()).map(move |i| [r[i], r[(i + 1) % r.len()]])).collect()
}
