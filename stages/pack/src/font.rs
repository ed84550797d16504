//! A small stroke font, so the PNG shows the codes without a font file:
//! `<text>` elements become stroked paths ([`text_to_paths`]). Capitals
//! (lower case is drawn as capitals), digits and a little punctuation; any
//! other character is a small box.

use std::fmt::Write as _;

/// Polylines of a glyph on a 4 × 6 grid (y up, baseline 0), strokes split by `|`.
fn glyph(c: char) -> &'static str {
    match c.to_ascii_uppercase() {
        'A' => "0 0 2 6 4 0|1 2.5 3 2.5",
        'B' => "0 0 0 6 3 6 4 5 4 4 3 3 0 3|3 3 4 2 4 1 3 0 0 0",
        'C' => "4 5 3 6 1 6 0 5 0 1 1 0 3 0 4 1",
        'D' => "0 0 0 6 2.5 6 4 4.5 4 1.5 2.5 0 0 0",
        'E' => "4 6 0 6 0 0 4 0|0 3 3 3",
        'F' => "4 6 0 6 0 0|0 3 3 3",
        'G' => "4 5 3 6 1 6 0 5 0 1 1 0 3 0 4 1 4 3 2 3",
        'H' => "0 0 0 6|4 0 4 6|0 3 4 3",
        'I' => "1 6 3 6|2 6 2 0|1 0 3 0",
        'J' => "4 6 4 1 3 0 1 0 0 1",
        'K' => "0 0 0 6|4 6 0 2|1.5 3.5 4 0",
        'L' => "0 6 0 0 4 0",
        'M' => "0 0 0 6 2 3 4 6 4 0",
        'N' => "0 0 0 6 4 0 4 6",
        'O' => "1 0 0 1 0 5 1 6 3 6 4 5 4 1 3 0 1 0",
        'P' => "0 0 0 6 3 6 4 5 4 4 3 3 0 3",
        'Q' => "1 0 0 1 0 5 1 6 3 6 4 5 4 1 3 0 1 0|2.5 1.5 4 0",
        'R' => "0 0 0 6 3 6 4 5 4 4 3 3 0 3|2 3 4 0",
        'S' => "4 5 3 6 1 6 0 5 0 4 1 3 3 3 4 2 4 1 3 0 1 0 0 1",
        'T' => "0 6 4 6|2 6 2 0",
        'U' => "0 6 0 1 1 0 3 0 4 1 4 6",
        'V' => "0 6 2 0 4 6",
        'W' => "0 6 1 0 2 3 3 0 4 6",
        'X' => "0 0 4 6|0 6 4 0",
        'Y' => "0 6 2 3 4 6|2 3 2 0",
        'Z' => "0 6 4 6 0 0 4 0",
        '0' => "1 0 0 1 0 5 1 6 3 6 4 5 4 1 3 0 1 0|4 5 0 1",
        '1' => "1 5 2 6 2 0|1 0 3 0",
        '2' => "0 5 1 6 3 6 4 5 4 4 0 0 4 0",
        '3' => "0 5 1 6 3 6 4 5 4 4 3 3 2 3|3 3 4 2 4 1 3 0 1 0 0 1",
        '4' => "3 0 3 6 0 2 4 2",
        '5' => "4 6 0 6 0 3 3 3 4 2 4 1 3 0 0 0",
        '6' => "4 5 3 6 1 6 0 5 0 1 1 0 3 0 4 1 4 2 3 3 0 3",
        '7' => "0 6 4 6 1 0",
        '8' => "1 3 0 4 0 5 1 6 3 6 4 5 4 4 3 3 1 3 0 2 0 1 1 0 3 0 4 1 4 2 3 3",
        '9' => "0 1 1 0 3 0 4 1 4 5 3 6 1 6 0 5 0 4 1 3 4 3",
        '-' => "0.5 3 3.5 3",
        '_' => "0 -0.5 4 -0.5",
        '.' => "1.8 0 2.2 0",
        ',' => "2 0.5 1.5 -1",
        ':' => "1.8 1 2.2 1|1.8 4 2.2 4",
        '(' => "3 6 2 5 1.5 3 2 1 3 0",
        ')' => "1 6 2 5 2.5 3 2 1 1 0",
        '/' => "0 0 4 6",
        '+' => "0.5 3 3.5 3|2 1.5 2 4.5",
        '%' => "0 0 4 6|0 5 1 5 1 6 0 6 0 5|3 0 4 0 4 1 3 1 3 0",
        '\'' => "2 6 2 4.5",
        '·' => "1.8 3 2.2 3",
        '×' => "1 1.5 3 4.5|1 4.5 3 1.5",
        ' ' => "",
        _ => "0.5 0 3.5 0 3.5 4 0.5 4 0.5 0",
    }
}

/// The path `d` of `s` in the stroke font, `size` the em size, left end of
/// the baseline at `(x, y)` (SVG coordinates, y down). Returns the path and
/// the text's width.
pub fn layout(s: &str, size: f64, x: f64, y: f64) -> (String, f64) {
    let u = size * 0.7 / 6.0;
    let mut d = String::new();
    let mut pen = x;
    for c in s.chars() {
        for stroke in glyph(c).split('|').filter(|s| !s.is_empty()) {
            let v: Vec<f64> = stroke.split(' ').filter_map(|t| t.parse().ok()).collect();
            for (i, p) in v.chunks_exact(2).enumerate() {
                let _ = write!(d, "{}{:.2} {:.2}", if i == 0 { "M" } else { "L" }, pen + p[0] * u, y - p[1] * u);
            }
        }
        pen += 5.5 * u;
    }
    let width = (pen - x - 1.5 * u).max(0.0);
    (d, width)
}

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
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
pub fn text_to_paths(svg: &str) -> String {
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
        let content = unescape(&after[te + 1..ce]);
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
            let _ = write!(
                out,
                r#"<path d="{d}" fill="none" stroke="{fill}" stroke-width="{:.3}" stroke-linecap="round" stroke-linejoin="round"/>"#,
                size * 0.09
            );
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
        assert!((w - 0.7 * 9.5).abs() < 1e-9);
    }
}
