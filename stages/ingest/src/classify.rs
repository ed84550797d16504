//! Classification: OSM objects into the config's feature classes, in model
//! millimetres. Areas and buildings are clipped to the region one by one;
//! the lines of a path class are buffered to their width (never below the
//! class's minimum printable width, paper section 6.1) and unioned into one
//! area per class.

use std::collections::BTreeMap;

use geo::{Area, BooleanOps, Buffer, Orient};
use geo_types::{Coord, LineString, MultiPolygon, Polygon};
use landscaper_model::{Feature, FeatureKind, Frame, ProgressSink, SourceRef, TagRule};
use rayon::prelude::*;

use crate::error::IngestError;
use crate::osm::{self, ObjKind, OsmGeometry, OsmObject, ReadOptions};
use crate::output::ClassSummary;
use crate::params::{ClassSelect, IngestParams};
use crate::proj::Crs;

/// Objects, reader counts, reader issues.
pub(crate) type OsmRead = (Vec<OsmObject>, BTreeMap<String, u64>, BTreeMap<String, u64>);

/// The include and exclude rules of one class.
type Rules = (Vec<TagRule>, Vec<TagRule>);

/// Reads every OSM file of the config with the classes' tag filter.
pub(crate) fn read_osm(p: &IngestParams, progress: &dyn ProgressSink) -> Result<OsmRead, IngestError> {
    let rules: Vec<Rules> =
        p.classes.iter().map(|c| (TagRule::parse_all(&c.tags), TagRule::parse_all(&c.exclude))).collect();
    let wanted = |tags: &[(&str, &str)]| rules.iter().any(|(inc, exc)| selects(inc, exc, tags));
    let b = ring_bbox(&p.region);
    let opts = ReadOptions { bbox: b, wanted: &wanted, points: false };
    progress.phase("reading OSM", p.osm.len() as u64);
    let mut objects: BTreeMap<osm::OsmId, OsmObject> = BTreeMap::new();
    let mut counts = BTreeMap::new();
    let mut issues = BTreeMap::new();
    for f in &p.osm {
        let (objs, stats) = osm::read_osm(f, &opts)?;
        for (k, v) in
            [("nodes", stats.nodes), ("ways", stats.ways), ("relations", stats.relations), ("kept", stats.kept)]
        {
            *counts.entry(k.to_string()).or_insert(0) += v;
        }
        for (k, v) in stats.skipped.iter() {
            *issues.entry(format!("skipped: {k}")).or_insert(0) += v;
        }
        for (k, v) in stats.repaired.iter() {
            *issues.entry(format!("repaired: {k}")).or_insert(0) += v;
        }
        for o in objs {
            objects.entry(o.id).or_insert(o);
        }
        progress.inc(1);
    }
    for (why, n) in issues.iter().filter(|(k, _)| k.starts_with("skipped") && !k.ends_with("outside region")) {
        tracing::warn!("OSM: {n} object(s) {why} (broken or cut by the extract); the rest of the model is unaffected");
    }
    if objects.is_empty() && !p.osm.is_empty() {
        let names: Vec<_> = p.osm.iter().map(|f| f.display().to_string()).collect();
        tracing::warn!(
            "{}: no OSM objects of any feature class in the region; the model will be bare terrain (is this the right extract?)",
            names.join(", ")
        );
    }
    Ok((objects.into_values().collect(), counts, issues))
}

fn selects(inc: &[TagRule], exc: &[TagRule], tags: &[(&str, &str)]) -> bool {
    inc.iter().any(|r| r.matches(tags.iter().copied())) && !exc.iter().any(|r| r.matches(tags.iter().copied()))
}

pub(crate) fn ring_bbox(ring: &[[f64; 2]]) -> [f64; 4] {
    ring.iter().fold([f64::INFINITY, f64::INFINITY, f64::NEG_INFINITY, f64::NEG_INFINITY], |b, p| {
        [b[0].min(p[0]), b[1].min(p[1]), b[2].max(p[0]), b[3].max(p[1])]
    })
}

fn source(o: &OsmObject) -> SourceRef {
    let kind = match o.id.kind {
        ObjKind::Node => "node",
        ObjKind::Way => "way",
        ObjKind::Relation => "relation",
    };
    SourceRef { kind: kind.into(), id: o.id.id }
}

const KEPT_ATTRS: [&str; 6] = ["building", "height", "building:levels", "roof:shape", "min_height", "name"];

/// Sorts objects into classes and turns them into features in model mm.
pub(crate) fn classify(
    p: &IngestParams,
    objects: &[OsmObject],
    crs: Crs,
    frame: &Frame,
    region: &Polygon<f64>,
    progress: &dyn ProgressSink,
) -> (Vec<Feature>, BTreeMap<String, ClassSummary>) {
    let rules: Vec<Rules> =
        p.classes.iter().map(|c| (TagRule::parse_all(&c.tags), TagRule::parse_all(&c.exclude))).collect();
    let region_mp = MultiPolygon(vec![region.clone()]);
    let mut summaries: BTreeMap<String, ClassSummary> =
        p.classes.iter().map(|c| (c.name.clone(), ClassSummary::default())).collect();
    let members = sort_into_classes(p, objects, &rules, &mut summaries, progress);
    let to_model = |c: Coord<f64>| {
        let (x, y) = crs.from_lonlat(c.x, c.y);
        let [x, y] = frame.to_model(x, y);
        Coord { x, y }
    };
    let results: Vec<(Vec<Feature>, ClassSummary)> = p
        .classes
        .par_iter()
        .zip(members.par_iter())
        .enumerate()
        .map(|(ci, (c, objs))| match c.kind {
            FeatureKind::Area | FeatureKind::Building => area_features(ci, c, objs, &to_model, &region_mp),
            FeatureKind::Path => path_features(ci, c, objs, &rules[ci].0, &to_model, frame, &region_mp),
        })
        .collect();
    let mut features = Vec::new();
    for ((out, mut s), c) in results.into_iter().zip(&p.classes) {
        features.extend(out);
        let pre = summaries.remove(&c.name).unwrap_or_default();
        for (k, v) in pre.skipped {
            *s.skipped.entry(k).or_insert(0) += v;
        }
        summaries.insert(c.name.clone(), s);
    }
    (features, summaries)
}

/// Why an underground or covered object is not in its class.
pub const UNDERGROUND: &str = "underground or covered (tunnel, culvert, covered=yes)";

/// The objects of each class, in OSM id order: each object goes to the
/// first class that selects it (and to later `shared` ones); an object of
/// the wrong geometry for a class, or underground where the class leaves
/// those out, is counted in its summary as skipped.
fn sort_into_classes<'o>(
    p: &IngestParams,
    objects: &'o [OsmObject],
    rules: &[Rules],
    summaries: &mut BTreeMap<String, ClassSummary>,
    progress: &dyn ProgressSink,
) -> Vec<Vec<&'o OsmObject>> {
    let mut members: Vec<Vec<&OsmObject>> = vec![Vec::new(); p.classes.len()];
    for o in objects {
        let tags: Vec<(&str, &str)> = o.tags.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
        let mut taken = false;
        for (ci, c) in p.classes.iter().enumerate() {
            if (taken && !c.shared) || !selects(&rules[ci].0, &rules[ci].1, &tags) {
                continue;
            }
            let fits = matches!(
                (&o.geometry, c.kind),
                (OsmGeometry::Area(_), FeatureKind::Area | FeatureKind::Building)
                    | (OsmGeometry::Line(_), FeatureKind::Path)
            );
            if fits && !c.underground && landscaper_model::is_underground(tags.iter().copied()) {
                *summaries.get_mut(&c.name).unwrap().skipped.entry(UNDERGROUND.into()).or_insert(0) += 1;
                taken = true;
            } else if fits {
                members[ci].push(o);
                taken = true;
            } else {
                let why = match c.kind {
                    FeatureKind::Path => "not a line",
                    _ => "not an area",
                };
                *summaries.get_mut(&c.name).unwrap().skipped.entry(why.into()).or_insert(0) += 1;
            }
        }
        progress.inc(1);
    }
    members
}

/// One feature per area object of class `ci`, clipped to the region and
/// made printable; too small or outside, it is counted as skipped.
fn area_features(
    ci: usize,
    c: &ClassSelect,
    objs: &[&OsmObject],
    to_model: &(impl Fn(Coord<f64>) -> Coord<f64> + Sync),
    region_mp: &MultiPolygon<f64>,
) -> (Vec<Feature>, ClassSummary) {
    let mut s = ClassSummary::default();
    let mut out = Vec::new();
    for o in objs {
        let OsmGeometry::Area(mp) = &o.geometry else {
            continue;
        };
        let mp = map_mp(mp, to_model);
        let clipped = mp.intersection(region_mp).orient(geo::orient::Direction::Default);
        let a = clipped.unsigned_area();
        if clipped.0.is_empty() {
            *s.skipped.entry("outside the region".into()).or_insert(0) += 1;
            continue;
        }
        if a < c.min_area_mm2 {
            *s.skipped.entry("smaller than min_area_mm2".into()).or_insert(0) += 1;
            continue;
        }
        let clipped = printable_width(clipped, c, region_mp, &mut s);
        let a = clipped.unsigned_area();
        let attrs = KEPT_ATTRS
            .iter()
            .filter(|_| c.kind == FeatureKind::Building)
            .filter_map(|k| o.tag(k).map(|v| (k.to_string(), v.to_string())))
            .collect();
        s.areas += 1;
        s.sources += 1;
        s.area_mm2 += a;
        out.push(Feature { class: ci as u16, area: clipped, sources: vec![source(o)], attrs });
    }
    (out, s)
}

/// The lines of path class `ci` (selected by `include`) buffered to their
/// width, unioned and clipped to the region: at most one feature.
fn path_features(
    ci: usize,
    c: &ClassSelect,
    objs: &[&OsmObject],
    include: &[TagRule],
    to_model: &(impl Fn(Coord<f64>) -> Coord<f64> + Sync),
    frame: &Frame,
    region_mp: &MultiPolygon<f64>,
) -> (Vec<Feature>, ClassSummary) {
    let mut s = ClassSummary::default();
    let mut out = Vec::new();
    let key = include.first().map(|r| r.key.clone()).unwrap_or_default();
    let mut pieces = Vec::new();
    let mut sources = Vec::new();
    for o in objs {
        let OsmGeometry::Line(ls) = &o.geometry else {
            continue;
        };
        let ls = LineString::new(ls.coords().map(|c| to_model(*c)).collect());
        let w = crate::widths::outline_mm(o, &key, c, frame);
        let style = geo::algorithm::buffer::BufferStyle::new(w / 2.0)
            .line_join(geo::algorithm::buffer::LineJoin::Round(ARC_STEP_RAD))
            .line_cap(geo::algorithm::buffer::LineCap::Round(ARC_STEP_RAD));
        let b = ls.buffer_with_style(style);
        if b.0.is_empty() {
            *s.skipped.entry("degenerate line".into()).or_insert(0) += 1;
            continue;
        }
        pieces.extend(b.0);
        sources.push(source(o));
    }
    if !pieces.is_empty() {
        let union = geo::unary_union(pieces.iter());
        let clipped = union.intersection(region_mp).orient(geo::orient::Direction::Default);
        let a = clipped.unsigned_area();
        if !clipped.0.is_empty() && a > 0.0 {
            s.areas = clipped.0.len() as u64;
            s.sources = sources.len() as u64;
            s.area_mm2 = a;
            out.push(Feature { class: ci as u16, area: clipped, sources, attrs: BTreeMap::new() });
        } else {
            *s.skipped.entry("outside the region".into()).or_insert(0) += sources.len() as u64;
        }
    }
    (out, s)
}

/// `area` (a feature of class `c`, clipped to the region) made at least the
/// class's minimum outline wide: a narrow building grown as a whole
/// ([`widen`]), then the thin parts of any area widened
/// ([`landscaper_model::width::widen_thin`]), clipped to the region again.
fn printable_width(
    area: MultiPolygon<f64>,
    c: &ClassSelect,
    region: &MultiPolygon<f64>,
    s: &mut ClassSummary,
) -> MultiPolygon<f64> {
    let building = (c.kind == FeatureKind::Building).then(|| widen(&area, c.min_outline_mm)).flatten();
    s.widened += building.is_some() as u64;
    let grew = building.is_some();
    let area = building.unwrap_or(area);
    let (area, thin) = landscaper_model::width::widen_thin(&area, c.min_outline_mm - c.clearance_mm, c.clearance_mm);
    s.thin_parts += thin.parts as u64;
    s.thin_mm2 += thin.area_mm2;
    if grew || thin.parts > 0 {
        area.intersection(region).orient(geo::orient::Direction::Default)
    } else {
        area
    }
}

/// The angle (radians) each segment of a path's round joins and caps spans.
const ARC_STEP_RAD: f64 = 0.2;

/// A building narrower than `min_mm` (the side of its minimum-area
/// rectangle), grown with mitred corners by half the difference and a
/// micrometre, so it is at least `min_mm` wide; `None` if it is wide enough.
fn widen(mp: &MultiPolygon<f64>, min_mm: f64) -> Option<MultiPolygon<f64>> {
    use geo::MinimumRotatedRect;
    let rect = mp.minimum_rotated_rect()?;
    let sides: Vec<f64> = rect.exterior().lines().map(|l| (l.end.x - l.start.x).hypot(l.end.y - l.start.y)).collect();
    let narrow = sides.iter().copied().fold(f64::INFINITY, f64::min);
    if narrow.is_nan() || narrow >= min_mm {
        return None;
    }
    let d = (min_mm - narrow) / 2.0 + 1e-3;
    let style = geo::algorithm::buffer::BufferStyle::new(d).line_join(geo::algorithm::buffer::LineJoin::Miter(2.0));
    let grown = mp.buffer_with_style(style);
    (!grown.0.is_empty()).then_some(grown)
}

fn map_mp(mp: &MultiPolygon<f64>, f: &impl Fn(Coord<f64>) -> Coord<f64>) -> MultiPolygon<f64> {
    let ring = |ls: &LineString<f64>| LineString::new(ls.coords().map(|c| f(*c)).collect());
    MultiPolygon(
        mp.0.iter().map(|p| Polygon::new(ring(p.exterior()), p.interiors().iter().map(ring).collect())).collect(),
    )
}
