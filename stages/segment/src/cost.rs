//! The cost of one configuration (paper section 5.1.1), computed without
//! building the pieces: `C = Σ 1/a_i` over the connected components of the
//! layer inside each grid cell, areas in cell units.
//!
//! The layer is given in grid coordinates where cells are the unit squares
//! `[i, i+1) × [j, j+1)`. Every ring is walked once and split where it crosses
//! a grid line into *fragments*, each inside one cell. Inside a cell, the
//! boundary of a component alternates between fragments and stretches of the
//! cell's boundary: leaving the cell at a fragment's exit, the component's
//! boundary follows the cell boundary counter-clockwise (interior on the left)
//! to the next entry. Following these links gives every cut component as a
//! cycle whose area is the shoelace sum over its fragments and boundary
//! stretches. Rings that stay inside one cell are whole polygons (outer
//! rings) or holes, which are given to the component that contains them.
//! Cells crossed by no ring are either empty or wholly covered (a ray test).
//!
//! This is linear in the number of vertices, far cheaper than cutting the
//! layer with a polygon clipper for each of the d·m² configurations. The
//! pieces of the chosen configuration are then cut exactly (`cut.rs`).

use crate::geom::Pt;

/// Components smaller than this (in cell units) are numerical slivers from
/// grid lines through vertices and are not counted.
pub(crate) const SLIVER: f64 = 1e-9;

/// A layer prepared for the cost evaluation at one rotation: coordinates in
/// cell units, before the translation is subtracted.
pub(crate) struct Prepared {
    /// Polygons as rings (outer counter-clockwise first, then clockwise holes).
    pub polys: Vec<Vec<Vec<Pt>>>,
    /// Signed area of every ring, in cell units, `[poly][ring]`.
    pub ring_area: Vec<Vec<f64>>,
    /// Bounding box of all points.
    pub bbox: [Pt; 2],
}

/// The result of one evaluation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cost {
    /// `Σ 1/a_i`.
    pub cost: f64,
    /// The number of components counted.
    pub pieces: usize,
}

struct Frag {
    cell: [i32; 2],
    poly: usize,
    s_in: f64,
    s_out: f64,
    area2: f64,
    pts: std::ops::Range<usize>,
}

/// Perimeter coordinate of a point on the unit cell's boundary, counter-
/// clockwise from the lower-left corner: bottom [0,1), right [1,2), top [2,3),
/// left [3,4).
fn perim(l: Pt) -> f64 {
    if l[1] == 0.0 {
        l[0]
    } else if l[0] == 1.0 {
        1.0 + l[1]
    } else if l[1] == 1.0 {
        3.0 - l[0]
    } else {
        (4.0 - l[1]) % 4.0
    }
}

fn corner(c: i64) -> Pt {
    match c.rem_euclid(4) {
        0 => [0.0, 0.0],
        1 => [1.0, 0.0],
        2 => [1.0, 1.0],
        _ => [0.0, 1.0],
    }
}

fn cross(a: Pt, b: Pt) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

/// The cell corners passed when walking counter-clockwise from `a` to `b`.
fn walk_corners(a: f64, b: f64, mut f: impl FnMut(Pt)) {
    let mut d = b - a;
    if d < 0.0 {
        d += 4.0;
    }
    let mut c = a.floor() as i64 + 1;
    while (c as f64) < a + d {
        f(corner(c));
        c += 1;
    }
}

fn local(p: Pt, c: [i32; 2]) -> Pt {
    [p[0] - c[0] as f64, p[1] - c[1] as f64]
}

/// The point where a ring leaves cell `from` for cell `to`, in the local
/// coordinates of `cell` (one of the two), snapped onto the shared side.
fn snap(x: Pt, from: [i32; 2], to: [i32; 2], cell: [i32; 2]) -> Pt {
    let mut l = local(x, cell);
    let sign = if cell == from { 1 } else { -1 };
    for k in 0..2 {
        let d = (to[k] - from[k]) * sign;
        if d > 0 {
            l[k] = 1.0;
        } else if d < 0 {
            l[k] = 0.0;
        }
        l[k] = l[k].clamp(0.0, 1.0);
    }
    l
}

fn cell_of(p: Pt) -> [i32; 2] {
    [p[0].floor() as i32, p[1].floor() as i32]
}

/// A ring that stays inside one cell: (cell, polygon, ring).
type Closed = ([i32; 2], usize, usize);

/// Evaluates the configuration with translation `t` (cell units).
pub(crate) fn cost(prep: &Prepared, t: Pt) -> Cost {
    let mut w = Walk { frags: Vec::new(), pts: Vec::new(), closed: Vec::new(), params: Vec::with_capacity(8) };
    for (pi, poly) in prep.polys.iter().enumerate() {
        for (ri, ring) in poly.iter().enumerate() {
            w.ring(ring, pi, ri, t);
        }
    }
    assemble(prep, &w.frags, &w.pts, &w.closed, t)
}

/// What walking the rings collects.
struct Walk {
    /// The fragments, each inside one cell.
    frags: Vec<Frag>,
    /// The fragments' points (grid coordinates).
    pts: Vec<Pt>,
    /// The rings inside one cell.
    closed: Vec<Closed>,
    /// Scratch: where the current edge crosses grid lines.
    params: Vec<f64>,
}

/// Where the walk of one ring is.
struct RingWalk {
    /// The cell of the last sub-segment.
    cur: Option<[i32; 2]>,
    /// The first crossing: (edge, sub-segment).
    start: Option<(usize, usize)>,
    /// The fragment being walked.
    frag: Option<Frag>,
}

impl Walk {
    /// Walks one ring once around from its first crossing, splitting it into
    /// fragments, or records it as closed in one cell.
    fn ring(&mut self, ring: &[Pt], pi: usize, ri: usize, t: Pt) {
        let n = ring.len();
        let u = |k: usize| {
            let p = ring[k % n];
            [p[0] - t[0], p[1] - t[1]]
        };
        // Sub-segments of all edges with their cells, lazily: the walk
        // starts at the first crossing and goes once around.
        let mut st = RingWalk { cur: None, start: None, frag: None };
        let mut done = false;
        let mut k = 0usize;
        while !done && k < 2 * n + 1 {
            let a = u(k);
            let b = u(k + 1);
            self.split_at_grid(a, b);
            done = self.edge(&mut st, a, b, k % n, pi);
            if st.start.is_none() && k + 1 >= n {
                // Went once around without a crossing.
                if let Some(c) = st.cur {
                    self.closed.push((c, pi, ri));
                }
                done = true;
            }
            k += 1;
        }
    }

    /// The parameters in `(0, 1)` where the edge `a → b` crosses grid lines,
    /// sorted, into `self.params`.
    fn split_at_grid(&mut self, a: Pt, b: Pt) {
        self.params.clear();
        for ax in 0..2 {
            let (lo, hi) = (a[ax].min(b[ax]), a[ax].max(b[ax]));
            let mut g = lo.floor() + 1.0;
            while g < hi {
                let s = (g - a[ax]) / (b[ax] - a[ax]);
                if s > 0.0 && s < 1.0 {
                    self.params.push(s);
                }
                g += 1.0;
            }
        }
        self.params.sort_by(|x, y| x.total_cmp(y));
    }

    /// Walks edge `e` (`a → b`, of polygon `pi`) sub-segment by sub-segment;
    /// true when the walk is back at its first crossing.
    fn edge(&mut self, st: &mut RingWalk, a: Pt, b: Pt, e: usize, pi: usize) -> bool {
        let m = self.params.len() + 1;
        for sub in 0..m {
            let s0 = if sub == 0 { 0.0 } else { self.params[sub - 1] };
            let s1 = if sub + 1 == m { 1.0 } else { self.params[sub] };
            let lerp = |s: f64| [a[0] + (b[0] - a[0]) * s, a[1] + (b[1] - a[1]) * s];
            let c = cell_of(lerp(0.5 * (s0 + s1)));
            let p0 = lerp(s0);
            if let Some(cc) = st.cur.filter(|&cc| cc != c) {
                if self.crossing(st, p0, [cc, c], (e, sub), pi) {
                    return true;
                }
            }
            st.cur = Some(c);
            // Extend the open fragment to the end of this sub-segment.
            if let Some(f) = st.frag.as_mut() {
                if sub + 1 < m {
                    continue; // the next sub-segment starts with a crossing
                }
                let last = local(self.pts[self.pts.len() - 1], c);
                let q = local(b, c);
                f.area2 += cross(last, q);
                self.pts.push(b);
            }
        }
        false
    }

    /// The ring crosses at `p0` from cell `cells[0]` into `cells[1]`: closes
    /// the open fragment and opens the next one, unless the walk is back at
    /// its first crossing `at` (then true).
    fn crossing(&mut self, st: &mut RingWalk, p0: Pt, cells: [[i32; 2]; 2], at: (usize, usize), pi: usize) -> bool {
        let [cc, c] = cells;
        if let Some(mut f) = st.frag.take() {
            let e = snap(p0, cc, c, cc);
            let last = local(self.pts[self.pts.len() - 1], cc);
            f.area2 += cross(last, e);
            f.s_out = perim(e);
            self.pts.push([e[0] + cc[0] as f64, e[1] + cc[1] as f64]);
            f.pts.end = self.pts.len();
            self.frags.push(f);
        }
        if st.start == Some(at) {
            return true;
        }
        if st.start.is_none() {
            st.start = Some(at);
        }
        let e = snap(p0, cc, c, c);
        let first = self.pts.len();
        self.pts.push([e[0] + c[0] as f64, e[1] + c[1] as f64]);
        st.frag = Some(Frag { cell: c, poly: pi, s_in: perim(e), s_out: 0.0, area2: 0.0, pts: first..first });
        false
    }
}

/// The fragments and how they link into cycles.
struct Links<'a> {
    frags: &'a [Frag],
    pts: &'a [Pt],
    /// The fragments by cell, then by entry.
    order: Vec<usize>,
    /// `next[f]` = the fragment the component's boundary continues with.
    next: Vec<usize>,
}

/// One cut component: (cell, poly, area, fragments).
struct Cycle {
    cell: [i32; 2],
    poly: usize,
    area: f64,
    frags: Vec<usize>,
}

/// Links fragments into cycles, places holes, finds covered cells and sums
/// `1/a` over the components.
fn assemble(prep: &Prepared, frags: &[Frag], pts: &[Pt], closed: &[Closed], t: Pt) -> Cost {
    let l = link(frags, pts);
    let cycles = cycles(&l);
    let (whole, mut areas) = whole_polygons(prep, closed);
    let mut covered = covered_cells(prep, &l, t);
    let cyc_area = place_holes(prep, &l, closed, &cycles, &whole, &mut covered, t);
    areas.extend(cyc_area);
    areas.extend(covered.iter().map(|c| c.1));
    let mut out = Cost { cost: 0.0, pieces: 0 };
    for a in areas {
        if a > SLIVER {
            out.cost += 1.0 / a;
            out.pieces += 1;
        }
    }
    out
}

/// Sorts the fragments by cell and entry and links each one's exit to the
/// next entry counter-clockwise in its cell.
fn link<'a>(frags: &'a [Frag], pts: &'a [Pt]) -> Links<'a> {
    let mut order: Vec<usize> = (0..frags.len()).collect();
    order.sort_by(|&a, &b| {
        let (fa, fb) = (&frags[a], &frags[b]);
        fa.cell.cmp(&fb.cell).then(fa.s_in.total_cmp(&fb.s_in))
    });
    let mut next = vec![usize::MAX; frags.len()];
    let mut i = 0;
    while i < order.len() {
        let c = frags[order[i]].cell;
        let mut j = i;
        while j < order.len() && frags[order[j]].cell == c {
            j += 1;
        }
        let group = &order[i..j];
        for &f in group {
            let so = frags[f].s_out;
            let pos = group.partition_point(|&g| frags[g].s_in < so);
            next[f] = group[if pos == group.len() { 0 } else { pos }];
        }
        i = j;
    }
    Links { frags, pts, order, next }
}

/// The cycles of linked fragments with their areas, by cell and polygon.
fn cycles(l: &Links) -> Vec<Cycle> {
    let (frags, next) = (l.frags, &l.next);
    let mut cycles: Vec<Cycle> = Vec::new();
    let mut seen = vec![false; frags.len()];
    for &f0 in &l.order {
        if seen[f0] {
            continue;
        }
        let mut area2 = 0.0;
        let mut members = Vec::new();
        let mut f = f0;
        while !seen[f] {
            seen[f] = true;
            members.push(f);
            let g = next[f];
            area2 += frags[f].area2;
            // Boundary stretch from f's exit to g's entry.
            let mut prev = pt_at(frags[f].s_out);
            walk_corners(frags[f].s_out, frags[g].s_in, |q| {
                area2 += cross(prev, q);
                prev = q;
            });
            area2 += cross(prev, pt_at(frags[g].s_in));
            f = g;
        }
        cycles.push(Cycle { cell: frags[f0].cell, poly: frags[f0].poly, area: 0.5 * area2, frags: members });
    }
    cycles.sort_by(|a, b| a.cell.cmp(&b.cell).then(a.poly.cmp(&b.poly)));
    cycles
}

/// Which polygons lie inside one cell whole, and their areas.
fn whole_polygons(prep: &Prepared, closed: &[Closed]) -> (Vec<bool>, Vec<f64>) {
    let mut whole = vec![false; prep.polys.len()];
    let mut areas: Vec<f64> = Vec::new();
    for &(_, p, r) in closed {
        if r == 0 {
            whole[p] = true;
            areas.push(prep.ring_area[p].iter().sum());
        }
    }
    (whole, areas)
}

/// The cells crossed by no ring that lie inside the layer, sorted, each
/// with its area (1, less the holes given to it later).
fn covered_cells(prep: &Prepared, l: &Links, t: Pt) -> Vec<([i32; 2], f64)> {
    let (frags, order) = (l.frags, &l.order);
    let cmin = cell_of([prep.bbox[0][0] - t[0], prep.bbox[0][1] - t[1]]);
    let cmax = cell_of([prep.bbox[1][0] - t[0], prep.bbox[1][1] - t[1]]);
    let mut covered: Vec<([i32; 2], f64)> = Vec::new();
    let mut candidates: Vec<[i32; 2]> = Vec::new();
    for cj in cmin[1]..=cmax[1] {
        for ci in cmin[0]..=cmax[0] {
            let c = [ci, cj];
            let has = order.partition_point(|&f| frags[f].cell < c);
            if has >= order.len() || frags[order[has]].cell != c {
                candidates.push(c);
            }
        }
    }
    if !candidates.is_empty() {
        for c in inside_centres(prep, &candidates, t) {
            covered.push((c, 1.0));
        }
        covered.sort_by_key(|a| a.0);
    }
    covered
}

/// Gives every hole that stays inside one cell to the component of its
/// polygon there that contains it (or to the covered cell); returns the
/// cycles' areas with their holes.
fn place_holes(
    prep: &Prepared,
    l: &Links,
    closed: &[Closed],
    cycles: &[Cycle],
    whole: &[bool],
    covered: &mut [([i32; 2], f64)],
    t: Pt,
) -> Vec<f64> {
    let mut cyc_area: Vec<f64> = cycles.iter().map(|c| c.area).collect();
    let mut shapes: Vec<Option<Vec<Pt>>> = vec![None; cycles.len()];
    for &(c, p, r) in closed {
        if r == 0 || whole[p] {
            continue;
        }
        let ha = prep.ring_area[p][r];
        let lo = cycles.partition_point(|y| (y.cell, y.poly) < (c, p));
        let hi = cycles.partition_point(|y| (y.cell, y.poly) <= (c, p));
        if hi == lo {
            if let Ok(k) = covered.binary_search_by(|x| x.0.cmp(&c)) {
                covered[k].1 += ha;
            }
            continue;
        }
        let mut target = lo;
        if hi - lo > 1 {
            let h = prep.polys[p][r][0];
            let h = [h[0] - t[0], h[1] - t[1]];
            // The largest candidate takes the hole unless a smaller one contains it.
            let mut cand: Vec<usize> = (lo..hi).collect();
            cand.sort_by(|&a, &b| cyc_area[a].total_cmp(&cyc_area[b]).then(a.cmp(&b)));
            target = *cand.last().unwrap_or(&lo);
            for &y in &cand[..cand.len() - 1] {
                let shape = shapes[y].get_or_insert_with(|| {
                    let cy = &cycles[y];
                    cycle_shape(l.frags, l.pts, &cy.frags, &l.next, cy.cell)
                });
                if landscaper_geom::point_in_ring(h, shape) {
                    target = y;
                    break;
                }
            }
        }
        cyc_area[target] += ha;
    }
    cyc_area
}

fn pt_at(s: f64) -> Pt {
    let s = s.rem_euclid(4.0);
    if s < 1.0 {
        [s, 0.0]
    } else if s < 2.0 {
        [1.0, s - 1.0]
    } else if s < 3.0 {
        [3.0 - s, 1.0]
    } else {
        [0.0, 4.0 - s]
    }
}

/// The closed boundary of a cycle, in grid coordinates.
fn cycle_shape(frags: &[Frag], pts: &[Pt], members: &[usize], next: &[usize], c: [i32; 2]) -> Vec<Pt> {
    let mut out = Vec::new();
    let off = |q: Pt| [q[0] + c[0] as f64, q[1] + c[1] as f64];
    for &f in members {
        out.extend_from_slice(&pts[frags[f].pts.clone()]);
        walk_corners(frags[f].s_out, frags[next[f]].s_in, |q| out.push(off(q)));
    }
    out
}

/// Where along a cell's top side the covered test probes. A point well inside
/// the cell could lie in a ring that stays inside the cell; such rings cannot
/// run along the top side (an edge on the line `y = j + 1` belongs to the
/// cell above), so just below the top side the cell is all in or all out.
const PROBE: f64 = 0.381_966;

/// Which of the candidate cells (crossed by no ring) lie inside the layer: a
/// ray along each cell row's top line, crossing counts by the even-odd rule
/// (points on the ray count as above it, so the ray runs just inside the row).
fn inside_centres(prep: &Prepared, cells: &[[i32; 2]], t: Pt) -> Vec<[i32; 2]> {
    let mut parity = vec![false; cells.len()];
    let mut rows: Vec<i32> = cells.iter().map(|c| c[1]).collect();
    rows.dedup();
    for poly in &prep.polys {
        for ring in poly {
            let n = ring.len();
            for k in 0..n {
                let a = [ring[k][0] - t[0], ring[k][1] - t[1]];
                let b = [ring[(k + 1) % n][0] - t[0], ring[(k + 1) % n][1] - t[1]];
                let (lo, hi) = (a[1].min(b[1]), a[1].max(b[1]));
                for &j in &rows {
                    let y = j as f64 + 1.0;
                    if y < lo || y > hi || (a[1] >= y) == (b[1] >= y) {
                        continue;
                    }
                    let x = a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                    for (ci, c) in cells.iter().enumerate() {
                        if c[1] == j && x > c[0] as f64 + PROBE {
                            parity[ci] = !parity[ci];
                        }
                    }
                }
            }
        }
    }
    cells.iter().zip(parity).filter(|(_, p)| *p).map(|(c, _)| *c).collect()
}
