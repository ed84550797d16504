//! The straight skeleton of a simple polygon with holes, for the hip and
//! gable roofs of building footprints.
//!
//! The straight skeleton (Aichholzer and Aurenhammer) is traced by the
//! polygon's edges moving inward at unit speed: each edge sweeps one face,
//! and the time the wavefront reaches a point of a face is the point's
//! distance to that face's edge line, which is the height of a hip roof with
//! 45° slopes there. The propagation follows Felkel and Obdržálek: a priority
//! queue of edge events (an edge shrinks to nothing) and split events (a
//! reflex vertex reaches another edge); vertex events are split events that
//! land on a piece's end.
//!
//! ```
//! use landscaper_skeleton::{skeleton, Options};
//!
//! let rect = [[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]];
//! let s = skeleton(&rect, &[], &Options::default()).unwrap();
//! assert_eq!(s.nodes.len(), 6); // 4 corners and the ridge's 2 ends
//! assert!(s.nodes[4..].iter().all(|n| (n.t - 1.0).abs() < 1e-9));
//! let roof: Vec<[f64; 3]> = s.face_points(0).collect(); // the long south face
//! assert_eq!(roof.len(), 4);
//! ```
//!
//! Robustness:
//!
//! * The coordinates are translated to the outer ring's bounding-box centre
//!   and scaled to a half-extent of 1 before anything is computed, and mapped
//!   back after; the tolerances are relative to that size.
//! * The rings are cleaned: repeated vertices (the closing one too) and
//!   vertices whose edges are collinear (within [`Options::collinear_angle`])
//!   or that lie within [`Options::tolerance`] of their neighbours' line are
//!   dropped. Rings that cross or touch (themselves or each other), holes
//!   outside the outer ring or inside each other, are `NotSimple`.
//! * Vertex speeds come from `2 (n_l + n_r) / |n_l + n_r|²`, exact for nearly
//!   parallel edges; vertices between antiparallel edges (the zero-width
//!   spikes that rectangles' ridges and parallel corridors end in) collapse at
//!   once instead of moving at infinite speed.
//! * Simultaneous events (a square's four corners, a regular polygon's n, a
//!   rectangle's two ridge ends, vertex events) are batched: after each event
//!   neighbours at the same place are merged and nodes at the same place and
//!   time are shared.
//! * Split events are matched to an edge's current piece only when they are
//!   due, the event count is capped ([`Options::max_events`]), and nothing
//!   indexes unchecked: failures are errors, never panics.
//!
//! Validation: every result is checked ([`Skeleton::validate`]) before it is
//! returned, so a skeleton the propagation got wrong is an error rather than
//! a wrong roof. Each ring edge has one face, starting with the edge; each
//! face is a simple, counter-clockwise polygon; every face side but the edge
//! is the side of exactly one other face, run the other way, and the faces'
//! areas sum to the polygon's (so they tile it without overlapping); every
//! node is inside the polygon; and every node's time is its distance to the
//! edge line of every face it is on (so the roof is continuous and each face
//! slopes at 1 from its edge). The tests run regular polygons, L, T, U,
//! courtyards, combs, near-collinear and repeated vertices, random stars of up
//! to 1000 vertices, grid-snapped and rectilinear shapes, convex polygons
//! against the half-plane roof; the workspace's `tests/skeleton_real.rs`
//! runs the 4267 OpenStreetMap footprints of its bayreuth data, plain and
//! perturbed.
//!
//! Limits: the split events are queued for every reflex vertex and edge line
//! (O(n²) in time and memory) and the input check compares edge pairs, so
//! the crate is for footprints (up to a few thousand vertices), not for huge
//! polygons. Holes that are not inside the outer ring, or that clean to fewer
//! than 3 vertices, are errors.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod clean;
mod faces;
mod geom;
mod validate;
mod wavefront;

use serde::{Deserialize, Serialize};

/// Options of [`skeleton`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The most events the propagation may take before it gives up with
    /// [`SkeletonError::EventCap`]; 0 (the default) means `20 n + 1000` for
    /// `n` ring vertices.
    pub max_events: usize,
    /// Points closer than this fraction of the polygon's half-extent are one
    /// point (in cleaning, and where events meet). Default `1e-9`.
    pub tolerance: f64,
    /// A vertex whose two edges turn by less than this angle (radians) is
    /// dropped in cleaning. Default `1e-8`.
    pub collinear_angle: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options { max_events: 0, tolerance: 1e-9, collinear_angle: 1e-8 }
    }
}

/// A straight skeleton.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Skeleton {
    /// The cleaned input rings the faces refer to: ring 0 the outer
    /// (counter-clockwise), then the holes (clockwise). Repeated vertices and
    /// vertices on a straight line (within tolerance) are removed by cleaning.
    pub rings: Vec<Vec<[f64; 2]>>,
    /// Nodes: every ring vertex first (ring by ring, in order, time 0), then
    /// the skeleton's inner nodes.
    pub nodes: Vec<Node>,
    /// One face per ring edge, in ring order (ring 0's edges, then ring 1's,
    /// ...): edge i of a ring runs from its vertex i to vertex i+1.
    pub faces: Vec<Face>,
}

/// A node of the skeleton.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Node {
    /// The position.
    pub p: [f64; 2],
    /// The time the wavefront reached it = its distance to the edge lines of
    /// the faces it bounds.
    pub t: f64,
}

/// The face one ring edge sweeps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Face {
    /// (ring, edge index in the ring)
    pub edge: (usize, usize),
    /// The face's boundary as node indices, counter-clockwise, starting with
    /// the edge's two endpoints: [a, b, ...]. A simple polygon.
    pub nodes: Vec<u32>,
}

/// Why there is no skeleton.
#[derive(Debug, Clone, PartialEq)]
pub enum SkeletonError {
    /// A ring has fewer than 3 vertices (or no area) after cleaning.
    TooFewVertices,
    /// The rings are not a simple polygon with holes: edges cross or touch,
    /// or a hole is outside the outer ring or inside another hole.
    NotSimple,
    /// The propagation took more events than its cap (the number).
    EventCap(usize),
    /// The input has non-finite coordinates, or the skeleton came out wrong
    /// (what is wrong).
    Invalid(String),
}

impl std::fmt::Display for SkeletonError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SkeletonError::TooFewVertices => write!(f, "a ring has fewer than 3 distinct vertices"),
            SkeletonError::NotSimple => write!(f, "the polygon is not simple (edges cross or touch)"),
            SkeletonError::EventCap(n) => write!(f, "the skeleton took more than {n} events"),
            SkeletonError::Invalid(why) => write!(f, "invalid skeleton: {why}"),
        }
    }
}

impl std::error::Error for SkeletonError {}

/// The straight skeleton of the polygon `outer` with `holes` (any
/// orientation; normalised inside; closing vertex repeated or not).
/// Validated before it is returned (see [`Skeleton::validate`]).
pub fn skeleton(outer: &[[f64; 2]], holes: &[Vec<[f64; 2]>], opts: &Options) -> Result<Skeleton, SkeletonError> {
    let prep = clean::prepare(outer, holes, opts)?;
    let lens: Vec<usize> = prep.rings.iter().map(Vec::len).collect();
    let total: usize = lens.iter().sum();
    let cap = if opts.max_events == 0 { 20 * total + 1000 } else { opts.max_events };
    let eps = opts.tolerance.max(1e-15);
    let traced = wavefront::propagate(&prep.rings, cap, eps).map_err(|e| match e {
        wavefront::Failure::Cap(n) => SkeletonError::EventCap(n),
        wavefront::Failure::Stuck(why) => SkeletonError::Invalid(why),
    })?;
    let positions: Vec<[f64; 2]> = traced.nodes.iter().map(|n| n.0).collect();
    let arcs = traced.arcs.iter().map(|a| (a.a, a.b, a.faces));
    let face_nodes = faces::trace_faces(&lens, &positions, arcs).map_err(SkeletonError::Invalid)?;
    let (kept, face_nodes) = faces::compact(total, traced.nodes.len(), face_nodes);
    let nodes = kept
        .iter()
        .map(|&k| {
            let (p, t) = traced.nodes[k];
            Node { p: prep.unmap(p), t: t * prep.scale }
        })
        .collect();
    let mut faces = Vec::with_capacity(total);
    for (r, &len) in lens.iter().enumerate() {
        faces.extend((0..len).map(|i| (r, i)).map(|edge| Face { edge, nodes: Vec::new() }));
    }
    for (face, nodes) in faces.iter_mut().zip(face_nodes) {
        face.nodes = nodes;
    }
    let rings = prep.rings.iter().map(|r| r.iter().map(|&p| prep.unmap(p)).collect()).collect();
    let sk = Skeleton { rings, nodes, faces };
    sk.validate()?;
    Ok(sk)
}

impl Skeleton {
    /// Checks: one face per ring edge; every face a simple polygon whose
    /// first two nodes are its edge's endpoints; face areas sum to the
    /// polygon's area (relative tolerance 1e-6); every node inside the
    /// polygon (tolerance 1e-6 of its size); each node's `t` equals its
    /// distance to the supporting line of each face's edge it belongs to
    /// (same tolerance). Simple, positive faces whose areas sum to the
    /// polygon's do not overlap.
    pub fn validate(&self) -> Result<(), SkeletonError> {
        validate::check(self).map_err(SkeletonError::Invalid)
    }

    /// `(x, y, t)` of each node of face `f`, in the face's order: the roof
    /// height at a point of face `f` is its distance to face `f`'s edge line.
    /// Empty if there is no face `f`.
    pub fn face_points(&self, f: usize) -> impl Iterator<Item = [f64; 3]> + '_ {
        let nodes = self.faces.get(f).map(|face| face.nodes.as_slice()).unwrap_or(&[]);
        nodes.iter().filter_map(|&k| self.nodes.get(k as usize)).map(|n| [n.p[0], n.p[1], n.t])
    }
}
