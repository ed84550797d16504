//! The inputs of `landscaper demo` (`landscaper::demo::write_inputs`): the
//! same bytes on every call, a config that loads, a DEM and an OSM file that
//! the ingest readers take, with the expected size, extent, elevations and
//! objects per feature class.

use std::collections::BTreeMap;
use std::path::Path;

use geo::{Distance, Euclidean, Intersects};
use geo_types::{Coord, LineString, MultiPolygon, Polygon};
use landscaper::demo::{write_inputs, CONFIG_FILE, DEM_FILE, OSM_FILE, REGION_BBOX, SCALE};
use landscaper_ingest::dem::read_dem;
use landscaper_ingest::osm::{read_osm, OsmGeometry, OsmObject, ReadOptions};
use landscaper_ingest::proj::Crs;
use landscaper_ingest::{run, IngestParams};
use landscaper_model::config::Region;
use landscaper_model::{Config, NoProgress};

/// Objects per default feature class (for path classes: the lines that make
/// up the class's one buffered area).
const EXPECTED: [(&str, u64); 10] = [
    ("water", 1),
    ("sea", 0),
    ("forest", 2),
    ("grass", 5),
    ("residential", 1),
    ("buildings", 72),
    ("roads", 6),
    ("paths", 3),
    ("waterways", 2),
    ("railways", 2),
];

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn writes_identical_bytes_every_time() {
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let nested = b.path().join("some/new/dir");
    assert_eq!(write_inputs(a.path()).unwrap(), a.path().join(CONFIG_FILE));
    assert_eq!(write_inputs(&nested).unwrap(), nested.join(CONFIG_FILE));
    let first: Vec<Vec<u8>> = [DEM_FILE, OSM_FILE, CONFIG_FILE].iter().map(|f| read(a.path(), f)).collect();
    // Again into the same directory (replacing the files), and into another.
    write_inputs(a.path()).unwrap();
    for (f, bytes) in [DEM_FILE, OSM_FILE, CONFIG_FILE].iter().zip(&first) {
        assert!(!bytes.is_empty(), "{f} is empty");
        assert!(read(a.path(), f) == *bytes, "{f} differs when written again");
        assert!(read(&nested, f) == *bytes, "{f} differs in another directory");
    }
    let mut names: Vec<_> = std::fs::read_dir(a.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    names.sort();
    assert_eq!(names, [CONFIG_FILE, OSM_FILE, DEM_FILE], "exactly three files");
}

#[test]
fn config_loads_and_names_its_inputs() {
    let dir = tempfile::tempdir().unwrap();
    let path = write_inputs(dir.path()).unwrap();
    let cfg = Config::load(&path).unwrap();
    assert_eq!(cfg.name(), "demo");
    assert_eq!(cfg.region, Region::Bbox(REGION_BBOX));
    assert_eq!(cfg.scale, SCALE);
    assert!((1.5..=2.0).contains(&cfg.vertical_exaggeration));
    assert_eq!(cfg.inputs.dem, [dir.path().join(DEM_FILE)]);
    assert_eq!(cfg.inputs.osm, [dir.path().join(OSM_FILE)]);
    assert!(cfg.inputs.dem.iter().chain(&cfg.inputs.osm).all(|f| f.is_file()));
    // Relative paths: the directory can move.
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains(&format!("\"{DEM_FILE}\"")) && text.contains(&format!("\"{OSM_FILE}\"")), "{text}");
    // The default feature classes, all of which the demo uses.
    let names: Vec<&str> = cfg.features.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, EXPECTED.map(|(n, _)| n));
}

#[test]
fn dem_reads_with_the_expected_lattice_and_elevations() {
    let dir = tempfile::tempdir().unwrap();
    write_inputs(dir.path()).unwrap();
    let r = read_dem(&dir.path().join(DEM_FILE)).unwrap();
    assert_eq!((r.width, r.height), (251, 133));
    assert_eq!(r.crs, Crs::Geographic);
    let step = 1.0 / 7200.0;
    let t = r.transform;
    assert!((t.dx - step).abs() < 1e-15 && (t.dy + step).abs() < 1e-15, "{t:?}");
    // PixelIsArea: the first centre is half a pixel inside the west and north edges.
    assert!((t.origin_x - (57448.5 / 7200.0)).abs() < 1e-12, "{t:?}");
    assert!((t.origin_y - (335572.5 / 7200.0)).abs() < 1e-12, "{t:?}");
    // Pixel centres cover the region and seven to eight pixels more on every side.
    let [x0, y0, x1, y1] = r.bounds();
    let [w, s, e, n] = REGION_BBOX;
    for (margin, side) in [(w - x0, "west"), (s - y0, "south"), (x1 - e, "east"), (y1 - n, "north")] {
        assert!(margin > 7.0 * step && margin < 8.0 * step, "{side} margin {} pixels", margin / step);
    }
    assert_eq!(r.nodata_count(), 0);
    let (lo, hi) = r.min_max().unwrap();
    assert!((880.0..900.0).contains(&lo), "valley floor at {lo} m");
    assert!((1350.0..1500.0).contains(&hi), "highest point {hi} m");
    // The lake is flat: its surface level is the most common elevation.
    let mut counts: BTreeMap<u32, usize> = BTreeMap::new();
    for v in &r.data {
        *counts.entry(v.to_bits()).or_default() += 1;
    }
    let (level, n) = counts.iter().max_by_key(|(_, n)| **n).unwrap();
    assert!(*n > 100, "{n} samples at the lake level");
    assert!((1000.0..1200.0).contains(&f32::from_bits(*level)), "lake at {} m", f32::from_bits(*level));
}

/// Lon/lat to metres east and north of the region's south-west corner.
fn local(c: Coord<f64>) -> Coord<f64> {
    Coord { x: (c.x - REGION_BBOX[0]) * 76_624.42, y: (c.y - REGION_BBOX[1]) * 111_163.0 }
}

fn local_polygon(p: &Polygon<f64>) -> Polygon<f64> {
    let ring = |r: &LineString<f64>| LineString::new(r.coords().map(|c| local(*c)).collect());
    Polygon::new(ring(p.exterior()), p.interiors().iter().map(ring).collect())
}

fn areas(objects: &[OsmObject], key: &str) -> Vec<MultiPolygon<f64>> {
    objects
        .iter()
        .filter(|o| o.tag(key).is_some())
        .filter_map(|o| match &o.geometry {
            OsmGeometry::Area(mp) => Some(MultiPolygon(mp.0.iter().map(local_polygon).collect())),
            _ => None,
        })
        .collect()
}

#[test]
fn osm_reads_cleanly_and_houses_stand_apart() {
    let dir = tempfile::tempdir().unwrap();
    write_inputs(dir.path()).unwrap();
    let (objects, stats) = read_osm(&dir.path().join(OSM_FILE), &ReadOptions::default()).unwrap();
    assert_eq!(stats.relations, 1, "{stats:?}");
    assert!(stats.skipped.is_empty() && stats.repaired.is_empty(), "{stats:?}");
    // Every way but the forest's two untagged outer ways, and the relation.
    assert_eq!(stats.kept, stats.ways - 2 + 1, "{stats:?}");
    let forest = objects.iter().find(|o| o.id.kind == landscaper_ingest::osm::ObjKind::Relation).unwrap();
    let OsmGeometry::Area(mp) = &forest.geometry else { panic!("the forest relation is not an area") };
    assert_eq!((mp.0.len(), mp.0[0].interiors().len()), (1, 1), "one outer ring with a clearing");

    // Houses overlap neither each other nor any road, track or path.
    let houses = areas(&objects, "building");
    assert!((30..=80).contains(&houses.len()), "{} houses", houses.len());
    assert!(houses.iter().any(|h| h.0[0].exterior().0.len() == 7), "some houses are L-shaped");
    for (i, a) in houses.iter().enumerate() {
        for b in &houses[i + 1..] {
            assert!(!a.intersects(b), "houses overlap: {a:?} {b:?}");
        }
    }
    // Lines with half their printed width at 1:10000 (at least 0.25 mm).
    let lines: Vec<(LineString<f64>, f64)> = objects
        .iter()
        .filter_map(|o| match &o.geometry {
            OsmGeometry::Line(l) => {
                let half = match o.tag("highway").or(o.tag("waterway")) {
                    Some("secondary") => 5.0,
                    Some("river") => 7.5,
                    Some("residential") => 3.0,
                    _ => 2.5,
                };
                Some((LineString::new(l.coords().map(|c| local(*c)).collect()), half))
            }
            _ => None,
        })
        .collect();
    assert_eq!(lines.len(), 14, "river, stream, railway (3 ways), road, 4 streets, track, path (3 ways)");
    for h in &houses {
        for (l, half) in &lines {
            let d = Euclidean.distance(l, &h.0[0]);
            assert!(d > half + 1.0, "a house is {d:.1} m from a line's centre");
        }
    }
    // Everything inside the region or crossing its edge.
    let region = Polygon::new(
        LineString::from(vec![(0.0, 0.0), (2498.0, 0.0), (2498.0, 1800.0), (0.0, 1800.0), (0.0, 0.0)]),
        vec![],
    );
    for o in &objects {
        let touches = match &o.geometry {
            OsmGeometry::Area(mp) => MultiPolygon(mp.0.iter().map(local_polygon).collect()).intersects(&region),
            OsmGeometry::Line(l) => LineString::new(l.coords().map(|c| local(*c)).collect()).intersects(&region),
            OsmGeometry::Point(_) => false,
        };
        assert!(touches, "{} is outside the region", o.id);
    }
}

#[test]
fn ingest_classifies_every_default_class() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = Config::load(&write_inputs(dir.path()).unwrap()).unwrap();
    let out = run(&IngestParams::from_config(&cfg), &NoProgress).unwrap();
    let s = &out.summary;
    assert_eq!(s.dem_size, [251, 133]);
    assert!(s.osm_issues.is_empty(), "{:?}", s.osm_issues);
    let [w, h] = s.model_size_mm;
    assert!((245.0..255.0).contains(&w) && (178.0..188.0).contains(&h), "model {w} x {h} mm");
    assert!(s.elevation_m[0] > 880.0 && s.elevation_m[1] < 1500.0, "{:?}", s.elevation_m);
    let got: BTreeMap<&str, u64> = s.classes.iter().map(|(k, c)| (k.as_str(), c.sources)).collect();
    let want: BTreeMap<&str, u64> = EXPECTED.into_iter().collect();
    assert_eq!(got, want);
    for (name, c) in s.classes.iter().filter(|(n, _)| *n != "sea") {
        let tunnel = name == "railways";
        let skipped: Vec<_> =
            c.skipped.iter().filter(|(k, _)| !(tunnel && *k == landscaper_ingest::UNDERGROUND)).collect();
        assert!(skipped.is_empty(), "{name}: {:?}", c.skipped);
        assert!(c.areas > 0 && c.area_mm2 > 0.0, "{name}: {c:?}");
    }
    // The railway's tunnel is left out; the footbridge's deck is cut out of the river.
    assert_eq!(s.classes["railways"].skipped[landscaper_ingest::UNDERGROUND], 1);
    assert_eq!(s.classes["waterways"].under_decks, 1);
    assert_eq!(s.classes["sea"].areas, 0, "the demo has no sea");
}
