//! The 2D constrained triangulation of a footprint (spade): the boundary rings
//! and extra segments (breaklines) as constraints, and the triangles inside the
//! rings by crossing-parity over the boundary edges only.

use std::collections::{HashMap, HashSet, VecDeque};

use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::footprint::Ring;
use crate::seggrid::Seg;
use crate::DesignError;

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// A triangulated footprint.
#[derive(Debug, Clone, PartialEq)]
pub struct Planar {
    /// Every point given (some may be used by no triangle).
    pub points: Vec<[f64; 2]>,
    /// The triangles inside the footprint, counter-clockwise, indexing `points`.
    pub triangles: Vec<[u32; 3]>,
    /// Extra segments that could not be inserted because they would cross a
    /// constraint already present (rounding at near-degenerate spots).
    pub skipped_segments: usize,
}

/// Triangulates the region inside `rings` (outer CCW, holes CW, not crossing
/// each other), with `segments` as additional constraint edges.
pub fn triangulate(rings: &[Ring], segments: &[Seg]) -> Result<Planar, DesignError> {
    let mut cdt = Cdt::new();
    let mut points: Vec<[f64; 2]> = Vec::new();
    let mut index: HashMap<(u64, u64), usize> = HashMap::new();
    // Spade handles by our point index, and back.
    let mut handles: Vec<FixedVertexHandle> = Vec::new();
    let mut ours: HashMap<usize, u32> = HashMap::new();
    let mut add = |p: [f64; 2], cdt: &mut Cdt| -> Result<FixedVertexHandle, DesignError> {
        if let Some(&i) = index.get(&(p[0].to_bits(), p[1].to_bits())) {
            return Ok(handles[i]);
        }
        let h = cdt
            .insert(Point2::new(p[0], p[1]))
            .map_err(|e| DesignError::Triangulation(format!("point ({}, {}): {e:?}", p[0], p[1])))?;
        index.insert((p[0].to_bits(), p[1].to_bits()), points.len());
        ours.entry(h.index()).or_insert(points.len() as u32);
        points.push(p);
        handles.push(h);
        Ok(h)
    };
    let mut ring_handles = Vec::with_capacity(rings.len());
    for r in rings {
        let mut hs = Vec::with_capacity(r.len());
        for &p in r {
            hs.push(add(p, &mut cdt)?);
        }
        ring_handles.push(hs);
    }
    let mut seg_handles = Vec::with_capacity(segments.len());
    for s in segments {
        seg_handles.push((add(s[0], &mut cdt)?, add(s[1], &mut cdt)?));
    }
    let mut boundary: HashSet<(usize, usize)> = HashSet::new();
    let pair = |a: usize, b: usize| (a.min(b), a.max(b));
    for (r, hs) in rings.iter().zip(&ring_handles) {
        for i in 0..hs.len() {
            let (a, b) = (hs[i], hs[(i + 1) % hs.len()]);
            let edges = cdt.try_add_constraint(a, b);
            if edges.is_empty() {
                let p = r[i];
                return Err(DesignError::Triangulation(format!(
                    "boundary segment at ({:.4}, {:.4}) mm crosses another",
                    p[0], p[1]
                )));
            }
            for e in edges {
                let d = cdt.directed_edge(e);
                boundary.insert(pair(d.from().fix().index(), d.to().fix().index()));
            }
        }
    }
    let mut skipped = 0;
    for &(a, b) in &seg_handles {
        if a != b && !cdt.exists_constraint(a, b) && cdt.try_add_constraint(a, b).is_empty() {
            skipped += 1;
        }
    }
    if cdt.num_vertices() != points.len() {
        return Err(DesignError::Triangulation("spade merged distinct points".into()));
    }
    // Parity flood fill from the outer face; only boundary edges toggle.
    let nf = cdt.num_all_faces();
    let mut inside: Vec<Option<bool>> = vec![None; nf];
    let mut queue = VecDeque::new();
    for f in cdt.inner_faces() {
        for e in f.adjacent_edges() {
            if e.rev().face().is_outer() {
                let b = boundary.contains(&pair(e.from().fix().index(), e.to().fix().index()));
                if inside[f.fix().index()].is_none() {
                    inside[f.fix().index()] = Some(b);
                    queue.push_back(f.fix());
                }
            }
        }
    }
    while let Some(fh) = queue.pop_front() {
        let here = inside[fh.index()].unwrap_or(false);
        for e in cdt.face(fh).adjacent_edges() {
            let Some(g) = e.rev().face().as_inner() else { continue };
            if inside[g.fix().index()].is_some() {
                continue;
            }
            let b = boundary.contains(&pair(e.from().fix().index(), e.to().fix().index()));
            inside[g.fix().index()] = Some(here ^ b);
            queue.push_back(g.fix());
        }
    }
    let mut triangles = Vec::new();
    for f in cdt.inner_faces() {
        if inside[f.fix().index()] == Some(true) {
            let v = f.vertices().map(|v| ours[&v.fix().index()]);
            triangles.push(v);
        }
    }
    Ok(Planar { points, triangles, skipped_segments: skipped })
}
