//! Object counts on the shared extracts, compared with osmium (libosmium's
//! area assembler).
//!
//! The pinned osmium counts were made with osmium-tool 1.15.0 / libosmium
//! 2.19.0 (Debian package `osmium-tool`) by exporting the whole file and
//! counting the features that carry the tag themselves:
//!
//! ```text
//! osmium export FILE -f geojsonseq --attributes=type,id -O -o all.geojsonseq
//! ```
//!
//! and then counting, as [`osmium_counts`] below does, the features whose
//! geometry is `Polygon`/`MultiPolygon` (areas) or `LineString` (lines) and
//! whose properties have the tag (e.g. `building=*`, `natural=water`).
//!
//! (`osmium tags-filter FILE w/building r/building | osmium export … | wc -l`
//! over-counts: tags-filter also keeps the member ways of matching relations,
//! and those are exported with their own, different tags.)
//!
//! Differences between osmium and `read_osm`, all understood:
//! * osmium (libosmium ≥ 2.16) no longer supports old-style multipolygons:
//!   it returns the tagged outer way as an area of its own, where `read_osm`
//!   returns the relation with the outer way's tags instead (and not the way
//!   as well). One object each side: the counts agree.
//! * osmium does not assemble relations with member ways missing from the
//!   extract; `read_osm` does when the members present still form closed
//!   rings. In north-bayreuth this adds two `landuse=forest` relations
//!   (relation/16600: 3 of 11 member ways missing; relation/85885: 23 of 24
//!   missing, the outer ring is present), pinned as `extra` below.
//! * osmium also exports closed `highway` ways as lines (and as areas only
//!   with `area=yes`), which is what `read_osm` does too.

mod common_osm;

use std::collections::BTreeMap;
use std::path::Path;

use common_osm::{data_file, has, is_area, is_line, osmium_available, read_all};
use landscaper_ingest::osm::OsmObject;

/// (key, value or "*", "area" | "line")
const CATEGORIES: [(&str, &str, &str); 6] = [
    ("building", "*", "area"),
    ("natural", "water", "area"),
    ("landuse", "forest", "area"),
    ("natural", "wood", "area"),
    ("landuse", "residential", "area"),
    ("highway", "*", "line"),
];

/// Pinned osmium counts per category (same order as `CATEGORIES`), and the
/// relations cut by the extract that only `read_osm` assembles.
struct Reference {
    file: &'static str,
    osmium: [u64; 6],
    extra: [u64; 6],
}

const REFERENCES: [Reference; 2] = [
    Reference { file: "andorra/andorra.osm.pbf", osmium: [292, 82, 44, 9, 26, 1614], extra: [0, 0, 0, 0, 0, 0] },
    Reference {
        file: "bayreuth/north-bayreuth.osm.pbf",
        osmium: [4267, 144, 87, 43, 168, 2056],
        extra: [0, 0, 2, 0, 0, 0],
    },
];

fn count(objs: &[OsmObject], key: &str, value: &str, geom: &str) -> u64 {
    objs.iter().filter(|o| if geom == "area" { is_area(o) } else { is_line(o) }).filter(|o| has(o, key, value)).count()
        as u64
}

fn within_1pct(a: u64, b: u64) -> bool {
    (a as f64 - b as f64).abs() <= 0.01 * (b.max(1) as f64)
}

/// Runs osmium export and counts the categories like the pinned numbers.
fn osmium_counts(file: &Path) -> [u64; 6] {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("all.geojsonseq");
    let status = std::process::Command::new("osmium")
        .args(["export", "-f", "geojsonseq", "--attributes=type,id", "-O", "-o"])
        .arg(&out)
        .arg(file)
        .status()
        .expect("run osmium");
    assert!(status.success(), "osmium export failed on {}", file.display());
    let text = std::fs::read_to_string(&out).unwrap();
    let mut counts = [0u64; 6];
    for line in text.lines() {
        let line = line.trim_matches(|c: char| c == '\u{1e}' || c.is_whitespace());
        if line.is_empty() {
            continue;
        }
        let f: serde_json::Value = serde_json::from_str(line).unwrap();
        let gt = f["geometry"]["type"].as_str().unwrap_or("");
        let geom = match gt {
            "Polygon" | "MultiPolygon" => "area",
            "LineString" | "MultiLineString" => "line",
            _ => "point",
        };
        let props = &f["properties"];
        for (i, (k, v, g)) in CATEGORIES.iter().enumerate() {
            let val = props[*k].as_str();
            if geom == *g && val.is_some_and(|x| *v == "*" || x == *v) {
                counts[i] += 1;
            }
        }
    }
    counts
}

#[test]
fn counts_match_osmium() {
    let live = osmium_available();
    if !live {
        eprintln!("osmium not on PATH: comparing with the pinned counts only");
    }
    for r in &REFERENCES {
        let Some(path) = data_file(r.file) else {
            continue;
        };
        let (objs, stats) = read_all(&path);
        let mut report = BTreeMap::new();
        let live_counts = live.then(|| osmium_counts(&path));
        for (i, (k, v, g)) in CATEGORIES.iter().enumerate() {
            let mine = count(&objs, k, v, g);
            let expected = r.osmium[i] + r.extra[i];
            report.insert(format!("{k}={v} {g}"), (mine, r.osmium[i], r.extra[i]));
            assert!(
                within_1pct(mine, expected),
                "{}: {k}={v} {g}: read_osm {mine}, osmium {} + {} cut relations",
                r.file,
                r.osmium[i],
                r.extra[i]
            );
            if let Some(lc) = live_counts {
                assert_eq!(lc[i], r.osmium[i], "{}: live osmium count for {k}={v} changed", r.file);
            }
        }
        eprintln!("{}: (read_osm, osmium, extra) {report:?}; stats {stats:?}", r.file);
    }
}

#[test]
fn element_counts_match_readme() {
    // From shared/data/README.md (the Bayreuth relation count from
    // `osmium fileinfo -e`).
    for (file, nodes, ways, relations) in
        [("andorra/andorra.osm.pbf", 69_644, 2_725, 74), ("bayreuth/north-bayreuth.osm.pbf", 58_631, 7_801, 179)]
    {
        let Some(path) = data_file(file) else {
            continue;
        };
        let (_, stats) = read_all(&path);
        assert_eq!((stats.nodes, stats.ways, stats.relations), (nodes, ways, relations), "{file}");
    }
}
