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

/// The assembly guide ([`crate::svg::assembly_svg`]) as a PNG, its longer
/// side [`ASSEMBLY_PX`] pixels; the codes and legend drawn in the stroke font.
pub fn assembly_png(svg: &str) -> Result<Vec<u8>, PackError> {
    svg_png(svg, ASSEMBLY_PX)
}
