//! The stage around [`segment`](crate::segment): the layers of a marked
//! terrain (one per feature class, plus the base) and their segmentation.

use std::collections::BTreeSet;

use geo_types::{MultiPolygon, Polygon};
use landscaper_mark::Marked;
use landscaper_model::{ProgressSink, Terrain};
use landscaper_triangulate::Triangulated;
use serde::{Deserialize, Serialize};

use crate::{segment, Layer, SegError, SegParams, Segmented};

/// The output of the segment stage: the layers that were cut, and the pieces.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SegmentOutput {
    /// The base first, then one layer per class with visible features, in class order.
    pub layers: Vec<Layer>,
    /// The pieces and the per-layer figures.
    pub segmented: Segmented,
}

/// Short unique layer codes: the first letter of the name, or more letters
/// where that is taken (`base` → `B`, `buildings` → `BU`).
pub fn layer_codes(names: &[&str]) -> Vec<String> {
    let mut taken = BTreeSet::new();
    names
        .iter()
        .map(|n| {
            let up: String = n.chars().filter(|c| c.is_ascii_alphanumeric()).collect::<String>().to_ascii_uppercase();
            let code = (1..=up.len())
                .map(|k| up[..k].to_string())
                .chain((2..).map(|i| format!("{up}{i}")))
                .find(|c| !c.is_empty() && !taken.contains(c))
                .expect("an unused code exists");
            taken.insert(code.clone());
            code
        })
        .collect()
}

/// The layers of a marked terrain: the base (the whole region) and, per
/// class, the union of its visible feature submeshes.
pub fn layers(t: &Terrain, tri: &Triangulated, m: &Marked) -> Vec<Layer> {
    let mut per_class: Vec<Vec<Polygon<f64>>> = vec![Vec::new(); t.classes.len()];
    for s in m.submeshes.iter().filter(|s| (s.class as usize) < t.classes.len()) {
        per_class[s.class as usize].extend(landscaper_mark::submesh::polygons(s, &tri.mesh).0);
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

/// Runs the segment stage.
pub fn run(
    t: &Terrain,
    tri: &Triangulated,
    m: &Marked,
    p: &SegParams,
    progress: &dyn ProgressSink,
) -> Result<SegmentOutput, SegError> {
    let layers = layers(t, tri, m);
    let segmented = segment(&layers, p, progress)?;
    Ok(SegmentOutput { layers, segmented })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_short_and_unique() {
        let names = ["base", "water", "buildings", "waterways", "b", "roads", "residential", "railways"];
        assert_eq!(layer_codes(&names), vec!["B", "W", "BU", "WA", "B2", "R", "RE", "RA"]);
    }
}
