//! Piece codes engraved into the flat bottom of a piece (paper §1, coding).
//!
//! The code is written with the stroke font ([`crate::font`]), mirrored so it
//! reads correctly when the piece is turned over, at the largest size that
//! fits inside the piece with a margin, and cut into the bottom as a pocket
//! `depth_mm` deep. The bottom cap is built 2.5D like everything else: the
//! bottom is the footprint's boundary triangulated at z = 0 with the letters'
//! outlines as holes, the letters' areas triangulated at z = depth, and a
//! vertical wall along every letter outline between the two. The letters stay
//! clear of the piece's boundary, so nothing else changes.

use std::collections::HashMap;

use geo::{Area, BoundingRect, Contains};
use geo_types::{Coord, LineString, MultiPolygon, Point, Polygon};
use serde::{Deserialize, Serialize};

use crate::footprint::{signed_area2, snap2, Ring};
use crate::planar::{triangulate, Planar};
use crate::seggrid::{Seg, SegGrid};
use crate::solid::{compact, Solid, Surface};
use crate::DesignError;

/// How codes are engraved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LabelParams {
    /// Depth of the engraving (mm).
    pub depth_mm: f64,
    /// Width of the letters' strokes (mm).
    pub stroke_mm: f64,
    /// The smallest letter height (mm) worth engraving; pieces with no room
    /// for it are not engraved (and say so).
    pub min_height_mm: f64,
    /// The largest letter height (mm).
    pub max_height_mm: f64,
    /// Clearance (mm) between the letters and the piece's edge.
    pub margin_mm: f64,
}

impl Default for LabelParams {
    /// 0.6 mm deep (three 0.2 mm layers), 0.8 mm strokes (two 0.4 mm lines),
    /// letters 3 to 8 mm tall, 1.5 mm from the edge.
    fn default() -> Self {
        LabelParams { depth_mm: 0.6, stroke_mm: 0.8, min_height_mm: 3.0, max_height_mm: 8.0, margin_mm: 1.5 }
    }
}

/// A placed, mirrored code: the letters' outlines (model mm) and their height.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// The letters, as they are cut into the bottom (mirrored seen from above).
    pub letters: MultiPolygon<f64>,
    /// Letter height (mm).
    pub height_mm: f64,
}

/// Directions (degrees) a code may run in.
const ANGLES: [f64; 12] = [0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0, 150.0, 165.0];

/// How many of the points farthest from the boundary are tried as centres.
const CENTRES: usize = 16;

/// Whether the rectangle `corners` (in order) lies inside `island`: its
/// centre is inside, and no boundary segment crosses or lies in it.
fn rect_inside(corners: &[[f64; 2]; 4], grid: &SegGrid, scratch: &mut Vec<u32>) -> bool {
    let (lo, hi) = crate::footprint::bounds(corners.iter().copied());
    grid.query([lo, hi], scratch);
    let orient = |a: [f64; 2], b: [f64; 2], c: [f64; 2]| (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    let inside = |q: [f64; 2]| (0..4).all(|k| orient(corners[k], corners[(k + 1) % 4], q) > 0.0);
    let crosses = |s: &Seg, e: [[f64; 2]; 2]| {
        let (d1, d2) = (orient(e[0], e[1], s[0]), orient(e[0], e[1], s[1]));
        let (d3, d4) = (orient(s[0], s[1], e[0]), orient(s[0], s[1], e[1]));
        (d1 > 0.0) != (d2 > 0.0) && (d3 > 0.0) != (d4 > 0.0)
    };
    scratch.iter().all(|&i| {
        let s = &grid.segs[i as usize];
        !inside(s[0]) && !inside(s[1]) && (0..4).all(|k| !crosses(s, [corners[k], corners[(k + 1) % 4]]))
    })
}

/// Places `code` inside `island` (model mm): at the largest letter height
/// between the minimum and the maximum for which the code's box plus the
/// margin fits inside, trying the sampled points farthest from the boundary
/// as centres and every 15° as direction. `Err` says why it does not fit.
pub fn place(code: &str, island: &Polygon<f64>, p: &LabelParams) -> Result<Label, String> {
    let Some(b) = island.bounding_rect() else { return Err("the piece has no area".into()) };
    let segs: Vec<Seg> = std::iter::once(island.exterior())
        .chain(island.interiors())
        .flat_map(|r| r.lines().map(|l| [[l.start.x, l.start.y], [l.end.x, l.end.y]]))
        .collect();
    let grid = SegGrid::new(segs);
    let mut scratch = Vec::new();
    let n = 48;
    let (w, h) = (b.width(), b.height());
    let mut centres: Vec<([f64; 2], f64)> = Vec::new();
    for i in 0..=n {
        for j in 0..=n {
            let c = [
                b.min().x + w * (i as f64 + 0.5) / (n as f64 + 1.0),
                b.min().y + h * (j as f64 + 0.5) / (n as f64 + 1.0),
            ];
            if !island.contains(&Point::new(c[0], c[1])) {
                continue;
            }
            let r = w.max(h);
            centres.push((c, grid.distance_within(c, r, &mut scratch).unwrap_or(r)));
        }
    }
    if centres.is_empty() {
        return Err("no point inside the piece".into());
    }
    centres.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0[0].total_cmp(&y.0[0])).then(x.0[1].total_cmp(&y.0[1])));
    centres.truncate(CENTRES);
    // The box of the letters (plus half a stroke) and the margin, centred on c, turned by a.
    let corners = |c: [f64; 2], a: f64, height: f64| {
        let hw = (crate::font::text_width(code, height) + p.stroke_mm) / 2.0 + p.margin_mm;
        let hh = (height + p.stroke_mm) / 2.0 + p.margin_mm;
        let (sn, cs) = a.to_radians().sin_cos();
        [[-hw, -hh], [hw, -hh], [hw, hh], [-hw, hh]].map(|[x, y]| [c[0] + x * cs - y * sn, c[1] + x * sn + y * cs])
    };
    let mut fit = |height: f64| -> Option<([f64; 2], f64)> {
        for &(c, room) in &centres {
            // Too far from the boundary for even the box's half height: no direction fits.
            if room < (height + p.stroke_mm) / 2.0 + p.margin_mm {
                continue;
            }
            for a in ANGLES {
                if rect_inside(&corners(c, a, height), &grid, &mut scratch) {
                    return Some((c, a));
                }
            }
        }
        None
    };
    let Some(mut at) = fit(p.min_height_mm) else {
        return Err(format!(
            "no room for {:.1} mm letters: the piece is at most {:.1} mm wide",
            p.min_height_mm,
            2.0 * centres[0].1
        ));
    };
    // The largest height that fits, to 0.1 mm.
    let (mut lo, mut hi) = (p.min_height_mm, p.max_height_mm);
    if let Some(x) = fit(hi) {
        (lo, at) = (hi, x);
    }
    while hi - lo > 0.1 {
        let m = (lo + hi) / 2.0;
        match fit(m) {
            Some(x) => (lo, at) = (m, x),
            None => hi = m,
        }
    }
    let height = lo;
    let (centre, angle) = at;
    let text = crate::font::text_outline(code, height, p.stroke_mm);
    let tw = crate::font::text_width(code, height);
    let (sn, cs) = angle.to_radians().sin_cos();
    // Mirrored in x, then turned: it reads right when the piece is turned over.
    let map = |c: &Coord<f64>| {
        let (x, y) = (-(c.x - tw / 2.0), c.y - height / 2.0);
        let q = snap2([centre[0] + x * cs - y * sn, centre[1] + x * sn + y * cs]);
        Coord { x: q[0], y: q[1] }
    };
    let ring = |ls: &LineString<f64>| LineString(ls.0.iter().map(map).collect());
    let letters = MultiPolygon(
        text.0
            .iter()
            .map(|poly| Polygon::new(ring(poly.exterior()), poly.interiors().iter().map(ring).collect()))
            .filter(|poly| poly.unsigned_area() > 1e-6)
            .collect(),
    );
    if letters.0.is_empty() {
        return Err("the code has no visible characters".into());
    }
    Ok(Label { letters, height_mm: height })
}

/// The rings of `mp` without their closing points: outer rings
/// counter-clockwise, holes clockwise.
fn oriented_rings(mp: &MultiPolygon<f64>) -> Vec<Vec<Ring>> {
    mp.0.iter()
        .map(|poly| {
            std::iter::once(poly.exterior())
                .chain(poly.interiors())
                .enumerate()
                .map(|(k, ls)| {
                    let mut r: Ring = ls.0.iter().map(|c| [c.x, c.y]).collect();
                    if r.len() > 1 && r.first() == r.last() {
                        r.pop();
                    }
                    if (k == 0) != (signed_area2(&r) > 0.0) {
                        r.reverse();
                    }
                    r
                })
                .collect()
        })
        .collect()
}

/// A flat bottom with a code cut into it: vertices (model mm), outward
/// triangles, and for every boundary vertex of the footprint its vertex here.
pub(crate) struct Bottom {
    pub vertices: Vec<[f64; 3]>,
    pub triangles: Vec<[u32; 3]>,
    pub rim: Vec<(u32, u32)>,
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

/// The outline segments of `mp` (every ring, closed).
pub(crate) fn outline_segments(mp: &MultiPolygon<f64>) -> Vec<Seg> {
    oriented_rings(mp).iter().flatten().flat_map(|r| (0..r.len()).map(move |i| [r[i], r[(i + 1) % r.len()]])).collect()
}

/// A solid between `top` and `bottom` over the triangulation `fine` (whose
/// boundary edges are `walls`), with the bottom raised by `depth` over the
/// triangles inside `pockets`. `Ok(None)` if a pocket reaches the boundary or
/// leaves less than `min` mm above it; `Err` if the piece itself is too thin.
pub(crate) fn pocketed(
    fine: &Planar,
    walls: &[(u32, u32)],
    top: &dyn Surface,
    bottom: &dyn Surface,
    min: f64,
    pockets: &MultiPolygon<f64>,
    depth: f64,
) -> Result<Option<Solid>, DesignError> {
    let Some(b) = pockets.bounding_rect() else { return Ok(None) };
    let inside: Vec<bool> = fine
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
