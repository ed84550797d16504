//! A small stroke font for the piece codes (`B-C1R2`, `RO-C1R2d`), engraved
//! into printed pieces and drawn in the pictures.
//!
//! Every glyph is a few polylines on a grid 8 steps wide and 12 steps tall,
//! one step being `height / 12`, the baseline at step 0:
//!
//! * capitals and digits span steps 0..12 (the cap height);
//! * lowercase letters are real lowercase with an x-height of 8 steps and
//!   ascenders to 12; as nothing may go below the baseline, the letters with
//!   descenders (`g j p q y`) have their bowl raised to steps 4..12 and the
//!   descender reaching down to 0 (`j` stays on the baseline, hooked);
//! * `-` is at mid cap height, `_` on the baseline, `.` a short blob on it;
//!   the pictures' captions also have `: , · % ( ) / –` and `©`;
//!   a space (any whitespace) is a gap; any other character is a small box.
//!
//! The font is monospaced: every glyph lies in a cell 8 steps (2/3 of the
//! height) wide and characters advance 12 steps (= the height), so the stroke
//! centres of neighbouring glyphs are at least 4 steps (1/3 of the height)
//! apart and the land left between them is `height / 3 - stroke`, at least one
//! stroke width for strokes up to `height / 6` (0.67 mm at 4 mm). Parallel
//! strokes inside a glyph are at least 4 steps apart too (the counters of
//! `e`, `s` and `m` are the tightest).
//!
//! Strokes are buffered with round caps and joins and unioned per glyph.

use geo::algorithm::buffer::{BufferStyle, LineCap, LineJoin};
use geo::{Area, BooleanOps, Buffer};
use geo_types::{Coord, LineString, MultiPolygon, Polygon};

/// Grid steps per glyph height.
const STEPS: f64 = 12.0;
/// Width of a glyph's cell, in steps.
const CELL_STEPS: f64 = 8.0;
/// The advance from one character to the next, in steps (= the height).
const ADVANCE_STEPS: f64 = 12.0;
/// The stroke width is clamped to this fraction of the height, so that the
/// glyphs of neighbouring characters (4 steps apart) never touch.
const MAX_STROKE_RATIO: f64 = 0.3;
/// The angle (radians) each segment of a round cap or join spans.
const ARC_STEP: f64 = 0.2;
/// Rings of less area (mm²) left by the union are dropped.
const MIN_RING_AREA: f64 = 1e-6;

/// The glyph of characters not in [`GLYPHS`]: a box.
const UNKNOWN: &str = "11717b1b11";

/// The glyphs: each is strokes separated by spaces, each stroke a polyline of
/// points written as two base-13 digits `xy` (x in `0..=8`, y in `0..=c`,
/// i.e. 0..=12 steps up from the baseline). `"0c0080"` is an `L`.
const GLYPHS: &[(char, &str)] = &[
    ('0', "3c5c7973503013193c"),
    ('1', "0b4c40 2060"),
    ('2', "0a2c6c8a880080"),
    ('3', "0a2c6c8a886636 668482602002"),
    ('4', "2c0484 6c60"),
    ('5', "8c1c06 06276785826020 2001"),
    ('6', "6c3c090220608285672705"),
    ('7', "0c8c30"),
    ('8', "260402206082846626 26171a3c5c7a7766"),
    ('9', "2050838a6c2c0a07256587"),
    ('A', "00083c5c8880 0585"),
    ('B', "000c5c7a785606 566684826000"),
    ('C', "8a6c2c0a02206082"),
    ('D', "000c4c88844000"),
    ('E', "8c0c0080 0666"),
    ('F', "8c0c00 0666"),
    ('G', "8a6c2c0a022060828656"),
    ('H', "000c 808c 0686"),
    ('I', "1c7c 4c40 1070"),
    ('J', "3c8c 6c6240200204"),
    ('K', "000c 8c04 3780"),
    ('L', "0c0080"),
    ('M', "000c468c80"),
    ('N', "000c808c"),
    ('O', "2c6c8a826020020a2c"),
    ('P', "000c6c8a876505"),
    ('Q', "2c6c8a826020020a2c 5380"),
    ('R', "000c6c8a876505 4580"),
    ('S', "8a6c2c0a0826668482602002"),
    ('T', "0c8c 4c40"),
    ('U', "0c022060828c"),
    ('V', "0c408c"),
    ('W', "0c2046608c"),
    ('X', "008c 0c80"),
    ('Y', "0c468c 4640"),
    ('Z', "0c8c0080"),
    ('a', "8880 8668280602206082"),
    ('b', "0c00 0628688682602002"),
    ('c', "8778280602207081"),
    ('d', "8c80 8668280602206082"),
    ('e', "048486682806022070"),
    ('f', "8b7c4c2a20 0858"),
    ('g', "8a6c2c0a06246486 8c826010"),
    ('h', "0c00 0628688680"),
    ('i', "274740 4b4c"),
    ('j', "375752301001 5b5c"),
    ('k', "0c00 7801 3470"),
    ('l', "2c4c426080"),
    ('m', "0800 06284640 46688680"),
    ('n', "0800 0628688680"),
    ('o', "286886826020020628"),
    ('p', "0c00 0a2c6c8a86642406"),
    ('q', "8c80 8a6c2c0a06246486"),
    ('r', "0800 062878"),
    ('s', "877818070514748381701001"),
    ('t', "3c325070 0868"),
    ('u', "0802206082 8880"),
    ('v', "084088"),
    ('w', "0820446088"),
    ('x', "0088 0880"),
    ('y', "0c44 8c20"),
    ('z', "08880080"),
    ('-', "2666"),
    ('_', "0080"),
    ('.', "4041"),
    // For the pictures' captions (nothing engraved needs them).
    (':', "4041 4748"),
    (',', "424130"),
    ('\u{b7}', "4647"),
    ('%', "008c 0b2b29090b 6383816163"),
    ('(', "5c393350"),
    (')', "3c595330"),
    ('/', "108c"),
    ('\u{2013}', "1676"),
    ('\u{a9}', "2c6c8a826020020a2c 684837354464"),
];

/// The strokes of `c`: empty for whitespace, the box for unknown characters.
fn strokes(c: char) -> &'static str {
    if c.is_whitespace() {
        return "";
    }
    GLYPHS.iter().find(|(g, _)| *g == c).map_or(UNKNOWN, |(_, s)| s)
}

/// The points (grid steps) of one stroke written as in [`GLYPHS`].
fn stroke_points(stroke: &str) -> impl Iterator<Item = (f64, f64)> + '_ {
    let digits: Vec<u32> = stroke.chars().map(|c| c.to_digit(13).expect("glyph digit")).collect();
    (0..digits.len() / 2).map(move |i| (f64::from(digits[2 * i]), f64::from(digits[2 * i + 1])))
}

/// The advance (mm) from one character to the next, written `height_mm`
/// tall with strokes `stroke_mm` wide (0 for a pen's centre lines): the
/// height, or more where the strokes are so wide that the land between
/// neighbouring glyphs would be narrower than a stroke (it is
/// `advance − 2/3 height − stroke`).
///
/// ```
/// assert_eq!(landscaper_geom::text_advance(3.0, 0.5), 3.0);
/// assert!((landscaper_geom::text_advance(2.0, 0.45) - (4.0 / 3.0 + 0.9)).abs() < 1e-12);
/// ```
pub fn text_advance(height_mm: f64, stroke_mm: f64) -> f64 {
    let stroke = stroke_mm.clamp(0.0, MAX_STROKE_RATIO * height_mm);
    height_mm.max(CELL_STEPS * height_mm / STEPS + 2.0 * stroke)
}

/// The width (mm) of `text` written `height_mm` tall with strokes
/// `stroke_mm` wide: from the left edge of the first glyph's cell to the
/// right edge of the last one's, stroke centres only (the outline reaches
/// half a stroke further on either side). Cells are 2/3 of the height wide
/// and characters advance by [`text_advance`], so `n` characters are
/// `(n - 1) × advance + 2/3 × height` wide; an empty text is 0 wide.
pub fn text_width(text: &str, height_mm: f64, stroke_mm: f64) -> f64 {
    let n = text.chars().count();
    if n == 0 || !height_mm.is_finite() || height_mm <= 0.0 {
        return 0.0;
    }
    (n - 1) as f64 * text_advance(height_mm, stroke_mm) + CELL_STEPS * height_mm / STEPS
}

/// The stroke centre lines of `text` written `height_mm` tall, as
/// polylines: the baseline at y = 0 (y up), the first cell starting at
/// x = 0, as [`text_outline`] lays them out before buffering (for drawing
/// the text with a pen, e.g. as SVG paths). Empty if the height is not
/// positive and finite.
///
/// ```
/// let lines = landscaper_geom::text_strokes("-", 12.0);
/// assert_eq!(lines, vec![vec![[2.0, 6.0], [6.0, 6.0]]]);
/// ```
pub fn text_strokes(text: &str, height_mm: f64) -> Vec<Vec<[f64; 2]>> {
    if !(height_mm.is_finite() && height_mm > 0.0) {
        return Vec::new();
    }
    let step = height_mm / STEPS;
    let mut lines = Vec::new();
    for (i, c) in text.chars().enumerate() {
        let x0 = i as f64 * ADVANCE_STEPS * step;
        for stroke in strokes(c).split_whitespace() {
            lines.push(stroke_points(stroke).map(|(x, y)| [x0 + x * step, y * step]).collect());
        }
    }
    lines
}

/// The outline of `text` written with strokes `stroke_mm` wide and characters
/// `height_mm` tall (cap height: the stroke centres of capitals and digits
/// span exactly `0..height`, so the outline spans `-stroke/2 .. height +
/// stroke/2`), the baseline at y = 0, the first cell starting at x = 0,
/// reading left to right (see the module docs for the grid and the glyphs).
///
/// The result is a valid multipolygon whose polygons never touch: each glyph
/// is the union of its buffered strokes (rings under 1e-6 mm² dropped), and
/// glyphs of different characters are at least a stroke apart (characters
/// advance by [`text_advance`]); `stroke_mm` is clamped to `0.3 × height_mm`. Whitespace leaves a
/// gap, characters without a glyph get a small box. Empty if the height or
/// stroke is not positive and finite. Deterministic.
pub fn text_outline(text: &str, height_mm: f64, stroke_mm: f64) -> MultiPolygon<f64> {
    if !(height_mm.is_finite() && stroke_mm.is_finite() && height_mm > 0.0 && stroke_mm > 0.0) {
        return MultiPolygon::new(Vec::new());
    }
    let step = height_mm / STEPS;
    let advance = text_advance(height_mm, stroke_mm);
    let radius = stroke_mm.min(MAX_STROKE_RATIO * height_mm) / 2.0;
    let style = BufferStyle::new(radius).line_cap(LineCap::Round(ARC_STEP)).line_join(LineJoin::Round(ARC_STEP));
    let mut polygons = Vec::new();
    for (i, c) in text.chars().enumerate() {
        let x0 = i as f64 * advance;
        let mut glyph = MultiPolygon::new(Vec::new());
        for stroke in strokes(c).split_whitespace() {
            let line: LineString<f64> =
                stroke_points(stroke).map(|(x, y)| Coord { x: x0 + x * step, y: y * step }).collect();
            glyph = glyph.union(&line.buffer_with_style(style.clone()));
        }
        polygons.extend(glyph.0.into_iter().filter_map(drop_tiny_rings));
    }
    MultiPolygon::new(polygons)
}

/// `p` without its holes under [`MIN_RING_AREA`], or `None` if it is that small.
fn drop_tiny_rings(p: Polygon<f64>) -> Option<Polygon<f64>> {
    let big = |r: &LineString<f64>| Polygon::new(r.clone(), Vec::new()).unsigned_area() >= MIN_RING_AREA;
    if !big(p.exterior()) {
        return None;
    }
    let (exterior, interiors) = p.into_inner();
    Some(Polygon::new(exterior, interiors.into_iter().filter(big).collect()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::{BoundingRect, Validation};
    use geo_types::Rect;

    /// The characters piece codes may need.
    const NEEDED: &str = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz-_.";
    /// The other characters the pictures' captions use.
    const CAPTIONS: &str = ":,\u{b7}%()/\u{2013}\u{a9}";
    /// Heights and strokes (mm) the font must work at.
    const SIZES: [(f64, f64); 6] = [(3.0, 0.5), (3.0, 0.8), (4.0, 0.6), (5.0, 0.7), (6.0, 0.5), (6.0, 0.8)];
    const CODES: [&str; 4] = ["B-C1R2", "W-C2R1b", "BU-C3R4c", "RO-C1R2d"];

    fn bbox(mp: &MultiPolygon<f64>) -> Rect<f64> {
        mp.bounding_rect().expect("non-empty outline")
    }

    #[test]
    fn the_table_is_well_formed() {
        for (i, (c, s)) in GLYPHS.iter().enumerate() {
            assert!(GLYPHS[..i].iter().all(|(d, _)| d != c), "{c} twice");
            for stroke in s.split_whitespace() {
                assert!(stroke.len() >= 2 && stroke.len() % 2 == 0, "{c}: {stroke}");
                for (x, y) in stroke_points(stroke) {
                    assert!(x <= CELL_STEPS && y <= STEPS, "{c}: ({x}, {y}) outside the grid");
                }
            }
        }
        for c in NEEDED.chars().chain(CAPTIONS.chars()) {
            assert_ne!(strokes(c), UNKNOWN, "no glyph for {c}");
        }
    }

    #[test]
    fn every_glyph_is_valid_connected_and_inside_its_cell() {
        for (h, s) in SIZES {
            for c in NEEDED.chars() {
                let o = text_outline(&c.to_string(), h, s);
                assert!(o.is_valid(), "{c} at {h}/{s} is invalid");
                assert!(o.unsigned_area() > 0.0, "{c} at {h}/{s} is empty");
                let pieces = if c == 'i' || c == 'j' { 2 } else { 1 };
                assert_eq!(o.0.len(), pieces, "{c} at {h}/{s}");
                let b = bbox(&o);
                let eps = 1e-6;
                assert!(b.min().x >= -s / 2.0 - eps && b.max().x <= text_width("x", h, s) + s / 2.0 + eps, "{c}");
                assert!(b.min().y >= -s / 2.0 - eps && b.max().y <= h + s / 2.0 + eps, "{c} {h}/{s} {b:?}");
            }
        }
    }

    #[test]
    fn counters_are_not_tiny() {
        // At 4 mm with 0.6 mm strokes every hole is at least 0.3 mm² (the
        // upper counter of `e`, 1.33 mm tall before the stroke).
        for c in NEEDED.chars() {
            for p in &text_outline(&c.to_string(), 4.0, 0.6).0 {
                for r in p.interiors() {
                    let a = Polygon::new(r.clone(), Vec::new()).unsigned_area();
                    assert!(a >= 0.3, "{c}: a counter of {a} mm²");
                }
            }
        }
    }

    #[test]
    fn a_code_is_valid_and_spans_its_width_and_height() {
        let (h, s) = (4.0, 0.6);
        let o = text_outline("B-C1R2", h, s);
        assert!(o.is_valid());
        let b = bbox(&o);
        let tol = 1e-3;
        assert!((b.min().x + s / 2.0).abs() < tol, "{b:?}");
        assert!((b.max().x - text_width("B-C1R2", h, s) - s / 2.0).abs() < tol, "{b:?}");
        assert!((b.min().y + s / 2.0).abs() < tol, "{b:?}");
        assert!((b.max().y - h - s / 2.0).abs() < tol, "{b:?}");
        assert!((text_width("B-C1R2", h, s) - (5.0 + 2.0 / 3.0) * h).abs() < 1e-12);
    }

    #[test]
    fn small_letters_with_wide_strokes_keep_a_stroke_of_land_between_glyphs() {
        // 2 mm letters, 0.45 mm strokes: the advance grows from 2 to 2.23 mm.
        let (h, s) = (2.0, 0.45);
        let o = text_outline("H1", h, s);
        let b: Vec<Rect<f64>> = o.0.iter().map(|p| p.bounding_rect().unwrap()).collect();
        let gap = b[1].min().x - b[0].max().x;
        assert!(gap >= s - 1e-3, "land {gap}");
        assert!((text_width("H1", h, s) - (text_advance(h, s) + 2.0 * h / 3.0)).abs() < 1e-12);
    }

    #[test]
    fn glyphs_of_adjacent_characters_do_not_touch() {
        for (h, s) in SIZES {
            for code in CODES {
                let o = text_outline(code, h, s);
                assert!(o.is_valid(), "{code} at {h}/{s}");
                assert!(o.0.len() >= code.chars().count(), "{code} at {h}/{s}");
                // Each polygon belongs to the cell its box starts in.
                let mut cells: Vec<Option<Rect<f64>>> = vec![None; code.chars().count()];
                for p in &o.0 {
                    let r = p.bounding_rect().unwrap();
                    let i = ((r.min().x + s) / text_advance(h, s)).floor() as usize;
                    let grown = match cells[i] {
                        None => r,
                        Some(c) => Rect::new(
                            (c.min().x.min(r.min().x), c.min().y.min(r.min().y)),
                            (c.max().x.max(r.max().x), c.max().y.max(r.max().y)),
                        ),
                    };
                    cells[i] = Some(grown);
                }
                for w in cells.windows(2) {
                    let (a, b) = (w[0].unwrap(), w[1].unwrap());
                    let gap = b.min().x - a.max().x;
                    let want = if s <= h / 6.0 { s } else { 1e-3 };
                    assert!(gap >= want, "{code} at {h}/{s}: gap {gap}");
                }
            }
        }
    }

    #[test]
    fn different_characters_give_different_outlines() {
        let (h, s) = (4.0, 0.6);
        let glyphs: Vec<(char, MultiPolygon<f64>)> =
            NEEDED.chars().map(|c| (c, text_outline(&c.to_string(), h, s))).collect();
        let key = |o: &MultiPolygon<f64>| {
            let holes: usize = o.0.iter().map(|p| p.interiors().len()).sum();
            (o.unsigned_area(), holes)
        };
        for (i, (c, a)) in glyphs.iter().enumerate() {
            for (d, b) in &glyphs[..i] {
                let ((aa, ah), (ba, bh)) = (key(a), key(b));
                if ah == bh && (aa - ba).abs() < 0.05 {
                    let x = a.xor(b).unsigned_area();
                    assert!(x > 1.0, "{d} and {c} differ by {x} mm²");
                }
            }
        }
        // The confusable ones differ by much more than a stroke's worth.
        for pair in ["0O", "0o", "Oo", "1l", "1I", "lI", "5S", "2Z", "8B", "bB", "cC", "dD", "sS", "9g", "pP"] {
            let mut cs = pair.chars().map(|c| text_outline(&c.to_string(), h, s));
            let (a, b) = (cs.next().unwrap(), cs.next().unwrap());
            let x = a.xor(&b).unsigned_area();
            assert!(x > 1.0, "{pair}: {x} mm²");
        }
    }

    #[test]
    fn the_outline_is_deterministic_and_glyphs_repeat_exactly_per_cell() {
        assert_eq!(text_outline("BU-C3R4c", 4.0, 0.6), text_outline("BU-C3R4c", 4.0, 0.6));
        let one = text_outline("R", 5.0, 0.7).unsigned_area();
        assert!((text_outline("RRRR", 5.0, 0.7).unsigned_area() - 4.0 * one).abs() < 1e-9);
    }

    #[test]
    fn edge_cases() {
        assert_eq!(text_width("", 4.0, 0.6), 0.0);
        assert!(text_outline("", 4.0, 0.6).0.is_empty());
        assert!(text_outline("   ", 4.0, 0.6).0.is_empty());
        assert!((text_width("   ", 4.0, 0.6) - (2.0 + 2.0 / 3.0) * 4.0).abs() < 1e-12);
        assert!(text_outline("A", 0.0, 0.6).0.is_empty());
        assert!(text_outline("A", 4.0, f64::NAN).0.is_empty());
        // A space is a gap; an unknown character is a box with a hole.
        let spaced = text_outline("A B", 4.0, 0.6);
        assert!(bbox(&spaced).min().x < 0.0 && bbox(&spaced).max().x > 8.0 && spaced.0.len() == 2);
        let unknown = text_outline("#", 4.0, 0.6);
        assert!(unknown.is_valid() && unknown.0.len() == 1 && unknown.0[0].interiors().len() == 1);
        // Too wide a stroke is clamped: neighbours still do not touch.
        let fat = text_outline("HH", 3.0, 2.0);
        assert!(fat.is_valid() && fat.0.len() == 2);
    }
}
