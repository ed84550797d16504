//! Feature submesh sizes, the smallest feature of each triangle (f_t), and
//! the containment tree T (§4.1.2).
//!
//! f_i ⊑ f_j ("f_i is a child candidate of f_j") iff M_i ⊆ M_j and, when the
//! sets are identical, i < j. The parent of f_i is the smallest f_j with
//! f_i ⊑ f_j, "smallest" ordering by (area of M, triangles of M, index), so
//! identical sets chain up by index.

use std::cmp::Ordering;

use crate::winding::Windings;

/// Sizes, f_t and the tree.
pub(crate) struct Tree {
    /// Triangles of each M_i.
    pub count: Vec<u64>,
    /// Area (mm²) of each M_i.
    pub area: Vec<f64>,
    /// Per state: the features containing every triangle of that state (sorted).
    pub sets: Vec<Vec<u32>>,
    /// Per feature: the sorted features f_j with M_i ⊆ M_j (including i), empty if M_i is.
    pub supersets: Vec<Vec<u32>>,
    /// Per state: f_t, or `u32::MAX`.
    pub smallest: Vec<u32>,
    /// Per feature: its parent in T.
    pub parent: Vec<Option<u32>>,
    /// Longest chain in T (1 = only roots; 0 = no features).
    pub depth: usize,
}

impl Tree {
    /// The order "smaller feature first".
    pub fn cmp(&self, i: u32, j: u32) -> Ordering {
        let (a, b) = (i as usize, j as usize);
        self.area[a].total_cmp(&self.area[b]).then(self.count[a].cmp(&self.count[b])).then(i.cmp(&j))
    }

    /// M_i ⊊ M_j.
    pub fn strictly_inside(&self, i: u32, j: u32) -> bool {
        i != j
            && self.supersets[i as usize].binary_search(&j).is_ok()
            && self.supersets[j as usize].binary_search(&i).is_err()
    }

    /// f_i ⊑ f_j: M_i ⊆ M_j, ties of identical sets broken by index.
    pub fn below(&self, i: u32, j: u32) -> bool {
        if i == j || self.supersets[i as usize].binary_search(&j).is_err() {
            return false;
        }
        let identical = self.supersets[j as usize].binary_search(&i).is_ok();
        !identical || i < j
    }
}

/// Builds sizes, f_t and the tree from the winding numbers.
pub(crate) fn build(w: &Windings, tri_area: &[f64], features: usize) -> Tree {
    let ns = w.states.len();
    let (mut s_count, mut s_area) = (vec![0u64; ns], vec![0.0f64; ns]);
    for (t, &s) in w.of.iter().enumerate() {
        s_count[s as usize] += 1;
        s_area[s as usize] += tri_area[t];
    }
    let sets: Vec<Vec<u32>> = w.states.iter().map(|s| s.iter().map(|x| x.0).collect()).collect();
    let (mut count, mut area) = (vec![0u64; features], vec![0.0f64; features]);
    let mut supersets: Vec<Option<Vec<u32>>> = vec![None; features];
    for (s, set) in sets.iter().enumerate() {
        if s_count[s] == 0 {
            continue;
        }
        for &f in set {
            count[f as usize] += s_count[s];
            area[f as usize] += s_area[s];
            let cur = &mut supersets[f as usize];
            match cur {
                None => *cur = Some(set.clone()),
                Some(c) => c.retain(|g| set.binary_search(g).is_ok()),
            }
        }
    }
    let supersets: Vec<Vec<u32>> = supersets.into_iter().map(Option::unwrap_or_default).collect();
    let mut tree = Tree { count, area, sets, supersets, smallest: Vec::new(), parent: Vec::new(), depth: 0 };
    tree.smallest =
        tree.sets.iter().map(|set| set.iter().copied().min_by(|&a, &b| tree.cmp(a, b)).unwrap_or(u32::MAX)).collect();
    tree.parent = (0..features as u32)
        .map(|i| {
            tree.supersets[i as usize].iter().copied().filter(|&j| tree.below(i, j)).min_by(|&a, &b| tree.cmp(a, b))
        })
        .collect();
    let mut depth = vec![0usize; features];
    for (i, d_i) in depth.iter_mut().enumerate() {
        if tree.count[i] == 0 {
            continue;
        }
        // Walk up (parents are strictly larger, so this ends).
        let (mut d, mut f) = (1, i);
        while let Some(p) = tree.parent[f] {
            d += 1;
            f = p as usize;
        }
        *d_i = d;
    }
    tree.depth = depth.into_iter().max().unwrap_or(0);
    tree
}
