//! Buildings at their heights with their roofs (paper §6.3.2): the roofs
//! node's wall heights and roof height fields as the top of the building
//! pieces.
//!
//! A building's walls stand on the mean terrain under its footprint (the
//! TIN sampled over it), and reach at least `min_wall_mm` above the highest
//! ground under it, so no wall top is below the terrain on a slope; the
//! walls reach down to the bed floor as every layer piece's do. The roof is
//! the node's triangles lifted onto the wall top; their edges are
//! breaklines of the piece's triangulation (cut at its outline, which the
//! fit offset has moved inside the footprint), so the top is the roof
//! exactly. Where a piece reaches outside every footprint (a building grown
//! to the minimum width) its top is the nearest building's wall top, or
//! the layer's flat top when none is near.

use geo_types::Polygon;
use landscaper_geom::{BoxGrid, Seg};
use landscaper_model::buildings::Roof;
use serde::{Deserialize, Serialize};

use crate::kernel::solid::Surface;

/// How buildings are printed (the design part of the `buildings` config).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RoofStyle {
    /// The layers whose pieces are buildings.
    pub layers: Vec<String>,
    /// The lowest wall top (mm) above the highest ground under a building.
    pub min_wall_mm: f64,
}

/// Every building with its wall top, indexed by their boxes.
pub(crate) struct Roofs<'a> {
    roofs: &'a [Roof],
    /// Each building's wall top (mm).
    tops: Vec<f64>,
    boxes: Vec<[[f64; 2]; 2]>,
    grid: Option<BoxGrid>,
}

impl<'a> Roofs<'a> {
    /// Indexes `roofs`, their walls standing on `ground` (in parallel).
    pub fn new(roofs: &'a [Roof], ground: &dyn Surface, min_wall_mm: f64) -> Roofs<'a> {
        use rayon::prelude::*;
        let tops = roofs
            .par_iter()
            .map(|r| {
                let (mean, max) = ground_under(&r.outline, ground);
                (mean + r.walls_mm).max(max + min_wall_mm)
            })
            .collect();
        let boxes: Vec<[[f64; 2]; 2]> = roofs
            .iter()
            .map(|r| {
                let (lo, hi) = landscaper_geom::bounds(r.outline.exterior().coords().map(|c| [c.x, c.y]));
                [lo, hi]
            })
            .collect();
        let grid = (!roofs.is_empty()).then(|| {
            let (lo, hi) = landscaper_geom::bounds(boxes.iter().flat_map(|b| [b[0], b[1]]));
            let big = boxes.iter().fold(0.0f64, |m, b| m.max(b[1][0] - b[0][0]).max(b[1][1] - b[0][1]));
            let cell = big.max((hi[0] - lo[0]).max(hi[1] - lo[1]) / 1024.0).max(1e-3);
            let size = [((hi[0] - lo[0]) / cell) as usize + 1, ((hi[1] - lo[1]) / cell) as usize + 1];
            BoxGrid::new(lo, cell, size, roofs.len(), |i| boxes[i])
        });
        Roofs { roofs, tops, boxes, grid }
    }

    /// The roofs whose boxes meet `[lo, hi]`, in index order.
    fn near(&self, lo: [f64; 2], hi: [f64; 2]) -> Vec<usize> {
        let Some(grid) = &self.grid else { return Vec::new() };
        let mut out = Vec::new();
        grid.cells([lo, hi], |c| out.extend(grid.items(c).iter().map(|&i| i as usize)));
        out.sort_unstable();
        out.dedup();
        out.retain(|&i| meets(&self.boxes[i], &[lo, hi], 0.0));
        out
    }
}

/// Whether boxes `a` and `b` come within `m` of each other.
fn meets(a: &[[f64; 2]; 2], b: &[[f64; 2]; 2], m: f64) -> bool {
    a[0][0] <= b[1][0] + m && b[0][0] <= a[1][0] + m && a[0][1] <= b[1][1] + m && b[0][1] <= a[1][1] + m
}

/// How far (mm) outside every footprint a piece's point still takes the
/// nearest building's wall top.
const NEAR_MM: f64 = 1.0;

/// How far inside its outline (mm) a building touching another one has a
/// breakline, so that a step between their wall tops is this wide.
const STEP_MM: f64 = 0.05;

/// One building over a piece: its roof, its wall top (mm) and, if it
/// touches another building, its outline moved [`STEP_MM`] inside.
struct Placed<'a> {
    roof: &'a Roof,
    top: f64,
    bbox: [[f64; 2]; 2],
    inset: Vec<Seg>,
}

/// The top of a building piece: the roofs over the island, the layer's flat
/// top (`fallback`) where no building is near.
pub(crate) struct RoofTop<'a> {
    fallback: &'a dyn Surface,
    placed: Vec<Placed<'a>>,
}

fn ring_segs(ls: &geo_types::LineString<f64>) -> impl Iterator<Item = Seg> + '_ {
    ls.lines().map(|l| [[l.start.x, l.start.y], [l.end.x, l.end.y]])
}

impl<'a> RoofTop<'a> {
    /// The roofs over `poly`; `None` if no building is near it.
    pub fn new(poly: &Polygon<f64>, roofs: &'a Roofs, fallback: &'a dyn Surface) -> Option<RoofTop<'a>> {
        let (lo, hi) = landscaper_geom::bounds(poly.exterior().coords().map(|c| [c.x, c.y]));
        let grown = ([lo[0] - NEAR_MM, lo[1] - NEAR_MM], [hi[0] + NEAR_MM, hi[1] + NEAR_MM]);
        let near = roofs.near(grown.0, grown.1);
        let placed: Vec<Placed> = near
            .iter()
            .map(|&i| {
                let roof = &roofs.roofs[i];
                let touches = near.iter().any(|&j| j != i && meets(&roofs.boxes[i], &roofs.boxes[j], 0.01));
                let inset = if touches {
                    let inner = landscaper_geom::shrink(&geo_types::MultiPolygon(vec![roof.outline.clone()]), STEP_MM);
                    inner
                        .0
                        .iter()
                        .flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
                        .flat_map(ring_segs)
                        .collect()
                } else {
                    Vec::new()
                };
                Placed { roof, top: roofs.tops[i], bbox: roofs.boxes[i], inset }
            })
            .collect();
        (!placed.is_empty()).then_some(RoofTop { fallback, placed })
    }
}

/// The distance from `p` to the nearest ring of `outline`.
fn outline_distance(outline: &Polygon<f64>, p: [f64; 2]) -> f64 {
    std::iter::once(outline.exterior())
        .chain(outline.interiors())
        .map(|r| landscaper_geom::point_ring_distance(p, &r.coords().map(|c| [c.x, c.y]).collect::<Vec<_>>()))
        .fold(f64::INFINITY, f64::min)
}

/// Whether `p` lies in `outline` (holes excluded) or on its rings.
fn in_outline(outline: &Polygon<f64>, p: [f64; 2]) -> bool {
    let ring = |r: &geo_types::LineString<f64>| r.coords().map(|c| [c.x, c.y]).collect::<Vec<_>>();
    let inside = landscaper_geom::point_in_ring(p, &ring(outline.exterior()))
        && !outline.interiors().iter().any(|h| landscaper_geom::point_in_ring(p, &ring(h)));
    inside || outline_distance(outline, p) < 1e-9
}

/// The mean and highest ground (mm) under `outline`: the surface sampled at
/// its corners and on a grid over it.
fn ground_under(outline: &Polygon<f64>, ground: &dyn Surface) -> (f64, f64) {
    let ring: Vec<[f64; 2]> = outline.exterior().coords().map(|c| [c.x, c.y]).collect();
    let (lo, hi) = landscaper_geom::bounds(ring.iter().copied());
    let step = ((hi[0] - lo[0]).max(hi[1] - lo[1]) / 16.0).max(0.1);
    let mut inside = Vec::new();
    let mut y = lo[1] + step / 2.0;
    while y < hi[1] {
        let mut x = lo[0] + step / 2.0;
        while x < hi[0] {
            if landscaper_geom::point_in_ring([x, y], &ring) {
                inside.push(ground.height(x, y));
            }
            x += step;
        }
        y += step;
    }
    let corners: Vec<f64> = ring.iter().map(|p| ground.height(p[0], p[1])).collect();
    let max = inside.iter().chain(&corners).fold(f64::NEG_INFINITY, |m, h| m.max(*h));
    let mean_of = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let mean = if inside.is_empty() { mean_of(&corners) } else { mean_of(&inside) };
    (mean, max)
}

/// The roof's height above its wall top at `p`, if `p` lies on it.
fn on_roof(roof: &Roof, p: [f64; 2]) -> Option<f64> {
    if roof.triangles.is_empty() {
        return in_outline(&roof.outline, p).then_some(0.0);
    }
    let mut best: Option<f64> = None;
    for t in &roof.triangles {
        let [a, b, c] = *t;
        let d = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        if d == 0.0 {
            continue;
        }
        let l1 = ((p[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (p[1] - a[1])) / d;
        let l2 = ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])) / d;
        let l0 = 1.0 - l1 - l2;
        if l0.min(l1).min(l2) >= -1e-9 {
            let z = l0 * a[2] + l1 * b[2] + l2 * c[2];
            best = Some(best.map_or(z, |m: f64| m.max(z)));
        }
    }
    best
}

impl Surface for RoofTop<'_> {
    fn height(&self, x: f64, y: f64) -> f64 {
        let p = [x, y];
        let inside =
            |b: &[[f64; 2]; 2], m: f64| b[0][0] - m <= x && x <= b[1][0] + m && b[0][1] - m <= y && y <= b[1][1] + m;
        let on = self
            .placed
            .iter()
            .filter(|r| inside(&r.bbox, 1e-6))
            .filter_map(|r| on_roof(r.roof, p).map(|z| r.top + z))
            .fold(None, |m: Option<f64>, z| Some(m.map_or(z, |m| m.max(z))));
        if let Some(z) = on {
            return z;
        }
        let nearest = self
            .placed
            .iter()
            .filter(|r| inside(&r.bbox, NEAR_MM))
            .map(|r| (outline_distance(&r.roof.outline, p), r.top))
            .filter(|(d, _)| *d <= NEAR_MM)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        nearest.map_or_else(|| self.fallback.height(x, y), |(_, top)| top)
    }

    /// The roofs' triangle edges, outlines and insets, and the fallback's
    /// breaklines (the terrain's), split where they cross each other so
    /// that all of them can be edges of the piece's triangulation.
    fn breaklines(&self, min: [f64; 2], max: [f64; 2], out: &mut Vec<Seg>) {
        let mut segs: Vec<Seg> = Vec::new();
        let mut insets: Vec<Seg> = Vec::new();
        for r in self.placed.iter().filter(|r| meets(&r.bbox, &[min, max], 0.0)) {
            if r.roof.triangles.is_empty() {
                for ring in std::iter::once(r.roof.outline.exterior()).chain(r.roof.outline.interiors()) {
                    segs.extend(ring_segs(ring));
                }
            }
            for t in &r.roof.triangles {
                for k in 0..3 {
                    let (a, b) = (t[k], t[(k + 1) % 3]);
                    segs.push([[a[0], a[1]], [b[0], b[1]]]);
                }
            }
            insets.extend_from_slice(&r.inset);
        }
        for s in &mut segs {
            if (s[1][0], s[1][1]) < (s[0][0], s[0][1]) {
                s.swap(0, 1);
            }
        }
        segs.retain(|s| s[0] != s[1]);
        segs.sort_by(|a, b| {
            a.iter()
                .flatten()
                .zip(b.iter().flatten())
                .fold(std::cmp::Ordering::Equal, |o, (x, y)| o.then(x.total_cmp(y)))
        });
        segs.dedup();
        let roof_lines = crate::kernel::cut::split_crossings(segs, &insets);
        let mut terrain = Vec::new();
        self.fallback.breaklines(min, max, &mut terrain);
        out.extend(crate::kernel::cut::split_crossings(terrain, &roof_lines));
    }
}
