//! Resampling onto a north-up grid in another CRS.

mod common_data;

use std::time::Instant;

use common_data::data_file;
use landscaper_ingest::dem::{read_dem, resample};
use landscaper_ingest::proj::Crs;

#[test]
fn identity_grid_reproduces_the_raster() {
    let Some(p) = data_file("andorra/andorra_srtm3.tif") else {
        return;
    };
    let r = read_dem(&p).unwrap();
    let t = r.transform;
    let out = resample(&r, Crs::Geographic, t.origin_x, t.origin_y, t.dx, r.width, r.height);
    assert_eq!((out.width, out.height), (r.width, r.height));
    assert_eq!(out.transform.dy, -t.dx);
    for (i, (a, b)) in out.data.iter().zip(&r.data).enumerate() {
        assert!(a == b || (a.is_nan() && b.is_nan()), "sample {i}: {a} vs {b}");
    }
    // One pixel beyond the east edge is outside.
    let out = resample(&r, Crs::Geographic, t.origin_x + t.dx, t.origin_y, t.dx, r.width, 1);
    assert!(out.data[r.width - 1].is_nan());
    assert!(!out.data[0].is_nan());
}

#[test]
fn geographic_to_utm_matches_the_gdal_warped_file() {
    let (Some(g), Some(u)) =
        (data_file("andorra/andorra_srtm3.tif"), data_file("andorra/andorra_utm31n_f32_tiled.tif"))
    else {
        return;
    };
    let geo = read_dem(&g).unwrap();
    let utm = read_dem(&u).unwrap();
    let t = utm.transform;
    let start = Instant::now();
    let out = resample(&geo, utm.crs, t.origin_x, t.origin_y, t.dx, utm.width, utm.height);
    eprintln!("resample 480x288 geographic -> 370x290 UTM in {:.1} ms", start.elapsed().as_secs_f64() * 1e3);
    assert_eq!(out.crs, Crs::Utm { zone: 31, north: true });
    let (mut n, mut sum) = (0usize, 0.0f64);
    let mut diffs = Vec::new();
    for (a, b) in out.data.iter().zip(&utm.data) {
        if a.is_nan() || b.is_nan() {
            continue;
        }
        let d = (a - b).abs() as f64;
        n += 1;
        sum += d;
        diffs.push(d);
    }
    diffs.sort_by(f64::total_cmp);
    let mean = sum / n as f64;
    let p99 = diffs[diffs.len() * 99 / 100];
    eprintln!("vs GDAL's warp: {n} pixels, mean |diff| {mean:.2} m, 99th percentile {p99:.1} m");
    assert!(n > 90_000, "{n}");
    assert!(mean < 3.0 && p99 < 15.0, "mean {mean} p99 {p99}");
}

#[test]
fn utm_to_geographic_round_trip() {
    let Some(u) = data_file("andorra/andorra_utm31n_f32_tiled.tif") else {
        return;
    };
    let utm = read_dem(&u).unwrap();
    // Sample the UTM raster on a geographic grid, then check a few points
    // against direct bilinear sampling.
    let dx = 1.0 / 1200.0;
    let out = resample(&utm, Crs::Geographic, 1.45, 42.62, dx, 300, 200);
    let mut checked = 0;
    for j in (0..200).step_by(17) {
        for i in (0..300).step_by(23) {
            let (lon, lat) = (1.45 + i as f64 * dx, 42.62 - j as f64 * dx);
            let (x, y) = utm.crs.from_lonlat(lon, lat);
            let want = utm.sample_bilinear(x, y);
            let got = out.data[j * 300 + i];
            match want {
                Some(w) => {
                    assert!((got as f64 - w).abs() < 1e-3, "({lon}, {lat}): {got} vs {w}");
                    checked += 1;
                }
                None => assert!(got.is_nan()),
            }
        }
    }
    assert!(checked > 100, "{checked}");
}
