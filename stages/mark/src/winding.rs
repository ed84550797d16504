//! Region growing of winding numbers over the triangle adjacency (§4.1.2).
//!
//! Per connected component, the largest triangle is the seed: its winding
//! numbers come from one exact ray cast against every constraint edge (all
//! closed rings of the triangulation, also their parts outside the region).
//! A breadth-first search then crosses edges; crossing a constraint edge
//! changes the winding number of each feature whose boundary runs along it,
//! by ±1 according to direction. A triangle's state is the sorted list of its
//! non-zero winding numbers; states are interned.

use std::collections::{BTreeMap, HashMap, VecDeque};

use landscaper_triangulate::{Mesh, REGION};

use crate::adjacency::{crossing, Adjacency, NONE};

/// Winding numbers of every triangle.
pub struct Windings {
    /// Distinct states: sorted `(feature, winding ≠ 0)`; state 0 is the empty one.
    pub states: Vec<Vec<(u32, i32)>>,
    /// State of each triangle.
    pub of: Vec<u32>,
    /// Triangles reached again with a different state (0 for consistent boundaries).
    pub inconsistent: usize,
}

fn apply(s: &[(u32, i32)], d: &[(u32, i32)]) -> Vec<(u32, i32)> {
    let mut m: BTreeMap<u32, i32> = s.iter().copied().collect();
    for &(f, w) in d {
        *m.entry(f).or_insert(0) += w;
    }
    m.into_iter().filter(|x| x.1 != 0).collect()
}

fn area2(m: &Mesh, t: &[u32; 3]) -> f64 {
    let [a, b, c] = t.map(|k| m.vertices[k as usize]);
    (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])
}

/// Winding numbers at `p` from a ray to +x against every constraint edge.
fn ray(m: &Mesh, p: [f64; 2]) -> Vec<(u32, i32)> {
    let mut w: BTreeMap<u32, i32> = BTreeMap::new();
    for c in &m.constraints {
        let (va, vb) = (m.vertices[c.a as usize], m.vertices[c.b as usize]);
        for b in &c.boundaries {
            if b.feature == REGION {
                continue;
            }
            let (s, e) = if b.forward { (va, vb) } else { (vb, va) };
            let left = (e[0] - s[0]) * (p[1] - s[1]) - (p[0] - s[0]) * (e[1] - s[1]);
            if s[1] <= p[1] && p[1] < e[1] && left > 0.0 {
                *w.entry(b.feature).or_insert(0) += 1;
            } else if e[1] <= p[1] && p[1] < s[1] && left < 0.0 {
                *w.entry(b.feature).or_insert(0) -= 1;
            }
        }
    }
    w.into_iter().filter(|x| x.1 != 0).collect()
}

/// Grows winding numbers over the whole mesh.
pub fn grow(m: &Mesh, adj: &Adjacency) -> Windings {
    let n = m.triangles.len();
    let mut states: Vec<Vec<(u32, i32)>> = vec![Vec::new()];
    let mut ids: HashMap<Vec<(u32, i32)>, u32> = HashMap::from([(Vec::new(), 0)]);
    let mut intern = |s: Vec<(u32, i32)>, states: &mut Vec<Vec<(u32, i32)>>| -> u32 {
        *ids.entry(s).or_insert_with_key(|k| {
            states.push(k.clone());
            (states.len() - 1) as u32
        })
    };
    let mut of = vec![NONE; n];
    let mut comp = vec![false; n];
    let mut inconsistent = 0;
    let mut queue = VecDeque::new();
    let mut delta = Vec::new();
    for start in 0..n {
        if comp[start] {
            continue;
        }
        // The component and its largest triangle.
        let (mut seed, mut best) = (start, f64::NEG_INFINITY);
        comp[start] = true;
        queue.push_back(start);
        while let Some(t) = queue.pop_front() {
            let a = area2(m, &m.triangles[t]);
            if a > best {
                best = a;
                seed = t;
            }
            for &u in &adj.nbr[t] {
                if u != NONE && !comp[u as usize] {
                    comp[u as usize] = true;
                    queue.push_back(u as usize);
                }
            }
        }
        let [a, b, c] = m.triangles[seed].map(|k| m.vertices[k as usize]);
        let centroid = [(a[0] + b[0] + c[0]) / 3.0, (a[1] + b[1] + c[1]) / 3.0];
        of[seed] = intern(ray(m, centroid), &mut states);
        queue.push_back(seed);
        while let Some(t) = queue.pop_front() {
            let tri = &m.triangles[t];
            for k in 0..3 {
                let u = adj.nbr[t][k];
                if u == NONE {
                    continue;
                }
                crossing(m, tri, k, adj.constraint[t][k], &mut delta);
                let s = if delta.is_empty() {
                    of[t]
                } else {
                    let next = apply(&states[of[t] as usize], &delta);
                    intern(next, &mut states)
                };
                let u = u as usize;
                if of[u] == NONE {
                    of[u] = s;
                    queue.push_back(u);
                } else if of[u] != s {
                    inconsistent += 1;
                }
            }
        }
    }
    // Every crossing is seen from both sides.
    Windings { states, of, inconsistent: inconsistent / 2 }
}
