//! Bad input data gives one clear message naming the file, and exit code 2.

mod common;
use common::*;

/// Builds a config where the DEM and/or OSM file is replaced by `bytes`;
/// `check` must find the same error first (it reads the inputs as a build
/// does), then `build` is run.
fn build_with(dem: Option<&[u8]>, osm: Option<&[u8]>) -> Option<(std::process::Output, String)> {
    let checked = run_with("check", dem, osm)?;
    assert_eq!(checked.0.status.code(), Some(2), "check must reject what build rejects: {}", checked.1);
    run_with("build", dem, osm)
}

fn run_with(cmd: &str, dem: Option<&[u8]>, osm: Option<&[u8]>) -> Option<(std::process::Output, String)> {
    let real_dem = shared_data("andorra/andorra_srtm3.tif")?;
    let real_osm = shared_data("andorra/andorra.osm.pbf")?;
    let dir = tempfile::tempdir().unwrap();
    let dem_path = match dem {
        Some(b) => {
            let p = dir.path().join("broken.tif");
            std::fs::write(&p, b).unwrap();
            p
        }
        None => real_dem,
    };
    let osm_path = match osm {
        Some(b) => {
            let p = dir.path().join("broken.osm.pbf");
            std::fs::write(&p, b).unwrap();
            p
        }
        None => real_osm,
    };
    let text = format!(
        r#"{{ "region": {{ "bbox": [1.56, 42.50, 1.62, 42.55] }}, "inputs": {{ "dem": [{:?}], "osm": [{:?}] }} }}"#,
        dem_path.display().to_string(),
        osm_path.display().to_string()
    );
    let cfg = write_config(dir.path(), "m.json", &text);
    let out_dir = dir.path().join("out");
    let o = if cmd == "check" {
        landscaper(&["check", cfg.to_str().unwrap(), "--no-cache"])
    } else {
        landscaper(&["build", cfg.to_str().unwrap(), "--out", out_dir.to_str().unwrap(), "--no-cache", "-q"])
    };
    assert!(!out_dir.join("report.json").exists() || o.status.success(), "no report on failure");
    let err = stderr(&o);
    Some((o, err))
}

fn assert_input_error(r: Option<(std::process::Output, String)>, file: &str, words: &[&str]) {
    let Some((o, err)) = r else { return };
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(file), "names {file}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for w in words {
        assert!(err.to_lowercase().contains(&w.to_lowercase()), "{w:?} in {err}");
    }
}

#[test]
fn truncated_tiff() {
    let Some(tif) = shared_data("andorra/andorra_srtm3.tif") else {
        return;
    };
    let bytes = std::fs::read(tif).unwrap();
    assert_input_error(build_with(Some(&bytes[..bytes.len() / 2]), None), "broken.tif", &[]);
    assert_input_error(build_with(Some(&bytes[..100]), None), "broken.tif", &[]);
}

#[test]
fn not_a_tiff() {
    assert_input_error(build_with(Some(b"this is not a tiff file at all"), None), "broken.tif", &[]);
}

#[test]
fn truncated_pbf() {
    let Some(pbf) = shared_data("andorra/andorra.osm.pbf") else {
        return;
    };
    let bytes = std::fs::read(pbf).unwrap();
    assert_input_error(build_with(None, Some(&bytes[..bytes.len() / 3])), "broken.osm.pbf", &[]);
}

#[test]
fn garbage_pbf() {
    assert_input_error(
        build_with(None, Some(&[0x00, 0x00, 0x00, 0x0d, 0xff, 0xfe, 0x01, 0x02, 0x03])),
        "broken.osm.pbf",
        &[],
    );
}

#[test]
fn osm_file_without_objects_in_the_region_is_a_warning() {
    let Some(pbf) = shared_data("bayreuth/north-bayreuth.osm.pbf") else {
        return;
    };
    let Some(text) = andorra_config("") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let osm = shared_data("andorra/andorra.osm.pbf").unwrap();
    let text = text.replace(&osm.display().to_string(), &pbf.display().to_string());
    let cfg = write_config(dir.path(), "m.json", &text);
    let out_dir = dir.path().join("out");
    let o = landscaper(&["build", cfg.to_str().unwrap(), "--out", out_dir.to_str().unwrap(), "--no-cache"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("no OSM objects of any feature class in the region"), "{}", stderr(&o));
    assert!(stderr(&o).contains("north-bayreuth.osm.pbf"), "{}", stderr(&o));
}

/// Log lines written to a file or a pipe carry no ANSI colour codes (only a
/// terminal gets colours, and never with `NO_COLOR` set).
#[test]
fn logs_to_a_pipe_have_no_colour_codes() {
    let dir = tempfile::tempdir().unwrap();
    let cfg = landscaper::demo::write_inputs(dir.path()).unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_landscaper"))
        .args(["-v", "check", cfg.to_str().unwrap(), "--no-cache"])
        .env_remove("NO_COLOR")
        .output()
        .unwrap();
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("INFO"), "the -v log is on stderr: {err}");
    assert!(!err.contains('\u{1b}'), "colour codes in a pipe: {err:?}");
}

#[test]
fn slicing_a_model_not_yet_built_says_to_build_it() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("dem.tif"), b"").unwrap();
    std::fs::write(dir.path().join("map.osm"), b"").unwrap();
    let text =
        r#"{ "region": { "bbox": [1.56, 42.50, 1.62, 42.55] }, "inputs": { "dem": ["dem.tif"], "osm": ["map.osm"] } }"#;
    let cfg = write_config(dir.path(), "m.json", text);
    let out = dir.path().join("nothing-here");
    let o = landscaper(&["slice", cfg.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("report.json") && err.contains("build the model first"), "{err}");
}
