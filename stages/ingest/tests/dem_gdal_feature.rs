//! With feature `gdal`: the GDAL reader gives the same raster as the
//! pure-Rust reader. (Needs the system GDAL library, Debian `libgdal-dev`.)
#![cfg(feature = "gdal")]

mod common_data;

use common_data::data_file;
use landscaper_ingest::dem::{read_dem, read_dem_gdal};

#[test]
fn gdal_and_pure_rust_readers_agree() {
    for rel in [
        "andorra/andorra_srtm3.tif",
        "andorra/andorra_srtm3_tiled_lzw.tif",
        "andorra/andorra_utm31n_f32_tiled.tif",
        "bayreuth/bayreuth_srtm3.tif",
        "bayreuth/bayreuth_north_srtm3.tif",
    ] {
        let Some(p) = data_file(rel) else { continue };
        let a = read_dem(&p).unwrap();
        let b = read_dem_gdal(&p).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((a.width, a.height, a.crs), (b.width, b.height, b.crs), "{rel}");
        let (s, t) = (a.transform, b.transform);
        for (x, y) in [(s.origin_x, t.origin_x), (s.origin_y, t.origin_y), (s.dx, t.dx), (s.dy, t.dy)] {
            assert!((x - y).abs() <= 1e-9 * x.abs().max(1.0), "{rel}: {s:?} vs {t:?}");
        }
        assert!(
            a.data.iter().zip(&b.data).all(|(x, y)| x == y || (x.is_nan() && y.is_nan())),
            "{rel}: pixel values differ"
        );
    }
}

#[test]
fn other_formats_go_through_gdal() {
    // An .hgt is read natively; the same file as GDAL's "SRTMHGT" driver sees it must match.
    let Some(p) = data_file("andorra/N42E001.hgt") else {
        return;
    };
    let a = read_dem(&p).unwrap();
    let b = read_dem_gdal(&p).unwrap();
    assert_eq!((a.width, a.height), (b.width, b.height));
    assert!(a.data.iter().zip(&b.data).all(|(x, y)| x == y || (x.is_nan() && y.is_nan())));
    assert!((a.transform.origin_x - b.transform.origin_x).abs() < 1e-9);
    assert!((a.transform.origin_y - b.transform.origin_y).abs() < 1e-9);
}
