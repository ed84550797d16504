//! The roofs node of Landscaper (paper §6.3.2): every building's wall
//! height and its roof as a height field over its footprint, from the
//! footprints the buildings node reads, so that neither the DEM nor the fit
//! offset reruns the skeletons.
//!
//! Heights come from the tags, the `building=` type's defaults or, for
//! untagged buildings, the footprint, its neighbours and the landuse
//! (`heights.rs`; the table is in `landscaper_model::buildings`). Roofs are
//! made from our own straight skeleton (`landscaper-skeleton`) in
//! `field.rs`. A skeleton that fails, or a roof that does not cover its
//! footprint exactly, falls back to the ridge field, then to flat; both are
//! counted. Roofs whose rise would print under `min_roof_layers` layers
//! are flat.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod draw;
mod field;
mod heights;

use std::collections::BTreeMap;

use landscaper_model::buildings::{BuildingInput, Buildings, Footprint, HeightSource, Roof, RoofShape};
use landscaper_model::ProgressSink;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::field::Tri;
use crate::heights::Heights;

/// The version of what [`roofs`] hands on.
pub const VERSION: u32 = 1;

/// What the roofs node reads of the config.
#[derive(Debug, Clone, Serialize)]
pub struct RoofParams {
    /// The `buildings` section.
    pub buildings: Buildings,
    /// Vertical exaggeration.
    pub exaggeration: f64,
    /// The printer's layer height (mm): roofs rising less than
    /// `min_roof_layers` of them are flat.
    pub layer_height_mm: f64,
}

impl RoofParams {
    /// The roofs' parameters of a config.
    pub fn from_config(cfg: &landscaper_model::Config) -> RoofParams {
        // The lowest wall is design's (it needs the terrain): not part of the roofs' key.
        let buildings = Buildings { min_wall_mm: 0.0, ..cfg.buildings.clone() };
        RoofParams { buildings, exaggeration: cfg.vertical_exaggeration, layer_height_mm: cfg.pack.layer_height_mm }
    }
}

/// Footprints with more vertices than this get the ridge field: the
/// skeleton's split events grow with the square of the vertices.
const MAX_SKELETON_VERTICES: usize = 2000;

/// What went wrong making one roof, before its fallback.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Fallback {
    /// The skeleton failed or its roof did not cover the footprint: the
    /// ridge field instead.
    Ridge,
    /// The ridge field failed too: flat.
    Flat,
}

/// The roofs node's figures.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RoofSummary {
    /// Buildings.
    pub buildings: usize,
    /// Buildings by where their height came from (`height`, `levels`,
    /// `type`, `untagged`).
    pub by_source: BTreeMap<String, usize>,
    /// Buildings by their roof's shape as built.
    pub by_shape: BTreeMap<String, usize>,
    /// Buildings whose `roof:shape` was tagged.
    pub shape_tagged: usize,
    /// Roofs made flat because their rise would print under the minimum.
    pub flat_too_low: usize,
    /// Skeletons that failed (each then a fallback).
    pub skeleton_failures: usize,
    /// The skeletons' errors by kind, with a count each.
    pub failure_kinds: BTreeMap<String, usize>,
    /// Fallbacks to the ridge field.
    pub ridge_fallbacks: usize,
    /// Fallbacks to a flat roof.
    pub flat_fallbacks: usize,
    /// Roof triangles.
    pub triangles: usize,
    /// The walls' mean and highest height (mm, exaggeration applied).
    pub walls_mm: [f64; 2],
}

/// The roofs node's output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Roofs {
    /// Every building, in the footprints' order.
    pub roofs: Vec<Roof>,
    /// Its figures.
    pub summary: RoofSummary,
}

/// One building's roof before its summary.
struct Made {
    roof: Roof,
    heights: Heights,
    failure: Option<String>,
    fallback: Option<Fallback>,
    too_low: bool,
}

/// Every building's walls and roof.
pub fn roofs(input: &BuildingInput, p: &RoofParams, progress: &dyn ProgressSink) -> Roofs {
    let mm = input.mm_per_m;
    progress.phase("roofs", input.footprints.len() as u64);
    let (cover, areas) = heights::coverage(&input.footprints, p.buildings.neighbour_radius_m * mm);
    let made: Vec<Made> = input
        .footprints
        .par_iter()
        .enumerate()
        .map(|(i, f)| {
            let h = heights::heights(f, areas[i] / (mm * mm), cover[i], &p.buildings);
            let m = make(f, h, mm, p);
            progress.inc(1);
            m
        })
        .collect();
    let summary = summarise(&made);
    tracing::info!(buildings = summary.buildings, failures = summary.skeleton_failures, "roofs");
    Roofs { roofs: made.into_iter().map(|m| m.roof).collect(), summary }
}

/// The roof field of `shape` (z a horizontal distance) with the shape as
/// built, the skeleton's error and the fallback taken, if any.
fn field_of(f: &Footprint, shape: RoofShape) -> (Vec<Tri>, RoofShape, Option<String>, Option<Fallback>) {
    let dir = f.tags.get("roof:direction").and_then(|d| heights::parse_direction(d));
    let simple = match shape {
        RoofShape::Flat => return (Vec::new(), shape, None, None),
        RoofShape::Skillion => Some(field::skillion(&f.outline, dir)),
        RoofShape::Pyramidal => field::pyramidal(&f.outline),
        _ => None,
    };
    if let Some(t) = simple.filter(|t| field::covers(t, &f.outline)) {
        return (t, shape, None, None);
    }
    let shape = if shape == RoofShape::Gabled { shape } else { RoofShape::Hipped };
    let vertices = f.outline.exterior().0.len() + f.outline.interiors().iter().map(|h| h.0.len()).sum::<usize>();
    let from_skeleton = if vertices > MAX_SKELETON_VERTICES {
        Err(format!("too many vertices: {vertices} (the skeleton takes up to {MAX_SKELETON_VERTICES})"))
    } else {
        Ok(())
    };
    let from_skeleton = from_skeleton.and_then(|_| field::skeleton(&f.outline)).and_then(|sk| {
        let tris = match shape {
            RoofShape::Gabled => field::gabled(&sk).map_or_else(|| field::ridge(&f.outline), Ok)?,
            _ => field::hipped(&sk),
        };
        if field::covers(&tris, &f.outline) {
            Ok(tris)
        } else {
            Err("its roof does not cover the footprint".into())
        }
    });
    match from_skeleton {
        Ok(t) => (t, shape, None, None),
        Err(e) => match field::ridge(&f.outline) {
            Ok(t) if field::covers(&t, &f.outline) => (t, RoofShape::Gabled, Some(e), Some(Fallback::Ridge)),
            _ => (Vec::new(), RoofShape::Flat, Some(e), Some(Fallback::Flat)),
        },
    }
}

/// Builds one building: its roof field scaled to its rise, and its walls.
fn make(f: &Footprint, h: Heights, mm: f64, p: &RoofParams) -> Made {
    let e = p.exaggeration;
    let (mut tris, mut shape, failure, fallback) = field_of(f, h.shape);
    let t_max = tris.iter().flatten().fold(0.0f64, |m, q| m.max(q[2]));
    let pitch = h.pitch_deg.or_else(|| p.buildings.pitch_deg.get(&shape).copied()).unwrap_or(40.0);
    let mut rise = match h.rise_m {
        Some(r) => r * mm * e,
        None => t_max * pitch.to_radians().tan() * e,
    };
    let walls = match (h.total_m, h.walls_m) {
        (Some(total), _) => {
            let total = total * mm * e;
            rise = rise.min(0.6 * total);
            total - rise
        }
        (None, Some(w)) => w * mm * e,
        (None, None) => 6.0 * mm * e,
    };
    let too_low = !tris.is_empty() && rise < p.buildings.min_roof_layers * p.layer_height_mm;
    let mut walls = walls;
    if too_low || t_max.is_nan() || t_max <= 0.0 {
        tris.clear();
        shape = RoofShape::Flat;
        // A tagged height is the whole building's: a flat roof keeps it.
        walls = h.total_m.map_or(walls, |t| t * mm * e);
    }
    let k = if t_max > 0.0 { rise / t_max } else { 0.0 };
    for q in tris.iter_mut().flatten() {
        q[2] *= k;
    }
    let roof = Roof { source: f.source.clone(), outline: f.outline.clone(), walls_mm: walls, shape, triangles: tris };
    Made { roof, heights: h, failure, fallback, too_low }
}

fn summarise(made: &[Made]) -> RoofSummary {
    let mut s = RoofSummary { buildings: made.len(), ..Default::default() };
    let mut walls_sum = 0.0;
    for m in made {
        let source = match m.heights.source {
            HeightSource::Height => "height",
            HeightSource::Levels => "levels",
            HeightSource::Type => "type",
            HeightSource::Untagged => "untagged",
        };
        *s.by_source.entry(source.into()).or_default() += 1;
        *s.by_shape.entry(m.roof.shape.name().into()).or_default() += 1;
        s.shape_tagged += usize::from(m.heights.shape_tagged);
        s.flat_too_low += usize::from(m.too_low);
        if let Some(e) = &m.failure {
            s.skeleton_failures += 1;
            let kind = e.split(':').next().unwrap_or(e).to_string();
            *s.failure_kinds.entry(kind).or_default() += 1;
        }
        s.ridge_fallbacks += usize::from(m.fallback == Some(Fallback::Ridge));
        s.flat_fallbacks += usize::from(m.fallback == Some(Fallback::Flat));
        s.triangles += m.roof.triangles.len();
        walls_sum += m.roof.walls_mm;
        s.walls_mm[1] = s.walls_mm[1].max(m.roof.walls_mm);
    }
    s.walls_mm[0] = if made.is_empty() { 0.0 } else { walls_sum / made.len() as f64 };
    s
}
