//! Feature classes: which OSM objects make up a layer, and how it is printed.
//!
//! A class selects OSM objects with tag rules written as strings:
//! `"building"` (any value), `"natural=water"`, `"highway=primary|secondary"`.
//! An object belongs to a class if any of its `tags` rules match and none of
//! its `exclude` rules do. Each object goes to the first class that selects it,
//! in config order, unless the class sets `shared: true`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// How a class's OSM objects become areas.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum FeatureKind {
    /// Closed ways and multipolygons (lakes, forests, fields).
    Area,
    /// Lines buffered to a width (roads, paths, streams, railways).
    Path,
    /// Building footprints (areas that keep height, levels and roof shape).
    Building,
}

/// One feature class: a layer of the model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct FeatureClass {
    /// Unique name, e.g. `"water"`.
    pub name: String,
    /// Tag rules; an object matching any of them is selected.
    pub tags: Vec<String>,
    /// Tag rules that deselect an object.
    #[serde(default)]
    pub exclude: Vec<String>,
    /// Area, path or building.
    pub kind: FeatureKind,
    /// Material name, e.g. `"PLA blue"`; pieces of one material print together.
    #[serde(default)]
    pub material: Option<String>,
    /// Display colour as `#rrggbb`.
    #[serde(default = "d_color")]
    pub color: String,
    /// Also allow objects already taken by an earlier class.
    #[serde(default)]
    pub shared: bool,
    /// Layer thickness in mm.
    #[serde(default = "d_thickness")]
    pub layer_thickness_mm: f64,
    /// How deep the base is indented under the layer, in mm.
    #[serde(default = "d_indent")]
    pub indent_mm: f64,
    /// Real-world width of a path in metres (paths only), where the object
    /// has no `width` or `lanes` tag and its value is not in `widths_m`.
    #[serde(default = "d_width")]
    pub width_m: f64,
    /// Widths in metres per value of the first tag key, e.g. `{"primary": 12}`.
    #[serde(default)]
    pub widths_m: std::collections::BTreeMap<String, f64>,
    /// Paths only: per value of the first tag key, how many times
    /// `min_printed_width_mm` the path prints at least, e.g.
    /// `{"primary": 2.0}`, so the hierarchy still shows where real widths
    /// at scale are all below the minimum (values not listed: 1).
    #[serde(default)]
    pub min_width_factors: std::collections::BTreeMap<String, f64>,
    /// The narrowest a printed piece of this class may be, in model mm
    /// (paper section 6.1 asks for at least 0.5 mm; the default 0.8 mm is two
    /// 0.4 mm extrusion lines). Ingest widens paths (and grows small
    /// buildings) to this plus the class's clearance, so that after each side
    /// gives up half the clearance the piece prints this wide; parts of areas
    /// narrower than that are removed from the layer (and counted).
    #[serde(default = "d_min_printed_width")]
    pub min_printed_width_mm: f64,
    /// This class's own total clearance (mm) between its pieces and what they
    /// meet (bed walls, neighbours), instead of the model's `fit_offset_mm`;
    /// each side gives up half.
    #[serde(default)]
    pub fit_offset_mm: Option<f64>,
    /// Smallest area in model mm² kept for this class; smaller ones are dropped and counted.
    #[serde(default = "d_min_area")]
    pub min_area_mm2: f64,
    /// Keep objects that are underground or under cover (a `tunnel` other
    /// than `no`: tunnels, culverts, building passages; `covered=yes`;
    /// `location=underground|underwater`). By default they are left out
    /// (and counted), as nothing of them shows on the surface.
    #[serde(default)]
    pub underground: bool,
    /// Areas only: the class's lines are coastlines (`natural=coastline`,
    /// land on their left): the sea they bound inside the region becomes
    /// this class's area, at 0 m, with the land within `coast_band_m` eased
    /// down to it.
    #[serde(default)]
    pub coastline: bool,
    /// Areas only: each area lies flat at one level, its `ele` tag or the
    /// lowest terrain height on its shore, whichever is lower (water would
    /// spill over a lower shore); the terrain under it is set to that level.
    /// Areas tagged as flowing water (`water=river|stream|canal|…`,
    /// `waterway=riverbank`) follow the terrain.
    #[serde(default)]
    pub flat: bool,
}

/// Whether an object with `tags` is underground or under cover: what a
/// class leaves out unless it sets `underground`.
pub fn is_underground<'a>(tags: impl IntoIterator<Item = (&'a str, &'a str)>) -> bool {
    tags.into_iter().any(|(k, v)| match k {
        "tunnel" => v != "no",
        "covered" => v == "yes",
        "location" => matches!(v, "underground" | "underwater"),
        _ => false,
    })
}

fn d_color() -> String {
    "#808080".into()
}
fn d_thickness() -> f64 {
    1.0
}
fn d_indent() -> f64 {
    0.6
}
fn d_width() -> f64 {
    4.0
}
fn d_min_printed_width() -> f64 {
    0.8
}

/// The paper's smallest printable width (section 6.1), mm.
pub(crate) const PAPER_MIN_WIDTH_MM: f64 = 0.5;
fn d_min_area() -> f64 {
    0.25
}

/// One parsed tag rule.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TagRule {
    /// The key.
    pub key: String,
    /// Accepted values; empty means any value.
    pub values: Vec<String>,
}

impl TagRule {
    /// Parses `key`, `key=*` or `key=v1|v2`.
    pub fn parse(s: &str) -> Result<TagRule, String> {
        let (key, values) = match s.split_once('=') {
            None => (s, Vec::new()),
            Some((k, "*")) => (k, Vec::new()),
            Some((k, v)) => (k, v.split('|').map(|x| x.trim().to_string()).collect()),
        };
        let key = key.trim();
        if key.is_empty() || values.iter().any(|v| v.is_empty()) {
            return Err(format!("tag rule `{s}` is not valid; write `key`, `key=*`, `key=value` or `key=v1|v2`"));
        }
        // `landuse==forest` would select the value `=forest`, which nothing has.
        if let Some(v) = values.iter().find(|v| v.contains('=')) {
            let fixed = format!("{key}={}", v.trim_start_matches('='));
            return Err(format!("tag rule `{s}` has `=` in the value `{v}`; write one `=`, as in `{fixed}`"));
        }
        if key.contains(|c: char| c.is_whitespace() || c == '|') {
            return Err(format!("tag rule `{s}`: the key `{key}` has a space or `|` in it; write `key=v1|v2`"));
        }
        Ok(TagRule { key: key.to_string(), values })
    }

    /// Parses a list of rules, leaving out the invalid ones (which
    /// [`FeatureClass::validate`] reports).
    pub fn parse_all(rules: &[String]) -> Vec<TagRule> {
        rules.iter().filter_map(|s| TagRule::parse(s).ok()).collect()
    }

    /// Whether a tag list (sorted or not) matches this rule.
    pub fn matches<'a>(&self, tags: impl IntoIterator<Item = (&'a str, &'a str)>) -> bool {
        tags.into_iter().any(|(k, v)| k == self.key && (self.values.is_empty() || self.values.iter().any(|x| x == v)))
    }
}

impl FeatureClass {
    /// The material pieces of this class print in (the class name unless set).
    pub fn material(&self) -> &str {
        self.material.as_deref().unwrap_or(&self.name)
    }

    /// The total clearance (mm) of this class's pieces: its own
    /// `fit_offset_mm`, else the model's `global`.
    pub fn clearance_mm(&self, global: f64) -> f64 {
        self.fit_offset_mm.unwrap_or(global)
    }

    /// The narrowest outline (mm) a feature of this class may have: the
    /// printed minimum plus the clearance, half of which each side gives up.
    pub fn min_outline_mm(&self, global_clearance: f64) -> f64 {
        self.min_printed_width_mm + self.clearance_mm(global_clearance)
    }

    /// Checks the class; the error says what is wrong.
    pub fn validate(&self) -> Result<(), String> {
        if self.name.is_empty() || !self.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
            return Err(format!("name `{}` must be non-empty ASCII letters, digits, `_` or `-`", self.name));
        }
        if (self.coastline || self.flat) && self.kind != FeatureKind::Area {
            return Err(format!("class `{}`: coastline and flat are for classes of kind area", self.name));
        }
        if self.tags.is_empty() {
            return Err(format!("class `{}` selects nothing: give at least one tag rule", self.name));
        }
        for r in self.tags.iter().chain(&self.exclude) {
            TagRule::parse(r)?;
        }
        let c = self.color.strip_prefix('#').unwrap_or("");
        if c.len() != 6 || !c.chars().all(|c| c.is_ascii_hexdigit()) {
            return Err(format!("color `{}` must be #rrggbb", self.color));
        }
        for (f, v) in [("layer_thickness_mm", self.layer_thickness_mm), ("width_m", self.width_m)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{f} must be positive, got {v}"));
            }
        }
        let w = self.min_printed_width_mm;
        if !(w.is_finite() && (PAPER_MIN_WIDTH_MM..=20.0).contains(&w)) {
            return Err(format!(
                "min_printed_width_mm must be between {PAPER_MIN_WIDTH_MM} mm (the thinnest a piece survives \
                 being taken off the bed) and 20 mm, got {w}"
            ));
        }
        if let Some(c) = self.fit_offset_mm {
            if !(c.is_finite() && (0.0..=2.0).contains(&c)) {
                return Err(format!("fit_offset_mm must be between 0 and 2 mm, got {c}"));
            }
        }
        if !(self.indent_mm.is_finite() && self.indent_mm >= 0.0 && self.min_area_mm2 >= 0.0) {
            return Err("indent_mm and min_area_mm2 must be zero or positive".into());
        }
        if let Some((k, w)) = self.widths_m.iter().find(|(_, w)| !(w.is_finite() && **w > 0.0)) {
            return Err(format!("widths_m.{k} must be positive, got {w}"));
        }
        if let Some((k, f)) = self.min_width_factors.iter().find(|(_, f)| !(f.is_finite() && (1.0..=10.0).contains(*f)))
        {
            return Err(format!(
                "min_width_factors.{k} must be between 1 and 10 (times min_printed_width_mm), got {f}"
            ));
        }
        Ok(())
    }
}

fn class(name: &str, kind: FeatureKind, color: &str, tags: &[&str]) -> FeatureClass {
    FeatureClass {
        name: name.into(),
        tags: tags.iter().map(|s| s.to_string()).collect(),
        exclude: Vec::new(),
        kind,
        material: None,
        color: color.into(),
        shared: false,
        layer_thickness_mm: d_thickness(),
        indent_mm: d_indent(),
        width_m: d_width(),
        widths_m: Default::default(),
        min_width_factors: Default::default(),
        min_printed_width_mm: d_min_printed_width(),
        fit_offset_mm: None,
        min_area_mm2: d_min_area(),
        underground: false,
        coastline: false,
        flat: false,
    }
}

/// The material of the default water classes: translucent, so the bed
/// shows through as depth.
pub const WATER_MATERIAL: &str = "translucent blue";

/// The default feature classes, used when a config names none.
pub fn default_feature_classes() -> Vec<FeatureClass> {
    use FeatureKind::*;
    let mut roads = class(
        "roads",
        Path,
        "#f4f1e8",
        &["highway=motorway|trunk|primary|secondary|tertiary|unclassified|residential|living_street|service|motorway_link|trunk_link|primary_link|secondary_link|tertiary_link|road|track"],
    );
    roads.exclude = vec!["area=yes".into()];
    roads.width_m = 6.0;
    roads.widths_m = [
        ("motorway", 20.0),
        ("trunk", 16.0),
        ("primary", 12.0),
        ("secondary", 10.0),
        ("tertiary", 8.0),
        ("service", 4.0),
        ("track", 3.0),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    roads.min_width_factors = [
        ("motorway", 2.4),
        ("trunk", 2.2),
        ("primary", 2.0),
        ("secondary", 1.6),
        ("tertiary", 1.4),
        ("motorway_link", 1.4),
        ("trunk_link", 1.4),
        ("primary_link", 1.2),
        ("unclassified", 1.2),
        ("residential", 1.2),
        ("living_street", 1.2),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let mut paths = class("paths", Path, "#c8a070", &["highway=footway|path|cycleway|bridleway|steps|pedestrian"]);
    paths.width_m = 2.0;
    paths.exclude = vec!["area=yes".into()];
    let mut waterways = class("waterways", Path, "#4a90d9", &["waterway=river|stream|canal|ditch|drain"]);
    waterways.width_m = 3.0;
    waterways.widths_m = [("river", 15.0), ("canal", 10.0), ("ditch", 1.5), ("drain", 1.5)]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    waterways.min_width_factors =
        [("river", 1.6), ("canal", 1.4)].into_iter().map(|(k, v)| (k.to_string(), v)).collect();
    let mut railways = class("railways", Path, "#555555", &["railway=rail|light_rail|narrow_gauge|tram"]);
    railways.width_m = 4.0;
    let mut buildings = class("buildings", Building, "#c0504d", &["building"]);
    buildings.exclude = vec!["building=no".into()];
    buildings.layer_thickness_mm = 1.5;
    let mut water =
        class("water", Area, "#3070c0", &["natural=water", "landuse=reservoir|basin", "waterway=riverbank", "water"]);
    water.flat = true;
    water.material = Some(WATER_MATERIAL.into());
    let mut sea = class("sea", Area, "#2a64b4", &["natural=coastline"]);
    sea.coastline = true;
    sea.material = Some(WATER_MATERIAL.into());
    vec![
        water,
        sea,
        class("forest", Area, "#2e7d32", &["landuse=forest", "natural=wood"]),
        class(
            "grass",
            Area,
            "#9ccc65",
            &["landuse=grass|meadow|recreation_ground|village_green", "natural=grassland|heath", "leisure=park"],
        ),
        class("residential", Area, "#e0c8a8", &["landuse=residential"]),
        buildings,
        roads,
        paths,
        waterways,
        railways,
    ]
}
