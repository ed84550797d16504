//! What the events do to the wavefront, and the local clean-up after each.

use super::queue::{Ev, Kind};
use super::Sim;
use crate::geom::{dist, dot, mid, sub};

impl Sim {
    /// Applies a valid event; false if it turned out not to happen (a split
    /// event whose point no piece of the edge holds).
    pub(super) fn handle(&mut self, ev: &Ev) -> bool {
        match ev.kind {
            Kind::Edge => {
                self.edge_event(ev.a, ev.b, ev.t.max(self.now));
                true
            }
            Kind::Split => self.split_event(ev.a, ev.b, ev.t.max(self.now)),
        }
    }

    /// The piece from `u` to `w` has shrunk to nothing at time `t`.
    fn edge_event(&mut self, u: u32, w: u32, t: f64) {
        let n = self.node_at(mid(self.pos(u, t), self.pos(w, t)), t);
        let (vu, vw) = (*self.vert(u), *self.vert(w));
        self.finish(u, n);
        self.finish(w, n);
        if vw.next == u {
            return;
        }
        let x = self.new_vert(vu.l, vw.r, n, vu.prev, vw.next);
        self.link(vu.prev, x);
        self.link(x, vw.next);
        self.settle(x, t);
    }

    /// Reflex vertex `i` reaches the line of edge `e` at time `t`: if a piece
    /// of `e` holds the point, the wavefront is cut there.
    fn split_event(&mut self, i: u32, e: u32, t: f64) -> bool {
        let p = self.pos(i, t);
        let Some(a) = self.piece_at(i, e, p, t) else { return false };
        let v = *self.vert(i);
        let b = self.vert(a).next;
        let n = self.node_at(p, t);
        self.finish(i, n);
        let x = self.new_vert(v.l, e, n, v.prev, b);
        let y = self.new_vert(e, v.r, n, a, v.next);
        self.link(v.prev, x);
        self.link(x, b);
        self.link(a, y);
        self.link(y, v.next);
        self.settle(x, t);
        self.settle(y, t);
        true
    }

    /// The start of the piece of edge `e` that holds `p` at time `t` (the
    /// one holding it deepest inside, if tolerance admits several).
    fn piece_at(&self, i: u32, e: u32, p: [f64; 2], t: f64) -> Option<u32> {
        let d = self.lines[e as usize].d;
        let mut best: Option<(f64, u32)> = None;
        for &a in &self.frags[e as usize] {
            let va = self.vert(a);
            if !va.alive || va.r != e || a == i || va.next == i {
                continue;
            }
            let pa = self.pos(a, t);
            let len = dot(d, sub(self.pos(va.next, t), pa));
            let s = dot(d, sub(p, pa));
            if s < -self.eps || s > len + self.eps {
                continue;
            }
            // At an end made by the same event as `i`, the two are already
            // arranged there (re-splitting would only swap them back).
            let node = self.vert(i).node;
            if (s <= self.eps && va.node == node) || (s >= len - self.eps && self.vert(va.next).node == node) {
                continue;
            }
            let depth = s.min(len - s);
            if best.is_none_or(|(b, _)| depth > b) {
                best = Some((depth, a));
            }
        }
        best.map(|(_, a)| a)
    }

    /// Cleans up around the new vertex `x` at time `t` until its
    /// neighbourhood is a proper wavefront, then queues its events.
    fn settle(&mut self, x: u32, t: f64) {
        let mut x = x;
        for _ in 0..self.verts.len() {
            if !self.vert(x).alive {
                return;
            }
            let v = *self.vert(x);
            if v.next == x || self.vert(v.next).next == x {
                self.end_cycle(x, t);
                return;
            }
            let p = self.pos(x, t);
            if dist(p, self.pos(v.next, t)) <= self.eps {
                x = self.merge(x, v.next, t);
            } else if dist(p, self.pos(v.prev, t)) <= self.eps {
                x = self.merge(v.prev, x, t);
            } else if v.anti {
                x = self.collapse_spike(x, t);
            } else {
                self.schedule(x);
                return;
            }
        }
    }

    /// Merges the neighbours `u` and `w` (at one place at time `t`).
    fn merge(&mut self, u: u32, w: u32, t: f64) -> u32 {
        let (vu, vw) = (*self.vert(u), *self.vert(w));
        let n = self.node_at(mid(self.pos(u, t), self.pos(w, t)), t);
        self.finish(u, n);
        self.finish(w, n);
        let x = self.new_vert(vu.l, vw.r, n, vu.prev, vw.next);
        self.link(vu.prev, x);
        self.link(x, vw.next);
        x
    }

    /// Vertex `x`'s edges are antiparallel and on one line: the spike they
    /// make has no width, so its tip runs down it at once, to the nearer of
    /// the two neighbours.
    fn collapse_spike(&mut self, x: u32, t: f64) -> u32 {
        let v = *self.vert(x);
        let p = self.pos(x, t);
        let (pp, pn) = (self.pos(v.prev, t), self.pos(v.next, t));
        if dist(p, pp) <= dist(p, pn) {
            let vp = *self.vert(v.prev);
            let n = self.node_at(pp, t);
            self.finish(x, n);
            self.finish(v.prev, n);
            let y = self.new_vert(vp.l, v.r, n, vp.prev, v.next);
            self.link(vp.prev, y);
            self.link(y, v.next);
            y
        } else {
            let vn = *self.vert(v.next);
            let n = self.node_at(pn, t);
            self.finish(x, n);
            self.finish(v.next, n);
            let y = self.new_vert(v.l, vn.r, n, v.prev, vn.next);
            self.link(v.prev, y);
            self.link(y, vn.next);
            y
        }
    }

    /// Ends the cycle of one or two vertices through `x`: a two-cycle's edges
    /// lie on one another, the segment between its vertices is a ridge.
    fn end_cycle(&mut self, x: u32, t: f64) {
        let v = *self.vert(x);
        let nx = self.node_at(self.pos(x, t), t);
        self.finish(x, nx);
        if v.next == x {
            return;
        }
        let w = v.next;
        let vw = *self.vert(w);
        let nw = self.node_at(self.pos(w, t), t);
        self.finish(w, nw);
        if nx != nw {
            self.arcs.push(super::Arc { a: nx, b: nw, faces: [v.r, vw.r] });
        }
    }
}
