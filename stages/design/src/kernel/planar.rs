//! The 2D constrained triangulation of a footprint (spade): the boundary rings
//! and extra segments (breaklines) as constraints, and the triangles inside the
//! rings by crossing-parity over the boundary edges only.

use std::collections::{HashMap, HashSet, VecDeque};

use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

use crate::kernel::footprint::Ring;
use crate::DesignError;
use landscaper_geom::Seg;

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
    let mut v = Vertices::default();
    let mut ring_handles = Vec::with_capacity(rings.len());
    for r in rings {
        let mut hs = Vec::with_capacity(r.len());
        for &p in r {
            hs.push(v.add(p)?);
        }
        ring_handles.push(hs);
    }
    let mut seg_handles = Vec::with_capacity(segments.len());
    for s in segments {
        seg_handles.push((v.add(s[0])?, v.add(s[1])?));
    }
    let boundary = add_boundary(&mut v.cdt, rings, &ring_handles)?;
    let mut skipped = 0;
    for &(a, b) in &seg_handles {
        if a != b && !v.cdt.exists_constraint(a, b) && v.cdt.try_add_constraint(a, b).is_empty() {
            skipped += 1;
        }
    }
    if v.cdt.num_vertices() != v.points.len() {
        return Err(DesignError::Triangulation("spade merged distinct points".into()));
    }
    let inside = inside_faces(&v.cdt, &boundary);
    let mut triangles = Vec::new();
    for f in v.cdt.inner_faces() {
        if inside[f.fix().index()] == Some(true) {
            triangles.push(f.vertices().map(|h| v.ours[&h.fix().index()]));
        }
    }
    Ok(Planar { points: v.points, triangles, skipped_segments: skipped })
}

/// The triangulation's vertices: each distinct point inserted once.
#[derive(Default)]
struct Vertices {
    cdt: Cdt,
    points: Vec<[f64; 2]>,
    index: HashMap<(u64, u64), usize>,
    /// Spade handles by our point index, and back.
    handles: Vec<FixedVertexHandle>,
    ours: HashMap<usize, u32>,
}

impl Vertices {
    /// Inserts `p` unless it is there already; its handle.
    fn add(&mut self, p: [f64; 2]) -> Result<FixedVertexHandle, DesignError> {
        if let Some(&i) = self.index.get(&(p[0].to_bits(), p[1].to_bits())) {
            return Ok(self.handles[i]);
        }
        let h = self
            .cdt
            .insert(Point2::new(p[0], p[1]))
            .map_err(|e| DesignError::Triangulation(format!("point ({}, {}): {e:?}", p[0], p[1])))?;
        self.index.insert((p[0].to_bits(), p[1].to_bits()), self.points.len());
        self.ours.entry(h.index()).or_insert(self.points.len() as u32);
        self.points.push(p);
        self.handles.push(h);
        Ok(h)
    }
}

/// The (unordered) vertex pair of an edge.
fn pair(a: usize, b: usize) -> (usize, usize) {
    (a.min(b), a.max(b))
}

/// Adds every ring edge as a constraint; the edges they became (a ring edge
/// through a vertex becomes several). Errors if one crosses another.
fn add_boundary(
    cdt: &mut Cdt,
    rings: &[Ring],
    ring_handles: &[Vec<FixedVertexHandle>],
) -> Result<HashSet<(usize, usize)>, DesignError> {
    let mut boundary: HashSet<(usize, usize)> = HashSet::new();
    for (r, hs) in rings.iter().zip(ring_handles) {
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
    Ok(boundary)
}

/// Which faces are inside the rings: a parity flood fill from the outer
/// face in which only `boundary` edges toggle.
fn inside_faces(cdt: &Cdt, boundary: &HashSet<(usize, usize)>) -> Vec<Option<bool>> {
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
    inside
}
