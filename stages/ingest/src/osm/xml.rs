//! OSM XML (`.osm`, `.xml`, `.osm.gz`), read in one streaming pass with
//! quick-xml. Every node's location is kept (XML files are small); ways and
//! relations are filtered by tags before any geometry is built.

use std::collections::HashMap;
use std::io::{BufReader, Read};
use std::path::Path;

use geo_types::Coord;
use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use super::assemble::point_object;
use super::{
    borrow_tags, classify_relation, own_tags, valid_lon_lat, way_wanted, Collected, NodeIndex, OsmError, RawRelation,
    RawWay, ReadOptions, Role, Tags,
};

/// The element being read.
enum Current {
    None,
    Node { id: i64, at: Option<Coord<f64>>, tags: Vec<(String, String)> },
    Way { id: i64, refs: Vec<i64>, tags: Vec<(String, String)> },
    Relation { id: i64, members: Vec<(i64, Role)>, tags: Vec<(String, String)> },
}

/// A relation as parsed: id, way members, tags.
type ParsedRelation = (i64, Vec<(i64, Role)>, Tags);

struct Parsed {
    nodes: HashMap<i64, Coord<f64>>,
    ways: HashMap<i64, (Vec<i64>, Tags)>,
    relations: Vec<ParsedRelation>,
    points: Vec<(i64, Tags, Coord<f64>)>,
    bad_coords: u64,
}

/// Reads an OSM XML file (gzip-compressed when `gz`).
pub(crate) fn read(path: &Path, gz: bool, opts: &ReadOptions) -> Result<Collected, OsmError> {
    let file = std::fs::File::open(path).map_err(|source| OsmError::Io { path: path.to_path_buf(), source })?;
    let input: Box<dyn Read> =
        if gz { Box::new(flate2::read::MultiGzDecoder::new(BufReader::new(file))) } else { Box::new(file) };
    let parsed = parse(path, BufReader::with_capacity(1 << 16, input), opts)?;
    Ok(collect(parsed, opts))
}

fn xml_err(path: &Path, offset: u64, detail: impl Into<String>) -> OsmError {
    OsmError::Xml { path: path.to_path_buf(), offset, detail: detail.into() }
}

/// Attribute values of one element, unescaped.
fn attrs(path: &Path, pos: u64, e: &BytesStart) -> Result<Vec<(String, String)>, OsmError> {
    let mut out = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(|err| xml_err(path, pos, format!("bad attribute: {err}")))?;
        let v = a
            .normalized_value(quick_xml::XmlVersion::Implicit1_0)
            .map_err(|err| xml_err(path, pos, format!("bad attribute value: {err}")))?;
        out.push((a.key.as_ref().to_string(), v.into_owned()));
    }
    Ok(out)
}

fn get<'a>(a: &'a [(String, String)], key: &str) -> Option<&'a str> {
    a.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

fn num<T: std::str::FromStr>(
    path: &Path,
    pos: u64,
    a: &[(String, String)],
    elem: &str,
    key: &str,
) -> Result<T, OsmError> {
    let v = get(a, key).ok_or_else(|| xml_err(path, pos, format!("<{elem}> without {key}=\"…\"")))?;
    v.trim().parse().map_err(|_| xml_err(path, pos, format!("<{elem}> has invalid {key}=\"{v}\"")))
}

/// Reads the whole document into [`Parsed`], element by element.
fn parse(path: &Path, input: impl std::io::BufRead, opts: &ReadOptions) -> Result<Parsed, OsmError> {
    let mut reader = Reader::from_reader(input);
    let mut buf = Vec::new();
    let mut p = Parsed {
        nodes: HashMap::new(),
        ways: HashMap::new(),
        relations: Vec::new(),
        points: Vec::new(),
        bad_coords: 0,
    };
    let mut cur = Current::None;
    let mut depth = 0usize;
    let mut root_seen = false;
    loop {
        let pos = reader.buffer_position();
        let ev = reader.read_event_into(&mut buf).map_err(|e| xml_err(path, reader.error_position(), e.to_string()))?;
        let (e, empty) = match ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) => {
                depth = depth.saturating_sub(1);
                if matches!(e.name().as_ref(), "node" | "way" | "relation") {
                    finish(std::mem::replace(&mut cur, Current::None), &mut p, opts);
                }
                buf.clear();
                continue;
            }
            Event::Eof => break,
            _ => {
                buf.clear();
                continue;
            }
        };
        if !empty {
            depth += 1;
        }
        let name = e.name().as_ref().to_string();
        if !root_seen {
            root_seen = true;
            if name != "osm" && name != "osmChange" {
                return Err(xml_err(path, pos, format!("the root element is <{name}>, not <osm>")));
            }
            buf.clear();
            continue;
        }
        let a = attrs(path, pos, &e)?;
        if matches!(name.as_str(), "node" | "way" | "relation") {
            finish(std::mem::replace(&mut cur, Current::None), &mut p, opts);
            cur = open_element(path, pos, &name, &a, &mut p)?;
            if empty {
                finish(std::mem::replace(&mut cur, Current::None), &mut p, opts);
            }
        } else {
            child_element(path, pos, &name, &a, &mut cur)?;
        }
        buf.clear();
    }
    check_complete(path, reader.buffer_position(), root_seen, depth)?;
    finish(cur, &mut p, opts);
    Ok(p)
}

/// The node, way or relation an element with attributes `a` starts
/// ([`Current::None`] if it is deleted); counts invalid node coordinates.
fn open_element(
    path: &Path,
    pos: u64,
    name: &str,
    a: &[(String, String)],
    p: &mut Parsed,
) -> Result<Current, OsmError> {
    let id: i64 = num(path, pos, a, "node/way/relation", "id")?;
    let deleted = get(a, "action") == Some("delete") || get(a, "visible") == Some("false");
    Ok(match name {
        _ if deleted => Current::None,
        "node" => {
            let lat: f64 = num(path, pos, a, "node", "lat")?;
            let lon: f64 = num(path, pos, a, "node", "lon")?;
            let at = valid_lon_lat(lon, lat).then_some(Coord { x: lon, y: lat });
            if at.is_none() {
                p.bad_coords += 1;
            }
            Current::Node { id, at, tags: Vec::new() }
        }
        "way" => Current::Way { id, refs: Vec::new(), tags: Vec::new() },
        _ => Current::Relation { id, members: Vec::new(), tags: Vec::new() },
    })
}

/// Adds a `<tag>`, `<nd>` or `<member>` to the element being read (other
/// elements are ignored).
fn child_element(path: &Path, pos: u64, name: &str, a: &[(String, String)], cur: &mut Current) -> Result<(), OsmError> {
    match name {
        "tag" => {
            let k = get(a, "k").ok_or_else(|| xml_err(path, pos, "<tag> without k=\"…\""))?;
            let v = get(a, "v").unwrap_or("");
            let kv = (k.to_string(), v.to_string());
            match cur {
                Current::Node { tags, .. } | Current::Way { tags, .. } | Current::Relation { tags, .. } => {
                    tags.push(kv)
                }
                Current::None => {}
            }
        }
        "nd" => {
            if let Current::Way { refs, .. } = cur {
                refs.push(num(path, pos, a, "nd", "ref")?);
            }
        }
        "member" => {
            if let Current::Relation { members, .. } = cur {
                let r: i64 = num(path, pos, a, "member", "ref")?;
                if get(a, "type") == Some("way") {
                    members.push((r, Role::parse(get(a, "role").unwrap_or(""))));
                }
            }
        }
        _ => {}
    }
    Ok(())
}

/// An error unless the document had a root element and ended outside any element.
fn check_complete(path: &Path, end: u64, root_seen: bool, depth: usize) -> Result<(), OsmError> {
    if !root_seen {
        return Err(xml_err(path, end, "no <osm> element: the file is empty or not OSM XML"));
    }
    if depth > 0 {
        return Err(xml_err(path, end, "unexpected end of file inside an element: the file is truncated"));
    }
    Ok(())
}

fn finish(cur: Current, p: &mut Parsed, opts: &ReadOptions) {
    match cur {
        Current::None => {}
        Current::Node { id, at, tags } => {
            let Some(c) = at else { return };
            p.nodes.insert(id, c);
            if opts.points && !tags.is_empty() {
                let t: Vec<(&str, &str)> = tags.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
                let t = own_tags(&t);
                if (opts.wanted)(&borrow_tags(&t)) {
                    p.points.push((id, t, c));
                }
            }
        }
        Current::Way { id, refs, tags } => {
            let t: Vec<(&str, &str)> = tags.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
            p.ways.insert(id, (refs, own_tags(&t)));
        }
        Current::Relation { id, members, tags } => {
            let t: Vec<(&str, &str)> = tags.iter().map(|(k, v)| (k.as_str(), v.as_str())).collect();
            p.relations.push((id, members, own_tags(&t)));
        }
    }
}

/// Applies the same selection as the PBF reader to the parsed file.
fn collect(p: Parsed, opts: &ReadOptions) -> Collected {
    let mut c = Collected::default();
    c.stats.nodes = p.nodes.len() as u64 + p.bad_coords;
    c.stats.ways = p.ways.len() as u64;
    c.stats.relations = p.relations.len() as u64;
    for _ in 0..p.bad_coords {
        c.stats.skip("bad coordinates");
    }
    for (id, tags, at) in p.points {
        let [x0, y0, x1, y1] = opts.bbox;
        if at.x >= x0 && at.x <= x1 && at.y >= y0 && at.y <= y1 {
            c.points.push(point_object(id, tags, at));
        } else {
            c.stats.skip("outside region");
        }
    }
    let mut ways = p.ways;
    for (id, members, tags) in p.relations {
        if let Some(old_style) = classify_relation(&borrow_tags(&tags), opts.wanted) {
            c.relations.push(RawRelation { id, tags, members, old_style });
        }
    }
    c.relations.sort_by_key(|r| r.id);
    for (id, (refs, tags)) in ways.iter_mut() {
        if way_wanted(&borrow_tags(tags), opts.wanted) {
            c.ways.insert(*id, RawWay { refs: std::mem::take(refs), tags: std::mem::take(tags), wanted: true });
        }
    }
    for rel in &c.relations {
        for (m, _) in &rel.members {
            if c.ways.contains_key(m) {
                continue;
            }
            if let Some((refs, tags)) = ways.remove(m) {
                c.ways.insert(*m, RawWay { refs, tags, wanted: false });
            }
        }
    }
    c.resolve_old_style(opts.wanted);
    let mut index = NodeIndex::for_ids(c.needed_node_ids());
    for (id, at) in &p.nodes {
        if let Some(pos) = index.position(*id) {
            index.set(pos, *at);
        }
    }
    c.nodes = index;
    c
}
