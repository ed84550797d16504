//! The beds the base is indented under: one per feature layer, reaching half
//! the layer's clearance beyond the layer's outline, so that a layer piece
//! (half the clearance inside the outline) is the whole clearance away from
//! its bed wall.
//!
//! Inside a layer's own area the base is lowered by that layer's indent.
//! In the band just outside it, which may lie under the band of a
//! neighbouring layer, it is lowered by the deepest indent among the layers
//! whose band covers the point: no layer piece stands there, so any depth
//! below the terrain keeps the clearance. The outer boundary of all bands
//! together is where the base's top steps down from the terrain; it is given
//! to the footprint triangulation as constraints ([`Beds::edges`]), while the
//! layers' own outlines are the terrain's edges already.
//!
//! Between two beds the base keeps a wall of at least the minimum width
//! at the terrain, or the beds merge: the union of the bands is closed
//! (grown, then shrunk) by half that width, which fills every gap
//! narrower than it and rounds the base's corners that point into a bed
//! to half of it. A point of a filled gap is lowered by the deepest indent
//! among the beds whose band is within the minimum width of it.

use geo_types::MultiPolygon;
use rayon::prelude::*;

use landscaper_geom::{Seg, SegGrid};

/// A bed the base is indented under: a feature layer's full area.
#[derive(Clone, Copy, Debug)]
pub struct Bed<'a> {
    /// The layer's name (for errors).
    pub layer: &'a str,
    /// The layer's area (model mm).
    pub area: &'a MultiPolygon<f64>,
    /// How far (mm) the base top is lowered inside the bed.
    pub indent_mm: f64,
    /// How far (mm) the bed reaches beyond `area`: half the layer's clearance.
    pub grow_mm: f64,
}

/// Indents are merged into levels at this resolution (mm).
const LEVEL_RES_MM: f64 = 1e-3;

/// Beds reach this much (mm) more than half the clearance beyond their
/// layer, and their outer boundary is simplified to within it (removing
/// the sub-micrometre segments boolean operations leave, which would fold
/// the boundary onto itself where the footprint triangulation merges
/// nearby points): the wall is then between 0 and 2 µm farther out.
const BAND_TOLERANCE_MM: f64 = 1e-3;

/// An area's boundary as an index for point-in-area tests.
struct AreaIndex {
    grid: SegGrid,
    lo: [f64; 2],
    hi: [f64; 2],
}

/// The segments of every ring of `area`.
fn ring_segments(area: &MultiPolygon<f64>) -> Vec<Seg> {
    let mut segs: Vec<Seg> = Vec::new();
    for p in &area.0 {
        for ls in std::iter::once(p.exterior()).chain(p.interiors()) {
            for l in ls.lines() {
                segs.push([[l.start.x, l.start.y], [l.end.x, l.end.y]]);
            }
        }
    }
    segs
}

impl AreaIndex {
    /// `None` for an empty area.
    fn new(area: &MultiPolygon<f64>) -> Option<AreaIndex> {
        if !area.0.iter().any(|p| p.exterior().0.len() > 2) {
            return None;
        }
        let segs = ring_segments(area);
        let (lo, hi) = landscaper_geom::bounds(segs.iter().flatten().copied());
        Some(AreaIndex { grid: SegGrid::new(segs), lo, hi })
    }

    /// True if `p` is inside (crossing parity of a ray towards +x).
    fn contains(&self, p: [f64; 2], scratch: &mut Vec<u32>) -> bool {
        if p[0] < self.lo[0] || p[0] > self.hi[0] || p[1] < self.lo[1] || p[1] > self.hi[1] {
            return false;
        }
        self.grid.query([[p[0], p[1]], [self.hi[0], p[1]]], scratch);
        let mut inside = false;
        for &i in scratch.iter() {
            let [a, b] = self.grid.segs[i as usize];
            if (a[1] > p[1]) != (b[1] > p[1]) {
                let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
                if x > p[0] {
                    inside = !inside;
                }
            }
        }
        inside
    }
}

/// `area` grown by `r` (mm) and shrunk back: gaps narrower than `2 r`
/// filled. Unchanged for `r <= 0`.
fn close(area: &MultiPolygon<f64>, r: f64) -> MultiPolygon<f64> {
    if r <= 0.0 || area.0.is_empty() {
        return area.clone();
    }
    crate::offset::shrink(&crate::offset::grow(area, r), r)
}

/// The beds of a model, indexed once for all its base pieces.
pub struct Beds<'a> {
    beds: Vec<Bed<'a>>,
    /// Level → indent (mm); level 0 is no bed.
    indents: Vec<f64>,
    /// Bed → level.
    level: Vec<usize>,
    /// Each bed's own area, and its area with the band around it.
    inner: Vec<Option<AreaIndex>>,
    grown: Vec<Option<AreaIndex>>,
    /// All grown beds together, and its boundary.
    union: Option<AreaIndex>,
    edges: SegGrid,
    /// The bed of the deepest indent.
    deepest: Option<usize>,
    /// The minimum wall (mm) between beds.
    min_wall: f64,
}

impl<'a> Beds<'a> {
    /// Indexes `beds`; layers with the same indent share a level. Walls
    /// between beds thinner than `min_wall` (mm) are filled.
    pub fn new(beds: &[Bed<'a>], min_wall: f64) -> Beds<'a> {
        let mut indents: Vec<f64> = vec![0.0];
        let mut level = Vec::with_capacity(beds.len());
        for b in beds {
            let d = (b.indent_mm / LEVEL_RES_MM).round() * LEVEL_RES_MM;
            let l = indents.iter().position(|&x| x == d).unwrap_or_else(|| {
                indents.push(d);
                indents.len() - 1
            });
            level.push(l);
        }
        // (No band at all without a clearance: the beds are the layers.)
        let grown_areas: Vec<MultiPolygon<f64>> = beds
            .par_iter()
            .map(|b| {
                if b.grow_mm > 0.0 {
                    crate::offset::grow(b.area, b.grow_mm + BAND_TOLERANCE_MM)
                } else {
                    MultiPolygon(Vec::new())
                }
            })
            .collect();
        let union = geo::unary_union(grown_areas.iter().flat_map(|g| g.0.iter()));
        let union = close(&union, min_wall / 2.0);
        let union = geo::Simplify::simplify(&union, BAND_TOLERANCE_MM);
        let deepest = (0..beds.len()).max_by(|&a, &b| beds[a].indent_mm.total_cmp(&beds[b].indent_mm).then(b.cmp(&a)));
        Beds {
            union: AreaIndex::new(&union),
            deepest,
            inner: beds.iter().map(|b| AreaIndex::new(b.area)).collect(),
            grown: grown_areas.iter().map(AreaIndex::new).collect(),
            edges: SegGrid::new(ring_segments(&union)),
            beds: beds.to_vec(),
            indents,
            level,
            min_wall,
        }
    }

    /// The indent (mm) of each level; level 0 is no bed.
    pub fn indents(&self) -> &[f64] {
        &self.indents
    }

    /// The level of bed `b`.
    pub fn level(&self, b: usize) -> usize {
        self.level[b]
    }

    /// The layer name of bed `b`.
    pub fn layer(&self, b: usize) -> &str {
        self.beds[b].layer
    }

    /// The bed at `p`: the first whose own area holds it, else, inside the
    /// outer boundary of all beds, the deepest whose band holds it, else
    /// (in a filled gap) the deepest whose band is within the minimum wall
    /// of it (or the deepest of all, where the union's boundary and the
    /// single bands disagree by rounding).
    pub fn at(&self, p: [f64; 2], scratch: &mut Vec<u32>) -> Option<usize> {
        if let Some(b) = self.inner.iter().position(|ix| ix.as_ref().is_some_and(|ix| ix.contains(p, scratch))) {
            return Some(b);
        }
        if !self.union.as_ref().is_some_and(|u| u.contains(p, scratch)) {
            return None;
        }
        let mut best: Option<usize> = None;
        let consider = |b: usize, best: &mut Option<usize>| {
            if best.is_none_or(|k| self.indents[self.level[b]] > self.indents[self.level[k]]) {
                *best = Some(b);
            }
        };
        for (b, ix) in self.grown.iter().enumerate() {
            if ix.as_ref().is_some_and(|ix| ix.contains(p, scratch)) {
                consider(b, &mut best);
            }
        }
        if best.is_none() {
            for (b, ix) in self.grown.iter().enumerate() {
                if ix.as_ref().is_some_and(|ix| ix.grid.distance_within(p, self.min_wall, scratch).is_some()) {
                    consider(b, &mut best);
                }
            }
        }
        best.or(self.deepest)
    }

    /// The segments of the beds' outer boundary that may meet the box
    /// `[lo, hi]`.
    pub fn edges(&self, lo: [f64; 2], hi: [f64; 2], out: &mut Vec<Seg>) {
        let mut ids = Vec::new();
        self.edges.query([lo, hi], &mut ids);
        out.extend(ids.into_iter().map(|i| self.edges.segs[i as usize]));
    }
}
