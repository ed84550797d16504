//! Partial covering (paper, "Handling Partial Covering"): one visible feature
//! per triangle.
//!
//! The candidates of a triangle are the minimal features containing it (no
//! other containing feature has a strictly smaller submesh inside theirs, so
//! features with identical submeshes are all candidates). One candidate, or
//! candidates of a single class: the smallest one is visible. Candidates of
//! several classes make an *overlap*; an overlap region is a connected set of
//! triangles with the same candidate set. Per region:
//! 1. smaller than `min_overlap_mm2`: dropped, i.e. given to the candidate
//!    with the largest submesh (the overlap is removed from the others);
//! 2. else if a candidate's class is in the priority list: the best-ranked
//!    class wins (its smallest candidate);
//! 3. else the candidate with the longest boundary along the region's
//!    boundary wins (ties: the smaller feature).

use std::collections::{HashMap, VecDeque};

use landscaper_triangulate::Mesh;

use crate::adjacency::{Adjacency, NONE};
use crate::tree::Tree;
use crate::winding::Windings;

/// Visible features and how overlaps were resolved.
pub(crate) struct Resolved {
    /// Visible feature per triangle (`u32::MAX` = base).
    pub visible: Vec<u32>,
    /// Overlap regions decided by the priority list.
    pub by_priority: usize,
    /// Overlap regions decided by boundary length.
    pub by_boundary: usize,
    /// Overlap regions below `min_overlap_mm2`.
    pub tiny: usize,
}

fn len(m: &Mesh, a: u32, b: u32) -> f64 {
    let (p, q) = (m.vertices[a as usize], m.vertices[b as usize]);
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
}

/// Resolves overlaps. `rank[class]` is the priority position (`usize::MAX` = unlisted).
#[allow(clippy::too_many_arguments)]
pub(crate) fn resolve(
    m: &Mesh,
    adj: &Adjacency,
    w: &Windings,
    tree: &Tree,
    class: &[u16],
    rank: &[usize],
    tri_area: &[f64],
    min_overlap: f64,
) -> Resolved {
    let cs = candidate_sets(tree, class);
    let n = m.triangles.len();
    let mut visible: Vec<u32> = w.of.iter().map(|&s| cs.state_visible[s as usize]).collect();
    let cset_of = |t: usize| cs.state_cset[w.of[t] as usize];
    let mut done = vec![false; n];
    let mut out = Resolved { visible: Vec::new(), by_priority: 0, by_boundary: 0, tiny: 0 };
    let mut queue = VecDeque::new();
    for start in 0..n {
        let c = cset_of(start);
        if c == NONE || done[start] {
            continue;
        }
        let region = overlap_region(start, adj, &cset_of, &mut done, &mut queue);
        let cands = &cs.csets[c as usize];
        let area: f64 = region.iter().map(|&t| tri_area[t]).sum();
        let best_rank = cands.iter().map(|&f| rank[class[f as usize] as usize]).min().unwrap_or(usize::MAX);
        let smallest_of = |it: &mut dyn Iterator<Item = u32>| it.min_by(|&a, &b| tree.cmp(a, b)).unwrap_or(u32::MAX);
        let winner = if area < min_overlap {
            out.tiny += 1;
            cands.iter().copied().max_by(|&a, &b| tree.cmp(a, b)).unwrap_or(u32::MAX)
        } else if best_rank != usize::MAX {
            out.by_priority += 1;
            smallest_of(&mut cands.iter().copied().filter(|&f| rank[class[f as usize] as usize] == best_rank))
        } else {
            out.by_boundary += 1;
            longest_boundary(m, adj, tree, &region, cands, &|u| cset_of(u) == c)
        };
        for &t in &region {
            visible[t] = winner;
        }
    }
    out.visible = visible;
    out
}

/// The candidate sets of the winding states, interned, and the directly
/// visible feature of the states without an overlap.
struct Candidates {
    /// The distinct candidate sets of overlapping classes.
    csets: Vec<Vec<u32>>,
    /// Per state: its index into `csets`, or [`NONE`] if it has no overlap.
    state_cset: Vec<u32>,
    /// Per state without an overlap: its visible feature (`u32::MAX` = base).
    state_visible: Vec<u32>,
}

/// The candidates of every state: its minimal features.
fn candidate_sets(tree: &Tree, class: &[u16]) -> Candidates {
    let mut cset_ids: HashMap<Vec<u32>, u32> = HashMap::new();
    let mut csets: Vec<Vec<u32>> = Vec::new();
    let mut state_cset = vec![NONE; tree.sets.len()];
    let mut state_visible = vec![u32::MAX; tree.sets.len()];
    for (s, set) in tree.sets.iter().enumerate() {
        let cands: Vec<u32> =
            set.iter().copied().filter(|&g| !set.iter().any(|&h| tree.strictly_inside(h, g))).collect();
        let Some(&first) = cands.first() else {
            continue;
        };
        if cands.iter().all(|&c| class[c as usize] == class[first as usize]) {
            state_visible[s] = cands.iter().copied().min_by(|&a, &b| tree.cmp(a, b)).unwrap_or(u32::MAX);
        } else {
            let n = csets.len() as u32;
            state_cset[s] = *cset_ids.entry(cands.clone()).or_insert_with(|| {
                csets.push(cands);
                n
            });
        }
    }
    Candidates { csets, state_cset, state_visible }
}

/// The overlap region of triangle `start`: flood fill over the triangles
/// with the same candidate set, marking them `done`, in visiting order.
fn overlap_region(
    start: usize,
    adj: &Adjacency,
    cset_of: &impl Fn(usize) -> u32,
    done: &mut [bool],
    queue: &mut VecDeque<usize>,
) -> Vec<usize> {
    let c = cset_of(start);
    let mut region = Vec::new();
    done[start] = true;
    queue.push_back(start);
    while let Some(t) = queue.pop_front() {
        region.push(t);
        for &u in &adj.nbr[t] {
            if u != NONE && !done[u as usize] && cset_of(u as usize) == c {
                done[u as usize] = true;
                queue.push_back(u as usize);
            }
        }
    }
    region
}

/// The candidate with the longest boundary along the region's boundary
/// (`same(u)`: triangle `u` is in the region's overlap); ties go to the
/// smaller feature.
fn longest_boundary(
    m: &Mesh,
    adj: &Adjacency,
    tree: &Tree,
    region: &[usize],
    cands: &[u32],
    same: &impl Fn(usize) -> bool,
) -> u32 {
    let mut length = vec![0.0f64; cands.len()];
    for &t in region {
        let tri = &m.triangles[t];
        for k in 0..3 {
            let u = adj.nbr[t][k];
            if u != NONE && same(u as usize) {
                continue;
            }
            let e = adj.constraint[t][k];
            if e == NONE {
                continue;
            }
            let l = len(m, tri[k], tri[(k + 1) % 3]);
            for (x, &f) in cands.iter().enumerate() {
                if m.constraints[e as usize].boundaries.iter().any(|b| b.feature == f) {
                    length[x] += l;
                }
            }
        }
    }
    // Longest first; ties go to the smaller feature.
    (0..cands.len())
        .min_by(|&a, &b| length[b].total_cmp(&length[a]).then(tree.cmp(cands[a], cands[b])))
        .map_or(u32::MAX, |x| cands[x])
}
