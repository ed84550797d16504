//! A synthetic coastal region, written as a user would give it: an ESRI
//! ASCII DEM in UTM 31N with the sea at 0 m and the land rising from 4 m at
//! the shore (as SRTM puts a coast metres above the water), and an OSM file
//! with the coastline (two ways, to be joined), an island, a harbour mole,
//! a lake on the slope, a road and a footway out onto the mole.
//!
//! The region is the 4 × 4 km rectangle [`X0`, `Y0`]–[`X0` + 4000,
//! `Y0` + 4000]; the coast runs north–south along [`COAST_X`].

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use landscaper_ingest::proj::Crs;

/// The region's south-west corner (UTM 31N metres).
pub const X0: f64 = 400_000.0;
/// See [`X0`].
pub const Y0: f64 = 4_700_000.0;
/// The region's side (m).
pub const SIDE: f64 = 4000.0;
/// The coast: sea west of it, land east.
pub const COAST_X: f64 = 401_500.0;
/// The island, `[x0, y0, x1, y1]` (m).
pub const ISLAND: [f64; 4] = [400_550.0, 4_701_850.0, 400_850.0, 4_702_150.0];
/// The mole: land reaching 300 m out into the sea, 40 m wide.
pub const MOLE: [f64; 4] = [401_200.0, 4_702_480.0, COAST_X, 4_702_520.0];
/// The lake on the slope.
pub const LAKE: [f64; 4] = [402_500.0, 4_701_000.0, 402_800.0, 4_701_300.0];
/// The scale of the fixture's config.
pub const SCALE: f64 = 20_000.0;

/// The DEM's height (m) at a map point.
pub fn height(x: f64, y: f64) -> f64 {
    let island = (ISLAND[0]..=ISLAND[2]).contains(&x) && (ISLAND[1]..=ISLAND[3]).contains(&y);
    if x < COAST_X {
        if island {
            12.0
        } else {
            0.0
        }
    } else {
        4.0 + 0.02 * (x - COAST_X) + 0.01 * (y - Y0)
    }
}

/// The sea's area in m²: west of the coast, less the island and the mole.
pub fn sea_m2() -> f64 {
    let w = |r: [f64; 4]| (r[2] - r[0]) * (r[3] - r[1]);
    (COAST_X - X0) * SIDE - w(ISLAND) - w(MOLE)
}

/// Writes `coast.asc`, `coast.osm` and `coast.json` (with `extra` JSON
/// fields) into `dir`; returns the config's path.
pub fn write(dir: &Path, extra: &str) -> PathBuf {
    write_rect(dir, [X0, Y0, X0 + SIDE, Y0 + SIDE], extra)
}

/// [`write`] with another region `rect` (UTM 31N metres).
pub fn write_rect(dir: &Path, rect: [f64; 4], extra: &str) -> PathBuf {
    let (cell, n) = (30.0, 154usize);
    let (xll, yll) = (X0 - 300.0, Y0 - 300.0);
    let mut asc = format!("ncols {n}\nnrows {n}\nxllcorner {xll}\nyllcorner {yll}\ncellsize {cell}\n");
    for row in 0..n {
        let y = yll + (n - row) as f64 * cell - cell / 2.0;
        let line: Vec<String> =
            (0..n).map(|c| format!("{:.3}", height(xll + c as f64 * cell + cell / 2.0, y))).collect();
        asc.push_str(&line.join(" "));
        asc.push('\n');
    }
    std::fs::write(dir.join("coast.asc"), asc).unwrap();
    std::fs::write(dir.join("coast.osm"), osm()).unwrap();
    let cfg = format!(
        r#"{{ "name": "coast", "crs": "EPSG:32631", "region": {{ "rect": {rect:?} }}, "scale": {SCALE},
             {extra} "inputs": {{ "dem": ["coast.asc"], "dem_crs": "EPSG:32631", "osm": ["coast.osm"] }} }}"#
    );
    let path = dir.join("coast.json");
    std::fs::write(&path, cfg).unwrap();
    path
}

/// A way: its id, its one tag and its points.
type Way = (i64, &'static str, Vec<(f64, f64)>);

/// The OSM file: nodes at UTM points, ways by their node lists.
fn osm() -> String {
    let crs = Crs::parse("EPSG:32631").unwrap();
    let (cx, [ix0, iy0, ix1, iy1], [mx0, my0, _, my1], [lx0, ly0, lx1, ly1]) = (COAST_X, ISLAND, MOLE, LAKE);
    // (way id, tags, points); the coastline runs south, land on its left (east).
    let ways: Vec<Way> = vec![
        (12, "natural=coastline", vec![(cx, my0), (cx, Y0 - 200.0)]),
        (11, "natural=coastline", vec![(cx, Y0 + SIDE + 200.0), (cx, my1), (mx0, my1), (mx0, my0), (cx, my0)]),
        (13, "natural=coastline", vec![(ix0, iy0), (ix1, iy0), (ix1, iy1), (ix0, iy1), (ix0, iy0)]),
        (14, "natural=water", vec![(lx0, ly0), (lx1, ly0), (lx1, ly1), (lx0, ly1), (lx0, ly0)]),
        (15, "highway=residential", vec![(402_000.0, Y0 - 100.0), (402_000.0, Y0 + SIDE + 100.0)]),
        (16, "highway=footway", vec![(mx0 + 30.0, 4_702_500.0), (402_000.0, 4_702_500.0)]),
    ];
    let mut nodes: Vec<(f64, f64)> = Vec::new();
    let mut text = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<osm version=\"0.6\">\n");
    let mut body = String::new();
    for (id, tag, pts) in &ways {
        write!(body, "  <way id=\"{id}\">").unwrap();
        for p in pts {
            let k = nodes.iter().position(|q| q == p).unwrap_or_else(|| {
                nodes.push(*p);
                nodes.len() - 1
            });
            write!(body, "<nd ref=\"{}\"/>", k + 1).unwrap();
        }
        let (k, v) = tag.split_once('=').unwrap();
        writeln!(body, "<tag k=\"{k}\" v=\"{v}\"/></way>").unwrap();
    }
    for (k, (x, y)) in nodes.iter().enumerate() {
        let (lon, lat) = crs.to_lonlat(*x, *y);
        writeln!(text, "  <node id=\"{}\" lat=\"{lat:.10}\" lon=\"{lon:.10}\"/>", k + 1).unwrap();
    }
    text + &body + "</osm>\n"
}
