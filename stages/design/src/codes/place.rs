//! Placing a piece's code (paper §1, coding): the largest letters that fit
//! inside the piece with a margin, written with the stroke font, mirrored so
//! they read correctly when the piece is turned over.

use geo::{Area, BoundingRect, Contains};
use geo_types::{Coord, LineString, MultiPolygon, Point, Polygon};
use landscaper_geom::{Seg, SegGrid};
use serde::{Deserialize, Serialize};

use crate::kernel::footprint::snap2;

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
    let (lo, hi) = landscaper_geom::bounds(corners.iter().copied());
    grid.query([lo, hi], scratch);
    let orient = landscaper_geom::cross;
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

/// The sampled points inside `island` farthest from its boundary (at most
/// [`CENTRES`]), each with its distance from the boundary, farthest first.
fn centres(island: &Polygon<f64>, grid: &SegGrid) -> Vec<([f64; 2], f64)> {
    let Some(b) = island.bounding_rect() else { return Vec::new() };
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
    centres.sort_by(|x, y| y.1.total_cmp(&x.1).then(x.0[0].total_cmp(&y.0[0])).then(x.0[1].total_cmp(&y.0[1])));
    centres.truncate(CENTRES);
    centres
}

/// The outlines of `code` in letters `height` tall with strokes `stroke`
/// wide, centred on `centre`, mirrored in x (so they read right when the
/// piece is turned over) and turned by `angle` degrees.
fn letters(code: &str, height: f64, stroke: f64, centre: [f64; 2], angle: f64) -> MultiPolygon<f64> {
    let text = landscaper_geom::text_outline(code, height, stroke);
    let tw = landscaper_geom::text_width(code, height);
    let (sn, cs) = angle.to_radians().sin_cos();
    let map = |c: &Coord<f64>| {
        let (x, y) = (-(c.x - tw / 2.0), c.y - height / 2.0);
        let q = snap2([centre[0] + x * cs - y * sn, centre[1] + x * sn + y * cs]);
        Coord { x: q[0], y: q[1] }
    };
    let ring = |ls: &LineString<f64>| LineString(ls.0.iter().map(map).collect());
    MultiPolygon(
        text.0
            .iter()
            .map(|poly| Polygon::new(ring(poly.exterior()), poly.interiors().iter().map(ring).collect()))
            .filter(|poly| poly.unsigned_area() > 1e-6)
            .collect(),
    )
}

/// Places `code` inside `island` (model mm): at the largest letter height
/// between the minimum and the maximum for which the code's box plus the
/// margin fits inside, trying the sampled points farthest from the boundary
/// as centres and every 15° as direction. `Err` says why it does not fit.
pub fn place(code: &str, island: &Polygon<f64>, p: &LabelParams) -> Result<Label, String> {
    if island.bounding_rect().is_none() {
        return Err("the piece has no area".into());
    }
    let segs: Vec<Seg> = std::iter::once(island.exterior())
        .chain(island.interiors())
        .flat_map(|r| r.lines().map(|l| [[l.start.x, l.start.y], [l.end.x, l.end.y]]))
        .collect();
    let grid = SegGrid::new(segs);
    let mut scratch = Vec::new();
    let centres = centres(island, &grid);
    if centres.is_empty() {
        return Err("no point inside the piece".into());
    }
    // The box of the letters (plus half a stroke) and the margin, centred on c, turned by a.
    let corners = |c: [f64; 2], a: f64, height: f64| {
        let hw = (landscaper_geom::text_width(code, height) + p.stroke_mm) / 2.0 + p.margin_mm;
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
    let letters = letters(code, height, p.stroke_mm, centre, angle);
    if letters.0.is_empty() {
        return Err("the code has no visible characters".into());
    }
    Ok(Label { letters, height_mm: height })
}
