//! Classification: OSM objects into the config's feature classes, in model
//! millimetres. Areas and buildings are clipped to the region one by one;
//! the lines of a path class are buffered to their width (never below the
//! class's minimum printable width, paper section 6.1) and unioned into one
//! area per class.

use std::collections::BTreeMap;

use geo::{Area, BooleanOps, Buffer, Orient};
use geo_types::{Coord, LineString, MultiLineString, MultiPolygon, Polygon};
use landscaper_model::{Feature, FeatureKind, Frame, ProgressSink, SourceRef, TagRule};
use rayon::prelude::*;

use crate::bridges::{self, Deck};
use crate::error::IngestError;
use crate::osm::{self, ObjKind, OsmGeometry, OsmObject, ReadOptions};
use crate::output::ClassSummary;
use crate::params::{ClassSelect, IngestParams};
use crate::proj::Crs;

/// Objects, reader counts, reader issues.
pub(crate) type OsmRead = (Vec<OsmObject>, BTreeMap<String, u64>, BTreeMap<String, u64>);

/// The include and exclude rules of one class.
pub(crate) type Rules = (Vec<TagRule>, Vec<TagRule>);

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

pub(crate) fn source(o: &OsmObject) -> SourceRef {
    let kind = match o.id.kind {
        ObjKind::Node => "node",
        ObjKind::Way => "way",
        ObjKind::Relation => "relation",
    };
    SourceRef { kind: kind.into(), id: o.id.id }
}

const KEPT_ATTRS: [&str; 6] = ["building", "height", "building:levels", "roof:shape", "min_height", "name"];
/// What a flat class keeps: its level and whether it flows.
const WATER_ATTRS: [&str; 4] = ["ele", "water", "waterway", "name"];

/// The tags of `o` among `keys`.
fn kept_tags(o: &OsmObject, keys: &[&str]) -> BTreeMap<String, String> {
    keys.iter().filter_map(|k| o.tag(k).map(|v| (k.to_string(), v.to_string()))).collect()
}

/// What classification hands on.
pub(crate) struct Classified {
    /// The features, by class.
    pub features: Vec<Feature>,
    /// Per class.
    pub summaries: BTreeMap<String, ClassSummary>,
    /// The coastline inside the region (model mm), if a class draws the sea.
    pub coast: Vec<LineString<f64>>,
    /// Coastline chains that end inside the region, left out.
    pub open_coast: u64,
}

/// What turning objects into features needs besides the objects.
struct Ctx<'a> {
    crs: Crs,
    frame: &'a Frame,
    region: &'a Polygon<f64>,
    region_mp: MultiPolygon<f64>,
    /// Whether a region no coastline touches is sea.
    all_sea: bool,
    /// The bridge decks of every path class.
    decks: Vec<Deck>,
    /// The rivers mapped as areas (flowing water of a flat class): the
    /// centrelines of `waterway` classes are left out inside them.
    rivers: MultiPolygon<f64>,
}

impl Ctx<'_> {
    /// A lon/lat point in model mm.
    fn to_model(&self, c: Coord<f64>) -> Coord<f64> {
        let (x, y) = self.crs.from_lonlat(c.x, c.y);
        let [x, y] = self.frame.to_model(x, y);
        Coord { x, y }
    }

    /// Path object `o` of class `c` (whose first key is `key`) buffered to
    /// its outline width and `grow` (mm) more a side, in model mm; `None` if
    /// it is no line.
    fn buffer(&self, o: &OsmObject, key: &str, c: &ClassSelect, grow: f64) -> Option<MultiPolygon<f64>> {
        let OsmGeometry::Line(ls) = &o.geometry else {
            return None;
        };
        let ls = LineString::new(ls.coords().map(|c| self.to_model(*c)).collect());
        // A river's centreline is drawn by its area where that is mapped.
        let lines = if key == "waterway" && !self.rivers.0.is_empty() {
            self.rivers.clip(&MultiLineString(vec![ls]), true)
        } else {
            MultiLineString(vec![ls])
        };
        if lines.0.is_empty() {
            return Some(MultiPolygon(vec![]));
        }
        let w = crate::widths::outline_mm(o, key, c, self.frame);
        let style = geo::algorithm::buffer::BufferStyle::new(w / 2.0 + grow)
            .line_join(geo::algorithm::buffer::LineJoin::Round(ARC_STEP_RAD))
            .line_cap(geo::algorithm::buffer::LineCap::Round(ARC_STEP_RAD));
        let b = lines.buffer_with_style(style);
        (!b.0.is_empty()).then_some(b)
    }
}

/// The flowing water mapped as areas in the flat classes (riverbanks,
/// `water=river`), in model mm, unioned.
fn rivers(p: &IngestParams, members: &[Vec<&OsmObject>], ctx: &Ctx) -> MultiPolygon<f64> {
    let mut polys = Vec::new();
    for objs in p.classes.iter().zip(members).filter(|(c, _)| c.flat).map(|(_, objs)| objs) {
        for o in objs {
            if let (OsmGeometry::Area(mp), true) = (&o.geometry, crate::water::flowing(&kept_tags(o, &WATER_ATTRS))) {
                polys.extend(map_mp(mp, &|q| ctx.to_model(q)).0);
            }
        }
    }
    geo::unary_union(polys.iter())
}

/// How much wider than its way a deck reaches for its class's network, so
/// that the deck cut out of what lies under it follows the network's own
/// outline along its sides (mm).
const DECK_REACH_MM: f64 = 0.05;

/// The bridge decks of the path classes' members: each bridge's outline,
/// a little wider, within its class's closed network.
fn decks(
    p: &IngestParams,
    members: &[Vec<&OsmObject>],
    rules: &[Rules],
    networks: &[Option<Network>],
    ctx: &Ctx,
) -> Vec<Deck> {
    let mut out = Vec::new();
    for (ci, (c, objs)) in p.classes.iter().zip(members).enumerate() {
        let Some(net) = &networks[ci] else { continue };
        let ways: Vec<&&OsmObject> = objs.iter().filter(|o| bridges::is_bridge(o)).collect();
        if ways.is_empty() {
            continue;
        }
        let all = geo::unary_union(net.by_layer.values().flat_map(|m| m.0.iter()));
        let key = rules[ci].0.first().map(|r| r.key.clone()).unwrap_or_default();
        for o in ways {
            let deck = ctx.buffer(o, &key, c, DECK_REACH_MM).map(|b| b.intersection(&all));
            out.extend(deck.and_then(|b| Deck::new(ci, o, b)));
        }
    }
    out
}

/// Sorts objects into classes and turns them into features in model mm;
/// `all_sea` says whether a region no coastline touches is sea.
pub(crate) fn classify(
    p: &IngestParams,
    objects: &[OsmObject],
    (crs, frame): (Crs, &Frame),
    region: &Polygon<f64>,
    all_sea: bool,
    progress: &dyn ProgressSink,
) -> Classified {
    let rules: Vec<Rules> =
        p.classes.iter().map(|c| (TagRule::parse_all(&c.tags), TagRule::parse_all(&c.exclude))).collect();
    let mut summaries: BTreeMap<String, ClassSummary> =
        p.classes.iter().map(|c| (c.name.clone(), ClassSummary::default())).collect();
    let members = sort_into_classes(p, objects, &rules, &mut summaries, progress);
    let region_mp = MultiPolygon(vec![region.clone()]);
    let mut ctx = Ctx { crs, frame, region, region_mp, all_sea, decks: Vec::new(), rivers: MultiPolygon(vec![]) };
    ctx.rivers = rivers(p, &members, &ctx);
    let mut networks: Vec<Option<Network>> = (p.classes.par_iter().zip(members.par_iter()).enumerate())
        .map(|(ci, (c, objs))| (c.kind == FeatureKind::Path).then(|| network(c, objs, &rules[ci].0, &ctx)))
        .collect();
    ctx.decks = decks(p, &members, &rules, &networks, &ctx);
    let mut coast = Vec::new();
    let mut open_coast = 0;
    let results: Vec<(Vec<Feature>, ClassSummary)> = (p.classes.par_iter().zip(members.par_iter()))
        .zip(networks.par_iter_mut())
        .enumerate()
        .map(|(ci, ((c, objs), net))| match c.kind {
            FeatureKind::Area if c.coastline => {
                let (f, s, sea) = sea_features(ci, c, objs, &ctx);
                (f, s, Some(sea))
            }
            FeatureKind::Area | FeatureKind::Building => {
                let (f, s) = area_features(ci, c, objs, &ctx);
                (f, s, None)
            }
            FeatureKind::Path => {
                let (f, s) = path_features(ci, net.take().expect("a path class has a network"), &ctx);
                (f, s, None)
            }
        })
        .collect::<Vec<_>>()
        .into_iter()
        .map(|(f, s, sea)| {
            if let Some(sea) = sea {
                coast.extend(sea.coast);
                open_coast += sea.open_chains;
            }
            (f, s)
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
    Classified { features, summaries, coast, open_coast }
}

/// Why a river's centreline is not in its class.
pub const IN_RIVER_AREA: &str = "inside its river's area (which draws it)";

/// Why an underground or covered object is not in its class.
pub const UNDERGROUND: &str = "underground or covered (tunnel, culvert, covered=yes)";

/// The objects of each class, in OSM id order: each object goes to the
/// first class that selects it (and to later `shared` ones); an object of
/// the wrong geometry for a class, or underground where the class leaves
/// those out, is counted in its summary as skipped.
pub(crate) fn sort_into_classes<'o>(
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
            ) || (c.coastline && matches!(o.geometry, OsmGeometry::Line(_)));
            if fits && !c.underground && landscaper_model::is_underground(tags.iter().copied()) {
                *summaries.get_mut(&c.name).unwrap().skipped.entry(UNDERGROUND.into()).or_insert(0) += 1;
                taken = true;
            } else if fits {
                members[ci].push(o);
                taken = true;
            } else {
                let why = match c.kind {
                    FeatureKind::Path => "not a line",
                    _ if c.coastline => "not a line (a coastline is a way)",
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
fn area_features(ci: usize, c: &ClassSelect, objs: &[&OsmObject], ctx: &Ctx) -> (Vec<Feature>, ClassSummary) {
    let region_mp = &ctx.region_mp;
    let mut s = ClassSummary::default();
    let mut out = Vec::new();
    for o in objs {
        let OsmGeometry::Area(mp) = &o.geometry else {
            continue;
        };
        let mp = map_mp(mp, &|c| ctx.to_model(c));
        let mut clipped = mp.intersection(region_mp).orient(geo::orient::Direction::Default);
        if c.kind != FeatureKind::Building {
            if let Some(cut) = bridges::under_decks(&clipped, ci, bridges::layer(o), &ctx.decks) {
                clipped = cut.orient(geo::orient::Direction::Default);
                s.under_decks += 1;
            }
        }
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
        let kept: &[&str] = match c.kind {
            FeatureKind::Building => &KEPT_ATTRS,
            _ if c.flat => &WATER_ATTRS,
            _ => &[],
        };
        let attrs = kept_tags(o, kept);
        s.areas += 1;
        s.sources += 1;
        s.area_mm2 += a;
        out.push(Feature { class: ci as u16, area: clipped, sources: vec![source(o)], attrs });
    }
    (out, s)
}

/// The sea bounded by the coastline ways of class `ci`: at most one feature.
fn sea_features(
    ci: usize,
    c: &ClassSelect,
    objs: &[&OsmObject],
    ctx: &Ctx,
) -> (Vec<Feature>, ClassSummary, crate::sea::Sea) {
    let ways: Vec<LineString<f64>> = objs
        .iter()
        .filter_map(|o| match &o.geometry {
            OsmGeometry::Line(l) => Some(l.clone()),
            _ => None,
        })
        .collect();
    let chains: Vec<LineString<f64>> = crate::sea::chains(ways)
        .into_iter()
        .map(|l| LineString::new(l.coords().map(|c| ctx.to_model(*c)).collect()))
        .collect();
    let sea = crate::sea::sea(&chains, ctx.region, ctx.all_sea);
    let mut s = ClassSummary::default();
    let mut out = Vec::new();
    if !sea.area.0.is_empty() {
        let mut area = sea.area.clone();
        if let Some(cut) = bridges::under_decks(&area, ci, 0, &ctx.decks) {
            area = cut.orient(geo::orient::Direction::Default);
            s.under_decks += 1;
        }
        let area = printable_width(area, c, &ctx.region_mp, &mut s);
        s.areas = area.0.len() as u64;
        s.sources = objs.len() as u64;
        s.area_mm2 = area.unsigned_area();
        out.push(Feature {
            class: ci as u16,
            area,
            sources: objs.iter().map(|o| source(o)).collect(),
            attrs: BTreeMap::new(),
        });
    }
    (out, s, sea)
}

/// The lines of a path class, buffered to their widths, unioned per layer
/// and closed (gaps and islands narrower than the class's minimum outline
/// go, so dual carriageways merge).
struct Network {
    by_layer: BTreeMap<i32, MultiPolygon<f64>>,
    sources: Vec<SourceRef>,
    summary: ClassSummary,
}

/// The network of path class `c` (selected by `include`).
fn network(c: &ClassSelect, objs: &[&OsmObject], include: &[TagRule], ctx: &Ctx) -> Network {
    let mut summary = ClassSummary::default();
    let key = include.first().map(|r| r.key.clone()).unwrap_or_default();
    let mut pieces: BTreeMap<i32, Vec<Polygon<f64>>> = BTreeMap::new();
    let mut sources = Vec::new();
    for o in objs {
        let Some(b) = ctx.buffer(o, &key, c, 0.0) else {
            *summary.skipped.entry("degenerate line".into()).or_insert(0) += 1;
            continue;
        };
        if b.0.is_empty() {
            *summary.skipped.entry(IN_RIVER_AREA.into()).or_insert(0) += 1;
            continue;
        }
        pieces.entry(bridges::layer(o)).or_default().extend(b.0);
        sources.push(source(o));
    }
    let by_layer: BTreeMap<i32, MultiPolygon<f64>> =
        pieces.into_iter().map(|(l, p)| (l, close(&geo::unary_union(p.iter()), c.min_outline_mm / 2.0))).collect();
    Network { by_layer, sources, summary }
}

/// Path class `ci`'s network cut under the bridges of higher layers and
/// clipped to the region: at most one feature.
fn path_features(ci: usize, net: Network, ctx: &Ctx) -> (Vec<Feature>, ClassSummary) {
    let Network { by_layer, sources, summary: mut s, .. } = net;
    let mut out = Vec::new();
    let mut parts = Vec::new();
    for (layer, union) in by_layer {
        match bridges::under_decks(&union, ci, layer, &ctx.decks) {
            Some(cut) => {
                s.under_decks += 1;
                parts.extend(cut.0);
            }
            None => parts.extend(union.0),
        }
    }
    if !parts.is_empty() {
        let union = geo::unary_union(parts.iter());
        let clipped = union.intersection(&ctx.region_mp).orient(geo::orient::Direction::Default);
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

/// `mp` closed by `r`: grown by `r` and shrunk back, so that gaps and holes
/// narrower than 2 `r` fill and inner corners round (by `r`).
fn close(mp: &MultiPolygon<f64>, r: f64) -> MultiPolygon<f64> {
    use geo::algorithm::buffer::{BufferStyle, LineJoin};
    if r <= 0.0 || mp.0.is_empty() {
        return mp.clone();
    }
    let grown = mp.buffer_with_style(BufferStyle::new(r).line_join(LineJoin::Round(ARC_STEP_RAD)));
    grown.buffer_with_style(BufferStyle::new(-r).line_join(LineJoin::Round(ARC_STEP_RAD)))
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

pub(crate) fn map_mp(mp: &MultiPolygon<f64>, f: &impl Fn(Coord<f64>) -> Coord<f64>) -> MultiPolygon<f64> {
    let ring = |ls: &LineString<f64>| LineString::new(ls.coords().map(|c| f(*c)).collect());
    MultiPolygon(
        mp.0.iter().map(|p| Polygon::new(ring(p.exterior()), p.interiors().iter().map(ring).collect())).collect(),
    )
}
