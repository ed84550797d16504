//! Feature submeshes and their boundary loops.

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use landscaper_triangulate::Mesh;

use crate::adjacency::{Adjacency, NONE};
use crate::Submesh;

/// Groups triangles by visible feature (the base, `u32::MAX`, sorts last).
pub fn build(m: &Mesh, adj: &Adjacency, visible: &[u32], class: &[u16]) -> Vec<Submesh> {
    let mut groups: BTreeMap<u32, Vec<u32>> = BTreeMap::new();
    for (t, &f) in visible.iter().enumerate() {
        groups.entry(f).or_default().push(t as u32);
    }
    groups.entry(u32::MAX).or_default();
    groups
        .into_iter()
        .map(|(feature, triangles)| {
            let boundary = loops(m, adj, visible, feature, &triangles);
            let class = if feature == u32::MAX { u16::MAX } else { class[feature as usize] };
            Submesh { feature, class, triangles, boundary }
        })
        .collect()
}

/// Closed boundary loops of the triangles of `feature` (region on the left:
/// outer loops CCW, holes CW). At a vertex where the submesh touches itself,
/// the loop takes the tightest turn, so every loop is simple.
fn loops(m: &Mesh, adj: &Adjacency, visible: &[u32], feature: u32, tris: &[u32]) -> Vec<Vec<u32>> {
    let mut edges: Vec<(u32, u32)> = Vec::new();
    for &t in tris {
        let tri = &m.triangles[t as usize];
        for k in 0..3 {
            let u = adj.nbr[t as usize][k];
            if u == NONE || visible[u as usize] != feature {
                edges.push((tri[k], tri[(k + 1) % 3]));
            }
        }
    }
    edges.sort_unstable();
    let mut used = vec![false; edges.len()];
    let out_of = |v: u32| {
        let lo = edges.partition_point(|e| e.0 < v);
        let hi = edges.partition_point(|e| e.0 <= v);
        lo..hi
    };
    let pos = |v: u32| m.vertices[v as usize];
    let mut result = Vec::new();
    for start in 0..edges.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let first = edges[start].0;
        let mut lp = vec![first];
        let (mut prev, mut cur) = edges[start];
        while cur != first {
            lp.push(cur);
            let (pc, pp) = (pos(cur), pos(prev));
            let back = [pp[0] - pc[0], pp[1] - pc[1]];
            let next = out_of(cur).filter(|&e| !used[e]).min_by(|&a, &b| {
                let cw = |e: usize| {
                    let q = pos(edges[e].1);
                    let d = [q[0] - pc[0], q[1] - pc[1]];
                    let ccw = (back[0] * d[1] - back[1] * d[0]).atan2(back[0] * d[0] + back[1] * d[1]);
                    let ccw = if ccw < 0.0 { ccw + TAU } else { ccw };
                    if ccw == 0.0 {
                        TAU
                    } else {
                        TAU - ccw
                    }
                };
                cw(a).total_cmp(&cw(b)).then(a.cmp(&b))
            });
            let Some(e) = next else { break };
            used[e] = true;
            prev = cur;
            cur = edges[e].1;
        }
        result.push(lp);
    }
    result
}
