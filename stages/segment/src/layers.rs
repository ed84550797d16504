//! The stage around [`segment`](crate::segment): the layers of a marked
//! terrain (one per feature class, plus the base) and their segmentation.

use std::collections::BTreeSet;

use geo_types::{MultiPolygon, Polygon};
use landscaper_mark::Marked;
use landscaper_model::{ProgressSink, Terrain};
use landscaper_triangulate::Triangulated;
use serde::{Deserialize, Serialize};

use crate::slivers::{eliminate, Rule};
use crate::{segment, Layer, SegError, SegParams, Segmented};

/// The output of the segment stage: the layers that were cut, and the pieces.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SegmentOutput {
    /// The base first, then one layer per class with visible features, in class order.
    pub layers: Vec<Layer>,
    /// The pieces and the per-layer figures.
    pub segmented: Segmented,
}

/// Short unique layer codes of capital letters only (piece codes append the
/// feature number): the first letter of the name, or more letters where
/// that is taken (`base` → `B`, `buildings` → `BU`), then a letter more.
fn layer_codes(names: &[&str]) -> Vec<String> {
    let mut taken = BTreeSet::new();
    names
        .iter()
        .map(|n| {
            let up: String = n.chars().filter(|c| c.is_ascii_alphabetic()).collect::<String>().to_ascii_uppercase();
            let up = if up.is_empty() { "L".to_string() } else { up };
            let code = (1..=up.len())
                .map(|k| up[..k].to_string())
                .chain((0..).map(|i| format!("{up}{}", crate::code::letters(i).to_ascii_uppercase())))
                .find(|c| !c.is_empty() && !taken.contains(c))
                .expect("an unused code exists");
            taken.insert(code.clone());
            code
        })
        .collect()
}

/// The layers of a marked terrain: the base (the whole region) and, per
/// class, the union of its visible feature submeshes.
pub(crate) fn layers(t: &Terrain, tri: &Triangulated, m: &Marked) -> Vec<Layer> {
    let mut per_class: Vec<Vec<Polygon<f64>>> = vec![Vec::new(); t.classes.len()];
    for s in m.submeshes.iter().filter(|s| (s.class as usize) < t.classes.len()) {
        per_class[s.class as usize].extend(landscaper_mark::polygons(s, &tri.mesh).0);
    }
    let mut names = vec!["base"];
    let mut areas = vec![MultiPolygon(vec![t.region.clone()])];
    for (c, polys) in per_class.into_iter().enumerate() {
        if !polys.is_empty() {
            names.push(&t.classes[c]);
            areas.push(geo::unary_union(polys.iter()));
        }
    }
    let codes = layer_codes(&names);
    names
        .into_iter()
        .zip(codes)
        .zip(areas)
        .map(|((name, code), area)| Layer { name: name.to_string(), code, area })
        .collect()
}

/// Removes from every piece what would print narrower than its layer's
/// minimum width once it has given up half its clearance (a wedge where a
/// grid line crosses a road at a shallow angle, a neck or a taper the
/// layer's test at the full outline width kept as a corner), and the
/// same from its layer's area, so no bed is cut there, and the parts it
/// leaves smaller than `min_printable_area_mm2`. Pieces left with nothing
/// are dropped. Returns what went, per layer.
fn thin_cuts(
    layers: &mut [crate::Layer],
    segmented: &mut crate::Segmented,
    p: &SegParams,
) -> Vec<landscaper_model::width::Thinned> {
    use geo::{Area, BooleanOps};
    use landscaper_model::width::{printed_thin, Thinned};
    use rayon::prelude::*;
    let widths: Vec<Option<[f64; 2]>> = layers.iter().map(|l| p.min_width_mm.get(&l.name).copied()).collect();
    let thin: Vec<MultiPolygon<f64>> = segmented
        .pieces
        .par_iter()
        .map(|piece| widths[piece.layer].map_or(MultiPolygon(Vec::new()), |[w, c]| printed_thin(&piece.area, w, c)))
        .collect();
    let mut per_layer: Vec<Vec<Polygon<f64>>> = vec![Vec::new(); layers.len()];
    let mut out = vec![Thinned::default(); layers.len()];
    for (piece, t) in segmented.pieces.iter_mut().zip(thin) {
        if t.0.is_empty() {
            continue;
        }
        // What is left in parts smaller than printable goes too.
        let (keep, crumbs): (Vec<Polygon<f64>>, Vec<Polygon<f64>>) =
            piece.area.difference(&t).0.into_iter().partition(|q| q.unsigned_area() >= p.min_printable_area_mm2);
        let mut t = t;
        t.0.extend(crumbs);
        out[piece.layer].parts += t.0.len();
        out[piece.layer].area_mm2 += t.unsigned_area();
        piece.area = MultiPolygon(keep);
        piece.area_mm2 = piece.area.unsigned_area();
        per_layer[piece.layer].extend(t.0);
    }
    segmented.pieces.retain(|piece| piece.area_mm2 > 0.0);
    for (l, t) in layers.iter_mut().zip(per_layer) {
        if !t.is_empty() {
            l.area = l.area.difference(&MultiPolygon(t));
        }
    }
    out
}

/// Runs the segment stage: the layers with their parts narrower than their
/// minimum width (`p.min_width_mm`) and their polygons smaller than
/// `p.min_printable_area_mm2` given to a neighbour or removed (so no bed is
/// cut for them; see `slivers.rs`), cut into pieces.
pub fn run(
    t: &Terrain,
    tri: &Triangulated,
    m: &Marked,
    p: &SegParams,
    progress: &dyn ProgressSink,
) -> Result<SegmentOutput, SegError> {
    use landscaper_model::width::Thinned;
    let mut layers = layers(t, tri, m);
    let rules: Vec<Rule> = layers
        .iter()
        .map(|l| Rule { min_width_mm: p.min_width_mm.get(&l.name).copied(), takes: !p.keep_outline.contains(&l.name) })
        .collect();
    // (Ingest widened what is too thin of each feature; here what the
    // overlaps between features leave too thin.)
    let losses = eliminate(&mut layers, &rules, p.min_printable_area_mm2.max(0.0));
    let mut segmented = segment(&layers, p, progress)?;
    let mut cut = thin_cuts(&mut layers, &mut segmented, p);
    for (c, n) in cut.iter_mut().zip(crate::necks::split_at_necks(&mut layers, &mut segmented, p)) {
        c.parts += n.parts;
        c.area_mm2 += n.area_mm2;
    }
    // What the thin cuts and the necks took can leave a piece in parts: each a piece.
    let (area, _) = crate::printable(p)?;
    segmented.pieces = crate::code::split_bodies(std::mem::take(&mut segmented.pieces), area, p.margin_mm)?;
    let features: Vec<usize> = segmented.layers.iter().map(|l| l.features).collect();
    crate::code::assign(&mut segmented.pieces, &layers, &features);
    crate::recount(&mut segmented);
    for (((s, lost), l), c) in segmented.layers.iter_mut().zip(losses).zip(&layers).zip(cut) {
        let t = Thinned { parts: lost.thin.parts + c.parts, area_mm2: lost.thin.area_mm2 + c.area_mm2 };
        let small = lost.small.parts;
        tracing::debug!(
            layer = %l.name,
            before_cut_mm2 = format!("{:.2}", lost.thin.area_mm2),
            of_pieces_mm2 = format!("{:.2}", c.area_mm2),
            "thin parts removed"
        );
        s.thin_parts = t.parts;
        s.thin_mm2 = t.area_mm2;
        s.dropped_components += small;
        s.merged_parts = lost.merged.parts;
        s.merged_mm2 = lost.merged.area_mm2;
        if t.parts > 0 {
            tracing::warn!(
                layer = %l.name,
                parts = t.parts,
                area_mm2 = format!("{:.2}", t.area_mm2),
                "removed parts narrower than the layer's minimum printed width plus its clearance"
            );
        }
        if small > 0 {
            tracing::warn!(layer = %l.name, dropped = small, "dropped features smaller than the printable minimum");
        }
    }
    Ok(SegmentOutput { layers, segmented })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_short_and_unique() {
        let names = ["base", "water", "buildings", "waterways", "b", "roads", "residential", "railways"];
        assert_eq!(layer_codes(&names), vec!["B", "W", "BU", "WA", "BA", "R", "RE", "RA"]);
        assert_eq!(layer_codes(&["a1", "a", "2"]), vec!["A", "AA", "L"]);
    }
}
