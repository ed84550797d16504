//! Triangle adjacency and the winding-number change across every edge.

use landscaper_triangulate::{Mesh, REGION};

use crate::MarkError;

/// No neighbour / no constraint.
pub(crate) const NONE: u32 = u32::MAX;

/// Neighbours and constraint edges of every triangle side.
///
/// Side `k` of triangle `t` is the directed edge `v[k] → v[(k + 1) % 3]`; the
/// triangle lies on its left.
pub struct Adjacency {
    /// The triangle across each side, or `u32::MAX` on the mesh boundary.
    pub nbr: Vec<[u32; 3]>,
    /// Index into `Mesh::constraints` for each side, or `u32::MAX`.
    pub constraint: Vec<[u32; 3]>,
}

impl Adjacency {
    /// Builds the adjacency by sorting all sides by their undirected key.
    pub fn new(m: &Mesh) -> Result<Adjacency, MarkError> {
        let nv = m.vertices.len() as u32;
        let mut sides: Vec<(u32, u32, u32, u8)> = Vec::with_capacity(3 * m.triangles.len());
        for (t, tri) in m.triangles.iter().enumerate() {
            if tri.iter().any(|&v| v >= nv) {
                return Err(MarkError::BadMesh(format!("triangle {t} refers to a vertex ≥ {nv}")));
            }
            for k in 0..3 {
                let (a, b) = (tri[k], tri[(k + 1) % 3]);
                sides.push((a.min(b), a.max(b), t as u32, k as u8));
            }
        }
        sides.sort_unstable();
        let mut nbr = vec![[NONE; 3]; m.triangles.len()];
        let mut constraint = vec![[NONE; 3]; m.triangles.len()];
        let mut i = 0;
        while i < sides.len() {
            let mut j = i + 1;
            while j < sides.len() && (sides[j].0, sides[j].1) == (sides[i].0, sides[i].1) {
                j += 1;
            }
            if j - i > 2 {
                let (a, b) = (sides[i].0, sides[i].1);
                return Err(MarkError::BadMesh(format!("edge ({a}, {b}) is shared by {} triangles", j - i)));
            }
            let key = (sides[i].0, sides[i].1);
            let c = m.constraints.binary_search_by(|c| (c.a, c.b).cmp(&key)).map_or(NONE, |x| x as u32);
            for s in &sides[i..j] {
                constraint[s.2 as usize][s.3 as usize] = c;
            }
            if j - i == 2 {
                let (s, r) = (sides[i], sides[i + 1]);
                nbr[s.2 as usize][s.3 as usize] = r.2;
                nbr[r.2 as usize][r.3 as usize] = s.2;
            }
            i = j;
        }
        Ok(Adjacency { nbr, constraint })
    }
}

/// Winding-number changes `(feature, ±1)` when leaving triangle `tri` across
/// its side `k` (from its left to its right). The region outline is skipped.
pub(crate) fn crossing(m: &Mesh, tri: &[u32; 3], k: usize, c: u32, out: &mut Vec<(u32, i32)>) {
    out.clear();
    if c == NONE {
        return;
    }
    let (p, q) = (tri[k], tri[(k + 1) % 3]);
    for b in &m.constraints[c as usize].boundaries {
        if b.feature == REGION {
            continue;
        }
        // The ring runs p → q iff `forward == (p < q)`; its interior is then on
        // the left (this triangle), so leaving decrements.
        let d = if b.forward == (p < q) { -1 } else { 1 };
        out.push((b.feature, d));
    }
}
