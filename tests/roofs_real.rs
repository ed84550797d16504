//! The roofs node on every building of the bayreuth extract (4,267 real
//! OpenStreetMap footprints): every roof validates or falls back, fewer
//! than 0.5 % fall back, every roof covers its footprint and stays inside it.

mod common;

use std::path::Path;
use std::time::Instant;

use geo::Area;
use landscaper_design::Surface;
use landscaper_model::buildings::RoofShape;
use landscaper_model::{Config, NoProgress};

#[test]
fn every_bayreuth_building_gets_its_roof() {
    let Some(osm) = common::shared_data("bayreuth/north-bayreuth.osm.pbf") else { return };
    let Some(dem) = common::shared_data("bayreuth/bayreuth_srtm3.tif") else { return };
    // The extract's own bounding box, at 1:2000 (roofs are made in model mm; the buildings node never reads the DEM).
    let text = format!(
        r#"{{ "region": {{ "bbox": [11.4807, 49.9721, 11.6053, 50.047] }}, "scale": 2000,
             "inputs": {{ "dem": [{:?}], "osm": [{:?}] }} }}"#,
        dem.display().to_string(),
        osm.display().to_string()
    );
    let cfg = Config::parse(&text, Path::new("bayreuth_all.json")).expect("config");
    let bp = landscaper_ingest::BuildingParams::from_config(&cfg);
    let input = landscaper_ingest::buildings(&bp, &NoProgress).expect("buildings");
    let n = input.footprints.len();
    assert!(n >= 4267, "the extract's 4,267 buildings (a multipolygon may be several footprints): {n}");
    let t = Instant::now();
    let out = landscaper_roofs::roofs(&input, &landscaper_roofs::RoofParams::from_config(&cfg), &NoProgress);
    let s = &out.summary;
    eprintln!("{n} footprints in {:.2} s: {s:?}", t.elapsed().as_secs_f64());
    let fallbacks = s.ridge_fallbacks + s.flat_fallbacks;
    assert!((fallbacks as f64) < 0.005 * n as f64, "{fallbacks} of {n} fell back: {:?}", s.failure_kinds);
    assert_eq!(s.skeleton_failures, fallbacks, "every failure is a counted fallback");
    assert!(s.by_shape.get("gabled").copied().unwrap_or(0) as f64 > 0.7 * n as f64, "{:?}", s.by_shape);
    assert!(s.by_source.get("untagged").copied().unwrap_or(0) as f64 > 0.9 * n as f64, "{:?}", s.by_source);
    for r in &out.roofs {
        let ring: Vec<[f64; 2]> = r.outline.exterior().coords().map(|c| [c.x, c.y]).collect();
        let area: f64 = r
            .triangles
            .iter()
            .map(|[a, b, c]| ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs() / 2.0)
            .sum();
        if r.shape != RoofShape::Flat {
            let want = r.outline.unsigned_area();
            assert!((area - want).abs() <= 1e-6 * want + 1e-9, "{:?}: roof {area} of footprint {want}", r.source);
        }
        let size = landscaper_geom::bounds(ring.iter().copied());
        let tol = 1e-7 * (size.1[0] - size.0[0]).max(size.1[1] - size.0[1]).max(1.0);
        for p in r.triangles.iter().flatten() {
            let q = [p[0], p[1]];
            let inside =
                landscaper_geom::point_in_ring(q, &ring) || landscaper_geom::point_ring_distance(q, &ring) < tol;
            assert!(inside, "{:?}: roof point {p:?} outside its footprint", r.source);
        }
        assert!(r.walls_mm > 0.0 && r.walls_mm.is_finite());
    }
}

/// A part of bayreuth at 1:2000 through the whole pipeline to design: every
/// building piece a printable solid (our checker, admesh, PrusaSlicer) at
/// its buildings' heights, most of them with a ridge.
#[test]
fn bayreuth_houses_at_1_2000_print_with_ridges() {
    let Some(osm) = common::shared_data("bayreuth/north-bayreuth.osm.pbf") else { return };
    let Some(dem) = common::shared_data("bayreuth/bayreuth_srtm3.tif") else { return };
    let text = format!(
        r#"{{ "region": {{ "bbox": [11.590, 50.005, 11.596, 50.009] }}, "scale": 2000,
             "inputs": {{ "dem": [{:?}], "osm": [{:?}] }} }}"#,
        dem.display().to_string(),
        osm.display().to_string()
    );
    let cfg = Config::parse(&text, Path::new("bayreuth_houses.json")).expect("config");
    let mut p = landscaper::pipeline::Pipeline::new(&cfg);
    let run = p.dag.run(None, &[p.design, p.roofs, p.triangulate], true).expect("pipeline");
    let d: &landscaper_design::Designed = run.output(p.design).unwrap();
    let made: &landscaper_roofs::Roofs = run.output(p.roofs).unwrap();
    let tin = landscaper_design::TinSurface::new(
        &run.output::<landscaper_triangulate::Triangulated>(p.triangulate).unwrap().mesh,
    );
    assert!(made.roofs.len() > 200, "{} buildings", made.roofs.len());
    let houses: Vec<_> = d.pieces.iter().filter(|q| q.layer == "buildings").collect();
    assert_eq!(d.summary.buildings_raised, houses.len(), "every building piece stands at its heights");
    let dir = tempfile::tempdir().unwrap();
    let mut stls = Vec::new();
    let mut ridged = 0;
    for q in &houses {
        let r = landscaper_design::check(&q.solid);
        r.is_printable([1000.0; 3]).unwrap_or_else(|e| panic!("{}: {e}", q.code));
        // The top's vertices: a roof spans more than two print layers, a flat top none.
        let up: Vec<f64> = q.solid.vertices.iter().filter(|v| v[2] > tin.height(v[0], v[1])).map(|v| v[2]).collect();
        let (lo, hi) = up.iter().fold((f64::MAX, f64::MIN), |(l, h), z| (l.min(*z), h.max(*z)));
        ridged += usize::from(hi - lo > 0.4);
        let path = dir.path().join(format!("{}.stl", q.code));
        std::fs::write(&path, landscaper_design::stl::stl_bytes(&q.solid, &q.code)).unwrap();
        stls.push(path);
    }
    eprintln!("{} building pieces, {ridged} with a ridge; roofs {:?}", houses.len(), made.summary.by_shape);
    assert!(ridged as f64 > 0.7 * houses.len() as f64, "{ridged} of {} pieces show a ridge", houses.len());
    common::external_checks(&stls);
}
