//! Segments in the plane: their boxes, and a uniform grid over them for
//! "which segments are near here" queries.

use crate::distance::point_segment_distance;

/// A 2D segment `[from, to]` in model mm.
pub type Seg = [[f64; 2]; 2];

/// Items binned into the cells of a uniform grid that their bounding boxes
/// overlap: the index under [`SegGrid`] and the terrain's triangle index.
#[derive(Debug, Clone)]
pub struct BoxGrid {
    origin: [f64; 2],
    cell: f64,
    nx: usize,
    ny: usize,
    /// `start[c]..start[c + 1]` indexes `items` for cell `c`.
    start: Vec<usize>,
    items: Vec<u32>,
}

impl BoxGrid {
    /// A grid of `nx × ny` cells of side `cell` from `origin`, with the `n`
    /// items whose boxes `bbox_of` gives binned into it.
    pub fn new(
        origin: [f64; 2],
        cell: f64,
        [nx, ny]: [usize; 2],
        n: usize,
        bbox_of: impl Fn(usize) -> [[f64; 2]; 2],
    ) -> BoxGrid {
        let mut g = BoxGrid { origin, cell, nx, ny, start: Vec::new(), items: Vec::new() };
        let (start, items) = bucket(nx * ny, n, |i, f| g.cells(bbox_of(i), f));
        (g.start, g.items) = (start, items);
        g
    }

    /// The cell side.
    pub fn cell(&self) -> f64 {
        self.cell
    }

    /// The number of cells along x and along y.
    pub fn size(&self) -> [usize; 2] {
        [self.nx, self.ny]
    }

    /// The cells `[i0, i1, j0, j1]` (inclusive) the box `[min, max]` overlaps,
    /// clamped to the grid.
    pub fn range(&self, b: [[f64; 2]; 2]) -> [usize; 4] {
        let clamp = |v: f64, n: usize| (v.max(0.0) as usize).min(n - 1);
        [
            clamp((b[0][0] - self.origin[0]) / self.cell, self.nx),
            clamp((b[1][0] - self.origin[0]) / self.cell, self.nx),
            clamp((b[0][1] - self.origin[1]) / self.cell, self.ny),
            clamp((b[1][1] - self.origin[1]) / self.cell, self.ny),
        ]
    }

    /// Calls `f` with every cell (`j * nx + i`) the box `[min, max]` overlaps.
    pub fn cells(&self, b: [[f64; 2]; 2], mut f: impl FnMut(usize)) {
        let [i0, i1, j0, j1] = self.range(b);
        for j in j0..=j1 {
            for i in i0..=i1 {
                f(j * self.nx + i);
            }
        }
    }

    /// The items binned in cell `c`, in increasing order.
    pub fn items(&self, c: usize) -> &[u32] {
        &self.items[self.start[c]..self.start[c + 1]]
    }

    /// Whether the box `[min, max]` lies below or left of the grid's origin.
    fn before(&self, b: [[f64; 2]; 2]) -> bool {
        b[1][0] < self.origin[0] || b[1][1] < self.origin[1]
    }
}

/// Segments binned into the grid cells their bounding boxes overlap.
#[derive(Debug)]
pub struct SegGrid {
    /// The indexed segments.
    pub segs: Vec<Seg>,
    grid: BoxGrid,
}

impl SegGrid {
    /// Indexes `segs` with about one segment per cell.
    pub fn new(segs: Vec<Seg>) -> SegGrid {
        let (lo, hi) = bounds(segs.iter().flat_map(|s| s.iter().map(|p| [p[0], p[1]])));
        let ext = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
        let cells_per_side = ((segs.len() as f64).sqrt().ceil() as usize).clamp(1, 1024);
        let cell = ext / cells_per_side as f64 * 1.000_001;
        let nx = (((hi[0] - lo[0]) / cell) as usize + 1).min(1024);
        let ny = (((hi[1] - lo[1]) / cell) as usize + 1).min(1024);
        let grid = BoxGrid::new(lo, cell, [nx, ny], segs.len(), |i| bbox(&segs[i]));
        SegGrid { segs, grid }
    }

    /// Collects into `out` (sorted, without repeats) every segment binned in a
    /// cell that the box `[min, max]` overlaps: a superset of the segments
    /// whose bounding box overlaps it.
    pub fn query(&self, b: [[f64; 2]; 2], out: &mut Vec<u32>) {
        out.clear();
        if self.grid.before(b) {
            return;
        }
        self.grid.cells(b, |c| out.extend_from_slice(self.grid.items(c)));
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
fn bucket(ncells: usize, n: usize, cells_of: impl Fn(usize, &mut dyn FnMut(usize))) -> (Vec<usize>, Vec<u32>) {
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

/// The axis-aligned bounding box `[min, max]` of points; `None` if there
/// are none.
///
/// ```
/// assert_eq!(landscaper_geom::points_bbox([[1.0, 5.0], [3.0, 2.0]]), Some([[1.0, 2.0], [3.0, 5.0]]));
/// assert_eq!(landscaper_geom::points_bbox([]), None);
/// ```
pub fn points_bbox(points: impl IntoIterator<Item = [f64; 2]>) -> Option<[[f64; 2]; 2]> {
    let mut b = [[f64::INFINITY; 2], [f64::NEG_INFINITY; 2]];
    let mut any = false;
    for p in points {
        any = true;
        for k in 0..2 {
            b[0][k] = b[0][k].min(p[k]);
            b[1][k] = b[1][k].max(p[k]);
        }
    }
    any.then_some(b)
}

/// The 2D bounding box `(lo, hi)` of some points; `([0, 0], [1, 1])` when
/// there are none, so callers can always build a grid over it.
pub fn bounds(points: impl IntoIterator<Item = [f64; 2]>) -> ([f64; 2], [f64; 2]) {
    points_bbox(points).map_or(([0.0; 2], [1.0; 2]), |b| (b[0], b[1]))
}
