//! Joining several rasters on a common lattice.

use super::{DemError, GeoTransform, Raster};

/// Relative tolerance on the pixel spacing of the inputs.
const SPACING_TOL: f64 = 1e-9;
/// Largest accepted misalignment of two lattices, in pixels.
const OFFSET_TOL: f64 = 1e-3;

/// Mosaics rasters that share a CRS and a pixel lattice.
///
/// All rasters need the same CRS and the same `dx` and `dy` (within a
/// relative 1e-9), and their pixel centres must lie on a common lattice
/// (origins offset by a whole number of pixels, within 1e-3 pixel), else
/// [`DemError::MosaicMismatch`]. The result covers the union of the
/// extents; where several rasters cover a pixel the first non-NaN value in
/// input order wins; pixels no raster covers are NaN. The spacing of the
/// result is the first raster's, its origin is taken exactly from the
/// raster(s) defining the west and north edges, and its `source` is the
/// first raster's path. An empty input is [`DemError::EmptyMosaic`].
pub fn mosaic(rasters: Vec<Raster>) -> Result<Raster, DemError> {
    let mut it = rasters.into_iter();
    let first = it.next().ok_or(DemError::EmptyMosaic)?;
    let rest: Vec<Raster> = it.collect();
    if rest.is_empty() {
        return Ok(first);
    }
    let t0 = first.transform;
    let mismatch = |r: &Raster, reason: String| DemError::MosaicMismatch {
        first: first.source.clone(),
        other: r.source.clone(),
        reason,
    };
    for r in std::iter::once(&first).chain(rest.iter()) {
        if r.data.len() != r.width * r.height {
            return Err(mismatch(
                r,
                format!(
                    "raster {} holds {} samples for {}x{} pixels",
                    r.source.display(),
                    r.data.len(),
                    r.width,
                    r.height
                ),
            ));
        }
    }
    // Integer (col, row) offset of each raster's origin on the first's lattice.
    let mut offsets = vec![(0i64, 0i64)];
    for r in &rest {
        if r.crs != first.crs {
            return Err(mismatch(r, format!("different CRSs ({} and {})", first.crs, r.crs)));
        }
        let t = r.transform;
        let same = |a: f64, b: f64| (a - b).abs() <= SPACING_TOL * a.abs().max(b.abs());
        if !same(t.dx, t0.dx) || !same(t.dy, t0.dy) {
            return Err(mismatch(
                r,
                format!("different pixel spacings ({} x {} and {} x {})", t0.dx, t0.dy, t.dx, t.dy),
            ));
        }
        let fc = (t.origin_x - t0.origin_x) / t0.dx;
        let fr = (t.origin_y - t0.origin_y) / t0.dy;
        let (c, rr) = (fc.round(), fr.round());
        if (fc - c).abs() > OFFSET_TOL || (fr - rr).abs() > OFFSET_TOL {
            return Err(mismatch(
                r,
                format!(
                    "the pixel lattices are offset by a fraction of a pixel \
                     ({fc:.4} columns, {fr:.4} rows)"
                ),
            ));
        }
        if c.abs() > 1e9 || rr.abs() > 1e9 {
            return Err(mismatch(r, "the rasters are absurdly far apart".into()));
        }
        offsets.push((c as i64, rr as i64));
    }
    let all: Vec<&Raster> = std::iter::once(&first).chain(rest.iter()).collect();
    let min_c = offsets.iter().map(|o| o.0).min().unwrap_or(0);
    let min_r = offsets.iter().map(|o| o.1).min().unwrap_or(0);
    let max_c = all.iter().zip(&offsets).map(|(r, o)| o.0 + r.width as i64).max().unwrap_or(0);
    let max_r = all.iter().zip(&offsets).map(|(r, o)| o.1 + r.height as i64).max().unwrap_or(0);
    let width = (max_c - min_c) as usize;
    let height = (max_r - min_r) as usize;
    let cells = width.checked_mul(height).filter(|&n| n <= 1 << 32);
    let Some(cells) = cells else {
        return Err(mismatch(&rest[0], format!("the union extent would be {width}x{height} pixels, too large")));
    };
    // Exact origin coordinates from the rasters that define the edges.
    let ix = offsets.iter().position(|o| o.0 == min_c).unwrap_or(0);
    let iy = offsets.iter().position(|o| o.1 == min_r).unwrap_or(0);
    let transform = GeoTransform {
        origin_x: all[ix].transform.origin_x,
        origin_y: all[iy].transform.origin_y,
        dx: t0.dx,
        dy: t0.dy,
    };
    let mut data = vec![f32::NAN; cells];
    for (r, &(oc, or)) in all.iter().zip(&offsets) {
        let c0 = (oc - min_c) as usize;
        let r0 = (or - min_r) as usize;
        for row in 0..r.height {
            let src = &r.data[row * r.width..(row + 1) * r.width];
            let dst_start = (r0 + row) * width + c0;
            let dst = &mut data[dst_start..dst_start + r.width];
            for (d, &s) in dst.iter_mut().zip(src) {
                if d.is_nan() {
                    *d = s;
                }
            }
        }
    }
    Ok(Raster { width, height, data, transform, crs: first.crs, source: first.source.clone() })
}
