//! `landscaper coupon`: the fit test for a model. Its pieces pass every mesh
//! check, the clearances measured from its footprints and its base's beds
//! are the five it names, its path prints at the paths' minimum width, and
//! PrusaSlicer prints all of it in under half an hour.

mod common;

use std::path::{Path, PathBuf};

use common::{external_checks, landscaper, root, stderr, tool};
use geo::{Area, BooleanOps};
use geo_types::MultiPolygon;
use landscaper::pipeline::Pipeline;
use landscaper_design::{Designed, DesignedPiece};
use landscaper_geom::{point_segment_distance, Seg};
use landscaper_model::Config;
use landscaper_segment::SegmentOutput;

/// 1 µm.
const UM: f64 = 1e-3;
/// The polygonised round joins and the footprints' single precision (mm).
const TOLERANCE_MM: f64 = 0.01;

fn segs(mp: &MultiPolygon<f64>) -> Vec<Seg> {
    mp.0.iter()
        .flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
        .flat_map(|r| r.lines().map(|l| [[l.start.x, l.start.y], [l.end.x, l.end.y]]))
        .collect()
}

fn nearest(p: [f64; 2], segs: &[Seg]) -> f64 {
    segs.iter().map(|s| point_segment_distance(p, s)).fold(f64::INFINITY, f64::min)
}

/// The outline of the base's bed floors at `floor` (mm): the edges of the
/// horizontal triangles there that only one of them has.
fn bed_outline(base: &DesignedPiece, floor: f64) -> Vec<Seg> {
    let s = &base.solid;
    let at = |i: u32| (s.vertices[i as usize][2] - floor).abs() < UM;
    let mut edges = std::collections::BTreeMap::new();
    for t in s.triangles.iter().filter(|t| t.iter().all(|&i| at(i))) {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let xy = |i: u32| [s.vertices[i as usize][0], s.vertices[i as usize][1]];
    edges.into_iter().filter(|&(_, n)| n == 1).map(|((a, b), _)| [xy(a), xy(b)]).collect()
}

/// The clearance between each square and its bed, from the piece's
/// footprint, the layer's outline and the bed's floor in the base.
fn assert_clearances(cfg: &Config, cache: &Path, tests: &[(String, f64)]) {
    let store = landscaper::build::open_store(Some(cache)).unwrap();
    let mut p = Pipeline::new(cfg);
    let run = p.dag.run(Some(&store), &[p.segment, p.design], true).unwrap();
    let seg: &SegmentOutput = run.output(p.segment).unwrap();
    let d: &Designed = run.output(p.design).unwrap();
    let base = d.pieces.iter().find(|q| q.layer == "base").unwrap();
    let top = base.size_mm[2];
    for (class, c) in tests {
        let layer = seg.layers.iter().find(|l| &l.name == class).unwrap_or_else(|| panic!("no layer {class}"));
        let style = cfg.features.iter().find(|f| &f.name == class).unwrap();
        let piece = d.pieces.iter().find(|q| &q.layer == class).unwrap();
        assert_eq!(piece.code, class.to_uppercase());
        let outline = segs(&layer.area);
        // The piece gives up half the clearance, the bed the other half.
        for v in piece.footprint.0[0].exterior().0.iter() {
            let e = nearest([v.x, v.y], &outline);
            assert!((e - c / 2.0).abs() <= TOLERANCE_MM, "{class}: piece edge {e} mm in, not {}", c / 2.0);
        }
        let bed: Vec<Seg> = bed_outline(base, top - style.indent_mm)
            .into_iter()
            .filter(|s| nearest(s[0], &outline) < c + 1.0)
            .collect();
        assert!(bed.len() >= 4, "{class}: no bed found at {} mm", top - style.indent_mm);
        for s in &bed {
            let e = nearest(s[0], &outline);
            assert!(e >= c / 2.0 - UM && e <= c / 2.0 + TOLERANCE_MM, "{class}: bed wall {e} mm out, not {}", c / 2.0);
        }
        // So the piece is the clearance from its bed's walls.
        let gap =
            piece.footprint.0[0].exterior().0.iter().map(|v| nearest([v.x, v.y], &bed)).fold(f64::INFINITY, f64::min);
        assert!((gap - c).abs() <= TOLERANCE_MM, "{class}: {gap} mm from its bed, not {c}");
        eprintln!("{class}: clearance {c} mm, measured {gap:.4} mm");
    }
    let path = d.pieces.iter().find(|q| q.layer == landscaper::coupon::PATH_CLASS).unwrap();
    let want = cfg.features.iter().find(|f| f.name == landscaper::coupon::PATH_CLASS).unwrap().min_printed_width_mm;
    let r = geo::BoundingRect::bounding_rect(&path.footprint).unwrap();
    let (w, len) = (r.height().min(r.width()), r.height().max(r.width()));
    assert!((w - want).abs() <= TOLERANCE_MM, "the path prints {w} mm wide, not {want}");
    assert!(len > 50.0 && (path.footprint.unsigned_area() - w * len).abs() < 0.01 * w * len);
    let (thin, _) = landscaper_model::width::remove_thin(&path.footprint, want - 0.02);
    assert!(thin.unsigned_area() > 0.99 * path.footprint.unsigned_area(), "the path is narrower somewhere");
    assert!(path.footprint.difference(&layer_of(seg, landscaper::coupon::PATH_CLASS)).unsigned_area() < 1e-6);
}

fn layer_of(seg: &SegmentOutput, name: &str) -> MultiPolygon<f64> {
    seg.layers.iter().find(|l| l.name == name).unwrap().area.clone()
}

#[test]
fn the_coupon_prints_quickly_and_its_clearances_are_as_named() {
    let dir = tempfile::tempdir().unwrap();
    let (out, cache) = (dir.path().join("coupon"), dir.path().join("cache"));
    let model = root().join("configs/andorra.json");
    let (o, k, m) = (out.to_str().unwrap(), cache.to_str().unwrap(), model.to_str().unwrap());
    let run = landscaper(&["coupon", "--config", m, "--out", o, "--cache-dir", k, "-q"]);
    assert!(run.status.success(), "{}", stderr(&run));

    // The guide names the five clearances around andorra's 0.4 mm.
    let text = std::fs::read_to_string(out.join("coupon.txt")).unwrap();
    let tests: Vec<(String, f64)> =
        ["a", "c", "d", "e", "f"].iter().zip([0.2, 0.3, 0.4, 0.5, 0.6]).map(|(n, c)| (n.to_string(), c)).collect();
    for (n, c) in &tests {
        assert!(text.contains(&format!("  {}  {c:.2} mm clearance", n.to_uppercase())), "{n} {c} in\n{text}");
    }

    // Every piece is written and passes our checker, admesh and PrusaSlicer.
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let pieces = report["pieces"].as_array().unwrap();
    let mut codes: Vec<&str> = pieces.iter().map(|p| p["code"].as_str().unwrap()).collect();
    codes.sort();
    assert_eq!(codes, ["A", "B", "C", "D", "E", "F", "P"]);
    let files: Vec<PathBuf> = pieces.iter().map(|p| out.join(p["file"].as_str().unwrap())).collect();
    for f in &files {
        let (solid, _) = landscaper_design::stl::read_stl(&std::fs::read(f).unwrap()).unwrap();
        landscaper_design::check(&solid)
            .is_printable([200.0, 250.0, 200.0])
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
    }
    external_checks(&files);

    let cfg = Config::load(&out.join("input/coupon.json")).unwrap();
    assert_clearances(&cfg, &cache, &tests);

    // PrusaSlicer prints all its sessions in under 30 minutes.
    if tool("prusa-slicer") {
        let c = out.join("input/coupon.json");
        let s = landscaper(&["slice", c.to_str().unwrap(), "--out", o]);
        assert!(s.status.success(), "{}", stderr(&s));
        let cmp: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("slicer.json")).unwrap()).unwrap();
        let minutes: f64 = cmp["sessions"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["prusa_slicer"]["print_minutes"].as_f64().unwrap())
            .sum();
        eprintln!("the coupon prints in {minutes:.1} min by PrusaSlicer's estimate");
        assert!(minutes > 1.0 && minutes < 30.0, "{minutes} min");
    }
}
