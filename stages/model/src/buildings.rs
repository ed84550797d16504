//! The `buildings` section of the config (paper §6.3.2: buildings at their
//! heights, with gable, hip or flat roofs), what the buildings node hands
//! the roofs node (footprints and their tags) and what the roofs node hands
//! design (wall heights and roof height fields).
//!
//! Heights, in this order of precedence:
//!
//! 1. `height` (the whole building, roof included) when tagged; the roof's
//!    rise from `roof:height`, else from `roof:levels` × `storey_m`, else
//!    from the roof's pitch, and the walls the rest;
//! 2. `building:levels` × `storey_m` for the walls, the roof as above;
//! 3. the default of the `building=` value (`types`, below);
//! 4. an untagged `building=yes` (or an unknown value): the first band of
//!    `untagged` whose `below_m2` exceeds the footprint's area; where the
//!    buildings within `neighbour_radius_m` cover more than
//!    `dense_coverage` of the ground (a town centre), `dense_extra_m` more;
//!    inside `landuse=industrial|commercial|retail`, the band's height but a
//!    flat roof (halls, shops).
//!
//! Every default and untagged height then varies per building by up to
//! ± `variation` (a fraction), drawn from the OSM id and `seed`, so a town
//! does not print as one height; tagged heights are kept as mapped.
//! `min_height` is read but not used: parts that start above the ground
//! are clamped to it (no overhangs).
//!
//! Default wall heights (m) by `building=` value, storeys of 3 m for homes
//! and 4 m for shops, offices and halls (the storey heights of the OSM
//! wiki's Simple 3D Buildings and OSM2World's building defaults):
//!
//! | value | walls | roof |
//! |---|---|---|
//! | `bungalow` | 3 | by distribution |
//! | `house`, `detached`, `semidetached_house`, `terrace`, `farm` | 6 | by distribution |
//! | `residential` | 9 | by distribution |
//! | `apartments`, `dormitory` | 12 | by distribution |
//! | `hotel` | 15 | flat |
//! | `commercial`, `office`, `civic`, `public` | 12 | flat |
//! | `retail`, `supermarket`, `kiosk`, `service` | 4 | flat |
//! | `industrial`, `warehouse`, `manufacture`, `hangar` | 8 | flat |
//! | `garage`, `garages`, `carport`, `shed`, `hut` | 2.5 | flat |
//! | `roof`, `ruins` | 3 | flat |
//! | `barn`, `farm_auxiliary`, `cowshed`, `stable` | 5 | gabled |
//! | `greenhouse` | 3 | gabled |
//! | `school`, `university`, `college`, `kindergarten` | 9 | by distribution |
//! | `hospital` | 15 | flat |
//! | `church`, `cathedral` | 14 | gabled |
//! | `chapel` | 6 | gabled |
//! | `train_station`, `transportation` | 8 | flat |
//! | `parking` | 9 | flat |
//!
//! Untagged (`building=yes`), by footprint: under 30 m² 2.5 m (sheds,
//! garages), under 60 m² 3 m, under 250 m² 6 m (houses), under 800 m² 9 m,
//! under 3000 m² 12 m, larger 10 m with a flat roof (`flat_above_m2`,
//! halls). Roof shapes of buildings without `roof:shape` are drawn from
//! `roof_shapes` (the paper's region: about 90 % gabled, 5 % hipped, 5 %
//! flat), deterministically per OSM id; `roof:shape` when tagged, mapped to
//! the nearest printable shape ([`RoofShape::from_tag`]).

use std::collections::BTreeMap;

use geo_types::Polygon;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::SourceRef;

/// The default of one `building=` value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct TypeDefault {
    /// The walls' height (m), up to the eaves.
    pub walls_m: f64,
    /// Its roof shape; unset, drawn from `roof_shapes`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roof: Option<RoofShape>,
}

/// One band of the untagged heights: footprints smaller than `below_m2`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct AreaBand {
    /// The band takes footprints smaller than this (m²).
    pub below_m2: f64,
    /// Their walls' height (m).
    pub walls_m: f64,
}

/// Buildings at their heights with roofs (paper §6.3.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Buildings {
    /// Heights and roofs at all; off, buildings print as flat layers of
    /// their class's thickness.
    #[serde(default = "d_true")]
    pub enabled: bool,
    /// The classes whose features are buildings; unset, every class of kind
    /// `building`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub classes: Option<Vec<String>>,
    /// One storey's height (m), for `building:levels` and `roof:levels`.
    #[serde(default = "d_storey")]
    pub storey_m: f64,
    /// Wall heights and roofs by `building=` value (see the module's table).
    #[serde(default = "default_types")]
    pub types: BTreeMap<String, TypeDefault>,
    /// Untagged buildings' wall heights by footprint area, smallest first.
    #[serde(default = "default_bands")]
    pub untagged: Vec<AreaBand>,
    /// Untagged buildings larger than this (m²) get flat roofs.
    #[serde(default = "d_flat_above")]
    pub flat_above_m2: f64,
    /// The radius (m) within which neighbours count.
    #[serde(default = "d_radius")]
    pub neighbour_radius_m: f64,
    /// Where buildings cover more than this share of the ground around an
    /// untagged building, it is `dense_extra_m` taller.
    #[serde(default = "d_dense")]
    pub dense_coverage: f64,
    /// What a dense neighbourhood adds (m) to untagged buildings of 60 m² or more.
    #[serde(default = "d_dense_extra")]
    pub dense_extra_m: f64,
    /// Default and untagged heights vary per building by up to this share.
    #[serde(default = "d_variation")]
    pub variation: f64,
    /// The share of each roof shape among buildings without `roof:shape`.
    #[serde(default = "default_shapes")]
    pub roof_shapes: BTreeMap<RoofShape, f64>,
    /// Each shape's pitch (degrees) where no `roof:height` is tagged.
    #[serde(default = "default_pitches")]
    pub pitch_deg: BTreeMap<RoofShape, f64>,
    /// The lowest wall top (mm) above the highest ground under a building.
    #[serde(default = "d_min_wall")]
    pub min_wall_mm: f64,
    /// A roof whose rise would print under this many layers is flat.
    #[serde(default = "d_min_layers")]
    pub min_roof_layers: f64,
    /// The seed of the per-building variation and roof draws (with the OSM id).
    #[serde(default)]
    pub seed: u64,
}

/// A printable roof shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase")]
pub enum RoofShape {
    /// Flat at the wall top.
    Flat,
    /// Two slopes meeting at a ridge, vertical gable ends.
    Gabled,
    /// A slope from every wall (the straight skeleton).
    Hipped,
    /// One slope.
    Skillion,
    /// Every slope meeting at one apex.
    Pyramidal,
}

impl RoofShape {
    /// The printable shape of a `roof:shape` value; `None` if unknown.
    pub fn from_tag(v: &str) -> Option<RoofShape> {
        use RoofShape::*;
        Some(match v {
            "flat" => Flat,
            "gabled" | "saltbox" | "gabled_row" | "sawtooth" | "round" | "gambrel" => Gabled,
            "hipped" | "half-hipped" | "side_hipped" | "mansard" | "hipped-and-gabled" => Hipped,
            "skillion" | "lean_to" => Skillion,
            "pyramidal" | "dome" | "onion" | "cone" => Pyramidal,
            _ => return None,
        })
    }

    /// The name used in the config and summaries.
    pub fn name(self) -> &'static str {
        match self {
            RoofShape::Flat => "flat",
            RoofShape::Gabled => "gabled",
            RoofShape::Hipped => "hipped",
            RoofShape::Skillion => "skillion",
            RoofShape::Pyramidal => "pyramidal",
        }
    }
}

fn d_true() -> bool {
    true
}
fn d_storey() -> f64 {
    3.0
}
fn d_flat_above() -> f64 {
    3000.0
}
fn d_radius() -> f64 {
    60.0
}
fn d_dense() -> f64 {
    0.35
}
fn d_dense_extra() -> f64 {
    3.0
}
fn d_variation() -> f64 {
    0.15
}
fn d_min_wall() -> f64 {
    0.6
}
fn d_min_layers() -> f64 {
    2.0
}

/// The default wall heights and roofs per `building=` value (the module's table).
pub fn default_types() -> BTreeMap<String, TypeDefault> {
    use RoofShape::*;
    let rows: [(&[&str], f64, Option<RoofShape>); 18] = [
        (&["bungalow"], 3.0, None),
        (&["house", "detached", "semidetached_house", "terrace", "farm"], 6.0, None),
        (&["residential"], 9.0, None),
        (&["apartments", "dormitory"], 12.0, None),
        (&["hotel"], 15.0, Some(Flat)),
        (&["commercial", "office", "civic", "public"], 12.0, Some(Flat)),
        (&["retail", "supermarket", "kiosk", "service"], 4.0, Some(Flat)),
        (&["industrial", "warehouse", "manufacture", "hangar"], 8.0, Some(Flat)),
        (&["garage", "garages", "carport", "shed", "hut"], 2.5, Some(Flat)),
        (&["roof", "ruins"], 3.0, Some(Flat)),
        (&["barn", "farm_auxiliary", "cowshed", "stable"], 5.0, Some(Gabled)),
        (&["greenhouse"], 3.0, Some(Gabled)),
        (&["school", "university", "college", "kindergarten"], 9.0, None),
        (&["hospital"], 15.0, Some(Flat)),
        (&["church", "cathedral"], 14.0, Some(Gabled)),
        (&["chapel"], 6.0, Some(Gabled)),
        (&["train_station", "transportation"], 8.0, Some(Flat)),
        (&["parking"], 9.0, Some(Flat)),
    ];
    let mut out = BTreeMap::new();
    for (names, walls_m, roof) in rows {
        for n in names {
            out.insert(n.to_string(), TypeDefault { walls_m, roof });
        }
    }
    out
}

/// The default untagged bands (the module's text).
pub fn default_bands() -> Vec<AreaBand> {
    [(30.0, 2.5), (60.0, 3.0), (250.0, 6.0), (800.0, 9.0), (3000.0, 12.0), (f64::MAX, 10.0)]
        .into_iter()
        .map(|(below_m2, walls_m)| AreaBand { below_m2, walls_m })
        .collect()
}

/// The default roof shape distribution (paper: about 90 % gable, 5 % hip, 5 % flat).
pub fn default_shapes() -> BTreeMap<RoofShape, f64> {
    [(RoofShape::Gabled, 0.9), (RoofShape::Hipped, 0.05), (RoofShape::Flat, 0.05)].into_iter().collect()
}

/// The default pitches (degrees).
pub fn default_pitches() -> BTreeMap<RoofShape, f64> {
    use RoofShape::*;
    [(Gabled, 40.0), (Hipped, 35.0), (Pyramidal, 40.0), (Skillion, 15.0)].into_iter().collect()
}

impl Default for Buildings {
    fn default() -> Self {
        Buildings {
            enabled: true,
            classes: None,
            storey_m: d_storey(),
            types: default_types(),
            untagged: default_bands(),
            flat_above_m2: d_flat_above(),
            neighbour_radius_m: d_radius(),
            dense_coverage: d_dense(),
            dense_extra_m: d_dense_extra(),
            variation: d_variation(),
            roof_shapes: default_shapes(),
            pitch_deg: default_pitches(),
            min_wall_mm: d_min_wall(),
            min_roof_layers: d_min_layers(),
            seed: 0,
        }
    }
}

impl Buildings {
    /// The building classes of a model with the classes `all` (name, kind
    /// is building): none unless enabled.
    pub fn building_classes(&self, all: &[(&str, bool)]) -> Vec<String> {
        match &self.classes {
            _ if !self.enabled => Vec::new(),
            Some(c) => c.clone(),
            None => all.iter().filter(|(_, b)| *b).map(|(c, _)| c.to_string()).collect(),
        }
    }

    /// Checks the section: (field, message) of the first problem.
    pub(crate) fn check(&self, classes: &[&str]) -> Result<(), (String, String)> {
        let bad = |f: &str, m: String| Err((format!("buildings.{f}"), m));
        let ranges = [
            ("storey_m", self.storey_m, 1.0, 10.0),
            ("flat_above_m2", self.flat_above_m2, 1.0, 1e9),
            ("neighbour_radius_m", self.neighbour_radius_m, 1.0, 1000.0),
            ("dense_coverage", self.dense_coverage, 0.0, 1.0),
            ("dense_extra_m", self.dense_extra_m, 0.0, 100.0),
            ("variation", self.variation, 0.0, 0.9),
            ("min_wall_mm", self.min_wall_mm, 0.1, 50.0),
            ("min_roof_layers", self.min_roof_layers, 0.0, 100.0),
        ];
        if let Some((f, v, lo, hi)) = ranges.iter().find(|(_, v, lo, hi)| !(v.is_finite() && (lo..=hi).contains(&v))) {
            return bad(f, format!("must be between {lo} and {hi}, got {v}"));
        }
        for (i, c) in self.classes.iter().flatten().enumerate() {
            if !classes.contains(&c.as_str()) {
                let known = classes.join(", ");
                return bad(&format!("classes[{i}]"), format!("unknown class `{c}`; the classes are: {known}"));
            }
        }
        for (k, t) in &self.types {
            if !(t.walls_m.is_finite() && (0.5..=500.0).contains(&t.walls_m)) {
                return bad(&format!("types.{k}.walls_m"), format!("must be between 0.5 and 500, got {}", t.walls_m));
            }
        }
        self.check_lists()
    }

    fn check_lists(&self) -> Result<(), (String, String)> {
        let bad = |f: String, m: String| Err((format!("buildings.{f}"), m));
        if self.untagged.is_empty() {
            return bad("untagged".into(), "needs at least one band".into());
        }
        for (i, b) in self.untagged.iter().enumerate() {
            if !(b.walls_m.is_finite() && (0.5..=500.0).contains(&b.walls_m)) {
                return bad(
                    format!("untagged[{i}].walls_m"),
                    format!("must be between 0.5 and 500, got {}", b.walls_m),
                );
            }
            if i > 0 && b.below_m2.partial_cmp(&self.untagged[i - 1].below_m2) != Some(std::cmp::Ordering::Greater) {
                return bad(format!("untagged[{i}].below_m2"), "the bands must grow: each above the one before".into());
            }
        }
        let total: f64 = self.roof_shapes.values().sum();
        if self.roof_shapes.values().any(|v| !(v.is_finite() && *v >= 0.0))
            || total.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
        {
            return bad("roof_shapes".into(), "needs shares of zero or more, at least one above zero".into());
        }
        for (s, p) in &self.pitch_deg {
            if !(p.is_finite() && (1.0..=75.0).contains(p)) {
                return bad(format!("pitch_deg.{}", s.name()), format!("must be between 1 and 75, got {p}"));
            }
        }
        Ok(())
    }
}

/// A building's footprint and the tags its height and roof come from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Footprint {
    /// The OSM object it comes from.
    pub source: SourceRef,
    /// The footprint in model mm, as mapped (outer counter-clockwise).
    pub outline: Polygon<f64>,
    /// The tags that set its height and roof (`building`, `height`,
    /// `building:levels`, `roof:*`, `min_height`).
    pub tags: BTreeMap<String, String>,
    /// The `landuse` it stands in, if one of the kinds that matter.
    pub landuse: Option<String>,
}

/// What the roofs node reads: every building's footprint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BuildingInput {
    /// Model mm per real metre (1000 / scale).
    pub mm_per_m: f64,
    /// The footprints, in OSM id order.
    pub footprints: Vec<Footprint>,
}

/// Where a building's height came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum HeightSource {
    /// `height` tagged.
    Height,
    /// `building:levels` tagged.
    Levels,
    /// The default of its `building=` value.
    Type,
    /// Untagged: the heuristic.
    Untagged,
}

/// A building as design prints it: its walls' height and its roof as a
/// height field over its footprint, in model mm (vertical exaggeration
/// applied).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Roof {
    /// The OSM object.
    pub source: SourceRef,
    /// The footprint (model mm).
    pub outline: Polygon<f64>,
    /// The walls' height (mm) above the mean ground under the footprint.
    pub walls_mm: f64,
    /// The roof's shape as built.
    pub shape: RoofShape,
    /// The roof's height field: triangles covering the footprint, z (mm)
    /// above the wall top, zero at the eaves; empty for a flat roof.
    pub triangles: Vec<[[f64; 3]; 3]>,
}
