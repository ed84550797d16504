//! DEM sanity: values no place on Earth has are an error; isolated spikes
//! and pits (one sample far outside its neighbours, as corrupt or badly
//! converted tiles have) are clamped.

use rayon::prelude::*;

use super::{DemError, Raster};

/// The lowest and highest elevations a DEM can hold (m): below the Mariana
/// Trench's −10 994 m and above Everest's 8 849 m, with a margin.
pub const EARTH_RANGE_M: (f32, f32) = (-11_000.0, 9_000.0);

/// Fails on the first valid sample outside [`EARTH_RANGE_M`], naming the
/// file, the pixel and the value.
pub fn check_range(r: &Raster) -> Result<(), DemError> {
    let (lo, hi) = EARTH_RANGE_M;
    let Some(i) = r.data.iter().position(|v| !v.is_nan() && !(lo..=hi).contains(v)) else { return Ok(()) };
    let v = r.data[i];
    Err(DemError::Corrupt {
        path: r.source.clone(),
        reason: format!(
            "pixel (column {}, row {}) holds {v} m, outside the Earth's elevations ({lo} to {hi} m); if that value \
             marks missing data, declare it as nodata (gdal_translate -a_nodata {v})",
            i % r.width,
            i / r.width
        ),
    })
}

/// Clamps isolated outliers: a sample more than `jump_m`, or twice the spread
/// of its neighbours if that is more, above the highest or below the lowest
/// of its (at least five valid) 8 neighbours becomes their median. Real
/// summits and pits stay: they are within their neighbours' spread. Every
/// decision reads the original values, so the result does not depend on the
/// order or the thread count. Returns (samples clamped, the largest jump in
/// m). `jump_m` 0 turns it off.
pub fn clamp_outliers(r: &mut Raster, jump_m: f64) -> (usize, f64) {
    let (w, h) = (r.width, r.height);
    if jump_m <= 0.0 || w < 3 || h < 3 {
        return (0, 0.0);
    }
    let src = &r.data;
    let fixes: Vec<(usize, f32, f64)> = (0..h)
        .into_par_iter()
        .flat_map_iter(|row| (0..w).filter_map(move |col| outlier(src, w, h, col, row, jump_m)))
        .collect();
    let largest = fixes.iter().map(|f| f.2).fold(0.0, f64::max);
    for &(i, v, _) in &fixes {
        r.data[i] = v;
    }
    (fixes.len(), largest)
}

/// `(index, replacement, jump)` if the sample at (col, row) is an outlier.
fn outlier(src: &[f32], w: usize, h: usize, col: usize, row: usize, jump_m: f64) -> Option<(usize, f32, f64)> {
    let v = src[row * w + col];
    if v.is_nan() {
        return None;
    }
    let mut nb = [0f32; 8];
    let mut n = 0;
    for dr in -1i64..=1 {
        for dc in -1i64..=1 {
            let (c, rr) = (col as i64 + dc, row as i64 + dr);
            if (dr, dc) == (0, 0) || c < 0 || rr < 0 || c >= w as i64 || rr >= h as i64 {
                continue;
            }
            let x = src[rr as usize * w + c as usize];
            if !x.is_nan() {
                nb[n] = x;
                n += 1;
            }
        }
    }
    if n < 5 {
        return None;
    }
    let nb = &mut nb[..n];
    nb.sort_by(f32::total_cmp);
    let (lo, hi) = (nb[0] as f64, nb[n - 1] as f64);
    let allowed = jump_m.max(2.0 * (hi - lo));
    let jump = (v as f64 - hi).max(lo - v as f64);
    (jump > allowed).then(|| (row * w + col, nb[n / 2], jump))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dem::GeoTransform;
    use crate::proj::Crs;

    fn raster(w: usize, h: usize, f: impl Fn(usize, usize) -> f32) -> Raster {
        Raster {
            width: w,
            height: h,
            data: (0..w * h).map(|i| f(i % w, i / w)).collect(),
            transform: GeoTransform { origin_x: 0.0, origin_y: 0.0, dx: 30.0, dy: -30.0 },
            crs: Crs::parse("EPSG:32631").unwrap(),
            source: "t.tif".into(),
        }
    }

    #[test]
    fn spikes_and_pits_are_clamped_summits_stay() {
        // A steep slope (20 m a sample) with a cone-shaped summit 60 m above its neighbours.
        let hill = |c: usize, r: usize| 1000.0 + 20.0 * c as f32 + if (c, r) == (10, 10) { 60.0 } else { 0.0 };
        let mut r = raster(20, 20, hill);
        r.data[5 * 20 + 5] = 9000.0;
        r.data[15 * 20 + 3] = -9000.0;
        let (n, largest) = clamp_outliers(&mut r, 150.0);
        assert_eq!(n, 2);
        assert!(largest > 9000.0, "{largest}");
        assert_eq!(r.get(5, 5), 1100.0);
        assert_eq!(r.get(3, 15), 1060.0);
        assert_eq!(r.get(10, 10), 1260.0, "the summit stays");
        // Turned off, nothing changes.
        let mut r = raster(20, 20, hill);
        r.data[5 * 20 + 5] = 9000.0;
        assert_eq!(clamp_outliers(&mut r, 0.0).0, 0);
    }

    #[test]
    fn values_no_place_on_earth_has_are_an_error() {
        let mut r = raster(4, 3, |_, _| 500.0);
        assert!(check_range(&r).is_ok());
        r.data[6] = 32767.0;
        let e = check_range(&r).unwrap_err().to_string();
        assert!(e.contains("t.tif") && e.contains("column 2, row 1") && e.contains("-a_nodata 32767"), "{e}");
    }
}
