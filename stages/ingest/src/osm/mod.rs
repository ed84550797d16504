//! Reading OpenStreetMap data offline: PBF (`.osm.pbf`) and XML (`.osm`,
//! `.xml`, `.osm.gz`), with ways and multipolygon relations assembled into
//! lines and valid polygons with holes.
//!
//! The entry point is [`read_osm`]. It keeps only the objects whose tags pass
//! [`ReadOptions::wanted`] and whose geometry touches [`ReadOptions::bbox`],
//! and returns them sorted by [`OsmId`] together with [`OsmStats`] that say
//! what was read, dropped and repaired.
//!
//! # What becomes what
//!
//! * Tagged nodes become [`OsmGeometry::Point`] when [`ReadOptions::points`]
//!   is set.
//! * Open ways, and closed ways that are not area-like (see [`is_area`]),
//!   become [`OsmGeometry::Line`].
//! * Closed area-like ways and relations tagged `type=multipolygon` or
//!   `type=boundary` become [`OsmGeometry::Area`]: outer rings
//!   counter-clockwise, holes clockwise, without self-intersections.
//!
//! Objects without any tags are never returned on their own (they are only
//! used as parts of other objects), and [`ReadOptions::wanted`] is only asked
//! about tagged objects.
//!
//! # Multipolygons
//!
//! Member ways are joined into rings in any order and direction by matching
//! end node ids. Chains that still do not close are joined or closed when
//! their ends lie within [`RING_GAP_TOLERANCE_DEG`] of each other (counted in
//! [`OsmStats::repaired`] as `"closed gap"`); otherwise they are dropped.
//! Roles are ignored for the geometry: a ring inside an odd number of other
//! rings is a hole. Old-style multipolygons (the relation carries no tags but
//! `type` and bookkeeping keys such as `created_by`, `source`, `note`) take
//! the tags common to their tagged outer ways; those outer ways are then not
//! returned as areas of their own.
//!
//! # Memory
//!
//! PBF files are read in up to three parallel passes (ways and relations;
//! relation member ways not yet seen; the coordinates of the nodes actually
//! needed), so only the nodes of wanted objects are held in memory. OSM XML is
//! read in one streaming pass that keeps every node's coordinates: XML files
//! are expected to be small, hand-written or exported from an editor.
mod areas;
mod assemble;
mod pbf;
mod rings;
mod xml;

pub use areas::is_area;

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

/// Largest gap, in degrees (Euclidean distance in lon/lat), between the ends
/// of ring pieces that is closed during multipolygon assembly.
///
/// `1e-6`° is about 0.11 m north–south: this closes rings whose ends are two
/// distinct nodes put on top of each other by an editor, but never bridges
/// the gaps of rings cut at the edge of an extract.
pub const RING_GAP_TOLERANCE_DEG: f64 = 1e-6;

/// The kind of an OSM element.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Ord, PartialOrd, Serialize, Deserialize)]
pub enum ObjKind {
    /// A node: a single location.
    Node,
    /// A way: an ordered list of nodes.
    Way,
    /// A relation: a group of other elements (here: multipolygons).
    Relation,
}

/// The id of an OSM element, unique together with its kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Ord, PartialOrd, Serialize, Deserialize)]
pub struct OsmId {
    /// Node, way or relation.
    pub kind: ObjKind,
    /// The OSM id (negative for objects not yet uploaded, as in editor files).
    pub id: i64,
}

impl fmt::Display for OsmId {
    /// Formats as `node/1`, `way/123` or `relation/7`, as on openstreetmap.org.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match self.kind {
            ObjKind::Node => "node",
            ObjKind::Way => "way",
            ObjKind::Relation => "relation",
        };
        write!(f, "{kind}/{}", self.id)
    }
}

/// The geometry of an OSM object, in WGS84 longitude (x) / latitude (y).
#[derive(Clone, Debug, PartialEq)]
pub enum OsmGeometry {
    /// A tagged node.
    Point(geo_types::Point<f64>),
    /// An open way, or a closed way that is not an area.
    Line(geo_types::LineString<f64>),
    /// A closed area-like way or a multipolygon relation: valid, outer rings
    /// counter-clockwise, holes clockwise.
    Area(geo_types::MultiPolygon<f64>),
}

/// One object read from OSM data.
#[derive(Clone, Debug, PartialEq)]
pub struct OsmObject {
    /// Which OSM element this is.
    pub id: OsmId,
    /// The tags, sorted by key (a stable sort: duplicate keys keep their order).
    pub tags: Vec<(String, String)>,
    /// Its geometry.
    pub geometry: OsmGeometry,
}

impl OsmObject {
    /// The value of tag `key`, if the object has it.
    pub fn tag(&self, key: &str) -> Option<&str> {
        let start = self.tags.partition_point(|(k, _)| k.as_str() < key);
        self.tags.get(start).filter(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }
}

/// What [`read_osm`] keeps.
pub struct ReadOptions<'a> {
    /// `[lon_min, lat_min, lon_max, lat_max]`: keep only objects whose
    /// geometry's bounding box intersects this box (so areas that contain the
    /// whole box are kept, as are objects with a node inside).
    pub bbox: [f64; 4],
    /// The tag filter, asked once per tagged element with its tags sorted by
    /// key, as early as possible (before any geometry is built). Relations are
    /// asked with their own tags; old-style multipolygons with the tags of
    /// their outer ways (plus `type=multipolygon`).
    #[allow(clippy::type_complexity)]
    pub wanted: &'a (dyn Fn(&[(&str, &str)]) -> bool + Sync),
    /// Whether tagged nodes are returned as [`OsmGeometry::Point`] objects.
    pub points: bool,
}

fn accept_all(_: &[(&str, &str)]) -> bool {
    true
}

impl Default for ReadOptions<'static> {
    /// The whole world, every tagged way and relation, no points.
    fn default() -> Self {
        ReadOptions { bbox: [-180.0, -90.0, 180.0, 90.0], wanted: &accept_all, points: false }
    }
}

impl fmt::Debug for ReadOptions<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("ReadOptions").field("bbox", &self.bbox).field("points", &self.points).finish_non_exhaustive()
    }
}

/// Counts of what [`read_osm`] read, kept, dropped and repaired.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct OsmStats {
    /// Nodes in the file.
    pub nodes: u64,
    /// Ways in the file.
    pub ways: u64,
    /// Relations in the file.
    pub relations: u64,
    /// Objects returned.
    pub kept: u64,
    /// Wanted objects that were dropped, by reason; each dropped object is
    /// counted once: `"missing nodes"`, `"missing member way"`,
    /// `"unclosed ring"`, `"degenerate polygon"`, `"degenerate line"`,
    /// `"no way members"` (a relation of only nodes or relations),
    /// `"outside region"`, `"bad coordinates"` (nodes with impossible
    /// locations, XML only).
    pub skipped: BTreeMap<String, u64>,
    /// Repairs made to kept objects, by kind: `"closed gap"`,
    /// `"self-intersection fixed"`, `"dropped unclosed ring"`,
    /// `"dropped ring with missing nodes"`, `"dropped degenerate ring"`,
    /// `"dropped inner ring without outer"`, `"assembled from members present"`.
    pub repaired: BTreeMap<String, u64>,
}

impl OsmStats {
    pub(crate) fn skip(&mut self, reason: &str) {
        *self.skipped.entry(reason.to_string()).or_default() += 1;
    }

    fn merge_counts(&mut self, other: &Counts) {
        for (k, v) in &other.skipped {
            *self.skipped.entry((*k).to_string()).or_default() += v;
        }
        for (k, v) in &other.repaired {
            *self.repaired.entry((*k).to_string()).or_default() += v;
        }
    }
}

/// Why [`read_osm`] failed. Every message names the file, what is wrong and
/// what to do about it.
#[derive(Debug, thiserror::Error)]
pub enum OsmError {
    /// The file could not be opened or read.
    #[error("{}: cannot read OSM file ({source}); check that the path is right and the file is readable", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Neither the name nor the first bytes say PBF or XML.
    #[error("{}: not an OSM file ({detail}); give an .osm.pbf, .osm, .osm.gz or .xml file", path.display())]
    UnknownFormat {
        /// The file.
        path: PathBuf,
        /// What was found instead.
        detail: String,
    },
    /// A PBF blob could not be read or decoded.
    #[error("{}: truncated or corrupt PBF blob at byte {offset} ({detail}); re-download the extract", path.display())]
    Pbf {
        /// The file.
        path: PathBuf,
        /// Byte offset of the blob (or of the read position when it failed).
        offset: u64,
        /// The decoder's message.
        detail: String,
    },
    /// The XML is malformed or not OSM XML.
    #[error("{}: malformed OSM XML at byte {offset} ({detail}); re-export the file or check that it was downloaded completely", path.display())]
    Xml {
        /// The file.
        path: PathBuf,
        /// Byte offset (of the decompressed text for `.osm.gz`).
        offset: u64,
        /// What is wrong.
        detail: String,
    },
}

/// Reads the OSM file at `path` (PBF or XML, told by the first bytes, else by
/// the extension) and returns the wanted objects, sorted by [`OsmId`], with
/// statistics. See the [module documentation](self) for the rules.
pub fn read_osm(path: &Path, opts: &ReadOptions) -> Result<(Vec<OsmObject>, OsmStats), OsmError> {
    let io_err = |source| OsmError::Io { path: path.to_path_buf(), source };
    let mut head = [0u8; 64];
    let n = {
        use std::io::Read;
        let mut f = std::fs::File::open(path).map_err(io_err)?;
        let mut n = 0;
        while n < head.len() {
            match f.read(&mut head[n..]) {
                Ok(0) => break,
                Ok(k) => n += k,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err(io_err(e)),
            }
        }
        n
    };
    let head = &head[..n];
    let name = path.file_name().map(|s| s.to_string_lossy().to_ascii_lowercase()).unwrap_or_default();
    let text = String::from_utf8_lossy(head);
    let trimmed = text.trim_start_matches('\u{feff}').trim_start();
    let collected = if head.starts_with(&[0x1f, 0x8b]) {
        xml::read(path, true, opts)?
    } else if trimmed.starts_with('<') {
        xml::read(path, false, opts)?
    } else if head.windows(9).any(|w| w == b"OSMHeader") || name.ends_with(".pbf") {
        pbf::read(path, opts)?
    } else if name.ends_with(".osm") || name.ends_with(".xml") {
        xml::read(path, false, opts)?
    } else if name.ends_with(".gz") {
        xml::read(path, true, opts)?
    } else {
        let detail = if head.is_empty() {
            "the file is empty".to_string()
        } else {
            format!("it starts with bytes {:02x?}", &head[..head.len().min(8)])
        };
        return Err(OsmError::UnknownFormat { path: path.to_path_buf(), detail });
    };
    Ok(collected.finish(opts))
}

/// The tag filter as the internals take it (lifetime elided, not `'static`).
pub(crate) type Filter<'a> = dyn Fn(&[(&str, &str)]) -> bool + Sync + 'a;

/// Tags owned, sorted by key.
pub(crate) type Tags = Vec<(String, String)>;

/// Converts borrowed tags into owned tags sorted by key.
pub(crate) fn own_tags(tags: &[(&str, &str)]) -> Tags {
    let mut t: Tags = tags.iter().map(|(k, v)| ((*k).to_string(), (*v).to_string())).collect();
    t.sort_by(|a, b| a.0.cmp(&b.0));
    t
}

/// Borrowed view of owned tags.
pub(crate) fn borrow_tags(tags: &Tags) -> Vec<(&str, &str)> {
    tags.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect()
}

/// A way as read, before geometry.
#[derive(Debug, Clone)]
pub(crate) struct RawWay {
    pub refs: Vec<i64>,
    pub tags: Tags,
    /// Whether the way is wanted on its own (tagged and passes the filter).
    pub wanted: bool,
}

/// The role of a relation member way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    Outer,
    Inner,
    Other,
}

impl Role {
    pub(crate) fn parse(s: &str) -> Role {
        match s {
            "outer" => Role::Outer,
            "inner" => Role::Inner,
            _ => Role::Other,
        }
    }
}

/// A multipolygon or boundary relation that may be wanted.
#[derive(Debug, Clone)]
pub(crate) struct RawRelation {
    pub id: i64,
    pub tags: Tags,
    /// Way members in order (node and relation members are ignored).
    pub members: Vec<(i64, Role)>,
    /// Whether the relation carries no real tags of its own.
    pub old_style: bool,
}

/// Keys that do not make a relation "tagged" (old-style multipolygons).
const BOOKKEEPING_KEYS: &[&str] = &["type", "created_by", "source", "note", "fixme", "FIXME"];

fn is_bookkeeping(key: &str) -> bool {
    BOOKKEEPING_KEYS.contains(&key)
}

/// Decides whether a relation with these (key-sorted) tags is a candidate:
/// `Some(old_style)` or `None` when it is not wanted.
pub(crate) fn classify_relation(tags: &[(&str, &str)], wanted: &Filter) -> Option<bool> {
    let ty = tags.iter().find(|(k, _)| *k == "type").map(|(_, v)| *v)?;
    if ty != "multipolygon" && ty != "boundary" {
        return None;
    }
    if ty == "multipolygon" && tags.iter().all(|(k, _)| is_bookkeeping(k)) {
        return Some(true);
    }
    wanted(tags).then_some(false)
}

/// Whether a way with these tags is wanted on its own.
pub(crate) fn way_wanted(tags: &[(&str, &str)], wanted: &Filter) -> bool {
    !tags.is_empty() && wanted(tags)
}

/// Node coordinates looked up by id: sorted ids with their coordinates.
#[derive(Debug, Default)]
pub(crate) struct NodeIndex {
    ids: Vec<i64>,
    coords: Vec<geo_types::Coord<f64>>,
}

impl NodeIndex {
    /// An index for exactly these (sorted, deduplicated) ids, all missing.
    pub(crate) fn for_ids(ids: Vec<i64>) -> Self {
        let coords = vec![geo_types::Coord { x: f64::NAN, y: f64::NAN }; ids.len()];
        NodeIndex { ids, coords }
    }

    /// Number of indexed ids.
    pub(crate) fn len(&self) -> usize {
        self.ids.len()
    }

    /// Position of `id` in the index.
    pub(crate) fn position(&self, id: i64) -> Option<usize> {
        self.ids.binary_search(&id).ok()
    }

    /// Whether any indexed id lies in `lo..=hi`.
    pub(crate) fn any_in_range(&self, lo: i64, hi: i64) -> bool {
        let i = self.ids.partition_point(|&x| x < lo);
        i < self.ids.len() && self.ids[i] <= hi
    }

    /// Stores the location of the node at `pos`.
    pub(crate) fn set(&mut self, pos: usize, c: geo_types::Coord<f64>) {
        self.coords[pos] = c;
    }

    /// The location of node `id`, if known.
    pub(crate) fn get(&self, id: i64) -> Option<geo_types::Coord<f64>> {
        let c = self.coords[self.position(id)?];
        (!c.x.is_nan()).then_some(c)
    }
}

/// Skip and repair counts with static reasons, cheap to merge in parallel.
#[derive(Debug, Default)]
pub(crate) struct Counts {
    pub skipped: BTreeMap<&'static str, u64>,
    pub repaired: BTreeMap<&'static str, u64>,
}

impl Counts {
    pub(crate) fn skip(&mut self, r: &'static str) {
        *self.skipped.entry(r).or_default() += 1;
    }
    pub(crate) fn repair(&mut self, r: &'static str) {
        *self.repaired.entry(r).or_default() += 1;
    }
    pub(crate) fn merge(mut self, other: Counts) -> Counts {
        for (k, v) in other.skipped {
            *self.skipped.entry(k).or_default() += v;
        }
        for (k, v) in other.repaired {
            *self.repaired.entry(k).or_default() += v;
        }
        self
    }
}

/// Everything a reader gathered: wanted ways, relation member ways,
/// candidate relations, node locations and points.
#[derive(Debug, Default)]
pub(crate) struct Collected {
    pub ways: HashMap<i64, RawWay>,
    pub relations: Vec<RawRelation>,
    pub nodes: NodeIndex,
    pub points: Vec<OsmObject>,
    /// Way ids that must not be returned on their own (outer ways of
    /// old-style multipolygons).
    pub suppressed: HashSet<i64>,
    pub stats: OsmStats,
}

impl Collected {
    /// Resolves old-style multipolygons once their member ways are known:
    /// gives them the tags common to their tagged outer ways, drops those
    /// that are not wanted, and marks the outer ways as suppressed.
    pub(crate) fn resolve_old_style(&mut self, wanted: &Filter) {
        let ways = &self.ways;
        let suppressed = &mut self.suppressed;
        self.relations.retain_mut(|rel| {
            if !rel.old_style {
                return true;
            }
            let mut outers: Vec<&RawWay> = rel
                .members
                .iter()
                .filter(|(_, r)| *r != Role::Inner)
                .filter_map(|(id, _)| ways.get(id))
                .filter(|w| w.tags.iter().any(|(k, _)| !is_bookkeeping(k)))
                .collect();
            outers.dedup_by(|a, b| std::ptr::eq(*a, *b));
            let Some(first) = outers.first() else {
                return false;
            };
            let common: Tags = first
                .tags
                .iter()
                .filter(|(k, _)| !is_bookkeeping(k))
                .filter(|kv| outers.iter().all(|w| w.tags.contains(kv)))
                .cloned()
                .collect();
            if common.is_empty() {
                return false;
            }
            let mut tags = common.clone();
            tags.extend(rel.tags.iter().cloned());
            tags.sort_by(|a, b| a.0.cmp(&b.0));
            if !wanted(&borrow_tags(&tags)) {
                return false;
            }
            for (id, role) in &rel.members {
                if *role == Role::Inner {
                    continue;
                }
                if let Some(w) = ways.get(id) {
                    let own: Tags = w.tags.iter().filter(|(k, _)| !is_bookkeeping(k)).cloned().collect();
                    if own == common {
                        suppressed.insert(*id);
                    }
                }
            }
            rel.tags = tags;
            true
        });
    }

    /// Ids of all nodes needed by wanted ways and candidate relations,
    /// sorted and deduplicated.
    pub(crate) fn needed_node_ids(&self) -> Vec<i64> {
        let mut ids: Vec<i64> = Vec::new();
        for (id, w) in &self.ways {
            if w.wanted && !self.suppressed.contains(id) {
                ids.extend_from_slice(&w.refs);
            }
        }
        for rel in &self.relations {
            for (id, _) in &rel.members {
                if let Some(w) = self.ways.get(id) {
                    ids.extend_from_slice(&w.refs);
                }
            }
        }
        ids.sort_unstable();
        ids.dedup();
        ids
    }

    /// Builds the geometries and returns the sorted objects with stats.
    fn finish(self, opts: &ReadOptions) -> (Vec<OsmObject>, OsmStats) {
        let t0 = std::time::Instant::now();
        let (mut objects, counts) = assemble::build(&self, opts);
        tracing::debug!("assembled {} objects in {:.1} ms", objects.len(), t0.elapsed().as_secs_f64() * 1e3);
        let mut stats = self.stats;
        stats.merge_counts(&counts);
        objects.extend(self.points);
        objects.sort_by_key(|o| o.id);
        stats.kept = objects.len() as u64;
        (objects, stats)
    }
}

/// Whether `b` (a geometry's bounding box) intersects the options' bbox.
pub(crate) fn bbox_intersects(bbox: &[f64; 4], b: geo_types::Rect<f64>) -> bool {
    b.min().x <= bbox[2] && b.max().x >= bbox[0] && b.min().y <= bbox[3] && b.max().y >= bbox[1]
}

/// Whether a coordinate is a plausible WGS84 location.
pub(crate) fn valid_lon_lat(lon: f64, lat: f64) -> bool {
    lon.is_finite() && lat.is_finite() && lon.abs() <= 180.0 && lat.abs() <= 90.0
}
