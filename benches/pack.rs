//! Times the pack stage on synthetic pieces and, if `LANDSCAPER_PACK_DESIGN`
//! names a design-stage cache blob (`~/.cache/landscaper/v1/design/<key>.blob`),
//! on real ones.
//!
//! `cargo bench --bench pack` (no arguments). `LANDSCAPER_PACK_DESIGN` may list
//! several blobs separated by `:` (or bare encoded `Designed` files); with
//! `LANDSCAPER_PACK_OUT=DIR` the session files and pictures of each are also
//! written to `DIR/<first 8 hex digits of the key>/` and timed.

#[path = "../stages/pack/tests/common/mod.rs"]
mod common;

use std::time::Instant;

use landscaper_design::Designed;
use landscaper_model::NoProgress;
use landscaper_pack::{pack, PackParams};

fn run(name: &str, d: &Designed, p: &PackParams) -> landscaper_pack::Packed {
    let t = Instant::now();
    let packed = pack(d, p, &NoProgress).expect("pack");
    let s = &packed.summary;
    println!(
        "{name}: {} pieces → {} sessions ({:.0} % fewer than one a piece), {} unplaced, {:.0} g, {:.1} h, {:.2} s",
        s.pieces,
        s.sessions,
        100.0 * s.session_reduction,
        s.unplaced,
        s.filament_g,
        s.print_minutes / 60.0,
        t.elapsed().as_secs_f64()
    );
    for m in &s.per_material {
        println!("  {}: {} pieces in {} sessions", m.material, m.pieces, m.sessions);
    }
    for u in &packed.unplaced {
        println!("  unplaced {}: {}", u.code, u.reason);
    }
    packed
}

/// Writes the session files and pictures to `dir` (timing the pictures).
fn write(dir: &str, d: &Designed, packed: &landscaper_pack::Packed, p: &PackParams) {
    let dir = std::path::Path::new(dir);
    std::fs::create_dir_all(dir.join("sessions")).expect("mkdir");
    let t = Instant::now();
    for s in &packed.sessions {
        std::fs::write(dir.join(landscaper_pack::files::threemf_path(s)), landscaper_pack::session_3mf(d, s, p))
            .expect("write");
        std::fs::write(dir.join(landscaper_pack::files::stl_path(s)), landscaper_pack::session_stl(d, s))
            .expect("write");
    }
    let files = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let sessions = landscaper_pack::sessions_svg(packed, p);
    let assembly = landscaper_pack::assembly_svg(d, packed, &[]);
    let svgs = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let png = landscaper_pack::assembly_png(&assembly).expect("png");
    let pngs = t.elapsed().as_secs_f64();
    let plates = landscaper_pack::svg_png(&sessions, 3000).expect("png");
    std::fs::write(dir.join("sessions.png"), plates).expect("write");
    std::fs::write(dir.join("sessions.svg"), sessions).expect("write");
    std::fs::write(dir.join("assembly.svg"), assembly).expect("write");
    std::fs::write(dir.join("assembly.png"), png).expect("write");
    println!("  files {files:.2} s, SVGs {svgs:.2} s, PNG {pngs:.2} s → {}", dir.display());
}

/// A design-stage cache blob (`<key>.blob`) or a bare encoded `Designed` (any other name).
fn load(path: &str) -> Option<Designed> {
    let path = std::path::Path::new(path);
    if path.extension().is_none_or(|e| e != "blob") {
        let bytes = std::fs::read(path).expect("read");
        return landscaper_cache::codec::decode(&bytes)
            .map_err(|e| println!("{}: cannot decode: {e}", path.display()))
            .ok();
    }
    let key =
        path.file_stem().and_then(|s| s.to_str()).and_then(landscaper_cache::Key::from_hex).expect("a <key>.blob file");
    let dir = tempfile::tempdir().expect("temp dir");
    std::fs::create_dir_all(dir.path().join("v1/design")).expect("mkdir");
    std::fs::copy(path, dir.path().join("v1/design").join(path.file_name().expect("name"))).expect("copy blob");
    let store = landscaper_cache::Store::open(dir.path()).expect("store");
    match store.get("design", &key).expect("read") {
        landscaper_cache::Lookup::Hit(b) => landscaper_cache::codec::decode(&b.payload)
            .map_err(|e| println!("{}: cannot decode (an older design format?): {e}", path.display()))
            .ok(),
        other => panic!("no usable blob: {other:?}"),
    }
}

fn main() {
    let p = PackParams::default();
    run("synthetic 400", &common::mixed(400), &p);
    run(
        "synthetic 400, circle bed 220",
        &common::mixed(400),
        &PackParams { bed: landscaper_model::config::Bed::Circle(220.0), ..p.clone() },
    );
    if let Ok(path) = std::env::var("LANDSCAPER_PACK_DESIGN") {
        for path in path.split(':') {
            let Some(d) = load(path) else { continue };
            let verts: usize =
                d.pieces.iter().map(|p| p.footprint.0.iter().map(|q| q.exterior().0.len()).sum::<usize>()).sum();
            println!("{path}: {} pieces, {} footprint vertices", d.pieces.len(), verts);
            let packed = run("real", &d, &p);
            if let Ok(out) = std::env::var("LANDSCAPER_PACK_OUT") {
                let stem = std::path::Path::new(path).file_stem().and_then(|s| s.to_str()).unwrap_or("x");
                write(&format!("{out}/{}", &stem[..8]), &d, &packed, &p);
            }
        }
    }
}
