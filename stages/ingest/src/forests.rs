//! What the vegetation stage reads (paper §6.2): the forest areas and what
//! their trees keep clear of, read from the OSM files on their own so that
//! nothing of it depends on the fit offset or the DEM. Paths are their
//! centrelines and real widths; areas as mapped.

use geo::{BooleanOps, Orient};
use geo_types::{MultiPolygon, Polygon};
use landscaper_model::vegetation::{ClearLine, Forest, ForestInput};
use landscaper_model::{Config, FeatureKind, ProgressSink, TagRule};
use serde::Serialize;

use crate::apart::OsmFrame;
use crate::classify::{map_mp, read_osm, source};
use crate::error::IngestError;
use crate::osm::OsmGeometry;
use crate::params::IngestParams;

/// The version of what [`forests`] hands on.
pub const FORESTS_VERSION: u32 = 1;

/// What [`forests`] reads: the OSM part of ingest's parameters, without
/// the DEM, the clearances or the minimum widths.
#[derive(Debug, Clone, Serialize)]
pub struct ForestParams {
    /// Ingest's parameters for the classes below only, neutralised.
    pub ingest: IngestParams,
    /// Which of `ingest.classes` get trees.
    pub forest: Vec<usize>,
}

impl ForestParams {
    /// The forests' parameters of a config: its tree classes and the classes
    /// above them in the priorities, which the trees keep clear of.
    pub fn from_config(cfg: &Config) -> ForestParams {
        let all: Vec<&str> = cfg.features.iter().map(|c| c.name.as_str()).collect();
        let trees = cfg.vegetation.tree_classes(&all);
        let priorities = cfg.effective_priorities();
        let last_tree = priorities.iter().rposition(|n| trees.contains(n)).unwrap_or(0);
        let clear: Vec<&String> = priorities[..last_tree].iter().filter(|n| !trees.contains(n)).collect();
        let mut ingest = IngestParams::from_config(cfg);
        ingest.classes.retain(|c| trees.contains(&c.name) || clear.contains(&&c.name));
        ingest.osm_only();
        let forest: Vec<usize> =
            ingest.classes.iter().enumerate().filter(|(_, c)| trees.contains(&c.name)).map(|(i, _)| i).collect();
        if forest.is_empty() {
            ingest.classes.clear();
            ingest.osm.clear();
        }
        ForestParams { ingest, forest }
    }

    /// The files whose contents it reads: the OSM files.
    pub fn files(&self) -> Vec<std::path::PathBuf> {
        self.ingest.osm.clone()
    }
}

/// The forests of the region and what their trees keep clear of, in model mm.
pub fn forests(fp: &ForestParams, progress: &dyn ProgressSink) -> Result<ForestInput, IngestError> {
    let p = &fp.ingest;
    let of = OsmFrame::new(p)?;
    let mut input = ForestInput {
        mm_per_m: of.mm_per_m(),
        forests: Vec::new(),
        clear_lines: Vec::new(),
        clear_areas: MultiPolygon(vec![]),
    };
    if fp.forest.is_empty() {
        return Ok(input);
    }
    let objects = read_osm(p, progress)?.0;
    let members = crate::apart::sorted(p, &objects, "sorting forests", progress);
    let to_model = |c| of.to_model(c);
    let region = &of.region;
    let mut clear_areas: Vec<Polygon<f64>> = Vec::new();
    for (ci, (c, objs)) in p.classes.iter().zip(&members).enumerate() {
        let key = TagRule::parse_all(&c.tags).first().map(|r| r.key.clone()).unwrap_or_default();
        for o in objs {
            match (&o.geometry, c.kind) {
                (OsmGeometry::Area(mp), _) if fp.forest.contains(&ci) => {
                    let area = map_mp(mp, &to_model).intersection(region).orient(geo::orient::Direction::Default);
                    if !area.0.is_empty() {
                        let leaf_type = o.tag("leaf_type").map(str::to_string);
                        input.forests.push(Forest { class: c.name.clone(), source: source(o), area, leaf_type });
                    }
                }
                (OsmGeometry::Line(ls), FeatureKind::Path) => {
                    let half_width_mm = crate::widths::outline_mm(o, &key, c, of.frame()) / 2.0;
                    let points = ls.coords().map(|c| to_model(*c)).map(|c| [c.x, c.y]).collect();
                    input.clear_lines.push(ClearLine { points, half_width_mm });
                }
                (OsmGeometry::Area(mp), _) => clear_areas.extend(map_mp(mp, &to_model).0),
                _ => {}
            }
        }
    }
    input.forests.sort_by_key(|f| (f.source.kind.clone(), f.source.id));
    input.forests = without_overlaps(std::mem::take(&mut input.forests));
    input.clear_areas = MultiPolygon(clear_areas);
    Ok(input)
}

/// Each forest less the forests before it, so that two mapped over the same
/// ground (a wood drawn twice, a relation and one of its ways) grow one
/// stand there, not two on top of each other.
fn without_overlaps(forests: Vec<Forest>) -> Vec<Forest> {
    use geo::BoundingRect;
    let boxes: Vec<Option<geo_types::Rect<f64>>> = forests.iter().map(|f| f.area.bounding_rect()).collect();
    let overlap = |a: &Option<geo_types::Rect<f64>>, b: &Option<geo_types::Rect<f64>>| match (a, b) {
        (Some(a), Some(b)) => {
            a.min().x < b.max().x && b.min().x < a.max().x && a.min().y < b.max().y && b.min().y < a.max().y
        }
        _ => false,
    };
    let mut out = Vec::with_capacity(forests.len());
    for (i, f) in forests.iter().enumerate() {
        let mut area = f.area.clone();
        for (j, g) in forests[..i].iter().enumerate() {
            if overlap(&boxes[i], &boxes[j]) {
                area = area.difference(&g.area);
            }
        }
        if !area.0.is_empty() {
            out.push(Forest { area: area.orient(geo::orient::Direction::Default), ..f.clone() });
        }
    }
    out
}
