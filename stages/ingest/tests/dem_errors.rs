//! The GeoTIFF reader on synthetic files written with the `tiff` crate's
//! encoder: every sample type and compression, the georeferencing variants,
//! and the error for each kind of bad input.

use std::fs::File;
use std::path::{Path, PathBuf};

use landscaper_ingest::dem::{read_dem, DemError, Raster};
use landscaper_ingest::proj::Crs;
use tiff::encoder::colortype::{self, ColorType};
use tiff::encoder::compression::DeflateLevel;
use tiff::encoder::{Compression, Predictor, TiffEncoder, TiffValue};
use tiff::tags::Tag;

/// GeoKeys: geographic WGS 84, PixelIsArea.
const GEO_4326_AREA: &[u16] = &[1, 1, 0, 3, 1024, 0, 1, 2, 1025, 0, 1, 1, 2048, 0, 1, 4326];
/// GeoKeys: WGS 84 / UTM 33S, PixelIsPoint.
const UTM_33S_POINT: &[u16] = &[1, 1, 0, 3, 1024, 0, 1, 1, 1025, 0, 1, 2, 3072, 0, 1, 32733];

/// Georeferencing tags to write.
#[derive(Clone, Copy)]
enum Geo<'a> {
    None,
    /// GeoKeys, ModelPixelScale (sx, sy), ModelTiepoint (x, y) at raster (0, 0).
    ScaleTie(&'a [u16], (f64, f64), (f64, f64)),
    /// GeoKeys and a ModelTransformation matrix.
    Matrix(&'a [u16], [f64; 16]),
}

#[allow(clippy::too_many_arguments)]
fn write_tiff<C: ColorType>(
    path: &Path,
    w: u32,
    h: u32,
    data: &[C::Inner],
    compression: Compression,
    predictor: Predictor,
    rows_per_strip: Option<u32>,
    geo: Geo,
    nodata: Option<&str>,
) where
    [C::Inner]: TiffValue,
{
    let file = File::create(path).unwrap();
    let mut enc = TiffEncoder::new(file).unwrap().with_compression(compression).with_predictor(predictor);
    let mut img = enc.new_image::<C>(w, h).unwrap();
    if let Some(r) = rows_per_strip {
        img.rows_per_strip(r).unwrap();
    }
    let d = img.encoder();
    match geo {
        Geo::None => {}
        Geo::ScaleTie(keys, (sx, sy), (x, y)) => {
            d.write_tag(Tag::GeoKeyDirectoryTag, keys).unwrap();
            d.write_tag(Tag::ModelPixelScaleTag, &[sx, sy, 0.0][..]).unwrap();
            d.write_tag(Tag::ModelTiepointTag, &[0.0, 0.0, 0.0, x, y, 0.0][..]).unwrap();
        }
        Geo::Matrix(keys, m) => {
            d.write_tag(Tag::GeoKeyDirectoryTag, keys).unwrap();
            d.write_tag(Tag::ModelTransformationTag, &m[..]).unwrap();
        }
    }
    if let Some(nd) = nodata {
        d.write_tag(Tag::GdalNodata, nd).unwrap();
    }
    img.write_data(data).unwrap();
}

fn tmp(name: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join(name);
    (dir, p)
}

const GEO: Geo = Geo::ScaleTie(GEO_4326_AREA, (0.5, 0.25), (10.0, 50.0));

fn check_geo(r: &Raster) {
    assert_eq!(r.crs, Crs::Geographic);
    // PixelIsArea: the tiepoint is the corner, the origin the centre.
    assert_eq!(r.transform.origin_x, 10.25);
    assert_eq!(r.transform.origin_y, 49.875);
    assert_eq!((r.transform.dx, r.transform.dy), (0.5, -0.25));
}

#[test]
fn no_geotags_is_no_georeference() {
    let (_d, p) = tmp("plain.tif");
    write_tiff::<colortype::Gray16>(
        &p,
        4,
        3,
        &[7; 12],
        Compression::Uncompressed,
        Predictor::None,
        None,
        Geo::None,
        None,
    );
    let e = read_dem(&p).unwrap_err();
    assert!(matches!(e, DemError::NoGeoreference { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(msg.contains("plain.tif") && msg.contains("gdal_translate"), "{msg}");
}

#[test]
fn int16_lzw_horizontal_predictor_partial_strip() {
    let (_d, p) = tmp("i16.tif");
    let (w, h) = (7u32, 10u32);
    let data: Vec<i16> = (0..w * h).map(|i| (i as i16 * 37 - 900) ^ 0x55).collect();
    let mut with_nd = data.clone();
    with_nd[5] = -32768;
    write_tiff::<colortype::GrayI16>(
        &p,
        w,
        h,
        &with_nd,
        Compression::Lzw,
        Predictor::Horizontal,
        Some(3),
        GEO,
        Some("-32768"),
    );
    let r = read_dem(&p).unwrap();
    check_geo(&r);
    assert_eq!((r.width, r.height), (7, 10));
    for (i, (&got, &want)) in r.data.iter().zip(&with_nd).enumerate() {
        if i == 5 {
            assert!(got.is_nan());
        } else {
            assert_eq!(got, want as f32, "sample {i}");
        }
    }
}

#[test]
fn every_sample_type_and_compression() {
    let (w, h) = (9u32, 6u32);
    let n = (w * h) as usize;
    let deflate = Compression::Deflate(DeflateLevel::Balanced);
    let cases: Vec<(&str, Compression, Predictor)> = vec![
        ("none", Compression::Uncompressed, Predictor::None),
        ("lzw", Compression::Lzw, Predictor::None),
        ("deflate", deflate, Predictor::None),
        ("packbits", Compression::Packbits, Predictor::None),
    ];
    for (cname, comp, pred) in cases {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join(format!("{cname}.tif"));
        let hp = if matches!(comp, Compression::Uncompressed) { Predictor::None } else { Predictor::Horizontal };
        let ramp = |i: usize| (i as f64 * 13.0) % 1000.0;

        let v: Vec<u16> = (0..n).map(|i| ramp(i) as u16 + 100).collect();
        write_tiff::<colortype::Gray16>(&p, w, h, &v, comp, hp, Some(4), GEO, None);
        let r = read_dem(&p).unwrap();
        check_geo(&r);
        assert!(r.data.iter().zip(&v).all(|(a, &b)| *a == b as f32), "u16 {cname}");

        let v: Vec<i32> = (0..n).map(|i| ramp(i) as i32 - 400).collect();
        write_tiff::<colortype::GrayI32>(&p, w, h, &v, comp, hp, None, GEO, Some("-400"));
        let r = read_dem(&p).unwrap();
        assert!(r.data[0].is_nan(), "i32 nodata {cname}");
        assert!(r.data.iter().zip(&v).skip(1).all(|(a, &b)| *a == b as f32), "i32 {cname}");

        let v: Vec<f32> = (0..n).map(|i| ramp(i) as f32 * 0.37 - 5.5).collect();
        write_tiff::<colortype::Gray32Float>(&p, w, h, &v, comp, pred, Some(2), GEO, Some("-9999"));
        let r = read_dem(&p).unwrap();
        assert_eq!(r.data, v, "f32 {cname}");

        let v: Vec<f64> = (0..n).map(|i| ramp(i) * 0.125 + 0.5).collect();
        write_tiff::<colortype::Gray64Float>(&p, w, h, &v, comp, pred, None, GEO, None);
        let r = read_dem(&p).unwrap();
        assert!(r.data.iter().zip(&v).all(|(a, &b)| *a == b as f32), "f64 {cname}");

        let v: Vec<u8> = (0..n).map(|i| (i * 7 % 251) as u8).collect();
        write_tiff::<colortype::Gray8>(&p, w, h, &v, comp, hp, None, GEO, None);
        let r = read_dem(&p).unwrap();
        assert!(r.data.iter().zip(&v).all(|(a, &b)| *a == b as f32), "u8 {cname}");

        // Three bands, chunky: band 1 is taken.
        let v: Vec<u16> = (0..3 * n).map(|i| if i % 3 == 0 { (i / 3) as u16 } else { 9999 }).collect();
        write_tiff::<colortype::RGB16>(&p, w, h, &v, comp, hp, Some(5), GEO, None);
        let r = read_dem(&p).unwrap();
        assert!(r.data.iter().enumerate().all(|(i, a)| *a == i as f32), "rgb16 {cname}");
    }
}

#[test]
fn utm_pixel_is_point_and_model_transformation() {
    let (_d, p) = tmp("utm.tif");
    let data: Vec<f32> = (0..12).map(|i| i as f32).collect();
    write_tiff::<colortype::Gray32Float>(
        &p,
        4,
        3,
        &data,
        Compression::Uncompressed,
        Predictor::None,
        None,
        Geo::ScaleTie(UTM_33S_POINT, (30.0, 30.0), (500000.0, 7000000.0)),
        None,
    );
    let r = read_dem(&p).unwrap();
    assert_eq!(r.crs, Crs::Utm { zone: 33, north: false });
    // PixelIsPoint: the tiepoint is the centre of pixel (0, 0).
    assert_eq!((r.transform.origin_x, r.transform.origin_y), (500000.0, 7000000.0));
    assert_eq!(r.bounds(), [500000.0, 6999940.0, 500090.0, 7000000.0]);
    assert_eq!(r.sample_bilinear(500015.0, 6999985.0), Some(2.5));

    // The same grid as a ModelTransformation, PixelIsArea: corner at (-15, +15).
    let m = [30.0, 0.0, 0.0, 499985.0, 0.0, -30.0, 0.0, 7000015.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
    let keys: &[u16] = &[1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 32733];
    write_tiff::<colortype::Gray32Float>(
        &p,
        4,
        3,
        &data,
        Compression::Uncompressed,
        Predictor::None,
        None,
        Geo::Matrix(keys, m),
        None,
    );
    let r2 = read_dem(&p).unwrap();
    assert_eq!(r2.transform, r.transform);

    // Rotated: refused.
    let mut rot = m;
    rot[1] = 2.0;
    write_tiff::<colortype::Gray32Float>(
        &p,
        4,
        3,
        &data,
        Compression::Uncompressed,
        Predictor::None,
        None,
        Geo::Matrix(keys, rot),
        None,
    );
    let e = read_dem(&p).unwrap_err();
    assert!(matches!(e, DemError::UnsupportedGeoreference { .. }), "{e:?}");
    assert!(e.to_string().contains("rotated"), "{e}");
}

#[test]
fn crs_variants() {
    let (_d, p) = tmp("crs.tif");
    let data = [1u16; 4];
    let write = |keys: &[u16]| {
        write_tiff::<colortype::Gray16>(
            &p,
            2,
            2,
            &data,
            Compression::Uncompressed,
            Predictor::None,
            None,
            Geo::ScaleTie(keys, (1.0, 1.0), (0.0, 0.0)),
            None,
        );
        read_dem(&p)
    };
    // ETRS89 / UTM 32N is read as WGS 84 / UTM 32N.
    assert_eq!(write(&[1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 25832]).unwrap().crs, Crs::Utm { zone: 32, north: true });
    // User-defined projected CRS with ProjectionGeoKey = UTM zone 31N on WGS 84.
    assert_eq!(
        write(&[1, 1, 0, 4, 1024, 0, 1, 1, 2048, 0, 1, 4326, 3072, 0, 1, 32767, 3074, 0, 1, 16031]).unwrap().crs,
        Crs::Utm { zone: 31, north: true }
    );
    // National grids are read (proj4rs): Lambert-93, NAD83.
    assert_eq!(write(&[1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 2154]).unwrap().crs.epsg(), 2154);
    assert_eq!(write(&[1, 1, 0, 2, 1024, 0, 1, 2, 2048, 0, 1, 4269]).unwrap().crs.epsg(), 4269);
    // Codes no table has, and user-defined ones.
    for keys in [
        &[1u16, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 9999][..],
        &[1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 32767],
        &[1, 1, 0, 2, 1024, 0, 1, 2, 2048, 0, 1, 5000],
        &[1, 1, 0, 1, 1024, 0, 1, 3],
    ] {
        let e = write(keys).unwrap_err();
        assert!(matches!(e, DemError::UnsupportedCrs { .. }), "{e:?}");
        assert!(e.to_string().contains("crs.tif") && e.to_string().contains("gdalwarp"), "{e}");
    }
    assert!(write(&[1, 1, 0, 2, 1024, 0, 1, 1, 3072, 0, 1, 9999]).unwrap_err().to_string().contains("9999"));
}

#[test]
fn other_errors() {
    let dir = tempfile::tempdir().unwrap();
    let e = read_dem(&dir.path().join("missing.tif")).unwrap_err();
    assert!(matches!(e, DemError::Io { .. }) && e.to_string().contains("missing.tif"), "{e:?}");

    let p = dir.path().join("text.tif");
    std::fs::write(&p, b"this is not a tiff file at all").unwrap();
    assert!(matches!(read_dem(&p).unwrap_err(), DemError::NotTiff { .. }));

    // An ASCII grid with half a header.
    let p = dir.path().join("dem.asc");
    std::fs::write(&p, b"ncols 2\n").unwrap();
    let e = read_dem(&p).unwrap_err();
    assert!(matches!(e, DemError::Corrupt { .. }) && e.to_string().contains("no `nrows`"), "{e:?}");

    let p = dir.path().join("dem.xyz");
    std::fs::write(&p, b"1 2 3\n").unwrap();
    #[cfg(not(feature = "gdal"))]
    {
        let e = read_dem(&p).unwrap_err();
        assert!(matches!(e, DemError::UnsupportedFormat { .. }), "{e:?}");
        assert!(e.to_string().contains("--features gdal") && e.to_string().contains("GeoTIFF"), "{e}");
    }

    let p = dir.path().join("N42E001.hgt");
    std::fs::write(&p, vec![0u8; 1000]).unwrap();
    let e = read_dem(&p).unwrap_err();
    assert!(matches!(e, DemError::InvalidHgt { .. }) && e.to_string().contains("1000 bytes"), "{e}");
    let p = dir.path().join("tile.hgt");
    std::fs::write(&p, vec![0u8; 2 * 1201 * 1201]).unwrap();
    assert!(matches!(read_dem(&p).unwrap_err(), DemError::InvalidHgt { .. }));
    // A valid name and size: an all-zero southern-hemisphere tile.
    let p = dir.path().join("S34W071.hgt");
    std::fs::write(&p, vec![0u8; 2 * 1201 * 1201]).unwrap();
    let r = read_dem(&p).unwrap();
    assert_eq!(r.bounds(), [-71.0, -34.0, -70.0, -33.0]);
}

/// A config over a small synthetic DEM at lon 10..12, lat 49..50.
fn stage_params(dem: &Path) -> landscaper_ingest::IngestParams {
    let text = format!(
        r#"{{ "region": {{ "bbox": [10.5, 49.2, 11.5, 49.8] }}, "inputs": {{ "dem": [{:?}] }} }}"#,
        dem.display().to_string()
    );
    let cfg = landscaper_model::Config::parse(&text, Path::new("m.json")).unwrap();
    let mut p = landscaper_ingest::IngestParams::from_config(&cfg);
    p.dem = vec![dem.to_path_buf()];
    p
}

#[test]
fn ingest_stage_rejects_an_all_nodata_dem() {
    let (_d, p) = tmp("void.tif");
    let geo = Geo::ScaleTie(GEO_4326_AREA, (0.25, 0.25), (10.0, 50.0));
    write_tiff::<colortype::GrayI16>(
        &p,
        8,
        4,
        &[-32768; 32],
        Compression::Uncompressed,
        Predictor::None,
        None,
        geo,
        Some("-32768"),
    );
    let e = landscaper_ingest::run(&stage_params(&p), &landscaper_model::NoProgress).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("void.tif") && msg.contains("no valid elevation"), "{msg}");
    assert!(e.is_input_error());
}

#[test]
fn ingest_stage_rejects_an_unknown_crs() {
    let (_d, p) = tmp("lambert.tif");
    // ProjectedCSTypeGeoKey 2154: RGF93 / Lambert-93, which Landscaper does not project.
    let keys: &[u16] = &[1, 1, 0, 3, 1024, 0, 1, 1, 1025, 0, 1, 1, 3072, 0, 1, 2154];
    let geo = Geo::ScaleTie(keys, (90.0, 90.0), (600000.0, 6800000.0));
    write_tiff::<colortype::GrayI16>(&p, 8, 4, &[500; 32], Compression::Uncompressed, Predictor::None, None, geo, None);
    let msg = landscaper_ingest::run(&stage_params(&p), &landscaper_model::NoProgress).unwrap_err().to_string();
    assert!(msg.contains("lambert.tif") && msg.contains("2154"), "{msg}");
}

#[test]
fn ingest_stage_rejects_elevations_off_the_earth() {
    let (_d, p) = tmp("spike.tif");
    let geo = Geo::ScaleTie(GEO_4326_AREA, (0.25, 0.25), (10.0, 50.0));
    let mut v = [500i16; 32];
    v[13] = 32767;
    write_tiff::<colortype::GrayI16>(&p, 8, 4, &v, Compression::Uncompressed, Predictor::None, None, geo, None);
    let e = landscaper_ingest::run(&stage_params(&p), &landscaper_model::NoProgress).unwrap_err();
    let msg = e.to_string();
    assert!(msg.contains("spike.tif") && msg.contains("column 5, row 1") && msg.contains("-a_nodata 32767"), "{msg}");
    assert!(e.is_input_error());
}

#[test]
fn ingest_stage_clamps_an_isolated_spike() {
    let (_d, p) = tmp("pit.tif");
    let geo = Geo::ScaleTie(GEO_4326_AREA, (0.25, 0.25), (10.0, 50.0));
    let mut v: Vec<i16> = (0..32).map(|i| 500 + 10 * (i % 8) as i16).collect();
    v[8 + 4] = -9000;
    write_tiff::<colortype::GrayI16>(&p, 8, 4, &v, Compression::Uncompressed, Predictor::None, None, geo, None);
    let out = landscaper_ingest::run(&stage_params(&p), &landscaper_model::NoProgress).unwrap();
    assert_eq!(out.summary.outliers_clamped, 1);
    assert!(out.summary.elevation_m[0] >= 500.0, "{:?}", out.summary.elevation_m);
    // Turned off, the pit stays and the terrain reaches down to it.
    let mut params = stage_params(&p);
    params.dem_outlier_m = 0.0;
    let out = landscaper_ingest::run(&params, &landscaper_model::NoProgress).unwrap();
    assert_eq!(out.summary.outliers_clamped, 0);
    assert!(out.summary.elevation_m[0] < 0.0, "{:?}", out.summary.elevation_m);
}
