//! Recovering, after all splits, which constraint edges each input piece runs
//! along, and which faces lie inside the region.
//!
//! spade splits existing constraint edges when a new constraint crosses them
//! (and, for split points it cannot place exactly, may route the old
//! constraint through a nearby vertex). Rather than tracking those internals,
//! every piece `from → to` is walked at the end along constraint edges: a
//! depth-first search that only moves forward along the piece (its projection
//! parameter increases, up to rounding slack; no vertex twice) and prefers the
//! vertex closest to the line.

use std::collections::{BTreeMap, VecDeque};

use spade::handles::{FixedDirectedEdgeHandle, FixedVertexHandle};
use spade::Triangulation;

use crate::constraints::Piece;
use crate::{Boundary, Cdt, REGION};

/// Boundaries per undirected constraint edge `(a, b)`, `a < b`.
pub(crate) type Bounds = BTreeMap<(u32, u32), Vec<Boundary>>;

/// The most vertices a single walk may visit before giving up.
const WALK_BUDGET: usize = 20_000;

/// The vertex chain of constraint edges from `from` to `to`, or `None`.
fn chain(cdt: &Cdt, from: u32, to: u32) -> Option<Vec<u32>> {
    let pos = |v: u32| cdt.vertex(FixedVertexHandle::from_index(v as usize)).position();
    let (pa, pb) = (pos(from), pos(to));
    let (dx, dy) = (pb.x - pa.x, pb.y - pa.y);
    let l2 = dx * dx + dy * dy;
    if l2 == 0.0 {
        return None;
    }
    let len = l2.sqrt();
    let t = |v: u32| {
        let p = pos(v);
        ((p.x - pa.x) * dx + (p.y - pa.y) * dy) / l2
    };
    let dist = |v: u32| {
        let p = pos(v);
        ((p.x - pa.x) * dy - (p.y - pa.y) * dx).abs() / len
    };
    let max_dist = 0.5 * len + 1e-9;
    // Split vertices may sit a rounding error behind or beyond the piece.
    let slack = crate::constraints::SNAP_MM / len;
    // Explicit DFS: stack of (vertex, candidates not yet tried).
    let mut path = vec![from];
    let mut stack: Vec<Vec<u32>> = Vec::new();
    let mut budget = WALK_BUDGET;
    let candidates = |c: u32, path: &[u32]| -> Vec<u32> {
        let tc = t(c);
        let mut out: Vec<(bool, f64, u32)> = cdt
            .vertex(FixedVertexHandle::from_index(c as usize))
            .out_edges()
            .filter(|e| e.is_constraint_edge())
            .map(|e| e.to().fix().index() as u32)
            .filter(|&w| w == to || (t(w) > tc - slack && t(w) < 1.0 + slack && dist(w) <= max_dist))
            .filter(|w| !path.contains(w))
            .map(|w| (w != to, dist(w), w))
            .collect();
        // Tried last first: reverse order of preference.
        out.sort_by(|a, b| b.0.cmp(&a.0).then(b.1.total_cmp(&a.1)).then(b.2.cmp(&a.2)));
        out.into_iter().map(|x| x.2).collect()
    };
    stack.push(candidates(from, &path));
    while let Some(top) = stack.last_mut() {
        match top.pop() {
            Some(w) => {
                path.push(w);
                if w == to {
                    return Some(path);
                }
                budget = budget.checked_sub(1)?;
                let c = candidates(w, &path);
                stack.push(c);
            }
            None => {
                stack.pop();
                path.pop();
            }
        }
    }
    None
}

/// Boundaries on every constraint edge, how many pieces could not be walked,
/// and the largest distance (mm) of a walked chain's vertex from its piece.
pub(crate) fn recover(cdt: &Cdt, pieces: &[Piece]) -> (Bounds, usize, f64) {
    let mut deviation: f64 = 0.0;
    let mut bounds = Bounds::new();
    for e in cdt.undirected_edges() {
        if e.is_constraint_edge() {
            let [a, b] = e.vertices().map(|v| v.fix().index() as u32);
            bounds.insert((a.min(b), a.max(b)), Vec::new());
        }
    }
    let mut failed = 0;
    for p in pieces {
        match chain(cdt, p.from, p.to) {
            Some(vs) => {
                let pos = |v: u32| cdt.vertex(FixedVertexHandle::from_index(v as usize)).position();
                let (pa, pb) = (pos(p.from), pos(p.to));
                let (dx, dy) = (pb.x - pa.x, pb.y - pa.y);
                let len = (dx * dx + dy * dy).sqrt();
                for &v in &vs {
                    let q = pos(v);
                    deviation = deviation.max(((q.x - pa.x) * dy - (q.y - pa.y) * dx).abs() / len);
                }
                for w in vs.windows(2) {
                    let (a, b) = (w[0], w[1]);
                    let key = (a.min(b), a.max(b));
                    bounds.entry(key).or_default().push(Boundary { feature: p.feature, forward: a < b });
                }
            }
            None => failed += 1,
        }
    }
    if failed > 0 {
        tracing::warn!(failed, "feature boundary segments lost in the triangulation");
    }
    (bounds, failed, deviation)
}

/// The change of the region winding number when crossing `e` from its right
/// face into its left face.
fn region_delta(cdt: &Cdt, bounds: &Bounds, e: FixedDirectedEdgeHandle) -> i32 {
    let h = cdt.directed_edge(e);
    if !h.is_constraint_edge() {
        return 0;
    }
    let (a, b) = (h.from().fix().index() as u32, h.to().fix().index() as u32);
    let key = (a.min(b), a.max(b));
    bounds.get(&key).map_or(0, |bs| {
        bs.iter().filter(|x| x.feature == REGION).map(|x| if x.forward == (a < b) { 1 } else { -1 }).sum()
    })
}

/// Per face index (including the outer face 0): does it lie inside the region?
pub(crate) fn inside_faces(cdt: &Cdt, bounds: &Bounds) -> Vec<bool> {
    let n = cdt.num_all_faces();
    let mut w: Vec<Option<i32>> = vec![None; n];
    let mut queue = VecDeque::new();
    w[0] = Some(0);
    for e in cdt.directed_edges() {
        if e.face().is_outer() {
            let r = e.rev();
            let f = r.face().fix().index();
            if w[f].is_none() {
                w[f] = Some(region_delta(cdt, bounds, r.fix()));
                queue.push_back(f);
            }
        }
    }
    let mut handles = vec![None; n];
    for h in cdt.fixed_inner_faces() {
        handles[h.index()] = Some(h);
    }
    while let Some(f) = queue.pop_front() {
        let wf = w[f].unwrap_or(0);
        let Some(h) = handles[f] else { continue };
        let face = cdt.face(h);
        for e in face.adjacent_edges() {
            let r = e.rev();
            let g = r.face();
            if g.is_outer() {
                continue;
            }
            let gi = g.fix().index();
            if w[gi].is_none() {
                // Crossing e from its left face (f) into its right face (g).
                w[gi] = Some(wf - region_delta(cdt, bounds, e.fix()));
                queue.push_back(gi);
            }
        }
    }
    w.into_iter().map(|x| x.is_some_and(|x| x != 0)).collect()
}
