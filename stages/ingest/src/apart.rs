//! What the nodes that read the OSM files apart from ingest (forests,
//! buildings) share: the model frame without a DEM, and the objects read
//! sorted into their classes.

use geo_types::{Coord, MultiPolygon};
use landscaper_model::{Frame, ProgressSink, TagRule};

use crate::classify::{sort_into_classes, Rules};
use crate::error::IngestError;
use crate::osm::OsmObject;
use crate::params::IngestParams;
use crate::proj::Crs;

/// The model frame of a region without its DEM: the datum at 0, no
/// exaggeration, no base.
pub(crate) struct OsmFrame {
    crs: Crs,
    frame: Frame,
    /// The region in model mm.
    pub region: MultiPolygon<f64>,
}

impl OsmFrame {
    /// The frame of `p`'s region and scale.
    pub fn new(p: &IngestParams) -> Result<OsmFrame, IngestError> {
        let (crs, region_map, rb, scale) = crate::stage::region_and_scale(p)?;
        let frame = Frame {
            epsg: crs.epsg(),
            origin: [rb.min().x, rb.min().y],
            scale,
            exaggeration: 1.0,
            datum_m: 0.0,
            base_mm: 0.0,
        };
        let region = MultiPolygon(vec![crate::stage::to_model_polygon(&region_map, &frame)]);
        Ok(OsmFrame { crs, frame, region })
    }

    /// Model mm per real metre.
    pub fn mm_per_m(&self) -> f64 {
        1000.0 / self.frame.scale
    }

    /// The frame itself.
    pub fn frame(&self) -> &Frame {
        &self.frame
    }

    /// A lon/lat coordinate in model mm.
    pub fn to_model(&self, c: Coord<f64>) -> Coord<f64> {
        let (x, y) = self.crs.from_lonlat(c.x, c.y);
        let [x, y] = self.frame.to_model(x, y);
        Coord { x, y }
    }
}

/// `objects` sorted into `p`'s classes (`what`: the progress phase's name).
pub(crate) fn sorted<'o>(
    p: &IngestParams,
    objects: &'o [OsmObject],
    what: &str,
    progress: &dyn ProgressSink,
) -> Vec<Vec<&'o OsmObject>> {
    progress.phase(what, objects.len() as u64);
    let rules: Vec<Rules> =
        p.classes.iter().map(|c| (TagRule::parse_all(&c.tags), TagRule::parse_all(&c.exclude))).collect();
    let mut summaries = p.classes.iter().map(|c| (c.name.clone(), Default::default())).collect();
    sort_into_classes(p, objects, &rules, &mut summaries, progress)
}
