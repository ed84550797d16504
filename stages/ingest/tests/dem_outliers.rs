//! Outlier clamping leaves real terrain alone: no sample of the Andorra,
//! Bayreuth and Juan de Fuca DEMs (steep Pyrenees, gentle Franconia, a
//! coast with sea cliffs) is an isolated spike.

mod common_data;

use common_data::data_file;
use landscaper_ingest::dem::{clamp_outliers, fill_voids, read_dem};

#[test]
fn real_dems_have_no_isolated_spikes() {
    for rel in [
        "andorra/andorra_srtm3.tif",
        "andorra/N42E001.hgt",
        "bayreuth/bayreuth_srtm3.tif",
        "juan_de_fuca/N48W125_srtm1.tif",
    ] {
        let Some(path) = data_file(rel) else { continue };
        let mut r = read_dem(&path).unwrap();
        fill_voids(&mut r);
        let before = r.data.clone();
        let (n, largest) = clamp_outliers(&mut r, 150.0);
        assert_eq!(n, 0, "{rel}: {n} samples clamped, the largest {largest:.0} m off");
        assert!(r.data.iter().zip(&before).all(|(a, b)| a.to_bits() == b.to_bits()), "{rel}: samples changed");
        // One spike planted in the middle is found.
        let i = r.height / 2 * r.width + r.width / 2;
        if !r.data[i].is_nan() {
            r.data[i] += 5000.0;
            assert_eq!(clamp_outliers(&mut r, 150.0).0, 1, "{rel}");
            assert!((r.data[i] - before[i]).abs() < 100.0, "{rel}: {} against {}", r.data[i], before[i]);
        }
    }
}
