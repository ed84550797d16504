//! Cross-checks the GeoTIFF reader on encodings GDAL writes but the shared
//! files do not cover (LZW + floating-point predictor, big-endian files,
//! odd tile/strip sizes, planar and pixel-interleaved multi-band, other
//! sample types, PixelIsArea): each variant is made with `gdal_translate`
//! (Debian package `gdal-bin`) from a shared file and must read back
//! identical to the original. Skipped when `gdal_translate` is not installed.

mod common_data;

use std::process::Command;

use common_data::data_file;
use landscaper_ingest::dem::{read_dem, Raster};

fn have_gdal_translate() -> bool {
    let ok = Command::new("gdal_translate").arg("--version").output().is_ok_and(|o| o.status.success());
    if !ok {
        landscaper_model::skip("gdal_translate is not installed (apt-get install gdal-bin)");
    }
    ok
}

fn assert_same(a: &Raster, b: &Raster, what: &str) {
    assert_eq!((a.width, a.height, a.crs), (b.width, b.height, b.crs), "{what}");
    let (s, t) = (a.transform, b.transform);
    for (p, q) in [(s.origin_x, t.origin_x), (s.origin_y, t.origin_y), (s.dx, t.dx), (s.dy, t.dy)] {
        assert!((p - q).abs() <= 1e-9 * p.abs().max(1.0), "{what}: {s:?} vs {t:?}");
    }
    for (i, (x, y)) in a.data.iter().zip(&b.data).enumerate() {
        assert!(x == y || (x.is_nan() && y.is_nan()), "{what}: sample {i}: {x} vs {y}");
    }
}

fn variants(rel: &str, cases: &[&[&str]]) {
    let Some(src) = data_file(rel) else { return };
    if !have_gdal_translate() {
        return;
    }
    let orig = read_dem(&src).unwrap();
    let dir = tempfile::tempdir().unwrap();
    for (k, args) in cases.iter().enumerate() {
        let out = dir.path().join(format!("v{k}.tif"));
        let st = Command::new("gdal_translate").arg("-q").args(*args).arg(&src).arg(&out).status().unwrap();
        assert!(st.success(), "gdal_translate {args:?} failed");
        let r = read_dem(&out).unwrap_or_else(|e| panic!("{args:?}: {e}"));
        assert_same(&orig, &r, &format!("{rel} via gdal_translate {}", args.join(" ")));
    }
}

#[test]
fn float32_variants() {
    variants(
        "andorra/andorra_utm31n_f32_tiled.tif",
        &[
            &[
                "-co",
                "COMPRESS=LZW",
                "-co",
                "PREDICTOR=3",
                "-co",
                "TILED=YES",
                "-co",
                "BLOCKXSIZE=128",
                "-co",
                "BLOCKYSIZE=64",
            ],
            // Not ENDIANNESS=BIG with PREDICTOR=3: GDAL 3.6 writes such files
            // wrongly (gdallocationinfo reads its own output as -4.488e18 where
            // the source holds 2695.6167; we read the same bytes the same way).
            &["-co", "COMPRESS=LZW", "-co", "PREDICTOR=3", "-co", "BLOCKYSIZE=7"],
            &["-co", "COMPRESS=LZW", "-co", "BLOCKYSIZE=7", "-co", "ENDIANNESS=BIG"],
            &["-co", "COMPRESS=DEFLATE", "-co", "ENDIANNESS=BIG", "-co", "TILED=YES"],
            &["-co", "COMPRESS=LZW", "-co", "PREDICTOR=3", "-b", "1", "-b", "1", "-co", "INTERLEAVE=PIXEL"],
            &["-ot", "Float64", "-co", "COMPRESS=LZW", "-co", "PREDICTOR=3", "-co", "TILED=YES"],
            &["-co", "COMPRESS=NONE", "-mo", "AREA_OR_POINT=Area"],
        ],
    );
}

#[test]
fn int16_variants() {
    variants(
        "andorra/andorra_srtm3.tif",
        &[
            &["-co", "COMPRESS=LZW", "-co", "PREDICTOR=2", "-co", "BLOCKYSIZE=7", "-co", "ENDIANNESS=BIG"],
            &[
                "-co",
                "COMPRESS=LZW",
                "-co",
                "PREDICTOR=2",
                "-co",
                "TILED=YES",
                "-co",
                "BLOCKXSIZE=80",
                "-co",
                "BLOCKYSIZE=48",
            ],
            &["-co", "COMPRESS=DEFLATE", "-co", "PREDICTOR=2", "-co", "ENDIANNESS=BIG", "-co", "TILED=YES"],
            &["-co", "COMPRESS=LZW", "-b", "1", "-b", "1", "-b", "1", "-co", "INTERLEAVE=BAND", "-co", "PREDICTOR=2"],
            &["-co", "COMPRESS=DEFLATE", "-b", "1", "-b", "1", "-co", "INTERLEAVE=PIXEL", "-co", "PREDICTOR=2"],
            &["-ot", "Int32", "-co", "COMPRESS=LZW", "-co", "PREDICTOR=2"],
            &["-ot", "Float32", "-co", "COMPRESS=LZW", "-co", "PREDICTOR=3", "-co", "TILED=YES"],
            &["-co", "COMPRESS=PACKBITS", "-mo", "AREA_OR_POINT=Area"],
            &["-co", "COMPRESS=DEFLATE", "-co", "BIGTIFF=YES", "-co", "TILED=YES"],
        ],
    );
}
