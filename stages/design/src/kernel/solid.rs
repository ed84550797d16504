//! 2.5D solids closed by construction: a footprint polygon extruded between a
//! bottom and a top surface, with vertical walls.
//!
//! The footprint is cleaned (`footprint.rs`), the surfaces' breaklines are
//! cut at its boundary (`cut.rs`) and one constrained triangulation of it is
//! made (`planar.rs`). The top cap is that triangulation lifted
//! by the top surface; because every breakline (TIN edge) is an edge of it and
//! every vertex lies on the surface, the top is the surface restricted to the
//! footprint. The bottom cap is the same triangulation lifted by the bottom
//! surface and flipped, or, if the bottom has no breaklines, a coarser
//! triangulation of exactly the same boundary vertices. The walls are two
//! triangles per boundary edge of the top cap, using the caps' own vertices:
//! so every edge has exactly two triangles, in opposite directions.

use std::collections::HashMap;

use geo_types::Polygon;
use serde::{Deserialize, Serialize};

use landscaper_geom::Seg;

use crate::kernel::planar::{triangulate, Planar};
use crate::DesignError;

/// A closed triangle mesh in model mm: triangles counter-clockwise seen from outside.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Solid {
    /// Vertex positions (mm).
    pub vertices: Vec<[f64; 3]>,
    /// Triangles indexing `vertices`, outward-oriented.
    pub triangles: Vec<[u32; 3]>,
}

/// A height function over the plane (model mm), e.g. the terrain.
pub trait Surface: Sync {
    /// The height (mm) at `(x, y)`.
    fn height(&self, x: f64, y: f64) -> f64;

    /// Appends to `out` the segments along which the surface may bend (for a
    /// TIN: its edges) that may meet the box `[min, max]`. The surface must be
    /// linear between them. The default is none: a linear surface.
    fn breaklines(&self, min: [f64; 2], max: [f64; 2], out: &mut Vec<Seg>) {
        let _ = (min, max, out);
    }

    /// Appends to `out` segments inside the footprint that must be edges of
    /// the triangulation (they do not cross each other) because the surface
    /// bends along them: for cones on a layer, their facets' edges. The
    /// default is none.
    fn constraints(&self, out: &mut Vec<Seg>) {
        let _ = out;
    }
}

/// A horizontal plane at the given height (mm).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Flat(pub f64);

impl Surface for Flat {
    fn height(&self, _x: f64, _y: f64) -> f64 {
        self.0
    }
}

/// A surface shifted up by a constant (mm; negative = down), e.g. a layer top
/// above the terrain or an indented bed below it.
#[derive(Clone, Copy)]
pub struct Offset<'a>(pub &'a dyn Surface, pub f64);

impl Surface for Offset<'_> {
    fn height(&self, x: f64, y: f64) -> f64 {
        self.0.height(x, y) + self.1
    }

    fn breaklines(&self, min: [f64; 2], max: [f64; 2], out: &mut Vec<Seg>) {
        self.0.breaklines(min, max, out)
    }
}

/// Options of [`extrude`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExtrudeOptions {
    /// The top must be at least this far (mm) above the bottom at every vertex.
    pub min_thickness_mm: f64,
}

impl Default for ExtrudeOptions {
    fn default() -> Self {
        ExtrudeOptions { min_thickness_mm: 0.1 }
    }
}

/// The smallest thickness (mm) accepted even if the options ask for less.
pub(crate) const MIN_GAP_MM: f64 = 1e-4;

/// Extrudes `footprint` (outer ring and holes, model mm) between `bottom` and
/// `top` into a closed, 2-manifold, outward-oriented solid.
///
/// Errors if the footprint is unusable or the top is less than
/// `opts.min_thickness_mm` above the bottom at some vertex (both caps are
/// linear over the same triangles, or the bottom is linear, so the thickness
/// is smallest at a vertex).
pub fn extrude(
    footprint: &Polygon<f64>,
    top: &dyn Surface,
    bottom: &dyn Surface,
    opts: &ExtrudeOptions,
) -> Result<Solid, DesignError> {
    between(&caps(footprint, top, bottom, &[])?, top, bottom, opts)
}

/// A footprint's fine triangulation between two surfaces: the cleaned
/// footprint triangulated with both surfaces' breaklines (cut at its
/// boundary) and `outlines` as constraints.
pub(crate) struct Caps {
    /// The triangulation (model mm), every point used.
    pub fine: Planar,
    /// Its boundary edges, sorted ([`boundary_edges`]).
    pub walls: Vec<(u32, u32)>,
    /// Whether the bottom cap may be a coarser triangulation of the same
    /// boundary: the bottom is linear and the top is not.
    coarse_bottom: bool,
}

/// Triangulates `footprint` for a solid between `top` and `bottom`, with
/// `outlines` (e.g. pocket outlines) as extra constraints.
pub(crate) fn caps(
    footprint: &Polygon<f64>,
    top: &dyn Surface,
    bottom: &dyn Surface,
    outlines: &[Seg],
) -> Result<Caps, DesignError> {
    let rings = crate::kernel::footprint::clean(footprint)?;
    let (lo, hi) = landscaper_geom::bounds(rings[0].iter().map(|p| [p[0], p[1]]));
    let mut top_lines = Vec::new();
    top.breaklines(lo, hi, &mut top_lines);
    let mut bottom_lines = Vec::new();
    bottom.breaklines(lo, hi, &mut bottom_lines);
    let bottom_linear = bottom_lines.is_empty();
    top_lines.extend(bottom_lines);
    let cut = crate::kernel::cut::cut(&rings, &top_lines);
    let mut inside = Vec::new();
    top.constraints(&mut inside);
    let bends = !cut.segments.is_empty() || !inside.is_empty();
    let outlines =
        if inside.is_empty() { outlines.to_vec() } else { crate::kernel::cut::split_crossings(inside, outlines) };
    let segments = crate::kernel::cut::split_crossings(cut.segments.clone(), &outlines);
    let fine = compact(triangulate(&cut.rings, &segments)?);
    if fine.triangles.is_empty() {
        return Err(DesignError::Triangulation("the footprint triangulation is empty".into()));
    }
    let walls = boundary_edges(&fine.triangles);
    Ok(Caps { fine, walls, coarse_bottom: bottom_linear && bends })
}

/// The solid between `top` and `bottom` over `caps`: the fine top cap, a
/// bottom cap (coarse where it may be) and two wall triangles per boundary
/// edge.
pub(crate) fn between(
    caps: &Caps,
    top: &dyn Surface,
    bottom: &dyn Surface,
    opts: &ExtrudeOptions,
) -> Result<Solid, DesignError> {
    let Caps { fine, walls, .. } = caps;
    // The bottom: a coarse triangulation of the same boundary if it is linear.
    let coarse = if caps.coarse_bottom { coarse_cap(fine, walls) } else { None };
    let (bottom_pts, bottom_tris, bottom_of): Cap = match coarse {
        Some((pts, tris, map)) => (pts, tris, map),
        None => (fine.points.clone(), fine.triangles.clone(), (0..fine.points.len() as u32).collect()),
    };
    let min = opts.min_thickness_mm.max(MIN_GAP_MM);
    let n = fine.points.len();
    let mut vertices = Vec::with_capacity(n + bottom_pts.len());
    for p in &fine.points {
        let (t, b) = (top.height(p[0], p[1]), bottom.height(p[0], p[1]));
        if !t.is_finite() || !b.is_finite() || t - b < min {
            return Err(DesignError::TooThin { x: p[0], y: p[1], top: t, bottom: b, min });
        }
        vertices.push([p[0], p[1], t]);
    }
    for p in &bottom_pts {
        vertices.push([p[0], p[1], bottom.height(p[0], p[1])]);
    }
    let off = n as u32;
    let mut triangles = Vec::with_capacity(fine.triangles.len() + bottom_tris.len() + 2 * walls.len());
    triangles.extend(fine.triangles.iter().copied());
    triangles.extend(bottom_tris.iter().map(|t| [t[0] + off, t[2] + off, t[1] + off]));
    // The bottom vertex below each top vertex on the boundary.
    let mut below: HashMap<u32, u32> = HashMap::new();
    for (bi, &ti) in bottom_of.iter().enumerate() {
        below.insert(ti, bi as u32 + off);
    }
    for &(a, b) in walls {
        let (ba, bb) = (below[&a], below[&b]);
        triangles.push([b, a, ba]);
        triangles.push([b, ba, bb]);
    }
    Ok(Solid { vertices, triangles })
}

/// A bottom cap built apart from the top (a code cut into a flat bottom, a
/// shell's underside): vertices (model mm), outward
/// triangles, and for every boundary vertex of the footprint its vertex here.
pub(crate) struct Bottom {
    /// Its vertices (model mm).
    pub vertices: Vec<[f64; 3]>,
    /// Its triangles, outward-oriented.
    pub triangles: Vec<[u32; 3]>,
    /// (footprint boundary vertex, its vertex here).
    pub rim: Vec<(u32, u32)>,
}

/// Drops the points no triangle uses (keeping the order of the rest).
pub(crate) fn compact(p: Planar) -> Planar {
    let mut map = vec![u32::MAX; p.points.len()];
    let mut points = Vec::new();
    for t in &p.triangles {
        for &v in t {
            if map[v as usize] == u32::MAX {
                map[v as usize] = 0;
            }
        }
    }
    for (i, m) in map.iter_mut().enumerate() {
        if *m == 0 {
            *m = points.len() as u32;
            points.push(p.points[i]);
        }
    }
    let triangles = p.triangles.iter().map(|t| t.map(|v| map[v as usize])).collect();
    Planar { points, triangles, skipped_segments: p.skipped_segments }
}

/// The directed edges of `tris` whose reverse is not an edge of `tris`, sorted.
pub fn boundary_edges(tris: &[[u32; 3]]) -> Vec<(u32, u32)> {
    let mut edges: Vec<(u32, u32)> = tris.iter().flat_map(|t| [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])]).collect();
    edges.sort_unstable();
    edges.iter().copied().filter(|&(a, b)| edges.binary_search(&(b, a)).is_err()).collect()
}

/// The loops of boundary edges `walls` (each a list of vertices in edge
/// order), if every boundary vertex has exactly one outgoing edge.
pub(crate) fn boundary_loops(walls: &[(u32, u32)]) -> Option<Vec<Vec<u32>>> {
    let next: HashMap<u32, u32> = walls.iter().copied().collect();
    if next.len() != walls.len() {
        return None;
    }
    let mut seen: HashMap<u32, bool> = HashMap::new();
    let mut loops = Vec::new();
    for &(start, _) in walls {
        if seen.contains_key(&start) {
            continue;
        }
        let mut ring = Vec::new();
        let mut v = start;
        loop {
            seen.insert(v, true);
            ring.push(v);
            v = *next.get(&v)?;
            if v == start {
                break;
            }
            if seen.contains_key(&v) {
                return None;
            }
        }
        loops.push(ring);
    }
    Some(loops)
}

/// A cap: its points, triangles, and each point's index among the fine points.
pub(crate) type Cap = (Vec<[f64; 2]>, Vec<[u32; 3]>, Vec<u32>);

/// A triangulation of only the boundary vertices of `fine`, if its boundary is
/// exactly `walls` (it always should be): points, triangles, and for each of
/// its points the index of the same point in `fine`.
pub(crate) fn coarse_cap(fine: &Planar, walls: &[(u32, u32)]) -> Option<Cap> {
    let loops: Vec<Vec<[f64; 2]>> =
        boundary_loops(walls)?.iter().map(|l| l.iter().map(|&v| fine.points[v as usize]).collect()).collect();
    let coarse = compact(triangulate(&loops, &[]).ok()?);
    let index: HashMap<(u64, u64), u32> =
        fine.points.iter().enumerate().map(|(i, p)| ((p[0].to_bits(), p[1].to_bits()), i as u32)).collect();
    let map: Vec<u32> =
        coarse.points.iter().map(|p| index.get(&(p[0].to_bits(), p[1].to_bits())).copied()).collect::<Option<_>>()?;
    let mut mapped: Vec<(u32, u32)> =
        boundary_edges(&coarse.triangles).into_iter().map(|(a, b)| (map[a as usize], map[b as usize])).collect();
    mapped.sort_unstable();
    (mapped == walls).then_some((coarse.points, coarse.triangles, map))
}
