//! The inputs of `landscaper coupon`: a fit test to print before a model.
//!
//! The coupon is a small model built through the same pipeline as any other:
//! a flat DEM and an OSM file generated in code, and a config that takes the
//! printer, the base, the labels and the print settings from the user's
//! config (or the defaults). Its base is one strip holding five square beds,
//! each with its own clearance around the configured `fit_offset_mm`
//! ([`STEPS_MM`]: 0.2, 0.3, 0.4, 0.5 and 0.6 mm for the default 0.4), every
//! square a class of its own (codes `A`, `C`, `D`, `E`, `F` from west to
//! east), and a footpath as narrow as the model's paths print (code `P`).
//! [`guide`] is the text the user reads to set `fit_offset_mm` from it.
//!
//! Like the demo's, the files are the same byte for byte on every call.

use std::path::{Path, PathBuf};

use landscaper_model::{Config, FeatureClass, FeatureKind};
use serde_json::json;

use crate::demo::osm::{LocalFrame, OsmBuilder};

/// The DEM's file name.
pub const DEM_FILE: &str = "coupon_dem.tif";
/// The OSM file's name.
pub const OSM_FILE: &str = "coupon.osm";
/// The config's file name.
pub const CONFIG_FILE: &str = "coupon.json";
/// The coupon's scale: 1 m is 0.1 mm, so that OSM's 1e-7° steps are about
/// a micrometre in the model.
const SCALE: f64 = 10000.0;
/// The clearances tried, around the configured one (mm): from 0.2 mm less
/// (or zero) in steps of 0.1 mm.
pub const STEPS_MM: [f64; 5] = [-0.2, -0.1, 0.0, 0.1, 0.2];
/// The square classes' names (their codes are these letters; `b` would
/// clash with the base's `B`).
const NAMES: [&str; 5] = ["a", "c", "d", "e", "f"];
/// The path class's name (code `P`).
pub const PATH_CLASS: &str = "path";
/// A square's side, the gap between two beds and the margin around them (model mm).
const SIDE_MM: f64 = 8.0;
const GAP_MM: f64 = 3.0;
const MARGIN_MM: f64 = 4.0;
/// The path's centre line: this far from the strip's southern edge (model mm).
const PATH_Y_MM: f64 = 3.5;
/// Where the squares start, north of the path (model mm).
const SQUARES_Y_MM: f64 = 7.0;
/// The DEM's elevation (m): flat, so the base is as thick as configured.
const ELEVATION_M: f32 = 100.0;
/// DEM pixels per degree (one arc-second).
const DEM_PER_DEGREE: f64 = 3600.0;

/// The local frame: metres east and north of the region's south-west
/// corner, near the equator in UTM zone 32.
const FRAME: LocalFrame = LocalFrame { lon0: 9.0, lat0: 1.0, m_per_deg_lon: 111_302.6, m_per_deg_lat: 110_574.4 };

/// One bed of the coupon and its piece.
#[derive(Clone, Debug, PartialEq)]
pub struct Test {
    /// The class (layer) name; its piece's code is its capital.
    pub class: String,
    /// The total clearance between the piece and its bed (mm).
    pub clearance_mm: f64,
}

/// What [`write_inputs`] wrote.
#[derive(Clone, Debug)]
pub struct Coupon {
    /// The coupon's config.
    pub config: PathBuf,
    /// The beds from west to east.
    pub tests: Vec<Test>,
    /// The path piece's printed width (mm) and clearance.
    pub path_width_mm: f64,
    /// The path's clearance (mm).
    pub path_clearance_mm: f64,
    /// The configured clearance the steps are around (mm).
    pub fit_offset_mm: f64,
}

/// The strip's size in model mm.
fn strip_mm() -> [f64; 2] {
    let n = NAMES.len() as f64;
    [2.0 * MARGIN_MM + n * SIDE_MM + (n - 1.0) * GAP_MM, SQUARES_Y_MM + SIDE_MM + MARGIN_MM]
}

/// Model mm to the frame's metres.
fn m([x, y]: [f64; 2]) -> [f64; 2] {
    [x * SCALE / 1000.0, y * SCALE / 1000.0]
}

/// The region `[lon_min, lat_min, lon_max, lat_max]`.
fn region() -> [f64; 4] {
    let [lon0, lat0] = FRAME.lonlat([0.0, 0.0]);
    let [lon1, lat1] = FRAME.lonlat(m(strip_mm()));
    [lon0, lat0, lon1, lat1]
}

/// The class of `source` to copy (by name, else the first of `kind`, else
/// the default set's), renamed to `name` and selecting `coupon=<name>`.
fn class_like(source: &[FeatureClass], want: &str, kind: FeatureKind, name: &str) -> FeatureClass {
    let defaults = landscaper_model::default_feature_classes();
    let pick = |list: &[FeatureClass]| {
        list.iter().find(|c| c.name == want).or_else(|| list.iter().find(|c| c.kind == kind)).cloned()
    };
    let mut c = pick(source).or_else(|| pick(&defaults)).expect("the default classes have areas and paths");
    // (a class without a material prints in one of its own name)
    c.material = Some(c.material.clone().unwrap_or_else(|| c.name.clone()));
    c.name = name.into();
    c.tags = vec![format!("coupon={name}")];
    c.exclude.clear();
    c.widths_m.clear();
    c.shared = false;
    c.min_area_mm2 = c.min_area_mm2.min(1.0);
    c
}

/// The coupon's config (JSON) for a model configured as `source`, and its beds.
fn config_json(source: &Config) -> (String, Vec<Test>, FeatureClass) {
    let c = source.fit_offset_mm;
    let squares = class_like(&source.features, "water", FeatureKind::Area, NAMES[0]);
    let mut features = Vec::new();
    let mut tests = Vec::new();
    // (from zero up where the configured clearance is under 0.2 mm)
    let lo = (c + STEPS_MM[0]).max(0.0);
    for (name, step) in NAMES.iter().zip(STEPS_MM) {
        let clearance = ((lo + step - STEPS_MM[0]) * 1000.0).round() / 1000.0;
        let mut class = squares.clone();
        class.name = name.to_string();
        class.tags = vec![format!("coupon={name}")];
        class.fit_offset_mm = Some(clearance);
        features.push(class);
        tests.push(Test { class: name.to_string(), clearance_mm: clearance });
    }
    let mut path = class_like(&source.features, "paths", FeatureKind::Path, PATH_CLASS);
    // Narrower than anything prints: ingest widens it to the printed minimum.
    path.width_m = 0.1;
    features.push(path.clone());
    // As thin as the beds allow (a fit test needs no more), for a short print.
    let base_mm = (squares.indent_mm.max(path.indent_mm) + 1.2).max(1.8).min(source.base_thickness_mm);
    let [x0, y0, x1, y1] = region();
    let cfg = json!({
        "name": format!("coupon-{}", source.name()),
        "region": { "bbox": [x0, y0, x1, y1] },
        "scale": SCALE,
        "base_thickness_mm": base_mm,
        "fit_offset_mm": c,
        "printer": source.printer,
        "inputs": { "dem": [DEM_FILE], "osm": [OSM_FILE] },
        "features": features,
        "labels": source.labels,
        "pack": source.pack,
    });
    (serde_json::to_string_pretty(&cfg).expect("a config serialises") + "\n", tests, path)
}

/// The squares and the path as OSM XML.
fn osm_xml() -> String {
    let mut b = OsmBuilder::new(&FRAME);
    for (i, name) in NAMES.iter().enumerate() {
        let x = MARGIN_MM + i as f64 * (SIDE_MM + GAP_MM);
        let (y, s) = (SQUARES_Y_MM, SIDE_MM);
        let ring = [[x, y], [x + s, y], [x + s, y + s], [x, y + s]].map(m);
        b.closed_way(&ring, &[("coupon", name), ("area", "yes")]);
    }
    let w = strip_mm()[0];
    b.way(&[m([MARGIN_MM, PATH_Y_MM]), m([w - MARGIN_MM, PATH_Y_MM])], &[("coupon", PATH_CLASS)]);
    b.to_xml(region())
}

/// The flat DEM as GeoTIFF bytes: the region and four pixels on every side.
fn dem_tiff() -> Vec<u8> {
    let [x0, y0, x1, y1] = region();
    let west = (x0 * DEM_PER_DEGREE).floor() - 4.0;
    let north = (y1 * DEM_PER_DEGREE).ceil() + 4.0;
    let width = ((x1 * DEM_PER_DEGREE).ceil() + 4.0 - west) as u32;
    let height = (north - (y0 * DEM_PER_DEGREE).floor() + 4.0) as u32;
    let data = vec![ELEVATION_M; width as usize * height as usize];
    let step = 1.0 / DEM_PER_DEGREE;
    crate::demo::tiff::encode_geographic_f32(width, height, &data, west * step, north * step, step)
}

/// Writes the coupon's DEM, OSM data and config for a model configured as
/// `source` into `dir` (created if needed) and says what they hold.
pub fn write_inputs(dir: &Path, source: &Config) -> std::io::Result<Coupon> {
    std::fs::create_dir_all(dir)?;
    let (cfg, tests, path) = config_json(source);
    std::fs::write(dir.join(DEM_FILE), dem_tiff())?;
    std::fs::write(dir.join(OSM_FILE), osm_xml())?;
    let config = dir.join(CONFIG_FILE);
    std::fs::write(&config, cfg)?;
    Ok(Coupon {
        config,
        tests,
        path_width_mm: path.min_printed_width_mm,
        path_clearance_mm: path.fit_offset_mm.unwrap_or(source.fit_offset_mm),
        fit_offset_mm: source.fit_offset_mm,
    })
}

/// The config a coupon takes when no model's is given: every field at its
/// default.
pub fn defaults() -> Config {
    let [x0, y0, x1, y1] = region();
    let text = format!(
        r#"{{ "name": "defaults", "region": {{ "bbox": [{x0}, {y0}, {x1}, {y1}] }}, "scale": {SCALE},
             "inputs": {{ "dem": ["{DEM_FILE}"], "osm": ["{OSM_FILE}"] }} }}"#
    );
    Config::parse(&text, Path::new(CONFIG_FILE)).expect("the default config is valid")
}

/// What to do with the printed coupon (`OUT/coupon.txt`).
pub fn guide(c: &Coupon, minutes: f64) -> String {
    let mut s = format!(
        "Fit-test coupon: print it before the model (about {minutes:.0} min by our estimate), in the materials \
         the model's layers use.\n\nThe strip holds five beds, west to east, each with its square (the code is \
         engraved on its bottom):\n"
    );
    for t in &c.tests {
        let mark =
            if (t.clearance_mm - c.fit_offset_mm).abs() < 1e-9 { "  (the configured fit_offset_mm)" } else { "" };
        s.push_str(&format!("  {}  {:.2} mm clearance{mark}\n", t.class.to_uppercase(), t.clearance_mm));
    }
    s.push_str(&format!(
        "and along its southern edge a path P, {:.2} mm wide (its class's min_printed_width_mm), in a bed with \
         {:.2} mm clearance.\n\nPress each square into its bed. Set fit_offset_mm to the clearance of the \
         tightest square that drops in by hand and lies flat without forcing; if A is already loose, the \
         configured value can go down; if even F jams, raise it by 0.2 mm and print the coupon again. If P \
         broke or did not print whole, raise the paths' min_printed_width_mm.\n",
        c.path_width_mm, c.path_clearance_mm
    ));
    s
}
