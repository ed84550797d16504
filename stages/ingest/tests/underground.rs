//! Tunnels, culverts and covered ways are left out of their classes by
//! default and counted; a class with `underground: true` keeps them. A
//! hand-written OSM file over the real Andorra DEM.

mod common_data;

use std::path::Path;

use common_data::data_file;
use geo::Area;
use landscaper_model::{Config, NoProgress};

/// Six ways running east–west at 200 m intervals across the region, each
/// 0.01° (about 820 m) long.
const OSM: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<osm version="0.6">
  <node id="1" lat="42.5020" lon="1.5050"/> <node id="2" lat="42.5020" lon="1.5150"/>
  <node id="3" lat="42.5040" lon="1.5050"/> <node id="4" lat="42.5040" lon="1.5150"/>
  <node id="5" lat="42.5060" lon="1.5050"/> <node id="6" lat="42.5060" lon="1.5150"/>
  <node id="7" lat="42.5080" lon="1.5050"/> <node id="8" lat="42.5080" lon="1.5150"/>
  <node id="9" lat="42.5100" lon="1.5050"/> <node id="10" lat="42.5100" lon="1.5150"/>
  <node id="11" lat="42.5120" lon="1.5050"/> <node id="12" lat="42.5120" lon="1.5150"/>
  <way id="100"><nd ref="1"/><nd ref="2"/><tag k="highway" v="residential"/></way>
  <way id="101"><nd ref="3"/><nd ref="4"/><tag k="highway" v="residential"/><tag k="tunnel" v="yes"/><tag k="layer" v="-1"/></way>
  <way id="102"><nd ref="5"/><nd ref="6"/><tag k="highway" v="residential"/><tag k="tunnel" v="no"/></way>
  <way id="103"><nd ref="7"/><nd ref="8"/><tag k="waterway" v="stream"/><tag k="tunnel" v="culvert"/></way>
  <way id="104"><nd ref="9"/><nd ref="10"/><tag k="railway" v="rail"/><tag k="tunnel" v="yes"/><tag k="layer" v="-2"/></way>
  <way id="105"><nd ref="11"/><nd ref="12"/><tag k="highway" v="footway"/><tag k="covered" v="yes"/></way>
</osm>
"#;

/// Ingests the OSM above over `dem` with the default classes, `extra` added
/// to the config.
fn ingest(dem: &Path, dir: &Path, extra: &str) -> landscaper_ingest::Ingested {
    let osm = dir.join("ways.osm");
    std::fs::write(&osm, OSM).unwrap();
    let text = format!(
        r#"{{ "region": {{ "bbox": [1.50, 42.50, 1.52, 42.515] }}, "scale": 10000, {extra}
             "inputs": {{ "dem": [{:?}], "osm": [{:?}] }} }}"#,
        dem.display().to_string(),
        osm.display().to_string()
    );
    let cfg = Config::parse(&text, Path::new("m.json")).unwrap();
    landscaper_ingest::run(&landscaper_ingest::IngestParams::from_config(&cfg), &NoProgress).unwrap()
}

/// The total area (mm²) of the features of class `name`.
fn area(i: &landscaper_ingest::Ingested, name: &str) -> f64 {
    let ci = i.terrain.classes.iter().position(|c| c == name).unwrap();
    i.terrain.features.iter().filter(|f| f.class as usize == ci).map(|f| f.area.unsigned_area()).sum()
}

fn skipped(i: &landscaper_ingest::Ingested, class: &str) -> u64 {
    let s = &i.summary.classes[class].skipped;
    s.iter().filter(|(k, _)| k.starts_with("underground")).map(|(_, v)| *v).sum()
}

#[test]
fn tunnels_culverts_and_covered_ways_are_left_out_and_counted() {
    let Some(dem) = data_file("andorra/N42E001.hgt") else { return };
    let dir = tempfile::tempdir().unwrap();
    let i = ingest(&dem, dir.path(), "");
    // Roads: the surface road and the one tagged tunnel=no, not the tunnel.
    assert_eq!(skipped(&i, "roads"), 1);
    assert_eq!(i.summary.classes["roads"].sources, 2);
    assert_eq!(skipped(&i, "waterways"), 1, "the culvert");
    assert_eq!(skipped(&i, "railways"), 1, "the railway tunnel");
    assert_eq!(skipped(&i, "paths"), 1, "the covered footway");
    for class in ["waterways", "railways", "paths"] {
        assert_eq!(area(&i, class), 0.0, "{class}");
    }
    let roads = area(&i, "roads");
    // 6 m wide at 1:10000 is 0.6 mm, widened to the 0.8 mm printed minimum
    // times 1.2 (a residential street) plus the 0.4 mm clearance: 1.36 mm ×
    // about 82 mm, twice.
    assert!(roads > 2.0 * 1.36 * 80.0 && roads < 2.0 * 1.36 * 86.0, "{roads} mm² of roads");

    // A class that keeps them: the tunnel is a third road.
    let features = landscaper_model::default_feature_classes()
        .into_iter()
        .map(|mut c| {
            c.underground = c.name == "roads";
            c
        })
        .collect::<Vec<_>>();
    let extra = format!("\"features\": {},", serde_json::to_string(&features).unwrap());
    let kept = ingest(&dem, dir.path(), &extra);
    assert_eq!(skipped(&kept, "roads"), 0);
    assert_eq!(skipped(&kept, "railways"), 1);
    let ratio = area(&kept, "roads") / roads;
    assert!((ratio - 1.5).abs() < 0.01, "three roads for two: {ratio}");
}
