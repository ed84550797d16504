//! The wavefront propagation: every ring edge moves inward at unit speed,
//! the wavefront vertices slide along the bisectors, and the events that
//! change its topology are taken from a priority queue in time order.
//!
//! * Edge event: a wavefront edge shrinks to nothing; its two vertices meet
//!   and become one.
//! * Split event: a reflex vertex reaches the line of another edge at a point
//!   of one of that edge's current pieces; the wavefront is cut there (one
//!   cycle splits in two, or a hole's cycle joins the outer one). A vertex
//!   event (two reflex vertices meeting) is the split event that lands on a
//!   piece's end, followed by the edge event of the zero-length piece it
//!   leaves.
//!
//! Split events are queued per (vertex, edge line) and matched to the piece of
//! the edge that holds the point only when they are taken from the queue, so
//! pieces made by earlier splits are found. After every event the new vertex
//! is cleaned up locally: neighbours at the same place are merged (this
//! batches simultaneous events), a vertex whose two edges are antiparallel (a
//! zero-width spike, as a rectangle's ridge) is collapsed at once, and cycles
//! of two or fewer vertices end.

mod ops;
mod queue;

use std::collections::BinaryHeap;

use crate::geom::{add, cross, dist, dot, mul, sub, P};
use queue::Ev;

/// A piece of the skeleton: nodes `a` and `b`, between two faces.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Arc {
    pub a: u32,
    pub b: u32,
    pub faces: [u32; 2],
}

/// The traced skeleton: nodes (position, time) and the arcs between them.
pub(crate) struct Traced {
    pub nodes: Vec<(P, f64)>,
    pub arcs: Vec<Arc>,
}

/// Why the propagation stopped.
pub(crate) enum Failure {
    /// More events than the cap.
    Cap(usize),
    /// The wavefront did not collapse cleanly.
    Stuck(String),
}

/// An edge's supporting line: direction, inward normal and offset, so that the
/// signed distance of `p` from the line moved to time `t` is `n·p - c - t`.
#[derive(Clone, Copy)]
struct Line {
    d: P,
    n: P,
    c: f64,
}

/// A wavefront vertex, between the pieces of edge `l` (arriving) and `r`
/// (leaving), started at node `node` at time `t0` from `o`, moving at `v`.
#[derive(Clone, Copy)]
struct Vert {
    l: u32,
    r: u32,
    prev: u32,
    next: u32,
    node: u32,
    o: P,
    t0: f64,
    v: P,
    /// The two edges are antiparallel: the speed is undefined.
    anti: bool,
    alive: bool,
}

/// Below this `|n_l + n_r|` the two edges of a vertex count as antiparallel.
const ANTI: f64 = 1e-7;
/// Events later than this (in normalised units, the polygon is at most 2
/// wide) cannot happen.
const T_MAX: f64 = 4.0;

struct Sim {
    lines: Vec<Line>,
    verts: Vec<Vert>,
    nodes: Vec<(P, f64)>,
    arcs: Vec<Arc>,
    heap: BinaryHeap<std::cmp::Reverse<Ev>>,
    /// Per edge, the vertices ever made that start one of its pieces.
    frags: Vec<Vec<u32>>,
    now: f64,
    eps: f64,
}

/// Propagates the wavefront of the (normalised, cleaned, oriented) rings.
pub(crate) fn propagate(rings: &[Vec<P>], max_events: usize, eps: f64) -> Result<Traced, Failure> {
    let mut sim = Sim::new(rings, eps);
    let mut count = 0usize;
    while let Some(std::cmp::Reverse(ev)) = sim.heap.pop() {
        if !sim.is_valid(&ev) {
            continue;
        }
        if count >= max_events {
            return Err(Failure::Cap(max_events));
        }
        let now = sim.now;
        sim.now = sim.now.max(ev.t);
        if sim.handle(&ev) {
            count += 1;
        } else {
            sim.now = now;
        }
    }
    if let Some(i) = sim.verts.iter().position(|v| v.alive) {
        return Err(Failure::Stuck(format!("wavefront vertex {i} never met an event")));
    }
    Ok(Traced { nodes: sim.nodes, arcs: sim.arcs })
}

impl Sim {
    fn new(rings: &[Vec<P>], eps: f64) -> Sim {
        let mut sim = Sim {
            lines: Vec::new(),
            verts: Vec::new(),
            nodes: Vec::new(),
            arcs: Vec::new(),
            heap: BinaryHeap::new(),
            frags: Vec::new(),
            now: 0.0,
            eps,
        };
        for ring in rings {
            let n = ring.len();
            for i in 0..n {
                let (a, b) = (ring[i], ring[(i + 1) % n]);
                let l = dist(a, b).max(f64::MIN_POSITIVE);
                let d = mul(sub(b, a), 1.0 / l);
                let nrm = [-d[1], d[0]];
                sim.lines.push(Line { d, n: nrm, c: dot(nrm, a) });
                sim.nodes.push((a, 0.0));
            }
        }
        sim.frags = vec![Vec::new(); sim.lines.len()];
        let mut base = 0u32;
        for ring in rings {
            let n = ring.len() as u32;
            for i in 0..n {
                let prev = base + (i + n - 1) % n;
                let next = base + (i + 1) % n;
                sim.new_vert(prev, base + i, base + i, prev, next);
            }
            base += n;
        }
        for v in 0..sim.verts.len() as u32 {
            sim.schedule(v);
        }
        sim
    }

    /// Makes a vertex between edges `l` and `r` at node `node` (links are
    /// only recorded, not made in the neighbours).
    fn new_vert(&mut self, l: u32, r: u32, node: u32, prev: u32, next: u32) -> u32 {
        let (nl, nr) = (self.lines[l as usize].n, self.lines[r as usize].n);
        let s = add(nl, nr);
        let q = dot(s, s);
        let anti = q < ANTI * ANTI;
        let v = if anti { [0.0, 0.0] } else { mul(s, 2.0 / q) };
        let (o, t0) = self.nodes[node as usize];
        let id = self.verts.len() as u32;
        self.verts.push(Vert { l, r, prev, next, node, o, t0, v, anti, alive: true });
        self.frags[r as usize].push(id);
        id
    }

    fn vert(&self, i: u32) -> &Vert {
        &self.verts[i as usize]
    }

    fn pos(&self, i: u32, t: f64) -> P {
        let v = self.vert(i);
        add(v.o, mul(v.v, t - v.t0))
    }

    fn link(&mut self, a: u32, b: u32) {
        self.verts[a as usize].next = b;
        self.verts[b as usize].prev = a;
    }

    /// Whether the vertex turns right (into the wavefront's inside).
    fn is_reflex(&self, i: u32) -> bool {
        let v = self.vert(i);
        cross(self.lines[v.l as usize].d, self.lines[v.r as usize].d) < 0.0
    }

    /// The node at `p` at time `t`: an existing one there (within the
    /// tolerance, in place and time) or a new one.
    fn node_at(&mut self, p: P, t: f64) -> u32 {
        for i in (0..self.nodes.len()).rev() {
            let (q, tq) = self.nodes[i];
            if tq < t - self.eps {
                break;
            }
            if (tq - t).abs() <= self.eps && dist(p, q) <= self.eps {
                return i as u32;
            }
        }
        self.nodes.push((p, t));
        (self.nodes.len() - 1) as u32
    }

    /// Ends vertex `i` at node `n`, recording the arc it traced.
    fn finish(&mut self, i: u32, n: u32) {
        let v = self.verts[i as usize];
        self.verts[i as usize].alive = false;
        if v.node != n {
            self.arcs.push(Arc { a: v.node, b: n, faces: [v.l, v.r] });
        }
    }
}
