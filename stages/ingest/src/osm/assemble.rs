//! Geometry assembly: ways into lines and areas, multipolygon relations into
//! valid multipolygons with holes.

use geo::{BooleanOps, BoundingRect, Orient, Validation};
use geo_types::{Coord, LineString, MultiPolygon, Point, Polygon};
use rayon::prelude::*;

use super::rings::{self, RingInfo};
use super::{
    areas::is_area, bbox_intersects, borrow_tags, Collected, Counts, ObjKind, OsmGeometry, OsmId, OsmObject,
    RawRelation, RawWay, ReadOptions, Role, RING_GAP_TOLERANCE_DEG,
};

/// Builds all wanted ways and relations in parallel. Output is unsorted.
pub(crate) fn build(c: &Collected, opts: &ReadOptions) -> (Vec<OsmObject>, Counts) {
    let mut way_ids: Vec<i64> =
        c.ways.iter().filter(|(id, w)| w.wanted && !c.suppressed.contains(id)).map(|(id, _)| *id).collect();
    way_ids.sort_unstable();
    let ways = way_ids.par_iter().map(|id| {
        let mut counts = Counts::default();
        let obj = build_way(*id, &c.ways[id], c, &mut counts);
        (obj, counts)
    });
    let rels = c.relations.par_iter().map(|rel| {
        let mut counts = Counts::default();
        let obj = build_relation(rel, c, &mut counts);
        (obj, counts)
    });
    let (objects, counts) = ways
        .chain(rels)
        .map(|(obj, mut counts)| {
            let obj = obj.and_then(|o| {
                if in_region(&o.geometry, &opts.bbox) {
                    Some(o)
                } else {
                    counts.skip("outside region");
                    None
                }
            });
            (obj, counts)
        })
        .fold(
            || (Vec::new(), Counts::default()),
            |(mut v, acc), (obj, counts)| {
                v.extend(obj);
                (v, acc.merge(counts))
            },
        )
        .reduce(
            || (Vec::new(), Counts::default()),
            |(mut a, ca), (b, cb)| {
                a.extend(b);
                (a, ca.merge(cb))
            },
        );
    (objects, counts)
}

fn in_region(g: &OsmGeometry, bbox: &[f64; 4]) -> bool {
    let rect = match g {
        OsmGeometry::Point(p) => p.bounding_rect().into(),
        OsmGeometry::Line(l) => l.bounding_rect(),
        OsmGeometry::Area(a) => a.bounding_rect(),
    };
    rect.is_some_and(|r| bbox_intersects(bbox, r))
}

/// A point object for a tagged node (used by the readers).
pub(crate) fn point_object(id: i64, tags: super::Tags, c: Coord<f64>) -> OsmObject {
    OsmObject { id: OsmId { kind: ObjKind::Node, id }, tags, geometry: OsmGeometry::Point(Point(c)) }
}

fn build_way(id: i64, w: &RawWay, c: &Collected, counts: &mut Counts) -> Option<OsmObject> {
    let coords: Vec<Option<Coord<f64>>> = w.refs.iter().map(|r| c.nodes.get(*r)).collect();
    let missing = coords.iter().any(Option::is_none);
    let closed = w.refs.len() >= 4 && w.refs.first() == w.refs.last();
    let oid = OsmId { kind: ObjKind::Way, id };
    if closed && is_area(&borrow_tags(&w.tags)) {
        if missing {
            counts.skip("missing nodes");
            return None;
        }
        let ring: Vec<Coord<f64>> = coords.into_iter().flatten().collect();
        let mp = make_area(vec![(ring, false)], false, counts)?;
        return Some(OsmObject { id: oid, tags: w.tags.clone(), geometry: OsmGeometry::Area(mp) });
    }
    let mut line: Vec<Coord<f64>> = coords.into_iter().flatten().collect();
    line.dedup();
    if line.len() < 2 {
        counts.skip(if missing { "missing nodes" } else { "degenerate line" });
        return None;
    }
    Some(OsmObject { id: oid, tags: w.tags.clone(), geometry: OsmGeometry::Line(LineString(line)) })
}

/// Builds a multipolygon relation from its member ways, recording skips and
/// repairs.
fn build_relation(rel: &RawRelation, c: &Collected, counts: &mut Counts) -> Option<OsmObject> {
    let (pieces, inner, missing_members) = member_ways(rel, c);
    if pieces.is_empty() {
        counts.skip(if missing_members { "missing member way" } else { "no way members" });
        return None;
    }
    let Located { mut closed, mut open, missing_nodes } = locate_rings(&pieces, &inner, c);
    let (gap_closed, gaps) = rings::close_gaps(&mut open, RING_GAP_TOLERANCE_DEG);
    closed.extend(gap_closed);
    if closed.is_empty() {
        counts.skip(if missing_members {
            "missing member way"
        } else if !open.is_empty() {
            "unclosed ring"
        } else if missing_nodes > 0 {
            "missing nodes"
        } else {
            "degenerate polygon"
        });
        return None;
    }
    let mut local = Counts::default();
    // In a relation cut by the extract, a ring of inner members that ends up
    // outermost is a hole whose outer ring is missing: drop it.
    let Some(mp) = make_area(closed, missing_members, &mut local) else {
        if missing_members {
            counts.skip("missing member way");
        } else {
            counts.skipped.extend(local.skipped);
        }
        return None;
    };
    *counts = std::mem::take(counts).merge(local);
    for _ in 0..gaps {
        counts.repair("closed gap");
    }
    if missing_members {
        counts.repair("assembled from members present");
    } else {
        for _ in 0..open.len() {
            counts.repair("dropped unclosed ring");
        }
    }
    for _ in 0..missing_nodes {
        counts.repair("dropped ring with missing nodes");
    }
    Some(OsmObject {
        id: OsmId { kind: ObjKind::Relation, id: rel.id },
        tags: rel.tags.clone(),
        geometry: OsmGeometry::Area(mp),
    })
}

/// The node ids of each distinct member way present, whether it is an inner
/// member, and whether some member way is missing.
fn member_ways<'a>(rel: &RawRelation, c: &'a Collected) -> (Vec<&'a [i64]>, Vec<bool>, bool) {
    let mut seen = std::collections::HashSet::new();
    let mut pieces: Vec<&[i64]> = Vec::new();
    let mut inner: Vec<bool> = Vec::new();
    let mut missing_members = false;
    for (id, role) in &rel.members {
        if !seen.insert(*id) {
            continue;
        }
        match c.ways.get(id) {
            Some(w) => {
                pieces.push(&w.refs);
                inner.push(*role == Role::Inner);
            }
            None => missing_members = true,
        }
    }
    (pieces, inner, missing_members)
}

/// A relation's member ways joined into rings and chains, in coordinates;
/// each carries the flag "made of inner members only".
struct Located {
    /// Closed rings.
    closed: Vec<(Vec<Coord<f64>>, bool)>,
    /// Open chains.
    open: Vec<(Vec<Coord<f64>>, bool)>,
    /// Rings and chains dropped for a missing node.
    missing_nodes: u64,
}

/// Joins the member ways by node id and looks up their coordinates.
fn locate_rings(pieces: &[&[i64]], inner: &[bool], c: &Collected) -> Located {
    let joined = rings::join_by_id(pieces);
    let locate = |(ids, parts): &(Vec<i64>, Vec<usize>)| -> Option<(Vec<Coord<f64>>, bool)> {
        let coords = ids.iter().map(|r| c.nodes.get(*r)).collect::<Option<Vec<_>>>()?;
        Some((coords, parts.iter().all(|&p| inner[p])))
    };
    let mut closed: Vec<(Vec<Coord<f64>>, bool)> = Vec::new();
    let mut missing_nodes = 0u64;
    for ring in &joined.closed {
        match locate(ring) {
            Some(r) => closed.push(r),
            None => missing_nodes += 1,
        }
    }
    let mut open: Vec<(Vec<Coord<f64>>, bool)> = Vec::new();
    for chain in &joined.open {
        match locate(chain) {
            Some(r) => open.push(r),
            None => missing_nodes += 1,
        }
    }
    Located { closed, open, missing_nodes }
}

/// Whether a closed ring has at least three points that are not collinear
/// (a symmetric bow-tie has zero signed area but is not degenerate).
fn ring_ok(r: &[Coord<f64>]) -> bool {
    if r.len() < 4 {
        return false;
    }
    let a = r[0];
    let Some(b) = r.iter().copied().find(|p| *p != a) else {
        return false;
    };
    r.iter().any(|p| (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) != 0.0)
}

/// Turns closed rings (any orientation, any order) into a valid multipolygon:
/// nesting by containment (odd depth = hole), self-intersections fixed with
/// an even-odd overlay, outer rings CCW and holes CW. Each ring carries a
/// flag "made of inner members only"; with `drop_orphan_inner`, such rings
/// that are not inside any other ring are dropped. Records repairs; on
/// failure records the skip reason and returns `None`.
pub(crate) fn make_area(
    rings_in: Vec<(Vec<Coord<f64>>, bool)>,
    drop_orphan_inner: bool,
    counts: &mut Counts,
) -> Option<MultiPolygon<f64>> {
    let (mut infos, flags) = clean_rings(rings_in, counts);
    if drop_orphan_inner && flags.iter().any(|f| *f) {
        drop_orphan_inner_rings(&mut infos, &flags, counts);
    }
    if infos.is_empty() {
        counts.skip("degenerate polygon");
        return None;
    }
    let (shells, holes) = shells_and_holes(&rings::nesting(&infos));
    let mut taken: Vec<Option<Vec<Coord<f64>>>> =
        infos.iter_mut().map(|r| Some(std::mem::take(&mut r.coords))).collect();
    let polys: Vec<Polygon<f64>> = shells
        .iter()
        .zip(&holes)
        .map(|(&s, hs)| {
            let ext = LineString(taken[s].take().unwrap_or_default());
            let ints = hs.iter().map(|&h| LineString(taken[h].take().unwrap_or_default())).collect();
            Polygon::new(ext, ints)
        })
        .collect();
    let mut mp = MultiPolygon(polys);
    if !mp.is_valid() {
        let fixed = mp.union(&MultiPolygon::<f64>::new(vec![]));
        counts.repair("self-intersection fixed");
        mp = fixed;
        mp.0.retain(|p| p.exterior().0.len() >= 4);
        if mp.0.is_empty() {
            counts.skip("degenerate polygon");
            return None;
        }
    }
    Some(mp.orient(geo::orient::Direction::Default))
}

/// The rings without repeated points, degenerate ones dropped (and counted),
/// with their flags.
fn clean_rings(rings_in: Vec<(Vec<Coord<f64>>, bool)>, counts: &mut Counts) -> (Vec<RingInfo>, Vec<bool>) {
    let total = rings_in.len();
    let (infos, flags): (Vec<RingInfo>, Vec<bool>) = rings_in
        .into_iter()
        .map(|(mut r, f)| {
            r.dedup();
            (r, f)
        })
        .filter(|(r, _)| ring_ok(r))
        .map(|(r, f)| (RingInfo::new(r), f))
        .unzip();
    for _ in infos.len()..total {
        counts.repair("dropped degenerate ring");
    }
    (infos, flags)
}

/// Drops (and counts) the flagged rings that no other ring contains.
fn drop_orphan_inner_rings(infos: &mut Vec<RingInfo>, flags: &[bool], counts: &mut Counts) {
    let nest = rings::nesting(infos);
    let keep: Vec<bool> = nest.iter().zip(flags).map(|((depth, _), f)| !(*f && *depth == 0)).collect();
    let mut k = keep.iter();
    infos.retain(|_| *k.next().unwrap_or(&true));
    for _ in 0..keep.iter().filter(|k| !**k).count() {
        counts.repair("dropped inner ring without outer");
    }
}

/// The shells (rings of even depth) and the holes of each: holes attach to
/// their direct parent when that parent is a shell.
fn shells_and_holes(nest: &[(usize, Option<usize>)]) -> (Vec<usize>, Vec<Vec<usize>>) {
    let mut shell_of = vec![None; nest.len()];
    let mut shells: Vec<usize> = Vec::new();
    for (i, (depth, _)) in nest.iter().enumerate() {
        if depth % 2 == 0 {
            shell_of[i] = Some(shells.len());
            shells.push(i);
        }
    }
    let mut holes: Vec<Vec<usize>> = vec![Vec::new(); shells.len()];
    for (i, (depth, parent)) in nest.iter().enumerate() {
        if depth % 2 == 1 {
            match parent.and_then(|p| shell_of[p]) {
                Some(s) => holes[s].push(i),
                None => {
                    // Inconsistent nesting (crossing rings): keep as a shell,
                    // the overlay in `make_area` sorts it out.
                    shell_of[i] = Some(shells.len());
                    shells.push(i);
                    holes.push(Vec::new());
                }
            }
        }
    }
    (shells, holes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::Area;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    fn square(x0: f64, y0: f64, s: f64) -> Vec<Coord<f64>> {
        vec![c(x0, y0), c(x0 + s, y0), c(x0 + s, y0 + s), c(x0, y0 + s), c(x0, y0)]
    }

    #[test]
    fn nested_rings() {
        let mut counts = Counts::default();
        let mut inner = square(1.0, 1.0, 8.0);
        inner.reverse();
        let rings = vec![(square(3.0, 3.0, 4.0), false), (inner, false), (square(0.0, 0.0, 10.0), false)];
        let mp = make_area(rings, false, &mut counts).unwrap();
        assert_eq!(mp.0.len(), 2);
        assert!((mp.unsigned_area() - (100.0 - 64.0 + 16.0)).abs() < 1e-9);
        assert!(counts.repaired.is_empty());
        assert!(mp.signed_area() > 0.0);
    }

    #[test]
    fn bow_tie() {
        let mut counts = Counts::default();
        let r = vec![c(0.0, 0.0), c(2.0, 2.0), c(2.0, 0.0), c(0.0, 2.0), c(0.0, 0.0)];
        let mp = make_area(vec![(r, false)], false, &mut counts).unwrap();
        assert_eq!(mp.0.len(), 2);
        assert!((mp.unsigned_area() - 2.0).abs() < 1e-9);
        assert_eq!(counts.repaired.get("self-intersection fixed"), Some(&1));
    }
}
