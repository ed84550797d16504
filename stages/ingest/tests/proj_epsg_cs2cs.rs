//! National grids through proj4rs against PROJ's `cs2cs` (Debian package
//! `proj-bin`) given the same PROJ string (the `+datum=` names spelled out as
//! the ellipsoid and `towgs84` that proj4rs uses; no grid files): points
//! across each CRS, forward and back, within 1 mm.

use std::io::Write;
use std::process::{Command, Stdio};

use landscaper_ingest::proj::{epsg_proj, Crs};

/// (EPSG code, lon/lat points inside it).
const CASES: &[(u16, &[[f64; 2]])] = &[
    // RGF93 / Lambert-93 (lcc): Paris, Bayonne, Strasbourg, Marseille.
    (2154, &[[2.35, 48.85], [-1.5, 43.5], [7.75, 48.58], [5.37, 43.3]]),
    // CH1903+ / LV95 (somerc): Bern, Zürich, Geneva, Lauterbrunnen.
    (2056, &[[7.44, 46.95], [8.54, 47.37], [6.14, 46.2], [7.91, 46.59]]),
    // OSGB 1936 / British National Grid (tmerc): London, Edinburgh, Land's End, Norwich.
    (27700, &[[-0.13, 51.5], [-3.19, 55.95], [-5.7, 50.07], [1.3, 52.63]]),
    // Amersfoort / RD New (sterea): Amsterdam, Utrecht, Groningen, Vlissingen.
    (28992, &[[4.9, 52.37], [5.12, 52.09], [6.57, 53.22], [3.57, 51.44]]),
    // DHDN / 3-degree Gauss-Krüger zone 3 (tmerc): Frankfurt, Karlsruhe, Hamburg, Ulm.
    (31467, &[[8.68, 50.11], [8.4, 49.01], [10.0, 53.55], [9.99, 48.4]]),
    // NAD83 / UTM zone 17N: Ohio, Toronto, Atlanta, Miami.
    (26917, &[[-81.0, 40.0], [-79.38, 43.65], [-84.39, 33.75], [-80.19, 25.77]]),
    // NAD83 geographic.
    (4269, &[[-100.0, 40.0], [-75.0, 45.0], [-120.0, 35.0], [-90.0, 30.0]]),
];

/// The PROJ string with `+datum=` replaced by what proj4rs takes it for.
fn spelled_out(s: &str) -> String {
    s.replace("+datum=OSGB36", "+ellps=airy +towgs84=446.448,-125.157,542.060,0.1502,0.2470,0.8421,-20.4894")
        .replace("+datum=potsdam", "+ellps=bessel +towgs84=598.1,73.7,418.2,0.202,0.045,-2.455,6.7")
        .replace("+datum=NAD83", "+ellps=GRS80 +towgs84=0,0,0")
}

/// `cs2cs` of `points` from WGS 84 to `proj` (or back, with `-I`).
fn cs2cs(proj: &str, inverse: bool, points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut cmd = Command::new("cs2cs");
    if inverse {
        cmd.arg("-I");
    }
    cmd.args(["-f", "%.10f", "+proj=longlat", "+datum=WGS84", "+no_defs", "+to"]);
    cmd.args(proj.split_whitespace());
    let mut child = cmd.stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().expect("run cs2cs");
    let mut input = String::new();
    for [a, b] in points {
        input += &format!("{a:.10} {b:.10}\n");
    }
    child.stdin.take().unwrap().write_all(input.as_bytes()).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "cs2cs {proj}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().take(2).map(|t| t.parse().unwrap()).collect();
            [v[0], v[1]]
        })
        .collect()
}

#[test]
fn national_grids_match_cs2cs_within_a_millimetre() {
    if Command::new("cs2cs").arg("--version").output().is_err() {
        landscaper_model::skip("cs2cs is not installed (apt-get install proj-bin)");
        return;
    }
    let m_per_deg = 111_320.0;
    for &(code, points) in CASES {
        let p = epsg_proj(code).unwrap_or_else(|| panic!("EPSG:{code} is not available"));
        let crs = Crs::parse(&format!("EPSG:{code}")).unwrap();
        let proj = spelled_out(p.proj_string);
        let want = cs2cs(&proj, false, points);
        let scale = if p.geographic { m_per_deg } else { 1.0 };
        let mut worst = 0.0f64;
        for (q, w) in points.iter().zip(&want) {
            let (x, y) = crs.from_lonlat(q[0], q[1]);
            let err = (x - w[0]).hypot(y - w[1]) * scale;
            assert!(err <= 1e-3, "EPSG:{code} at {q:?}: ({x}, {y}) against cs2cs {w:?}: {err} m");
            worst = worst.max(err);
        }
        // Back: cs2cs's projected points to lon/lat.
        let back = cs2cs(&proj, true, &want);
        for (w, b) in want.iter().zip(&back) {
            let (lon, lat) = crs.to_lonlat(w[0], w[1]);
            let err = ((lon - b[0]) * (lat.to_radians().cos())).hypot(lat - b[1]) * m_per_deg;
            assert!(err <= 1e-3, "EPSG:{code} back from {w:?}: ({lon}, {lat}) against cs2cs {b:?}: {err} m");
            worst = worst.max(err);
        }
        eprintln!("EPSG:{code}: within {:.1} µm of cs2cs", worst * 1e6);
    }
}

#[test]
fn a_code_without_a_definition_is_a_clear_error() {
    let e = Crs::parse("EPSG:999999").unwrap_err().to_string();
    assert!(e.contains("EPSG:999999") && e.contains("gdalwarp"), "{e}");
    assert_eq!(Crs::parse("EPSG:2154").unwrap().to_string(), "EPSG:2154 (RGF93 / Lambert-93)");
}
