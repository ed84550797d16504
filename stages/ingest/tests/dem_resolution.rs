//! A DEM finer than the model needs is averaged down to
//! `inputs.dem_resolution_mm` at scale: a 1 m grid at 1:10000 (0.2 mm is
//! 2 m) gives the terrain of a 2 m grid of the same surface, without the
//! 1 m detail that sampling it every 2 m would alias; and tiles of
//! different CRSs and resolutions make one terrain.

use std::fmt::Write;
use std::path::Path;

use landscaper_ingest::proj::Crs;

/// The surface: hills of 60 m over a 1 km square of UTM 31N.
fn z(x: f64, y: f64) -> f64 {
    800.0 + 60.0 * (x / 170.0).sin() * (y / 230.0).cos()
}

const X0: f64 = 400_000.0;
const Y0: f64 = 4_700_000.0;
const SIDE_M: f64 = 1000.0;

/// An ESRI ASCII grid of [`z`] with `cell` m cells over the square, plus
/// `noise` m in columns of +, −, −, + (which every 2 × 2 block averages
/// away, and sampling between two blocks does not).
fn write_grid(path: &Path, cell: f64, noise: f64) {
    let n = (SIDE_M / cell).round() as usize;
    let mut s = format!("ncols {n}\nnrows {n}\nxllcorner {X0}\nyllcorner {Y0}\ncellsize {cell}\nNODATA_value -9999\n");
    for j in 0..n {
        let y = Y0 + SIDE_M - (j as f64 + 0.5) * cell;
        for i in 0..n {
            let n = noise * [1.0, -1.0, -1.0, 1.0][i % 4];
            write!(s, "{:.3} ", z(X0 + (i as f64 + 0.5) * cell, y) + n).unwrap();
        }
        s.push('\n');
    }
    std::fs::write(path, s).unwrap();
}

/// Ingest of `dem` over the square less 150 m all round, at 1:10000.
fn ingest(dem: &Path, resolution_mm: Option<f64>) -> landscaper_ingest::Ingested {
    ingest_tiles(&[dem], resolution_mm)
}

/// [`ingest`] of several tiles.
fn ingest_tiles(dems: &[&Path], resolution_mm: Option<f64>) -> landscaper_ingest::Ingested {
    let utm = Crs::parse("EPSG:32631").unwrap();
    let (m, far) = (150.0, SIDE_M - 150.0);
    let corners: Vec<(f64, f64)> =
        [(m, m), (far, m), (far, far), (m, far)].iter().map(|&(x, y)| utm.to_lonlat(X0 + x, Y0 + y)).collect();
    let lon = [corners[0].0.max(corners[3].0), corners[1].0.min(corners[2].0)];
    let lat = [corners[0].1.max(corners[1].1), corners[2].1.min(corners[3].1)];
    let resolution = resolution_mm.map_or(String::new(), |r| format!(r#", "dem_resolution_mm": {r}"#));
    let text = format!(
        r#"{{ "region": {{ "bbox": [{}, {}, {}, {}] }}, "scale": 10000,
             "inputs": {{ "dem": [{:?}], "dem_crs": "EPSG:32631"{resolution} }} }}"#,
        lon[0],
        lat[0],
        lon[1],
        lat[1],
        dems[0].display().to_string()
    );
    let cfg = landscaper_model::Config::parse(&text, Path::new("m.json")).unwrap();
    let mut p = landscaper_ingest::IngestParams::from_config(&cfg);
    p.dem = dems.iter().map(|d| d.to_path_buf()).collect();
    p.dem_files = dems.len();
    landscaper_ingest::run(&p, &landscaper_model::NoProgress).unwrap()
}

#[test]
fn a_1_m_dem_at_1_10000_is_made_into_a_2_m_grid() {
    let dir = tempfile::tempdir().unwrap();
    let (fine, coarse) = (dir.path().join("fine_1m.asc"), dir.path().join("coarse_2m.asc"));
    write_grid(&fine, 1.0, 3.0);
    write_grid(&coarse, 2.0, 0.0);
    let f = ingest(&fine, None);
    assert!((f.summary.dem_spacing_m - 1.0).abs() < 1e-9, "{}", f.summary.dem_spacing_m);
    assert_eq!(f.summary.spacing_m, 2.0);
    let c = ingest(&coarse, None);
    assert_eq!(c.summary.spacing_m, 2.0);
    let (hf, hc) = (&f.terrain.heights, &c.terrain.heights);
    assert_eq!((hf.nx, hf.ny, hf.origin), (hc.nx, hc.ny, hc.origin), "one lattice");
    assert!(hf.nx > 300 && hf.ny > 300, "{} × {}", hf.nx, hf.ny);
    let worst = hf.z.iter().zip(&hc.z).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
    assert!(worst < 0.002, "the averaged 1 m grid is {worst} mm off the 2 m grid");
    // 0 keeps the DEM's own spacing.
    let native = ingest(&fine, Some(0.0));
    assert_eq!(native.summary.spacing_m, f.summary.dem_spacing_m);
    assert!(native.terrain.heights.nx > 2 * hf.nx - 10);
}

/// A Lambert-93 ASCII grid (with its `.prj`) of [`z`] with 2 m cells over
/// the east half of the square.
fn write_lambert_east(path: &Path) {
    let (utm, l93) = (Crs::parse("EPSG:32631").unwrap(), Crs::parse("EPSG:2154").unwrap());
    let to_l93 = |x: f64, y: f64| {
        let (lon, lat) = utm.to_lonlat(x, y);
        l93.from_lonlat(lon, lat)
    };
    let corners = [(500.0, 0.0), (SIDE_M, 0.0), (SIDE_M, SIDE_M), (500.0, SIDE_M)].map(|(x, y)| to_l93(X0 + x, Y0 + y));
    let x0 = corners.iter().map(|c| c.0).fold(f64::INFINITY, f64::min).floor();
    let y0 = corners.iter().map(|c| c.1).fold(f64::INFINITY, f64::min).floor();
    let x1 = corners.iter().map(|c| c.0).fold(f64::NEG_INFINITY, f64::max).ceil();
    let y1 = corners.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max).ceil();
    let (nx, ny) = (((x1 - x0) / 2.0).ceil() as usize, ((y1 - y0) / 2.0).ceil() as usize);
    let mut s = format!("ncols {nx}\nnrows {ny}\nxllcorner {x0}\nyllcorner {y0}\ncellsize 2\nNODATA_value -9999\n");
    for j in 0..ny {
        let y = y0 + (ny as f64 - j as f64 - 0.5) * 2.0;
        for i in 0..nx {
            let (lon, lat) = l93.to_lonlat(x0 + (i as f64 + 0.5) * 2.0, y);
            let (ux, uy) = utm.from_lonlat(lon, lat);
            let inside = (X0 + 500.0..=X0 + SIDE_M).contains(&ux) && (Y0..=Y0 + SIDE_M).contains(&uy);
            if inside {
                write!(s, "{:.3} ", z(ux, uy)).unwrap();
            } else {
                s.push_str("-9999 ");
            }
        }
        s.push('\n');
    }
    std::fs::write(path, s).unwrap();
    std::fs::write(path.with_extension("prj"), r#"PROJCS["RGF93 / Lambert-93",AUTHORITY["EPSG","2154"]]"#).unwrap();
}

/// A 1 m UTM tile of the west 600 m and a 2 m Lambert-93 tile of the east
/// half give the terrain of one 2 m UTM grid of the whole square.
#[test]
fn tiles_of_two_crss_and_resolutions_make_one_terrain() {
    let dir = tempfile::tempdir().unwrap();
    let (west, east, whole) =
        (dir.path().join("west_1m.asc"), dir.path().join("east_l93.asc"), dir.path().join("whole_2m.asc"));
    let n = 1000;
    let mut s = format!("ncols 600\nnrows {n}\nxllcorner {X0}\nyllcorner {Y0}\ncellsize 1\nNODATA_value -9999\n");
    for j in 0..n {
        let y = Y0 + SIDE_M - (j as f64 + 0.5);
        for i in 0..600 {
            write!(s, "{:.3} ", z(X0 + i as f64 + 0.5, y)).unwrap();
        }
        s.push('\n');
    }
    std::fs::write(&west, s).unwrap();
    write_lambert_east(&east);
    write_grid(&whole, 2.0, 0.0);
    let joined = ingest_tiles(&[&west, &east], None);
    let one = ingest(&whole, None);
    let (a, b) = (&joined.terrain.heights, &one.terrain.heights);
    assert_eq!((a.nx, a.ny, a.origin), (b.nx, b.ny, b.origin), "one lattice");
    let worst = a.z.iter().zip(&b.z).map(|(p, q)| (p - q).abs()).fold(0.0f32, f32::max);
    assert!(worst < 0.01, "the two tiles are {worst} mm off the one grid");
    assert_eq!(joined.summary.dem_crs, "EPSG:32631 (WGS 84 / UTM zone 31N)", "the finest tile's CRS");
}
