//! A DEM in a national grid: the Andorra DEM warped by `gdalwarp` (Debian
//! package `gdal-bin`) into Lambert-93 (EPSG:2154, read through proj4rs)
//! gives the Andorra example's terrain as the same DEM warped into UTM 31N
//! (our own projection) does: the same footprint, the same surface within
//! 0.3 mm RMS, shifted by less than 0.15 mm (1.5 m, a fiftieth of a DEM
//! pixel). Both warps are compared with each other because gdalwarp's
//! resampling itself moves either of them about 0.5 mm against the
//! unwarped DEM (measured: 0.48 mm RMS, 0.42 mm east for Lambert-93,
//! 0.63 mm for UTM 31N). The Lambert-93 file as an ESRI ASCII grid with
//! its `.prj` (`gdal_translate -of AAIGrid`) reads as the GeoTIFF does.

mod common_data;

use std::process::Command;

use common_data::data_file;
use landscaper_ingest::dem::read_dem;
use landscaper_ingest::{run, IngestParams};
use landscaper_model::{Config, NoProgress};

#[test]
fn the_andorra_dem_in_lambert_93_gives_the_terrain_of_utm() {
    let Some(src) = data_file("andorra/andorra_srtm3.tif") else { return };
    if Command::new("gdalwarp").arg("--version").output().is_err() {
        landscaper_model::skip("gdalwarp is not installed (apt-get install gdal-bin)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let warp = |crs: &str| {
        let out = dir.path().join(format!("andorra_{}.tif", crs.replace(':', "_")));
        let o = Command::new("gdalwarp")
            .args(["-q", "-et", "0", "-r", "cubic", "-t_srs", crs])
            .arg(&src)
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "gdalwarp: {}", String::from_utf8_lossy(&o.stderr));
        out
    };
    let (lambert, utm) = (warp("EPSG:2154"), warp("EPSG:32631"));

    // As RGE ALTI ships it: an ESRI ASCII grid with a .prj, read as the GeoTIFF.
    let asc = dir.path().join("andorra_2154.asc");
    let o = Command::new("gdal_translate").args(["-q", "-of", "AAIGrid"]).arg(&lambert).arg(&asc).output().unwrap();
    assert!(o.status.success(), "gdal_translate: {}", String::from_utf8_lossy(&o.stderr));
    let (t, g) = (read_dem(&lambert).unwrap(), read_dem(&asc).unwrap());
    assert_eq!((g.width, g.height, g.crs), (t.width, t.height, t.crs));
    let (a, b) = (g.transform, t.transform);
    for (p, q) in [(a.origin_x, b.origin_x), (a.origin_y, b.origin_y), (a.dx, b.dx), (a.dy, b.dy)] {
        assert!((p - q).abs() < 1e-6, "{a:?} vs {b:?}");
    }
    for (x, y) in g.data.iter().zip(&t.data) {
        assert!((x - y).abs() <= 1e-3 * x.abs().max(1.0) || (x.is_nan() && y.is_nan()), "{x} vs {y}");
    }

    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let cfg = Config::load(&root.join("configs/andorra.json")).unwrap();
    let mut p = IngestParams::from_config(&cfg);
    p.osm.clear();
    p.dem = vec![utm];
    let a = run(&p, &NoProgress).unwrap();
    p.dem = vec![lambert];
    let b = run(&p, &NoProgress).unwrap();
    assert!(b.summary.dem_crs.starts_with("EPSG:2154"), "{}", b.summary.dem_crs);

    assert!(a.summary.dem_crs.starts_with("EPSG:32631"), "{}", a.summary.dem_crs);
    // The same footprint: the region does not depend on the DEM.
    let (ra, rb) = (&a.terrain.region, &b.terrain.region);
    assert_eq!(ra.exterior().0.len(), rb.exterior().0.len());
    for (p, q) in ra.exterior().0.iter().zip(&rb.exterior().0) {
        assert!((p.x - q.x).abs() < 1e-6 && (p.y - q.y).abs() < 1e-6, "{p:?} vs {q:?}");
    }

    // The surface, sampled on the original grid inside the region: the
    // difference, and the shift that best explains it (least squares on the
    // gradient).
    let (ha, hb) = (&a.terrain.heights, &b.terrain.heights);
    let (mut n, mut sq) = (0.0, 0.0);
    let (mut gxx, mut gxy, mut gyy, mut gxd, mut gyd) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let s = ha.spacing;
    for j in 2..ha.ny - 2 {
        for i in 2..ha.nx - 2 {
            let (x, y) = (ha.origin[0] + i as f64 * s, ha.origin[1] + j as f64 * s);
            if !geo::Contains::contains(ra, &geo::Point::new(x, y)) {
                continue;
            }
            let d = hb.height(x, y) - ha.at(i, j);
            let gx = (ha.at(i + 1, j) - ha.at(i - 1, j)) / (2.0 * s);
            let gy = (ha.at(i, j + 1) - ha.at(i, j - 1)) / (2.0 * s);
            n += 1.0;
            sq += d * d;
            (gxx, gxy, gyy, gxd, gyd) = (gxx + gx * gx, gxy + gx * gy, gyy + gy * gy, gxd + gx * d, gyd + gy * d);
        }
    }
    let rms = (sq / n).sqrt();
    let det = gxx * gyy - gxy * gxy;
    let shift = [(gyy * gxd - gxy * gyd) / det, (gxx * gyd - gxy * gxd) / det];
    eprintln!("Lambert-93 against UTM 31N: {n} samples, {rms:.3} mm RMS, best-fit shift {shift:.4?} mm");
    assert!(n > 1000.0, "{n} samples");
    assert!(rms <= 0.3, "{rms} mm RMS");
    assert!(shift[0].hypot(shift[1]) < 0.15, "shifted by {shift:?} mm");
}
