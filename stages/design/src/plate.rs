//! The title plate: a layer piece in its own bed whose top is flat, at its
//! thickness above the highest terrain under it, with the model's name,
//! scale, a north arrow and the attribution engraved into it.
//!
//! It is built 2.5D like every piece, upside down: the top as a flat bottom
//! with the letters cut in as pockets (`codes::extrude_with_pockets`), over
//! the bed's floor turned over, and the solid then mirrored in z (every
//! triangle's winding reversed). Seen from above, the letters read as laid
//! out.

use geo::{BoundingRect, Contains};
use geo_types::{Coord, LineString, MultiPolygon, Polygon};

use crate::codes::extrude_with_pockets;
use crate::kernel::footprint::snap2;
use crate::kernel::solid::{ExtrudeOptions, Flat, Offset, Solid, Surface};
use crate::kernel::tin::TinSurface;
use crate::types::{LayerStyle, TitlePlate};
use crate::DesignError;

/// The distance from one line's baseline to the next, in letter heights
/// (as the plate was sized in ingest).
const LINE_PITCH: f64 = landscaper_model::title::LINE_PITCH;

/// A surface turned over: z → −z.
struct Turned<'a>(&'a dyn Surface);

impl Surface for Turned<'_> {
    fn height(&self, x: f64, y: f64) -> f64 {
        -self.0.height(x, y)
    }

    fn breaklines(&self, min: [f64; 2], max: [f64; 2], out: &mut Vec<landscaper_geom::Seg>) {
        self.0.breaklines(min, max, out)
    }
}

/// The highest the terrain `tin` is over `poly`: at its corners, and where
/// the terrain's edges cross into it or end inside it.
fn highest(poly: &Polygon<f64>, tin: &TinSurface) -> f64 {
    let b = poly.bounding_rect().expect("a plate has points");
    let (lo, hi) = ([b.min().x, b.min().y], [b.max().x, b.max().y]);
    let mut lines = Vec::new();
    tin.breaklines(lo, hi, &mut lines);
    let mut points: Vec<[f64; 2]> = poly.exterior().0.iter().map(|c| [c.x, c.y]).collect();
    for [a, c] in lines {
        // The part of the edge inside the box, by its parameter range.
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for k in 0..2 {
            let d = c[k] - a[k];
            if d.abs() < 1e-12 {
                if a[k] < lo[k] || a[k] > hi[k] {
                    t1 = -1.0;
                }
                continue;
            }
            let (s0, s1) = ((lo[k] - a[k]) / d, (hi[k] - a[k]) / d);
            t0 = t0.max(s0.min(s1));
            t1 = t1.min(s0.max(s1));
        }
        if t0 <= t1 {
            points.extend([t0, t1].map(|t| [a[0] + t * (c[0] - a[0]), a[1] + t * (c[1] - a[1])]));
        }
    }
    points.iter().map(|p| tin.height(p[0], p[1])).fold(f64::NEG_INFINITY, f64::max)
}

/// A north arrow `h` tall whose lower left corner is at `at`: a head and a shaft.
fn north_arrow(at: [f64; 2], h: f64, stroke: f64) -> Polygon<f64> {
    let (x, y) = (at[0] + 0.35 * h, at[1]);
    let (w, s) = (0.35 * h, stroke / 2.0);
    let ring = [
        [x - s, y],
        [x + s, y],
        [x + s, y + 0.55 * h],
        [x + w, y + 0.55 * h],
        [x, y + h],
        [x - w, y + 0.55 * h],
        [x - s, y + 0.55 * h],
    ];
    let ls: LineString<f64> = ring.iter().chain(std::iter::once(&ring[0])).map(|&p| Coord::from(snap2(p))).collect();
    Polygon::new(ls, Vec::new())
}

/// The plate's letters (and the north arrow) centred on `poly`, as read
/// from above.
fn engraving(poly: &Polygon<f64>, t: &TitlePlate) -> MultiPolygon<f64> {
    let b = poly.bounding_rect().expect("a plate has points");
    let (h, s) = (t.letter_mm, t.stroke_mm);
    let n = t.lines.len() as f64;
    let cx = (b.min().x + b.max().x) / 2.0;
    let top = (b.min().y + b.max().y) / 2.0 + ((n - 1.0) * LINE_PITCH * h + h) / 2.0;
    let mut out = Vec::new();
    for (k, line) in t.lines.iter().enumerate() {
        let arrow = if k == 1 { 2.0 * h } else { 0.0 };
        let w = landscaper_geom::text_width(line, h, s) + arrow;
        let (x0, y0) = (cx - w / 2.0, top - h - k as f64 * LINE_PITCH * h);
        let map = |c: &Coord<f64>| Coord::from(snap2([c.x + x0, c.y + y0]));
        let ring = |ls: &LineString<f64>| LineString(ls.0.iter().map(map).collect());
        let text = landscaper_geom::text_outline(line, h, s);
        out.extend(text.0.iter().map(|p| Polygon::new(ring(p.exterior()), p.interiors().iter().map(ring).collect())));
        if k == 1 {
            out.push(north_arrow([x0 + w - 1.5 * h, y0], h, s));
        }
    }
    MultiPolygon(out)
}

/// The title plate over `poly` (its footprint, in its bed): from the bed's
/// floor (the terrain lowered by the layer's indent) up to a flat top the
/// layer's thickness above the highest terrain under it, the text cut
/// `t.depth_mm` into the top. Also returns whether the text was cut (not
/// if it would not fit inside the footprint).
pub(crate) fn plate(
    poly: &Polygon<f64>,
    tin: &TinSurface,
    style: &LayerStyle,
    t: &TitlePlate,
    opts: &ExtrudeOptions,
) -> Result<(Solid, bool), DesignError> {
    let floor = Offset(tin, -style.indent_mm);
    let top = highest(poly, tin) + style.thickness_mm - style.indent_mm;
    let letters = engraving(poly, t);
    let fits = letters.0.iter().all(|l| poly.contains(l));
    let pockets = fits.then_some((&letters, t.depth_mm));
    let (s, cut) = extrude_with_pockets(poly, &Turned(&floor), &Flat(-top), opts, pockets)?;
    let vertices = s.vertices.iter().map(|v| [v[0], v[1], -v[2]]).collect();
    let triangles = s.triangles.iter().map(|t| [t[0], t[2], t[1]]).collect();
    Ok((Solid { vertices, triangles }, cut))
}
