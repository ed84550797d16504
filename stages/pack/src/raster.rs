//! The occupancy raster the placement searches.
//!
//! A piece at one rotation becomes a [`Shape`]: every cell that its footprint
//! *dilated by half the spacing* touches, found exactly (the footprint's
//! interior by scanlines through the cell centres, its boundary by the cells
//! each edge's capsule — the edge swept by a disk — touches). So two pieces
//! whose shapes share no cell are at least the spacing apart; each loses at
//! most one cell to the raster. A [`Grid`] is one plate's occupancy: one bit a
//! cell, a row of words per cell row.

use geo_types::MultiPolygon;

/// A piece's cells at one rotation: per cell row (from y = 0 up), the
/// half-open column runs `[a, b)` it occupies.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Shape {
    /// Runs per row.
    pub rows: Vec<Vec<(u32, u32)>>,
    /// Width in cells (columns `0..w` hold all runs).
    pub w: u32,
    /// Number of cells.
    pub cells: u64,
}

impl Shape {
    /// Height in cells.
    pub fn h(&self) -> u32 {
        self.rows.len() as u32
    }
}

/// Rasterizes `mp` dilated by `r` into cells of size `c` whose corner is the
/// origin; `mp` lies in `[r, ∞)²` so the dilation lies in the first quadrant.
/// `size` is the extent (mm) the dilation fits in.
pub(crate) fn rasterize(mp: &MultiPolygon<f64>, r: f64, c: f64, size: [f64; 2]) -> Shape {
    let w = ((size[0] / c).floor() as usize + 1).max(1);
    let h = ((size[1] / c).floor() as usize + 1).max(1);
    let words = w.div_ceil(64);
    let mut bits = vec![0u64; words * h];
    let mut mark = |row: isize, x0: f64, x1: f64| {
        if row < 0 || row as usize >= h || x1 < x0 {
            return;
        }
        let a = ((x0 / c).floor().max(0.0) as usize).min(w - 1);
        let b = ((x1 / c).floor().max(0.0) as usize).min(w - 1);
        set_range(&mut bits[row as usize * words..(row as usize + 1) * words], a, b + 1);
    };
    let rings: Vec<&[geo_types::Coord<f64>]> =
        mp.0.iter().flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors())).map(|l| l.0.as_slice()).collect();
    // Interior: cells whose centre is inside (even-odd over all rings); each
    // edge adds its crossings to the rows whose centre line it crosses.
    let mut xs: Vec<Vec<f64>> = vec![Vec::new(); h];
    for ring in &rings {
        for e in ring.windows(2) {
            let (p, q) = (e[0], e[1]);
            if p.y == q.y {
                continue;
            }
            let (lo, hi) = (p.y.min(q.y), p.y.max(q.y));
            // Rows whose centre y satisfies lo ≤ y < hi (the half-open crossing rule).
            let j0 = ((lo / c - 0.5).ceil().max(0.0)) as usize;
            let mut j = j0;
            while j < h {
                let y = (j as f64 + 0.5) * c;
                if y >= hi {
                    break;
                }
                if y >= lo {
                    xs[j].push(p.x + (y - p.y) / (q.y - p.y) * (q.x - p.x));
                }
                j += 1;
            }
        }
    }
    for (j, row) in xs.iter_mut().enumerate() {
        row.sort_by(f64::total_cmp);
        for pair in row.chunks_exact(2) {
            let k0 = (pair[0] / c - 0.5).ceil();
            let k1 = (pair[1] / c - 0.5).floor();
            if k1 >= k0 {
                mark(j as isize, k0 * c, k1 * c);
            }
        }
    }
    // Boundary: the cells each edge's capsule touches.
    for ring in &rings {
        for e in ring.windows(2) {
            let cap = Capsule::new([e[0].x, e[0].y], [e[1].x, e[1].y], r);
            let (ylo, yhi) = (e[0].y.min(e[1].y) - r, e[0].y.max(e[1].y) + r);
            let (j0, j1) = ((ylo / c).floor() as isize, (yhi / c).floor() as isize);
            for j in j0.max(0)..=j1.min(h as isize - 1) {
                if let Some((x0, x1)) = cap.span(j as f64 * c, (j + 1) as f64 * c) {
                    mark(j, x0, x1);
                }
            }
        }
    }
    let mut rows = Vec::with_capacity(h);
    let mut cells = 0u64;
    for j in 0..h {
        let runs = runs(&bits[j * words..(j + 1) * words], w);
        cells += runs.iter().map(|&(a, b)| (b - a) as u64).sum::<u64>();
        rows.push(runs);
    }
    while rows.last().is_some_and(|r| r.is_empty()) {
        rows.pop();
    }
    Shape { rows, w: w as u32, cells }
}

/// The capsule of a segment: the points within `r` of it.
struct Capsule {
    ends: [[f64; 2]; 2],
    r: f64,
    /// The segment swept sideways by ±r (absent for a point).
    quad: Option<[[f64; 2]; 4]>,
}

impl Capsule {
    fn new(p: [f64; 2], q: [f64; 2], r: f64) -> Capsule {
        let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
        let len = dx.hypot(dy);
        let quad = (len > 0.0).then(|| {
            let n = [-dy / len * r, dx / len * r];
            [
                [p[0] + n[0], p[1] + n[1]],
                [q[0] + n[0], q[1] + n[1]],
                [q[0] - n[0], q[1] - n[1]],
                [p[0] - n[0], p[1] - n[1]],
            ]
        });
        Capsule { ends: [p, q], r, quad }
    }

    /// The x-range of the capsule within the strip `y0 ≤ y ≤ y1`, if they meet.
    fn span(&self, y0: f64, y1: f64) -> Option<(f64, f64)> {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        let r = self.r;
        for e in self.ends {
            let d = if e[1] < y0 {
                y0 - e[1]
            } else if e[1] > y1 {
                e[1] - y1
            } else {
                0.0
            };
            if d <= r {
                let h = (r * r - d * d).max(0.0).sqrt();
                lo = lo.min(e[0] - h);
                hi = hi.max(e[0] + h);
            }
        }
        if let Some(quad) = &self.quad {
            for k in 0..4 {
                let (a, b) = (quad[k], quad[(k + 1) % 4]);
                if a[1] >= y0 && a[1] <= y1 {
                    lo = lo.min(a[0]);
                    hi = hi.max(a[0]);
                }
                for y in [y0, y1] {
                    if (a[1] - y) * (b[1] - y) < 0.0 {
                        let x = a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                        lo = lo.min(x);
                        hi = hi.max(x);
                    }
                }
            }
        }
        (lo <= hi).then_some((lo, hi))
    }
}

/// Sets bits `[a, b)` of a row.
fn set_range(row: &mut [u64], a: usize, b: usize) {
    let mut i = a;
    while i < b {
        let (w, bit) = (i / 64, i % 64);
        let n = (64 - bit).min(b - i);
        let mask = if n == 64 { u64::MAX } else { ((1u64 << n) - 1) << bit };
        row[w] |= mask;
        i += n;
    }
}

/// The runs of set bits among the first `w` bits of a row.
fn runs(row: &[u64], w: usize) -> Vec<(u32, u32)> {
    let mut out = Vec::new();
    let mut start = None;
    for i in 0..w {
        let set = row[i / 64] >> (i % 64) & 1 == 1;
        match (set, start) {
            (true, None) => start = Some(i),
            (false, Some(s)) => {
                out.push((s as u32, i as u32));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s as u32, w as u32));
    }
    out
}

/// One plate's occupancy.
#[derive(Clone, Debug)]
pub(crate) struct Grid {
    /// Columns.
    pub nx: u32,
    /// Rows.
    pub ny: u32,
    words: usize,
    bits: Vec<u64>,
    /// Cells not occupied.
    pub free: u64,
    /// Per row, its longest run of free cells.
    longest: Vec<u32>,
}

impl Grid {
    /// An empty grid of `nx × ny` cells.
    pub fn new(nx: u32, ny: u32) -> Grid {
        let words = (nx as usize).div_ceil(64);
        Grid {
            nx,
            ny,
            words,
            bits: vec![0; words * ny as usize],
            free: nx as u64 * ny as u64,
            longest: vec![nx; ny as usize],
        }
    }

    /// Marks cell `(i, j)` occupied; call [`Grid::refresh`] after the last.
    pub fn set(&mut self, i: u32, j: u32) {
        self.mark(i, j);
    }

    /// Updates the per-row figures after [`Grid::set`].
    pub fn refresh(&mut self) {
        for j in 0..self.ny {
            self.longest[j as usize] = self.longest_free(j);
        }
    }

    fn mark(&mut self, i: u32, j: u32) {
        let (w, b) = (j as usize * self.words + i as usize / 64, i % 64);
        if self.bits[w] >> b & 1 == 0 {
            self.bits[w] |= 1 << b;
            self.free -= 1;
        }
    }

    fn row(&self, j: u32) -> &[u64] {
        &self.bits[j as usize * self.words..(j as usize + 1) * self.words]
    }

    /// The last occupied column in `[a, b)` of row `j`.
    fn last_set(&self, j: u32, a: u32, b: u32) -> Option<u32> {
        let row = self.row(j);
        let b = b.min(self.nx);
        if a >= b {
            return None;
        }
        let (wa, wb) = (a as usize / 64, (b as usize - 1) / 64);
        for w in (wa..=wb).rev() {
            let mut m = row[w];
            if w == wb {
                let top = (b as usize - 1) % 64;
                if top < 63 {
                    m &= (1u64 << (top + 1)) - 1;
                }
            }
            if w == wa {
                m &= u64::MAX << (a as usize % 64);
            }
            if m != 0 {
                return Some((w * 64 + 63 - m.leading_zeros() as usize) as u32);
            }
        }
        None
    }

    /// The first free column at or after `a` in row `j` (`nx` if none).
    fn next_free(&self, j: u32, a: u32) -> u32 {
        let row = self.row(j);
        let mut w = a as usize / 64;
        if w >= self.words {
            return self.nx;
        }
        let mut m = !row[w] & (u64::MAX << (a as usize % 64));
        loop {
            if m != 0 {
                return ((w * 64) as u32 + m.trailing_zeros()).min(self.nx);
            }
            w += 1;
            if w >= self.words {
                return self.nx;
            }
            m = !row[w];
        }
    }

    /// The longest run of free cells in row `j`.
    fn longest_free(&self, j: u32) -> u32 {
        let (mut best, mut run) = (0, 0);
        let row = self.row(j);
        for i in 0..self.nx as usize {
            if row[i / 64] >> (i % 64) & 1 == 0 {
                run += 1;
                best = best.max(run);
            } else {
                run = 0;
            }
        }
        best
    }

    /// Whether `s` at offset `(dx, dy)` is free, checking row `first` first;
    /// if not, the conflicting row and the least `dx' > dx` that this
    /// conflict does not rule out (past the occupied run it hit).
    pub fn test(&self, s: &Shape, dx: u32, dy: u32, first: usize) -> Result<(), (usize, u32)> {
        let h = s.rows.len();
        for i in (first..h).chain(0..first.min(h)) {
            let runs = &s.rows[i];
            let j = dy + i as u32;
            if j >= self.ny {
                if runs.is_empty() {
                    continue;
                }
                return Err((i, u32::MAX));
            }
            for &(a, b) in runs {
                if let Some(p) = self.last_set(j, dx + a, dx + b) {
                    return Err((i, self.next_free(j, p) - a));
                }
            }
        }
        Ok(())
    }

    /// The first free offset in scan order (rows `dy` up from 0, then
    /// columns), `dx ≤ dx_max`, `dy ≤ dy_max`, for which `accept` holds.
    pub fn search(
        &self,
        s: &Shape,
        dx_max: u32,
        dy_max: u32,
        mut accept: impl FnMut(u32, u32) -> bool,
    ) -> Option<(u32, u32)> {
        if s.cells > self.free {
            return None;
        }
        let need: Vec<u32> = s.rows.iter().map(|r| r.iter().map(|&(a, b)| b - a).max().unwrap_or(0)).collect();
        let mut first = 0;
        for dy in 0..=dy_max {
            // Every row must have a free run as long as the shape's longest run there.
            let blocked = need.iter().enumerate().any(|(i, &n)| {
                let j = dy + i as u32;
                n > 0 && (j >= self.ny || self.longest[j as usize] < n)
            });
            if blocked {
                continue;
            }
            let mut dx = 0;
            while dx <= dx_max {
                match self.test(s, dx, dy, first) {
                    Ok(()) if accept(dx, dy) => return Some((dx, dy)),
                    Ok(()) => dx += 1,
                    Err((i, next)) => {
                        first = i;
                        dx = next;
                    }
                }
            }
        }
        None
    }

    /// Marks `s` at offset `(dx, dy)` occupied (cells outside the grid dropped).
    pub fn put(&mut self, s: &Shape, dx: u32, dy: u32) {
        for (i, runs) in s.rows.iter().enumerate() {
            let j = dy + i as u32;
            if j >= self.ny {
                break;
            }
            for &(a, b) in runs {
                for x in (dx + a)..(dx + b).min(self.nx) {
                    self.mark(x, j);
                }
            }
            self.longest[j as usize] = self.longest_free(j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo_types::{polygon, MultiPolygon};

    #[test]
    fn square_with_dilation() {
        // A 2 × 2 mm square at (1, 1) dilated by 1 mm: [0, 4]² touches cells 0..=4 of 1 mm.
        let sq = MultiPolygon(vec![polygon![(x: 1.0, y: 1.0), (x: 3.0, y: 1.0), (x: 3.0, y: 3.0), (x: 1.0, y: 3.0)]]);
        let s = rasterize(&sq, 1.0, 1.0, [4.0, 4.0]);
        assert_eq!(s.h(), 5);
        assert_eq!(s.rows[2], vec![(0, 5)]);
        // The corner cells (0, 0) are at distance √2 − … from the corner (1, 1)? The cell [0,1]² touches it.
        assert_eq!(s.rows[0], vec![(0, 5)]);
        let s0 = rasterize(&sq, 0.0, 0.5, [4.0, 4.0]);
        // Cells [2, 6] in 0.5 mm touch [1, 3] (closed).
        assert_eq!(s0.rows[2], vec![(2, 7)]);
        assert_eq!(s0.rows[4], vec![(2, 7)]);
    }

    #[test]
    fn grid_search_jumps() {
        let mut g = Grid::new(100, 10);
        let s = Shape { rows: vec![vec![(0, 10)]; 2], w: 10, cells: 20 };
        g.put(&s, 0, 0);
        assert_eq!(g.search(&s, 90, 8, |_, _| true), Some((10, 0)));
        g.put(&s, 10, 0);
        assert_eq!(g.test(&s, 5, 0, 0), Err((0, 20)));
        assert_eq!(g.free, 1000 - 40);
    }
}
