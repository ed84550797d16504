//! Ring building blocks: joining way pieces into rings by node id, closing
//! small gaps by distance, and deciding ring nesting by containment.

use std::collections::HashMap;

use geo_types::Coord;

/// Result of joining way pieces by their end node ids.
#[derive(Debug, Default)]
pub(crate) struct Joined {
    /// Closed node-id sequences (first == last), with the indices of the
    /// pieces they are made of.
    pub closed: Vec<(Vec<i64>, Vec<usize>)>,
    /// Chains that could not be closed by node id, with their pieces.
    pub open: Vec<(Vec<i64>, Vec<usize>)>,
}

/// Joins node-id pieces (ways, any order and direction) into rings.
///
/// Greedy: each chain is extended at its end, then at its start, with any
/// unused piece that shares the end node, until it closes or cannot grow.
/// Deterministic for a given input order.
pub(crate) fn join_by_id(pieces: &[&[i64]]) -> Joined {
    let mut out = Joined::default();
    let mut ends: HashMap<i64, Vec<usize>> = HashMap::new();
    let mut open_idx = Vec::new();
    for (i, p) in pieces.iter().enumerate() {
        if p.len() < 2 {
            continue;
        }
        if p.first() == p.last() {
            out.closed.push((p.to_vec(), vec![i]));
            continue;
        }
        ends.entry(p[0]).or_default().push(i);
        ends.entry(p[p.len() - 1]).or_default().push(i);
        open_idx.push(i);
    }
    let mut used = vec![false; pieces.len()];
    let take = |node: i64, used: &mut Vec<bool>| -> Option<usize> {
        let cands = ends.get(&node)?;
        let j = *cands.iter().find(|&&j| !used[j])?;
        used[j] = true;
        Some(j)
    };
    for &i in &open_idx {
        if used[i] {
            continue;
        }
        used[i] = true;
        let mut chain: Vec<i64> = pieces[i].to_vec();
        let mut parts = vec![i];
        loop {
            if chain.first() == chain.last() {
                break;
            }
            let end = *chain.last().unwrap_or(&0);
            if let Some(j) = take(end, &mut used) {
                parts.push(j);
                let p = pieces[j];
                if p[0] == end {
                    chain.extend_from_slice(&p[1..]);
                } else {
                    chain.extend(p[..p.len() - 1].iter().rev());
                }
                continue;
            }
            let start = chain[0];
            if let Some(j) = take(start, &mut used) {
                parts.push(j);
                let p = pieces[j];
                let mut front: Vec<i64> = if p[p.len() - 1] == start {
                    p[..p.len() - 1].to_vec()
                } else {
                    p[1..].iter().rev().copied().collect()
                };
                front.extend_from_slice(&chain);
                chain = front;
                continue;
            }
            break;
        }
        if chain.first() == chain.last() {
            out.closed.push((chain, parts));
        } else {
            out.open.push((chain, parts));
        }
    }
    out
}

/// A chain of coordinates with a flag.
pub(crate) type FlaggedChain = (Vec<Coord<f64>>, bool);

fn dist2(a: Coord<f64>, b: Coord<f64>) -> f64 {
    (a.x - b.x).powi(2) + (a.y - b.y).powi(2)
}

/// Joins and closes open coordinate chains whose ends are within `tol`
/// degrees (ends that are distinct nodes, possibly at the same location).
/// Returns the rings closed this way and the number of joins made; chains
/// that stay open remain in `open`.
/// Each chain carries a flag (e.g. "made of inner members only") that is
/// and-ed when chains are joined.
pub(crate) fn close_gaps(open: &mut Vec<FlaggedChain>, tol: f64) -> (Vec<FlaggedChain>, u64) {
    let tol2 = tol * tol;
    let mut closed = Vec::new();
    let mut gaps = 0;
    loop {
        let mut changed = false;
        let mut i = 0;
        while i < open.len() {
            let (first, last) = (open[i].0[0], open[i].0[open[i].0.len() - 1]);
            if open[i].0.len() >= 3 && dist2(first, last) <= tol2 {
                let (mut ring, flag) = open.swap_remove(i);
                if first != last {
                    ring.push(first);
                }
                gaps += 1;
                closed.push((ring, flag));
                changed = true;
                continue;
            }
            // Find another chain to append at the end of chain i.
            let mut joined = false;
            for j in 0..open.len() {
                if j == i {
                    continue;
                }
                let (f, l) = (open[j].0[0], open[j].0[open[j].0.len() - 1]);
                let (rev, ok) = if dist2(last, f) <= tol2 {
                    (false, true)
                } else if dist2(last, l) <= tol2 {
                    (true, true)
                } else {
                    (false, false)
                };
                if !ok {
                    continue;
                }
                let (mut other, other_flag) = open.remove(j);
                let i2 = if j < i { i - 1 } else { i };
                if rev {
                    other.reverse();
                }
                open[i2].1 &= other_flag;
                let chain = &mut open[i2].0;
                if chain[chain.len() - 1] == other[0] {
                    chain.extend_from_slice(&other[1..]);
                } else {
                    chain.extend_from_slice(&other);
                }
                gaps += 1;
                joined = true;
                break;
            }
            if joined {
                changed = true;
                continue;
            }
            i += 1;
        }
        if !changed {
            break;
        }
    }
    (closed, gaps)
}

/// Twice the signed area (shoelace) of a closed ring; positive when
/// counter-clockwise.
pub(crate) fn signed_area2(ring: &[Coord<f64>]) -> f64 {
    ring.windows(2).map(|w| w[0].x * w[1].y - w[1].x * w[0].y).sum()
}

/// Where a point lies relative to a closed ring.
#[derive(Debug, PartialEq, Eq)]
pub(crate) enum Side {
    Inside,
    Outside,
    Boundary,
}

/// Point-in-ring by crossing number, with exact boundary detection.
pub(crate) fn side(p: Coord<f64>, ring: &[Coord<f64>]) -> Side {
    let mut inside = false;
    for w in ring.windows(2) {
        let (a, b) = (w[0], w[1]);
        let cross = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
        if cross == 0.0 && p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y) {
            return Side::Boundary;
        }
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    if inside {
        Side::Inside
    } else {
        Side::Outside
    }
}

/// A ring prepared for nesting.
pub(crate) struct RingInfo {
    pub coords: Vec<Coord<f64>>,
    pub area: f64,
    pub min: Coord<f64>,
    pub max: Coord<f64>,
}

impl RingInfo {
    pub(crate) fn new(coords: Vec<Coord<f64>>) -> Self {
        let area = signed_area2(&coords).abs() / 2.0;
        let mut min = coords[0];
        let mut max = coords[0];
        for c in &coords {
            min.x = min.x.min(c.x);
            min.y = min.y.min(c.y);
            max.x = max.x.max(c.x);
            max.y = max.y.max(c.y);
        }
        RingInfo { coords, area, min, max }
    }

    /// Whether this ring contains ring `other` (decided by the first vertex
    /// of `other`, or its first edge midpoint, not on this ring's boundary).
    fn contains(&self, other: &RingInfo) -> bool {
        if other.area > self.area
            || other.min.x < self.min.x
            || other.min.y < self.min.y
            || other.max.x > self.max.x
            || other.max.y > self.max.y
        {
            return false;
        }
        let mids = other.coords.windows(2).map(|w| Coord { x: (w[0].x + w[1].x) / 2.0, y: (w[0].y + w[1].y) / 2.0 });
        for p in other.coords.iter().copied().chain(mids) {
            match side(p, &self.coords) {
                Side::Inside => return true,
                Side::Outside => return false,
                Side::Boundary => {}
            }
        }
        false
    }
}

/// For each ring, its nesting depth (number of rings containing it) and its
/// direct parent (the smallest ring containing it).
pub(crate) fn nesting(rings: &[RingInfo]) -> Vec<(usize, Option<usize>)> {
    let n = rings.len();
    // Sort by area descending so that only larger rings are tested as containers.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| rings[b].area.total_cmp(&rings[a].area).then(a.cmp(&b)));
    let mut result = vec![(0usize, None); n];
    for (k, &i) in order.iter().enumerate() {
        let mut depth = 0;
        let mut parent: Option<usize> = None;
        for &j in &order[..k] {
            if rings[j].contains(&rings[i]) {
                depth += 1;
                if parent.is_none_or(|p| rings[j].area < rings[p].area) {
                    parent = Some(j);
                }
            }
        }
        result[i] = (depth, parent);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn joins_any_order_and_direction() {
        let a = [1, 2, 3];
        let b = [5, 4, 3];
        let c = [5, 6, 1];
        let j = join_by_id(&[&a, &b, &c]);
        assert_eq!(j.open.len(), 0);
        assert_eq!(j.closed.len(), 1);
        assert_eq!(j.closed[0].0.len(), 7);
        assert_eq!(j.closed[0].1.len(), 3);
    }

    #[test]
    fn open_stays_open() {
        let a = [1, 2, 3];
        let b = [3, 4];
        let j = join_by_id(&[&a, &b]);
        assert_eq!(j.closed.len(), 0);
        assert_eq!(j.open, vec![(vec![1, 2, 3, 4], vec![0, 1])]);
    }

    #[test]
    fn gap_closing() {
        let c = |x, y| Coord { x, y };
        let mut open = vec![
            (vec![c(0.0, 0.0), c(1.0, 0.0), c(1.0, 1.0)], true),
            (vec![c(1.0, 1.0 + 1e-8), c(0.0, 1.0), c(0.0, 1e-8)], false),
        ];
        let (closed, gaps) = close_gaps(&mut open, 1e-6);
        assert!(open.is_empty());
        assert_eq!(closed.len(), 1);
        assert_eq!(gaps, 2);
        assert_eq!(closed[0].0.first(), closed[0].0.last());
        assert!(!closed[0].1);
    }

    #[test]
    fn point_in_ring() {
        let c = |x, y| Coord { x, y };
        let sq = [c(0.0, 0.0), c(2.0, 0.0), c(2.0, 2.0), c(0.0, 2.0), c(0.0, 0.0)];
        assert_eq!(side(c(1.0, 1.0), &sq), Side::Inside);
        assert_eq!(side(c(3.0, 1.0), &sq), Side::Outside);
        assert_eq!(side(c(2.0, 1.0), &sq), Side::Boundary);
        assert_eq!(side(c(0.0, 0.0), &sq), Side::Boundary);
    }
}
