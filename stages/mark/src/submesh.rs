//! Feature submeshes and their boundary loops.

use std::collections::BTreeMap;
use std::f64::consts::TAU;

use landscaper_triangulate::Mesh;

use crate::adjacency::{Adjacency, NONE};
use crate::Submesh;

/// Groups triangles by visible feature (the base, `u32::MAX`, sorts last).
pub(crate) fn build(m: &Mesh, adj: &Adjacency, visible: &[u32], class: &[u16]) -> Vec<Submesh> {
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
/// outer loops CCW, holes CW). At a vertex where the submesh touches itself
/// the loop takes the tightest turn (the first boundary edge clockwise from
/// where it came), so a loop never crosses itself; it may touch itself, e.g.
/// a hole touching the outer ring gives one loop through that vertex twice.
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

/// A submesh's boundary loops as polygons in model mm: each counter-clockwise
/// loop is an exterior, each clockwise loop a hole of the smallest exterior
/// around it. Loops do not share edges, so the midpoint of a hole's first edge
/// lies strictly inside its exterior.
pub fn polygons(sub: &Submesh, mesh: &Mesh) -> geo_types::MultiPolygon<f64> {
    use geo::{Area, Contains};
    use geo_types::{Coord, LineString, Point, Polygon};
    let ring = |l: &[u32]| {
        let mut pts: Vec<Coord<f64>> =
            l.iter().map(|&v| Coord { x: mesh.vertices[v as usize][0], y: mesh.vertices[v as usize][1] }).collect();
        pts.push(pts[0]);
        LineString::new(pts)
    };
    let (mut outers, mut holes) = (Vec::new(), Vec::new());
    for l in sub.boundary.iter().filter(|l| l.len() >= 3) {
        let r = ring(l);
        let area = Polygon::new(r.clone(), vec![]).signed_area();
        if area > 0.0 {
            outers.push((Polygon::new(r, vec![]), area));
        } else if area < 0.0 {
            holes.push(r);
        }
    }
    let mut interiors: Vec<Vec<LineString<f64>>> = vec![Vec::new(); outers.len()];
    for h in holes {
        let (a, b) = (h.0[0], h.0[1]);
        let mid = Point::new((a.x + b.x) / 2.0, (a.y + b.y) / 2.0);
        let best = outers
            .iter()
            .enumerate()
            .filter(|(_, (p, _))| p.contains(&mid))
            .min_by(|x, y| x.1 .1.total_cmp(&y.1 .1))
            .map(|(i, _)| i);
        if let Some(i) = best {
            interiors[i].push(h);
        }
    }
    geo_types::MultiPolygon(
        outers.into_iter().zip(interiors).map(|((p, _), holes)| Polygon::new(p.into_inner().0, holes)).collect(),
    )
}
