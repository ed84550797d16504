//! Trees on the forest pieces (paper §6.2): every crown of the vegetation
//! stage a cone on the layer's top, as the height field
//! D(p) = max over trees of the cone's height at p.
//!
//! Each cone is printed as a pyramid of k facets around its apex, k the
//! fewest for which the facets stay within `tolerance_mm` of the true cone
//! (h (1 − cos π/k) ≤ tolerance). The pyramids' edges (apex to rim, rim to
//! rim) enter the piece's triangulation as constraints, and the terrain's
//! breaklines are split where they cross them, so that every top triangle
//! lies in one terrain triangle and one facet: the top is exactly the layer
//! top plus D, with no other approximation, and the solid stays a closed
//! 2.5D extrusion. Crowns do not overlap (the simulation's interaction
//! rule), so D is one pyramid or zero everywhere; a crown reaching past the
//! piece's outline (a segment cut, the fit offset) is shrunk to fit, or
//! left out if it would print under the minimum crown, so D is zero on the
//! outline and the walls stay vertical.

use geo_types::Polygon;
use landscaper_geom::{BoxGrid, Seg, SegGrid};
use serde::{Deserialize, Serialize};

use crate::kernel::footprint::snap2;
use crate::kernel::solid::Surface;

/// How trees are printed (the cone part of the `vegetation` config).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TreeStyle {
    /// The layers that carry trees.
    pub layers: Vec<String>,
    /// A cone's height over its crown diameter.
    pub height_ratio: f64,
    /// The lowest and highest cone (mm).
    pub height_mm: [f64; 2],
    /// The smallest printed crown diameter (mm).
    pub min_crown_mm: f64,
    /// The facets' largest vertical error (mm).
    pub tolerance_mm: f64,
}

/// A crown as design receives it: centre and radius (mm).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Crown {
    /// Centre (mm).
    pub p: [f64; 2],
    /// Radius (mm).
    pub r: f64,
}

/// A forest layer's crowns, indexed for lookups by area.
pub(crate) struct Crowns {
    crowns: Vec<Crown>,
    grid: Option<BoxGrid>,
}

impl Crowns {
    /// Indexes `crowns`.
    pub fn new(crowns: Vec<Crown>) -> Crowns {
        let grid = (!crowns.is_empty()).then(|| {
            let (lo, hi) = landscaper_geom::bounds(crowns.iter().map(|c| c.p));
            let r = crowns.iter().fold(0.0f64, |m, c| m.max(c.r));
            let cell = (r * 4.0).max((hi[0] - lo[0]).max(hi[1] - lo[1]) / 1024.0).max(1e-3);
            let size = [((hi[0] - lo[0]) / cell) as usize + 1, ((hi[1] - lo[1]) / cell) as usize + 1];
            BoxGrid::new(lo, cell, size, crowns.len(), |i| [crowns[i].p, crowns[i].p])
        });
        Crowns { crowns, grid }
    }
}

/// One printed cone: a pyramid of `k` facets.
#[derive(Clone, Debug)]
pub(crate) struct Cone {
    apex: [f64; 2],
    rim: Vec<[f64; 2]>,
    /// Outward unit normals of the rim edges.
    normals: Vec<[f64; 2]>,
    /// The apothem (distance from the apex to each rim edge).
    apothem: f64,
    height: f64,
}

impl Cone {
    fn new(c: [f64; 2], r: f64, style: &TreeStyle) -> Cone {
        let [lo, hi] = style.height_mm;
        let height = (style.height_ratio * 2.0 * r).clamp(lo, hi);
        let k = (std::f64::consts::PI / (1.0 - style.tolerance_mm / height).clamp(-1.0, 1.0).acos()).ceil();
        let k = (k as usize).clamp(6, 32);
        let step = std::f64::consts::TAU / k as f64;
        let rim =
            (0..k).map(|i| snap2([c[0] + r * (i as f64 * step).cos(), c[1] + r * (i as f64 * step).sin()])).collect();
        let normals = (0..k).map(|i| [((i as f64 + 0.5) * step).cos(), ((i as f64 + 0.5) * step).sin()]).collect();
        Cone { apex: snap2(c), rim, normals, apothem: r * (step / 2.0).cos(), height }
    }

    /// The pyramid's height at `p` (zero outside it).
    fn height_at(&self, p: [f64; 2]) -> f64 {
        let d = [p[0] - self.apex[0], p[1] - self.apex[1]];
        let out = self.normals.iter().map(|n| d[0] * n[0] + d[1] * n[1]).fold(f64::NEG_INFINITY, f64::max);
        (self.height * (1.0 - out / self.apothem)).max(0.0)
    }

    /// Its edges: apex to every rim point, and round the rim.
    fn edges(&self, out: &mut Vec<Seg>) {
        let k = self.rim.len();
        for i in 0..k {
            out.push([self.apex, self.rim[i]]);
            out.push([self.rim[i], self.rim[(i + 1) % k]]);
        }
    }
}

/// What [`cones_in`] found for one island.
#[derive(Default)]
pub(crate) struct Placed {
    /// The cones.
    pub cones: Vec<Cone>,
    /// Crowns shrunk to fit inside the outline.
    pub shrunk: usize,
    /// Crowns left out: no room for the minimum crown.
    pub left_out: usize,
}

/// How far (mm) a crown's rim stays inside the outline.
const RIM_MARGIN_MM: f64 = 0.05;

/// The cones of the crowns whose centres lie inside `poly`.
pub(crate) fn cones_in(poly: &Polygon<f64>, crowns: &Crowns, style: &TreeStyle) -> Placed {
    let mut placed = Placed::default();
    let Some(grid) = &crowns.grid else { return placed };
    let ring_segs = |r: &geo_types::LineString<f64>| {
        r.lines().map(|l| [[l.start.x, l.start.y], [l.end.x, l.end.y]]).collect::<Vec<Seg>>()
    };
    let mut segs = ring_segs(poly.exterior());
    for h in poly.interiors() {
        segs.extend(ring_segs(h));
    }
    let (lo, hi) = landscaper_geom::bounds(segs.iter().flat_map(|s| [s[0], s[1]]));
    let edges = SegGrid::new(segs);
    let mp = geo_types::MultiPolygon(vec![poly.clone()]);
    let mut near = Vec::new();
    let mut seen = Vec::new();
    grid.cells([lo, hi], |c| seen.extend_from_slice(grid.items(c)));
    seen.sort_unstable();
    seen.dedup();
    for &i in &seen {
        let c = crowns.crowns[i as usize];
        if c.p[0] < lo[0]
            || c.p[0] > hi[0]
            || c.p[1] < lo[1]
            || c.p[1] > hi[1]
            || !landscaper_geom::point_in_multipolygon(c.p, &mp)
        {
            continue;
        }
        let room =
            edges.distance_within(c.p, c.r + RIM_MARGIN_MM, &mut near).map_or(c.r, |d| (d - RIM_MARGIN_MM).min(c.r));
        if 2.0 * room < style.min_crown_mm - 1e-9 {
            placed.left_out += 1;
            continue;
        }
        placed.shrunk += usize::from(room < c.r);
        placed.cones.push(Cone::new(c.p, room, style));
    }
    placed
}

/// A surface with cones on it: `base` plus D.
pub(crate) struct Canopy<'a> {
    /// The layer's top.
    pub base: &'a dyn Surface,
    cones: Vec<Cone>,
    grid: BoxGrid,
}

impl<'a> Canopy<'a> {
    /// `cones` (not empty) on `base`.
    pub fn new(base: &'a dyn Surface, cones: Vec<Cone>) -> Canopy<'a> {
        let (lo, hi) = landscaper_geom::bounds(cones.iter().flat_map(|c| c.rim.iter().copied()));
        let r = cones.iter().fold(0.0f64, |m, c| m.max(c.apothem));
        let cell = (r * 2.0).max((hi[0] - lo[0]).max(hi[1] - lo[1]) / 1024.0).max(1e-3);
        let size = [((hi[0] - lo[0]) / cell) as usize + 1, ((hi[1] - lo[1]) / cell) as usize + 1];
        let grid = BoxGrid::new(lo, cell, size, cones.len(), |i| {
            let (a, b) = landscaper_geom::bounds(cones[i].rim.iter().copied());
            [a, b]
        });
        Canopy { base, cones, grid }
    }

    /// D at `p`.
    fn displacement(&self, p: [f64; 2]) -> f64 {
        let mut d = 0.0f64;
        self.grid.cells([p, p], |c| {
            for &i in self.grid.items(c) {
                d = d.max(self.cones[i as usize].height_at(p));
            }
        });
        d
    }
}

impl Surface for Canopy<'_> {
    fn height(&self, x: f64, y: f64) -> f64 {
        self.base.height(x, y) + self.displacement([x, y])
    }

    fn breaklines(&self, min: [f64; 2], max: [f64; 2], out: &mut Vec<Seg>) {
        self.base.breaklines(min, max, out)
    }

    fn constraints(&self, out: &mut Vec<Seg>) {
        for c in &self.cones {
            c.edges(out);
        }
    }
}
