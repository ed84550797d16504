//! Text in the pictures without a font file: `<text>` elements become
//! stroked paths ([`text_to_paths`]) in the stroke font the codes are
//! engraved in.

use std::fmt::Write as _;

/// The cap height of the stroke font as a fraction of the SVG font size.
pub(crate) const CAP_HEIGHT: f64 = 0.7;
/// The stroke width of the letters and of the white halo under them, as
/// fractions of the SVG font size.
const STROKE: f64 = 0.12;
/// See [`STROKE`].
const HALO: f64 = 0.4;

/// The path `d` of `s` in the stroke font ([`landscaper_geom::text_strokes`],
/// the font the codes are engraved in), `size` the em size, left end of the
/// baseline at `(x, y)` (SVG coordinates, y down). Returns the path and the
/// text's width.
pub(crate) fn layout(s: &str, size: f64, x: f64, y: f64) -> (String, f64) {
    let height = size * CAP_HEIGHT;
    let mut d = String::new();
    for line in landscaper_geom::text_strokes(s, height) {
        for (i, p) in line.iter().enumerate() {
            let _ = write!(d, "{}{:.2} {:.2}", if i == 0 { "M" } else { "L" }, x + p[0], y - p[1]);
        }
    }
    (d, landscaper_geom::text_width(s, height, 0.0))
}

/// The text as drawn: a piece code as it is engraved, anything else in
/// capitals (the engraving font's lowercase keeps above the baseline, which
/// reads oddly in running text).
fn caption(text: &str) -> String {
    let code = !text.is_empty() && text.contains("-C") && text.chars().all(|c| c.is_ascii_alphanumeric() || c == '-');
    if code {
        text.to_string()
    } else {
        text.to_uppercase()
    }
}

/// The value of attribute `name` in the tag `tag`.
pub(crate) fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let i = tag.find(&key)? + key.len();
    let j = tag[i..].find('"')?;
    Some(&tag[i..i + j])
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&apos;", "'").replace("&amp;", "&")
}

/// `svg` with every `<text …>…</text>` element replaced by the stroked path
/// of its text in the stroke font (x, y, font-size, fill, text-anchor
/// `middle` and dominant-baseline `central` honoured).
pub(crate) fn text_to_paths(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(i) = rest.find("<text") {
        out.push_str(&rest[..i]);
        let after = &rest[i..];
        let (Some(te), Some(ce)) = (after.find('>'), after.find("</text>")) else {
            out.push_str(after);
            return out;
        };
        if ce < te {
            out.push_str(after);
            return out;
        }
        let tag = &after[..te];
        let content = caption(&unescape(&after[te + 1..ce]));
        let num = |n: &str, d: f64| attr(tag, n).and_then(|v| v.parse::<f64>().ok()).unwrap_or(d);
        let size = num("font-size", 16.0);
        let (mut x, mut y) = (num("x", 0.0), num("y", 0.0));
        let (_, width) = layout(&content, size, 0.0, 0.0);
        if attr(tag, "text-anchor") == Some("middle") {
            x -= width / 2.0;
        }
        if attr(tag, "dominant-baseline") == Some("central") {
            y += size * 0.35;
        }
        let (d, _) = layout(&content, size, x, y);
        let fill = attr(tag, "fill").unwrap_or("black");
        if !d.is_empty() {
            // On a white halo, so the letters read on any piece's colour.
            for (colour, w) in [("white", HALO * size), (fill, STROKE * size)] {
                let _ = write!(
                    out,
                    r#"<path d="{d}" fill="none" stroke="{colour}" stroke-width="{w:.3}" stroke-linecap="round" stroke-linejoin="round"/>"#,
                );
            }
        }
        rest = &after[ce + "</text>".len()..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn texts_become_paths() {
        let svg = r#"<svg><text x="10" y="20" font-size="6" text-anchor="middle" fill="red">B-C1</text><rect/></svg>"#;
        let out = text_to_paths(svg);
        assert!(!out.contains("<text"));
        assert!(out.contains(r#"stroke="red""#) && out.ends_with("<rect/></svg>"));
        let (_, w) = layout("AB", 6.0, 0.0, 0.0);
        // Two characters: one advance (the cap height) and one cell (2/3 of it).
        assert!((w - (1.0 + 2.0 / 3.0) * 0.7 * 6.0).abs() < 1e-9, "{w}");
    }
}
