//! Cutting a code into a piece's bottom as a pocket `depth_mm` deep.
//!
//! The bottom cap is built 2.5D like everything else: the bottom is the
//! footprint's boundary triangulated at z = 0 with the letters' outlines as
//! holes, the letters' areas triangulated at z = depth, and a vertical wall
//! along every letter outline between the two. The letters stay clear of
//! the piece's boundary, so nothing else changes.

use std::collections::HashMap;

use geo::{BoundingRect, Contains};
use geo_types::{MultiPolygon, Point, Polygon};

use crate::kernel::footprint::{oriented_rings, outline_segments, Ring};
use crate::kernel::planar::{triangulate, Planar};
use crate::kernel::solid::{between, caps, compact, Bottom, ExtrudeOptions, Solid, Surface, MIN_GAP_MM};
use crate::DesignError;

/// [`crate::extrude`] with `pockets` (areas inside the footprint, depth in
/// mm) cut up into the bottom: inside them the bottom is raised by the
/// depth, with vertical walls around (an engraved code). Also returns
/// whether they were cut: not where the piece is thinner than the depth plus
/// the minimum thickness.
pub(crate) fn extrude_with_pockets(
    footprint: &Polygon<f64>,
    top: &dyn Surface,
    bottom: &dyn Surface,
    opts: &ExtrudeOptions,
    pockets: Option<(&MultiPolygon<f64>, f64)>,
) -> Result<(Solid, bool), DesignError> {
    let outlines = pockets.map(|(mp, _)| outline_segments(mp)).unwrap_or_default();
    let caps = caps(footprint, top, bottom, &outlines)?;
    if let Some((mp, depth)) = pockets {
        let min = opts.min_thickness_mm.max(MIN_GAP_MM);
        if let Some(s) = pocketed(&caps.fine, &caps.walls, top, bottom, min, mp, depth)? {
            return Ok((s, true));
        }
    }
    Ok((between(&caps, top, bottom, opts)?, false))
}

/// The flat bottom at z = 0 of a footprint whose boundary loops are `loops`
/// (as points of `fine`, walked along its boundary edges), with `letters`
/// cut `depth` deep. `None` if a triangulation fails (the caller then builds
/// the bottom without the code).
pub(crate) fn engraved_bottom(
    fine: &Planar,
    loops: &[Vec<u32>],
    letters: &MultiPolygon<f64>,
    depth: f64,
) -> Option<Bottom> {
    let glyphs = oriented_rings(letters);
    let mut rings: Vec<Ring> = loops.iter().map(|l| l.iter().map(|&v| fine.points[v as usize]).collect()).collect();
    rings.extend(glyphs.iter().flatten().cloned());
    let floor = compact(triangulate(&rings, &[]).ok()?);
    let mut vertices: Vec<[f64; 3]> = floor.points.iter().map(|p| [p[0], p[1], 0.0]).collect();
    let mut triangles: Vec<[u32; 3]> = floor.triangles.iter().map(|t| [t[0], t[2], t[1]]).collect();
    let at: HashMap<(u64, u64), u32> =
        floor.points.iter().enumerate().map(|(i, p)| ((p[0].to_bits(), p[1].to_bits()), i as u32)).collect();
    let key = |p: [f64; 2]| (p[0].to_bits(), p[1].to_bits());
    let mut rim = Vec::new();
    for l in loops {
        for &v in l {
            rim.push((v, *at.get(&key(fine.points[v as usize]))?));
        }
    }
    for g in &glyphs {
        let pocket = compact(triangulate(g, &[]).ok()?);
        let off = vertices.len() as u32;
        vertices.extend(pocket.points.iter().map(|p| [p[0], p[1], depth]));
        triangles.extend(pocket.triangles.iter().map(|t| [t[0] + off, t[2] + off, t[1] + off]));
        let up: HashMap<(u64, u64), u32> =
            pocket.points.iter().enumerate().map(|(i, p)| (key(*p), i as u32 + off)).collect();
        // The pocket's walls: along each outline edge a -> b (letter on the left).
        for r in g {
            for i in 0..r.len() {
                let (a, b) = (r[i], r[(i + 1) % r.len()]);
                let (a0, b0) = (*at.get(&key(a))?, *at.get(&key(b))?);
                let (a1, b1) = (*up.get(&key(a))?, *up.get(&key(b))?);
                triangles.push([b0, a0, a1]);
                triangles.push([b0, a1, b1]);
            }
        }
    }
    Some(Bottom { vertices, triangles, rim })
}

/// Which triangles of `fine` lie in `pockets`, by their centroids; `None`
/// if `pockets` is empty.
fn inside_pockets(fine: &Planar, pockets: &MultiPolygon<f64>) -> Option<Vec<bool>> {
    let b = pockets.bounding_rect()?;
    let inside = fine
        .triangles
        .iter()
        .map(|t| {
            let p = t.map(|v| fine.points[v as usize]);
            let c = [(p[0][0] + p[1][0] + p[2][0]) / 3.0, (p[0][1] + p[1][1] + p[2][1]) / 3.0];
            c[0] >= b.min().x
                && c[0] <= b.max().x
                && c[1] >= b.min().y
                && c[1] <= b.max().y
                && pockets.contains(&Point::new(c[0], c[1]))
        })
        .collect();
    Some(inside)
}

/// A solid between `top` and `bottom` over the triangulation `fine` (whose
/// boundary edges are `walls`), with the bottom raised by `depth` over the
/// triangles inside `pockets`. `Ok(None)` if a pocket reaches the boundary or
/// leaves less than `min` mm above it; `Err` if the piece itself is too thin.
fn pocketed(
    fine: &Planar,
    walls: &[(u32, u32)],
    top: &dyn Surface,
    bottom: &dyn Surface,
    min: f64,
    pockets: &MultiPolygon<f64>,
    depth: f64,
) -> Result<Option<Solid>, DesignError> {
    let Some(inside) = inside_pockets(fine, pockets) else { return Ok(None) };
    let owner: HashMap<(u32, u32), usize> = fine
        .triangles
        .iter()
        .enumerate()
        .flat_map(|(ti, t)| (0..3).map(move |k| ((t[k], t[(k + 1) % 3]), ti)))
        .collect();
    if walls.iter().any(|e| inside[owner[e]]) {
        return Ok(None);
    }
    let n = fine.points.len() as u32;
    let mut vertices = Vec::with_capacity(2 * n as usize);
    let mut floor = Vec::with_capacity(n as usize);
    for p in &fine.points {
        let (t, b) = (top.height(p[0], p[1]), bottom.height(p[0], p[1]));
        if !t.is_finite() || !b.is_finite() || t - b < min {
            return Err(DesignError::TooThin { x: p[0], y: p[1], top: t, bottom: b, min });
        }
        vertices.push([p[0], p[1], t]);
        floor.push(b);
    }
    for (p, &b) in fine.points.iter().zip(&floor) {
        vertices.push([p[0], p[1], b]);
    }
    let mut raised = vec![u32::MAX; n as usize];
    for (ti, t) in fine.triangles.iter().enumerate() {
        if !inside[ti] {
            continue;
        }
        for &v in t {
            if raised[v as usize] == u32::MAX {
                let z = floor[v as usize] + depth;
                if vertices[v as usize][2] - z < min {
                    return Ok(None);
                }
                raised[v as usize] = vertices.len() as u32;
                vertices.push([fine.points[v as usize][0], fine.points[v as usize][1], z]);
            }
        }
    }
    let mut triangles: Vec<[u32; 3]> = fine.triangles.clone();
    for (ti, t) in fine.triangles.iter().enumerate() {
        let low = |v: u32| if inside[ti] { raised[v as usize] } else { v + n };
        triangles.push([low(t[0]), low(t[2]), low(t[1])]);
        // The pocket's wall under an edge a -> b of a triangle outside it.
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            if !inside[ti] && owner.get(&(b, a)).is_some_and(|&o| inside[o]) {
                let (a0, b0, a1, b1) = (a + n, b + n, raised[a as usize], raised[b as usize]);
                triangles.push([a0, b0, b1]);
                triangles.push([a0, b1, a1]);
            }
        }
    }
    for &(a, b) in walls {
        triangles.push([b, a, a + n]);
        triangles.push([b, a + n, b + n]);
    }
    Ok(Some(Solid { vertices, triangles }))
}
