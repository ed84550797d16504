//! Real data: ingest → triangulate → mark on the example regions, checked
//! against a plain point-in-polygon test of each triangle's centroid.
//!
//! Needs `../shared/data/` (see its README); the test says so and passes
//! without checking when the data is missing.

use std::path::Path;

use geo::{BoundingRect, Contains};
use geo_types::Point;
use landscaper_mark::Adjacency;
use landscaper_mark::{mark, winding_numbers, MarkParams};
use landscaper_model::{Config, NoProgress};
use landscaper_triangulate::{triangulate, TriParams};

fn check(config: &str) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let path = root.join(config);
    if !root.join("../shared/data").is_dir() {
        landscaper_model::skip(&format!("../shared/data is missing: {config} not checked"));
        return;
    }
    let cfg = Config::load(&path).expect("config loads");
    let ing = landscaper_ingest::run(&landscaper_ingest::IngestParams::from_config(&cfg), &NoProgress).expect("ingest");
    let t = &ing.terrain;
    let tri = triangulate(t, &TriParams::default(), &NoProgress).expect("triangulate");
    let m = mark(t, &tri, &MarkParams::default(), &NoProgress).expect("mark");
    eprintln!("{config}: {} features\n{:?}\n{:?}", t.features.len(), tri.summary, m.summary);
    assert_eq!(tri.summary.unrecovered_segments, 0);
    assert_eq!(m.summary.inconsistent_crossings, 0);

    // A bucket grid over feature bounding boxes for the point-in-polygon test.
    let cell = 20.0;
    let mut buckets: std::collections::HashMap<(i64, i64), Vec<u32>> = Default::default();
    for (f, feat) in t.features.iter().enumerate() {
        if let Some(r) = feat.area.bounding_rect() {
            for i in (r.min().x / cell).floor() as i64..=(r.max().x / cell).floor() as i64 {
                for j in (r.min().y / cell).floor() as i64..=(r.max().y / cell).floor() as i64 {
                    buckets.entry((i, j)).or_default().push(f as u32);
                }
            }
        }
    }
    let mesh = &tri.mesh;
    let adj = Adjacency::new(mesh).unwrap();
    let w = winding_numbers(mesh, &adj);
    let (mut set_bad, mut vis_bad, mut small_bad, mut bad_area, mut unexplained) = (0usize, 0usize, 0usize, 0.0, 0);
    let n = mesh.triangles.len();
    for (k, tr) in mesh.triangles.iter().enumerate() {
        let v = tr.map(|i| mesh.vertices[i as usize]);
        let c = Point::new((v[0][0] + v[1][0] + v[2][0]) / 3.0, (v[0][1] + v[1][1] + v[2][1]) / 3.0);
        let key = ((c.x() / cell).floor() as i64, (c.y() / cell).floor() as i64);
        let mut expect: Vec<u32> = buckets
            .get(&key)
            .map(|fs| fs.iter().copied().filter(|&f| t.features[f as usize].area.contains(&c)).collect())
            .unwrap_or_default();
        expect.sort_unstable();
        let got: Vec<u32> = w.states[w.of[k] as usize].iter().map(|x| x.0).collect();
        let ar = ((v[1][0] - v[0][0]) * (v[2][1] - v[0][1]) - (v[2][0] - v[0][0]) * (v[1][1] - v[0][1])) / 2.0;
        if got != expect {
            set_bad += 1;
            bad_area += ar;
            unexplained += usize::from(ar >= 1e-5);
            if set_bad <= 5 {
                eprintln!(
                    "  triangle {k} at {c:?}, area {ar:.2e} mm²: containing {got:?}, point-in-polygon {expect:?}"
                );
            }
        }
        let ok = |f: u32| {
            if f == u32::MAX {
                expect.is_empty()
            } else {
                expect.contains(&f)
            }
        };
        vis_bad += usize::from(!ok(m.visible[k]));
        small_bad += usize::from(!ok(m.smallest[k]));
    }
    eprintln!(
        "{config}: {n} triangles; containing set disagrees on {set_bad} ({bad_area:.2e} mm²), visible on {vis_bad}, smallest on {small_bad}"
    );
    // Every disagreement is a sliver (< 1e-5 mm²) along a boundary, mostly
    // where a clipped feature runs along the region outline a rounding error
    // away from it: its centroid lies on a boundary within rounding, so the
    // point-in-polygon test cannot decide it. Require 99.5 % agreement, no
    // disagreement on a larger triangle, and a negligible total area. (Ingest
    // widening tapers until they print made more boundaries meet within
    // rounding: 235 such slivers of 65,628 triangles in andorra, 1.2e-5 mm²
    // together, where there had been fewer than 66.)
    assert_eq!(unexplained, 0, "{config}: disagreement on a triangle of ≥ 1e-5 mm²");
    for bad in [set_bad, vis_bad, small_bad] {
        assert!(bad as f64 <= 0.005 * n as f64, "{config}: {bad} of {n} disagree");
    }
    assert!(bad_area < 1e-3, "{config}: disagreeing area {bad_area}");
}

#[test]
fn andorra_agrees_with_point_in_polygon() {
    check("configs/andorra.json");
}

#[test]
fn bayreuth_agrees_with_point_in_polygon() {
    check("configs/bayreuth.json");
}
