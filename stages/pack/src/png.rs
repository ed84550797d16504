//! PNG renderings of the pictures, with resvg (Apache-2.0 OR MIT) built
//! without its text and font features: the texts are drawn by the crate's own
//! stroke font ([`crate::font`]) first, so the PNG needs no font file and is
//! the same on every machine.

use crate::PackError;

/// Longest side of [`assembly_png`]'s image (pixels).
pub const ASSEMBLY_PX: u32 = 2400;

/// Renders an SVG to PNG bytes, its longer side `max_px` pixels, on white.
pub fn svg_png(svg: &str, max_px: u32) -> Result<Vec<u8>, PackError> {
    let svg = crate::font::text_to_paths(svg);
    let tree = resvg::usvg::Tree::from_str(&svg, &resvg::usvg::Options::default())
        .map_err(|e| PackError::Render(e.to_string()))?;
    let size = tree.size();
    let scale = max_px.max(1) as f32 / size.width().max(size.height());
    let (w, h) = ((size.width() * scale).ceil().max(1.0) as u32, (size.height() * scale).ceil().max(1.0) as u32);
    let mut pixmap = resvg::tiny_skia::Pixmap::new(w, h)
        .ok_or_else(|| PackError::Render(format!("cannot make a {w} × {h} pixel image")))?;
    pixmap.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(&tree, resvg::tiny_skia::Transform::from_scale(scale, scale), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| PackError::Render(e.to_string()))
}

/// The smallest cap height (pixels) of any text in [`assembly_png`]: codes
/// drawn this tall read by eye and by OCR (at 10 px, two of 25 codes of
/// andorra at 1:50000 did not).
pub const MIN_CAP_PX: f64 = 14.0;

/// The longest side (pixels) [`assembly_png`] grows to for its smallest text.
pub const ASSEMBLY_MAX_PX: u32 = 12000;

/// The assembly guide ([`crate::svg::assembly_svg`]) as a PNG, its longer
/// side [`ASSEMBLY_PX`] pixels, or more (up to [`ASSEMBLY_MAX_PX`]) where
/// its smallest text would be under [`MIN_CAP_PX`] tall; the codes and
/// legend drawn in the stroke font.
pub fn assembly_png(svg: &str) -> Result<Vec<u8>, PackError> {
    svg_png(svg, legible_px(svg).clamp(ASSEMBLY_PX, ASSEMBLY_MAX_PX))
}

/// The longer side (pixels) at which the smallest `font-size` in `svg` has
/// a cap height of [`MIN_CAP_PX`] (0 if it has no viewBox or no text).
fn legible_px(svg: &str) -> u32 {
    use crate::font::attr;
    let Some(view) = attr(svg, "viewBox") else { return 0 };
    let longest = view.split_whitespace().skip(2).filter_map(|v| v.parse::<f64>().ok()).fold(0.0, f64::max);
    let smallest = svg
        .split("<text")
        .skip(1)
        .filter_map(|t| attr(t.split('>').next()?, "font-size")?.parse::<f64>().ok())
        .fold(f64::INFINITY, f64::min);
    if !smallest.is_finite() || smallest <= 0.0 {
        return 0;
    }
    (longest * MIN_CAP_PX / (smallest * crate::font::CAP_HEIGHT)).ceil() as u32
}
