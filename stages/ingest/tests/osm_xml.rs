//! OSM XML reading and geometry assembly on hand-written fixtures with known
//! answers (see the comments in `tests/fixtures/osm/*.osm`).

mod common_osm;

use common_osm::{fixture, has, read_all};
use geo::{Area, Validation, Winding};
use landscaper_ingest::osm::{read_osm, ObjKind, OsmError, OsmGeometry, OsmId, OsmObject, ReadOptions};

fn find(objs: &[OsmObject], kind: ObjKind, id: i64) -> Option<&OsmObject> {
    objs.iter().find(|o| o.id == OsmId { kind, id })
}

fn area_of(objs: &[OsmObject], kind: ObjKind, id: i64) -> &geo_types::MultiPolygon<f64> {
    match find(objs, kind, id).map(|o| &o.geometry) {
        Some(OsmGeometry::Area(mp)) => mp,
        other => panic!("{kind:?} {id}: expected an area, got {other:?}"),
    }
}

/// Asserts validity and orientation: outer rings CCW, holes CW.
fn check_valid(mp: &geo_types::MultiPolygon<f64>) {
    assert!(mp.is_valid(), "invalid multipolygon {mp:?}");
    for p in mp {
        assert!(p.exterior().is_ccw(), "outer ring not CCW");
        for h in p.interiors() {
            assert!(h.is_cw(), "hole not CW");
        }
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn multipolygon_cases() {
    let (objs, stats) = read_all(&fixture("multipolygons.osm"));
    let rel = ObjKind::Relation;

    // A: three unordered, mixed-direction outer ways.
    let a = area_of(&objs, rel, 100);
    check_valid(a);
    assert_eq!(a.0.len(), 1);
    assert_eq!(a.0[0].interiors().len(), 0);
    assert!(close(a.unsigned_area(), 1.0, 1e-12), "{}", a.unsigned_area());
    assert_eq!(a.0[0].exterior().0.len(), 5);

    // B: lake / island / pond.
    let b = area_of(&objs, rel, 101);
    check_valid(b);
    assert_eq!(b.0.len(), 2, "lake with hole + pond");
    let holes: usize = b.0.iter().map(|p| p.interiors().len()).sum();
    assert_eq!(holes, 1);
    assert!(close(b.unsigned_area(), 13.0, 1e-12), "{}", b.unsigned_area());

    // C: missing member, present members still close.
    let c = area_of(&objs, rel, 102);
    check_valid(c);
    assert_eq!(c.0.len(), 1);
    assert_eq!(c.0[0].interiors().len(), 1);
    assert!(close(c.unsigned_area(), 0.75, 1e-12));
    // C2, C3: missing members, nothing closed / only an orphan inner.
    assert!(find(&objs, rel, 103).is_none());
    assert!(find(&objs, rel, 104).is_none());

    // D: tiny gap closed.
    let d = area_of(&objs, rel, 105);
    check_valid(d);
    assert_eq!(d.0.len(), 1);
    assert!(close(d.unsigned_area(), 1.0 + 5e-8, 1e-12), "{}", d.unsigned_area());
    // E: big gap, dropped.
    assert!(find(&objs, rel, 106).is_none());

    // F: old-style multipolygon.
    let f = find(&objs, rel, 107).expect("old-style relation/107");
    assert_eq!(f.tag("natural"), Some("wood"));
    assert_eq!(f.tag("type"), Some("multipolygon"));
    assert_eq!(f.tag("source"), None, "bookkeeping tags are not inherited");
    let fa = area_of(&objs, rel, 107);
    check_valid(fa);
    assert_eq!(fa.0[0].interiors().len(), 1);
    assert!(close(fa.unsigned_area(), 3.0, 1e-12));
    assert!(
        find(&objs, ObjKind::Way, 60).is_none(),
        "the outer way of an old-style multipolygon is not an area of its own"
    );

    // Exactly these objects: the member ways are untagged.
    let ids: Vec<String> = objs.iter().map(|o| o.id.to_string()).collect();
    assert_eq!(ids, ["relation/100", "relation/101", "relation/102", "relation/105", "relation/107"]);

    assert_eq!(stats.nodes, 48);
    assert_eq!(stats.ways, 17);
    assert_eq!(stats.relations, 8);
    assert_eq!(stats.kept, 5);
    assert_eq!(stats.skipped.get("missing member way"), Some(&2), "{stats:?}");
    assert_eq!(stats.skipped.get("unclosed ring"), Some(&1), "{stats:?}");
    assert_eq!(stats.repaired.get("closed gap"), Some(&1), "{stats:?}");
    assert_eq!(stats.repaired.get("assembled from members present"), Some(&1));
    assert_eq!(stats.skipped.values().sum::<u64>(), 3, "{stats:?}");
    assert_eq!(stats.repaired.get("self-intersection fixed"), None, "{stats:?}");
}

#[test]
fn way_cases() {
    let opts = ReadOptions { points: true, ..ReadOptions::default() };
    let (objs, stats) = read_osm(&fixture("ways.osm"), &opts).unwrap();
    let way = ObjKind::Way;

    // Bow-tie: fixed into two triangles.
    let bow = area_of(&objs, way, 1);
    check_valid(bow);
    assert_eq!(bow.0.len(), 2);
    assert!(close(bow.unsigned_area(), 2.0, 1e-12));
    for p in bow {
        assert!(close(p.unsigned_area(), 1.0, 1e-12));
        assert_eq!(p.exterior().0.len(), 4, "a triangle");
    }
    assert_eq!(stats.repaired.get("self-intersection fixed"), Some(&1));

    // Closed highway: a line; with area=yes: an area.
    match &find(&objs, way, 2).unwrap().geometry {
        OsmGeometry::Line(l) => assert_eq!(l.0.len(), 5),
        g => panic!("closed highway must be a line, got {g:?}"),
    }
    let ped = area_of(&objs, way, 3);
    check_valid(ped);
    assert!(close(ped.unsigned_area(), 1.0, 1e-12));

    match &find(&objs, way, 4).unwrap().geometry {
        OsmGeometry::Line(l) => assert_eq!(l.0.len(), 3),
        g => panic!("{g:?}"),
    }
    match &find(&objs, way, 5).unwrap().geometry {
        OsmGeometry::Line(l) => assert_eq!(l.0.len(), 2, "the missing node is left out"),
        g => panic!("{g:?}"),
    }
    assert!(find(&objs, way, 6).is_none());
    assert!(find(&objs, way, 7).is_none());
    assert!(matches!(find(&objs, way, 8).unwrap().geometry, OsmGeometry::Line(_)));
    assert!(find(&objs, way, 9).is_none(), "untagged");
    assert!(matches!(find(&objs, way, 10).unwrap().geometry, OsmGeometry::Line(_)));
    let farm = find(&objs, way, 13).unwrap();
    assert_eq!(farm.tag("name"), Some("Fish & Chips field"));
    assert_eq!(farm.tags[0].0, "landuse", "tags sorted by key");

    let bench = find(&objs, ObjKind::Node, 500).expect("point");
    assert_eq!(bench.geometry, OsmGeometry::Point(geo_types::Point::new(7.5, 0.25)));
    assert_eq!(stats.skipped.get("missing nodes"), Some(&2), "{stats:?}");
    assert_eq!(objs.len(), 9);
    assert_eq!(stats.kept, 9);
    assert!(objs.windows(2).all(|w| w[0].id < w[1].id), "sorted by id");

    // Without points, no node objects.
    let (objs, _) = read_all(&fixture("ways.osm"));
    assert!(objs.iter().all(|o| o.id.kind != ObjKind::Node));
}

#[test]
fn bbox_keeps_touching_and_containing_objects() {
    // A box inside the roundabout's square, touching no node at all.
    let opts = ReadOptions { bbox: [3.2, 0.2, 3.4, 0.4], ..ReadOptions::default() };
    let (objs, stats) = read_osm(&fixture("ways.osm"), &opts).unwrap();
    let ids: Vec<String> = objs.iter().map(|o| o.id.to_string()).collect();
    assert_eq!(ids, ["way/2", "way/13"]);
    assert_eq!(stats.skipped.get("outside region"), Some(&6), "{stats:?}");
}

#[test]
fn tag_filter_is_applied() {
    let only_buildings = |t: &[(&str, &str)]| t.iter().any(|(k, _)| *k == "building");
    let opts = ReadOptions { wanted: &only_buildings, ..ReadOptions::default() };
    let (objs, stats) = read_osm(&fixture("ways.osm"), &opts).unwrap();
    let ids: Vec<String> = objs.iter().map(|o| o.id.to_string()).collect();
    assert_eq!(ids, ["way/1"]);
    assert_eq!(stats.skipped.get("missing nodes"), Some(&1), "way/6 only");

    // Old-style multipolygons are asked with their outer way's tags.
    let wood = |t: &[(&str, &str)]| t.contains(&("natural", "wood"));
    let opts = ReadOptions { wanted: &wood, ..ReadOptions::default() };
    let (objs, _) = read_osm(&fixture("multipolygons.osm"), &opts).unwrap();
    let ids: Vec<String> = objs.iter().map(|o| o.id.to_string()).collect();
    assert_eq!(ids, ["relation/107"]);
}

#[test]
fn gzip_and_errors() {
    use std::io::Write;
    let dir = tempfile::tempdir().unwrap();
    let xml = std::fs::read(fixture("multipolygons.osm")).unwrap();
    let gz = dir.path().join("m.osm.gz");
    let mut enc = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    enc.write_all(&xml).unwrap();
    std::fs::write(&gz, enc.finish().unwrap()).unwrap();
    assert_eq!(read_all(&gz).0, read_all(&fixture("multipolygons.osm")).0);

    let missing = dir.path().join("nope.osm.pbf");
    let e = read_osm(&missing, &ReadOptions::default()).unwrap_err();
    assert!(matches!(e, OsmError::Io { .. }));
    assert!(e.to_string().contains("nope.osm.pbf"), "{e}");

    let trunc = dir.path().join("t.osm");
    std::fs::write(&trunc, &xml[..xml.len() / 2]).unwrap();
    let e = read_osm(&trunc, &ReadOptions::default()).unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, OsmError::Xml { .. }), "{msg}");
    assert!(msg.contains("t.osm") && msg.contains("malformed OSM XML"), "{msg}");

    let html = dir.path().join("page.osm");
    std::fs::write(&html, "<html><body>404</body></html>").unwrap();
    let msg = read_osm(&html, &ReadOptions::default()).unwrap_err().to_string();
    assert!(msg.contains("root element is <html>"), "{msg}");

    let junk = dir.path().join("junk.bin");
    std::fs::write(&junk, b"\x00\x01junk").unwrap();
    let e = read_osm(&junk, &ReadOptions::default()).unwrap_err();
    assert!(matches!(e, OsmError::UnknownFormat { .. }), "{e}");
}

#[test]
fn osm_id_display_and_order() {
    let w = OsmId { kind: ObjKind::Way, id: 123 };
    assert_eq!(w.to_string(), "way/123");
    let n = OsmId { kind: ObjKind::Node, id: 999 };
    assert!(n < w);
    let json = serde_json::to_string(&w).unwrap();
    assert_eq!(serde_json::from_str::<OsmId>(&json).unwrap(), w);
    let _ = has;
}
