//! The one repair of a finished mesh: slivers. Rounding to the single
//! precision a print file stores can leave a triangle whose three corners
//! lie on a line (area below [`DEGENERATE_AREA_MM2`]); flipping its longest
//! edge with the neighbour across it gives two proper triangles over the
//! same surface, and the mesh stays closed and manifold.

use std::collections::HashMap;

use super::check::DEGENERATE_AREA_MM2;
use super::solid::Solid;

/// Flips away the slivers of `s` (at most a pass per triangle); returns how
/// many flips it made. A flip that would make another sliver or an edge
/// that exists already is not made.
pub fn flip_slivers(s: &mut Solid) -> usize {
    let mut flips = 0;
    for _ in 0..s.triangles.len().min(64) {
        let edges: HashMap<(u32, u32), usize> = (s.triangles.iter().enumerate())
            .flat_map(|(k, t)| (0..3).map(move |i| ((t[i], t[(i + 1) % 3]), k)))
            .collect();
        let Some((k, u, [a, b, c, d])) = (0..s.triangles.len()).find_map(|k| flip_of(s, &edges, k)) else {
            break;
        };
        s.triangles[k] = [a, d, c];
        s.triangles[u] = [d, b, c];
        flips += 1;
    }
    flips
}

/// For a sliver `k` = (a, b, c) with `ab` its longest edge and neighbour
/// (b, a, d) across it: the neighbour's index and a, b, c, d, if the flip
/// to (a, d, c), (d, b, c) is sound.
fn flip_of(s: &Solid, edges: &HashMap<(u32, u32), usize>, k: usize) -> Option<(usize, usize, [u32; 4])> {
    let t = s.triangles[k];
    if t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || area(s, t) >= DEGENERATE_AREA_MM2 {
        return None;
    }
    let len = |i: usize| dist2(s.vertices[t[i] as usize], s.vertices[t[(i + 1) % 3] as usize]);
    let i = (0..3).max_by(|&x, &y| len(x).total_cmp(&len(y)))?;
    let (a, b, c) = (t[i], t[(i + 1) % 3], t[(i + 2) % 3]);
    let u = *edges.get(&(b, a))?;
    let d = s.triangles[u].into_iter().find(|&v| v != a && v != b)?;
    let fresh = !edges.contains_key(&(c, d)) && !edges.contains_key(&(d, c)) && c != d;
    let sound = area(s, [a, d, c]) >= DEGENERATE_AREA_MM2 && area(s, [d, b, c]) >= DEGENERATE_AREA_MM2;
    (fresh && sound).then_some((k, u, [a, b, c, d]))
}

fn area(s: &Solid, t: [u32; 3]) -> f64 {
    let p = t.map(|v| s.vertices[v as usize]);
    let (u, w) = ([0, 1, 2].map(|i| p[1][i] - p[0][i]), [0, 1, 2].map(|i| p[2][i] - p[0][i]));
    let c = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
    0.5 * (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt()
}

fn dist2(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|i| (a[i] - b[i]).powi(2)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sliver_in_a_closed_mesh_is_flipped_away() {
        // A tetrahedron-like closed mesh whose bottom face is split at a
        // point on its edge 0–1: the triangle (0, 4, 1) is a sliver.
        let vertices = vec![[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.5, 0.5, 1.0], [1.0, 0.0, 0.0]];
        let triangles = vec![[0, 2, 4], [4, 2, 1], [0, 4, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]];
        // (0, 4, 1) and its neighbour across 0–1, (0, 1, 3): a sliver and a side.
        let mut s = Solid { vertices, triangles };
        assert!(crate::kernel::check::check(&s).degenerate_triangles == 1);
        assert_eq!(flip_slivers(&mut s), 1);
        let r = crate::kernel::check::check(&s);
        assert_eq!(r.degenerate_triangles + r.boundary_edges + r.non_manifold_edges + r.inconsistent_edges, 0, "{r:?}");
    }
}
