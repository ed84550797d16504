//! The pure-Rust GeoTIFF reader.
//!
//! Pixel decoding (strips and tiles; no compression, DEFLATE, LZW,
//! PackBits...; predictors 1, 2 and 3; chunky or planar bands) is the
//! `tiff` crate's, except for LZW, which [`super::lzw`] assembles itself to
//! work around a `tiff` 0.11 bug. This module adds the GeoTIFF part: the GeoKey
//! directory (model type, raster type, geographic and projected CRS codes),
//! ModelPixelScale + ModelTiepoint or ModelTransformation, and the GDAL
//! nodata tag. Of a multi-band image only band 1 is kept.
//!
//! The reader never panics on bad input: decoder errors become
//! [`DemError`]s, and as a last line of defence the decoding runs under
//! `catch_unwind` so that a bug in a decoder turns into
//! [`DemError::Corrupt`] rather than aborting the program.

use std::io::{Cursor, ErrorKind};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use tiff::decoder::ifd::Value;
use tiff::decoder::{Decoder, DecodingResult, Limits};
use tiff::tags::Tag;
use tiff::{TiffError, TiffFormatError};

use super::lzw::{self, LzwFail};
use super::{DemError, GeoTransform, Raster};
use crate::proj::Crs;

/// GeoKey ids (GeoTIFF 1.1, section 7).
const GT_MODEL_TYPE: u16 = 1024;
const GT_RASTER_TYPE: u16 = 1025;
const GEOGRAPHIC_TYPE: u16 = 2048;
const GEOG_GEODETIC_DATUM: u16 = 2050;
const PROJECTED_CS_TYPE: u16 = 3072;
const PROJECTION: u16 = 3074;
/// TIFF Compression value of LZW.
const COMPRESSION_LZW: u16 = 5;
/// "User-defined" value of a GeoKey.
const USER_DEFINED: u16 = 32767;
/// GTRasterTypeGeoKey values.
const RASTER_PIXEL_IS_POINT: u16 = 2;

/// Reads a GeoTIFF DEM.
pub(super) fn read_geotiff(path: &Path) -> Result<Raster, DemError> {
    let bytes = std::fs::read(path).map_err(|source| DemError::Io { path: path.to_path_buf(), source })?;
    match catch_unwind(AssertUnwindSafe(|| decode(path, &bytes))) {
        Ok(r) => r,
        Err(_) => Err(DemError::Corrupt {
            path: path.to_path_buf(),
            reason: "the TIFF decoder failed on malformed data".into(),
        }),
    }
}

/// Maps a `tiff` crate error to a [`DemError`].
fn tiff_error(path: &Path, e: TiffError, header: bool) -> DemError {
    let path = path.to_path_buf();
    match e {
        TiffError::FormatError(TiffFormatError::TiffSignatureNotFound | TiffFormatError::TiffSignatureInvalid) => {
            DemError::NotTiff { path, reason: "no TIFF signature".into() }
        }
        TiffError::IoError(e) if e.kind() == ErrorKind::UnexpectedEof => {
            if header {
                DemError::NotTiff { path, reason: "file too short for a TIFF header".into() }
            } else {
                DemError::Corrupt { path, reason: "the file is truncated (unexpected end of file)".into() }
            }
        }
        TiffError::IoError(source) => {
            DemError::Corrupt { path, reason: format!("read error while decoding: {source}") }
        }
        TiffError::UnsupportedError(e) => DemError::UnsupportedTiff { path, reason: e.to_string() },
        TiffError::LimitsExceeded => DemError::Corrupt {
            path,
            reason: "the image claims more than 4 GiB of samples (or a huge tag); \
                     such a DEM is not supported in one piece: split it with gdal_translate -srcwin"
                .into(),
        },
        other => DemError::Corrupt { path, reason: other.to_string() },
    }
}

/// Decodes the bytes of a GeoTIFF file.
fn decode(path: &Path, bytes: &[u8]) -> Result<Raster, DemError> {
    let err = |e: TiffError| tiff_error(path, e, false);
    let mut dec = Decoder::new(Cursor::new(bytes)).map_err(|e| tiff_error(path, e, true))?.with_limits(limits());
    let (w, h) = dec.dimensions().map_err(err)?;
    let (width, height) = (w as usize, h as usize);
    if width == 0 || height == 0 {
        return Err(DemError::Corrupt { path: path.to_path_buf(), reason: format!("empty image ({width}x{height})") });
    }
    check_sample_format(path, &mut dec)?;

    // Georeferencing first: no point in decoding pixels we cannot place.
    let geo = GeoKeys::read(path, &mut dec)?;
    let transform = read_transform(path, &mut dec, geo.pixel_is_point)?;
    let crs = geo.crs(path)?;
    let nodata = read_nodata(&mut dec).map_err(err)?;

    let samples_per_pixel: usize =
        dec.find_tag_unsigned::<u16>(Tag::SamplesPerPixel).map_err(err)?.unwrap_or(1).max(1) as usize;
    let compression = dec.find_tag_unsigned::<u16>(Tag::Compression).map_err(err)?.unwrap_or(1);
    let image = if compression == COMPRESSION_LZW {
        lzw::read_lzw_band1(&mut dec, bytes, width, height).map_err(|e| match e {
            LzwFail::Tiff(e) => err(e),
            LzwFail::Corrupt(reason) => DemError::Corrupt { path: path.to_path_buf(), reason },
            LzwFail::Unsupported(reason) => DemError::UnsupportedTiff { path: path.to_path_buf(), reason },
        })?
    } else {
        dec.read_image().map_err(err)?
    };
    let data = to_f32(path, image, width, height, samples_per_pixel, nodata)?;
    Ok(Raster { width, height, data, transform, crs, source: path.to_path_buf() })
}

/// Decoder limits: room for large DEMs (up to 4 GiB of decoded samples),
/// but bounded so that a corrupt header cannot request absurd allocations.
fn limits() -> Limits {
    let mut l = Limits::default();
    l.decoding_buffer_size = 4 << 30;
    l.ifd_value_size = 64 << 20;
    l
}

/// Rejects sample formats that are not plain integers or floats.
fn check_sample_format(path: &Path, dec: &mut Decoder<Cursor<&[u8]>>) -> Result<(), DemError> {
    let err = |e: TiffError| tiff_error(path, e, false);
    let bits: Vec<u16> = dec.find_tag_unsigned_vec(Tag::BitsPerSample).map_err(err)?.unwrap_or_else(|| vec![1]);
    let formats: Vec<u16> = dec.find_tag_unsigned_vec(Tag::SampleFormat).map_err(err)?.unwrap_or_else(|| vec![1]);
    let b = bits.first().copied().unwrap_or(1);
    let f = formats.first().copied().unwrap_or(1);
    let ok = match f {
        1 | 2 => matches!(b, 8 | 16 | 32),
        3 => matches!(b, 16 | 32 | 64),
        _ => false,
    };
    if ok {
        Ok(())
    } else {
        let kind = match f {
            1 => "unsigned integer",
            2 => "signed integer",
            3 => "IEEE float",
            4 => "untyped",
            5 => "complex integer",
            6 => "complex float",
            _ => "unknown",
        };
        Err(DemError::UnsupportedSampleFormat {
            path: path.to_path_buf(),
            found: format!("{b}-bit {kind} (SampleFormat {f}, BitsPerSample {b})"),
        })
    }
}

/// The GeoKeys the reader needs.
#[derive(Default)]
struct GeoKeys {
    present: bool,
    model_type: Option<u16>,
    pixel_is_point: bool,
    geographic: Option<u16>,
    datum: Option<u16>,
    projected: Option<u16>,
    projection: Option<u16>,
}

impl GeoKeys {
    /// Parses the GeoKeyDirectoryTag (only keys stored inline as SHORTs are
    /// needed; the others are skipped).
    fn read(path: &Path, dec: &mut Decoder<Cursor<&[u8]>>) -> Result<GeoKeys, DemError> {
        let dir: Vec<u16> = match dec.find_tag(Tag::GeoKeyDirectoryTag) {
            Ok(Some(v)) => v.into_u16_vec().map_err(|e| tiff_error(path, e, false))?,
            Ok(None) => return Ok(GeoKeys::default()),
            Err(e) => return Err(tiff_error(path, e, false)),
        };
        if dir.len() < 4 {
            return Err(DemError::Corrupt {
                path: path.to_path_buf(),
                reason: format!("GeoKeyDirectoryTag has {} values, needs at least 4", dir.len()),
            });
        }
        let mut keys = GeoKeys { present: true, ..GeoKeys::default() };
        let n = dir[3] as usize;
        for entry in dir[4..].chunks_exact(4).take(n) {
            let (id, location, value) = (entry[0], entry[1], entry[3]);
            if location != 0 {
                continue; // stored in GeoDoubleParams / GeoAsciiParams
            }
            match id {
                GT_MODEL_TYPE => keys.model_type = Some(value),
                GT_RASTER_TYPE => keys.pixel_is_point = value == RASTER_PIXEL_IS_POINT,
                GEOGRAPHIC_TYPE => keys.geographic = Some(value),
                GEOG_GEODETIC_DATUM => keys.datum = Some(value),
                PROJECTED_CS_TYPE => keys.projected = Some(value),
                PROJECTION => keys.projection = Some(value),
                _ => {}
            }
        }
        Ok(keys)
    }

    /// The CRS the keys describe.
    fn crs(&self, path: &Path) -> Result<Crs, DemError> {
        let unsupported = |reason: String| DemError::UnsupportedCrs { path: path.to_path_buf(), reason };
        let from_epsg = |code: u16, what: &str| {
            Crs::from_epsg(code as u32).map_err(|_| {
                unsupported(format!("{what} EPSG:{code} has no definition the projection library can use"))
            })
        };
        if !self.present {
            return Err(unsupported(
                "the file has no GeoKeyDirectory, so its CRS is unknown (assign one with \
                 gdal_edit.py -a_srs EPSG:xxxx)"
                    .into(),
            ));
        }
        // Model type 1 = projected, 2 = geographic, 3 = geocentric; when it
        // is missing, go by whichever CRS key is present.
        let model = self.model_type.unwrap_or(if self.projected.is_some() { 1 } else { 2 });
        match model {
            1 => match self.projected {
                Some(USER_DEFINED) | None => {
                    // ProjectionGeoKey 160zz / 161zz = UTM zone zz north /
                    // south, on a WGS84 or ETRS89 geographic base.
                    let base_ok =
                        matches!(self.geographic, Some(4326 | 4258)) || matches!(self.datum, Some(6326 | 6258));
                    match self.projection {
                        Some(p @ 16001..=16060) if base_ok => Ok(Crs::Utm { zone: (p - 16000) as u8, north: true }),
                        Some(p @ 16101..=16160) if base_ok => Ok(Crs::Utm { zone: (p - 16100) as u8, north: false }),
                        _ => Err(unsupported(
                            "user-defined projected CRS (ProjectedCSTypeGeoKey is user-defined \
                             or missing)"
                                .into(),
                        )),
                    }
                }
                Some(code) => from_epsg(code, "projected CRS"),
            },
            2 => match self.geographic {
                Some(USER_DEFINED) | None => match self.datum {
                    Some(6326 | 6258) => Ok(Crs::Geographic),
                    Some(d) => Err(unsupported(format!("user-defined geographic CRS on datum EPSG:{d}"))),
                    None => Err(unsupported("geographic CRS without GeographicTypeGeoKey or datum".into())),
                },
                Some(code) => from_epsg(code, "geographic CRS"),
            },
            3 => Err(unsupported("geocentric model type".into())),
            m => Err(unsupported(format!("unknown GTModelTypeGeoKey {m}"))),
        }
    }
}

/// Reads a tag as a vector of doubles, `None` if absent.
fn f64_tag(path: &Path, dec: &mut Decoder<Cursor<&[u8]>>, tag: Tag) -> Result<Option<Vec<f64>>, DemError> {
    match dec.find_tag(tag) {
        Ok(Some(v)) => v.into_f64_vec().map(Some).map_err(|e| tiff_error(path, e, false)),
        Ok(None) => Ok(None),
        Err(e) => Err(tiff_error(path, e, false)),
    }
}

/// The pixel-centre transform from ModelPixelScale + ModelTiepoint or from
/// ModelTransformation.
fn read_transform(
    path: &Path,
    dec: &mut Decoder<Cursor<&[u8]>>,
    pixel_is_point: bool,
) -> Result<GeoTransform, DemError> {
    let bad = |reason: String| DemError::UnsupportedGeoreference { path: path.to_path_buf(), reason };
    let scale = f64_tag(path, dec, Tag::ModelPixelScaleTag)?;
    let tie = f64_tag(path, dec, Tag::ModelTiepointTag)?;
    let matrix = f64_tag(path, dec, Tag::ModelTransformationTag)?;
    // (x, y) of raster point (i, j) = (a*i + b*j + c, d*i + e*j + f).
    let (a, b, c, d, e, f) = match (scale, tie, matrix) {
        (Some(s), Some(t), _) if s.len() >= 2 && t.len() >= 6 => {
            if t.len() >= 12 {
                return Err(bad(format!(
                    "{} tiepoints (ground control points) instead of one tiepoint and a pixel scale",
                    t.len() / 6
                )));
            }
            let (sx, sy) = (s[0], s[1]);
            (sx, 0.0, t[3] - t[0] * sx, 0.0, -sy, t[4] + t[1] * sy)
        }
        (_, _, Some(m)) if m.len() >= 16 => (m[0], m[1], m[3], m[4], m[5], m[7]),
        (_, _, Some(m)) => {
            return Err(DemError::Corrupt {
                path: path.to_path_buf(),
                reason: format!("ModelTransformationTag has {} values instead of 16", m.len()),
            })
        }
        (Some(_), None, None) | (None, Some(_), None) => {
            return Err(bad("only one of ModelPixelScale and ModelTiepoint is present".into()))
        }
        (Some(s), Some(t), None) => {
            return Err(DemError::Corrupt {
                path: path.to_path_buf(),
                reason: format!(
                    "ModelPixelScale has {} values (needs 3), ModelTiepoint {} (needs 6)",
                    s.len(),
                    t.len()
                ),
            })
        }
        (None, None, None) => return Err(DemError::NoGeoreference { path: path.to_path_buf() }),
    };
    if b != 0.0 || d != 0.0 {
        return Err(bad(format!("the ModelTransformation is rotated or sheared (terms {b}, {d})")));
    }
    if !(a.is_finite() && e.is_finite() && c.is_finite() && f.is_finite()) || a == 0.0 || e == 0.0 {
        return Err(bad(format!("pixel size {a} x {e} at origin ({c}, {f}) is zero or not finite")));
    }
    // PixelIsArea: raster point (0, 0) is the corner of pixel (0, 0), whose
    // centre is raster point (0.5, 0.5). PixelIsPoint: it is the centre.
    let half = if pixel_is_point { 0.0 } else { 0.5 };
    Ok(GeoTransform { origin_x: c + half * a, origin_y: f + half * e, dx: a, dy: e })
}

/// The GDAL_NODATA value, if any (an ASCII number; "nan" allowed).
fn read_nodata(dec: &mut Decoder<Cursor<&[u8]>>) -> Result<Option<f64>, TiffError> {
    let text = match dec.find_tag(Tag::GdalNodata)? {
        Some(Value::Ascii(s)) => s,
        Some(Value::List(l)) => match l.into_iter().next() {
            Some(Value::Ascii(s)) => s,
            _ => return Ok(None),
        },
        _ => return Ok(None),
    };
    let t = text.trim_matches(|c: char| c == '\0' || c.is_whitespace());
    Ok(t.parse::<f64>().ok())
}

/// Converts the decoded samples (band 1 of `spp` interleaved bands, or a
/// single plane) to `f32`, nodata and non-finite values becoming NaN.
fn to_f32(
    path: &Path,
    image: DecodingResult,
    width: usize,
    height: usize,
    spp: usize,
    nodata: Option<f64>,
) -> Result<Vec<f32>, DemError> {
    let n = width * height;
    fn pick<T: Copy>(v: &[T], n: usize, spp: usize, f: impl Fn(T) -> f32 + Sync) -> Option<Vec<f32>> {
        let stride = if v.len() == n {
            1
        } else if v.len() == n * spp {
            spp
        } else {
            return None;
        };
        Some(v.iter().step_by(stride).map(|&x| f(x)).collect())
    }
    // Integer nodata: compared exactly; float nodata: compared as f32 for
    // Float32 data (GDAL writes the value with limited precision).
    let nd = nodata.unwrap_or(f64::NAN);
    let nd32 = nd as f32;
    let int = |x: f64| -> f32 {
        if x == nd {
            f32::NAN
        } else {
            x as f32
        }
    };
    let float = |x: f32| -> f32 {
        if x == nd32 || !x.is_finite() {
            f32::NAN
        } else {
            x
        }
    };
    let out = match image {
        DecodingResult::U8(v) => pick(&v, n, spp, |x| int(x as f64)),
        DecodingResult::I8(v) => pick(&v, n, spp, |x| int(x as f64)),
        DecodingResult::U16(v) => pick(&v, n, spp, |x| int(x as f64)),
        DecodingResult::I16(v) => pick(&v, n, spp, |x| int(x as f64)),
        DecodingResult::U32(v) => pick(&v, n, spp, |x| int(x as f64)),
        DecodingResult::I32(v) => pick(&v, n, spp, |x| int(x as f64)),
        DecodingResult::F16(v) => pick(&v, n, spp, |x| float(x.to_f32())),
        DecodingResult::F32(v) => pick(&v, n, spp, float),
        DecodingResult::F64(v) => pick(&v, n, spp, |x| if x == nd || !x.is_finite() { f32::NAN } else { x as f32 }),
        DecodingResult::U64(_) | DecodingResult::I64(_) => {
            return Err(DemError::UnsupportedSampleFormat { path: path.to_path_buf(), found: "64-bit integer".into() })
        }
    };
    out.ok_or_else(|| DemError::Corrupt {
        path: path.to_path_buf(),
        reason: format!("decoded sample count does not match {width}x{height} pixels with {spp} samples each"),
    })
}
