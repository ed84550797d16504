//! UTM projection checked against PROJ's `cs2cs` (PROJ 9.1.1, Debian bookworm
//! package `proj-bin`).
//!
//! Forward references (lon lat in, easting northing out, 0.1 mm rounding):
//! ```text
//! cs2cs -f %.4f +proj=longlat +datum=WGS84 +to +proj=utm +zone=31 +datum=WGS84
//! cs2cs -f %.4f +proj=longlat +datum=WGS84 +to +proj=utm +zone=32 +datum=WGS84
//! cs2cs -f %.4f +proj=longlat +datum=WGS84 +to +proj=utm +zone=34 +south +datum=WGS84
//! ```
//! Inverse references: the forward outputs above fed back, exactly as printed, to
//! ```text
//! cs2cs -I -f %.10f +proj=longlat +datum=WGS84 +to +proj=utm +zone=ZZ [+south] +datum=WGS84
//! ```
//! Some points lie far outside their zone on purpose (up to 12 degrees from the
//! central meridian, i.e. two zones beyond), to check the series there too.

use landscaper_ingest::proj::Crs;

/// One reference point: (lon, lat) -> (x, y) forward, and (x, y) -> (ilon, ilat) inverse.
struct Ref {
    lon: f64,
    lat: f64,
    x: f64,
    y: f64,
    ilon: f64,
    ilat: f64,
}

const fn r(lon: f64, lat: f64, x: f64, y: f64, ilon: f64, ilat: f64) -> Ref {
    Ref { lon, lat, x, y, ilon, ilat }
}
/// Zone 31N references (`cs2cs ... +zone=31 ...`).
const UTM31N: &[Ref] = &[
    r(1.5, 42.5, 376749.5480, 4706383.1705, 1.5000000005, 42.5000000004),
    r(1.42, 42.43, 370031.2946, 4698729.6460, 1.4199999999, 42.4299999997),
    r(1.78, 42.66, 400012.6532, 4723780.9224, 1.7800000002, 42.6600000001),
    r(3.0, 0.0, 500000.0000, 0.0000, 3.0000000000, 0.0000000000),
    r(0.0, 60.0, 332705.1789, 6655205.4836, 0.0000000005, 59.9999999997),
    r(-3.0, 80.0, 383885.3487, 8887579.0077, -2.9999999980, 79.9999999999),
    r(6.0, 45.0, 736446.0261, 4987329.5047, 6.0000000000, 45.0000000000),
    r(9.0, 30.0, 1079218.6536, 3333984.3714, 9.0000000005, 30.0000000001),
    r(15.0, 42.5, 1486591.0610, 4775632.4151, 14.9999999999, 42.4999999996),
    r(1.0, 10.0, 280766.8612, 1106077.1297, 1.0000000003, 10.0000000000),
];

/// Zone 32N references (`cs2cs ... +zone=32 ...`).
const UTM32N: &[Ref] = &[
    r(11.4, 49.88, 672420.2191, 5528050.8774, 11.3999999998, 49.8799999997),
    r(11.68, 50.1, 691656.7534, 5553189.1116, 11.6800000005, 50.1000000002),
    r(11.55, 49.95, 682930.1725, 5536188.5228, 11.5500000001, 49.9499999998),
    r(9.0, 50.0, 500000.0000, 5538630.7029, 9.0000000000, 50.0000000003),
    r(12.0, 50.0, 714984.2367, 5542944.0186, 11.9999999995, 49.9999999996),
    r(0.0, 51.0, -130978.9326, 5688480.8696, -0.0000000001, 51.0000000003),
];

/// Zone 34S references (`cs2cs ... +zone=34 +south ...`).
const UTM34S: &[Ref] = &[
    r(18.42, -33.92, 261488.8264, 6243716.3330, 18.4200000002, -33.9200000000),
    r(21.0, -34.0, 500000.0000, 6237844.0224, 21.0000000000, -34.0000000000),
    r(24.0, -1.0, 833927.9371, 9889317.1622, 24.0000000000, -1.0000000004),
    r(19.5, -60.0, 416338.2531, 3347640.3181, 19.4999999997, -59.9999999997),
    r(30.0, -20.0, 1444443.1148, 7763001.5520, 30.0000000003, -20.0000000002),
];

fn check(crs: Crs, refs: &[Ref]) -> (f64, f64) {
    let mut max_fwd: f64 = 0.0;
    let mut max_inv: f64 = 0.0;
    for p in refs {
        let (x, y) = crs.from_lonlat(p.lon, p.lat);
        let d = (x - p.x).hypot(y - p.y);
        // 1 mm, plus the 0.05 mm rounding of the reference.
        assert!(
            d < 1e-3,
            "{crs}: forward ({}, {}) -> ({x:.4}, {y:.4}), cs2cs says ({}, {}): {d} m off",
            p.lon,
            p.lat,
            p.x,
            p.y
        );
        max_fwd = max_fwd.max(d);
        let (lon, lat) = crs.to_lonlat(p.x, p.y);
        let e = (lon - p.ilon).abs().max((lat - p.ilat).abs());
        assert!(
            e < 1e-9,
            "{crs}: inverse ({}, {}) -> ({lon:.10}, {lat:.10}), cs2cs says ({}, {})",
            p.x,
            p.y,
            p.ilon,
            p.ilat
        );
        max_inv = max_inv.max(e);
        // Round trip of our own implementation.
        let (lon2, lat2) = crs.to_lonlat(x, y);
        assert!((lon2 - p.lon).abs() < 1e-10 && (lat2 - p.lat).abs() < 1e-10);
    }
    (max_fwd, max_inv)
}

#[test]
fn utm_matches_cs2cs() {
    let mut worst = (0.0f64, 0.0f64);
    for (crs, refs) in [
        (Crs::parse("EPSG:32631").unwrap(), UTM31N),
        (Crs::parse("EPSG:32632").unwrap(), UTM32N),
        (Crs::parse("EPSG:32734").unwrap(), UTM34S),
    ] {
        let (f, i) = check(crs, refs);
        eprintln!("{crs}: max forward error {:.3} mm, max inverse error {:.2e} deg", f * 1e3, i);
        worst = (worst.0.max(f), worst.1.max(i));
    }
    eprintln!("max projection error vs cs2cs: {:.3} mm forward, {:.2e} deg inverse", worst.0 * 1e3, worst.1);
}

#[test]
fn round_trip_dense() {
    // Dense self-consistency over a zone and two zones beyond on each side.
    let crs = Crs::Utm { zone: 31, north: true };
    let mut worst: f64 = 0.0;
    for i in -70..=70 {
        for j in 0..=40 {
            let lat = i as f64 * 1.2;
            let lon = 3.0 - 15.0 + j as f64 * 0.75;
            let (x, y) = crs.from_lonlat(lon, lat);
            let (lon2, lat2) = crs.to_lonlat(x, y);
            worst = worst.max((lon2 - lon).abs()).max((lat2 - lat).abs());
        }
    }
    assert!(worst < 1e-10, "round trip error {worst} deg");
}

#[test]
fn serde_round_trip() {
    for crs in [Crs::Geographic, Crs::Utm { zone: 34, north: false }] {
        let s = serde_json::to_string(&crs).unwrap();
        assert_eq!(serde_json::from_str::<Crs>(&s).unwrap(), crs);
    }
}
