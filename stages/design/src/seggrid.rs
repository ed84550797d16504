//! A uniform grid over 2D segments, for "which segments are near here" queries.

/// A 2D segment `[from, to]` in model mm.
pub type Seg = [[f64; 2]; 2];

/// Segments binned into the grid cells their bounding boxes overlap.
#[derive(Debug)]
pub struct SegGrid {
    /// The indexed segments.
    pub segs: Vec<Seg>,
    origin: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
    /// `start[c]..start[c + 1]` indexes `items` for cell `c`.
    start: Vec<usize>,
    items: Vec<u32>,
}

impl SegGrid {
    /// Indexes `segs` with about one segment per cell.
    pub fn new(segs: Vec<Seg>) -> SegGrid {
        let (lo, hi) = crate::footprint::bounds(segs.iter().flat_map(|s| s.iter().map(|p| [p[0], p[1]])));
        let ext = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
        let cells_per_side = ((segs.len() as f64).sqrt().ceil() as usize).clamp(1, 1024);
        let cell = ext / cells_per_side as f64 * 1.000_001;
        let nx = (((hi[0] - lo[0]) / cell) as usize + 1).min(1024);
        let ny = (((hi[1] - lo[1]) / cell) as usize + 1).min(1024);
        let mut g = SegGrid { segs, origin: lo, cell, nx, ny, start: Vec::new(), items: Vec::new() };
        let (start, items) = bucket(nx * ny, g.segs.len(), |i, f| g.cells(bbox(&g.segs[i]), f));
        (g.start, g.items) = (start, items);
        g
    }

    fn cells(&self, b: [[f64; 2]; 2], mut f: impl FnMut(usize)) {
        let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n - 1);
        let i0 = clamp((b[0][0] - self.origin[0]) / self.cell, self.nx);
        let i1 = clamp((b[1][0] - self.origin[0]) / self.cell, self.nx);
        let j0 = clamp((b[0][1] - self.origin[1]) / self.cell, self.ny);
        let j1 = clamp((b[1][1] - self.origin[1]) / self.cell, self.ny);
        for j in j0..=j1 {
            for i in i0..=i1 {
                f(j * self.nx + i);
            }
        }
    }

    /// Collects into `out` (sorted, without repeats) every segment binned in a
    /// cell that the box `[min, max]` overlaps: a superset of the segments
    /// whose bounding box overlaps it.
    pub fn query(&self, b: [[f64; 2]; 2], out: &mut Vec<u32>) {
        out.clear();
        if b[1][0] < self.origin[0] || b[1][1] < self.origin[1] {
            return;
        }
        self.cells(b, |c| out.extend_from_slice(&self.items[self.start[c]..self.start[c + 1]]));
        out.sort_unstable();
        out.dedup();
    }

    /// The distance from `p` to the nearest segment within `r` of it, if any.
    pub fn distance_within(&self, p: [f64; 2], r: f64, scratch: &mut Vec<u32>) -> Option<f64> {
        self.query([[p[0] - r, p[1] - r], [p[0] + r, p[1] + r]], scratch);
        scratch.iter().map(|&i| point_segment_distance(p, &self.segs[i as usize])).filter(|&d| d <= r).reduce(f64::min)
    }
}

/// A counting sort of `n` items into `ncells` cells: `cells_of(i, f)` calls
/// `f` with every cell item `i` covers. Returns `start` (item ranges per cell,
/// `ncells + 1` long) and the items, each cell's in increasing order.
pub(crate) fn bucket(
    ncells: usize,
    n: usize,
    cells_of: impl Fn(usize, &mut dyn FnMut(usize)),
) -> (Vec<usize>, Vec<u32>) {
    let mut counts = vec![0usize; ncells];
    for i in 0..n {
        cells_of(i, &mut |c| counts[c] += 1);
    }
    let mut start = vec![0; ncells + 1];
    let mut acc = 0;
    for (c, k) in counts.iter().enumerate() {
        start[c] = acc;
        acc += k;
    }
    start[ncells] = acc;
    let mut fill = start.clone();
    let mut items = vec![0u32; acc];
    for i in 0..n {
        cells_of(i, &mut |c| {
            items[fill[c]] = i as u32;
            fill[c] += 1;
        });
    }
    (start, items)
}

/// The bounding box `[min, max]` of a segment.
pub fn bbox(s: &Seg) -> [[f64; 2]; 2] {
    [[s[0][0].min(s[1][0]), s[0][1].min(s[1][1])], [s[0][0].max(s[1][0]), s[0][1].max(s[1][1])]]
}

/// The Euclidean distance from `p` to the segment `s`.
pub fn point_segment_distance(p: [f64; 2], s: &Seg) -> f64 {
    let d = [s[1][0] - s[0][0], s[1][1] - s[0][1]];
    let w = [p[0] - s[0][0], p[1] - s[0][1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 > 0.0 { ((w[0] * d[0] + w[1] * d[1]) / l2).clamp(0.0, 1.0) } else { 0.0 };
    let q = [w[0] - t * d[0], w[1] - t * d[1]];
    (q[0] * q[0] + q[1] * q[1]).sqrt()
}
