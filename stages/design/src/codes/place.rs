//! Placing a piece's code (paper §1, coding): the largest letters that fit
//! inside the piece with a margin, written with the stroke font, mirrored so
//! they read correctly when the piece is turned over.
//!
//! Small pieces get smaller letters (down to `min_height_mm`, with strokes
//! thinned to `0.225 × height` but never under `min_stroke_mm`, and the land
//! between glyphs at least a stroke), a narrower margin (down to
//! `min_margin_mm`), and the code on two lines where that gives larger
//! letters: split at its `-` (`F12` over `C1R1`) or between the layer's
//! letters and the feature's number (`BU` over `17`). Every layout is tried
//! in every direction in steps of 15°.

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
    /// Width of the letters' strokes (mm), at the largest.
    pub stroke_mm: f64,
    /// The thinnest stroke (mm): small letters get thinner strokes down to it.
    pub min_stroke_mm: f64,
    /// The smallest letter height (mm) worth engraving; pieces with no room
    /// for it are not engraved (and say so).
    pub min_height_mm: f64,
    /// The largest letter height (mm).
    pub max_height_mm: f64,
    /// Clearance (mm) between the letters and the piece's edge.
    pub margin_mm: f64,
    /// The smallest clearance (mm) a small piece may leave.
    pub min_margin_mm: f64,
}

impl Default for LabelParams {
    /// 0.6 mm deep (three 0.2 mm layers), strokes 0.8 mm (two 0.4 mm lines)
    /// down to 0.45 mm (one line), letters 2 to 8 mm tall, 1.5 mm from the
    /// edge, or 0.45 mm (one line) on small pieces.
    fn default() -> Self {
        LabelParams {
            depth_mm: 0.6,
            stroke_mm: 0.8,
            min_stroke_mm: 0.45,
            min_height_mm: 2.0,
            max_height_mm: 8.0,
            margin_mm: 1.5,
            min_margin_mm: 0.45,
        }
    }
}

/// Strokes of small letters are this fraction of their height (0.45 mm at
/// 2 mm, the full 0.8 mm from 3.6 mm up).
const STROKE_PER_HEIGHT: f64 = 0.225;

impl LabelParams {
    /// The stroke of letters `height` tall.
    pub fn stroke(&self, height: f64) -> f64 {
        (STROKE_PER_HEIGHT * height).min(self.stroke_mm).max(self.min_stroke_mm.min(self.stroke_mm))
    }
}

/// A placed, mirrored code: the letters' outlines (model mm) and their size.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// The letters, as they are cut into the bottom (mirrored seen from above).
    pub letters: MultiPolygon<f64>,
    /// Letter height (mm).
    pub height_mm: f64,
    /// Stroke width (mm).
    pub stroke_mm: f64,
    /// The lines the code is written on (one or two).
    pub lines: Vec<String>,
    /// The centre of the letters (model mm) and their direction (degrees,
    /// counter-clockwise, as read from below).
    pub centre: [f64; 2],
    /// See `centre`.
    pub angle_deg: f64,
}

impl Label {
    /// What the pieces record of it: all but the letters' outlines.
    pub fn engraving(&self) -> crate::Engraving {
        crate::Engraving {
            height_mm: self.height_mm,
            stroke_mm: self.stroke_mm,
            lines: self.lines.clone(),
            centre: self.centre,
            angle_deg: self.angle_deg,
        }
    }
}

/// Baseline to baseline of two lines, in letter heights.
const LINE_STEP: f64 = 1.5;

/// The ways `code` can be written: on one line, and on two where it splits
/// (at its first `-`, else between leading letters and the digits after).
fn layouts(code: &str) -> Vec<Vec<String>> {
    let mut out = vec![vec![code.to_string()]];
    let split = code.split_once('-').map(|(a, b)| (a.to_string(), b.to_string())).or_else(|| {
        let k = code.find(|c: char| c.is_ascii_digit())?;
        (k > 0 && code[k..].chars().all(|c| c.is_ascii_digit())).then(|| (code[..k].to_string(), code[k..].to_string()))
    });
    if let Some((a, b)) = split.filter(|(a, b)| !a.is_empty() && !b.is_empty()) {
        out.push(vec![a, b]);
    }
    out
}

/// The size (mm) of `lines` written `height` tall with strokes `stroke`,
/// outlines included.
fn block_size(lines: &[String], height: f64, stroke: f64) -> [f64; 2] {
    let w = lines.iter().map(|l| landscaper_geom::text_width(l, height, stroke)).fold(0.0, f64::max);
    let n = lines.len() as f64;
    [w + stroke, height * (1.0 + LINE_STEP * (n - 1.0)) + stroke]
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

/// The outlines of `lines` in letters `height` tall with strokes `stroke`
/// wide, each line centred, the block centred on `centre`, mirrored in x (so
/// they read right when the piece is turned over) and turned by `angle`
/// degrees.
fn letters(lines: &[String], height: f64, stroke: f64, centre: [f64; 2], angle: f64) -> MultiPolygon<f64> {
    let (sn, cs) = angle.to_radians().sin_cos();
    let n = lines.len() as f64;
    let mut out = Vec::new();
    for (k, line) in lines.iter().enumerate() {
        let text = landscaper_geom::text_outline(line, height, stroke);
        let tw = landscaper_geom::text_width(line, height, stroke);
        // The first line on top; the block's middle at y = 0.
        let y0 = LINE_STEP * height * ((n - 1.0) / 2.0 - k as f64) - height / 2.0;
        let map = |c: &Coord<f64>| {
            let (x, y) = (-(c.x - tw / 2.0), c.y + y0);
            let q = snap2([centre[0] + x * cs - y * sn, centre[1] + x * sn + y * cs]);
            Coord { x: q[0], y: q[1] }
        };
        let ring = |ls: &LineString<f64>| LineString(ls.0.iter().map(map).collect());
        out.extend(
            text.0
                .iter()
                .map(|poly| Polygon::new(ring(poly.exterior()), poly.interiors().iter().map(ring).collect()))
                .filter(|poly| poly.unsigned_area() > 1e-6),
        );
    }
    MultiPolygon(out)
}

/// Where one layout goes: the largest height that fits, its centre and angle.
struct Fitted {
    height: f64,
    centre: [f64; 2],
    angle: f64,
}

/// The boundary of `island` and the sampled points farthest from it.
struct Room {
    grid: SegGrid,
    centres: Vec<([f64; 2], f64)>,
}

impl Room {
    /// The largest height between the minimum and the maximum (to 0.1 mm) at
    /// which `lines` with `margin` fit, trying the centres and every 15°.
    fn fit(&self, lines: &[String], margin: f64, p: &LabelParams, scratch: &mut Vec<u32>) -> Option<Fitted> {
        let corners = |c: [f64; 2], a: f64, height: f64| {
            let [w, h] = block_size(lines, height, p.stroke(height));
            let (hw, hh) = (w / 2.0 + margin, h / 2.0 + margin);
            let (sn, cs) = a.to_radians().sin_cos();
            [[-hw, -hh], [hw, -hh], [hw, hh], [-hw, hh]].map(|[x, y]| [c[0] + x * cs - y * sn, c[1] + x * sn + y * cs])
        };
        let mut at = |height: f64| -> Option<Fitted> {
            let half = block_size(lines, height, p.stroke(height))[1] / 2.0 + margin;
            for &(c, room) in &self.centres {
                // Too far from the boundary for even the box's half height: no direction fits.
                if room < half {
                    continue;
                }
                for a in ANGLES {
                    if rect_inside(&corners(c, a, height), &self.grid, scratch) {
                        return Some(Fitted { height, centre: c, angle: a });
                    }
                }
            }
            None
        };
        let mut best = at(p.min_height_mm)?;
        let (mut lo, mut hi) = (p.min_height_mm, p.max_height_mm);
        if let Some(x) = at(hi) {
            return Some(x);
        }
        while hi - lo > 0.1 {
            let m = (lo + hi) / 2.0;
            match at(m) {
                Some(x) => (lo, best) = (m, x),
                None => hi = m,
            }
        }
        Some(best)
    }
}

/// A two-line layout is taken only if its letters are this much larger.
const TWO_LINES_GAIN: f64 = 1.15;

/// Places `code` inside `island` (model mm): the layout (one line or two,
/// the full margin or the smallest) with the largest letters between the
/// minimum and the maximum height whose box plus the margin fits inside,
/// trying the sampled points farthest from the boundary as centres and
/// every 15° as direction. `Err` says why it does not fit.
pub fn place(code: &str, island: &Polygon<f64>, p: &LabelParams) -> Result<Label, String> {
    if island.bounding_rect().is_none() {
        return Err("the piece has no area".into());
    }
    let segs: Vec<Seg> = std::iter::once(island.exterior())
        .chain(island.interiors())
        .flat_map(|r| r.lines().map(|l| [[l.start.x, l.start.y], [l.end.x, l.end.y]]))
        .collect();
    let grid = SegGrid::new(segs);
    let centres = centres(island, &grid);
    if centres.is_empty() {
        return Err("no point inside the piece".into());
    }
    let room = Room { grid, centres };
    let mut scratch = Vec::new();
    let margins = [p.margin_mm, p.min_margin_mm.min(p.margin_mm)];
    let mut best: Option<(Vec<String>, Fitted)> = None;
    for (k, lines) in layouts(code).into_iter().enumerate() {
        let gain = if k == 0 { 1.0 } else { TWO_LINES_GAIN };
        for &m in margins.iter().take(if margins[1] < margins[0] { 2 } else { 1 }) {
            let Some(f) = room.fit(&lines, m, p, &mut scratch) else { continue };
            if best.as_ref().is_none_or(|(_, b)| f.height > b.height * gain + 1e-9) {
                best = Some((lines.clone(), f));
            }
            // The full margin fitted: a smaller one is not needed.
            break;
        }
    }
    let Some((lines, f)) = best else {
        return Err(format!(
            "no room for {:.1} mm letters: the piece is at most {:.1} mm wide",
            p.min_height_mm,
            2.0 * room.centres[0].1
        ));
    };
    let stroke = p.stroke(f.height);
    let letters = letters(&lines, f.height, stroke, f.centre, f.angle);
    if letters.0.is_empty() {
        return Err("the code has no visible characters".into());
    }
    Ok(Label { letters, height_mm: f.height, stroke_mm: stroke, lines, centre: f.centre, angle_deg: f.angle })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_split_at_the_dash_or_before_the_number() {
        assert_eq!(layouts("F12-C1R1"), vec![vec!["F12-C1R1".to_string()], vec!["F12".into(), "C1R1".into()]]);
        assert_eq!(layouts("BU17"), vec![vec!["BU17".to_string()], vec!["BU".into(), "17".into()]]);
        assert_eq!(layouts("W"), vec![vec!["W".to_string()]]);
    }

    #[test]
    fn a_small_piece_gets_small_letters_on_two_lines() {
        // An 11 × 9 mm piece: "F12-C1R1" cannot fit on one line in 2 mm letters.
        let sq =
            Polygon::new(LineString::from(vec![(0.0, 0.0), (11.0, 0.0), (11.0, 9.0), (0.0, 9.0), (0.0, 0.0)]), vec![]);
        let l = place("F12-C1R1", &sq, &LabelParams::default()).expect("fits");
        assert_eq!(l.lines.len(), 2, "{l:?}");
        assert!(l.height_mm >= 2.0 && l.stroke_mm >= 0.45, "{l:?}");
        assert!(l.letters.0.iter().all(|q| q.exterior().0.iter().all(|c| sq.contains(c))));
        // A whole small feature's code fits a 7.5 mm square, on two lines.
        let small =
            Polygon::new(LineString::from(vec![(0.0, 0.0), (7.5, 0.0), (7.5, 7.5), (0.0, 7.5), (0.0, 0.0)]), vec![]);
        assert_eq!(place("BU17", &small, &LabelParams::default()).unwrap().lines, vec!["BU", "17"]);
        // A long piece keeps one line.
        let bar =
            Polygon::new(LineString::from(vec![(0.0, 0.0), (60.0, 0.0), (60.0, 9.0), (0.0, 9.0), (0.0, 0.0)]), vec![]);
        assert_eq!(place("F12-C1R1", &bar, &LabelParams::default()).unwrap().lines.len(), 1);
    }
}
