//! Greedy refinement of the CDT with DEM samples (after Garland & Heckbert's
//! greedy insertion, as in delatin/hmm).
//!
//! Every inside face is in one of two queues:
//! * *long*: its longest edge exceeds `max_edge`; it is bisected at the
//!   midpoint of its longest non-constraint edge (Delaunay flips follow);
//! * *error*: otherwise, keyed by the largest vertical error among the grid
//!   samples it covers, with that sample as the candidate.
//!
//! Long faces go first, then the worst face's worst sample is inserted, until
//! no face has an error above the bound. Inserting a vertex only changes the
//! faces around it (all new and flipped faces are incident to it), so only
//! those are re-evaluated; stale queue entries are skipped by a per-face
//! stamp. Each evaluation scans the samples of one face, so the total cost is
//! the sum of face areas over all evaluated faces, O(n log n) in practice.
//!
//! A sample is never inserted on a constraint edge or an existing vertex
//! (that would split the region outline or change boundaries): such samples
//! are *blocked*; their error is bounded by the profile splitting of the
//! boundaries instead.

use std::cmp::{Ordering, Reverse};
use std::collections::BinaryHeap;

use landscaper_model::{HeightGrid, ProgressSink};
use spade::handles::{FixedFaceHandle, FixedVertexHandle, InnerTag};
use spade::{Point2, PositionInTriangulation, Triangulation};

use crate::raster::{sample_pos, scan, Plane};
use crate::{Cdt, TriError};

/// What refinement did.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Refined {
    /// DEM samples inserted.
    pub(crate) samples_inserted: usize,
    /// Midpoints inserted to shorten long edges.
    pub(crate) edge_splits: usize,
    /// Samples that could not be inserted (on a constraint or a vertex).
    pub(crate) blocked: usize,
}

#[derive(Clone, Copy, PartialEq, Debug)]
struct Key(f64);
impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Key {
    fn cmp(&self, o: &Self) -> Ordering {
        self.0.total_cmp(&o.0)
    }
}

struct State<'a> {
    g: &'a HeightGrid,
    max_edge: f64,
    tol: f64,
    inside: Vec<bool>,
    faces: Vec<Option<FixedFaceHandle<InnerTag>>>,
    stamp: Vec<u32>,
    z: Vec<f64>,
    blocked: Vec<bool>,
    long: BinaryHeap<(Key, Reverse<u32>, u32)>,
    err: BinaryHeap<(Key, Reverse<u32>, u32, u32)>,
}

impl State<'_> {
    fn grow(&mut self, cdt: &Cdt) {
        let nf = cdt.num_all_faces();
        self.inside.resize(nf, false);
        self.stamp.resize(nf, 0);
        self.faces.resize(nf, None);
        for v in self.z.len()..cdt.num_vertices() {
            let p = cdt.vertex(FixedVertexHandle::from_index(v)).position();
            self.z.push(self.g.height(p.x, p.y));
        }
    }

    /// Queues face `f` in the right queue.
    fn evaluate(&mut self, cdt: &Cdt, f: usize) {
        if !self.inside[f] {
            return;
        }
        self.stamp[f] = self.stamp[f].wrapping_add(1);
        let Some(h) = self.faces[f] else { return };
        let face = cdt.face(h);
        let vs = face.vertices();
        let p = vs.map(|v| {
            let q = v.position();
            [q.x, q.y]
        });
        let longest = (0..3)
            .map(|k| {
                let (a, b) = (p[k], p[(k + 1) % 3]);
                ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
            })
            .fold(0.0, f64::max);
        if longest > self.max_edge * (1.0 + 1e-9) {
            self.long.push((Key(longest), Reverse(f as u32), self.stamp[f]));
            return;
        }
        let z = vs.map(|v| self.z[v.fix().index()]);
        let Some(plane) = Plane::new(self.g, p, z) else {
            return;
        };
        let (mut worst, mut at) = (self.tol, u32::MAX);
        let (g, blocked) = (self.g, &self.blocked);
        scan(g, p, |i, j| {
            let k = j * g.nx + i;
            let e = (plane.at(i, j) - g.z[k] as f64).abs();
            if e > worst && !blocked[k] {
                worst = e;
                at = k as u32;
            }
        });
        if at != u32::MAX {
            self.err.push((Key(worst), Reverse(f as u32), self.stamp[f], at));
        }
    }

    /// Can a vertex go at `p`? Only inside the region and not on a constraint or vertex.
    fn allowed(&self, cdt: &Cdt, p: Point2<f64>, hint: FixedVertexHandle) -> bool {
        match cdt.locate_with_hint(p, hint) {
            PositionInTriangulation::OnFace(f) => self.inside[f.index()],
            PositionInTriangulation::OnEdge(e) => {
                let e = cdt.directed_edge(e);
                !e.is_constraint_edge()
                    && self.inside[e.face().fix().index()]
                    && self.inside[e.rev().face().fix().index()]
            }
            _ => false,
        }
    }

    /// Inserts `p` and re-evaluates the faces around it.
    fn insert(&mut self, cdt: &mut Cdt, p: Point2<f64>, hint: FixedVertexHandle) -> Result<(), TriError> {
        let v = cdt
            .insert_with_hint(p, hint)
            .map_err(|e| TriError::BadCoordinate { feature: u32::MAX, detail: format!("{e:?}") })?;
        self.grow(cdt);
        let faces: Vec<FixedFaceHandle<InnerTag>> =
            cdt.vertex(v).out_edges().map(|e| e.face()).filter_map(|f| f.fix().as_inner()).collect();
        for h in faces {
            let f = h.index();
            self.faces[f] = Some(h);
            self.inside[f] = true;
            self.evaluate(cdt, f);
        }
        Ok(())
    }
}

/// What one step of refinement did.
enum Step {
    /// Bisected a long face.
    Split,
    /// Inserted a DEM sample.
    Sample,
    /// Found the worst sample of a face blocked.
    Blocked,
}

impl<'a> State<'a> {
    /// The state with every inside face of `cdt` evaluated.
    fn new(cdt: &Cdt, g: &'a HeightGrid, inside: Vec<bool>, max_edge: f64, tol: f64) -> State<'a> {
        let mut s = State {
            g,
            max_edge,
            tol,
            inside,
            faces: Vec::new(),
            stamp: Vec::new(),
            z: Vec::new(),
            blocked: vec![false; g.z.len()],
            long: BinaryHeap::new(),
            err: BinaryHeap::new(),
        };
        s.grow(cdt);
        let faces: Vec<FixedFaceHandle<InnerTag>> = cdt.fixed_inner_faces().collect();
        for h in faces {
            s.faces[h.index()] = Some(h);
            s.evaluate(cdt, h.index());
        }
        s
    }

    /// Bisects long face `f` (queued with `stamp`) at the midpoint of its
    /// longest non-constraint edge, else at its centroid; `None` if the entry
    /// is stale or no such point may take a vertex.
    fn split_long(&mut self, cdt: &mut Cdt, f: usize, stamp: u32) -> Result<Option<Step>, TriError> {
        if self.stamp[f] != stamp {
            return Ok(None);
        }
        let Some(h) = self.faces[f] else { return Ok(None) };
        let face = cdt.face(h);
        let hint = face.vertices()[0].fix();
        let mut edges: Vec<_> = face.adjacent_edges().into_iter().filter(|e| !e.is_constraint_edge()).collect();
        edges.sort_by(|a, b| b.length_2().total_cmp(&a.length_2()));
        let mut cands: Vec<Point2<f64>> = edges.iter().map(|e| e.center()).collect();
        cands.push(face.center());
        match cands.into_iter().find(|&p| self.allowed(cdt, p, hint)) {
            Some(p) => {
                self.insert(cdt, p, hint)?;
                Ok(Some(Step::Split))
            }
            None => Ok(None),
        }
    }

    /// Inserts grid sample `k`, the worst of face `f` (queued with `stamp`),
    /// or marks it blocked and re-evaluates the face; `None` if the entry is
    /// stale.
    fn insert_worst(&mut self, cdt: &mut Cdt, f: usize, stamp: u32, k: u32) -> Result<Option<Step>, TriError> {
        if self.stamp[f] != stamp {
            return Ok(None);
        }
        let g = self.g;
        let (i, j) = (k as usize % g.nx, k as usize / g.nx);
        let q = sample_pos(g, i, j);
        let p = Point2::new(q[0], q[1]);
        let Some(h) = self.faces[f] else { return Ok(None) };
        let hint = cdt.face(h).vertices()[0].fix();
        if self.allowed(cdt, p, hint) {
            self.insert(cdt, p, hint)?;
            Ok(Some(Step::Sample))
        } else {
            self.blocked[k as usize] = true;
            self.evaluate(cdt, f);
            Ok(Some(Step::Blocked))
        }
    }
}

/// Refines `cdt` in place; `inside` flags the faces inside the region.
pub(crate) fn refine(
    cdt: &mut Cdt,
    g: &HeightGrid,
    inside: Vec<bool>,
    max_edge: f64,
    tol: f64,
    progress: &dyn ProgressSink,
) -> Result<Refined, TriError> {
    let mut s = State::new(cdt, g, inside, max_edge, tol);
    // A rough target for the progress bar: a vertex per max_edge²/2 of area.
    let area: f64 = cdt.inner_faces().filter(|f| s.inside[f.fix().index()]).map(|f| f.area()).sum();
    let estimate = (area / (0.5 * max_edge * max_edge)) as u64 + 1;
    progress.phase("triangulate: refine", estimate);
    let limit = 2 * g.z.len() + 4 * cdt.num_vertices() + 1000;
    let mut out = Refined::default();
    let mut done = 0u64;
    while out.samples_inserted + out.edge_splits < limit {
        let step = if let Some((_, Reverse(f), stamp)) = s.long.pop() {
            s.split_long(cdt, f as usize, stamp)?
        } else if let Some((_, Reverse(f), stamp, k)) = s.err.pop() {
            s.insert_worst(cdt, f as usize, stamp, k)?
        } else {
            break;
        };
        match step {
            None => continue,
            Some(Step::Split) => out.edge_splits += 1,
            Some(Step::Sample) => out.samples_inserted += 1,
            Some(Step::Blocked) => out.blocked += 1,
        }
        done += 1;
        if done.is_multiple_of(4096) {
            progress.inc(4096);
        }
    }
    progress.inc(done % 4096);
    Ok(out)
}
