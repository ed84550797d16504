//! The faces: each ring edge's face is traced from the skeleton arcs that
//! bound it, from the edge's end round back to its start.

use std::collections::BTreeMap;

use crate::geom::{cross, dot, sub, P};

/// The node lists of the faces of the ring edges (in ring order), each
/// starting with its edge's two endpoints; `arcs` are `(a, b, [f, g])`: a
/// segment between nodes `a` and `b` on the boundary of faces `f` and `g`.
pub(crate) fn trace_faces(
    ring_lens: &[usize],
    positions: &[P],
    arcs: impl Iterator<Item = (u32, u32, [u32; 2])>,
) -> Result<Vec<Vec<u32>>, String> {
    let total: usize = ring_lens.iter().sum();
    let mut per_face: Vec<Vec<(u32, u32)>> = vec![Vec::new(); total];
    for (a, b, faces) in arcs {
        if a == b {
            continue;
        }
        let (a, b) = (a.min(b), a.max(b));
        for f in faces {
            if faces[0] == faces[1] && f != faces[0] {
                continue;
            }
            per_face.get_mut(f as usize).ok_or("an arc names no face")?.push((a, b));
        }
    }
    let mut out = Vec::with_capacity(total);
    let mut base = 0u32;
    for &len in ring_lens {
        let len = len as u32;
        for i in 0..len {
            let arcs = &mut per_face[(base + i) as usize];
            arcs.sort_unstable();
            arcs.dedup();
            let (a, b) = (base + i, base + (i + 1) % len);
            let face = walk(a, b, arcs, positions).map_err(|e| format!("face {}: {e}", base + i))?;
            out.push(face);
        }
        base += len;
    }
    Ok(out)
}

/// The cycle `a, b, ...` through the arcs, each used once, turning at every
/// node onto the first arc clockwise from the one it came in on (so the face
/// stays on the left).
fn walk(a: u32, b: u32, arcs: &[(u32, u32)], positions: &[P]) -> Result<Vec<u32>, String> {
    let mut at: BTreeMap<u32, Vec<(u32, usize)>> = BTreeMap::new();
    for (k, &(x, y)) in arcs.iter().enumerate() {
        at.entry(x).or_default().push((y, k));
        at.entry(y).or_default().push((x, k));
    }
    let pos = |n: u32| positions.get(n as usize).copied().ok_or_else(|| format!("node {n} is missing"));
    let mut used = vec![false; arcs.len()];
    let mut face = vec![a, b];
    let (mut prev, mut cur) = (a, b);
    for _ in 0..=arcs.len() {
        let here = pos(cur)?;
        let back = sub(pos(prev)?, here);
        let mut best: Option<(f64, u32, usize)> = None;
        for &(to, k) in at.get(&cur).map(|v| v.as_slice()).unwrap_or(&[]) {
            if used[k] {
                continue;
            }
            let out = sub(pos(to)?, here);
            let mut ang = cross(out, back).atan2(dot(back, out));
            if ang <= 0.0 {
                ang += std::f64::consts::TAU;
            }
            if best.is_none_or(|(b, _, _)| ang < b) {
                best = Some((ang, to, k));
            }
        }
        let Some((_, to, k)) = best else { return Err(format!("open at node {cur}")) };
        used[k] = true;
        if to == a {
            return if used.iter().all(|&u| u) { Ok(face) } else { Err("stray arcs".into()) };
        }
        face.push(to);
        prev = cur;
        cur = to;
    }
    Err("does not close".into())
}

/// The nodes the faces use (the first `fixed`, the ring vertices, always),
/// in their old order, and the faces renumbered to them.
pub(crate) fn compact(fixed: usize, count: usize, faces: Vec<Vec<u32>>) -> (Vec<usize>, Vec<Vec<u32>>) {
    let mut used = vec![false; count];
    used.iter_mut().take(fixed).for_each(|u| *u = true);
    for &k in faces.iter().flatten() {
        if let Some(u) = used.get_mut(k as usize) {
            *u = true;
        }
    }
    let mut new_index = vec![u32::MAX; count];
    let mut kept = Vec::new();
    for (k, _) in used.iter().enumerate().filter(|(_, &u)| u) {
        new_index[k] = kept.len() as u32;
        kept.push(k);
    }
    let faces = faces
        .into_iter()
        .map(|f| f.into_iter().map(|k| new_index.get(k as usize).copied().unwrap_or(u32::MAX)).collect())
        .collect();
    (kept, faces)
}
