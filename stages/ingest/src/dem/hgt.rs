//! Native reader of raw SRTM `.hgt` tiles.
//!
//! A tile is a square of `n x n` big-endian signed 16-bit samples, `n` =
//! 1201 (3 arc-seconds) or 3601 (1 arc-second), rows from north to south,
//! -32768 = void. The samples are *points* on the integer-degree lattice:
//! the first sample is exactly on the NW corner of the 1° cell named by the
//! file (`N42E001` = SW corner at 42° N, 1° E). CRS EPSG:4326.

use std::path::Path;

use super::{DemError, GeoTransform, Raster};
use crate::proj::Crs;

/// The SRTM void value.
const HGT_NODATA: i16 = -32768;

/// Reads an SRTM `.hgt` tile.
pub(super) fn read_hgt(path: &Path) -> Result<Raster, DemError> {
    let invalid = |reason: String| DemError::InvalidHgt { path: path.to_path_buf(), reason };
    let (lat, lon) = parse_name(path).ok_or_else(|| {
        invalid(format!("cannot read the SW corner from the file name {:?}", path.file_name().unwrap_or_default()))
    })?;
    let bytes = std::fs::read(path).map_err(|source| DemError::Io { path: path.to_path_buf(), source })?;
    let n = match bytes.len() {
        l if l == 2 * 1201 * 1201 => 1201,
        l if l == 2 * 3601 * 3601 => 3601,
        l => {
            return Err(invalid(format!(
                "the file has {l} bytes; a 3\" tile has {} and a 1\" tile {} (truncated download?)",
                2 * 1201 * 1201,
                2 * 3601 * 3601
            )))
        }
    };
    let data = bytes
        .chunks_exact(2)
        .map(|b| {
            let v = i16::from_be_bytes([b[0], b[1]]);
            if v == HGT_NODATA {
                f32::NAN
            } else {
                v as f32
            }
        })
        .collect();
    let step = 1.0 / (n - 1) as f64;
    Ok(Raster {
        width: n,
        height: n,
        data,
        transform: GeoTransform { origin_x: lon as f64, origin_y: (lat + 1) as f64, dx: step, dy: -step },
        crs: Crs::Geographic,
        source: path.to_path_buf(),
    })
}

/// (lat, lon) of the SW corner from a name starting like `N42E001` or
/// `s33w071` (any suffix after the seven characters is ignored).
fn parse_name(path: &Path) -> Option<(i32, i32)> {
    let stem = path.file_stem()?.to_str()?;
    let b = stem.as_bytes();
    if b.len() < 7 {
        return None;
    }
    let num = |s: &[u8]| -> Option<i32> {
        if s.iter().all(u8::is_ascii_digit) {
            std::str::from_utf8(s).ok()?.parse().ok()
        } else {
            None
        }
    };
    let lat = num(&b[1..3])?;
    let lon = num(&b[4..7])?;
    let lat = match b[0].to_ascii_uppercase() {
        b'N' => lat,
        b'S' => -lat,
        _ => return None,
    };
    let lon = match b[3].to_ascii_uppercase() {
        b'E' => lon,
        b'W' => -lon,
        _ => return None,
    };
    if !(-90..90).contains(&lat) || !(-180..180).contains(&lon) {
        return None;
    }
    Some((lat, lon))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(parse_name(Path::new("a/N42E001.hgt")), Some((42, 1)));
        assert_eq!(parse_name(Path::new("s33w071.hgt")), Some((-33, -71)));
        assert_eq!(parse_name(Path::new("N48W125.SRTMGL1.hgt")), Some((48, -125)));
        assert_eq!(parse_name(Path::new("X42E001.hgt")), None);
        assert_eq!(parse_name(Path::new("N4aE001.hgt")), None);
        assert_eq!(parse_name(Path::new("N42E1.hgt")), None);
        assert_eq!(parse_name(Path::new("N95E001.hgt")), None);
    }
}
