//! External mesh checkers on STL output: `admesh` (Debian package `admesh`)
//! and PrusaSlicer (package `prusa-slicer`). Each test skips with a note when
//! its tool is not installed.

mod common;

use std::path::Path;
use std::process::Command;

use common::bumpy_tin;
use landscaper_design::stl::stl_bytes;
use landscaper_design::{extrude, ExtrudeOptions, Flat, Offset, TinSurface};
use landscaper_triangulate::synthetic::{poly, rect};

fn available(tool: &str) -> bool {
    let ok = Command::new(tool).arg("--help").output().is_ok();
    if !ok {
        landscaper_model::skip(&format!("`{tool}` is not installed"));
    }
    ok
}

/// Writes a few varied pieces as STL files into `dir`.
fn write_pieces(dir: &Path) -> Vec<std::path::PathBuf> {
    let tin = TinSurface::new(&bumpy_tin(31, 60.0));
    let o = ExtrudeOptions::default();
    let holey = poly(
        &[[2.0, 2.0], [50.0, 5.0], [55.0, 50.0], [30.0, 40.0], [5.0, 55.0]],
        &[&[[10.0, 10.0], [12.0, 30.0], [25.0, 20.0]], &[[35.0, 15.0], [38.0, 30.0], [45.0, 25.0], [44.0, 12.0]]],
    );
    let bed = Offset(&tin, -1.0);
    let solids = [
        ("base", extrude(&holey, &bed, &Flat(-2.0), &o).unwrap()),
        ("layer", extrude(&holey, &Offset(&tin, 0.5), &bed, &o).unwrap()),
        ("block", extrude(&rect(0.0, 0.0, 20.0, 10.0), &Flat(3.0), &Flat(0.0), &o).unwrap()),
    ];
    solids
        .iter()
        .map(|(name, s)| {
            let p = dir.join(format!("{name}.stl"));
            std::fs::write(&p, stl_bytes(s, name)).unwrap();
            p
        })
        .collect()
}

fn field(out: &str, key: &str) -> Option<i64> {
    out.lines().find(|l| l.trim_start().starts_with(key))?.split(':').nth(1)?.split_whitespace().next()?.parse().ok()
}

#[test]
fn admesh_finds_no_unmatched_edges() {
    if !available("admesh") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for p in write_pieces(dir.path()) {
        if std::env::var_os("DESIGN_KEEP_STL").is_some() {
            std::fs::copy(&p, std::env::temp_dir().join(p.file_name().unwrap())).unwrap();
        }
        // Exact edge matching only: every facet must have all three neighbours.
        let out = Command::new("admesh").arg("--exact").arg(&p).output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{}: {text}", p.display());
        for key in [
            "Facets with 1 disconnected",
            "Facets with 2 disconnected",
            "Facets with 3 disconnected",
            "Total disconnected",
            "Degenerate facets",
        ] {
            assert_eq!(field(&text, key), Some(0), "{}: {key} in\n{text}", p.display());
        }
        // The full check must find nothing to repair and one part.
        let out = Command::new("admesh").arg(&p).output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        for key in [
            "Edges fixed",
            "Facets removed",
            "Facets added",
            "Facets reversed",
            "Backwards edges",
            "Normals fixed",
            "Number of parts",
        ] {
            let want = if key == "Number of parts" { 1 } else { 0 };
            assert_eq!(field(&text, key), Some(want), "{}: {key} in\n{text}", p.display());
        }
    }
}

#[test]
fn prusa_slicer_says_manifold() {
    if !available("prusa-slicer") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for p in write_pieces(dir.path()) {
        let out =
            Command::new("prusa-slicer").arg("--info").arg(&p).env("QT_QPA_PLATFORM", "offscreen").output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("manifold = yes"), "{}: {text}\n{}", p.display(), String::from_utf8_lossy(&out.stderr));
    }
}
