//! The `vegetation` section of the config (paper §6.2: trees from a
//! tree-distribution simulation, printed as cones), and what ingest hands
//! the vegetation stage: the forests and the areas their trees keep clear of.
//!
//! Default species and their sources:
//!
//! | `leaf_type` | species | crown Ø mean | max radius | trees/ha | shade survival | senescence |
//! |---|---|---|---|---|---|---|
//! | `needleleaved` (default) | Scots pine, *Pinus sylvestris* | 3.8 m | 2.5 m | 500 | 0.05 | 0.003 |
//! | `broadleaved` | European beech, *Fagus sylvatica* | 7.0 m | 4.5 m | 140 | 0.35 | 0.002 |
//! | `mixed` | pine and beech in one stand (their means) | 5.2 m | 3.5 m | 240 | 0.2 | 0.003 |
//!
//! Crowns and densities of mature stands: Scots pine from the issue's
//! figures (mean crown 3.8 m, about 500 trees/ha, after Pretzsch's yield
//! tables); beech from Pretzsch, *Forest Dynamics, Growth and Yield* (2009),
//! crowns of 6–8 m in old stands of 100–200 trees/ha (140: where 7 m
//! crowns cover half the ground without overlapping, as printed crowns
//! may not); the mixed stand between the two. Shade survival follows the
//! species' shade tolerance (pine intolerant, beech tolerant, as in Lane and
//! Prusinkiewicz 2002's self-thinning model); senescence is the chance per
//! step that a tree at its full size dies.

use std::collections::BTreeMap;

use geo_types::MultiPolygon;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use crate::SourceRef;

/// One species of the simulation (lengths in real metres).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Species {
    /// The species' name, for the report.
    pub name: String,
    /// Mean crown diameter (m) of a mature stand's trees.
    pub crown_mean_m: f64,
    /// The largest crown radius (m) a tree reaches.
    pub max_radius_m: f64,
    /// Trees per hectare in a mature stand.
    pub density_per_ha: f64,
    /// The chance per step that a tree overlapped by a larger one survives
    /// (its shade tolerance).
    pub shade_survival: f64,
    /// The chance per step that a tree at its full size dies.
    pub senescence: f64,
}

/// Trees in the forests (paper §6.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Vegetation {
    /// Grow trees at all; off, forests print as flat layers.
    #[serde(default = "d_true")]
    pub enabled: bool,
    /// The area classes that get trees; unset, `forest` if the model has it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub classes: Option<Vec<String>>,
    /// The smallest printed crown diameter (mm). Where true crowns would be
    /// smaller at the model's scale, fewer and larger symbolic trees are
    /// simulated instead, every length scaled up alike.
    #[serde(default = "d_min_crown")]
    pub min_crown_mm: f64,
    /// Two crowns never come closer than this times the sum of their radii
    /// (α of the interaction rule d ≥ α (r_i + r_j)); at least 1, so crowns
    /// never overlap.
    #[serde(default = "d_one")]
    pub interaction: f64,
    /// Simulation steps (each: recruitment, growth, dominance, deaths).
    #[serde(default = "d_steps")]
    pub steps: u32,
    /// The seed of every forest's random numbers (with its OSM id).
    #[serde(default)]
    pub seed: u64,
    /// The species of forests without a `leaf_type` tag (a key of `species`).
    #[serde(default = "d_default_species")]
    pub default_species: String,
    /// The species per `leaf_type` value.
    #[serde(default = "default_species")]
    pub species: BTreeMap<String, Species>,
    /// A cone's height over its crown diameter.
    #[serde(default = "d_one")]
    pub cone_height_ratio: f64,
    /// The lowest printed cone (mm).
    #[serde(default = "d_min_height")]
    pub min_height_mm: f64,
    /// The highest printed cone (mm).
    #[serde(default = "d_max_height")]
    pub max_height_mm: f64,
    /// The largest vertical error (mm) of a cone's printed facets.
    #[serde(default = "d_tolerance")]
    pub tolerance_mm: f64,
}

fn d_true() -> bool {
    true
}
fn d_min_crown() -> f64 {
    1.2
}
fn d_one() -> f64 {
    1.0
}
fn d_steps() -> u32 {
    60
}
fn d_default_species() -> String {
    "needleleaved".into()
}
fn d_min_height() -> f64 {
    0.6
}
fn d_max_height() -> f64 {
    4.0
}
fn d_tolerance() -> f64 {
    0.1
}

/// The default species per `leaf_type` (see the module's table).
pub fn default_species() -> BTreeMap<String, Species> {
    let s = |name: &str, crown: f64, max_r: f64, density: f64, shade: f64, old: f64| Species {
        name: name.into(),
        crown_mean_m: crown,
        max_radius_m: max_r,
        density_per_ha: density,
        shade_survival: shade,
        senescence: old,
    };
    [
        ("needleleaved", s("Scots pine", 3.8, 2.5, 500.0, 0.05, 0.003)),
        ("broadleaved", s("European beech", 7.0, 4.5, 140.0, 0.35, 0.002)),
        ("mixed", s("pine and beech", 5.2, 3.5, 240.0, 0.2, 0.003)),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect()
}

impl Default for Vegetation {
    fn default() -> Self {
        Vegetation {
            enabled: true,
            classes: None,
            min_crown_mm: d_min_crown(),
            interaction: d_one(),
            steps: d_steps(),
            seed: 0,
            default_species: d_default_species(),
            species: default_species(),
            cone_height_ratio: d_one(),
            min_height_mm: d_min_height(),
            max_height_mm: d_max_height(),
            tolerance_mm: d_tolerance(),
        }
    }
}

impl Vegetation {
    /// The classes that get trees, of a model with the classes `all`:
    /// none unless enabled.
    pub fn tree_classes(&self, all: &[&str]) -> Vec<String> {
        match &self.classes {
            _ if !self.enabled => Vec::new(),
            Some(c) => c.clone(),
            None => all.iter().filter(|c| **c == "forest").map(|c| c.to_string()).collect(),
        }
    }

    /// Checks the section: (field, message) of the first problem.
    pub(crate) fn check(&self, classes: &[&str]) -> Result<(), (String, String)> {
        let bad = |f: &str, m: String| Err((format!("vegetation.{f}"), m));
        let ranges = [
            ("min_crown_mm", self.min_crown_mm, 0.4, 20.0),
            ("interaction", self.interaction, 1.0, 3.0),
            ("cone_height_ratio", self.cone_height_ratio, 0.1, 3.0),
            ("min_height_mm", self.min_height_mm, 0.1, 20.0),
            ("max_height_mm", self.max_height_mm, 0.1, 50.0),
            ("tolerance_mm", self.tolerance_mm, 0.01, 1.0),
        ];
        in_ranges(&ranges).map_err(|(f, m)| (format!("vegetation.{f}"), m))?;
        if self.min_height_mm > self.max_height_mm {
            return bad("min_height_mm", "must not exceed vegetation.max_height_mm".into());
        }
        if !(1..=1000).contains(&self.steps) {
            return bad("steps", format!("must be between 1 and 1000, got {}", self.steps));
        }
        for (i, c) in self.classes.iter().flatten().enumerate() {
            if !classes.contains(&c.as_str()) {
                return bad(
                    &format!("classes[{i}]"),
                    format!("unknown class `{c}`; the classes are: {}", classes.join(", ")),
                );
            }
        }
        if !self.species.contains_key(&self.default_species) {
            let known: Vec<_> = self.species.keys().cloned().collect();
            return bad(
                "default_species",
                format!("`{}` is not in vegetation.species ({})", self.default_species, known.join(", ")),
            );
        }
        for (k, s) in &self.species {
            s.check().map_err(|(f, m)| (format!("vegetation.species.{k}.{f}"), m))?;
        }
        Ok(())
    }
}

impl Species {
    fn check(&self) -> Result<(), (String, String)> {
        let ranges = [
            ("crown_mean_m", self.crown_mean_m, 0.2, 40.0),
            ("max_radius_m", self.max_radius_m, 0.1, 30.0),
            ("density_per_ha", self.density_per_ha, 1.0, 20000.0),
            ("shade_survival", self.shade_survival, 0.0, 1.0),
            ("senescence", self.senescence, 0.0, 1.0),
        ];
        in_ranges(&ranges)?;
        if self.max_radius_m * 2.0 < self.crown_mean_m {
            return Err(("max_radius_m".into(), "is less than half the mean crown diameter".into()));
        }
        Ok(())
    }
}

/// The first of `(field, value, lowest, highest)` out of its range.
fn in_ranges(ranges: &[(&str, f64, f64, f64)]) -> Result<(), (String, String)> {
    match ranges.iter().find(|(_, v, lo, hi)| !(v.is_finite() && (lo..=hi).contains(&v))) {
        Some((f, v, lo, hi)) => Err((f.to_string(), format!("must be between {lo} and {hi}, got {v}"))),
        None => Ok(()),
    }
}

/// A forest area (model mm) that gets trees.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Forest {
    /// Its class.
    pub class: String,
    /// The OSM object it comes from (its id seeds its trees).
    pub source: SourceRef,
    /// The area, clipped to the region: outer rings counter-clockwise.
    pub area: MultiPolygon<f64>,
    /// Its `leaf_type` tag, if any.
    pub leaf_type: Option<String>,
}

/// A line trees keep clear of: a path's centreline (model mm) and half its
/// printed width.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClearLine {
    /// The centreline's points.
    pub points: Vec<[f64; 2]>,
    /// Half its width (mm).
    pub half_width_mm: f64,
}

/// What the vegetation stage reads: the forests and what their trees keep
/// clear of, none of it depending on the fit offset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForestInput {
    /// Model mm per real metre (1000 / scale).
    pub mm_per_m: f64,
    /// The forests, in OSM id order.
    pub forests: Vec<Forest>,
    /// Paths, at their real width.
    pub clear_lines: Vec<ClearLine>,
    /// Areas of the classes above the forests' in the priorities (water,
    /// buildings, ...), as mapped.
    pub clear_areas: MultiPolygon<f64>,
}
