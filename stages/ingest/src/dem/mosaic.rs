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
    for r in std::iter::once(&first).chain(rest.iter()) {
        check_size(&first, r)?;
    }
    let offsets = lattice_offsets(&first, &rest)?;
    let all: Vec<&Raster> = std::iter::once(&first).chain(rest.iter()).collect();
    let ext = union_extent(&first, &rest, &all, &offsets)?;
    // Exact origin coordinates from the rasters that define the edges.
    let ix = offsets.iter().position(|o| o.0 == ext.min_c).unwrap_or(0);
    let iy = offsets.iter().position(|o| o.1 == ext.min_r).unwrap_or(0);
    let t0 = first.transform;
    let transform = GeoTransform {
        origin_x: all[ix].transform.origin_x,
        origin_y: all[iy].transform.origin_y,
        dx: t0.dx,
        dy: t0.dy,
    };
    let data = paste(&all, &offsets, &ext);
    let (width, height) = (ext.width, ext.height);
    Ok(Raster { width, height, data, transform, crs: first.crs, source: first.source.clone() })
}

/// The mismatch error between the first raster and `r`.
fn mismatch(first: &Raster, r: &Raster, reason: String) -> DemError {
    DemError::MosaicMismatch { first: first.source.clone(), other: r.source.clone(), reason }
}

/// Checks that `r` holds one sample per pixel.
fn check_size(first: &Raster, r: &Raster) -> Result<(), DemError> {
    if r.data.len() != r.width * r.height {
        return Err(mismatch(
            first,
            r,
            format!("raster {} holds {} samples for {}x{} pixels", r.source.display(), r.data.len(), r.width, r.height),
        ));
    }
    Ok(())
}

/// The integer (col, row) offset of each raster's origin on the first's
/// lattice (the first's own, (0, 0), included); an error if a raster is
/// not on that lattice.
fn lattice_offsets(first: &Raster, rest: &[Raster]) -> Result<Vec<(i64, i64)>, DemError> {
    let t0 = first.transform;
    let mut offsets = vec![(0i64, 0i64)];
    for r in rest {
        if r.crs != first.crs {
            return Err(mismatch(first, r, format!("different CRSs ({} and {})", first.crs, r.crs)));
        }
        let t = r.transform;
        let same = |a: f64, b: f64| (a - b).abs() <= SPACING_TOL * a.abs().max(b.abs());
        if !same(t.dx, t0.dx) || !same(t.dy, t0.dy) {
            return Err(mismatch(
                first,
                r,
                format!("different pixel spacings ({} x {} and {} x {})", t0.dx, t0.dy, t.dx, t.dy),
            ));
        }
        let fc = (t.origin_x - t0.origin_x) / t0.dx;
        let fr = (t.origin_y - t0.origin_y) / t0.dy;
        let (c, rr) = (fc.round(), fr.round());
        if (fc - c).abs() > OFFSET_TOL || (fr - rr).abs() > OFFSET_TOL {
            return Err(mismatch(
                first,
                r,
                format!(
                    "the pixel lattices are offset by a fraction of a pixel \
                     ({fc:.4} columns, {fr:.4} rows)"
                ),
            ));
        }
        if c.abs() > 1e9 || rr.abs() > 1e9 {
            return Err(mismatch(first, r, "the rasters are absurdly far apart".into()));
        }
        offsets.push((c as i64, rr as i64));
    }
    Ok(offsets)
}

/// The union of the rasters' extents on the common lattice.
struct Extent {
    /// The westmost column offset.
    min_c: i64,
    /// The northmost row offset.
    min_r: i64,
    /// Columns.
    width: usize,
    /// Rows.
    height: usize,
}

/// The union of the extents; an error if it is too large to hold.
fn union_extent(first: &Raster, rest: &[Raster], all: &[&Raster], offsets: &[(i64, i64)]) -> Result<Extent, DemError> {
    let min_c = offsets.iter().map(|o| o.0).min().unwrap_or(0);
    let min_r = offsets.iter().map(|o| o.1).min().unwrap_or(0);
    let max_c = all.iter().zip(offsets).map(|(r, o)| o.0 + r.width as i64).max().unwrap_or(0);
    let max_r = all.iter().zip(offsets).map(|(r, o)| o.1 + r.height as i64).max().unwrap_or(0);
    let width = (max_c - min_c) as usize;
    let height = (max_r - min_r) as usize;
    let cells = width.checked_mul(height).filter(|&n| n <= 1 << 32);
    if cells.is_none() {
        return Err(mismatch(first, &rest[0], format!("the union extent would be {width}x{height} pixels, too large")));
    }
    Ok(Extent { min_c, min_r, width, height })
}

/// The rasters pasted into the union extent: the first non-NaN value in
/// input order wins; pixels no raster covers are NaN.
fn paste(all: &[&Raster], offsets: &[(i64, i64)], ext: &Extent) -> Vec<f32> {
    let width = ext.width;
    let mut data = vec![f32::NAN; width * ext.height];
    for (r, &(oc, or)) in all.iter().zip(offsets) {
        let c0 = (oc - ext.min_c) as usize;
        let r0 = (or - ext.min_r) as usize;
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
    data
}
