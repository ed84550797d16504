//! External mesh checkers (`admesh`, PrusaSlicer) on every piece the design
//! stage builds from the synthetic worlds, stepped base pieces included. Each
//! test skips with a note when its tool is not installed.

mod common;

use std::process::Command;

use common::world::{params, pinched_world, world};
use landscaper_design::design;
use landscaper_design::stl::stl_bytes;
use landscaper_model::NoProgress;

fn available(tool: &str) -> bool {
    let ok = Command::new(tool).arg("--help").output().is_ok();
    if !ok {
        landscaper_model::skip(&format!("`{tool}` is not installed"));
    }
    ok
}

fn field(out: &str, key: &str) -> Option<i64> {
    out.lines().find(|l| l.trim_start().starts_with(key))?.split(':').nth(1)?.split_whitespace().next()?.parse().ok()
}

/// Writes every designed piece as `<code>.stl` and returns (path, shells).
fn write_pieces(dir: &std::path::Path) -> Vec<(std::path::PathBuf, usize)> {
    let mut out = Vec::new();
    for (w, (t, tri, seg)) in [world(), pinched_world()].into_iter().enumerate() {
        let d = design(&t, &tri, &seg, &params(0.4), &NoProgress).unwrap();
        out.extend(d.pieces.iter().map(|p| {
            let path = dir.join(format!("{w}-{}.stl", p.code));
            std::fs::write(&path, stl_bytes(&p.solid, &p.code)).unwrap();
            (path, p.footprint.0.len())
        }));
    }
    out
}

#[test]
fn admesh_finds_no_unmatched_edges_on_designed_pieces() {
    if !available("admesh") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (p, shells) in write_pieces(dir.path()) {
        let out = Command::new("admesh").arg("--exact").arg(&p).output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(out.status.success(), "{}: {text}", p.display());
        for key in ["Total disconnected", "Degenerate facets"] {
            assert_eq!(field(&text, key), Some(0), "{}: {key} in\n{text}", p.display());
        }
        let out = Command::new("admesh").arg(&p).output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        for key in ["Edges fixed", "Facets removed", "Facets added", "Facets reversed", "Backwards edges"] {
            assert_eq!(field(&text, key), Some(0), "{}: {key} in\n{text}", p.display());
        }
        assert_eq!(field(&text, "Number of parts"), Some(shells as i64), "{}:\n{text}", p.display());
    }
}

#[test]
fn prusa_slicer_says_designed_pieces_are_manifold() {
    if !available("prusa-slicer") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (p, _) in write_pieces(dir.path()) {
        let out =
            Command::new("prusa-slicer").arg("--info").arg(&p).env("QT_QPA_PLATFORM", "offscreen").output().unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(text.contains("manifold = yes"), "{}: {text}\n{}", p.display(), String::from_utf8_lossy(&out.stderr));
    }
}
