//! The checks a skeleton must pass before it is handed out.

use crate::geom::{bbox, dist, dot, mul, point_in_ring, ring_distance, segments_cross, signed_area, sub, P};
use crate::Skeleton;

/// Positions and times must agree to this fraction of the polygon's size.
const REL_TOL: f64 = 1e-6;
/// The faces' areas must sum to the polygon's to this fraction.
const AREA_TOL: f64 = 1e-6;

/// `Err` with what is wrong, see [`Skeleton::validate`].
pub(crate) fn check(s: &Skeleton) -> Result<(), String> {
    check_rings(s)?;
    let [lo, hi] = bbox(s.rings[0].iter());
    let size = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    let tol = REL_TOL * size;
    let mut expected = Vec::new();
    let mut k = 0usize;
    for (r, ring) in s.rings.iter().enumerate() {
        for (i, p) in ring.iter().enumerate() {
            let node = s.nodes.get(k).ok_or("fewer nodes than ring vertices")?;
            if node.p != *p || node.t != 0.0 {
                return Err(format!("node {k} is not ring {r}'s vertex {i}"));
            }
            expected.push(((r, i), k as u32, (k - i + (i + 1) % ring.len()) as u32));
            k += 1;
        }
    }
    if s.faces.len() != expected.len() {
        return Err(format!("{} faces for {} ring edges", s.faces.len(), expected.len()));
    }
    let mut area = 0.0;
    for (f, (face, &(edge, a, b))) in s.faces.iter().zip(&expected).enumerate() {
        if face.edge != edge || face.nodes.len() < 3 || face.nodes[0] != a || face.nodes[1] != b {
            return Err(format!("face {f} does not start with its edge {edge:?}"));
        }
        area += check_face(s, f, tol).map_err(|e| format!("face {f}: {e}"))?;
    }
    check_pairing(s)?;
    let want = s.rings.iter().map(|r| signed_area(r)).sum::<f64>();
    if (area - want).abs() > AREA_TOL * want.abs() {
        return Err(format!("the faces' areas sum to {area}, the polygon's is {want}"));
    }
    for (n, node) in s.nodes.iter().enumerate().skip(k) {
        if !(node.t.is_finite() && node.t >= -tol && inside(s, node.p, tol)) {
            return Err(format!("node {n} at {:?} (t {}) is not inside the polygon", node.p, node.t));
        }
    }
    Ok(())
}

/// The rings: finite, three vertices at least, the outer one
/// counter-clockwise and the holes clockwise.
fn check_rings(s: &Skeleton) -> Result<(), String> {
    if s.rings.is_empty() {
        return Err("no rings".into());
    }
    for (r, ring) in s.rings.iter().enumerate() {
        if ring.len() < 3 || !ring.iter().all(|p| p[0].is_finite() && p[1].is_finite()) {
            return Err(format!("ring {r} has fewer than 3 vertices or a non-finite one"));
        }
        if (signed_area(ring) > 0.0) != (r == 0) {
            return Err(format!("ring {r} is wrongly oriented"));
        }
    }
    Ok(())
}

/// Whether `p` is in the polygon or within `tol` of its boundary.
fn inside(s: &Skeleton, p: P, tol: f64) -> bool {
    let near = |ring: &[P]| ring_distance(p, ring) <= tol;
    let outer = &s.rings[0];
    (point_in_ring(p, outer) || near(outer)) && s.rings[1..].iter().all(|h| !point_in_ring(p, h) || near(h))
}

/// Checks face `f` (a simple counter-clockwise polygon whose nodes are at
/// the distance of their time from its edge's line) and returns its area.
fn check_face(s: &Skeleton, f: usize, tol: f64) -> Result<f64, String> {
    let face = &s.faces[f];
    let (r, i) = face.edge;
    let ring = &s.rings[r];
    let (a, b) = (ring[i], ring[(i + 1) % ring.len()]);
    let len = dist(a, b);
    if len <= 0.0 {
        return Err("its edge has no length".into());
    }
    let d = mul(sub(b, a), 1.0 / len);
    let n = [-d[1], d[0]];
    let mut pts = Vec::with_capacity(face.nodes.len());
    let mut seen = face.nodes.clone();
    seen.sort_unstable();
    if seen.windows(2).any(|w| w[0] == w[1]) {
        return Err("a node repeats".into());
    }
    for &k in &face.nodes {
        let node = s.nodes.get(k as usize).ok_or_else(|| format!("node {k} is missing"))?;
        let off = dot(n, sub(node.p, a));
        let close = (off - node.t).abs() <= tol;
        if !close {
            return Err(format!("node {k} is {off} from the edge line but has t {}", node.t));
        }
        pts.push(node.p);
    }
    let area = signed_area(&pts);
    let positive = area > 0.0;
    if !positive {
        return Err(format!("its area {area} is not positive"));
    }
    let m = pts.len();
    for x in 0..m {
        for y in x + 2..m {
            if x == 0 && y == m - 1 {
                continue;
            }
            let (p, q, u, v) = (pts[x], pts[(x + 1) % m], pts[y], pts[(y + 1) % m]);
            if segments_cross(p, q, u, v, tol) {
                return Err(format!("its sides {x} and {y} cross"));
            }
        }
    }
    Ok(area)
}

/// Every side of a face but its edge is a side of exactly one other face,
/// run the other way (with positive faces and the ring edges as the only
/// unpaired sides, the faces tile the polygon without overlapping).
fn check_pairing(s: &Skeleton) -> Result<(), String> {
    let mut sides: Vec<(u32, u32)> = Vec::new();
    for face in &s.faces {
        let m = face.nodes.len();
        sides.extend((1..m).map(|i| (face.nodes[i], face.nodes[(i + 1) % m])));
    }
    sides.sort_unstable();
    if let Some(w) = sides.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("the side {:?} bounds two faces the same way", w[0]));
    }
    match sides.iter().find(|&&(u, v)| sides.binary_search(&(v, u)).is_err()) {
        Some(side) => Err(format!("the side {side:?} bounds one face only")),
        None => Ok(()),
    }
}
