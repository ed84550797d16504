//! The vegetation stage (paper §6.2): the trees of every forest from a
//! tree-distribution simulation, as crowns (circles) in model mm, for design
//! to print as cones.
//!
//! Each forest is simulated on its own ([`sim`]), seeded from the
//! vegetation parameters and its OSM id, inside its area less what its
//! trees keep clear of ([`domain`]). Where true crowns would print smaller
//! than `min_crown_mm`, every length of the species is scaled up alike and
//! the density down by the square: fewer, larger symbolic trees, the
//! paper's own fallback, continuously in the scale.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod domain;
mod rng;
mod sim;

use landscaper_model::vegetation::{Forest, ForestInput, Species, Vegetation};
use landscaper_model::ProgressSink;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Format version of [`Trees`]; bump when the output changes.
pub const VERSION: u32 = 1;

/// Crowns below this fraction of the species' mean are saplings, not printed.
const CANOPY: f64 = 0.64;
/// A tree's full radius is drawn between this fraction of the mean and the maximum.
const FULL_LO: f64 = 1.0;
/// Steps a tree takes to grow to the maximum radius.
const MATURITY_STEPS: f64 = 8.0;
/// Seeds tried per step, as a fraction of the mature density.
const RECRUIT: f64 = 0.1;
/// A seed's radius, as a fraction of the mean.
const SEED: f64 = 0.1;

/// What the stage reads of the config: the simulation's parameters only
/// (the cones' shape is design's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VegParams {
    /// The smallest printed crown diameter (mm).
    pub min_crown_mm: f64,
    /// α of the interaction rule.
    pub interaction: f64,
    /// Steps.
    pub steps: u32,
    /// The seed.
    pub seed: u64,
    /// The species of untagged forests.
    pub default_species: String,
    /// Species per `leaf_type`.
    pub species: std::collections::BTreeMap<String, Species>,
}

impl VegParams {
    /// The simulation's part of the `vegetation` section.
    pub fn from_config(v: &Vegetation) -> VegParams {
        VegParams {
            min_crown_mm: v.min_crown_mm,
            interaction: v.interaction,
            steps: v.steps,
            seed: v.seed,
            default_species: v.default_species.clone(),
            species: v.species.clone(),
        }
    }
}

/// One printed tree: its crown in model mm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tree {
    /// The crown's centre (mm).
    pub p: [f64; 2],
    /// The crown's radius (mm).
    pub r: f64,
    /// Its class, an index into [`Trees::classes`].
    pub class: u16,
}

/// Figures of one forest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForestSummary {
    /// The OSM object, e.g. `way/123`.
    pub osm: String,
    /// The species simulated.
    pub species: String,
    /// The open area (real ha).
    pub area_ha: f64,
    /// Trees recruited in all steps.
    pub simulated: usize,
    /// Trees printed.
    pub kept: usize,
    /// Their mean crown diameter (real m).
    pub mean_crown_m: f64,
    /// Printed trees per real ha.
    pub density_per_ha: f64,
    /// The density the species aims at at this scale (its mature density
    /// over the square of the symbolic scale-up).
    pub target_per_ha: f64,
    /// How much every length was scaled up to print (1: true to scale).
    pub symbolic: f64,
}

/// The stage's figures.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct VegSummary {
    /// Forests simulated.
    pub forests: usize,
    /// Trees recruited in all.
    pub simulated: usize,
    /// Trees printed.
    pub trees: usize,
    /// Steps per forest.
    pub steps: u32,
    /// Their mean crown diameter (model mm).
    pub mean_crown_mm: f64,
    /// Per forest, in OSM id order.
    pub per_forest: Vec<ForestSummary>,
}

/// The output: every printed tree.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Trees {
    /// Class names, indexed by [`Tree::class`].
    pub classes: Vec<String>,
    /// The trees, forest by forest.
    pub trees: Vec<Tree>,
    /// Figures.
    pub summary: VegSummary,
}

/// Why the stage failed.
#[derive(Debug, thiserror::Error)]
pub enum VegError {
    /// Parameters that cannot be simulated.
    #[error("vegetation: {0}")]
    BadParams(String),
}

/// The trees of every forest of `input`.
pub fn simulate(input: &ForestInput, p: &VegParams, progress: &dyn ProgressSink) -> Result<Trees, VegError> {
    let key = serde_json::to_string(p).map_err(|e| VegError::BadParams(e.to_string()))?;
    let mut classes: Vec<String> = input.forests.iter().map(|f| f.class.clone()).collect();
    classes.sort();
    classes.dedup();
    progress.phase("growing trees", input.forests.len() as u64);
    let results: Vec<Result<(Vec<Tree>, ForestSummary), VegError>> = input
        .forests
        .par_iter()
        .map(|f| {
            let class = classes.binary_search(&f.class).expect("listed") as u16;
            let out = forest(input, f, p, &key, class);
            progress.inc(1);
            out
        })
        .collect();
    let mut out = Trees { classes, ..Trees::default() };
    for r in results {
        let (trees, s) = r?;
        out.summary.simulated += s.simulated;
        out.trees.extend(trees);
        out.summary.per_forest.push(s);
    }
    let s = &mut out.summary;
    (s.forests, s.trees, s.steps) = (input.forests.len(), out.trees.len(), p.steps);
    s.mean_crown_mm = if out.trees.is_empty() {
        0.0
    } else {
        out.trees.iter().map(|t| 2.0 * t.r).sum::<f64>() / out.trees.len() as f64
    };
    Ok(out)
}

/// One forest's trees and figures.
fn forest(
    input: &ForestInput,
    f: &Forest,
    p: &VegParams,
    key: &str,
    class: u16,
) -> Result<(Vec<Tree>, ForestSummary), VegError> {
    let name = f.leaf_type.as_deref().filter(|l| p.species.contains_key(*l)).unwrap_or(&p.default_species);
    let sp = p.species.get(name).ok_or_else(|| VegError::BadParams(format!("no species `{name}`")))?;
    let mm = input.mm_per_m;
    let mean_r = sp.crown_mean_m / 2.0;
    let symbolic = (p.min_crown_mm / 2.0 / (CANOPY * mean_r * mm)).max(1.0);
    let k = symbolic * mm;
    let stand_lo = FULL_LO * mean_r * k;
    let r_canopy = CANOPY * mean_r * k;
    let domain =
        domain::Domain::new(&f.area, &input.clear_areas, &input.clear_lines, r_canopy / 1.5, sp.max_radius_m * k);
    let target_per_ha = sp.density_per_ha / (symbolic * symbolic);
    let ha_per_mm2 = 1.0 / (mm * mm * 10_000.0);
    let box_ha = domain.size[0] as f64 * domain.size[1] as f64 * domain.cell * domain.cell * ha_per_mm2;
    let stand = sim::Stand {
        r_seed: SEED * mean_r * k,
        growth: sp.max_radius_m * k / MATURITY_STEPS,
        r_full: [stand_lo, sp.max_radius_m * k],
        r_canopy,
        alpha: p.interaction,
        shade: sp.shade_survival,
        senescence: sp.senescence,
        seeds: (RECRUIT * target_per_ha * box_ha).round().min(1e8) as usize,
    };
    let mut rng = rng::Rng::new(seed(key, f));
    let (canopy, simulated) = sim::run(&domain, &stand, p.steps, &mut rng);
    let trees: Vec<Tree> = canopy.iter().map(|t| Tree { p: t.p, r: t.r, class }).collect();
    let area_ha = domain.area_mm2 * ha_per_mm2;
    let mean_crown_m =
        if trees.is_empty() { 0.0 } else { trees.iter().map(|t| 2.0 * t.r / mm).sum::<f64>() / trees.len() as f64 };
    let summary = ForestSummary {
        osm: format!("{}/{}", f.source.kind, f.source.id),
        species: sp.name.clone(),
        area_ha,
        simulated,
        kept: trees.len(),
        mean_crown_m,
        density_per_ha: if area_ha > 0.0 { trees.len() as f64 / area_ha } else { 0.0 },
        target_per_ha,
        symbolic,
    };
    Ok((trees, summary))
}

/// A forest's seed: the parameters' JSON and its OSM id, hashed.
fn seed(key: &str, f: &Forest) -> u64 {
    let mut h = blake3::Hasher::new();
    h.update(key.as_bytes());
    h.update(f.source.kind.as_bytes());
    h.update(&f.source.id.to_le_bytes());
    let b = h.finalize();
    u64::from_le_bytes(b.as_bytes()[..8].try_into().expect("8 bytes"))
}
