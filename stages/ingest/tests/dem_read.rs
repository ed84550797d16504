//! Reading the shared real DEMs, checked against GDAL.
//!
//! Reference values were produced with GDAL 3.6.2 (Debian bookworm package
//! `gdal-bin`), run from `/work/shared/data`; each table says the exact
//! command. gdallocationinfo prints the raw stored value, so nodata shows as
//! -32768 / -9999 here and must read as NaN.

#![allow(clippy::excessive_precision)] // reference values are copied verbatim from gdalinfo

mod common_data;

use std::time::Instant;

use common_data::data_file;
use landscaper_ingest::dem::{native_spacing_m, read_dem, Raster};
use landscaper_ingest::proj::Crs;

/// Pinned GDAL values of one file.
struct Refs {
    /// Path relative to the data root.
    file: &'static str,
    /// (col, row, value) from `gdallocationinfo -valonly FILE col row`.
    pixels: &'static [(usize, usize, f64)],
    /// (x, y, value) from `gdallocationinfo -valonly -geoloc FILE x y` (raster CRS).
    geo: &'static [(f64, f64, f64)],
    /// (lon, lat, col, row, value) from `gdallocationinfo -wgs84 FILE lon lat`.
    wgs84: &'static [(f64, f64, usize, usize, f64)],
}

/// `andorra/andorra_srtm3.tif`: `gdallocationinfo -valonly andorra/andorra_srtm3.tif <col> <row>`, then
/// `gdallocationinfo -valonly -geoloc andorra/andorra_srtm3.tif <x> <y>`.
const ANDORRA: Refs = Refs {
    file: "andorra/andorra_srtm3.tif",
    pixels: &[
        (0, 0, 2889.0),
        (479, 287, 1319.0),
        (240, 144, 1833.0),
        (100, 50, 2481.0),
        (350, 200, 2399.0),
        (17, 263, 1289.0),
        (460, 10, 2334.0),
        (12, 0, -32768.0),
        (123, 234, 1151.0),
    ],
    geo: &[(1.5, 42.5, 1095.0), (1.6, 42.55, 1963.0), (1.75, 42.45, 2081.0), (1.45, 42.63, 1850.0)],
    wgs84: &[],
};

/// `andorra/andorra_srtm3_tiled_lzw.tif`: `gdallocationinfo -valonly andorra/andorra_srtm3_tiled_lzw.tif <col> <row>`, then
/// `gdallocationinfo -valonly -geoloc andorra/andorra_srtm3_tiled_lzw.tif <x> <y>`.
const ANDORRA_LZW: Refs = Refs {
    file: "andorra/andorra_srtm3_tiled_lzw.tif",
    pixels: &[
        (0, 0, 2889.0),
        (479, 287, 1319.0),
        (383, 127, 2609.0),
        (384, 128, 2584.0),
        (447, 255, 1552.0),
        (479, 0, 2000.0),
        (12, 0, -32768.0),
        (123, 234, 1151.0),
    ],
    geo: &[(1.5, 42.5, 1095.0), (1.78, 42.43, 1688.0)],
    wgs84: &[],
};

/// `andorra/andorra_utm31n_f32_tiled.tif`: `gdallocationinfo -valonly andorra/andorra_utm31n_f32_tiled.tif <col> <row>`, then
/// `gdallocationinfo -valonly -geoloc andorra/andorra_utm31n_f32_tiled.tif <x> <y>`
/// and `gdallocationinfo -wgs84 andorra/andorra_utm31n_f32_tiled.tif <lon> <lat>` (for the pixel it reports).
const ANDORRA_UTM: Refs = Refs {
    file: "andorra/andorra_utm31n_f32_tiled.tif",
    pixels: &[
        (0, 0, 2695.61669921875),
        (369, 289, 1597.80285644531),
        (185, 145, 1846.26831054688),
        (255, 255, 2270.4921875),
        (256, 256, 2265.931640625),
        (42, 0, -9999.0),
        (300, 20, 2185.228515625),
        (10, 280, 1352.52819824219),
    ],
    geo: &[(380000.0, 4710000.0, 1631.12023925781), (395123.0, 4700321.0, 2586.40478515625)],
    wgs84: &[
        (1.5, 42.5, 93, 193, 1057.08447265625),
        (1.7, 42.6, 277, 72, 1994.36120605469),
        (1.6, 42.45, 183, 256, 2311.3857421875),
    ],
};

/// `andorra/N42E001.hgt`: `gdallocationinfo -valonly andorra/N42E001.hgt <col> <row>`, then
/// `gdallocationinfo -valonly -geoloc andorra/N42E001.hgt <x> <y>`.
const HGT: Refs = Refs {
    file: "andorra/N42E001.hgt",
    pixels: &[
        (0, 0, 838.0),
        (1200, 1200, 707.0),
        (600, 600, 1095.0),
        (114, 92, -32768.0),
        (480, 408, 2889.0),
        (959, 695, 1319.0),
        (1000, 100, 579.0),
        (50, 1150, 1046.0),
    ],
    geo: &[(1.5, 42.5, 1095.0), (1.9, 42.1, 695.0)],
    wgs84: &[],
};

/// `bayreuth/bayreuth_srtm3.tif`: `gdallocationinfo -valonly bayreuth/bayreuth_srtm3.tif <col> <row>`, then
/// `gdallocationinfo -valonly -geoloc bayreuth/bayreuth_srtm3.tif <x> <y>`.
const BAYREUTH: Refs = Refs {
    file: "bayreuth/bayreuth_srtm3.tif",
    pixels: &[
        (0, 0, 293.0),
        (347, 263, 411.0),
        (174, 132, 434.0),
        (10, 119, 490.0),
        (10, 120, 503.0),
        (300, 200, 384.0),
    ],
    geo: &[(11.58, 49.94, 349.0), (11.45, 50.05, 299.0)],
    wgs84: &[],
};

/// `bayreuth/bayreuth_north_srtm3.tif`: `gdallocationinfo -valonly bayreuth/bayreuth_north_srtm3.tif <col> <row>`, then
/// `gdallocationinfo -valonly -geoloc bayreuth/bayreuth_north_srtm3.tif <x> <y>`.
const BAYREUTH_NORTH: Refs = Refs {
    file: "bayreuth/bayreuth_north_srtm3.tif",
    pixels: &[(0, 0, 293.0), (347, 119, 435.0), (10, 119, 490.0), (200, 60, 427.0)],
    geo: &[(11.45, 50.05, 299.0)],
    wgs84: &[],
};

/// `bayreuth/bayreuth_south_srtm3.tif`: `gdallocationinfo -valonly bayreuth/bayreuth_south_srtm3.tif <col> <row>`, then
/// `gdallocationinfo -valonly -geoloc bayreuth/bayreuth_south_srtm3.tif <x> <y>`.
const BAYREUTH_SOUTH: Refs = Refs {
    file: "bayreuth/bayreuth_south_srtm3.tif",
    pixels: &[(0, 0, 556.0), (347, 143, 411.0), (10, 0, 503.0), (200, 60, 361.0)],
    geo: &[(11.58, 49.94, 349.0)],
    wgs84: &[],
};

/// `juan_de_fuca/N48W125_srtm1.tif`: `gdallocationinfo -valonly juan_de_fuca/N48W125_srtm1.tif <col> <row>`, then
/// `gdallocationinfo -valonly -geoloc juan_de_fuca/N48W125_srtm1.tif <x> <y>`.
const JDF: Refs = Refs {
    file: "juan_de_fuca/N48W125_srtm1.tif",
    pixels: &[
        (0, 0, -32768.0),
        (3600, 3600, 544.0),
        (1800, 1800, 0.0),
        (1800, 1799, -32768.0),
        (2776, 1800, -32768.0),
        (1000, 3000, 107.0),
        (2000, 3300, 249.0),
        (3000, 2900, 44.0),
        (3300, 3400, 410.0),
        (255, 2047, 0.0),
        (256, 2048, 0.0),
    ],
    geo: &[(-124.6, 48.2, 259.0), (-124.0, 48.05, 457.0), (-124.25, 48.3, 0.0)],
    wgs84: &[],
};

/// `juan_de_fuca/N48W125_south_srtm1.tif`: `gdallocationinfo -valonly juan_de_fuca/N48W125_south_srtm1.tif <col> <row>`, then
/// `gdallocationinfo -valonly -geoloc juan_de_fuca/N48W125_south_srtm1.tif <x> <y>`.
const JDF_SOUTH: Refs = Refs {
    file: "juan_de_fuca/N48W125_south_srtm1.tif",
    pixels: &[
        (0, 0, 0.0),
        (3600, 1800, 544.0),
        (2776, 0, -32768.0),
        (1000, 1200, 107.0),
        (2000, 1500, 249.0),
        (3000, 1100, 44.0),
        (3300, 1600, 410.0),
        (255, 247, 0.0),
        (256, 248, 0.0),
    ],
    geo: &[(-124.6, 48.2, 259.0)],
    wgs84: &[],
};

/// The value GDAL reports, as our reader must return it.
fn expected(v: f64) -> f64 {
    if v == -32768.0 || v == -9999.0 {
        f64::NAN
    } else {
        v
    }
}

fn same(got: f32, want: f64, tol: f64) -> bool {
    let want = expected(want);
    if want.is_nan() {
        got.is_nan()
    } else {
        (got as f64 - want).abs() <= tol
    }
}

/// The pixel GDAL's `-geoloc` / `-wgs84` picks: the one whose *area* holds the point.
fn pixel_of(r: &Raster, x: f64, y: f64) -> (usize, usize) {
    let (c, row) = r.transform.to_pixel(x, y);
    ((c + 0.5).floor() as usize, (row + 0.5).floor() as usize)
}

/// Reads the file and checks every pinned value; `tol` is 0 for integer DEMs.
fn check(refs: &Refs, tol: f64) -> Option<Raster> {
    let path = data_file(refs.file)?;
    let t = Instant::now();
    let r = read_dem(&path).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("read {} ({}x{}) in {:.1} ms", refs.file, r.width, r.height, t.elapsed().as_secs_f64() * 1e3);
    assert_eq!(r.data.len(), r.width * r.height);
    for &(c, row, v) in refs.pixels {
        let got = r.get(c, row);
        assert!(same(got, v, tol), "{}: pixel ({c}, {row}) = {got}, GDAL says {v}", refs.file);
    }
    for &(x, y, v) in refs.geo {
        let (c, row) = pixel_of(&r, x, y);
        let got = r.get(c, row);
        assert!(same(got, v, tol), "{}: at ({x}, {y}) -> pixel ({c}, {row}) = {got}, GDAL says {v}", refs.file);
    }
    for &(lon, lat, gc, grow, v) in refs.wgs84 {
        let (x, y) = r.crs.from_lonlat(lon, lat);
        let (c, row) = pixel_of(&r, x, y);
        assert_eq!((c, row), (gc, grow), "{}: pixel of lon/lat ({lon}, {lat})", refs.file);
        let got = r.get(c, row);
        assert!(same(got, v, tol), "{}: at lon/lat ({lon}, {lat}) = {got}, GDAL says {v}", refs.file);
    }
    Some(r)
}

/// GDAL's geotransform origin (corner of pixel 0,0) and pixel size, from
/// `gdalinfo FILE` ("Origin = ", "Pixel Size = "), against our pixel-centre transform.
fn check_transform(r: &Raster, gdal_origin: (f64, f64), gdal_pixel: (f64, f64)) {
    let t = r.transform;
    assert!((t.dx - gdal_pixel.0).abs() < 1e-12 * gdal_pixel.0.abs().max(1.0), "{t:?}");
    assert!((t.dy - gdal_pixel.1).abs() < 1e-12 * gdal_pixel.1.abs().max(1.0), "{t:?}");
    assert!((t.origin_x - 0.5 * t.dx - gdal_origin.0).abs() < 1e-9 * gdal_origin.0.abs().max(1.0), "{t:?}");
    assert!((t.origin_y - 0.5 * t.dy - gdal_origin.1).abs() < 1e-9 * gdal_origin.1.abs().max(1.0), "{t:?}");
}

const SRTM3: f64 = 1.0 / 1200.0;
const SRTM1: f64 = 1.0 / 3600.0;

#[test]
fn andorra_strip_deflate_predictor2() {
    let Some(r) = check(&ANDORRA, 0.0) else {
        return;
    };
    assert_eq!((r.width, r.height, r.crs), (480, 288, Crs::Geographic));
    // gdalinfo: Origin = (1.399583333333333,42.660416666666663), Pixel Size = (0.000833333333333,-0.000833333333333)
    check_transform(&r, (1.399583333333333, 42.660416666666663), (SRTM3, -SRTM3));
    // gdalinfo -stats: STATISTICS_MINIMUM=809, STATISTICS_MAXIMUM=2934
    assert_eq!(r.min_max(), Some((809.0, 2934.0)));
    assert_eq!(r.nodata_count(), 348);
    let s = native_spacing_m(&r);
    assert!((75.0..85.0).contains(&s), "{s}");
}

#[test]
fn andorra_tiled_lzw() {
    let Some(r) = check(&ANDORRA_LZW, 0.0) else {
        return;
    };
    assert_eq!((r.width, r.height), (480, 288));
    check_transform(&r, (1.399583333333333, 42.660416666666663), (SRTM3, -SRTM3));
}

#[test]
fn andorra_utm_float32_tiled_predictor3() {
    let Some(r) = check(&ANDORRA_UTM, 1e-3) else {
        return;
    };
    assert_eq!((r.width, r.height), (370, 290));
    assert_eq!(r.crs, Crs::Utm { zone: 31, north: true });
    // gdalinfo: Origin = (368365.157711943669710,4723757.461123290471733), Pixel Size = (90,-90)
    check_transform(&r, (368365.157711943669710, 4723757.461123290471733), (90.0, -90.0));
    assert_eq!(native_spacing_m(&r), 90.0);
    // Nodata (-9999) only around the rotated edge.
    let n = r.nodata_count();
    assert!(n > 0 && n < r.data.len() / 10, "{n}");
    let (lo, hi) = r.min_max().unwrap();
    assert!(lo > 800.0 && hi < 2950.0, "{lo} {hi}");
}

#[test]
fn hgt_tile() {
    let Some(r) = check(&HGT, 0.0) else { return };
    assert_eq!((r.width, r.height, r.crs), (1201, 1201, Crs::Geographic));
    // gdalinfo: Origin = (0.999583333333333,43.000416666666666)
    check_transform(&r, (0.999583333333333, 43.000416666666666), (SRTM3, -SRTM3));
    // README: the whole tile has 7,652 void samples.
    assert_eq!(r.nodata_count(), 7652);
}

#[test]
fn andorra_variants_agree() {
    let (Some(a), Some(b), Some(h), Some(u)) =
        (data_file(ANDORRA.file), data_file(ANDORRA_LZW.file), data_file(HGT.file), data_file(ANDORRA_UTM.file))
    else {
        return;
    };
    let a = read_dem(&a).unwrap();
    let b = read_dem(&b).unwrap();
    let h = read_dem(&h).unwrap();
    let u = read_dem(&u).unwrap();
    assert_eq!(a.transform, b.transform);
    assert!(a.data.iter().zip(&b.data).all(|(x, y)| x.to_bits() == y.to_bits()));
    // The crop starts at hgt pixel (480, 408): (1.4 - 1) * 1200, (43 - 42.66) * 1200.
    let (c0, r0) = h.transform.to_pixel(a.transform.origin_x, a.transform.origin_y);
    assert!((c0 - 480.0).abs() < 1e-6 && (r0 - 408.0).abs() < 1e-6, "{c0} {r0}");
    for row in 0..a.height {
        for c in 0..a.width {
            let (x, y) = (a.get(c, row), h.get(c + 480, row + 408));
            assert!(x == y || (x.is_nan() && y.is_nan()), "({c}, {row}): {x} vs {y}");
        }
    }
    // The UTM raster is a warp of the same data: bilinear samples of the
    // geographic raster at its pixel centres agree to within the warp's
    // own interpolation error (steep mountains, 90 m pixels).
    let (mut n, mut sum, mut worst) = (0usize, 0.0f64, 0.0f64);
    for row in 0..u.height {
        for c in 0..u.width {
            let v = u.get(c, row);
            if v.is_nan() {
                continue;
            }
            let (x, y) = u.transform.pixel_center(c as f64, row as f64);
            let (lon, lat) = u.crs.to_lonlat(x, y);
            if let Some(g) = a.sample_bilinear(lon, lat) {
                let d = (g - v as f64).abs();
                n += 1;
                sum += d;
                worst = worst.max(d);
            }
        }
    }
    let mean = sum / n as f64;
    eprintln!("UTM raster vs bilinear geographic: {n} pixels, mean |diff| {mean:.2} m, max {worst:.1} m");
    assert!(n > 90_000, "{n}");
    assert!(mean < 3.0, "mean difference {mean} m: georeferencing is off");
}

#[test]
fn bayreuth_files() {
    let Some(r) = check(&BAYREUTH, 0.0) else {
        return;
    };
    // gdalinfo: Origin = (11.389583333333334,50.100416666666668) (AREA_OR_POINT=Area)
    check_transform(&r, (11.389583333333334, 50.100416666666668), (SRTM3, -SRTM3));
    assert_eq!((r.width, r.height), (348, 264));
    let Some(n) = check(&BAYREUTH_NORTH, 0.0) else {
        return;
    };
    // gdalinfo: Origin = (11.389583333333334,50.100416666666668) (AREA_OR_POINT=Point)
    check_transform(&n, (11.389583333333334, 50.100416666666668), (SRTM3, -SRTM3));
    let Some(s) = check(&BAYREUTH_SOUTH, 0.0) else {
        return;
    };
    // gdalinfo: Origin = (11.389583333333334,50.000416666666666)
    check_transform(&s, (11.389583333333334, 50.000416666666666), (SRTM3, -SRTM3));
    assert_eq!(r.min_max(), Some((285.0, 606.0)));
}

#[test]
fn juan_de_fuca_full_tile() {
    let Some(r) = check(&JDF, 0.0) else { return };
    assert_eq!((r.width, r.height), (3601, 3601));
    // gdalinfo: Origin = (-125.000138888888884,49.000138888888891)
    check_transform(&r, (-125.000138888888884, 49.000138888888891), (SRTM1, -SRTM1));
    let frac = r.nodata_count() as f64 / r.data.len() as f64;
    eprintln!("N48W125_srtm1.tif: {:.2} % nodata", frac * 100.0);
    assert!((0.49..0.51).contains(&frac), "{frac}");
    // 1800 rows of nodata in the north plus the 2,076 voids of the south half.
    assert_eq!(r.nodata_count(), 1800 * 3601 + 2076);
}

#[test]
fn juan_de_fuca_south_half() {
    let Some(r) = check(&JDF_SOUTH, 0.0) else {
        return;
    };
    assert_eq!((r.width, r.height), (3601, 1801));
    assert_eq!(r.nodata_count(), 2076);
    // README: sea at 0 m, up to 1095 m.
    let (_, hi) = r.min_max().unwrap();
    assert_eq!(hi, 1095.0);
}
