//! The terrain surface as a [`Surface`]: a TIN with a uniform-grid index over
//! its triangles, barycentric interpolation, and its edges as breaklines.

use landscaper_triangulate::Mesh;

use crate::kernel::solid::Surface;
use landscaper_geom::{BoxGrid, Seg};

/// A triangulated irregular network (the triangulate stage's [`Mesh`]) with a
/// spatial index. Heights are interpolated linearly inside each triangle;
/// outside the mesh the height of the nearest point of the nearest triangle
/// is used (meant for points slightly outside, e.g. after rounding).
#[derive(Debug, Clone)]
pub struct TinSurface {
    vertices: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    grid: BoxGrid,
}

impl TinSurface {
    /// Indexes the triangles of `mesh` (about two triangles per grid cell).
    pub fn new(mesh: &Mesh) -> TinSurface {
        let vertices = mesh.vertices.clone();
        let triangles: Vec<[u32; 3]> = mesh.triangles.clone();
        let (lo, hi) = landscaper_geom::bounds(triangles.iter().flatten().map(|&v| {
            let p = vertices[v as usize];
            [p[0], p[1]]
        }));
        let area = ((hi[0] - lo[0]) * (hi[1] - lo[1])).max(1e-12);
        let cell = (2.0 * area / triangles.len().max(1) as f64).sqrt().max((hi[0] - lo[0]).max(hi[1] - lo[1]) / 4096.0);
        let nx = ((hi[0] - lo[0]) / cell) as usize + 1;
        let ny = ((hi[1] - lo[1]) / cell) as usize + 1;
        let grid = BoxGrid::new(lo, cell, [nx, ny], triangles.len(), |t| tri_bbox(&vertices, triangles[t]));
        TinSurface { vertices, triangles, grid }
    }

    fn cell_items(&self, c: usize) -> &[u32] {
        self.grid.items(c)
    }

    /// Barycentric coordinates of `(x, y)` in triangle `t` (None if degenerate).
    fn bary(&self, t: usize, x: f64, y: f64) -> Option<[f64; 3]> {
        let [a, b, c] = self.triangles[t].map(|v| self.vertices[v as usize]);
        let det = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        if det == 0.0 {
            return None;
        }
        let l1 = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / det;
        let l2 = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / det;
        Some([1.0 - l1 - l2, l1, l2])
    }

    fn interpolate(&self, t: usize, l: [f64; 3]) -> f64 {
        let z = self.triangles[t].map(|v| self.vertices[v as usize][2]);
        l[0] * z[0] + l[1] * z[1] + l[2] * z[2]
    }

    /// The height at the point of triangle `t` nearest to `(x, y)`, and its distance.
    fn nearest_on(&self, t: usize, x: f64, y: f64) -> Option<(f64, f64)> {
        let l = self.bary(t, x, y)?;
        if l.iter().all(|&v| v >= 0.0) {
            return Some((0.0, self.interpolate(t, l)));
        }
        let p = self.triangles[t].map(|v| self.vertices[v as usize]);
        let mut best: Option<(f64, f64)> = None;
        for k in 0..3 {
            let (a, b) = (p[k], p[(k + 1) % 3]);
            let d = [b[0] - a[0], b[1] - a[1]];
            let l2 = d[0] * d[0] + d[1] * d[1];
            let s = if l2 > 0.0 { (((x - a[0]) * d[0] + (y - a[1]) * d[1]) / l2).clamp(0.0, 1.0) } else { 0.0 };
            let q = [a[0] + s * d[0], a[1] + s * d[1]];
            let dist = ((x - q[0]).powi(2) + (y - q[1]).powi(2)).sqrt();
            let z = a[2] + s * (b[2] - a[2]);
            if best.is_none_or(|(bd, _)| dist < bd) {
                best = Some((dist, z));
            }
        }
        best
    }

    /// The lowest height over `poly`: at a vertex of its boundary, where a
    /// TIN edge crosses its boundary, or at a TIN vertex inside it (the
    /// surface is linear in between).
    pub fn lowest_in(&self, poly: &geo_types::Polygon<f64>) -> f64 {
        use geo::{BoundingRect, Contains};
        let mut low = f64::INFINITY;
        let Some(b) = poly.bounding_rect() else { return low };
        let mut edges = Vec::new();
        self.breaklines([b.min().x, b.min().y], [b.max().x, b.max().y], &mut edges);
        let grid = landscaper_geom::SegGrid::new(edges);
        let mut near = Vec::new();
        for ring in std::iter::once(poly.exterior()).chain(poly.interiors()) {
            for l in ring.lines() {
                let (p, q) = ([l.start.x, l.start.y], [l.end.x, l.end.y]);
                low = low.min(self.height(p[0], p[1]));
                let bb = [[p[0].min(q[0]), p[1].min(q[1])], [p[0].max(q[0]), p[1].max(q[1])]];
                grid.query(bb, &mut near);
                for &i in &near {
                    if let Some(t) = crossing(p, q, grid.segs[i as usize]) {
                        low = low.min(self.height(p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])));
                    }
                }
            }
        }
        self.grid.cells([[b.min().x, b.min().y], [b.max().x, b.max().y]], |c| {
            for &t in self.cell_items(c) {
                for v in self.triangles[t as usize] {
                    let p = self.vertices[v as usize];
                    if p[2] < low && poly.contains(&geo_types::Point::new(p[0], p[1])) {
                        low = p[2];
                    }
                }
            }
        });
        low
    }

    /// The number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// True if the TIN has no triangles.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }
}

/// The bounding box of triangle `t` of a mesh with `vertices`.
fn tri_bbox(vertices: &[[f64; 3]], t: [u32; 3]) -> [[f64; 2]; 2] {
    let p = t.map(|v| vertices[v as usize]);
    [
        [p[0][0].min(p[1][0]).min(p[2][0]), p[0][1].min(p[1][1]).min(p[2][1])],
        [p[0][0].max(p[1][0]).max(p[2][0]), p[0][1].max(p[1][1]).max(p[2][1])],
    ]
}

/// Where segment `p → q` crosses segment `s`, as a fraction along `p → q`.
fn crossing(p: [f64; 2], q: [f64; 2], s: Seg) -> Option<f64> {
    let (d, e) = ([q[0] - p[0], q[1] - p[1]], [s[1][0] - s[0][0], s[1][1] - s[0][1]]);
    let den = d[0] * e[1] - d[1] * e[0];
    if den == 0.0 {
        return None;
    }
    let w = [s[0][0] - p[0], s[0][1] - p[1]];
    let (t, u) = ((w[0] * e[1] - w[1] * e[0]) / den, (w[0] * d[1] - w[1] * d[0]) / den);
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then_some(t)
}

impl Surface for TinSurface {
    fn height(&self, x: f64, y: f64) -> f64 {
        let [i, _, j, _] = self.grid.range([[x, y], [x, y]]);
        let [nx, ny] = self.grid.size();
        // Inside a triangle of the point's cell (tolerant at shared edges).
        let mut best: Option<(f64, f64)> = None;
        for &t in self.cell_items(j * nx + i) {
            if let Some(l) = self.bary(t as usize, x, y) {
                let m = l[0].min(l[1]).min(l[2]);
                if m >= -1e-12 {
                    return self.interpolate(t as usize, l);
                }
            }
        }
        // Fallback: the nearest triangle in growing rings of cells.
        for r in 0..nx.max(ny) {
            let (i0, i1) = (i.saturating_sub(r), (i + r).min(nx - 1));
            let (j0, j1) = (j.saturating_sub(r), (j + r).min(ny - 1));
            for jj in j0..=j1 {
                for ii in i0..=i1 {
                    if r > 0 && ii != i0 && ii != i1 && jj != j0 && jj != j1 {
                        continue;
                    }
                    for &t in self.cell_items(jj * nx + ii) {
                        if let Some((d, z)) = self.nearest_on(t as usize, x, y) {
                            if best.is_none_or(|(bd, _)| d < bd) {
                                best = Some((d, z));
                            }
                        }
                    }
                }
            }
            // Anything farther than this ring is at least r cells away.
            if let Some((d, z)) = best {
                if d <= r as f64 * self.grid.cell() {
                    return z;
                }
            }
        }
        best.map(|(_, z)| z).unwrap_or(0.0)
    }

    fn breaklines(&self, min: [f64; 2], max: [f64; 2], out: &mut Vec<Seg>) {
        let mut tris = Vec::new();
        self.grid.cells([min, max], |c| tris.extend_from_slice(self.cell_items(c)));
        tris.sort_unstable();
        tris.dedup();
        let mut edges: Vec<(u32, u32)> = Vec::with_capacity(tris.len() * 3);
        for &t in &tris {
            let b = tri_bbox(&self.vertices, self.triangles[t as usize]);
            if b[1][0] < min[0] || b[0][0] > max[0] || b[1][1] < min[1] || b[0][1] > max[1] {
                continue;
            }
            let v = self.triangles[t as usize];
            for k in 0..3 {
                let (a, b) = (v[k], v[(k + 1) % 3]);
                edges.push((a.min(b), a.max(b)));
            }
        }
        edges.sort_unstable();
        edges.dedup();
        out.extend(edges.into_iter().map(|(a, b)| {
            let (p, q) = (self.vertices[a as usize], self.vertices[b as usize]);
            [[p[0], p[1]], [q[0], q[1]]]
        }));
    }
}
