//! End-to-end builds on the real data in ../shared/data.

mod common;
use common::*;

fn report(out: &std::path::Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap()
}

/// The stages in the order they run.
const STAGES: [&str; 10] =
    ["buildings", "roofs", "forests", "vegetation", "ingest", "triangulate", "mark", "segment", "design", "pack"];

/// The cache states when the stages `rerun` miss and the others hit.
fn reruns(rerun: &[&str]) -> Vec<(String, String)> {
    STAGES.iter().map(|s| (s.to_string(), if rerun.contains(s) { "miss" } else { "hit" }.to_string())).collect()
}

/// The cache states when every stage runs.
fn cold() -> Vec<(String, String)> {
    reruns(&STAGES)
}

/// The report's record of stage `name`.
fn stage<'a>(r: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    r["stages"].as_array().unwrap().iter().find(|s| s["name"] == name).unwrap_or_else(|| panic!("no stage {name}"))
}

fn cache_states(r: &serde_json::Value) -> Vec<(String, String)> {
    r["stages"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (s["name"].as_str().unwrap().to_string(), s["cache"].as_str().unwrap().to_string()))
        .collect()
}

fn build(
    cfg: &std::path::Path,
    out: &std::path::Path,
    cache: &std::path::Path,
    extra: &[&str],
) -> std::process::Output {
    let mut args = vec![
        "build",
        cfg.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--cache-dir",
        cache.to_str().unwrap(),
        "-q",
    ];
    args.extend_from_slice(extra);
    landscaper(&args)
}

#[test]
fn andorra_builds_and_the_second_build_hits_the_cache() {
    if shared_data("andorra/andorra.osm.pbf").is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let (out, cache) = (dir.path().join("out"), dir.path().join("cache"));
    let cfg = root().join("configs/andorra.json");
    let o = build(&cfg, &out, &cache, &["--debug-geojson"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let r = report(&out);
    assert_eq!(cache_states(&r), cold());
    let s = &stage(&r, "ingest")["summary"];
    assert_eq!(s["crs"].as_str().unwrap(), "EPSG:32631 (WGS 84 / UTM zone 31N)");
    // 0.06° × 0.05° at 42.5° N is 4.92 × 5.56 km; in UTM 31N the box is turned by
    // the grid convergence (about 1°), so its extent is 5.02 × 5.63 km: 502 × 563 mm at 1:10000.
    let size = s["model_size_mm"].as_array().unwrap();
    assert!((size[0].as_f64().unwrap() - 502.05).abs() < 0.1, "{size:?}");
    assert!((size[1].as_f64().unwrap() - 563.41).abs() < 0.1, "{size:?}");
    let water = &s["classes"]["water"];
    assert!(water["areas"].as_u64().unwrap() >= 1, "lake Engolasters: {water}");
    assert!(s["classes"]["roads"]["sources"].as_u64().unwrap() > 20);
    assert!(s["classes"]["buildings"]["areas"].as_u64().unwrap() > 10);
    let first = std::fs::read(out.join("debug/ingest.geojson")).unwrap();
    let first_mark = std::fs::read(out.join("debug/mark.geojson")).unwrap();
    let first_svg = std::fs::read(out.join("segments.svg")).unwrap();
    // Session plates and the assembly guide, to compare with the later builds.
    let packed_files = |out: &std::path::Path| -> Vec<(String, Vec<u8>)> {
        let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(out.join("sessions"))
            .unwrap()
            .flatten()
            .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap()))
            .collect();
        v.sort();
        for f in ["assembly.svg", "sessions.svg", "assembly.png", "model.3mf", "preview.png"] {
            v.push((f.to_string(), std::fs::read(out.join(f)).unwrap()));
        }
        v
    };
    let first_packed = packed_files(&out);
    assert!(first_packed.len() > 10, "{} session files", first_packed.len());
    assert!(String::from_utf8_lossy(&first_svg).contains("B-C1R1"), "the base's first piece is drawn with its code");
    let gj: serde_json::Value = serde_json::from_slice(&first).unwrap();
    assert!(gj["features"].as_array().unwrap().len() > 20);

    let mtime = |f: &str| std::fs::metadata(out.join(f)).unwrap().modified().unwrap();
    let before = ["model.3mf", "assembly.png", "pieces/B-C1R1.stl"].map(mtime);
    let o = build(&cfg, &out, &cache, &["--debug-geojson"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(cache_states(&report(&out)), reruns(&[]));
    // Files that would get the same bytes are left alone.
    assert_eq!(["model.3mf", "assembly.png", "pieces/B-C1R1.stl"].map(mtime), before);
    assert_eq!(
        stage(&report(&out), "ingest")["summary"],
        stage(&r, "ingest")["summary"],
        "a hit reports the same summary"
    );
    // Deterministic: a warm build writes the same bytes as the cold one, and so does an uncached one.
    assert_eq!(std::fs::read(out.join("debug/ingest.geojson")).unwrap(), first);
    assert_eq!(std::fs::read(out.join("debug/mark.geojson")).unwrap(), first_mark);
    let o = build(&cfg, &out, &cache, &["--debug-geojson", "--no-cache"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read(out.join("debug/ingest.geojson")).unwrap(), first);
    assert_eq!(cache_states(&report(&out)), cold());

    assert_eq!(std::fs::read(out.join("debug/mark.geojson")).unwrap(), first_mark);

    assert_eq!(std::fs::read(out.join("segments.svg")).unwrap(), first_svg);
    // Packing and every file written from it are deterministic too.
    assert!(packed_files(&out) == first_packed, "session files, assembly guide or model.3mf differ between builds");
    assert!(out.join("debug/segment.geojson").exists());

    // Every piece is a closed, manifold, outward solid that fits the printer
    // (extents checked against the bed diagonal: segment places pieces rotated).
    // (tests/pieces_real.rs checks them with admesh and PrusaSlicer too.)
    let all = report(&out)["pieces"].as_array().unwrap().clone();
    let (pieces, broken): (Vec<_>, Vec<_>) = all.iter().partition(|p| p["file"].is_string());
    assert!(pieces.len() > 20, "{} pieces", pieces.len());
    assert!(broken.is_empty(), "pieces that failed the mesh check: {broken:?}");
    let diag = 200f64.hypot(250.0);
    for p in &pieces {
        let file = out.join(p["file"].as_str().unwrap());
        let (solid, _) = landscaper_design::stl::read_stl(&std::fs::read(&file).unwrap()).unwrap();
        let r = landscaper_design::check(&solid);
        r.is_printable([diag, diag, 200.0]).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert_eq!(r.triangles, p["triangles"].as_u64().unwrap() as usize);
    }
    assert_eq!(std::fs::read_dir(out.join("pieces")).unwrap().count(), pieces.len());
    assert!(out.join("model.3mf").exists());

    // Every session is within the 12 h cap but for a piece alone, and the
    // report says how much filament to buy per material.
    let r = report(&out);
    for s in r["sessions"].as_array().unwrap() {
        let (minutes, n) = (s["print_minutes"].as_f64().unwrap(), s["pieces"].as_array().unwrap().len());
        assert!(minutes <= 720.0 + 1e-6 || n == 1, "session over 12 h: {s}");
    }
    for m in r["materials"].as_array().unwrap() {
        let (buy, g) = (m["buy_kg"].as_f64().unwrap(), m["filament_g"].as_f64().unwrap());
        assert!(buy >= 1.15 * g / 1000.0 && buy <= 1.15 * g / 1000.0 + 0.1 + 1e-9, "{m}");
    }
    reprints(&cfg, &out, &cache, &r);

    // `stages` shows the key and that it is cached; gc keeps it, clear removes it.
    let o = landscaper(&["stages", cfg.to_str().unwrap(), "--cache-dir", cache.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(text.contains(stage(&r, "ingest")["key"].as_str().unwrap()) && text.contains("yes"), "{text}");
    // A damaged blob is not shown as cached (the build would recompute it).
    let key = stage(&r, "pack")["key"].as_str().unwrap();
    let blob = cache.join(format!("v1/pack/{key}.blob"));
    let mut bytes = std::fs::read(&blob).unwrap();
    let mid = bytes.len() / 2;
    bytes[mid] ^= 1;
    std::fs::write(&blob, &bytes).unwrap();
    let o = landscaper(&["stages", cfg.to_str().unwrap(), "--cache-dir", cache.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    let line = text.lines().find(|l| l.starts_with("pack")).unwrap();
    assert!(line.contains("damaged"), "{text}");
    bytes[mid] ^= 1;
    std::fs::write(&blob, &bytes).unwrap();
    let o = landscaper(&["cache", "gc", cfg.to_str().unwrap(), "--cache-dir", cache.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("removed 0 blobs"), "{}", String::from_utf8_lossy(&o.stdout));
    let o = landscaper(&["cache", "clear", "--cache-dir", cache.to_str().unwrap()]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("removed 10 blobs"), "{}", String::from_utf8_lossy(&o.stdout));
}

/// A reprint of three codes of the build in `out` (cached in `cache`): new
/// sessions holding exactly those pieces, nothing rebuilt or cached anew;
/// an unknown code or an empty cache is an input error.
fn reprints(cfg: &std::path::Path, out: &std::path::Path, cache: &std::path::Path, r: &serde_json::Value) {
    let pieces = r["pieces"].as_array().unwrap();
    let code = |layer: &str, k: usize| {
        pieces.iter().filter(|p| p["layer"] == layer).nth(k).unwrap()["code"].as_str().unwrap().to_string()
    };
    let codes = [code("base", 0), code("base", 1), code("forest", 0)];
    let blobs = || walkdir(cache).len();
    let before = blobs();
    let (c, o, k) = (cfg.to_str().unwrap(), out.to_str().unwrap(), cache.to_str().unwrap());
    let mut args = vec!["reprint", c];
    args.extend(codes.iter().map(String::as_str));
    args.extend(["--out", o, "--cache-dir", k, "-q"]);
    let run = landscaper(&args);
    assert!(run.status.success(), "{}", stderr(&run));
    assert_eq!(blobs(), before, "a reprint stores nothing new");
    let rp: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("reprint/reprint.json")).unwrap()).unwrap();
    let mut got: Vec<String> = rp["sessions"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|s| {
            assert!(out.join("reprint").join(s["file"].as_str().unwrap()).is_file(), "{s}");
            s["pieces"].as_array().unwrap().iter().map(|p| p.as_str().unwrap().to_string()).collect::<Vec<_>>()
        })
        .collect();
    got.sort();
    let mut want = codes.to_vec();
    want.sort();
    assert_eq!(got, want);
    // two materials: at least two sessions
    assert!(rp["sessions"].as_array().unwrap().len() >= 2, "{rp}");
    let bad = landscaper(&["reprint", c, "NOPE-C9R9", "--out", o, "--cache-dir", k]);
    assert_eq!(bad.status.code(), Some(2), "{}", stderr(&bad));
    assert!(stderr(&bad).contains("NOPE-C9R9"), "{}", stderr(&bad));
    let empty = tempfile::tempdir().unwrap();
    let cold = landscaper(&["reprint", c, &codes[0], "--out", o, "--cache-dir", empty.path().to_str().unwrap()]);
    assert_eq!(cold.status.code(), Some(2), "{}", stderr(&cold));
    assert!(stderr(&cold).contains("landscaper build"), "{}", stderr(&cold));
}

/// Every file under `dir`.
fn walkdir(dir: &std::path::Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(walkdir(&p));
        } else {
            out.push(p);
        }
    }
    out
}

/// Two DEM halves are read as one terrain. (What the town's data does
/// downstream is the pieces test's; here the ingest stage alone, as `check`
/// runs it.)
#[test]
fn bayreuth_from_two_dem_halves() {
    if shared_data("bayreuth/north-bayreuth.osm.pbf").is_none() {
        return;
    }
    let cfg = landscaper_model::Config::load(&root().join("configs/bayreuth.json")).unwrap();
    let s = landscaper::build::check(&cfg, None, true).unwrap();
    assert_eq!(s["dem_files"], 2);
    assert_eq!(s["crs"].as_str().unwrap(), "EPSG:32632 (WGS 84 / UTM zone 32N)");
    let b = s["classes"]["buildings"]["areas"].as_u64().unwrap();
    assert!(b > 500, "a town with about 1,000 buildings: {b}");
    assert!(s["classes"]["forest"]["areas"].as_u64().unwrap() > 5);
}

#[test]
fn a_region_outside_the_dem_is_an_input_error() {
    let Some(text) = andorra_config("") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let outside = text.replace("[1.56, 42.50, 1.62, 42.55]", "[5.0, 45.0, 5.1, 45.1]");
    let cfg = write_config(dir.path(), "outside.json", &outside);
    // check reads the inputs as build does and finds it first.
    let o = landscaper(&["check", cfg.to_str().unwrap(), "--cache-dir", dir.path().join("c").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("lies outside the DEM"), "{}", stderr(&o));
    let o = build(&cfg, &dir.path().join("o"), &dir.path().join("c"), &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("lies outside the DEM"), "{}", stderr(&o));
    assert!(!dir.path().join("o/report.json").exists(), "no output on failure");

    // Longitude and latitude swapped: a valid region elsewhere, and a hint.
    let swapped = text.replace("[1.56, 42.50, 1.62, 42.55]", "[42.50, 1.56, 42.55, 1.62]");
    let cfg = write_config(dir.path(), "swapped.json", &swapped);
    let o = landscaper(&["check", cfg.to_str().unwrap(), "--no-cache"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("with longitude and latitude swapped"), "{}", stderr(&o));

    // Partly inside: the message says how much. andorra_srtm3.tif ends at 1.78 E.
    let partly = text.replace("[1.56, 42.50, 1.62, 42.55]", "[1.74, 42.50, 1.82, 42.55]");
    let cfg = write_config(dir.path(), "partly.json", &partly);
    let o = build(&cfg, &dir.path().join("o"), &dir.path().join("c"), &[]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("% of the region is covered"), "{}", stderr(&o));
}

/// What `check` prints before a build: the region's and the DEM's extent,
/// the model's size, and what it will cost.
#[test]
fn check_prints_the_extents_and_an_estimate() {
    let Some(text) = andorra_config("") else { return };
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(dir.path(), "m.json", &text);
    let o = landscaper(&["check", cfg.to_str().unwrap(), "--no-cache"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    let region = "region: lon 1.5600..1.6200, lat 42.5000..42.5500; the DEM covers";
    assert!(out.contains(region) && out.contains("EPSG:4326"), "{out}");
    assert!(out.contains("model: 502 × 563 mm"), "{out}");
    let line = out.lines().find(|l| l.starts_with("estimate: about ")).unwrap_or_else(|| panic!("{out}"));
    assert!(line.contains("pieces in") && line.contains("kg of filament") && line.contains("h of printing"), "{line}");
}

#[test]
fn changing_one_parameter_reruns_only_the_stages_below_it() {
    // A quarter of the example's area: which stages rerun does not depend on its size.
    let Some(base) = andorra_config("") else { return };
    let base = base.replace("[1.56, 42.50, 1.62, 42.55]", "[1.56, 42.50, 1.59, 42.525]");
    let dir = tempfile::tempdir().unwrap();
    let (out, cache) = (dir.path().join("out"), dir.path().join("cache"));
    let run = |extra: &str| {
        let text = base.replacen("{ \"region\"", &format!("{{ {extra} \"region\""), 1);
        let cfg = write_config(dir.path(), "m.json", &text);
        let o = build(&cfg, &out, &cache, &[]);
        assert!(o.status.success(), "{}", stderr(&o));
        cache_states(&report(&out))
    };
    run("");
    assert_eq!(run(""), reruns(&[]));
    // mark reads the priorities, and so do the forests (their trees keep
    // clear of the classes above them); nothing else above mark does.
    let prio = r#""priorities": ["water", "forest"],"#;
    assert_eq!(run(prio), reruns(&["forests", "vegetation", "mark", "segment", "design", "pack"]));
    // triangulate reads its error bound; mark is below it.
    let tri = r#""priorities": ["water", "forest"], "triangulation": { "max_error_mm": 0.1 },"#;
    assert_eq!(run(tri), reruns(&["triangulate", "mark", "segment", "design", "pack"]));
    // segment reads the segmentation search; nothing above it does.
    let seg = r#""priorities": ["water", "forest"], "triangulation": { "max_error_mm": 0.1 }, "segmentation": { "rotations": 4 },"#;
    assert_eq!(run(seg), reruns(&["segment", "design", "pack"]));
    // Ingest and the forests read the scale; everything is below them.
    let scale = r#""priorities": ["water", "forest"], "triangulation": { "max_error_mm": 0.1 }, "scale": 12000, "fit_offset_mm": 0.3,"#;
    assert_eq!(run(scale), cold());
    // The fit offset is read by ingest too (paths are widened to the printed
    // minimum plus the clearance): everything reruns but the trees and the roofs.
    let offset = r#""priorities": ["water", "forest"], "triangulation": { "max_error_mm": 0.1 }, "scale": 12000, "fit_offset_mm": 0.5,"#;
    let trees_kept = ["ingest", "triangulate", "mark", "segment", "design", "pack"];
    assert_eq!(run(offset), reruns(&trees_kept));
    // The engraved codes are read by design alone: design and pack rerun, everything above them hits.
    let labels = r#""priorities": ["water", "forest"], "triangulation": { "max_error_mm": 0.1 }, "scale": 12000, "fit_offset_mm": 0.5, "labels": { "depth_mm": 0.4 },"#;
    assert_eq!(run(labels), reruns(&["design", "pack"]));
    // The packing spacing is read by pack alone.
    let spacing = r#""priorities": ["water", "forest"], "triangulation": { "max_error_mm": 0.1 }, "scale": 12000, "fit_offset_mm": 0.5, "labels": { "depth_mm": 0.4 }, "pack": { "spacing_mm": 4 },"#;
    assert_eq!(run(spacing), reruns(&["pack"]));
    // The simulation's seed reruns the trees, design and pack; the cones'
    // shape only design and pack.
    let seed = r#""priorities": ["water", "forest"], "triangulation": { "max_error_mm": 0.1 }, "scale": 12000, "fit_offset_mm": 0.5, "labels": { "depth_mm": 0.4 }, "pack": { "spacing_mm": 4 }, "vegetation": { "seed": 3 },"#;
    assert_eq!(run(seed), reruns(&["vegetation", "design", "pack"]));
    let cones = r#""priorities": ["water", "forest"], "triangulation": { "max_error_mm": 0.1 }, "scale": 12000, "fit_offset_mm": 0.5, "labels": { "depth_mm": 0.4 }, "pack": { "spacing_mm": 4 }, "vegetation": { "seed": 3, "cone_height_ratio": 0.8 },"#;
    assert_eq!(run(cones), reruns(&["design", "pack"]));
    // The roofs' seed reruns the roofs, design and pack; the lowest wall only design and pack.
    let roofs = r#""priorities": ["water", "forest"], "triangulation": { "max_error_mm": 0.1 }, "scale": 12000, "fit_offset_mm": 0.5, "labels": { "depth_mm": 0.4 }, "pack": { "spacing_mm": 4 }, "vegetation": { "seed": 3, "cone_height_ratio": 0.8 }, "buildings": { "seed": 5 },"#;
    assert_eq!(run(roofs), reruns(&["roofs", "design", "pack"]));
    let walls = r#""priorities": ["water", "forest"], "triangulation": { "max_error_mm": 0.1 }, "scale": 12000, "fit_offset_mm": 0.5, "labels": { "depth_mm": 0.4 }, "pack": { "spacing_mm": 4 }, "vegetation": { "seed": 3, "cone_height_ratio": 0.8 }, "buildings": { "seed": 5, "min_wall_mm": 0.8 },"#;
    assert_eq!(run(walls), reruns(&["design", "pack"]));
}

/// A build that cannot make every piece printable writes what it can, lists
/// the missing pieces with the reason, and exits 3; `--allow-incomplete`
/// accepts that with exit 0.
#[test]
fn a_build_that_leaves_pieces_out_exits_3() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = landscaper::demo::write_inputs(&dir.path().join("input")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&cfg).unwrap()).unwrap();
    // A printer 4 mm high: the base pieces are taller and too rugged for shells.
    v["printer"] = serde_json::json!({ "max_height_mm": 4.0 });
    std::fs::write(&cfg, serde_json::to_string(&v).unwrap()).unwrap();
    let (out, cache) = (dir.path().join("out"), dir.path().join("cache"));
    let o = build(&cfg, &out, &cache, &[]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("incomplete") && err.contains("mm tall") && err.contains("--allow-incomplete"), "{err}");
    let r = report(&out);
    let unplaced = r["unplaced"].as_array().unwrap();
    assert!(!unplaced.is_empty());
    for u in unplaced {
        assert!(err.contains(u["code"].as_str().unwrap()), "{} is named: {err}", u["code"]);
    }
    assert!(out.join("preview.png").exists() && out.join("model.3mf").exists());
    let o = build(&cfg, &out, &cache, &["--allow-incomplete"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stderr(&o).contains("incomplete"));
}
