//! Reading any raster format GDAL supports (feature `gdal`).

use std::path::Path;

use super::{DemError, GeoTransform, Raster};
use crate::proj::Crs;

/// Reads band 1 of any GDAL-readable raster (feature `gdal`).
///
/// The CRS must identify as one of the EPSG codes [`Crs::from_epsg`]
/// supports; the geotransform must be north-up without rotation. Nodata
/// (and non-finite values) become NaN. The result equals the pure-Rust
/// reader's for the GeoTIFFs both can read.
pub fn read_dem_gdal(path: &Path) -> Result<Raster, DemError> {
    let gdal_err = |e: gdal::errors::GdalError| DemError::Gdal { path: path.to_path_buf(), message: e.to_string() };
    let ds = gdal::Dataset::open(path).map_err(gdal_err)?;
    let (width, height) = ds.raster_size();
    let gt = ds.geo_transform().map_err(|_| DemError::NoGeoreference { path: path.to_path_buf() })?;
    if gt[2] != 0.0 || gt[4] != 0.0 {
        return Err(DemError::UnsupportedGeoreference {
            path: path.to_path_buf(),
            reason: format!("rotated geotransform (terms {}, {})", gt[2], gt[4]),
        });
    }
    let crs = match ds.spatial_ref() {
        Ok(mut srs) => {
            let code = match srs.auth_code() {
                Ok(c) => Ok(c),
                Err(_) => srs.auto_identify_epsg().and_then(|_| srs.auth_code()),
            };
            match code {
                Ok(c) if c > 0 => Crs::from_epsg(c as u32)
                    .map_err(|e| DemError::UnsupportedCrs { path: path.to_path_buf(), reason: e.to_string() })?,
                _ => {
                    return Err(DemError::UnsupportedCrs {
                        path: path.to_path_buf(),
                        reason: "GDAL cannot identify the CRS as an EPSG code".into(),
                    })
                }
            }
        }
        Err(_) => {
            return Err(DemError::UnsupportedCrs { path: path.to_path_buf(), reason: "the file has no CRS".into() })
        }
    };
    let band = ds.rasterband(1).map_err(gdal_err)?;
    let nodata = band.no_data_value();
    let buf = band.read_as::<f64>((0, 0), (width, height), (width, height), None).map_err(gdal_err)?;
    let (_, values) = buf.into_shape_and_vec();
    let data =
        values.into_iter().map(|v| if Some(v) == nodata || !v.is_finite() { f32::NAN } else { v as f32 }).collect();
    Ok(Raster {
        width,
        height,
        data,
        transform: GeoTransform { origin_x: gt[0] + 0.5 * gt[1], origin_y: gt[3] + 0.5 * gt[5], dx: gt[1], dy: gt[5] },
        crs,
        source: path.to_path_buf(),
    })
}
