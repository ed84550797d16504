//! The `title` section of the config: a plate that says what the model is.
//!
//! The plate is a piece of its own layer (class [`TITLE_CLASS`]) in its own
//! bed at a corner of the model: ingest places its rectangle where the
//! terrain under it is flattest, every other layer gives way to it, and
//! design builds it with a flat top (at the thickness above the highest
//! terrain under it) with [`Title::lines`] engraved: the model's name, its
//! scale and a north arrow, the OpenStreetMap attribution the ODbL asks for,
//! and the DEM's source.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::classes::{FeatureClass, FeatureKind};

/// The title plate's class (and layer) name; no other class may have it
/// while the plate is enabled.
pub const TITLE_CLASS: &str = "title";

/// The attribution line OpenStreetMap's licence (ODbL) asks for.
pub const OSM_ATTRIBUTION: &str = "\u{a9} OpenStreetMap contributors";

/// The characters a title line may hold (what the engraving font draws).
pub const TITLE_CHARS: &str = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789 -_.:,()/\u{a9}\u{b7}%";

/// The plate's margin around its text, in letter heights.
pub const PLATE_PAD: f64 = 0.8;
/// The distance from one line's baseline to the next, in letter heights.
pub const LINE_PITCH: f64 = 1.6;

/// A title plate in its own bed at the model's edge.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Title {
    /// Build the plate.
    #[serde(default)]
    pub enabled: bool,
    /// The first line (default: the model's name).
    #[serde(default)]
    pub text: Option<String>,
    /// Where the DEM comes from, for the line `DEM: ...` (default: the DEM
    /// files' names), e.g. `"SRTM 3, NASA"`.
    #[serde(default)]
    pub dem_source: Option<String>,
    /// Letter height in mm.
    #[serde(default = "d_letter")]
    pub letter_mm: f64,
    /// The plate's thickness above the highest terrain under it, in mm
    /// (its flat top carries the engraving).
    #[serde(default = "d_thickness")]
    pub thickness_mm: f64,
    /// Material name (default `title`).
    #[serde(default)]
    pub material: Option<String>,
    /// Display colour as `#rrggbb`.
    #[serde(default = "d_color")]
    pub color: String,
}

fn d_letter() -> f64 {
    3.0
}
fn d_thickness() -> f64 {
    2.0
}
fn d_color() -> String {
    "#f0ead6".into()
}

impl Default for Title {
    fn default() -> Self {
        Title {
            enabled: false,
            text: None,
            dem_source: None,
            letter_mm: d_letter(),
            thickness_mm: d_thickness(),
            material: None,
            color: d_color(),
        }
    }
}

impl Title {
    /// The lines engraved, top to bottom, in capitals (the font's
    /// lowercase has no descenders, and engraved capitals read best): the
    /// name, the scale (a north arrow follows it on the plate), the OSM
    /// attribution and the DEM's source (`dem_names` when none is given).
    pub fn lines(&self, model_name: &str, scale: f64, dem_names: &str) -> Vec<String> {
        let name = self.text.clone().unwrap_or_else(|| model_name.to_string());
        let dem = self.dem_source.clone().unwrap_or_else(|| dem_names.to_string());
        [name, format!("1:{}", scale.round()), OSM_ATTRIBUTION.to_string(), format!("DEM: {dem}")]
            .map(|l| l.to_uppercase())
            .to_vec()
    }

    /// The stroke width of the letters (mm).
    pub fn stroke_mm(&self) -> f64 {
        (0.16 * self.letter_mm).clamp(0.45, 0.8)
    }

    /// The plate's size `[width, depth]` in mm for `lines`: the longest line
    /// (the scale's with the arrow, two letters wide) and the margins.
    pub fn plate_mm(&self, lines: &[String]) -> [f64; 2] {
        let h = self.letter_mm;
        let chars = |i: usize, l: &String| l.chars().count() as f64 + if i == 1 { 2.0 } else { 0.0 };
        let longest = lines.iter().enumerate().map(|(i, l)| chars(i, l)).fold(0.0, f64::max);
        let n = lines.len() as f64;
        [longest * h + 2.0 * PLATE_PAD * h, (n - 1.0) * LINE_PITCH * h + h + 2.0 * PLATE_PAD * h]
    }

    /// The plate's feature class: an area no OSM object has.
    pub fn class(&self) -> FeatureClass {
        FeatureClass {
            name: TITLE_CLASS.into(),
            tags: vec!["landscaper:title=plate".into()],
            exclude: Vec::new(),
            kind: FeatureKind::Area,
            material: self.material.clone(),
            color: self.color.clone(),
            shared: false,
            layer_thickness_mm: self.thickness_mm,
            indent_mm: 0.6,
            width_m: 0.0,
            widths_m: Default::default(),
            min_width_factors: Default::default(),
            min_printed_width_mm: 0.8,
            fit_offset_mm: None,
            min_area_mm2: 0.0,
            underground: false,
            coastline: false,
            flat: false,
        }
    }

    /// Its checks: a field and what is wrong with it.
    pub(crate) fn check(&self) -> Result<(), (String, String)> {
        let bad = |f: &str, m: String| Err((format!("title.{f}"), m));
        if !(self.letter_mm.is_finite() && (2.0..=20.0).contains(&self.letter_mm)) {
            return bad("letter_mm", format!("must be between 2 and 20 mm, got {}", self.letter_mm));
        }
        if !(self.thickness_mm.is_finite() && (1.5..=10.0).contains(&self.thickness_mm)) {
            return bad(
                "thickness_mm",
                format!(
                    "must be between 1.5 mm (the engraving and the floor under it) and 10 mm, got {}",
                    self.thickness_mm
                ),
            );
        }
        for (f, v) in [("text", &self.text), ("dem_source", &self.dem_source)] {
            let Some(v) = v else { continue };
            if let Some(c) = v.chars().find(|c| !TITLE_CHARS.contains(*c)) {
                return bad(f, format!("{c:?} cannot be engraved: use letters, digits, spaces and - _ . : , ( ) /"));
            }
            if v.trim().is_empty() || v.chars().count() > 40 {
                return bad(f, format!("must have 1 to 40 characters, got {}", v.chars().count()));
            }
        }
        Ok(())
    }
}

/// The lines of `cfg`'s title plate: its name, scale, the OSM attribution
/// and the DEM's source (by default the DEM files' names, with characters
/// the font lacks as `-`, at most 32 characters).
pub fn lines_for(cfg: &crate::Config) -> Vec<String> {
    let names: Vec<String> = cfg
        .inputs
        .dem
        .iter()
        .filter_map(|p| p.file_stem())
        .map(|s| s.to_string_lossy().chars().map(|c| if TITLE_CHARS.contains(c) { c } else { '-' }).collect())
        .collect();
    let mut dem = names.join(", ");
    if dem.chars().count() > 32 {
        dem = dem.chars().take(31).collect::<String>() + ".";
    }
    let name: String = cfg.name().chars().map(|c| if TITLE_CHARS.contains(c) { c } else { '-' }).collect();
    cfg.title.lines(&name, cfg.scale, &dem)
}
