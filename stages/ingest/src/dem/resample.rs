//! Warping a raster onto a north-up grid in another CRS.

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
