//! The title plate: one piece in its own bed at a corner of the model, flat
//! on top with its text engraved, passing every mesh check, its text read
//! back by tesseract; the guide credits the data either way.

mod common;

use common::{external_checks, tool};
use geo::{Area, BooleanOps, BoundingRect};
use landscaper::BuildOptions;
use landscaper_design::{Engraving, Solid};
use landscaper_model::Config;

/// The demo with a title plate, built into `dir`; its config and report.
fn build_demo_with_title(dir: &std::path::Path) -> (Config, landscaper::report::Report, std::path::PathBuf) {
    let config = landscaper::demo::write_inputs(&dir.join("input")).unwrap();
    let mut json: serde_json::Value = serde_json::from_slice(&std::fs::read(&config).unwrap()).unwrap();
    json["title"] = serde_json::json!({ "enabled": true, "text": "Demo valley", "dem_source": "synthetic" });
    std::fs::write(&config, serde_json::to_vec_pretty(&json).unwrap()).unwrap();
    let cfg = Config::load(&config).unwrap();
    let opts = BuildOptions {
        out: Some(dir.join("out")),
        cache_dir: Some(dir.join("cache")),
        quiet: true,
        ..Default::default()
    };
    let (report, out) = landscaper::build(&cfg, &opts).unwrap();
    (cfg, report, out)
}

/// `s` turned half a turn about the y axis: its top becomes its bottom,
/// and seen from below it looks as the original does from above.
fn turned(s: &Solid) -> Solid {
    Solid { vertices: s.vertices.iter().map(|v| [-v[0], v[1], -v[2]]).collect(), triangles: s.triangles.clone() }
}

#[test]
fn the_title_plate_sits_in_its_bed_and_reads() {
    let dir = tempfile::tempdir().unwrap();
    let (cfg, report, out) = build_demo_with_title(dir.path());
    assert!(landscaper::build::incomplete(&report).is_none());
    let plates: Vec<_> = report.pieces.iter().filter(|p| p.layer == "title").collect();
    assert_eq!(plates.len(), 1, "{:?}", report.pieces.iter().map(|p| &p.code).collect::<Vec<_>>());
    let file = out.join(plates[0].file.as_ref().unwrap());
    let (solid, _) = landscaper_design::stl::read_stl(&std::fs::read(&file).unwrap()).unwrap();
    landscaper_design::check(&solid).is_printable([200.0, 250.0, 200.0]).unwrap();
    external_checks(&[file]);

    let store = landscaper::build::open_store(Some(&dir.path().join("cache"))).unwrap();
    let mut p = landscaper::pipeline::Pipeline::new(&cfg);
    let run = p.dag.run(Some(&store), &[p.ingest, p.design], true).unwrap();
    let ing: &landscaper_ingest::Ingested = run.output(p.ingest).unwrap();
    let d: &landscaper_design::Designed = run.output(p.design).unwrap();
    let plate = d.pieces.iter().find(|q| q.layer == "title").unwrap();

    // Flat on top: every vertex up there is at the top or the engraving's floor.
    let top = plate.solid.vertices.iter().map(|v| v[2]).fold(f64::NEG_INFINITY, f64::max);
    let depth = cfg.labels.depth_mm;
    let high: Vec<f64> = plate.solid.vertices.iter().map(|v| v[2]).filter(|z| *z > top - depth - 0.3).collect();
    assert!(high.iter().all(|z| (z - top).abs() < 1e-4 || (z - (top - depth)).abs() < 1e-4), "not flat: {high:?}");
    assert!(high.iter().filter(|z| (*z - (top - depth)).abs() < 1e-4).count() > 100, "no engraving");

    // In a corner, 3 mm and half the clearance from two edges, and nothing else on it.
    let (r, b) = (ing.terrain.region.bounding_rect().unwrap(), plate.footprint.bounding_rect().unwrap());
    let inset = 3.0 + cfg.fit_offset_mm / 2.0;
    let near = |a: f64, c: f64| (a - c).abs() < inset + 0.01;
    assert!(near(b.min().x, r.min().x) || near(b.max().x, r.max().x), "{b:?} in {r:?}");
    assert!(near(b.min().y, r.min().y) || near(b.max().y, r.max().y), "{b:?} in {r:?}");
    for q in d.pieces.iter().filter(|q| q.layer != "title" && q.layer != "base") {
        let o = q.footprint.intersection(&plate.footprint).unsigned_area();
        assert!(o < 1e-6, "{} lies on the plate ({o} mm²)", q.code);
    }

    // The text reads, seen from above.
    let lines = landscaper_model::title::lines_for(&cfg);
    assert_eq!(lines[0], "DEMO VALLEY");
    assert_eq!(lines[3], "DEM: SYNTHETIC");
    if tool("tesseract") {
        let [cx, cy] = [(b.min().x + b.max().x) / 2.0, (b.min().y + b.max().y) / 2.0];
        let e = Engraving {
            height_mm: cfg.title.letter_mm,
            stroke_mm: cfg.title.stroke_mm(),
            lines: lines.clone(),
            centre: [-cx, cy],
            angle_deg: 0.0,
        };
        let img = common::ocr::bottom_image(&turned(&plate.solid), &e, depth);
        let path = dir.path().join("title.pgm");
        img.write_pgm(&path);
        let alphabet: String = lines.concat().chars().filter(|c| !c.is_whitespace()).collect();
        let read = common::ocr::read(&path, lines.len(), &alphabet);
        for want in ["DEMOVALLEY", "1:10000", "OPENSTREETMAPCONTRIBUTORS", "DEM:SYNTHETIC"] {
            assert!(read.contains(want), "{want} not in what tesseract read: {read}");
        }
    }

    // The guide credits OpenStreetMap and the DEM.
    let svg = std::fs::read_to_string(out.join("assembly.svg")).unwrap();
    assert!(svg.contains("OpenStreetMap contributors (ODbL") && svg.contains("DEM: SYNTHETIC"), "no credits");
}
