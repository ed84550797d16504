//! Pieces the fit offset would part. A neck narrower than the clearance, or
//! a point where an outline touches itself, vanishes when a layer piece
//! gives up half its clearance (design's footprint), leaving several
//! bodies. Such a piece is split here into one piece per island of that
//! footprint, along its necks, so every piece design makes is one body.
//!
//! The islands are found with the functions design uses (the kernel's
//! `shrink`, then the model's `remove_thin`); the part of the piece within
//! half the clearance of an island is that island's piece (the larger
//! island first where two reach), less what of it would print too thin,
//! and what no island reaches (the necks themselves, which print as
//! nothing) leaves the piece and its layer.

use geo::{Area, BooleanOps};
use geo_types::{MultiPolygon, Polygon};
use landscaper_geom::{drop_slivers, fill_pinholes, grow, shrink};
use landscaper_model::width::{printed_thin, remove_thin, Thinned};
use rayon::prelude::*;

use crate::{Layer, SegParams, Segmented};

/// How far beyond half the clearance an island's piece reaches (mm), so
/// that the piece's own footprint gives the island back whole.
const REACH_MM: f64 = 1e-3;

/// How far a pinched island is shrunk to open the pinch (mm): design's first step.
const PINCH_MM: f64 = 0.002;

/// Whether a point repeats on the boundary of `q` (a ring touching itself
/// or another ring).
fn pinched(q: &Polygon<f64>) -> bool {
    let mut seen = std::collections::HashSet::new();
    std::iter::once(q.exterior())
        .chain(q.interiors())
        .flat_map(|r| r.0.iter().skip(1))
        .any(|c| !seen.insert((c.x.to_bits(), c.y.to_bits())))
}

/// The islands the footprint of `area` (half of `clearance` given up, parts
/// narrower than `width` removed) falls into, largest first, those smaller
/// than a square of `width` left out.
fn islands(area: &MultiPolygon<f64>, width: f64, clearance: f64) -> Vec<Polygon<f64>> {
    let (shrunk, _) = drop_slivers(shrink(area, clearance / 2.0));
    let (parts, _) = remove_thin(&shrunk, width);
    // An island whose boundary touches itself is two bodies (design opens
    // the pinch by a few micrometres): opened here the same way.
    let parts =
        parts
            .0
            .into_iter()
            .flat_map(|q| if pinched(&q) { shrink(&MultiPolygon(vec![q]), PINCH_MM).0 } else { vec![q] });
    let mut v: Vec<Polygon<f64>> = parts.filter(|q| q.unsigned_area() >= width * width).collect();
    v.sort_by(|a, b| b.unsigned_area().total_cmp(&a.unsigned_area()));
    v
}

/// The piece `area` split into one part per island (each a multipolygon of
/// what the island reaches), or `None` if it has at most one island.
fn split(area: &MultiPolygon<f64>, width: f64, clearance: f64) -> Option<Vec<MultiPolygon<f64>>> {
    let isl = islands(area, width, clearance);
    if isl.len() <= 1 {
        return None;
    }
    let mut taken = MultiPolygon(Vec::new());
    let mut parts = Vec::with_capacity(isl.len());
    for island in isl {
        let reach = grow(&MultiPolygon(vec![island]), clearance / 2.0 + REACH_MM);
        // (the boolean operations can leave pinholes where the reach nearly
        // meets the outline: they belong to the part, not to the neck)
        let part = fill_pinholes(area.intersection(&reach).difference(&taken), area);
        taken = taken.union(&part);
        // Where the part narrows to a wedge between an earlier part and the
        // outline, the tip of the wedge prints as nothing: it goes with the
        // neck, so the bed holds no pocket beside the earlier part.
        let (open, _) = drop_slivers(shrink(&part, clearance / 2.0));
        let part = fill_pinholes(part.intersection(&grow(&open, clearance / 2.0 + REACH_MM)), area);
        // Where the reach meets the outline at a sharp angle it can leave a
        // wedge that prints too thin: it goes with the neck, as segment's
        // thin cuts take such wedges from every piece.
        let thin = printed_thin(&part, width, clearance);
        parts.push(if thin.0.is_empty() { part } else { fill_pinholes(part.difference(&thin), area) });
    }
    Some(parts)
}

/// Splits every layer piece the fit offset would part (see the module
/// docs); the necks leave their layers too. Returns what went, per layer.
pub(crate) fn split_at_necks(layers: &mut [Layer], s: &mut Segmented, p: &SegParams) -> Vec<Thinned> {
    let widths: Vec<Option<[f64; 2]>> = layers.iter().map(|l| p.min_width_mm.get(&l.name).copied()).collect();
    let splits: Vec<Option<Vec<MultiPolygon<f64>>>> = s
        .pieces
        .par_iter()
        .map(|piece| match widths[piece.layer] {
            Some([w, c]) if c > 0.0 && piece.layer > 0 => split(&piece.area, w, c),
            _ => None,
        })
        .collect();
    let mut out = vec![Thinned::default(); layers.len()];
    let mut necks: Vec<Vec<Polygon<f64>>> = vec![Vec::new(); layers.len()];
    for (piece, parts) in s.pieces.iter_mut().zip(splits) {
        let Some(parts) = parts else { continue };
        let kept = MultiPolygon(parts.into_iter().flat_map(|m| m.0).filter(|q| q.unsigned_area() > 0.0).collect());
        let neck = piece.area.difference(&kept);
        tracing::debug!(piece = %piece.code, parts = kept.0.len(), neck_mm2 = neck.unsigned_area(), "parted by the fit offset");
        out[piece.layer].parts += neck.0.len();
        out[piece.layer].area_mm2 += neck.unsigned_area();
        necks[piece.layer].extend(neck.0);
        piece.area = kept;
        piece.area_mm2 = piece.area.unsigned_area();
    }
    for (l, n) in layers.iter_mut().zip(necks) {
        if !n.is_empty() {
            l.area = l.area.difference(&MultiPolygon(n));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo_types::polygon;

    #[test]
    fn a_neck_narrower_than_the_clearance_parts_the_piece() {
        // Two 10 mm squares joined by a 0.3 mm wide, 2 mm long neck; 0.4 mm clearance.
        let a = polygon![
            (x: 0.0, y: 0.0), (x: 10.0, y: 0.0), (x: 10.0, y: 4.85), (x: 12.0, y: 4.85), (x: 12.0, y: 0.0),
            (x: 22.0, y: 0.0), (x: 22.0, y: 10.0), (x: 12.0, y: 10.0), (x: 12.0, y: 5.15), (x: 10.0, y: 5.15),
            (x: 10.0, y: 10.0), (x: 0.0, y: 10.0),
        ];
        let parts = split(&MultiPolygon(vec![a]), 0.8, 0.4).expect("parted");
        assert_eq!(parts.len(), 2);
        for part in &parts {
            assert_eq!(part.0.len(), 1);
            assert!((part.unsigned_area() - 100.0).abs() < 1.0, "{}", part.unsigned_area());
            // Each part's own footprint is one island again.
            assert_eq!(islands(part, 0.8, 0.4).len(), 1);
        }
        // A neck wider than the clearance and the width keeps it whole.
        let b = polygon![
            (x: 0.0, y: 0.0), (x: 10.0, y: 0.0), (x: 10.0, y: 3.0), (x: 12.0, y: 3.0), (x: 12.0, y: 0.0),
            (x: 22.0, y: 0.0), (x: 22.0, y: 10.0), (x: 12.0, y: 10.0), (x: 12.0, y: 7.0), (x: 10.0, y: 7.0),
            (x: 10.0, y: 10.0), (x: 0.0, y: 10.0),
        ];
        assert!(split(&MultiPolygon(vec![b]), 0.8, 0.4).is_none());
    }
}
