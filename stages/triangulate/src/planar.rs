//! Splitting ring segments at their mutual intersections before insertion.
//!
//! spade's `add_constraint_and_split` can place a split point only where it
//! is representable inside the faces next to the crossing; otherwise it
//! reroutes the old constraint through the nearest vertex of those faces,
//! which in the coarse triangulation of the boundaries alone can be a
//! millimetre away. Computing every crossing, T-junction and collinear overlap
//! here and inserting those points as ring vertices first means spade sees
//! shared vertices instead of crossings; what remains are rounding-level
//! crossings right next to an existing vertex.

use std::collections::HashMap;

use geo::line_intersection::{line_intersection, LineIntersection};
use geo_types::{Coord, Line};

use crate::constraints::Ring;

fn interior_t(a: [f64; 2], b: [f64; 2], p: Coord<f64>) -> Option<f64> {
    if (p.x == a[0] && p.y == a[1]) || (p.x == b[0] && p.y == b[1]) {
        return None;
    }
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = ((p.x - a[0]) * dx + (p.y - a[1]) * dy) / (dx * dx + dy * dy);
    (t > 1e-12 && t < 1.0 - 1e-12).then_some(t)
}

/// Inserts into every ring the points where its segments meet other segments
/// (of any ring). `cell` is the bucket size of the spatial hash (mm).
pub(crate) fn split_at_intersections(rings: &mut [Ring], cell: f64) {
    // Segments: (ring, index of start point).
    let mut segs: Vec<(usize, usize)> = Vec::new();
    for (r, ring) in rings.iter().enumerate() {
        for k in 0..ring.points.len() {
            segs.push((r, k));
        }
    }
    let splits = find_splits(rings, &segs, cell);
    insert_splits(rings, segs.len(), splits);
}

/// The end points of segment `s` (ring, index of start point).
fn ends(rings: &[Ring], s: (usize, usize)) -> ([f64; 2], [f64; 2]) {
    let p = &rings[s.0].points;
    (p[s.1], p[(s.1 + 1) % p.len()])
}

/// Every point where two segments meet inside one of them, as (segment id,
/// parameter along it, point), sorted by segment and parameter. Pairs are
/// found through a spatial hash of the segments' bounding boxes.
fn find_splits(rings: &[Ring], segs: &[(usize, usize)], cell: f64) -> Vec<(u32, f64, Coord<f64>)> {
    let key = |x: f64| (x / cell).floor() as i64;
    let mut buckets: HashMap<(i64, i64), Vec<u32>> = HashMap::new();
    for (id, &s) in segs.iter().enumerate() {
        let (a, b) = ends(rings, s);
        for i in key(a[0].min(b[0]))..=key(a[0].max(b[0])) {
            for j in key(a[1].min(b[1]))..=key(a[1].max(b[1])) {
                buckets.entry((i, j)).or_default().push(id as u32);
            }
        }
    }
    let mut keys: Vec<(i64, i64)> = buckets.keys().copied().collect();
    keys.sort_unstable();
    let mut splits: Vec<(u32, f64, Coord<f64>)> = Vec::new();
    for cellkey in keys {
        let ids = &buckets[&cellkey];
        for x in 0..ids.len() {
            for y in x + 1..ids.len() {
                let (si, sj) = (ids[x], ids[y]);
                let ((a, b), (c, d)) = (ends(rings, segs[si as usize]), ends(rings, segs[sj as usize]));
                // Test each pair once: in the cell holding the low corner of the boxes' overlap.
                let lo = [a[0].min(b[0]).max(c[0].min(d[0])), a[1].min(b[1]).max(c[1].min(d[1]))];
                if lo[0] > a[0].max(b[0]).min(c[0].max(d[0])) || lo[1] > a[1].max(b[1]).min(c[1].max(d[1])) {
                    continue;
                }
                if (key(lo[0]), key(lo[1])) != cellkey {
                    continue;
                }
                pair_splits((si, a, b), (sj, c, d), &mut splits);
            }
        }
    }
    splits.sort_by(|x, y| x.0.cmp(&y.0).then(x.1.total_cmp(&y.1)));
    splits
}

/// Adds to `splits` the points where segments `si` (a → b) and `sj`
/// (c → d) meet, for each segment they lie inside.
fn pair_splits(
    (si, a, b): (u32, [f64; 2], [f64; 2]),
    (sj, c, d): (u32, [f64; 2], [f64; 2]),
    splits: &mut Vec<(u32, f64, Coord<f64>)>,
) {
    let l1 = Line::new(Coord { x: a[0], y: a[1] }, Coord { x: b[0], y: b[1] });
    let l2 = Line::new(Coord { x: c[0], y: c[1] }, Coord { x: d[0], y: d[1] });
    let pts: Vec<Coord<f64>> = match line_intersection(l1, l2) {
        None => return,
        Some(LineIntersection::SinglePoint { intersection, .. }) => vec![intersection],
        Some(LineIntersection::Collinear { intersection }) => {
            vec![intersection.start, intersection.end]
        }
    };
    for p in pts {
        if let Some(t) = interior_t(a, b, p) {
            splits.push((si, t, p));
        }
        if let Some(t) = interior_t(c, d, p) {
            splits.push((sj, t, p));
        }
    }
}

/// Rebuilds the rings with the (sorted) split points of each of their
/// `nsegs` segments in order along it.
fn insert_splits(rings: &mut [Ring], nsegs: usize, splits: Vec<(u32, f64, Coord<f64>)>) {
    let mut per_seg: Vec<Vec<[f64; 2]>> = vec![Vec::new(); nsegs];
    for (s, _, p) in splits {
        let v = &mut per_seg[s as usize];
        if v.last() != Some(&[p.x, p.y]) {
            v.push([p.x, p.y]);
        }
    }
    let mut id = 0;
    for ring in rings.iter_mut() {
        let mut out = Vec::with_capacity(ring.points.len());
        for &p in &ring.points {
            out.push(p);
            out.extend(per_seg[id].iter().copied());
            id += 1;
        }
        out.dedup();
        ring.points = out;
    }
}
