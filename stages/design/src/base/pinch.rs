//! Pinch points of stepped tops: a vertex where one top level appears in
//! several separate fans of triangles (two beds of the same indent touching
//! at a corner, or a bed touching itself). Left alone, the solid would touch
//! itself along the vertical edge there (more than two triangles on one
//! edge). When every fan of that level is a local maximum around the vertex
//! (both neighbouring fans are lower, or the footprint boundary), all fans but
//! the first get their own copy of the vertex, moved a fraction of a micron
//! into the fan, so each vertical edge belongs to two walls again.

use std::collections::HashMap;

use landscaper_geom::cross;

/// How far (mm) a pinch copy is moved into its fan, at most. Below the 1 µm
/// tolerance of the model's dimensions, above the checker's 0.2 µm snapping.
const SHIFT_MM: f64 = 5e-4;

/// A corner of a triangle whose vertex is replaced by a shifted copy.
pub(crate) struct Shifted {
    /// Which copy of the vertex (1, 2, … per extra fan; 0 is the shared one).
    pub slot: u32,
    /// The copy's position.
    pub pos: [f64; 2],
}

/// One fan around a vertex: its triangles, its level, and whether both
/// neighbouring fans (or the boundary) lie lower.
struct Fan {
    tris: Vec<u32>,
    level: usize,
    local_max: bool,
}

/// The shifted corners `(triangle, vertex) → copy` of all pinch points.
/// `owner` maps directed edges to their triangle, `indent` gives each
/// level's depth (a higher indent is lower).
pub(crate) fn shifted_corners(
    points: &[[f64; 2]],
    tris: &[[u32; 3]],
    owner: &HashMap<(u32, u32), usize>,
    level: &dyn Fn(usize) -> usize,
    indent: &[f64],
) -> HashMap<(u32, u32), Shifted> {
    let mut incident: Vec<Vec<u32>> = vec![Vec::new(); points.len()];
    for (ti, t) in tris.iter().enumerate() {
        for &v in t {
            incident[v as usize].push(ti as u32);
        }
    }
    let mut out = HashMap::new();
    for (v, inc) in incident.iter().enumerate() {
        let v = v as u32;
        if inc.iter().all(|&t| level(t as usize) == level(inc[0] as usize)) {
            continue;
        }
        let fans = fans(v, inc, tris, owner, level, indent);
        let mut by_level: HashMap<usize, Vec<&Fan>> = HashMap::new();
        for f in &fans {
            by_level.entry(f.level).or_default().push(f);
        }
        let mut levels: Vec<usize> = by_level.keys().copied().collect();
        levels.sort_unstable();
        for l in levels {
            let fs = &by_level[&l];
            if fs.len() < 2 || !fs.iter().all(|f| f.local_max) {
                continue;
            }
            // Every fan but one gets a shifted copy: keep the first fan whose
            // neighbours can all be shifted (a needle triangle leaves no room).
            let shifts: Vec<Option<[f64; 2]>> = fs.iter().map(|f| shift_into(points, tris, v, &f.tris)).collect();
            let keep = (0..fs.len()).find(|&k| (0..fs.len()).all(|j| j == k || shifts[j].is_some())).unwrap_or(0);
            let mut slot = 0;
            for (j, f) in fs.iter().enumerate() {
                if j == keep {
                    continue;
                }
                slot += 1;
                if let Some(pos) = shifts[j] {
                    for &t in &f.tris {
                        out.insert((t, v), Shifted { slot, pos });
                    }
                }
            }
        }
    }
    out
}

/// The fans around `v`, in a fixed order (by their first triangle).
fn fans(
    v: u32,
    inc: &[u32],
    tris: &[[u32; 3]],
    owner: &HashMap<(u32, u32), usize>,
    level: &dyn Fn(usize) -> usize,
    indent: &[f64],
) -> Vec<Fan> {
    // Around v: t = (v, a, b) counter-clockwise; next across (v, b), previous across (v, a).
    let rot = |t: u32| {
        let tr = tris[t as usize];
        let k = tr.iter().position(|&x| x == v).unwrap_or(0);
        (tr[(k + 1) % 3], tr[(k + 2) % 3])
    };
    let next = |t: u32| owner.get(&(v, rot(t).1)).map(|&x| x as u32);
    let prev = |t: u32| owner.get(&(rot(t).0, v)).map(|&x| x as u32);
    let lower = |nb: Option<u32>, l: usize| nb.is_none_or(|n| indent[level(n as usize)] > indent[l]);
    let mut seen: Vec<u32> = Vec::new();
    let mut out = Vec::new();
    for &t0 in inc {
        if seen.contains(&t0) {
            continue;
        }
        let l = level(t0 as usize);
        // Walk clockwise to the fan's start (or all the way round).
        let mut start = t0;
        while let Some(p) = prev(start) {
            if level(p as usize) != l || p == t0 {
                break;
            }
            start = p;
        }
        let mut fan = vec![start];
        let mut end = start;
        while let Some(n) = next(end) {
            if level(n as usize) != l || n == start {
                break;
            }
            fan.push(n);
            end = n;
        }
        seen.extend_from_slice(&fan);
        let local_max = lower(prev(start), l) && lower(next(end), l);
        out.push(Fan { tris: fan, level: l, local_max });
    }
    out
}

/// A point a little inside the fan `fan` of triangles around `v` such that
/// every fan triangle stays counter-clockwise with it in place of `v`.
fn shift_into(points: &[[f64; 2]], tris: &[[u32; 3]], v: u32, fan: &[u32]) -> Option<[f64; 2]> {
    let p = points[v as usize];
    let (mut d, mut reach) = ([0.0, 0.0], f64::INFINITY);
    for &t in fan {
        let tr = tris[t as usize];
        let c = tr.map(|x| points[x as usize]);
        let m = [(c[0][0] + c[1][0] + c[2][0]) / 3.0 - p[0], (c[0][1] + c[1][1] + c[2][1]) / 3.0 - p[1]];
        let len = m[0].hypot(m[1]);
        d = [d[0] + m[0] / len, d[1] + m[1] / len];
        let k = tr.iter().position(|&x| x == v)?;
        let (a, b) = (points[tr[(k + 1) % 3] as usize], points[tr[(k + 2) % 3] as usize]);
        reach = reach.min(cross(a, b, p).abs() / (b[0] - a[0]).hypot(b[1] - a[1]));
    }
    let len = d[0].hypot(d[1]);
    if len < 1e-9 {
        return None;
    }
    let mut s = SHIFT_MM.min(0.25 * reach);
    for _ in 0..8 {
        let q = crate::kernel::footprint::snap2([p[0] + d[0] / len * s, p[1] + d[1] / len * s]);
        if q == p {
            return None;
        }
        let ok = fan.iter().all(|&t| {
            let tr = tris[t as usize].map(|x| if x == v { q } else { points[x as usize] });
            cross(tr[0], tr[1], tr[2]) > 1e-12
        });
        if ok {
            return Some(q);
        }
        s /= 2.0;
    }
    None
}
