//! The inputs of `landscaper demo`: a synthetic region generated in code, so
//! that a complete model builds on a fresh machine with no files at all,
//! through exactly the same pipeline (and readers) as real data.
//!
//! [`write_inputs`] writes three files into a directory:
//!
//! * [`DEM_FILE`]: a GeoTIFF DEM (Float32, uncompressed, EPSG:4326,
//!   half-arc-second pixels, the region plus eight pixels on every side);
//! * [`OSM_FILE`]: OpenStreetMap XML with a lake, a river and a stream, two
//!   forests (one a multipolygon with a clearing), meadows, a park, a village
//!   with its streets and houses, a valley road, a forest track, a footpath
//!   over a footbridge, and a railway with a tunnel;
//! * [`CONFIG_FILE`]: the model config, reading both by relative paths.
//!
//! The region ([`REGION_BBOX`], about 2.5 × 1.8 km) is placed in the Bernese
//! Alps near 8.0° E, 46.6° N, but **nothing in it is real**: a U-shaped
//! valley, floor at about 900 m with a river carved into it, walls with
//! spurs and gullies rising to about 1400 m, and a hanging basin on the
//! southern wall that holds the lake. At 1:10000 the model is about
//! 250 × 180 mm: just too long for one bed of the default printer, so that
//! the base, too, is cut into pieces.
//!
//! The files are byte-identical on every call and every platform: there is
//! no clock and no randomness, only a hash noise and floating-point
//! operations that IEEE 754 defines exactly.

mod map;
pub(crate) mod osm;
mod terrain;
pub(crate) mod tiff;

use std::path::{Path, PathBuf};

use osm::{LocalFrame, OsmBuilder};

/// The DEM's file name.
pub const DEM_FILE: &str = "demo_dem.tif";
/// The OSM file's name.
pub const OSM_FILE: &str = "demo.osm";
/// The config's file name.
pub const CONFIG_FILE: &str = "demo.json";
/// The region, `[lon_min, lat_min, lon_max, lat_max]` (WGS84 degrees).
pub const REGION_BBOX: [f64; 4] = [7.98, 46.59, 8.0126, 46.6062];
/// The scale denominator of the demo model (1:10000).
pub const SCALE: f64 = 10000.0;

/// DEM pixels per degree: half an arc-second, about 10.6 m east-west and
/// 15.4 m north-south here.
const DEM_PER_DEGREE: f64 = 7200.0;
/// The DEM's west and north edges in pixels from 0° and its size: the region
/// (7.98°–8.0126° E = pixel 57456–57690.7, 46.59°–46.6062° N = pixel
/// 335448–335564.6) and eight pixels more on every side.
const DEM_WEST: i64 = 57448;
const DEM_NORTH: i64 = 335573;
const DEM_WIDTH: u32 = 251;
const DEM_HEIGHT: u32 = 133;

/// The local frame the terrain and map are laid out in: metres east and
/// north of the region's south-west corner, with the WGS84 radii of
/// curvature at the region's mean latitude (46.5981° N).
const FRAME: LocalFrame =
    LocalFrame { lon0: REGION_BBOX[0], lat0: REGION_BBOX[1], m_per_deg_lon: 76_624.42, m_per_deg_lat: 111_163.0 };

/// The config, reading the two other files by relative paths.
fn config_json() -> String {
    let [x0, y0, x1, y1] = REGION_BBOX;
    format!(
        r#"{{
  "name": "demo",
  "region": {{ "bbox": [{x0}, {y0}, {x1}, {y1}] }},
  "scale": {SCALE},
  "vertical_exaggeration": 1.5,
  "inputs": {{
    "dem": ["{DEM_FILE}"],
    "osm": ["{OSM_FILE}"]
  }}
}}
"#
    )
}

/// The DEM's elevations (metres), row-major from the north.
fn dem_samples() -> Vec<f32> {
    let mut data = Vec::with_capacity(DEM_WIDTH as usize * DEM_HEIGHT as usize);
    for j in 0..DEM_HEIGHT {
        let lat = (DEM_NORTH as f64 - j as f64 - 0.5) / DEM_PER_DEGREE;
        for i in 0..DEM_WIDTH {
            let lon = (DEM_WEST as f64 + i as f64 + 0.5) / DEM_PER_DEGREE;
            let [x, y] = FRAME.local(lon, lat);
            data.push(terrain::elevation(x, y) as f32);
        }
    }
    data
}

/// The DEM as GeoTIFF bytes.
fn dem_tiff() -> Vec<u8> {
    let data = dem_samples();
    let (west, north) = (DEM_WEST as f64 / DEM_PER_DEGREE, DEM_NORTH as f64 / DEM_PER_DEGREE);
    tiff::encode_geographic_f32(DEM_WIDTH, DEM_HEIGHT, &data, west, north, 1.0 / DEM_PER_DEGREE)
}

/// The map as OSM XML text.
fn osm_xml() -> String {
    let mut b = OsmBuilder::new(&FRAME);
    map::build(&mut b);
    b.to_xml(REGION_BBOX)
}

/// Writes the demo's DEM ([`DEM_FILE`]), OSM data ([`OSM_FILE`]) and config
/// ([`CONFIG_FILE`]) into `dir`, creating it if needed and replacing files of
/// those names, and returns the config's path.
///
/// The files are the same, byte for byte, on every call; the config refers
/// to the others by relative paths, so the directory can be moved.
pub fn write_inputs(dir: &Path) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    std::fs::write(dir.join(DEM_FILE), dem_tiff())?;
    std::fs::write(dir.join(OSM_FILE), osm_xml())?;
    let config = dir.join(CONFIG_FILE);
    std::fs::write(&config, config_json())?;
    Ok(config)
}
