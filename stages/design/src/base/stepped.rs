//! Base solids with indented beds: a footprint extruded from a flat bottom up
//! to a top that follows the terrain, except inside the beds of the feature
//! layers, where it follows the terrain lowered by that layer's indent.
//!
//! One constrained triangulation of the footprint is made with the TIN's edges
//! and the beds' outer boundary ([`Beds::edges`]) as constraints (the layers'
//! own outlines are TIN edges). Every triangle gets the *level* of the bed its
//! centroid lies in ([`Beds::at`]; level 0 = no bed; layers with the same
//! indent share a level). The
//! top cap has one copy of a vertex per level among its triangles; where two
//! triangles of different levels share an edge a vertical step wall joins
//! their copies. The outer walls run from the top copy down to the bottom.
//! Every wall is a trapezoid with vertical sides in its unrolled `(s, z)`
//! plane; each side carries every vertex copy at that point between the
//! wall's two heights, and the wall is triangulated as a strip between its
//! two sides, so every triangle has two vertices on one side and one on the
//! other (never degenerate) and every vertical edge between consecutive
//! copies is shared by exactly two walls, in opposite directions. Where one
//! level meets itself at a single vertex (a pinch), `pinch.rs` gives the extra
//! fans their own slightly shifted copies so that this stays true.

use std::collections::HashMap;

use geo_types::{MultiPolygon, Polygon};

use landscaper_geom::Seg;

use crate::base::beds::Beds;
use crate::base::underside::Under;
use crate::kernel::planar::{triangulate, Planar};
use crate::kernel::solid::{boundary_edges, coarse_cap, compact, Solid, Surface};
use crate::kernel::tin::TinSurface;
use crate::DesignError;

/// Extrudes `footprint` from z = 0 up to the terrain `tin`, lowered by the
/// indent of whichever of `beds` covers each point, into one closed,
/// 2-manifold, outward-oriented solid with vertical steps at the bed edges.
///
/// With `label` (letters, depth in mm) cut into the flat bottom (`codes`).
///
/// Errors if the footprint is unusable, or the top is less than
/// `min_thickness_mm` above z = 0 somewhere (naming the bed's layer).
/// Also returns whether the label was cut: it is
/// not where the piece above it is thinner than the depth plus the minimum
/// thickness, or its triangulation fails.
pub fn extrude_stepped_labelled(
    footprint: &Polygon<f64>,
    tin: &TinSurface,
    beds: &Beds,
    min_thickness_mm: f64,
    label: Option<(&MultiPolygon<f64>, f64)>,
) -> Result<(Solid, bool), DesignError> {
    extrude_base(footprint, tin, beds, min_thickness_mm, Under::Flat(label))
}

/// The footprint's constrained triangulation: its cleaned rings, with the
/// terrain's edges, the beds' outer boundary (where the top steps down off
/// the terrain) and a shell's boss outlines as constraints.
fn fine_triangulation(
    footprint: &Polygon<f64>,
    tin: &TinSurface,
    beds: &Beds,
    under: &Under,
) -> Result<Planar, DesignError> {
    let rings = crate::kernel::footprint::clean(footprint)?;
    let (lo, hi) = landscaper_geom::bounds(rings[0].iter().map(|p| [p[0], p[1]]));
    let mut lines = Vec::new();
    tin.breaklines(lo, hi, &mut lines);
    let cut = crate::kernel::cut::cut(&rings, &lines);
    let mut edges: Vec<Seg> = Vec::new();
    beds.edges(lo, hi, &mut edges);
    let (rings, segments) = if edges.is_empty() {
        (cut.rings, cut.segments)
    } else {
        let walls = crate::kernel::cut::cut(&cut.rings, &edges);
        (walls.rings, crate::kernel::cut::split_crossings(cut.segments, &walls.segments))
    };
    let segments = match under {
        Under::Flat(_) => segments,
        Under::Shell { bosses, .. } => {
            crate::kernel::cut::split_crossings(segments, &crate::base::underside::outlines(bosses))
        }
    };
    let fine = compact(triangulate(&rings, &segments)?);
    if fine.triangles.is_empty() {
        return Err(DesignError::Triangulation("the footprint triangulation is empty".into()));
    }
    Ok(fine)
}

/// A base solid: `footprint` extruded from `under` up to the terrain `tin`,
/// lowered by the indent of whichever of `beds` covers each point. Also
/// returns whether the code of [`Under::Flat`] was cut (always true for a
/// shell). Errors as [`extrude_stepped_labelled`], and if a boss of a shell reaches
/// the footprint's boundary.
pub fn extrude_base(
    footprint: &Polygon<f64>,
    tin: &TinSurface,
    beds: &Beds,
    min_thickness_mm: f64,
    under: Under,
) -> Result<(Solid, bool), DesignError> {
    let fine = fine_triangulation(footprint, tin, beds, &under)?;
    let levels = Levels::new(&fine, beds);
    let min = min_thickness_mm.max(1e-4);
    let mut b = top_cap(&fine, tin, &levels, under, min)?;
    let walls = boundary_edges(&fine.triangles);
    let cut_label = add_bottom(&mut b, &fine, &walls, &levels.owner, under, min)?;
    for s in &mut b.stacks {
        s.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    add_walls(&mut b, &fine, &levels);
    Ok((Solid { vertices: b.vertices, triangles: b.triangles }, cut_label))
}

/// The bed and level of every triangle of the fine triangulation, and which
/// triangle has each directed edge.
struct Levels<'a> {
    beds: &'a Beds<'a>,
    /// The bed each triangle's centroid lies in.
    tri_bed: Vec<Option<usize>>,
    /// Directed edge -> the triangle it belongs to.
    owner: HashMap<(u32, u32), usize>,
}

impl<'a> Levels<'a> {
    /// Finds every triangle's bed (by its centroid) and edge owners.
    fn new(fine: &Planar, beds: &'a Beds<'a>) -> Levels<'a> {
        let mut scratch = Vec::new();
        let tri_bed: Vec<Option<usize>> = fine
            .triangles
            .iter()
            .map(|t| {
                let p = t.map(|v| fine.points[v as usize]);
                beds.at([(p[0][0] + p[1][0] + p[2][0]) / 3.0, (p[0][1] + p[1][1] + p[2][1]) / 3.0], &mut scratch)
            })
            .collect();
        let mut owner: HashMap<(u32, u32), usize> = HashMap::with_capacity(fine.triangles.len() * 3);
        for (ti, t) in fine.triangles.iter().enumerate() {
            for k in 0..3 {
                owner.insert((t[k], t[(k + 1) % 3]), ti);
            }
        }
        Levels { beds, tri_bed, owner }
    }

    /// The level of triangle `t` (0: no bed).
    fn level(&self, t: usize) -> usize {
        self.tri_bed[t].map_or(0, |k| self.beds.level(k))
    }
}

/// A base solid being built.
struct Building {
    vertices: Vec<[f64; 3]>,
    triangles: Vec<[u32; 3]>,
    /// Per planar vertex: (z, solid vertex) of its copies on the vertical line.
    stacks: Vec<Vec<(f64, u32)>>,
    /// The bottom's vertex under each boundary vertex of the top.
    below: HashMap<u32, u32>,
}

/// The top cap: every triangle of `fine` lifted to the terrain lowered by
/// its level's indent, with one vertex copy per (vertex, level, pinch copy).
/// Errors where the top comes closer than `min` to what is under it.
fn top_cap(fine: &Planar, tin: &TinSurface, levels: &Levels, under: Under, min: f64) -> Result<Building, DesignError> {
    let indents = levels.beds.indents();
    let level = |t: usize| levels.level(t);
    let surface: Vec<f64> = fine.points.iter().map(|p| tin.height(p[0], p[1])).collect();
    let floor = |p: [f64; 2]| match under {
        Under::Flat(_) => 0.0,
        Under::Shell { surface, .. } => surface.height(p[0], p[1]),
    };
    let shifted = crate::base::pinch::shifted_corners(&fine.points, &fine.triangles, &levels.owner, &level, indents);
    let mut b = Building {
        vertices: Vec::new(),
        triangles: Vec::new(),
        stacks: vec![Vec::new(); fine.points.len()],
        below: HashMap::new(),
    };
    // (planar vertex, level, pinch copy) -> solid vertex.
    let mut copies: HashMap<(u32, usize, u32), u32> = HashMap::new();
    for (ti, t) in fine.triangles.iter().enumerate() {
        let l = level(ti);
        let mut out = [0u32; 3];
        for (k, &v) in t.iter().enumerate() {
            let (slot, p) = match shifted.get(&(ti as u32, v)) {
                Some(s) => (s.slot, s.pos),
                None => (0, fine.points[v as usize]),
            };
            if let Some(&id) = copies.get(&(v, l, slot)) {
                out[k] = id;
                continue;
            }
            let z = surface[v as usize] - indents[l];
            let f = floor(p);
            if !z.is_finite() || z - f < min {
                return Err(too_thin(levels, ti, p, z, f, min));
            }
            let id = b.vertices.len() as u32;
            b.vertices.push([p[0], p[1], z]);
            copies.insert((v, l, slot), id);
            if slot == 0 {
                b.stacks[v as usize].push((z, id));
            }
            out[k] = id;
        }
        b.triangles.push(out);
    }
    Ok(b)
}

/// The error for a top at `z` less than `min` above the floor `f` at `p`
/// in triangle `ti`: a bed too deep for a flat bottom, else too thin.
fn too_thin(levels: &Levels, ti: usize, p: [f64; 2], z: f64, f: f64, min: f64) -> DesignError {
    match levels.tri_bed[ti] {
        Some(b) if f == 0.0 => {
            DesignError::BedTooDeep { layer: levels.beds.layer(b).to_string(), x: p[0], y: p[1], floor: z, min }
        }
        _ => DesignError::TooThin { x: p[0], y: p[1], top: z, bottom: f, min },
    }
}

/// Adds the bottom under the top cap: flat at z = 0 (coarse if possible,
/// with the code cut in where it fits) or a shell's underside. Returns
/// whether the code was cut (always true for a shell).
fn add_bottom(
    b: &mut Building,
    fine: &Planar,
    walls: &[(u32, u32)],
    owner: &HashMap<(u32, u32), usize>,
    under: Under,
    min: f64,
) -> Result<bool, DesignError> {
    let (label, bosses) = match under {
        Under::Flat(label) => (label, None),
        Under::Shell { surface, bosses } => (None, Some((surface, bosses))),
    };
    let label = label.filter(|(letters, depth)| thick_above(&b.vertices, letters, depth + min));
    let engraved = label.and_then(|(letters, depth)| {
        crate::codes::engraved_bottom(fine, &crate::kernel::solid::boundary_loops(walls)?, letters, depth)
    });
    let cut_label = engraved.is_some() || bosses.is_some();
    let shell = match bosses {
        Some((surface, bosses)) => Some(crate::base::underside::underside(fine, walls, owner, surface, bosses)?),
        None => None,
    };
    if let Some(bottom) = engraved.or(shell) {
        let off = b.vertices.len() as u32;
        for (v, local) in &bottom.rim {
            b.below.insert(*v, local + off);
            b.stacks[*v as usize].push((bottom.vertices[*local as usize][2], local + off));
        }
        b.vertices.extend(bottom.vertices);
        b.triangles.extend(bottom.triangles.iter().map(|t| t.map(|v| v + off)));
    } else {
        add_flat_bottom(b, fine, walls);
    }
    Ok(cut_label)
}

/// Whether the lowest top vertex near `letters` (within 5 mm of their box)
/// is at least `need` high: thick enough above the code's pocket.
fn thick_above(vertices: &[[f64; 3]], letters: &MultiPolygon<f64>, need: f64) -> bool {
    let Some(b) = geo::BoundingRect::bounding_rect(letters) else { return false };
    let near = |v: &[f64; 3]| {
        v[0] > b.min().x - 5.0 && v[0] < b.max().x + 5.0 && v[1] > b.min().y - 5.0 && v[1] < b.max().y + 5.0
    };
    let low = vertices.iter().filter(|v| near(v)).map(|v| v[2]).fold(f64::INFINITY, f64::min);
    low >= need
}

/// Adds a flat bottom at z = 0: a coarse triangulation of the boundary if
/// it can be made, else the fine one, flipped.
fn add_flat_bottom(b: &mut Building, fine: &Planar, walls: &[(u32, u32)]) {
    let (bottom_pts, bottom_tris, bottom_of) = coarse_cap(fine, walls)
        .unwrap_or_else(|| (fine.points.clone(), fine.triangles.clone(), (0..fine.points.len() as u32).collect()));
    let off = b.vertices.len() as u32;
    for (bi, p) in bottom_pts.iter().enumerate() {
        b.vertices.push([p[0], p[1], 0.0]);
        let v = bottom_of[bi];
        b.below.insert(v, bi as u32 + off);
        if walls.binary_search_by(|e| e.0.cmp(&v)).is_ok() {
            b.stacks[v as usize].push((0.0, bi as u32 + off));
        }
    }
    b.triangles.extend(bottom_tris.iter().map(|t| [t[0] + off, t[2] + off, t[1] + off]));
}

/// Adds the walls: steps between levels, and the outer walls; each between
/// the copies the two triangles' top corners use.
fn add_walls(b: &mut Building, fine: &Planar, levels: &Levels) {
    let top: Vec<[u32; 3]> = b.triangles[..fine.triangles.len()].to_vec();
    for (ti, t) in fine.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, c) = (t[k], t[(k + 1) % 3]);
            let (ax, cx) = (top[ti][k], top[ti][(k + 1) % 3]);
            match levels.owner.get(&(c, a)) {
                Some(&t2) => {
                    if a < c && levels.level(t2) != levels.level(ti) {
                        let at = |v: u32| top[t2][fine.triangles[t2].iter().position(|&x| x == v).unwrap_or(0)];
                        wall(&b.stacks, &b.vertices, [a, c], [ax, cx], [at(a), at(c)], &mut b.triangles);
                    }
                }
                None => {
                    let (ay, cy) = (b.below[&a], b.below[&c]);
                    wall(&b.stacks, &b.vertices, [a, c], [ax, cx], [ay, cy], &mut b.triangles);
                }
            }
        }
    }
}

/// The side of a wall at planar vertex `v`: `from`, the copies on the
/// vertical line at `v` strictly between the heights of `from` and `to` in
/// order, then `to` (solid vertices).
fn side(stacks: &[Vec<(f64, u32)>], vertices: &[[f64; 3]], v: u32, from: u32, to: u32) -> Vec<u32> {
    let (z0, z1) = (vertices[from as usize][2], vertices[to as usize][2]);
    let (lo, hi) = (z0.min(z1), z0.max(z1));
    let mut mid: Vec<u32> = stacks[v as usize].iter().filter(|(z, _)| *z > lo && *z < hi).map(|&(_, id)| id).collect();
    if z0 > z1 {
        mid.reverse();
    }
    let mut s = Vec::with_capacity(mid.len() + 2);
    s.push(from);
    s.extend(mid);
    s.push(to);
    s
}

/// The wall under planar edge `a → b`: the polygon `b_x → a_x → (down or up
/// the side at a) → a_y → b_y → (the side at b) → b_x`, triangulated as a
/// strip between its two vertical sides.
fn wall(
    stacks: &[Vec<(f64, u32)>],
    vertices: &[[f64; 3]],
    [a, b]: [u32; 2],
    [ax, bx]: [u32; 2],
    [ay, by]: [u32; 2],
    out: &mut Vec<[u32; 3]>,
) {
    let p = side(stacks, vertices, a, ax, ay);
    let q = side(stacks, vertices, b, bx, by);
    let frac = |s: &[u32], i: usize| {
        let z = |k: usize| vertices[s[k] as usize][2];
        (z(i) - z(0)).abs() / (z(s.len() - 1) - z(0)).abs().max(1e-300)
    };
    let (m, n) = (p.len() - 1, q.len() - 1);
    let (mut i, mut j) = (0, 0);
    while i < m || j < n {
        if j == n || (i < m && frac(&p, i + 1) <= frac(&q, j + 1)) {
            out.push([q[j], p[i], p[i + 1]]);
            i += 1;
        } else {
            out.push([q[j], p[i], q[j + 1]]);
            j += 1;
        }
    }
}
