//! Cutting a surface's breaklines (e.g. the TIN's edges) at a footprint's
//! boundary, so that the footprint triangulation can contain them: the
//! boundary rings gain a vertex wherever a breakline crosses or touches them,
//! and the breaklines are split into pieces that never cross the boundary.

use std::collections::HashMap;

use crate::kernel::footprint::{segments, snap2, Ring, EPS_MM};
use landscaper_geom::{cross, Seg, SegGrid};

/// The footprint rings refined at the breaklines, and the breakline pieces.
#[derive(Debug, Clone, PartialEq)]
pub struct Cut {
    /// The rings with the crossing and touching points of breaklines inserted,
    /// same orientation and order as the input.
    pub rings: Vec<Ring>,
    /// Breakline pieces that do not cross the boundary, do not run along it,
    /// and lie (at least partly) inside the footprint's bounding box. Their
    /// endpoints on the boundary are exactly ring vertices.
    pub segments: Vec<Seg>,
}

fn dist2(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)
}

fn key(p: [f64; 2]) -> (u64, u64) {
    (p[0].to_bits(), p[1].to_bits())
}

/// Merges points closer than [`EPS_MM`]: each point maps to the first point
/// given near it, so no two vertices of a footprint triangulation are closer
/// (the terrain's own vertices can be, where feature boundaries cross).
#[derive(Default)]
struct Merger {
    cells: HashMap<(i64, i64), Vec<[f64; 2]>>,
}

impl Merger {
    fn point(&mut self, p: [f64; 2]) -> [f64; 2] {
        let c = ((p[0] / EPS_MM).floor() as i64, (p[1] / EPS_MM).floor() as i64);
        for dx in -1..=1 {
            for dy in -1..=1 {
                if let Some(list) = self.cells.get(&(c.0 + dx, c.1 + dy)) {
                    if let Some(&q) = list.iter().find(|&&q| dist2(p, q) <= EPS_MM * EPS_MM) {
                        return q;
                    }
                }
            }
        }
        self.cells.entry(c).or_default().push(p);
        p
    }
}

/// Cuts `breaklines` at the boundary of the cleaned `rings`.
pub fn cut(rings: &[Ring], breaklines: &[Seg]) -> Cut {
    if breaklines.is_empty() {
        return Cut { rings: rings.to_vec(), segments: Vec::new() };
    }
    let grid = SegGrid::new(segments(rings));
    let (lo, hi) = landscaper_geom::bounds(rings[0].iter().copied());
    // Split points per boundary segment: (parameter, point).
    let mut splits: Vec<Vec<(f64, [f64; 2])>> = vec![Vec::new(); grid.segs.len()];
    let mut pieces: Vec<Seg> = Vec::new();
    let mut near = Vec::new();
    let mut stops: Vec<(f64, [f64; 2])> = Vec::new();
    let mut merge = Merger::default();
    for r in rings {
        for &p in r {
            merge.point(p);
        }
    }
    for e in breaklines {
        let (p, q) = (merge.point(snap2(e[0])), merge.point(snap2(e[1])));
        if dist2(p, q) <= EPS_MM * EPS_MM {
            continue;
        }
        let b = landscaper_geom::bbox(e);
        if b[1][0] < lo[0] - EPS_MM || b[0][0] > hi[0] + EPS_MM || b[1][1] < lo[1] - EPS_MM || b[0][1] > hi[1] + EPS_MM
        {
            continue;
        }
        grid.query([[b[0][0] - EPS_MM, b[0][1] - EPS_MM], [b[1][0] + EPS_MM, b[1][1] + EPS_MM]], &mut near);
        stops.clear();
        stops.push((0.0, p));
        stops.push((1.0, q));
        for &si in &near {
            meet(grid.segs[si as usize], [p, q], &mut stops, &mut splits[si as usize]);
        }
        stops.sort_by(|x, y| x.0.total_cmp(&y.0));
        for w in chain_points(&stops, p, q).windows(2) {
            let m = [(w[0][0] + w[1][0]) / 2.0, (w[0][1] + w[1][1]) / 2.0];
            if m[0] < lo[0] || m[0] > hi[0] || m[1] < lo[1] || m[1] > hi[1] {
                continue;
            }
            if grid.distance_within(m, EPS_MM, &mut near).is_some() {
                continue; // runs along the boundary
            }
            pieces.push([w[0], w[1]]);
        }
    }
    let (rings, merged) = refine_rings(rings, &mut splits);
    Cut { rings, segments: final_segments(pieces, &merged) }
}

/// Where the breakline `[p, q]` meets the boundary segment `s`: its stops
/// (parameter along the breakline, point) go to `stops`, the split points of
/// `s` (parameter along `s`, point) to `split`.
fn meet(s: Seg, [p, q]: [[f64; 2]; 2], stops: &mut Vec<(f64, [f64; 2])>, split: &mut Vec<(f64, [f64; 2])>) {
    let len_e = dist2(p, q).sqrt();
    let (a, c) = (s[0], s[1]);
    let len_s = dist2(a, c).sqrt();
    let (dp, dq) = (cross(a, c, p) / len_s, cross(a, c, q) / len_s);
    // Breakline endpoints on the boundary segment.
    for (t, x, dx) in [(0.0, p, dp), (1.0, q, dq)] {
        if dx.abs() > EPS_MM {
            continue;
        }
        let u = ((x[0] - a[0]) * (c[0] - a[0]) + (x[1] - a[1]) * (c[1] - a[1])) / (len_s * len_s);
        if u * len_s <= -EPS_MM || (1.0 - u) * len_s <= -EPS_MM {
            continue;
        }
        if u * len_s <= EPS_MM {
            stops.push((t, a));
        } else if (1.0 - u) * len_s <= EPS_MM {
            stops.push((t, c));
        } else {
            split.push((u, x));
        }
    }
    // A proper crossing.
    if (dp > EPS_MM && dq < -EPS_MM) || (dp < -EPS_MM && dq > EPS_MM) {
        let (da, dc) = (cross(p, q, a) / len_e, cross(p, q, c) / len_e);
        if (da > EPS_MM && dc > EPS_MM) || (da < -EPS_MM && dc < -EPS_MM) {
            return;
        }
        let t = dp / (dp - dq);
        if da.abs() <= EPS_MM {
            stops.push((t, a));
        } else if dc.abs() <= EPS_MM {
            stops.push((t, c));
        } else {
            let x = snap2([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
            let u = da / (da - dc);
            split.push((u, x));
            stops.push((t, x));
        }
    }
}

/// The points of a breakline `p -> q` through its sorted `stops`: endpoints
/// snapped onto a boundary vertex replace the raw endpoint, and points
/// closer than [`EPS_MM`] to the previous one are dropped.
fn chain_points(stops: &[(f64, [f64; 2])], p: [f64; 2], q: [f64; 2]) -> Vec<[f64; 2]> {
    let mut chain: Vec<[f64; 2]> = Vec::with_capacity(stops.len());
    for (i, &(t, x)) in stops.iter().enumerate() {
        let raw_end = (i == 0 && t == 0.0 && x == p) || (t == 1.0 && x == q);
        if raw_end && stops.iter().any(|&(t2, x2)| t2 == t && x2 != x) {
            continue;
        }
        if chain.last().is_none_or(|&l| dist2(l, x) > EPS_MM * EPS_MM) {
            chain.push(x);
        }
    }
    chain
}

/// Split points merged into a ring point: bits of the one -> the other.
type Merged = HashMap<(u64, u64), [f64; 2]>;

/// The rings with their split points inserted (`splits` per ring segment,
/// in ring order); split points closer than [`EPS_MM`] to a kept point merge
/// into it (the map from the one to the other is returned too).
fn refine_rings(rings: &[Ring], splits: &mut [Vec<(f64, [f64; 2])>]) -> (Vec<Ring>, Merged) {
    let mut merged: Merged = HashMap::new();
    let mut out = Vec::with_capacity(rings.len());
    let mut si = 0;
    for r in rings {
        let mut ring = Vec::with_capacity(r.len());
        for i in 0..r.len() {
            let (a, c) = (r[i], r[(i + 1) % r.len()]);
            ring.push(a);
            let sp = &mut splits[si];
            si += 1;
            sp.sort_by(|x, y| x.0.total_cmp(&y.0));
            let mut last = a;
            for &(_, x) in sp.iter() {
                if dist2(last, x) <= EPS_MM * EPS_MM {
                    merged.insert(key(x), last);
                } else if dist2(c, x) <= EPS_MM * EPS_MM {
                    merged.insert(key(x), c);
                } else {
                    ring.push(x);
                    last = x;
                }
            }
        }
        out.push(ring);
    }
    (out, merged)
}

/// The breakline pieces with merged points moved, degenerate ones dropped,
/// each directed from its lower to its higher end, sorted and deduplicated.
fn final_segments(pieces: Vec<Seg>, merged: &Merged) -> Vec<Seg> {
    let fix = |p: [f64; 2]| merged.get(&key(p)).copied().unwrap_or(p);
    let mut segs: Vec<Seg> = pieces.into_iter().map(|s| [fix(s[0]), fix(s[1])]).filter(|s| s[0] != s[1]).collect();
    for s in &mut segs {
        if (s[1][0], s[1][1]) < (s[0][0], s[0][1]) {
            s.swap(0, 1);
        }
    }
    segs.sort_by(|x, y| {
        x.iter()
            .flatten()
            .zip(y.iter().flatten())
            .map(|(a, b)| a.total_cmp(b))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    segs.dedup();
    segs
}

/// Appends to `out` the pieces between consecutive `stops` (parameter, point)
/// of one segment whose ends are the stops at 0 and 1; stops closer than
/// [`EPS_MM`] to a kept one (the ends first) are dropped.
fn chain(stops: &mut [(f64, [f64; 2])], out: &mut Vec<Seg>) {
    stops.sort_by(|x, y| x.0.total_cmp(&y.0));
    let (first, last) = (stops[0].1, stops[stops.len() - 1].1);
    let mut prev = first;
    for &(_, x) in stops.iter() {
        if dist2(prev, x) > EPS_MM * EPS_MM && dist2(last, x) > EPS_MM * EPS_MM {
            out.push([prev, x]);
            prev = x;
        }
    }
    out.push([prev, last]);
}

/// `segs` (pieces that do not cross each other) and `extra` (segments that
/// do not cross each other either, e.g. letter outlines), both split where a
/// segment of one set crosses or touches a segment of the other, so that they
/// can all be constraints of one triangulation. Crossing points are snapped
/// to single precision ([`crate::kernel::footprint::snap`]).
pub fn split_crossings(segs: Vec<Seg>, extra: &[Seg]) -> Vec<Seg> {
    if extra.is_empty() || segs.is_empty() {
        let mut out = segs;
        out.extend_from_slice(extra);
        return out;
    }
    let grid = SegGrid::new(segs);
    let mut at_seg: Vec<Vec<(f64, [f64; 2])>> = vec![Vec::new(); grid.segs.len()];
    let mut near = Vec::new();
    let mut out = Vec::new();
    for e in extra {
        let (p, q) = (e[0], e[1]);
        let len_e = dist2(p, q).sqrt();
        if len_e <= EPS_MM {
            continue;
        }
        let b = landscaper_geom::bbox(e);
        grid.query([[b[0][0] - EPS_MM, b[0][1] - EPS_MM], [b[1][0] + EPS_MM, b[1][1] + EPS_MM]], &mut near);
        let mut stops: Vec<(f64, [f64; 2])> = vec![(0.0, p), (1.0, q)];
        for &si in &near {
            let [a, c] = grid.segs[si as usize];
            let len_s = dist2(a, c).sqrt();
            let (da, dc) = (cross(p, q, a) / len_e, cross(p, q, c) / len_e);
            let (dp, dq) = (cross(a, c, p) / len_s, cross(a, c, q) / len_s);
            let along_e =
                |x: [f64; 2]| ((x[0] - p[0]) * (q[0] - p[0]) + (x[1] - p[1]) * (q[1] - p[1])) / (len_e * len_e);
            let along_s =
                |x: [f64; 2]| ((x[0] - a[0]) * (c[0] - a[0]) + (x[1] - a[1]) * (c[1] - a[1])) / (len_s * len_s);
            // An end of the segment on e: split e there.
            for (x, dx) in [(a, da), (c, dc)] {
                let t = along_e(x);
                if dx.abs() <= EPS_MM && t * len_e > EPS_MM && (1.0 - t) * len_e > EPS_MM {
                    stops.push((t, x));
                }
            }
            // An end of e on the segment: split the segment there.
            for (x, dx) in [(p, dp), (q, dq)] {
                let u = along_s(x);
                if dx.abs() <= EPS_MM && u * len_s > EPS_MM && (1.0 - u) * len_s > EPS_MM {
                    at_seg[si as usize].push((u, x));
                }
            }
            // A proper crossing.
            let crosses = ((da > EPS_MM && dc < -EPS_MM) || (da < -EPS_MM && dc > EPS_MM))
                && ((dp > EPS_MM && dq < -EPS_MM) || (dp < -EPS_MM && dq > EPS_MM));
            if crosses {
                let u = da / (da - dc);
                let x = snap2([a[0] + u * (c[0] - a[0]), a[1] + u * (c[1] - a[1])]);
                at_seg[si as usize].push((u, x));
                stops.push((along_e(x), x));
            }
        }
        chain(&mut stops, &mut out);
    }
    for (si, mut sp) in at_seg.into_iter().enumerate() {
        let [a, c] = grid.segs[si];
        sp.push((0.0, a));
        sp.push((1.0, c));
        chain(&mut sp, &mut out);
    }
    out.retain(|s| s[0] != s[1]);
    out
}
