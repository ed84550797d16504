//! What the roofs node reads (paper §6.3.2): every building's footprint with
//! the tags its height and roof come from, and the landuse it stands in,
//! read from the OSM files on their own so that neither the DEM nor the fit
//! offset reaches the roofs.

use geo::{BooleanOps, BoundingRect, Centroid, Intersects, Orient};
use geo_types::Polygon;
use landscaper_model::buildings::{BuildingInput, Footprint};
use landscaper_model::{Config, FeatureKind, ProgressSink};
use serde::Serialize;

use crate::apart::OsmFrame;
use crate::classify::{map_mp, read_osm, source};
use crate::error::IngestError;
use crate::osm::OsmGeometry;
use crate::params::{ClassSelect, IngestParams};

/// The version of what [`buildings`] hands on.
pub const BUILDINGS_VERSION: u32 = 1;

/// The tags a building's height and roof come from.
const HEIGHT_TAGS: [&str; 9] = [
    "building",
    "height",
    "building:levels",
    "min_height",
    "roof:shape",
    "roof:height",
    "roof:levels",
    "roof:angle",
    "roof:direction",
];

/// The landuse kinds whose buildings are halls and shops.
const LANDUSE_CLASS: &str = "landuse (buildings)";
const LANDUSE_TAGS: &str = "landuse=industrial|commercial|retail";

/// What [`buildings`] reads: the OSM part of ingest's parameters for the
/// building classes, plus the landuse areas that matter to their heights.
#[derive(Debug, Clone, Serialize)]
pub struct BuildingParams {
    /// Ingest's parameters for the classes below only, neutralised.
    pub ingest: IngestParams,
    /// Which of `ingest.classes` are buildings (the rest is the landuse).
    pub buildings: Vec<usize>,
}

impl BuildingParams {
    /// The buildings' parameters of a config.
    pub fn from_config(cfg: &Config) -> BuildingParams {
        let all: Vec<(&str, bool)> =
            cfg.features.iter().map(|c| (c.name.as_str(), c.kind == FeatureKind::Building)).collect();
        let names = cfg.buildings.building_classes(&all);
        let mut ingest = IngestParams::from_config(cfg);
        ingest.classes.retain(|c| names.contains(&c.name));
        ingest.osm_only();
        let buildings: Vec<usize> = (0..ingest.classes.len()).collect();
        if let Some(first) = ingest.classes.first() {
            let landuse = ClassSelect {
                name: LANDUSE_CLASS.into(),
                tags: vec![LANDUSE_TAGS.into()],
                exclude: Vec::new(),
                kind: FeatureKind::Area,
                shared: true,
                ..first.clone()
            };
            ingest.classes.push(landuse);
        } else {
            ingest.osm.clear();
        }
        BuildingParams { ingest, buildings }
    }

    /// The files whose contents it reads: the OSM files.
    pub fn files(&self) -> Vec<std::path::PathBuf> {
        self.ingest.osm.clone()
    }
}

/// The region's building footprints in model mm.
pub fn buildings(bp: &BuildingParams, progress: &dyn ProgressSink) -> Result<BuildingInput, IngestError> {
    let p = &bp.ingest;
    let of = OsmFrame::new(p)?;
    let mut input = BuildingInput { mm_per_m: of.mm_per_m(), footprints: Vec::new() };
    if bp.buildings.is_empty() {
        return Ok(input);
    }
    let objects = read_osm(p, progress)?.0;
    let members = crate::apart::sorted(p, &objects, "sorting buildings", progress);
    let to_model = |c| of.to_model(c);
    let mut landuse: Vec<(Polygon<f64>, String)> = Vec::new();
    for (ci, objs) in members.iter().enumerate() {
        for o in objs {
            let OsmGeometry::Area(mp) = &o.geometry else { continue };
            let area = map_mp(mp, &to_model);
            if !bp.buildings.contains(&ci) {
                let kind = o.tag("landuse").unwrap_or_default().to_string();
                landuse.extend(area.0.into_iter().map(|p| (p, kind.clone())));
                continue;
            }
            let tags: std::collections::BTreeMap<_, _> =
                HEIGHT_TAGS.iter().filter_map(|k| o.tag(k).map(|v| (k.to_string(), v.to_string()))).collect();
            for outline in area.intersection(&of.region).orient(geo::orient::Direction::Default).0 {
                input.footprints.push(Footprint { source: source(o), outline, tags: tags.clone(), landuse: None });
            }
        }
    }
    input.footprints.sort_by(|a, b| (&a.source.kind, a.source.id).cmp(&(&b.source.kind, b.source.id)));
    input.footprints.dedup_by(|a, b| a.source == b.source && a.outline == b.outline);
    let index = Landuse::new(landuse);
    for f in &mut input.footprints {
        f.landuse = index.at(&f.outline);
    }
    Ok(input)
}

/// The landuse areas, indexed by their boxes.
struct Landuse {
    areas: Vec<(Polygon<f64>, String)>,
    grid: Option<landscaper_geom::BoxGrid>,
}

impl Landuse {
    fn new(areas: Vec<(Polygon<f64>, String)>) -> Landuse {
        let boxes: Vec<[[f64; 2]; 2]> = areas
            .iter()
            .map(|(p, _)| p.bounding_rect().map_or([[0.0; 2]; 2], |r| [[r.min().x, r.min().y], [r.max().x, r.max().y]]))
            .collect();
        let grid = (!areas.is_empty()).then(|| {
            let (lo, hi) = landscaper_geom::bounds(boxes.iter().flat_map(|b| [b[0], b[1]]));
            let cell = ((hi[0] - lo[0]).max(hi[1] - lo[1]) / 256.0).max(1e-3);
            let size = [((hi[0] - lo[0]) / cell) as usize + 1, ((hi[1] - lo[1]) / cell) as usize + 1];
            landscaper_geom::BoxGrid::new(lo, cell, size, areas.len(), |i| boxes[i])
        });
        Landuse { areas, grid }
    }

    /// The kind of the first area (in reading order) that holds the
    /// footprint's centroid.
    fn at(&self, outline: &Polygon<f64>) -> Option<String> {
        let (c, grid) = (outline.centroid()?, self.grid.as_ref()?);
        let mut hits: Vec<u32> = Vec::new();
        grid.cells([[c.x(), c.y()], [c.x(), c.y()]], |cell| hits.extend_from_slice(grid.items(cell)));
        hits.sort_unstable();
        hits.into_iter().map(|i| &self.areas[i as usize]).find(|(p, _)| p.intersects(&c)).map(|(_, k)| k.clone())
    }
}
