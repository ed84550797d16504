//! The event queue: when edges collapse and reflex vertices reach edge
//! lines, and whether a queued event still applies.

use std::cmp::{Ordering, Reverse};

use super::{Sim, T_MAX};
use crate::geom::{dot, sub};

/// An event at time `t`: an edge event of the edge from vertex `a` to vertex
/// `b`, or a split event of vertex `a` with edge line `b`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Ev {
    pub t: f64,
    pub kind: Kind,
    pub a: u32,
    pub b: u32,
}

/// The kind of an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Kind {
    Edge,
    Split,
}

impl PartialEq for Ev {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Ev {}

impl PartialOrd for Ev {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Ev {
    fn cmp(&self, other: &Self) -> Ordering {
        self.t
            .total_cmp(&other.t)
            .then(self.kind.cmp(&other.kind))
            .then(self.a.cmp(&other.a))
            .then(self.b.cmp(&other.b))
    }
}

impl Sim {
    fn push(&mut self, t: f64, kind: Kind, a: u32, b: u32) {
        if t.is_finite() && t <= T_MAX {
            self.heap.push(Reverse(Ev { t: t.max(self.now), kind, a, b }));
        }
    }

    /// Queues the events of a new vertex: the collapses of its two edges and,
    /// if it is reflex, its meetings with every other edge line.
    pub(super) fn schedule(&mut self, i: u32) {
        let v = *self.vert(i);
        if !v.alive {
            return;
        }
        self.schedule_edge(v.prev, i);
        self.schedule_edge(i, v.next);
        if !v.anti && self.is_reflex(i) {
            self.schedule_splits(i);
        }
    }

    /// Queues the edge event of the piece from `u` to `w`, if it shrinks.
    fn schedule_edge(&mut self, u: u32, w: u32) {
        let (vu, vw) = (*self.vert(u), *self.vert(w));
        if u == w || vu.anti || vw.anti {
            return;
        }
        let d = self.lines[vu.r as usize].d;
        let t1 = vu.t0.max(vw.t0).max(self.now);
        let len = dot(d, sub(self.pos(w, t1), self.pos(u, t1)));
        let rate = dot(d, sub(vu.v, vw.v));
        if rate > 0.0 {
            self.push(t1 + len.max(0.0) / rate, Kind::Edge, u, w);
        } else if len <= self.eps && rate > -self.eps {
            self.push(t1, Kind::Edge, u, w);
        }
    }

    /// Queues the times reflex vertex `i` reaches every other edge's line.
    fn schedule_splits(&mut self, i: u32) {
        let v = *self.vert(i);
        let t1 = v.t0.max(self.now);
        let p = self.pos(i, t1);
        for e in 0..self.lines.len() as u32 {
            if e == v.l || e == v.r {
                continue;
            }
            let line = self.lines[e as usize];
            let gap = dot(line.n, p) - line.c - t1;
            let approach = 1.0 - dot(line.n, v.v);
            if approach <= 1e-12 || gap < -self.eps {
                continue;
            }
            self.push(t1 + gap.max(0.0) / approach, Kind::Split, i, e);
        }
    }

    /// Whether a queued event still applies to the current wavefront.
    pub(super) fn is_valid(&self, ev: &Ev) -> bool {
        let a = self.vert(ev.a);
        match ev.kind {
            Kind::Edge => a.alive && a.next == ev.b && self.vert(ev.b).alive,
            Kind::Split => a.alive,
        }
    }
}
