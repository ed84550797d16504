//! The print estimate against PrusaSlicer 2.5 on every session of the demo:
//! filament and time per session within the tolerances README states, and
//! the base plates (flat bottoms, no support) closer. The examples' sessions
//! are compared the same way by `cargo run --release --example calibrate`.

mod common;

use common::{landscaper, tool};

#[test]
fn the_estimate_follows_prusaslicer_on_the_demo() {
    if !tool("prusa-slicer") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("demo");
    let o = landscaper(&["demo", "--out", out.to_str().unwrap(), "--no-cache", "-q"]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    let report: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let sessions: Vec<_> = report["sessions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let f = |k: &str| s[k].as_f64().unwrap();
            (out.join(s["file"].as_str().unwrap()), f("filament_g"), f("print_minutes"))
        })
        .collect();
    let p = landscaper_pack::PackParams::default();
    let cmp = landscaper_pack::slicer::compare(&sessions, dir.path(), &p).expect("slice");
    let mut worst = (0.0f64, 0.0f64);
    for c in &cmp {
        println!("{c}");
        let (g, t) = c.errors();
        let base = c.session.ends_with("-base");
        let tol = if base { 0.10 } else { 0.35 };
        assert!(g.abs() <= tol && t.abs() <= tol, "{}: filament {g:+.2}, time {t:+.2} (tolerance {tol})", c.session);
        worst = (worst.0.max(g.abs()), worst.1.max(t.abs()));
    }
    assert_eq!(cmp.len(), sessions.len());
    let total = |f: fn(&landscaper_pack::slicer::Comparison) -> f64| cmp.iter().map(f).sum::<f64>();
    let (g, t) = (total(|c| c.ours.0) / total(|c| c.slicer.0) - 1.0, total(|c| c.ours.1) / total(|c| c.slicer.1) - 1.0);
    println!("worst {worst:?}; all sessions: filament {g:+.3}, time {t:+.3}");
    assert!(g.abs() < 0.10 && t.abs() < 0.10, "totals: filament {g:+.3}, time {t:+.3}");
}
