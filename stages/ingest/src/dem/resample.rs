//! Warping a raster onto a north-up grid in another CRS, and averaging a
//! fine raster down before.

use rayon::prelude::*;

use super::{GeoTransform, Raster};
use crate::proj::Crs;

/// Bilinearly resamples `r` onto an `nx` x `ny` north-up grid in `target`.
///
/// The centre of output pixel (i, j) is `x = origin_x + i * dx`,
/// `y = origin_y - j * dx` (row 0 is the northern row, square pixels).
/// Each centre is taken to WGS84 longitude/latitude, then into the source
/// CRS, and sampled with [`Raster::sample_bilinear`]; pixels outside the
/// source or next to its nodata are NaN. Rows are computed in parallel with
/// rayon. The result's `source` is the input's.
pub fn resample(r: &Raster, target: Crs, origin_x: f64, origin_y: f64, dx: f64, nx: usize, ny: usize) -> Raster {
    let mut data = vec![f32::NAN; nx * ny];
    if nx > 0 {
        let same = target == r.crs;
        data.par_chunks_mut(nx).enumerate().for_each(|(j, row)| {
            let y = origin_y - j as f64 * dx;
            for (i, out) in row.iter_mut().enumerate() {
                let x = origin_x + i as f64 * dx;
                let (sx, sy) = if same {
                    (x, y)
                } else {
                    let (lon, lat) = target.to_lonlat(x, y);
                    r.crs.from_lonlat(lon, lat)
                };
                if let Some(v) = r.sample_bilinear(sx, sy) {
                    *out = v as f32;
                }
            }
        });
    }
    Raster {
        width: nx,
        height: ny,
        data,
        transform: GeoTransform { origin_x, origin_y, dx, dy: -dx },
        crs: target,
        source: r.source.clone(),
    }
}

/// `r` averaged over blocks of `f` × `f` pixels (the mean of a block's valid
/// samples; NaN where it has none), so that sampling it at `f` times its
/// spacing does not alias. Each block's value sits at the centre of its
/// pixels; the last column and row take the blocks cut by the edge, centred
/// as whole ones (off by less than `f` / 2 pixels there). Rows in parallel.
pub fn average(r: &Raster, f: usize) -> Raster {
    let f = f.max(1);
    let (w, h) = (r.width.div_ceil(f), r.height.div_ceil(f));
    let mut data = vec![f32::NAN; w * h];
    if w > 0 {
        data.par_chunks_mut(w).enumerate().for_each(|(bj, row)| {
            for (bi, out) in row.iter_mut().enumerate() {
                let (mut sum, mut n) = (0.0f64, 0usize);
                for j in bj * f..((bj + 1) * f).min(r.height) {
                    for v in &r.data[j * r.width + bi * f..j * r.width + ((bi + 1) * f).min(r.width)] {
                        if !v.is_nan() {
                            sum += *v as f64;
                            n += 1;
                        }
                    }
                }
                if n > 0 {
                    *out = (sum / n as f64) as f32;
                }
            }
        });
    }
    let t = &r.transform;
    let half = (f as f64 - 1.0) / 2.0;
    Raster {
        width: w,
        height: h,
        data,
        transform: GeoTransform {
            origin_x: t.origin_x + half * t.dx,
            origin_y: t.origin_y + half * t.dy,
            dx: t.dx * f as f64,
            dy: t.dy * f as f64,
        },
        crs: r.crs,
        source: r.source.clone(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    /// A 5 × 4 ramp z = x + 10 y on 1 m pixels, with one void.
    fn ramp() -> Raster {
        let mut data: Vec<f32> = (0..4).flat_map(|j| (0..5).map(move |i| (i + 10 * j) as f32)).collect();
        data[6] = f32::NAN;
        Raster {
            width: 5,
            height: 4,
            data,
            transform: GeoTransform { origin_x: 100.5, origin_y: 203.5, dx: 1.0, dy: -1.0 },
            crs: Crs::Utm { zone: 31, north: true },
            source: PathBuf::from("ramp"),
        }
    }

    #[test]
    fn blocks_average_their_valid_samples_at_their_centre() {
        let a = average(&ramp(), 2);
        assert_eq!((a.width, a.height), (3, 2));
        assert_eq!(a.transform, GeoTransform { origin_x: 101.0, origin_y: 203.0, dx: 2.0, dy: -2.0 });
        // The first block is 0, 1, 10 (11 is the void).
        assert_eq!(a.data[0], 11.0 / 3.0);
        assert_eq!(a.data[1], (2.0 + 3.0 + 12.0 + 13.0) / 4.0);
        // The edge column holds one pixel per row.
        assert_eq!(a.data[2], (4.0 + 14.0) / 2.0);
        assert_eq!(a.data[3], (20.0 + 21.0 + 30.0 + 31.0) / 4.0);
        // On a plane, sampling the average at a block centre gives the plane.
        let (x, y) = a.transform.pixel_center(1.0, 1.0);
        let s = a.sample_bilinear(x, y).unwrap();
        assert!((s - ((x - 100.5) + 10.0 * (203.5 - y))).abs() < 1e-6, "{s} at {x}, {y}");
        assert_eq!(average(&ramp(), 1).data.len(), 20);
    }
}
