//! Bridges keep their deck over what passes under them, and a path class
//! is one closed network (dual carriageways merge). A hand-written OSM file
//! over the real Andorra DEM.

mod common_data;

use std::path::Path;

use common_data::data_file;
use geo::{Area, BooleanOps, Intersects};
use geo_types::{Coord, MultiPolygon, Rect};
use landscaper_ingest::Ingested;
use landscaper_model::{Config, NoProgress};

/// A river east–west at 42.505° N; a road bridge (`bridge=yes`, no layer
/// tag) crosses it at 1.510° E and a plain road at 1.506° E; a dual
/// carriageway (two one-way streets 20 m apart, 6 m wide each) at 42.512° N.
const OSM: &str = include_str!("fixtures/osm/bridges.osm");

fn ingest(dem: &Path, dir: &Path, osm: &str) -> Ingested {
    let path = dir.join("ways.osm");
    std::fs::write(&path, osm).unwrap();
    let text = format!(
        r#"{{ "region": {{ "bbox": [1.50, 42.50, 1.52, 42.515] }}, "scale": 10000,
             "inputs": {{ "dem": [{:?}], "osm": [{:?}] }} }}"#,
        dem.display().to_string(),
        path.display().to_string()
    );
    let cfg = Config::parse(&text, Path::new("m.json")).unwrap();
    landscaper_ingest::run(&landscaper_ingest::IngestParams::from_config(&cfg), &NoProgress).unwrap()
}

fn class(i: &Ingested, name: &str) -> MultiPolygon<f64> {
    let ci = i.terrain.classes.iter().position(|c| c == name).unwrap();
    MultiPolygon(i.terrain.features.iter().filter(|f| f.class as usize == ci).flat_map(|f| f.area.0.clone()).collect())
}

/// The model box around a lon/lat point, ± `r` mm.
fn around(i: &Ingested, lon: f64, lat: f64, r: f64) -> MultiPolygon<f64> {
    let crs = landscaper_ingest::proj::Crs::parse(&i.summary.crs[..10]).unwrap();
    let (x, y) = crs.from_lonlat(lon, lat);
    let [x, y] = i.terrain.frame.to_model(x, y);
    MultiPolygon(vec![Rect::new(Coord { x: x - r, y: y - r }, Coord { x: x + r, y: y + r }).to_polygon()])
}

#[test]
fn a_bridge_deck_is_cut_out_of_the_river_and_a_plain_crossing_is_not() {
    let Some(dem) = data_file("andorra/N42E001.hgt") else { return };
    let dir = tempfile::tempdir().unwrap();
    let i = ingest(&dem, dir.path(), OSM);
    let (river, roads) = (class(&i, "waterways"), class(&i, "roads"));
    let at_bridge = around(&i, 1.5100, 42.5050, 3.0);
    let at_ford = around(&i, 1.5060, 42.5050, 3.0);
    let overlap = |a: &MultiPolygon<f64>| river.intersection(&roads).intersection(a).unsigned_area();
    assert!(overlap(&at_bridge) < 1e-6, "under the bridge: {} mm²", overlap(&at_bridge));
    // The river (15 m: 1.5 mm) meets the road (1.2 mm) at the ford: about 1.8 mm².
    assert!(overlap(&at_ford) > 1.5, "at the ford: {} mm²", overlap(&at_ford));
    // The deck is whole: the road's area at the bridge is as at the ford.
    let (a, b) = (roads.intersection(&at_bridge).unsigned_area(), roads.intersection(&at_ford).unsigned_area());
    assert!((a - b).abs() < 1e-3, "{a} vs {b}");
    assert_eq!(i.summary.classes["waterways"].under_decks, 1);
    // The river still runs on both sides of the deck.
    assert!(river.intersects(&around(&i, 1.5095, 42.5050, 0.1)) && river.intersects(&around(&i, 1.5105, 42.5050, 0.1)));
    // Tagged `layer=-1`, the road passes under the river instead: nothing is cut.
    let under = OSM.replace(r#"<tag k="bridge" v="yes"/>"#, r#"<tag k="bridge" v="yes"/><tag k="layer" v="-1"/>"#);
    let i = ingest(&dem, dir.path(), &under);
    assert_eq!(i.summary.classes["waterways"].under_decks, 0);
}

#[test]
fn a_dual_carriageway_merges_into_one_road() {
    let Some(dem) = data_file("andorra/N42E001.hgt") else { return };
    let dir = tempfile::tempdir().unwrap();
    let i = ingest(&dem, dir.path(), OSM);
    let roads = class(&i, "roads");
    let band = around(&i, 1.5100, 42.51209, 4.0);
    let here = roads.intersection(&band);
    // Two outlines of 1.36 mm (0.8 mm × 1.2 for a residential street, plus
    // the 0.4 mm clearance) 2 mm apart: the 0.64 mm gap between them is
    // narrower than the minimum outline (1.2 mm), so it fills: one strip
    // 3.36 mm wide.
    assert_eq!(here.0.len(), 1, "{:?}", here.0.len());
    assert!(here.0[0].interiors().is_empty());
    // (the strip crosses the 8 mm box, turned by the grid convergence of about 1°)
    let width = here.unsigned_area() / 8.0;
    assert!((width - 3.36).abs() < 0.02, "{width} mm");
}

#[test]
fn a_river_mapped_as_an_area_drops_its_centreline_there_and_follows_the_terrain() {
    let Some(dem) = data_file("andorra/N42E001.hgt") else { return };
    let dir = tempfile::tempdir().unwrap();
    // The river's banks from 1.513° E to past the region's east edge (1.52°).
    let bank = r#"  <node id="20" lat="42.5047" lon="1.5130"/> <node id="21" lat="42.5047" lon="1.5180"/>
  <node id="22" lat="42.5053" lon="1.5180"/> <node id="23" lat="42.5053" lon="1.5130"/>
  <way id="110"><nd ref="20"/><nd ref="21"/><nd ref="22"/><nd ref="23"/><nd ref="20"/><tag k="waterway" v="riverbank"/></way>
</osm>"#;
    let i = ingest(&dem, dir.path(), &OSM.replace("</osm>", bank));
    let (river, water) = (class(&i, "waterways"), class(&i, "water"));
    assert!(water.unsigned_area() > 10.0, "the river's area");
    // Inside the banks no centreline: only its round end pokes in (half its
    // 1.68 mm outline: 1.28 mm for a river plus the clearance).
    let inside = river.intersection(&water).unsigned_area();
    assert!(inside < 0.84 * 1.68, "{inside} mm² of centreline inside the river's area");
    assert!(river.intersects(&around(&i, 1.5080, 42.5050, 0.1)), "the centreline upstream stays");
    assert!(!river.intersects(&around(&i, 1.5150, 42.5050, 0.5)));
    assert_eq!(i.summary.levelled, 0, "a river is not laid flat");
}
