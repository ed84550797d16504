//! A broken config gives one clear message and exit code 2.

mod common;
use common::*;

fn fails_with(text: &str, args_before: &str, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let cfg = write_config(dir.path(), "model.json", text);
    let out = landscaper(&[args_before, cfg.to_str().unwrap()]);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "exit code; stderr: {err}");
    assert_eq!(err.lines().filter(|l| l.starts_with("error:")).count(), 1, "one message: {err}");
    for e in expect {
        assert!(err.contains(e), "stderr should contain {e:?}: {err}");
    }
    assert!(err.contains("model.json"), "names the file: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

const OK: &str = r#"{ "region": { "bbox": [1.56, 42.50, 1.62, 42.55] }, "inputs": { "dem": ["a.tif"] } }"#;

#[test]
fn bad_json() {
    fails_with(
        "{ \"region\": { \"bbox\": [1, 2, 3, 4] },\n  \"inputs\": { \"dem\": [\"a.tif\"] ",
        "check",
        &["model.json:2:", "EOF"],
    );
}

#[test]
fn wrong_type() {
    let text = OK.replace("\"inputs\"", "\"scale\": \"big\",\n \"inputs\"");
    fails_with(&text, "check", &["model.json:1:", "scale", "invalid type: string \"big\", expected f64"]);
}

#[test]
fn unknown_field() {
    let text = OK.replace("\"inputs\"", "\"fit_ofset_mm\": 0.3, \"inputs\"");
    fails_with(&text, "check", &["unknown field `fit_ofset_mm`", "fit_offset_mm"]);
}

#[test]
fn unknown_nested_field_names_its_path() {
    let text = OK.replace(
        "\"inputs\"",
        "\"printer\": { \"bed\": { \"rectangle\": [200, 250] }, \"max_hieght_mm\": 180 }, \"inputs\"",
    );
    fails_with(&text, "check", &["printer", "unknown field `max_hieght_mm`", "max_height_mm"]);
}

#[test]
fn invalid_value() {
    let text = OK.replace("\"inputs\"", "\"scale\": -5, \"inputs\"");
    fails_with(&text, "check", &["scale", "positive"]);
    let text = OK.replace("[1.56, 42.50, 1.62, 42.55]", "[1.62, 42.50, 1.56, 42.55]");
    fails_with(&text, "check", &["region.bbox", "min < max"]);
    let text = OK.replace("\"inputs\"", "\"priorities\": [\"lakes\"], \"inputs\"");
    fails_with(&text, "check", &["priorities[0]", "unknown class `lakes`", "water"]);
    let text = OK.replace("\"inputs\"", "\"pillars\": { \"enabled\": true, \"shell_mm\": 0.2 }, \"inputs\"");
    fails_with(&text, "check", &["pillars.shell_mm", "thinner than the nozzle"]);
    let text = OK.replace("\"inputs\"", "\"pillars\": { \"spacing_mm\": 0 }, \"inputs\"");
    fails_with(&text, "check", &["pillars.spacing_mm", "positive"]);
}

#[test]
fn bad_tag_rule() {
    let text =
        OK.replace("\"inputs\"", r#""features": [{ "name": "w", "tags": ["natural="], "kind": "area" }], "inputs""#);
    fails_with(&text, "check", &["features[0]", "tag rule `natural=`"]);
}

#[test]
fn missing_input_file() {
    fails_with(OK, "check", &["a.tif", "cannot open the DEM input", "inputs"]);
    fails_with(OK, "build", &["a.tif"]);
}

#[test]
fn missing_config_file() {
    let out = landscaper(&["check", "/nonexistent/model.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("/nonexistent/model.json: cannot read the config"));
}

#[test]
fn schema_is_json_schema_of_the_config() {
    let out = landscaper(&["schema"]);
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let props = v["properties"].as_object().unwrap();
    for field in ["region", "scale", "printer", "inputs", "features", "fit_offset_mm", "segmentation", "output"] {
        assert!(props.contains_key(field), "{field}");
    }
    assert_eq!(v["additionalProperties"], serde_json::json!(false));
}

#[test]
fn clearances_and_widths_out_of_range() {
    let text = OK.replace("\"inputs\"", "\"fit_offset_mm\": 3, \"inputs\"");
    fails_with(&text, "check", &["fit_offset_mm", "total clearance", "coupon"]);
    let class = |extra: &str| {
        OK.replace(
            "\"inputs\"",
            &format!(r#""features": [{{ "name": "roads", "kind": "path", "tags": ["highway"], {extra} }}], "inputs""#),
        )
    };
    fails_with(&class(r#""min_printed_width_mm": 0.3"#), "check", &["features[0]", "min_printed_width_mm", "0.5"]);
    fails_with(&class(r#""fit_offset_mm": -0.1"#), "check", &["features[0]", "fit_offset_mm"]);
    // The bed width of earlier versions is gone: its meaning changed.
    fails_with(&class(r#""min_width_mm": 1.2"#), "check", &["unknown field `min_width_mm`", "min_printed_width_mm"]);
}

/// Work a build cannot finish is a config error before anything is read:
/// these once aborted with an allocation failure (exit 134) or ran for hours.
#[test]
fn work_beyond_the_limits() {
    let with = |extra: &str| OK.replace("\"inputs\"", &format!("{extra}, \"inputs\""));
    let rotations = with(r#""segmentation": { "rotations": 4294967295 }"#);
    fails_with(&rotations, "check", &["segmentation.rotations", "4294967295", "more than 90"]);
    let translations = with(r#""segmentation": { "translations": 1000 }"#);
    fails_with(&translations, "check", &["segmentation.translations", "more than 50"]);
    let both = with(r#""segmentation": { "rotations": 90, "translations": 50 }"#);
    fails_with(&both, "check", &["225000 grid configurations", "lower rotations or translations"]);
    fails_with(&with(r#""scale": 1"#), "check", &["scale", "at most 10 m a side", "use a scale of 1:"]);
    // The same for build, before any input is read.
    fails_with(&with(r#""scale": 1"#), "build", &["at most 10 m a side"]);
}

/// The name becomes the output folder: one path component, no escape from
/// `out/`, no control characters (a NUL once failed only after a full build).
#[test]
fn a_name_that_is_not_a_file_name() {
    let with = |name: &str| OK.replace("\"inputs\"", &format!("\"name\": {}, \"inputs\"", serde_json::json!(name)));
    fails_with(&with("../../x"), "check", &["name", "path separator", "output.dir"]);
    fails_with(&with(".."), "build", &["name", "directory reference"]);
    fails_with(&with("a\u{0}b"), "build", &["name", "control character"]);
    fails_with(&with(""), "check", &["name", "is empty"]);
    fails_with(&with(&"x".repeat(300)), "check", &["name", "longer than 200"]);
}

/// A zero or tiny longest edge once failed in the triangulation stage
/// without naming the file.
#[test]
fn a_longest_edge_too_short() {
    let with =
        |v: &str| OK.replace("\"inputs\"", &format!("\"triangulation\": {{ \"max_edge_mm\": {v} }}, \"inputs\""));
    fails_with(&with("0"), "check", &["triangulation.max_edge_mm", "at least 0.5 mm", "got 0"]);
    fails_with(&with("0.01"), "build", &["triangulation.max_edge_mm"]);
}

#[test]
fn a_tag_rule_with_two_equals_signs() {
    let text = OK.replace(
        "\"inputs\"",
        r##""features": [{ "name": "forest", "kind": "area", "tags": ["landuse==forest"], "color": "#2e7d32" }], "inputs""##,
    );
    fails_with(&text, "check", &["landuse==forest", "write one `=`", "`landuse=forest`"]);
}

/// A bow-tie region (its two halves cancel: area about 0) was once accepted.
#[test]
fn a_region_polygon_that_crosses_itself() {
    let text = OK.replace(
        r#""bbox": [1.56, 42.50, 1.62, 42.55]"#,
        r#""polygon": [[1.56, 42.50], [1.62, 42.55], [1.62, 42.50], [1.56, 42.55]]"#,
    );
    fails_with(&text, "check", &["region.polygon", "crosses edge 3", "without crossing edges"]);
    fails_with(&text, "build", &["region.polygon", "crosses"]);
}

/// A rectangle in the model CRS needs that CRS; the scale comes from
/// `scale` or from `model_width_mm`, not both.
#[test]
fn a_rectangle_without_a_crs_and_two_scales() {
    let rect = OK.replace(r#""bbox": [1.56, 42.50, 1.62, 42.55]"#, r#""rect": [370000, 6160000, 374000, 6163000]"#);
    fails_with(&rect, "check", &["region.rect", "set `crs`"]);
    let upside_down = rect
        .replace("6160000, 374000, 6163000", "6163000, 374000, 6160000")
        .replace("{ \"region\"", "{ \"crs\": \"EPSG:2154\", \"region\"");
    fails_with(&upside_down, "check", &["region.rect", "min < max"]);
    let both = OK.replace("\"inputs\"", "\"scale\": 25000, \"model_width_mm\": 200, \"inputs\"");
    fails_with(&both, "check", &["model_width_mm", "not both"]);
    let zero = OK.replace("\"inputs\"", "\"model_width_mm\": 0, \"inputs\"");
    fails_with(&zero, "build", &["model_width_mm", "at least 1 mm"]);
}

#[test]
fn a_tag_rule_with_a_space_in_its_key() {
    let text = OK.replace(
        "\"inputs\"",
        r##""features": [{ "name": "forest", "kind": "area", "tags": ["land use=forest"], "color": "#2e7d32" }], "inputs""##,
    );
    fails_with(&text, "check", &["features[0]", "land use=forest", "has a space"]);
}

#[test]
fn buildings_out_of_range() {
    for (section, expect) in [
        (r#"{ "storey_m": 0.2 }"#, ["buildings.storey_m", "between 1 and 10"]),
        (r#"{ "classes": ["houses"] }"#, ["buildings.classes[0]", "unknown class `houses`"]),
        (r#"{ "roof_shapes": { "gabled": 0 } }"#, ["buildings.roof_shapes", "at least one above zero"]),
        (r#"{ "roof_shapes": { "domed": 1 } }"#, ["buildings.roof_shapes", "domed"]),
        (r#"{ "pitch_deg": { "gabled": 80 } }"#, ["buildings.pitch_deg.gabled", "between 1 and 75"]),
        (r#"{ "types": { "house": { "walls_m": 0 } } }"#, ["buildings.types.house.walls_m", "between 0.5 and 500"]),
        (
            r#"{ "untagged": [{ "below_m2": 100, "walls_m": 3 }, { "below_m2": 50, "walls_m": 6 }] }"#,
            ["buildings.untagged[1].below_m2", "must grow"],
        ),
    ] {
        let text = OK.replace("\"inputs\"", &format!("\"buildings\": {section}, \"inputs\""));
        fails_with(&text, "check", &expect);
    }
}

#[test]
fn vegetation_out_of_range() {
    for (section, expect) in [
        (r#"{ "interaction": 0.5 }"#, ["vegetation.interaction", "between 1 and 3"]),
        (r#"{ "classes": ["woods"] }"#, ["vegetation.classes[0]", "unknown class `woods`"]),
        (r#"{ "default_species": "oak" }"#, ["vegetation.default_species", "`oak` is not in vegetation.species"]),
        (r#"{ "min_height_mm": 5, "max_height_mm": 2 }"#, ["vegetation.min_height_mm", "must not exceed"]),
        (
            r#"{ "species": { "needleleaved": { "name": "pine", "crown_mean_m": 4, "max_radius_m": 1, "density_per_ha": 500, "shade_survival": 0.1, "senescence": 0.01 } } }"#,
            ["vegetation.species.needleleaved.max_radius_m", "half the mean crown"],
        ),
    ] {
        let text = OK.replace("\"inputs\"", &format!("\"vegetation\": {section}, \"inputs\""));
        fails_with(&text, "check", &expect);
    }
}
