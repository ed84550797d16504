//! Void filling on the real SRTM data.

mod common_data;

use std::time::Instant;

use common_data::data_file;
use landscaper_ingest::dem::{fill_voids, read_dem, Raster};

/// NaN pixels 4-connected to the raster border (which must stay NaN).
fn border_connected_nan(r: &Raster) -> usize {
    let (w, h) = (r.width, r.height);
    let mut seen = vec![false; w * h];
    let mut stack: Vec<usize> = (0..w)
        .flat_map(|c| [c, (h - 1) * w + c])
        .chain((0..h).flat_map(|y| [y * w, y * w + w - 1]))
        .filter(|&i| r.data[i].is_nan())
        .collect();
    let mut n = 0;
    while let Some(i) = stack.pop() {
        if seen[i] {
            continue;
        }
        seen[i] = true;
        n += 1;
        let (c, y) = (i % w, i / w);
        let mut nb = Vec::with_capacity(4);
        if c > 0 {
            nb.push(i - 1)
        }
        if c + 1 < w {
            nb.push(i + 1)
        }
        if y > 0 {
            nb.push(i - w)
        }
        if y + 1 < h {
            nb.push(i + w)
        }
        stack.extend(nb.into_iter().filter(|&j| !seen[j] && r.data[j].is_nan()));
    }
    n
}

fn check_fill(rel: &str) -> Option<(Raster, usize, f64)> {
    let path = data_file(rel)?;
    let mut r = read_dem(&path).unwrap();
    let before = r.nodata_count();
    let outside = border_connected_nan(&r);
    let (lo, hi) = r.min_max().unwrap();
    let t = Instant::now();
    let filled = fill_voids(&mut r);
    let secs = t.elapsed().as_secs_f64();
    eprintln!("fill_voids({rel}): {filled} of {before} nodata pixels filled in {:.1} ms", secs * 1e3);
    assert_eq!(filled, before - outside, "every enclosed void pixel is filled");
    assert_eq!(r.nodata_count(), outside, "border-connected voids stay NaN");
    // IDW stays within the range of the boundary values.
    let (lo2, hi2) = r.min_max().unwrap();
    assert!(lo2 >= lo && hi2 <= hi, "{lo2}..{hi2} outside {lo}..{hi}");
    Some((r, filled, secs))
}

#[test]
fn andorra_hgt_voids() {
    let Some((r, filled, _)) = check_fill("andorra/N42E001.hgt") else {
        return;
    };
    assert!(filled > 7000, "{filled}");
    // Deterministic.
    let mut again = read_dem(&r.source).unwrap();
    fill_voids(&mut again);
    assert!(again.data.iter().zip(&r.data).all(|(a, b)| a.to_bits() == b.to_bits()));
}

#[test]
fn juan_de_fuca_large_border_void_is_kept() {
    let Some((r, filled, secs)) = check_fill("juan_de_fuca/N48W125_srtm1.tif") else {
        return;
    };
    // The whole northern half touches the border: it stays nodata.
    assert!(r.nodata_count() >= 1800 * 3601);
    assert!(filled <= 2076);
    assert!(secs < 30.0, "fill_voids took {secs} s");
}

#[test]
fn juan_de_fuca_south_and_utm() {
    check_fill("juan_de_fuca/N48W125_south_srtm1.tif");
    check_fill("andorra/andorra_utm31n_f32_tiled.tif");
    check_fill("andorra/andorra_srtm3.tif");
}
