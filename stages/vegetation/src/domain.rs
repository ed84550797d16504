//! Where one forest's trees may stand: inside its area, outside the areas it
//! keeps clear of, and how large a crown fits at a point.
//!
//! A raster of cells no larger than two thirds of the smallest printed
//! crown radius says whether a cell's centre is inside the forest and
//! outside every clear area; cells a boundary passes through are left out,
//! so every candidate in an open cell is at least a cell from the
//! boundary. The room for a crown is the distance to the nearest boundary
//! segment or clear line (less its half width), from segment grids.

use geo_types::{LineString, MultiPolygon};
use landscaper_geom::{Seg, SegGrid};
use landscaper_model::vegetation::ClearLine;

/// The most cells of a forest's raster along one side.
const MAX_CELLS: usize = 4096;

/// One forest's domain.
pub(crate) struct Domain {
    /// The south-west corner of the raster (mm).
    pub origin: [f64; 2],
    /// Cell size (mm).
    pub cell: f64,
    /// Columns and rows.
    pub size: [usize; 2],
    /// Whether each cell (row-major from the south) is open.
    open: Vec<bool>,
    /// The forest's and the clear areas' boundaries.
    edges: Option<SegGrid>,
    /// The clear lines' segments, each one's half width, and the widest.
    lines: Option<(SegGrid, Vec<f64>, f64)>,
    /// The open area (mm²).
    pub area_mm2: f64,
}

impl Domain {
    /// The domain of `area` less `clear_areas` and `lines`, with cells of at
    /// most `cell` (mm); crowns are at most `reach` (mm) in radius.
    pub fn new(
        area: &MultiPolygon<f64>,
        clear_areas: &MultiPolygon<f64>,
        lines: &[ClearLine],
        cell: f64,
        reach: f64,
    ) -> Domain {
        let rings: Vec<&LineString<f64>> =
            area.0.iter().flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors())).collect();
        let (lo, hi) = landscaper_geom::bounds(rings.iter().flat_map(|r| r.coords().map(|c| [c.x, c.y])));
        let ext = (hi[0] - lo[0]).max(hi[1] - lo[1]);
        let cell = cell.max(ext / MAX_CELLS as f64).max(1e-6);
        let size = [((hi[0] - lo[0]) / cell) as usize + 1, ((hi[1] - lo[1]) / cell) as usize + 1];
        let mut d = Domain {
            origin: lo,
            cell,
            size,
            open: vec![false; size[0] * size[1]],
            edges: None,
            lines: None,
            area_mm2: 0.0,
        };
        d.fill(&rings, true);
        let near = |b: [[f64; 2]; 2]| {
            b[1][0] >= lo[0] - reach && b[0][0] <= hi[0] + reach && b[1][1] >= lo[1] - reach && b[0][1] <= hi[1] + reach
        };
        let mut segs = ring_segments(&rings);
        for p in &clear_areas.0 {
            let rs: Vec<&LineString<f64>> = std::iter::once(p.exterior()).chain(p.interiors()).collect();
            let s = ring_segments(&rs);
            if s.iter().any(|s| near(landscaper_geom::bbox(s))) {
                d.fill(&rs, false);
                segs.extend(s.into_iter().filter(|s| near(landscaper_geom::bbox(s))));
            }
        }
        for s in &segs {
            d.close_along(s);
        }
        let mut line_segs = Vec::new();
        let mut half = Vec::new();
        for l in lines {
            for w in l.points.windows(2) {
                let s = [w[0], w[1]];
                if near(landscaper_geom::bbox(&s)) {
                    line_segs.push(s);
                    half.push(l.half_width_mm);
                }
            }
        }
        d.area_mm2 = d.open.iter().filter(|o| **o).count() as f64 * cell * cell;
        d.edges = (!segs.is_empty()).then(|| SegGrid::new(segs));
        let widest = half.iter().fold(0.0f64, |m, h| m.max(*h));
        d.lines = (!line_segs.is_empty()).then(|| (SegGrid::new(line_segs), half, widest));
        d
    }

    /// Whether `p` lies in an open cell.
    pub fn is_open(&self, p: [f64; 2]) -> bool {
        let (i, j) = ((p[0] - self.origin[0]) / self.cell, (p[1] - self.origin[1]) / self.cell);
        i >= 0.0
            && j >= 0.0
            && (i as usize) < self.size[0]
            && (j as usize) < self.size[1]
            && self.open[j as usize * self.size[0] + i as usize]
    }

    /// The largest crown radius (mm, at most `reach`) that fits at `p`.
    pub fn room(&self, p: [f64; 2], reach: f64, scratch: &mut Vec<u32>) -> f64 {
        let mut r = reach;
        if let Some(g) = &self.edges {
            if let Some(d) = g.distance_within(p, r, scratch) {
                r = r.min(d);
            }
        }
        if let Some((g, half, max_half)) = &self.lines {
            g.query([[p[0] - r - max_half, p[1] - r - max_half], [p[0] + r + max_half, p[1] + r + max_half]], scratch);
            for &i in scratch.iter() {
                let d = landscaper_geom::point_segment_distance(p, &g.segs[i as usize]) - half[i as usize];
                r = r.min(d.max(0.0));
            }
        }
        r
    }

    /// Sets the cells whose centres lie inside `rings` (even-odd) to `value`.
    fn fill(&mut self, rings: &[&LineString<f64>], value: bool) {
        let [nx, ny] = self.size;
        let mut rows: Vec<Vec<f64>> = vec![Vec::new(); ny];
        for r in rings {
            for l in r.lines() {
                let (a, b) = ([l.start.x, l.start.y], [l.end.x, l.end.y]);
                let (y0, y1) = (a[1].min(b[1]), a[1].max(b[1]));
                let j0 = ((y0 - self.origin[1]) / self.cell - 0.5).ceil().max(0.0) as usize;
                let j1 = (((y1 - self.origin[1]) / self.cell - 0.5).ceil().max(0.0) as usize).min(ny);
                for (j, row) in rows.iter_mut().enumerate().take(j1).skip(j0) {
                    let y = self.origin[1] + (j as f64 + 0.5) * self.cell;
                    if (a[1] > y) != (b[1] > y) {
                        row.push(a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
                    }
                }
            }
        }
        for (j, xs) in rows.iter_mut().enumerate() {
            xs.sort_by(f64::total_cmp);
            for pair in xs.chunks_exact(2) {
                let i0 = ((pair[0] - self.origin[0]) / self.cell - 0.5).ceil().max(0.0) as usize;
                let i1 = (((pair[1] - self.origin[0]) / self.cell - 0.5).ceil().max(0.0) as usize).min(nx);
                for i in i0..i1.max(i0) {
                    self.open[j * nx + i] = value;
                }
            }
        }
    }

    /// Closes every cell the segment may pass through.
    fn close_along(&mut self, s: &Seg) {
        let len = ((s[1][0] - s[0][0]).powi(2) + (s[1][1] - s[0][1]).powi(2)).sqrt();
        let n = (len / self.cell).ceil().max(1.0) as usize;
        let [nx, ny] = self.size;
        for k in 0..n {
            let (t0, t1) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
            let at = |t: f64, a: usize| s[0][a] + t * (s[1][a] - s[0][a]);
            let (x0, x1) = (at(t0, 0).min(at(t1, 0)), at(t0, 0).max(at(t1, 0)));
            let (y0, y1) = (at(t0, 1).min(at(t1, 1)), at(t0, 1).max(at(t1, 1)));
            let ci = |v: f64, o: f64, n: usize| (((v - o) / self.cell).floor().max(0.0) as usize).min(n - 1);
            for j in ci(y0, self.origin[1], ny)..=ci(y1, self.origin[1], ny) {
                for i in ci(x0, self.origin[0], nx)..=ci(x1, self.origin[0], nx) {
                    self.open[j * nx + i] = false;
                }
            }
        }
    }
}

/// Every edge of `rings`.
fn ring_segments(rings: &[&LineString<f64>]) -> Vec<Seg> {
    rings.iter().flat_map(|r| r.lines().map(|l| [[l.start.x, l.start.y], [l.end.x, l.end.y]])).collect()
}
