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

/// Most samples [`warp_together`] makes (a 1 m grid of 20 × 20 km).
const MAX_JOINED_SAMPLES: usize = 400_000_000;

/// Rasters of different CRSs or resolutions as one: each resampled
/// (bilinearly) onto the lattice of the finest of them, in its CRS,
/// extended over all of them; where several cover a sample the first valid
/// one in input order wins. `None` if that lattice would exceed
/// `MAX_JOINED_SAMPLES`. Rows in parallel.
pub fn warp_together(rasters: &[Raster]) -> Option<Raster> {
    let finest = (0..rasters.len())
        .min_by(|&a, &b| super::native_spacing_m(&rasters[a]).total_cmp(&super::native_spacing_m(&rasters[b])))?;
    let t = &rasters[finest];
    let g = t.transform;
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for r in rasters {
        let [x0, y0, x1, y1] = r.bounds();
        for k in 0..=32 {
            let f = k as f64 / 32.0;
            for (x, y) in
                [(x0 + f * (x1 - x0), y0), (x0 + f * (x1 - x0), y1), (x0, y0 + f * (y1 - y0)), (x1, y0 + f * (y1 - y0))]
            {
                let (px, py) = if r.crs == t.crs {
                    (x, y)
                } else {
                    let (lon, lat) = r.crs.to_lonlat(x, y);
                    t.crs.from_lonlat(lon, lat)
                };
                let (c, w) = g.to_pixel(px, py);
                lo = [lo[0].min(c), lo[1].min(w)];
                hi = [hi[0].max(c), hi[1].max(w)];
            }
        }
    }
    let (c0, r0) = (lo[0].floor(), lo[1].floor());
    let (width, height) = ((hi[0].ceil() - c0) as usize + 1, (hi[1].ceil() - r0) as usize + 1);
    if width.checked_mul(height).is_none_or(|n| n > MAX_JOINED_SAMPLES) {
        return None;
    }
    let (origin_x, origin_y) = g.pixel_center(c0, r0);
    let transform = GeoTransform { origin_x, origin_y, dx: g.dx, dy: g.dy };
    let mut data = vec![f32::NAN; width * height];
    data.par_chunks_mut(width).enumerate().for_each(|(j, row)| {
        for (i, out) in row.iter_mut().enumerate() {
            let (x, y) = transform.pixel_center(i as f64, j as f64);
            let (lon, lat) = t.crs.to_lonlat(x, y);
            let v = rasters.iter().find_map(|r| {
                let (sx, sy) = if r.crs == t.crs { (x, y) } else { r.crs.from_lonlat(lon, lat) };
                r.sample_bilinear(sx, sy)
            });
            if let Some(v) = v {
                *out = v as f32;
            }
        }
    });
    Some(Raster { width, height, data, transform, crs: t.crs, source: t.source.clone() })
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
