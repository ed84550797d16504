//! Mosaicking: the two Bayreuth halves give back the whole raster, and
//! rasters that do not share a lattice are refused with a clear error.

mod common_data;

use std::path::PathBuf;

use common_data::data_file;
use landscaper_ingest::dem::{mosaic, read_dem, DemError, GeoTransform, Raster};
use landscaper_ingest::proj::Crs;

fn same_pixels(a: &Raster, b: &Raster) -> bool {
    a.data.len() == b.data.len() && a.data.iter().zip(&b.data).all(|(x, y)| x == y || (x.is_nan() && y.is_nan()))
}

#[test]
fn bayreuth_halves_equal_the_whole() {
    let (Some(s), Some(n), Some(w)) = (
        data_file("bayreuth/bayreuth_south_srtm3.tif"),
        data_file("bayreuth/bayreuth_north_srtm3.tif"),
        data_file("bayreuth/bayreuth_srtm3.tif"),
    ) else {
        return;
    };
    let south = read_dem(&s).unwrap();
    let north = read_dem(&n).unwrap();
    let whole = read_dem(&w).unwrap();
    for inputs in [vec![south.clone(), north.clone()], vec![north, south]] {
        let m = mosaic(inputs).unwrap();
        assert_eq!((m.width, m.height), (whole.width, whole.height));
        assert_eq!(m.crs, whole.crs);
        let (a, b) = (m.transform, whole.transform);
        for (p, q) in [(a.origin_x, b.origin_x), (a.origin_y, b.origin_y), (a.dx, b.dx), (a.dy, b.dy)] {
            assert!((p - q).abs() < 1e-12, "{a:?} vs {b:?}");
        }
        assert!(same_pixels(&m, &whole), "mosaic differs from bayreuth_srtm3.tif");
    }
}

fn raster(name: &str, w: usize, h: usize, ox: f64, oy: f64, d: f64, fill: f32) -> Raster {
    Raster {
        width: w,
        height: h,
        data: vec![fill; w * h],
        transform: GeoTransform { origin_x: ox, origin_y: oy, dx: d, dy: -d },
        crs: Crs::Utm { zone: 32, north: true },
        source: PathBuf::from(name),
    }
}

#[test]
fn union_first_valid_wins_and_gaps_are_nan() {
    let mut a = raster("a.tif", 2, 2, 0.0, 10.0, 1.0, 1.0);
    a.data[0] = f32::NAN;
    let b = raster("b.tif", 2, 2, 1.0, 9.0, 1.0, 2.0);
    let m = mosaic(vec![a, b]).unwrap();
    assert_eq!((m.width, m.height), (3, 3));
    assert_eq!(m.transform.origin_x, 0.0);
    assert_eq!(m.transform.origin_y, 10.0);
    let v: Vec<String> = m.data.iter().map(|v| format!("{v}")).collect();
    assert_eq!(v, ["NaN", "1", "NaN", "1", "1", "2", "NaN", "2", "2"]);
    assert_eq!(m.source, PathBuf::from("a.tif"));
}

#[test]
fn mismatches_are_errors_naming_both_files() {
    let a = raster("a.tif", 2, 2, 0.0, 10.0, 1.0, 1.0);
    let msg = |r: Result<Raster, DemError>| match r {
        Err(e @ DemError::MosaicMismatch { .. }) => e.to_string(),
        other => panic!("expected MosaicMismatch, got {other:?}"),
    };
    let spacing = msg(mosaic(vec![a.clone(), raster("b.tif", 2, 2, 5.0, 10.0, 2.0, 1.0)]));
    assert!(spacing.contains("a.tif") && spacing.contains("b.tif") && spacing.contains("spacing"), "{spacing}");
    let offset = msg(mosaic(vec![a.clone(), raster("c.tif", 2, 2, 0.5, 10.0, 1.0, 1.0)]));
    assert!(offset.contains("fraction of a pixel"), "{offset}");
    let mut g = raster("d.tif", 2, 2, 0.0, 10.0, 1.0, 1.0);
    g.crs = Crs::Geographic;
    let crs = msg(mosaic(vec![a.clone(), g]));
    assert!(crs.contains("CRS"), "{crs}");
    // Within the 1e-9 relative spacing tolerance: accepted.
    assert!(mosaic(vec![a.clone(), raster("e.tif", 2, 2, 2.0, 10.0, 1.0 + 1e-12, 1.0)]).is_ok());
    assert!(matches!(mosaic(vec![]), Err(DemError::EmptyMosaic)));
    let one = mosaic(vec![a.clone()]).unwrap();
    assert_eq!(one.data, a.data);
}
