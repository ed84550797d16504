//! OSM PBF, decoded in parallel with `osmpbf` in up to three passes:
//!
//! 1. every blob: count elements, note which element kinds and id ranges
//!    each blob holds, keep wanted ways, candidate relations and (if asked)
//!    wanted tagged nodes inside the bbox;
//! 2. only blobs with ways in the id range of relation members not seen yet:
//!    those member ways;
//! 3. only blobs with nodes in the id range of needed nodes: their locations.
//!
//! So only the nodes of wanted objects are ever held in memory. Blob reading
//! is sequential, decoding and filtering run on the rayon pool; results are
//! put back in file order, so output and errors do not depend on scheduling.

use std::fs::File;
use std::io::{BufReader, Read};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use geo_types::Coord;
use osmpbf::{Blob, BlobDecode, BlobReader, Element, PrimitiveBlock, RelMemberType};
use rayon::prelude::*;

use super::assemble::point_object;
use super::{
    classify_relation, own_tags, valid_lon_lat, way_wanted, Collected, NodeIndex, OsmError, RawRelation, RawWay,
    ReadOptions, Role,
};

/// Counts the bytes the blob reader has consumed, for error offsets.
struct Counting<R> {
    inner: R,
    pos: Arc<AtomicU64>,
}

impl<R: Read> Read for Counting<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.pos.fetch_add(n as u64, Ordering::Relaxed);
        Ok(n)
    }
}

/// A blob, its index in the file and its byte offset, or the read error
/// with the position where reading stopped.
type BlobItem = (usize, u64, Result<Blob, (osmpbf::Error, u64)>);

struct Blobs {
    inner: BlobReader<Counting<BufReader<File>>>,
    pos: Arc<AtomicU64>,
    index: usize,
    done: bool,
}

impl Blobs {
    fn open(path: &Path) -> Result<Self, OsmError> {
        let file = File::open(path).map_err(|source| OsmError::Io { path: path.to_path_buf(), source })?;
        let pos = Arc::new(AtomicU64::new(0));
        let reader = Counting { inner: BufReader::with_capacity(1 << 16, file), pos: pos.clone() };
        Ok(Blobs { inner: BlobReader::new(reader), pos, index: 0, done: false })
    }
}

impl Iterator for Blobs {
    type Item = BlobItem;

    fn next(&mut self) -> Option<BlobItem> {
        if self.done {
            return None;
        }
        let start = self.pos.load(Ordering::Relaxed);
        let item = self.inner.next()?;
        let i = self.index;
        self.index += 1;
        Some(match item {
            Ok(b) => (i, start, Ok(b)),
            Err(e) => {
                self.done = true;
                (i, start, Err((e, self.pos.load(Ordering::Relaxed))))
            }
        })
    }
}

fn pbf_err(path: &Path, offset: u64, detail: impl Into<String>) -> OsmError {
    OsmError::Pbf { path: path.to_path_buf(), offset, detail: detail.into() }
}

/// Runs `f` on the data blocks of the blobs for which `select(index)` holds,
/// in parallel; returns the results in file order, or the first error.
fn pass<T, F, S>(path: &Path, select: S, f: F) -> Result<Vec<(usize, T)>, OsmError>
where
    T: Send,
    F: Fn(&PrimitiveBlock) -> T + Sync + Send,
    S: Fn(usize) -> bool + Sync + Send,
{
    let blobs = Blobs::open(path)?;
    let mut results: Vec<(usize, Result<Option<T>, OsmError>)> = blobs
        .par_bridge()
        .map(|(i, start, res)| {
            let blob = match res {
                Err((e, at)) => return (i, Err(pbf_err(path, at, e.to_string()))),
                Ok(_) if !select(i) => return (i, Ok(None)),
                Ok(b) => b,
            };
            // osmpbf can panic on some corrupt input (e.g. unknown member
            // types, id delta overflow): report that as a corrupt blob.
            let out = catch_unwind(AssertUnwindSafe(|| match blob.decode() {
                Ok(BlobDecode::OsmData(block)) => Ok(Some(f(&block))),
                Ok(_) => Ok(None),
                Err(e) => Err(e.to_string()),
            }));
            let out = match out {
                Ok(Ok(v)) => Ok(v),
                Ok(Err(msg)) => Err(pbf_err(path, start, msg)),
                Err(_) => Err(pbf_err(path, start, "the decoder failed on invalid data")),
            };
            (i, out)
        })
        .collect();
    results.sort_by_key(|(i, _)| *i);
    let mut out = Vec::with_capacity(results.len());
    for (i, r) in results {
        if let Some(v) = r? {
            out.push((i, v));
        }
    }
    Ok(out)
}

/// What pass 1 learns from one block.
#[derive(Default)]
struct Pass1 {
    nodes: u64,
    ways: u64,
    relations: u64,
    node_range: Option<(i64, i64)>,
    way_range: Option<(i64, i64)>,
    wanted_ways: Vec<(i64, RawWay)>,
    relation_list: Vec<RawRelation>,
    points: Vec<(i64, super::Tags, Coord<f64>)>,
    points_outside: u64,
}

fn widen(r: &mut Option<(i64, i64)>, id: i64) {
    *r = Some(match *r {
        None => (id, id),
        Some((lo, hi)) => (lo.min(id), hi.max(id)),
    });
}

fn sorted_tags<'a>(it: impl Iterator<Item = (&'a str, &'a str)>) -> Vec<(&'a str, &'a str)> {
    let mut t: Vec<(&str, &str)> = it.collect();
    t.sort_by(|a, b| a.0.cmp(b.0));
    t
}

fn pass1_block(block: &PrimitiveBlock, opts: &ReadOptions) -> Pass1 {
    let mut p = Pass1::default();
    let node = |p: &mut Pass1, id: i64, lon: f64, lat: f64, tags: Vec<(&str, &str)>| {
        p.nodes += 1;
        widen(&mut p.node_range, id);
        if opts.points && !tags.is_empty() && valid_lon_lat(lon, lat) && (opts.wanted)(&tags) {
            let [x0, y0, x1, y1] = opts.bbox;
            if lon >= x0 && lon <= x1 && lat >= y0 && lat <= y1 {
                p.points.push((id, own_tags(&tags), Coord { x: lon, y: lat }));
            } else {
                p.points_outside += 1;
            }
        }
    };
    for el in block.elements() {
        match el {
            Element::DenseNode(n) => {
                let tags = if opts.points { sorted_tags(n.tags()) } else { Vec::new() };
                node(&mut p, n.id(), n.lon(), n.lat(), tags);
            }
            Element::Node(n) => {
                let tags = if opts.points { sorted_tags(n.tags()) } else { Vec::new() };
                node(&mut p, n.id(), n.lon(), n.lat(), tags);
            }
            Element::Way(w) => {
                p.ways += 1;
                widen(&mut p.way_range, w.id());
                let tags = sorted_tags(w.tags());
                if way_wanted(&tags, opts.wanted) {
                    let raw = RawWay { refs: w.refs().collect(), tags: own_tags(&tags), wanted: true };
                    p.wanted_ways.push((w.id(), raw));
                }
            }
            Element::Relation(r) => {
                p.relations += 1;
                let tags = sorted_tags(r.tags());
                if let Some(old_style) = classify_relation(&tags, opts.wanted) {
                    let members = r
                        .members()
                        .filter(|m| m.member_type == RelMemberType::Way)
                        .map(|m| (m.member_id, Role::parse(m.role().unwrap_or(""))))
                        .collect();
                    p.relation_list.push(RawRelation { id: r.id(), tags: own_tags(&tags), members, old_style });
                }
            }
        }
    }
    p
}

fn in_sorted(ids: &[i64], lo: i64, hi: i64) -> bool {
    let i = ids.partition_point(|&x| x < lo);
    i < ids.len() && ids[i] <= hi
}

/// The id range of the ways (or nodes) of each blob that has some, by blob index.
type Ranges = Vec<(usize, (i64, i64))>;

/// Reads a PBF file.
pub(crate) fn read(path: &Path, opts: &ReadOptions) -> Result<Collected, OsmError> {
    let mut c = Collected::default();
    let t0 = std::time::Instant::now();
    let (way_ranges, node_ranges) = read_elements(path, opts, &mut c)?;
    c.relations.sort_by_key(|r| r.id);
    tracing::debug!(
        "{}: pass 1 (ways, relations) {:.1} ms: {} wanted ways, {} candidate relations",
        path.display(),
        t0.elapsed().as_secs_f64() * 1e3,
        c.ways.len(),
        c.relations.len()
    );
    let missing = read_member_ways(path, &way_ranges, &mut c)?;
    c.resolve_old_style(opts.wanted);
    tracing::debug!(
        "{}: pass 2 (member ways) done at {:.1} ms: {} member ways missing from pass 1",
        path.display(),
        t0.elapsed().as_secs_f64() * 1e3,
        missing
    );
    let (index, node_blobs) = read_node_locations(path, &node_ranges, &c)?;
    tracing::debug!(
        "{}: pass 3 (node locations) done at {:.1} ms: {} nodes needed, {} of {} node blobs decoded",
        path.display(),
        t0.elapsed().as_secs_f64() * 1e3,
        index.len(),
        node_blobs,
        node_ranges.len()
    );
    c.nodes = index;
    Ok(c)
}

/// Pass 1: everything but node locations, into `c`; returns the way and
/// node id ranges of the blobs.
fn read_elements(path: &Path, opts: &ReadOptions, c: &mut Collected) -> Result<(Ranges, Ranges), OsmError> {
    let blocks = pass(path, |_| true, |b| pass1_block(b, opts))?;
    let mut way_ranges = Vec::new();
    let mut node_ranges = Vec::new();
    for (i, p) in blocks {
        c.stats.nodes += p.nodes;
        c.stats.ways += p.ways;
        c.stats.relations += p.relations;
        for _ in 0..p.points_outside {
            c.stats.skip("outside region");
        }
        if let Some(r) = p.way_range {
            way_ranges.push((i, r));
        }
        if let Some(r) = p.node_range {
            node_ranges.push((i, r));
        }
        c.ways.extend(p.wanted_ways);
        c.relations.extend(p.relation_list);
        c.points.extend(p.points.into_iter().map(|(id, t, at)| point_object(id, t, at)));
    }
    Ok((way_ranges, node_ranges))
}

/// Pass 2: the member ways of candidate relations not kept in pass 1, into
/// `c`; returns how many there were.
fn read_member_ways(path: &Path, way_ranges: &Ranges, c: &mut Collected) -> Result<usize, OsmError> {
    let mut missing: Vec<i64> = c
        .relations
        .iter()
        .flat_map(|r| r.members.iter().map(|(id, _)| *id))
        .filter(|id| !c.ways.contains_key(id))
        .collect();
    missing.sort_unstable();
    missing.dedup();
    if !missing.is_empty() {
        let wanted_blobs: Vec<usize> =
            way_ranges.iter().filter(|(_, (lo, hi))| in_sorted(&missing, *lo, *hi)).map(|(i, _)| *i).collect();
        let missing = &missing;
        let found = pass(
            path,
            |i| wanted_blobs.binary_search(&i).is_ok(),
            |block| {
                let mut v = Vec::new();
                for el in block.elements() {
                    if let Element::Way(w) = el {
                        if missing.binary_search(&w.id()).is_ok() {
                            let tags = sorted_tags(w.tags());
                            let raw = RawWay { refs: w.refs().collect(), tags: own_tags(&tags), wanted: false };
                            v.push((w.id(), raw));
                        }
                    }
                }
                v
            },
        )?;
        for (_, ways) in found {
            for (id, w) in ways {
                c.ways.entry(id).or_insert(w);
            }
        }
    }
    Ok(missing.len())
}

/// Pass 3: the locations of the nodes `c` needs; returns them and how many
/// node blobs were decoded.
fn read_node_locations(path: &Path, node_ranges: &Ranges, c: &Collected) -> Result<(NodeIndex, usize), OsmError> {
    let mut index = NodeIndex::for_ids(c.needed_node_ids());
    let node_blobs: Vec<usize> =
        node_ranges.iter().filter(|(_, (lo, hi))| index.any_in_range(*lo, *hi)).map(|(i, _)| *i).collect();
    if !node_blobs.is_empty() {
        let idx = &index;
        let found = pass(
            path,
            |i| node_blobs.binary_search(&i).is_ok(),
            |block| {
                let mut v = Vec::new();
                let mut put = |id: i64, lon: f64, lat: f64| {
                    if let Some(pos) = idx.position(id) {
                        if valid_lon_lat(lon, lat) {
                            v.push((pos, Coord { x: lon, y: lat }));
                        }
                    }
                };
                for el in block.elements() {
                    match el {
                        Element::DenseNode(n) => put(n.id(), n.lon(), n.lat()),
                        Element::Node(n) => put(n.id(), n.lon(), n.lat()),
                        _ => {}
                    }
                }
                v
            },
        )?;
        for (_, v) in found {
            for (pos, at) in v {
                index.set(pos, at);
            }
        }
    }
    Ok((index, node_blobs.len()))
}
