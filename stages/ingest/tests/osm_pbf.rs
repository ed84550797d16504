//! PBF reading on the shared extracts: geometry validity, determinism,
//! bbox and tag filtering, points, and agreement with the XML reader.

mod common_osm;

use common_osm::{data_file, has, osmium_available, read_all};
use geo::{Area, BoundingRect, Validation, Winding};
use landscaper_ingest::osm::{read_osm, ObjKind, OsmGeometry, OsmId, ReadOptions};

const FILES: [&str; 2] = ["andorra/andorra.osm.pbf", "bayreuth/north-bayreuth.osm.pbf"];

#[test]
fn areas_are_valid_and_oriented() {
    for f in FILES {
        let Some(path) = data_file(f) else { continue };
        let (objs, stats) = read_all(&path);
        assert_eq!(stats.kept as usize, objs.len());
        let mut areas = 0;
        for o in &objs {
            match &o.geometry {
                OsmGeometry::Area(mp) => {
                    areas += 1;
                    assert!(!mp.0.is_empty(), "{}: empty area", o.id);
                    assert!(mp.is_valid(), "{}: invalid area", o.id);
                    assert!(mp.unsigned_area() > 0.0, "{}", o.id);
                    for p in mp {
                        assert!(p.exterior().is_ccw(), "{}: outer ring not CCW", o.id);
                        assert!(p.interiors().iter().all(|h| h.is_cw()), "{}: hole not CW", o.id);
                    }
                }
                OsmGeometry::Line(l) => assert!(l.0.len() >= 2, "{}", o.id),
                OsmGeometry::Point(_) => panic!("no points unless asked"),
            }
            assert!(o.tags.windows(2).all(|w| w[0].0 <= w[1].0), "{}: tags not sorted", o.id);
            assert!(!o.tags.is_empty(), "{}: untagged object", o.id);
        }
        assert!(areas > 500, "{f}: only {areas} areas");
        assert!(objs.windows(2).all(|w| w[0].id < w[1].id), "{f}: not sorted by id");
    }
}

#[test]
fn output_does_not_depend_on_thread_count() {
    let Some(path) = data_file(FILES[1]) else {
        return;
    };
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
    let four = rayon::ThreadPoolBuilder::new().num_threads(4).build().unwrap();
    let a = one.install(|| read_all(&path));
    let b = four.install(|| read_all(&path));
    assert!(a.0 == b.0, "objects differ between 1 and 4 threads");
    assert_eq!(a.1, b.1);
}

#[test]
fn bbox_filter() {
    let Some(path) = data_file(FILES[0]) else {
        return;
    };
    let (all, _) = read_all(&path);
    // A small box around Andorra la Vella.
    let bbox = [1.50, 42.49, 1.54, 42.52];
    let opts = ReadOptions { bbox, ..ReadOptions::default() };
    let (some, stats) = read_osm(&path, &opts).unwrap();
    assert!(!some.is_empty() && some.len() < all.len() / 2, "{} of {}", some.len(), all.len());
    let expected: Vec<OsmId> = all
        .iter()
        .filter(|o| {
            let r = match &o.geometry {
                OsmGeometry::Area(a) => a.bounding_rect().unwrap(),
                OsmGeometry::Line(l) => l.bounding_rect().unwrap(),
                OsmGeometry::Point(p) => p.bounding_rect(),
            };
            r.min().x <= bbox[2] && r.max().x >= bbox[0] && r.min().y <= bbox[3] && r.max().y >= bbox[1]
        })
        .map(|o| o.id)
        .collect();
    let got: Vec<OsmId> = some.iter().map(|o| o.id).collect();
    assert_eq!(got, expected);
    assert_eq!(stats.skipped["outside region"] as usize, all.len() - some.len());
}

#[test]
fn tag_filter_and_old_style_multipolygons() {
    let Some(path) = data_file(FILES[0]) else {
        return;
    };
    let water = |t: &[(&str, &str)]| t.contains(&("natural", "water"));
    let opts = ReadOptions { wanted: &water, ..ReadOptions::default() };
    let (objs, _) = read_osm(&path, &opts).unwrap();
    assert_eq!(objs.len(), 82);
    assert!(objs.iter().all(|o| has(o, "natural", "water")));
    // relation/1477177 is an old-style multipolygon: the relation has only
    // type=multipolygon, its outer way/104330539 has natural=water.
    let rel = OsmId { kind: ObjKind::Relation, id: 1_477_177 };
    let way = OsmId { kind: ObjKind::Way, id: 104_330_539 };
    assert!(objs.iter().any(|o| o.id == rel));
    assert!(!objs.iter().any(|o| o.id == way));
}

#[test]
fn points() {
    let Some(path) = data_file(FILES[0]) else {
        return;
    };
    let peaks = |t: &[(&str, &str)]| t.contains(&("natural", "peak"));
    let (all, _) = read_osm(&path, &ReadOptions { wanted: &peaks, points: true, ..ReadOptions::default() }).unwrap();
    // The extract's nominal bbox (some nodes of cut ways lie outside it).
    let opts = ReadOptions { wanted: &peaks, points: true, bbox: [1.422, 42.435, 1.780, 42.657] };
    let (objs, stats) = read_osm(&path, &opts).unwrap();
    assert!(objs.len() > 10, "{} peaks", objs.len());
    for o in &objs {
        assert_eq!(o.id.kind, ObjKind::Node);
        let OsmGeometry::Point(p) = o.geometry else { panic!() };
        assert!((1.422..=1.780).contains(&p.x()) && (42.435..=42.657).contains(&p.y()), "{p:?}");
    }
    let outside = stats.skipped.get("outside region").copied().unwrap_or(0);
    assert_eq!(objs.len() as u64 + outside, all.len() as u64);
}

/// The same extract as PBF and as OSM XML (converted with osmium) gives the
/// same objects.
#[test]
fn pbf_and_xml_agree() {
    let Some(path) = data_file(FILES[0]) else {
        return;
    };
    if !osmium_available() {
        landscaper_model::skip("osmium is not on PATH (apt-get install osmium-tool)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let xml = dir.path().join("andorra.osm");
    let status = std::process::Command::new("osmium").args(["cat", "-O", "-o"]).arg(&xml).arg(&path).status().unwrap();
    assert!(status.success());
    let opts = ReadOptions { points: true, ..ReadOptions::default() };
    let (a, sa) = read_osm(&path, &opts).unwrap();
    let (b, sb) = read_osm(&xml, &opts).unwrap();
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(x.id, y.id);
        assert_eq!(x.tags, y.tags, "{}", x.id);
        // Coordinates: PBF has 1e-7 deg granularity, XML 7 decimals.
        let (ca, cb) = (coords(&x.geometry), coords(&y.geometry));
        assert_eq!(ca.len(), cb.len(), "{}", x.id);
        for (p, q) in ca.iter().zip(&cb) {
            assert!((p.0 - q.0).abs() < 1e-9 && (p.1 - q.1).abs() < 1e-9, "{}", x.id);
        }
    }
    assert_eq!(sa, sb);
}

fn coords(g: &OsmGeometry) -> Vec<(f64, f64)> {
    use geo::CoordsIter;
    match g {
        OsmGeometry::Point(p) => vec![(p.x(), p.y())],
        OsmGeometry::Line(l) => l.coords_iter().map(|c| (c.x, c.y)).collect(),
        OsmGeometry::Area(a) => a.coords_iter().map(|c| (c.x, c.y)).collect(),
    }
}
