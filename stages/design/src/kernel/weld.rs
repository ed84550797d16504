//! Welding vertices that a print file cannot tell apart.
//!
//! STL and 3MF store single-precision coordinates: two vertices a few
//! hundred-thousandths of a millimetre apart (a TIN vertex and a boundary
//! crossing next to it) become one point there, and the triangles between
//! them become slivers of zero area. [`weld`] merges every vertex within a
//! tolerance of an earlier one, drops the triangles that collapse, and removes
//! pairs of opposite triangles over the same three vertices that a collapse
//! can leave behind.

use std::collections::{BTreeMap, HashMap};

use crate::kernel::solid::Solid;

/// The default welding distance (mm). Planar positions are already single
/// precision ([`crate::kernel::footprint::snap`]), so this only merges vertices on one
/// vertical line whose heights round to the same single-precision value.
pub const WELD_MM: f64 = 1e-6;

/// Merges vertices closer than `tol`, drops collapsed and cancelling
/// triangles, and compacts the vertex list. Deterministic: a vertex always
/// merges into the lowest-numbered vertex near it.
pub fn weld(s: &Solid, tol: f64) -> Solid {
    let rep = representatives(&s.vertices, tol);
    let tris: Vec<[u32; 3]> = s
        .triangles
        .iter()
        .map(|t| t.map(|v| rep[v as usize]))
        .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
        .collect();
    let keep = uncancelled(&tris);
    let tris: Vec<[u32; 3]> = tris.into_iter().zip(keep).filter(|(_, k)| *k).map(|(t, _)| t).collect();
    // Compact, keeping the vertices in their original order.
    let mut used = vec![false; s.vertices.len()];
    tris.iter().flatten().for_each(|&v| used[v as usize] = true);
    let mut map = vec![u32::MAX; s.vertices.len()];
    let mut vertices = Vec::new();
    for (i, u) in used.iter().enumerate() {
        if *u {
            map[i] = vertices.len() as u32;
            vertices.push(s.vertices[i]);
        }
    }
    let triangles = tris.iter().map(|t| t.map(|v| map[v as usize])).collect();
    Solid { vertices, triangles }
}

/// For every vertex the vertex it merges into: the lowest-numbered earlier
/// vertex within `tol` (itself if none).
fn representatives(points: &[[f64; 3]], tol: f64) -> Vec<u32> {
    let cell = |p: &[f64; 3]| p.map(|c| (c / tol).floor() as i64);
    let mut grid: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
    let mut rep: Vec<u32> = Vec::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        let c = cell(p);
        let mut found = None;
        'search: for dx in -1..=1 {
            for dy in -1..=1 {
                for dz in -1..=1 {
                    let Some(list) = grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz]) else { continue };
                    for &j in list {
                        let q = &points[j as usize];
                        let d2 = (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>();
                        if d2 <= tol * tol && found.is_none_or(|f: u32| j < f) {
                            found = Some(j);
                            if j == 0 {
                                break 'search;
                            }
                        }
                    }
                }
            }
        }
        match found {
            Some(j) => rep.push(rep[j as usize]),
            None => {
                rep.push(i as u32);
                grid.entry(c).or_default().push(i as u32);
            }
        }
    }
    rep
}

/// Which of `tris` to keep: opposite triangles over the same vertices
/// cancel in pairs; of exact duplicates one stays.
fn uncancelled(tris: &[[u32; 3]]) -> Vec<bool> {
    let key = |t: &[u32; 3]| {
        let mut k = *t;
        k.sort_unstable();
        k
    };
    let mut groups: BTreeMap<[u32; 3], Vec<usize>> = BTreeMap::new();
    for (i, t) in tris.iter().enumerate() {
        groups.entry(key(t)).or_default().push(i);
    }
    let mut keep = vec![true; tris.len()];
    for list in groups.values().filter(|l| l.len() > 1) {
        let canonical = |t: &[u32; 3]| {
            let m = (0..3).min_by_key(|&k| t[k]).unwrap_or(0);
            [t[m], t[(m + 1) % 3], t[(m + 2) % 3]]
        };
        let (mut fwd, mut back): (Vec<usize>, Vec<usize>) = (Vec::new(), Vec::new());
        let first = canonical(&tris[list[0]]);
        for &i in list {
            if canonical(&tris[i]) == first {
                fwd.push(i)
            } else {
                back.push(i)
            }
        }
        let cancel = fwd.len().min(back.len());
        for &i in fwd.iter().take(cancel).chain(back.iter().take(cancel)) {
            keep[i] = false;
        }
        for &i in fwd.iter().skip(cancel + 1).chain(back.iter().skip(cancel + 1)) {
            keep[i] = false;
        }
        if cancel > 0 {
            for &i in fwd.iter().skip(cancel).take(1).chain(back.iter().skip(cancel).take(1)) {
                keep[i] = true;
            }
        }
    }
    keep
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_tiny_edge_collapses_and_the_mesh_stays_closed() {
        // A tetrahedron whose apex is split into two vertices 1e-7 mm apart,
        // with a sliver pair between them.
        let s = Solid {
            vertices: vec![
                [0.0, 0.0, 0.0],
                [10.0, 0.0, 0.0],
                [0.0, 10.0, 0.0],
                [0.0, 0.0, 10.0],
                [0.0, 0.0, 10.0000001],
            ],
            triangles: vec![[0, 2, 1], [0, 1, 3], [1, 2, 4], [2, 0, 4], [1, 4, 3], [0, 3, 4]],
        };
        let w = weld(&s, WELD_MM);
        assert_eq!(w.vertices.len(), 4);
        assert_eq!(w.triangles.len(), 4);
        let r = crate::kernel::check::check(&w);
        assert_eq!(r.boundary_edges + r.non_manifold_edges + r.inconsistent_edges + r.degenerate_triangles, 0);
        assert!((r.volume_mm3 - 1000.0 / 6.0).abs() < 1e-3);
    }

    #[test]
    fn nothing_changes_when_vertices_are_apart() {
        let s = Solid {
            vertices: vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            triangles: vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
        };
        assert_eq!(weld(&s, WELD_MM), s);
    }
}
