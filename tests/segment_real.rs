//! Segmentation of both example regions with the paper's printer
//! (MakerGear M2: 200 × 250 mm bed, 5 mm margin).

mod common;
use common::*;

use geo::{Area, BooleanOps};
use landscaper::pipeline::Pipeline;
use landscaper_model::Config;
use landscaper_segment::SegmentOutput;

fn check(config: &str) {
    let cfg = Config::load(&root().join("configs").join(config)).unwrap();
    for f in cfg.inputs.dem.iter().chain(&cfg.inputs.osm) {
        let rel = f.strip_prefix(root().join("../shared/data")).unwrap_or(f);
        if shared_data(rel.to_str().unwrap()).is_none() {
            return;
        }
    }
    let mut p = Pipeline::new(&cfg);
    let run = p.dag.run(None, &[p.segment], true).unwrap();
    let s: &SegmentOutput = run.output(p.segment).unwrap();
    let landscaper_model::config::Bed::Rectangle([w, d]) = cfg.printer.bed else { panic!("M2 bed") };
    let m = cfg.printer.margin_mm;
    let mut codes = std::collections::BTreeSet::new();
    for piece in &s.segmented.pieces {
        assert!(codes.insert(piece.code.clone()), "duplicate code {}", piece.code);
        let (sin, cos) = piece.fits.rotation.sin_cos();
        for poly in &piece.area.0 {
            for c in poly.exterior().coords() {
                let x = cos * c.x - sin * c.y + piece.fits.offset[0];
                let y = sin * c.x + cos * c.y + piece.fits.offset[1];
                assert!(
                    x >= m - 1e-6 && x <= w - m + 1e-6 && y >= m - 1e-6 && y <= d - m + 1e-6,
                    "{config}: piece {} does not fit the bed at ({x:.3}, {y:.3})",
                    piece.code
                );
            }
        }
    }
    // The pieces of each layer tile it: same area, no overlap.
    for (li, layer) in s.layers.iter().enumerate() {
        let pieces: Vec<_> = s.segmented.pieces.iter().filter(|p| p.layer == li).collect();
        let sum: f64 = pieces.iter().map(|p| p.area.unsigned_area()).sum();
        let dropped = s.segmented.layers[li].dropped_components;
        if dropped == 0 {
            let rel = (sum - layer.area.unsigned_area()).abs() / layer.area.unsigned_area();
            // (pieces split where the fit offset parts them are cut by a
            // buffer and two boolean operations: a few 1e-8 of the area)
            assert!(rel < 1e-7, "{config} {}: pieces cover {sum} of {} mm²", layer.name, layer.area.unsigned_area());
        }
        for (a, b) in pieces.iter().zip(pieces.iter().skip(1)).take(200) {
            let overlap = a.area.intersection(&b.area).unsigned_area();
            // (a pinhole a neck split fills, `fill_pinholes`, can reach a
            // neighbour by a square micrometre: 1.06e-6 mm² on bayreuth)
            assert!(overlap < 1e-5, "{config} {}: {} and {} overlap by {overlap} mm²", layer.name, a.code, b.code);
        }
        let summary = &s.segmented.layers[li];
        // What is removed as too thin (not given to a neighbour) stays a
        // small share of every layer: 16.5 % of bayreuth's residential area
        // and 7.5 % of its paths before slivers went to their neighbours,
        // 3.8 % and 0.6 % after.
        let removed = summary.thin_mm2 / (layer.area.unsigned_area() + summary.thin_mm2).max(1e-9);
        let cap = if ["roads", "paths", "waterways"].contains(&layer.name.as_str()) { 0.02 } else { 0.05 };
        assert!(removed <= cap, "{config} {}: {:.1} % removed as too thin", layer.name, 100.0 * removed);
        eprintln!(
            "{config} {:<12} removed thin {:>7.1} mm² ({:.2} %), given to neighbours {:>7.1} mm² in {} parts",
            layer.name,
            summary.thin_mm2,
            100.0 * removed,
            summary.merged_mm2,
            summary.merged_parts
        );
        assert!(summary.cost >= summary.lower_bound * (1.0 - 1e-9), "{}: cost below the lower bound", layer.name);
        eprintln!(
            "{config} {:<12} cells {:>6.2} pieces {:>4} cost {:>12.2} bound {:>9.2} ratio {:>9.2}",
            layer.name, summary.area_cells, summary.pieces, summary.cost, summary.lower_bound, summary.cost_ratio
        );
    }
    assert!(s.segmented.pieces.iter().filter(|p| p.layer == 0).count() >= 6, "the base needs several beds");
}

#[test]
fn andorra_pieces_fit_the_m2() {
    check("andorra.json");
}

#[test]
fn bayreuth_pieces_fit_the_m2() {
    check("bayreuth.json");
}
