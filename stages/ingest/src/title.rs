//! Where the title plate goes: a rectangle of its size in a corner of the
//! model, inset from the edge, where the terrain under it is flattest.

use std::collections::BTreeMap;

use geo::{BoundingRect, Contains};
use geo_types::{Coord, MultiPolygon, Polygon, Rect};
use landscaper_model::{Feature, HeightGrid};

use crate::error::IngestError;

/// The plate's distance from the model's edge (mm): the bed's wall there.
pub const EDGE_MM: f64 = 3.0;

/// Terrain samples per mm along each side of a candidate.
const SAMPLES_PER_MM: f64 = 1.0;

/// The relief (mm) of the terrain `h` over `r`: its highest less its lowest sample.
fn relief(h: &HeightGrid, r: &Rect<f64>) -> f64 {
    let n = |len: f64| ((len * SAMPLES_PER_MM).ceil() as usize).max(1);
    let (nx, ny) = (n(r.width()), n(r.height()));
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..=nx {
        for j in 0..=ny {
            let z =
                h.height(r.min().x + r.width() * i as f64 / nx as f64, r.min().y + r.height() * j as f64 / ny as f64);
            lo = lo.min(z);
            hi = hi.max(z);
        }
    }
    hi - lo
}

/// The title plate of `size` (mm) as a feature of class `class`: in the
/// corner of `region` (south-east, south-west, north-east, north-west, in
/// this order where equal) with the least relief, `EDGE_MM` from its edges.
/// An error if it fits in no corner.
pub fn plate(region: &Polygon<f64>, h: &HeightGrid, size: [f64; 2], class: u16) -> Result<Feature, IngestError> {
    let b = region.bounding_rect().expect("the region has points");
    let (w, d) = (size[0], size[1]);
    let (x0, x1) = (b.min().x + EDGE_MM, b.max().x - EDGE_MM - w);
    let (y0, y1) = (b.min().y + EDGE_MM, b.max().y - EDGE_MM - d);
    let corners = [[x1, y0], [x0, y0], [x1, y1], [x0, y1]];
    let best = corners
        .iter()
        .map(|&[x, y]| Rect::new(Coord { x, y }, Coord { x: x + w, y: y + d }))
        .filter(|r| x0 <= x1 && y0 <= y1 && region.contains(&r.to_polygon()))
        .map(|r| (relief(h, &r), r))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let Some((relief_mm, r)) = best else {
        return Err(IngestError::Region(format!(
            "config `title`: the title plate ({w:.0} × {d:.0} mm) fits in no corner of the {:.0} × {:.0} mm model: \
             shorten title.text or title.dem_source, lower title.letter_mm, or set title.enabled to false",
            b.width(),
            b.height()
        )));
    };
    tracing::debug!(x = r.min().x, y = r.min().y, w, d, relief_mm, "title plate placed");
    let (lo, hi) = (r.min(), r.max());
    let ring = vec![(lo.x, lo.y), (hi.x, lo.y), (hi.x, hi.y), (lo.x, hi.y), (lo.x, lo.y)];
    let area = MultiPolygon(vec![Polygon::new(ring.into(), Vec::new())]);
    Ok(Feature { class, area, sources: Vec::new(), attrs: BTreeMap::new() })
}
