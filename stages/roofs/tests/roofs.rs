//! The roofs node on synthetic footprints: heights from tags, types and the
//! untagged heuristic, the shape distribution, and the roofs' geometry.

use std::collections::BTreeMap;

use geo_types::{LineString, Polygon};
use landscaper_model::buildings::{BuildingInput, Buildings, Footprint, Roof, RoofShape};
use landscaper_model::{NoProgress, SourceRef};
use landscaper_roofs::{roofs, RoofParams, Roofs};

/// 1:2000.
const MM: f64 = 0.5;

fn poly(pts: &[[f64; 2]]) -> Polygon<f64> {
    Polygon::new(LineString::from(pts.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>()), vec![])
}

/// A `w` × `d` m rectangle at `x0` (m), in model mm.
fn rect(x0: f64, w: f64, d: f64) -> Polygon<f64> {
    let (x0, w, d) = (x0 * MM, w * MM, d * MM);
    poly(&[[x0, 0.0], [x0 + w, 0.0], [x0 + w, d], [x0, d]])
}

fn footprint(id: i64, outline: Polygon<f64>, tags: &[(&str, &str)]) -> Footprint {
    let tags: BTreeMap<String, String> = tags.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect();
    Footprint { source: SourceRef { kind: "way".into(), id }, outline, tags, landuse: None }
}

fn params(b: Buildings) -> RoofParams {
    RoofParams { buildings: b, exaggeration: 1.0, layer_height_mm: 0.2 }
}

fn run(footprints: Vec<Footprint>, b: Buildings) -> Roofs {
    roofs(&BuildingInput { mm_per_m: MM, footprints }, &params(b), &NoProgress)
}

fn top(r: &Roof) -> f64 {
    r.triangles.iter().flatten().fold(0.0f64, |m, p| m.max(p[2]))
}

/// The roof's height at `p`, if a triangle holds it.
fn z_at(r: &Roof, p: [f64; 2]) -> Option<f64> {
    r.triangles.iter().find_map(|[a, b, c]| {
        let d = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
        let l1 = ((p[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (p[1] - a[1])) / d;
        let l2 = ((b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1])) / d;
        let l0 = 1.0 - l1 - l2;
        (l0.min(l1).min(l2) >= -1e-9).then(|| l0 * a[2] + l1 * b[2] + l2 * c[2])
    })
}

fn no_variation() -> Buildings {
    Buildings { variation: 0.0, ..Buildings::default() }
}

#[test]
fn tagged_heights_are_kept_and_the_roof_takes_its_share() {
    let b = Buildings { roof_shapes: [(RoofShape::Gabled, 1.0)].into_iter().collect(), ..no_variation() };
    let out = run(
        vec![
            footprint(1, rect(0.0, 10.0, 8.0), &[("building", "yes"), ("height", "12")]),
            footprint(2, rect(20.0, 10.0, 8.0), &[("building", "yes"), ("building:levels", "3")]),
            footprint(3, rect(40.0, 10.0, 8.0), &[("building", "yes"), ("height", "15 m"), ("roof:height", "5")]),
            footprint(4, rect(60.0, 10.0, 8.0), &[("building", "house"), ("roof:shape", "flat")]),
        ],
        b,
    );
    let r = &out.roofs;
    // height 12: walls + rise = 12 m; the rise of a 40° gable over 8 m depth = 4 tan 40°.
    let rise = 4.0 * 40f64.to_radians().tan() * MM;
    assert!((top(&r[0]) - rise).abs() < 1e-9, "{} {rise}", top(&r[0]));
    assert!((r[0].walls_mm + top(&r[0]) - 12.0 * MM).abs() < 1e-9);
    assert!((r[1].walls_mm - 9.0 * MM).abs() < 1e-9, "3 levels of 3 m");
    assert!((top(&r[2]) - 5.0 * MM).abs() < 1e-9 && (r[2].walls_mm - 10.0 * MM).abs() < 1e-9);
    assert_eq!(r[3].shape, RoofShape::Flat);
    assert!(r[3].triangles.is_empty());
    assert!((r[3].walls_mm - 6.0 * MM).abs() < 1e-9, "a house's default walls");
    assert_eq!(out.summary.by_source.get("height"), Some(&2));
    assert_eq!(out.summary.by_source.get("levels"), Some(&1));
    assert_eq!(out.summary.by_source.get("type"), Some(&1));
    assert_eq!(out.summary.shape_tagged, 1);
}

#[test]
fn untagged_heights_follow_area_neighbours_and_landuse() {
    let lone = |id, x, w, d| footprint(id, rect(x, w, d), &[("building", "yes")]);
    let mut shed = lone(1, 0.0, 4.0, 5.0);
    shed.source.id = 1;
    let house = lone(2, 1000.0, 10.0, 12.0);
    let block = lone(3, 2000.0, 25.0, 20.0);
    let mut hall = lone(4, 3000.0, 30.0, 20.0);
    hall.landuse = Some("industrial".into());
    let out = run(vec![shed, house, block, hall], no_variation());
    let walls: Vec<f64> = out.roofs.iter().map(|r| r.walls_mm / MM).collect();
    assert_eq!(walls, vec![2.5, 6.0, 9.0, 9.0], "bands by area: 20, 120, 500 and 600 m²");
    assert_eq!(out.roofs[3].shape, RoofShape::Flat, "a building in an industrial landuse is a hall");
    // A dense town: the same house among neighbours covering most of the ground.
    let mut town: Vec<Footprint> = (0..49).map(|i| lone(10 + i, (i % 7) as f64 * 12.0, 10.0, 10.0)).collect();
    for (i, f) in town.iter_mut().enumerate() {
        let dy = (i / 7) as f64 * 12.0 * MM;
        f.outline = Polygon::new(
            LineString::from(f.outline.exterior().coords().map(|c| (c.x, c.y + dy)).collect::<Vec<_>>()),
            vec![],
        );
    }
    let out = run(town, no_variation());
    assert!((out.roofs[24].walls_mm / MM - 9.0).abs() < 1e-9, "the middle of a dense block: 6 + 3 m");
}

#[test]
fn variation_is_per_building_and_deterministic() {
    let town: Vec<Footprint> = (0..200).map(|i| footprint(i, rect(i as f64 * 100.0, 10.0, 12.0), &[])).collect();
    let a = run(town.clone(), Buildings::default());
    let b = run(town.clone(), Buildings::default());
    assert_eq!(a, b, "same input, same roofs");
    let walls: Vec<f64> = a.roofs.iter().map(|r| r.walls_mm / MM).collect();
    let (lo, hi) = walls.iter().fold((f64::MAX, f64::MIN), |(l, h), w| (l.min(*w), h.max(*w)));
    assert!(lo >= 6.0 * 0.85 - 1e-9 && hi <= 6.0 * 1.15 + 1e-9, "within ± 15 %: {lo} {hi}");
    assert!(hi - lo > 1.2, "a town does not print as one height: {lo}..{hi}");
    let other = run(town, Buildings { seed: 7, ..Buildings::default() });
    assert_ne!(a.roofs, other.roofs, "another seed, other heights");
    // The shape distribution: about 90 % gabled, 5 % hipped, 5 % flat.
    let many: Vec<Footprint> = (0..2000).map(|i| footprint(i, rect(i as f64 * 100.0, 10.0, 12.0), &[])).collect();
    let s = run(many, Buildings::default()).summary;
    let share = |k: &str| *s.by_shape.get(k).unwrap_or(&0) as f64 / 2000.0;
    assert!((share("gabled") - 0.9).abs() < 0.03 && (share("hipped") - 0.05).abs() < 0.02, "{:?}", s.by_shape);
    assert!((share("flat") - 0.05).abs() < 0.02, "{:?}", s.by_shape);
}

fn one_shape(shape: RoofShape, outline: Polygon<f64>) -> Roof {
    let b = Buildings { roof_shapes: [(shape, 1.0)].into_iter().collect(), ..no_variation() };
    let out = run(vec![footprint(1, outline, &[])], b);
    assert_eq!(out.summary.skeleton_failures, 0, "{:?}", out.summary);
    out.roofs.into_iter().next().unwrap()
}

#[test]
fn a_gable_rises_to_its_ridge_at_the_end_walls_and_a_hip_does_not() {
    let (w, d) = (12.0 * MM, 8.0 * MM);
    let ridge = 4.0 * 40f64.to_radians().tan() * MM;
    let g = one_shape(RoofShape::Gabled, rect(0.0, 12.0, 8.0));
    assert_eq!(g.shape, RoofShape::Gabled);
    for p in [[0.0, d / 2.0], [w, d / 2.0], [w / 2.0, d / 2.0]] {
        assert!((z_at(&g, p).unwrap() - ridge).abs() < 1e-9, "the gable's ridge at {p:?}");
    }
    for p in [[0.0, 0.0], [w, d], [w / 2.0, 0.0]] {
        assert!(z_at(&g, p).unwrap().abs() < 1e-9, "eaves at {p:?}");
    }
    let h = one_shape(RoofShape::Hipped, rect(0.0, 12.0, 8.0));
    let hip_rise = 4.0 * 35f64.to_radians().tan() * MM;
    assert!(z_at(&h, [0.0, d / 2.0]).unwrap().abs() < 1e-9, "a hip's end wall is eaves");
    assert!((z_at(&h, [w / 2.0, d / 2.0]).unwrap() - hip_rise).abs() < 1e-9);
}

#[test]
fn roofs_cover_their_footprints_and_never_exceed_them() {
    let l = poly(&[[0.0, 0.0], [10.0, 0.0], [10.0, 4.0], [4.0, 4.0], [4.0, 10.0], [0.0, 10.0]]);
    let t = poly(&[[4.0, 0.0], [8.0, 0.0], [8.0, 6.0], [12.0, 6.0], [12.0, 10.0], [0.0, 10.0], [0.0, 6.0], [4.0, 6.0]]);
    let square = poly(&[[0.0, 0.0], [6.0, 0.0], [6.0, 6.0], [0.0, 6.0]]);
    let skew = poly(&[[0.0, 0.0], [9.0, 1.0], [8.0, 6.0], [1.0, 5.0]]);
    use geo::Area;
    for shape in [RoofShape::Gabled, RoofShape::Hipped, RoofShape::Skillion, RoofShape::Pyramidal] {
        for outline in [&l, &t, &square, &skew] {
            let r = one_shape(shape, outline.clone());
            let ring: Vec<[f64; 2]> = outline.exterior().coords().map(|c| [c.x, c.y]).collect();
            let area: f64 = r
                .triangles
                .iter()
                .map(|[a, b, c]| ((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1])).abs() / 2.0)
                .sum();
            assert!((area - outline.unsigned_area()).abs() < 1e-6, "{shape:?}: {area} of {}", outline.unsigned_area());
            for p in r.triangles.iter().flatten() {
                let inside = landscaper_geom::point_in_ring([p[0], p[1]], &ring)
                    || landscaper_geom::point_ring_distance([p[0], p[1]], &ring) < 1e-9;
                assert!(inside && p[2] >= 0.0, "{shape:?}: a roof point {p:?} outside the footprint");
            }
            assert!(top(&r) > 0.0, "{shape:?} rises");
        }
    }
}

#[test]
fn a_roof_that_would_print_under_two_layers_is_flat() {
    // 1:2000, a 1.5 m wide shed: a 40° gable rises 0.63 m = 0.31 mm < 0.4 mm.
    let r = one_shape(RoofShape::Gabled, rect(0.0, 3.0, 1.5));
    assert_eq!(r.shape, RoofShape::Flat);
    let out = run(
        vec![footprint(1, rect(0.0, 3.0, 1.5), &[])],
        Buildings { roof_shapes: [(RoofShape::Gabled, 1.0)].into_iter().collect(), ..no_variation() },
    );
    assert_eq!(out.summary.flat_too_low, 1);
}

#[test]
fn a_tagged_height_is_kept_when_the_roof_ends_flat_and_compass_directions_read() {
    let tags = [("building", "yes"), ("height", "10"), ("roof:height", "3"), ("roof:shape", "flat")];
    let out = run(vec![footprint(1, rect(0.0, 10.0, 8.0), &tags)], no_variation());
    assert!((out.roofs[0].walls_mm - 10.0 * MM).abs() < 1e-9, "{}", out.roofs[0].walls_mm / MM);
    let skillion = |dir: &str| {
        let tags = [("building", "yes"), ("roof:shape", "skillion"), ("roof:direction", dir)];
        run(vec![footprint(1, rect(0.0, 10.0, 8.0), &tags)], no_variation()).roofs.remove(0)
    };
    let (north, zero, south) = (skillion("N"), skillion("0"), skillion("s"));
    assert_eq!(north.triangles, zero.triangles, "N is 0°");
    // Facing north, the roof is low on the north wall (y = 8 m) and high on the south.
    assert!(z_at(&north, [2.5, 0.0]).unwrap() > 0.5 && z_at(&north, [2.5, 4.0]).unwrap() < 1e-9);
    assert!(z_at(&south, [2.5, 0.0]).unwrap() < 1e-9, "facing south, low on the south wall");
}
