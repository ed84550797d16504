//! Feature rings and the region outline as constraints of the CDT.
//!
//! Rings are cleaned (snapped to a 1e-6 mm lattice, consecutive duplicates
//! dropped, orientation normalised: outer rings CCW, holes CW), their segments
//! are split so that no piece is longer than `max_edge_mm` and the DEM profile
//! along each piece is linear within half the error bound, and then they are
//! inserted with `add_constraint_and_split`, which splits crossing constraints.

use std::panic::{catch_unwind, AssertUnwindSafe};

use geo_types::{LineString, Polygon};
use landscaper_model::{HeightGrid, ProgressSink, Terrain};
use spade::{Point2, PositionInTriangulation, Triangulation};

use crate::{Cdt, TriError, REGION};

/// Vertices closer than this (mm) are merged.
pub(crate) const SNAP_MM: f64 = 1e-6;

/// A cleaned, closed ring (the last point is not repeated) of one feature.
#[derive(Clone, Debug)]
pub(crate) struct Ring {
    /// Feature index, or [`REGION`].
    pub feature: u32,
    /// Points in ring direction.
    pub points: Vec<[f64; 2]>,
}

/// One inserted piece of a ring: a constraint from vertex `from` to vertex
/// `to` (ring direction) of `feature`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Piece {
    /// Start vertex (spade index).
    pub from: u32,
    /// End vertex (spade index).
    pub to: u32,
    /// Feature index, or [`REGION`].
    pub feature: u32,
}

fn snap(c: f64) -> f64 {
    (c / SNAP_MM).round() * SNAP_MM
}

fn signed_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n).map(|k| p[k][0] * p[(k + 1) % n][1] - p[(k + 1) % n][0] * p[k][1]).sum::<f64>() / 2.0
}

/// Cleans one ring; `None` if it has no area left. `ccw` is the wanted orientation.
fn clean(ls: &LineString<f64>, ccw: bool) -> Option<Vec<[f64; 2]>> {
    let mut p: Vec<[f64; 2]> = Vec::with_capacity(ls.0.len());
    for c in &ls.0 {
        let q = [snap(c.x), snap(c.y)];
        if p.last() != Some(&q) {
            p.push(q);
        }
    }
    while p.len() > 1 && p.first() == p.last() {
        p.pop();
    }
    if p.len() < 3 {
        return None;
    }
    let a = signed_area(&p);
    if a == 0.0 || !a.is_finite() {
        return None;
    }
    if (a > 0.0) != ccw {
        p.reverse();
    }
    Some(p)
}

fn polygon_rings(poly: &Polygon<f64>, feature: u32, out: &mut Vec<Ring>) {
    if let Some(points) = clean(poly.exterior(), true) {
        out.push(Ring { feature, points });
    }
    for hole in poly.interiors() {
        if let Some(points) = clean(hole, false) {
            out.push(Ring { feature, points });
        }
    }
}

/// Splits the segment `a → b` (not including `b`) into pieces no longer than
/// `max_edge` whose bilinear DEM profile is linear within `tol`. The profile
/// is sampled where the segment crosses grid lines (which includes every grid
/// sample on it, and the kinks of the bilinear surface) and halfway between.
fn split_segment(g: &HeightGrid, a: [f64; 2], b: [f64; 2], max_edge: f64, tol: f64, out: &mut Vec<[f64; 2]>) {
    let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
    let k = (len / max_edge).ceil().max(1.0) as usize;
    let at = |t: f64| [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
    // Parameters of grid-line crossings.
    let mut cross = Vec::new();
    for axis in 0..2 {
        let (pa, pb) = ((a[axis] - g.origin[axis]) / g.spacing, (b[axis] - g.origin[axis]) / g.spacing);
        if pa == pb {
            continue;
        }
        let (lo, hi) = (pa.min(pb).ceil() as i64, pa.max(pb).floor() as i64);
        for line in lo..=hi {
            let t = (line as f64 - pa) / (pb - pa);
            if t > 0.0 && t < 1.0 {
                cross.push(t);
            }
        }
    }
    for piece in 0..k {
        let (t0, t1) = (piece as f64 / k as f64, (piece + 1) as f64 / k as f64);
        out.push(if piece == 0 { a } else { at(t0) });
        let mut ts: Vec<f64> = cross.iter().copied().filter(|&t| t > t0 && t < t1).collect();
        ts.push(t0);
        ts.push(t1);
        ts.sort_by(f64::total_cmp);
        ts.dedup();
        let mids: Vec<f64> = ts.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect();
        ts.extend(mids);
        ts.sort_by(f64::total_cmp);
        let hs: Vec<f64> = ts.iter().map(|&t| at(t)).map(|q| g.height(q[0], q[1])).collect();
        let mut splits = Vec::new();
        profile_split(&ts, &hs, 0, ts.len() - 1, tol, &mut splits);
        splits.sort_unstable();
        for s in splits {
            out.push(at(ts[s]));
        }
    }
}

/// Douglas–Peucker on a height profile: indices in `(i0, i1)` that must be kept.
fn profile_split(ts: &[f64], h: &[f64], i0: usize, i1: usize, tol: f64, out: &mut Vec<usize>) {
    if i1 <= i0 + 1 {
        return;
    }
    let (mut worst, mut at) = (0.0, i0);
    for s in i0 + 1..i1 {
        let t = (ts[s] - ts[i0]) / (ts[i1] - ts[i0]);
        let e = (h[i0] + t * (h[i1] - h[i0]) - h[s]).abs();
        if e > worst {
            worst = e;
            at = s;
        }
    }
    if worst > tol {
        out.push(at);
        profile_split(ts, h, i0, at, tol, out);
        profile_split(ts, h, at, i1, tol, out);
    }
}

/// The cleaned and pre-split rings: the region first, then every feature in order.
pub(crate) fn collect_rings(t: &Terrain, max_edge: f64, max_error: f64) -> Result<Vec<Ring>, TriError> {
    let mut raw = Vec::new();
    polygon_rings(&t.region, REGION, &mut raw);
    if raw.first().is_none_or(|r| signed_area(&r.points) <= 0.0) {
        return Err(TriError::EmptyRegion);
    }
    for (k, f) in t.features.iter().enumerate() {
        for poly in &f.area.0 {
            polygon_rings(poly, k as u32, &mut raw);
        }
    }
    for r in &raw {
        if let Some(q) = r.points.iter().find(|q| !(q[0].is_finite() && q[1].is_finite())) {
            return Err(TriError::BadCoordinate { feature: r.feature, detail: format!("{q:?}") });
        }
    }
    let tol = 0.5 * max_error;
    Ok(raw
        .into_iter()
        .map(|r| {
            let n = r.points.len();
            let mut points = Vec::with_capacity(n);
            for k in 0..n {
                split_segment(&t.heights, r.points[k], r.points[(k + 1) % n], max_edge, tol, &mut points);
            }
            points.dedup();
            Ring { feature: r.feature, points }
        })
        .collect())
}

/// Inserts a point, reusing an existing vertex closer than [`SNAP_MM`].
fn insert_point(cdt: &mut Cdt, q: [f64; 2], feature: u32) -> Result<u32, TriError> {
    let p = Point2::new(q[0], q[1]);
    let near = |cdt: &Cdt, cands: &[spade::handles::FixedVertexHandle]| {
        cands.iter().copied().find(|&v| {
            let w = cdt.vertex(v).position();
            (w.x - p.x).powi(2) + (w.y - p.y).powi(2) < SNAP_MM * SNAP_MM
        })
    };
    if cdt.num_vertices() > 0 {
        let hit = match cdt.locate(p) {
            PositionInTriangulation::OnVertex(v) => Some(v),
            PositionInTriangulation::OnEdge(e) => {
                let vs = cdt.directed_edge(e).vertices().map(|v| v.fix());
                near(cdt, &vs)
            }
            PositionInTriangulation::OnFace(f) => {
                let vs = cdt.face(f).vertices().map(|v| v.fix());
                near(cdt, &vs)
            }
            _ => None,
        };
        if let Some(v) = hit {
            return Ok(v.index() as u32);
        }
    }
    cdt.insert(p)
        .map(|v| v.index() as u32)
        .map_err(|e| TriError::BadCoordinate { feature, detail: format!("{e:?} at {q:?}") })
}

/// How often a constraint whose insertion spade aborted is retried.
const RETRIES: usize = 6;

/// Runs `f`, turning a spade panic into an error message. The panics of
/// `add_constraint_and_split` on near-degenerate crossings happen after its
/// last mutation has completed (an assertion on a constraint that could not be
/// added), so the triangulation stays valid and the insertion can be retried.
fn guarded<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|panic| {
        panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "spade panicked".into())
    })
}

/// Adds the constraint `a → b`, retrying through the split vertices spade
/// created when it aborted. Returns false if it could not be added.
fn add_robust(cdt: &mut Cdt, a: u32, b: u32, depth: usize) -> bool {
    let vh = |v: u32| spade::handles::FixedVertexHandle::from_index(v as usize);
    let before = cdt.num_vertices();
    if guarded(|| cdt.add_constraint_and_split(vh(a), vh(b), |p| p)).is_ok() {
        return true;
    }
    if depth >= RETRIES {
        return false;
    }
    // Route through the newest split vertex, if the failed attempt made one.
    let after = cdt.num_vertices();
    if after > before {
        let w = (after - 1) as u32;
        if w != a && w != b {
            return add_robust(cdt, a, w, depth + 1) && add_robust(cdt, w, b, depth + 1);
        }
    }
    add_robust(cdt, a, b, depth + 1)
}

/// Inserts every ring as constraints; returns the pieces in insertion order
/// and how many constraints could not be added.
pub(crate) fn insert(
    cdt: &mut Cdt,
    rings: &[Ring],
    progress: &dyn ProgressSink,
) -> Result<(Vec<Piece>, usize), TriError> {
    let total: usize = rings.iter().map(|r| r.points.len()).sum();
    progress.phase("triangulate: constraints", total as u64);
    (|| {
        let mut pieces = Vec::with_capacity(total);
        let mut failed = 0;
        for r in rings {
            let mut handles = Vec::with_capacity(r.points.len());
            for &q in &r.points {
                match guarded(|| insert_point(cdt, q, r.feature)) {
                    Ok(h) => handles.push(h?),
                    Err(msg) => return Err(TriError::Degenerate(msg)),
                }
            }
            let n = handles.len();
            for k in 0..n {
                let (a, b) = (handles[k], handles[(k + 1) % n]);
                if a == b {
                    continue;
                }
                if !add_robust(cdt, a, b, 0) {
                    failed += 1;
                }
                pieces.push(Piece { from: a, to: b, feature: r.feature });
            }
            progress.inc(n as u64);
        }
        Ok((pieces, failed))
    })()
}
