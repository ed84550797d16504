//! The paper's properties of the segmentation (section 5) and the stage's
//! contract: tiling, fit, determinism.

use geo_types::{coord, LineString, MultiPolygon, Polygon};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::single::SingleFloatOverlay;
use landscaper_model::config::Bed;
use landscaper_model::NoProgress;
use landscaper_segment::*;

fn ring(pts: &[[f64; 2]]) -> LineString<f64> {
    let mut c: Vec<_> = pts.iter().map(|p| coord! { x: p[0], y: p[1] }).collect();
    c.push(c[0]);
    LineString(c)
}

fn rect(x: f64, y: f64, w: f64, h: f64) -> Vec<[f64; 2]> {
    vec![[x, y], [x + w, y], [x + w, y + h], [x, y + h]]
}

fn poly(outer: &[[f64; 2]], holes: &[Vec<[f64; 2]>]) -> Polygon<f64> {
    let hs = holes
        .iter()
        .map(|h| {
            let mut h = h.clone();
            h.reverse();
            ring(&h)
        })
        .collect();
    Polygon::new(ring(outer), hs)
}

fn layer(name: &str, code: &str, polys: Vec<Polygon<f64>>) -> Layer {
    Layer { name: name.into(), code: code.into(), area: MultiPolygon(polys) }
}

/// The paper's printer: 200 × 250 mm, 5 mm margin → cell 190 mm.
fn params() -> SegParams {
    SegParams::default()
}

fn l_shape() -> Polygon<f64> {
    poly(&[[0.0, 0.0], [500.0, 0.0], [500.0, 180.0], [200.0, 180.0], [200.0, 450.0], [0.0, 450.0]], &[])
}

fn with_holes() -> Polygon<f64> {
    poly(
        &rect(3.0, 7.0, 520.0, 410.0),
        &[
            rect(50.0, 50.0, 30.0, 40.0),
            rect(180.0, 170.0, 40.0, 40.0),
            rect(370.0, 100.0, 60.0, 200.0),
            rect(100.0, 300.0, 10.0, 10.0),
        ],
    )
}

fn many_small() -> Vec<Polygon<f64>> {
    let mut v = Vec::new();
    for i in 0..20 {
        for j in 0..20 {
            let (x, y) = (i as f64 * 30.0 + 1.0, j as f64 * 30.0 + 2.0);
            v.push(poly(&rect(x, y, 4.0 + (i % 3) as f64, 5.0 + (j % 4) as f64), &[]));
        }
    }
    v
}

fn rings_of(mp: &MultiPolygon<f64>) -> Vec<Vec<Vec<[f64; 2]>>> {
    mp.0.iter()
        .map(|p| {
            std::iter::once(p.exterior())
                .chain(p.interiors())
                .map(|r| r.0[..r.0.len() - 1].iter().map(|c| [c.x, c.y]).collect())
                .collect()
        })
        .collect()
}

fn shapes_area(s: &[Vec<Vec<[f64; 2]>>]) -> f64 {
    let mut a = 0.0;
    for shape in s {
        for r in shape {
            let n = r.len();
            for k in 0..n {
                let (p, q) = (r[k], r[(k + 1) % n]);
                a += 0.5 * (p[0] * q[1] - q[0] * p[1]);
            }
        }
    }
    a
}

/// Union of the layer's pieces = the layer, no overlap, up to 1e-6 mm².
fn assert_tiles(l: &Layer, s: &Segmented, li: usize) {
    let pieces: Vec<&Piece> = s.pieces.iter().filter(|p| p.layer == li).collect();
    let layer = rings_of(&l.area);
    let sum: f64 = pieces.iter().map(|p| p.area_mm2).sum();
    let la = shapes_area(&layer);
    assert!((sum - la).abs() < 1e-6, "Σ pieces {sum} vs layer {la}");
    let all: Vec<_> = pieces.iter().flat_map(|p| rings_of(&p.area)).collect();
    let none: Vec<Vec<Vec<[f64; 2]>>> = Vec::new();
    let uni = all.overlay_as::<i64>(&none, OverlayRule::Union, FillRule::NonZero);
    let xor = uni.overlay_as::<i64>(&layer, OverlayRule::Xor, FillRule::NonZero);
    assert!(shapes_area(&xor).abs() < 1e-6, "xor area {}", shapes_area(&xor));
    assert!((shapes_area(&uni) - la).abs() < 1e-6);
}

/// Every piece placed by its `fits` lies inside the bed less margin.
fn assert_fits(s: &Segmented, p: &SegParams) {
    for pc in &s.pieces {
        let (c, sn) = (pc.fits.rotation.cos(), pc.fits.rotation.sin());
        for poly in &pc.area.0 {
            for q in &poly.exterior().0 {
                let x = c * q.x - sn * q.y + pc.fits.offset[0];
                let y = sn * q.x + c * q.y + pc.fits.offset[1];
                let m = p.margin_mm - 1e-5;
                match p.bed {
                    Bed::Rectangle([w, d]) => {
                        assert!(x >= m && x <= w - m && y >= m && y <= d - m, "{} at {x},{y}", pc.code)
                    }
                    Bed::Circle(dia) => {
                        let r = ((x - dia / 2.0).powi(2) + (y - dia / 2.0).powi(2)).sqrt();
                        assert!(r <= dia / 2.0 - m, "{} at r = {r}", pc.code);
                    }
                }
            }
        }
    }
}

fn assert_codes_unique(s: &Segmented) {
    let mut c: Vec<&str> = s.pieces.iter().map(|p| p.code.as_str()).collect();
    c.sort();
    let n = c.len();
    c.dedup();
    assert_eq!(c.len(), n, "duplicate codes");
}

fn check_all(layers: &[Layer], p: &SegParams) -> Segmented {
    let s = segment(layers, p, &NoProgress).unwrap();
    for (li, l) in layers.iter().enumerate() {
        assert_tiles(l, &s, li);
    }
    assert_fits(&s, p);
    assert_codes_unique(&s);
    s
}

#[test]
fn fast_cost_equals_exact_cut_cost() {
    let shapes = [
        MultiPolygon(vec![l_shape()]),
        MultiPolygon(vec![with_holes()]),
        MultiPolygon(many_small()),
        MultiPolygon(vec![poly(&rect(0.0, 0.0, 380.0, 190.0), &[])]),
    ];
    for mp in &shapes {
        for r in landscaper_segment::rotations(4) {
            for t in [[0.0, 0.0], [0.3, 0.7], [0.5, 0.5], [0.9, 0.1]] {
                let fast = configuration_cost(mp, 190.0, r, t);
                let exact = cut_cost(mp, 190.0, r, t);
                assert!(
                    (fast - exact).abs() <= 1e-6 * exact.max(1.0),
                    "shape {} r {r} t {t:?}: fast {fast} exact {exact}",
                    mp.0.len()
                );
            }
        }
    }
}

#[test]
fn equal_pieces_reach_the_lower_bound() {
    // Figure 8a/b: 1.8 × 0.9 cells; a cut at its middle (t = 0.9) gives two
    // equal pieces: cost = ⌈A⌉²/A.
    let l = layer("water", "W", vec![poly(&rect(10.0, 20.0, 1.8 * 190.0, 0.9 * 190.0), &[])]);
    let s = check_all(std::slice::from_ref(&l), &params());
    let sum = &s.layers[0];
    assert!(!sum.whole);
    assert!((sum.cost - sum.lower_bound).abs() < 1e-9, "{sum:?}");
    assert!((sum.cost_ratio - 1.0).abs() < 1e-9);
    assert_eq!(sum.pieces_before_merge, 2);
    // The plain grid (cut at 1 cell) is worse.
    assert!(sum.plain_cost > sum.cost);
}

#[test]
fn two_cell_rectangle_costs_two() {
    let mp = MultiPolygon(vec![poly(&rect(0.0, 0.0, 380.0, 190.0), &[])]);
    assert!((configuration_cost(&mp, 190.0, 0.0, [0.0, 0.0]) - 2.0).abs() < 1e-9);
}

#[test]
fn never_worse_than_the_plain_grid() {
    let layers = vec![
        layer("l", "L", vec![l_shape()]),
        layer("holes", "H", vec![with_holes()]),
        layer("small", "S", many_small()),
    ];
    for grid in [GridMode::Layer, GridMode::Feature] {
        let s = segment(&layers, &SegParams { grid, ..params() }, &NoProgress).unwrap();
        for (l, mp) in s.layers.iter().zip(&layers) {
            assert!(l.cost <= l.plain_cost, "{l:?}");
            if grid == GridMode::Layer {
                let plain = configuration_cost(&mp.area, s.cell_mm, 0.0, [0.0, 0.0]);
                assert!((plain - l.plain_cost).abs() < 1e-9 * plain);
                assert_eq!(l.configurations, 1800, "18 rotations × 10 × 10 translations");
            }
        }
    }
}

#[test]
fn l_shape_tiles_and_fits() {
    let s = check_all(&[layer("forest", "F", vec![l_shape()])], &params());
    assert!(s.pieces.len() >= 3, "{:?}", s.layers[0]);
    assert!(s.pieces.iter().all(|p| p.area_mm2 >= 25.0));
}

#[test]
fn layer_with_holes_tiles_and_fits() {
    let s = check_all(&[layer("base", "B", vec![with_holes()])], &params());
    assert!(s.layers[0].lower_bound > 0.0);
    assert!(s.layers[0].cost >= s.layers[0].lower_bound - 1e-9);
}

#[test]
fn circle_bed() {
    let p = SegParams { bed: Bed::Circle(220.0), ..params() };
    let s = check_all(&[layer("l", "L", vec![l_shape()]), layer("h", "H", vec![with_holes()])], &p);
    assert!((s.cell_mm - 210.0 / 2f64.sqrt()).abs() < 1e-12);
}

#[test]
fn every_small_feature_is_a_piece_of_its_own() {
    let l = layer("buildings", "U", many_small());
    for grid in [GridMode::Feature, GridMode::Layer] {
        let s = check_all(std::slice::from_ref(&l), &SegParams { grid, ..params() });
        // 400 features of 20–48 mm²: 400 pieces, each one body.
        assert_eq!(s.pieces.len(), 400);
        assert!(s.pieces.iter().all(|p| p.area.0.len() == 1));
        if grid == GridMode::Feature {
            // Numbered in reading order: the top row first, left to right.
            assert_eq!(s.layers[0].features, 400);
            assert!(s.layers[0].whole && s.layers[0].grids.is_empty());
            let first = &s.pieces[0];
            assert_eq!(first.code, "U1");
            assert!((first.area.0[0].exterior().0[0].x - 1.0).abs() < 1e-9, "{:?}", first.area);
            assert!(first.area.0[0].exterior().0.iter().all(|c| c.y > 570.0));
            assert_eq!(s.pieces[399].code, "U400");
        }
    }
}

#[test]
fn pieces_are_one_body_where_a_cell_holds_several_parts() {
    // A U of two 40 mm arms 300 mm tall joined at the bottom: cut by a grid,
    // the cells across the arms hold two parts each.
    let u = poly(
        &[
            [0.0, 0.0],
            [400.0, 0.0],
            [400.0, 300.0],
            [360.0, 300.0],
            [360.0, 40.0],
            [40.0, 40.0],
            [40.0, 300.0],
            [0.0, 300.0],
        ],
        &[],
    );
    for grid in [GridMode::Feature, GridMode::Layer] {
        let s = check_all(&[layer("w", "W", vec![u.clone()])], &SegParams { grid, ..params() });
        assert!(s.pieces.len() >= 3, "{:?}", s.layers[0]);
        assert!(
            s.pieces.iter().all(|p| p.area.0.len() == 1),
            "{:?}",
            s.pieces.iter().map(|p| &p.code).collect::<Vec<_>>()
        );
    }
}

#[test]
fn small_features_are_dropped_and_counted() {
    let mut v = vec![poly(&rect(0.0, 0.0, 50.0, 50.0), &[])];
    v.push(poly(&rect(100.0, 100.0, 0.5, 0.5), &[]));
    let s = segment(&[layer("w", "W", v)], &params(), &NoProgress).unwrap();
    assert_eq!(s.layers[0].dropped_components, 1);
    assert_eq!(s.pieces.len(), 1);
    assert!((s.pieces[0].area_mm2 - 2500.0).abs() < 1e-9);
}

#[test]
fn a_layer_that_fits_stays_whole() {
    // 230 × 150 fits 190 × 240 rotated by 90°.
    let l = layer("w", "W", vec![poly(&rect(0.0, 0.0, 230.0, 150.0), &[]), poly(&rect(0.0, 160.0, 20.0, 20.0), &[])]);
    let s = check_all(std::slice::from_ref(&l), &params());
    assert!(s.layers[0].whole);
    assert_eq!(s.layers[0].features, 2);
    // Features in reading order: the small square above comes first.
    let codes: Vec<(&str, f64)> = s.pieces.iter().map(|p| (p.code.as_str(), p.area_mm2)).collect();
    assert_eq!(codes, vec![("W1", 400.0), ("W2", 230.0 * 150.0)]);
    let s = check_all(std::slice::from_ref(&l), &SegParams { grid: GridMode::Layer, ..params() });
    assert_eq!(s.pieces[0].code, "W-C1R1");
    assert_eq!(s.pieces[1].code, "W-C1R1b");
    let one = layer("w", "W", vec![poly(&rect(0.0, 0.0, 230.0, 150.0), &[])]);
    assert_eq!(check_all(&[one], &params()).pieces[0].code, "W");
}

#[test]
fn features_get_their_own_grids_and_numbers_in_the_codes() {
    // Two lakes far apart, each 1.8 × 0.9 cells, one turned by 60°: each on
    // its own grid reaches the lower bound; one grid for both cannot.
    let (sn, c) = 60f64.to_radians().sin_cos();
    let turned: Vec<[f64; 2]> = rect(0.0, 0.0, 1.8 * 190.0, 0.9 * 190.0)
        .iter()
        .map(|p| [c * p[0] - sn * p[1] + 800.0, sn * p[0] + c * p[1]])
        .collect();
    let l = layer("w", "W", vec![poly(&rect(0.0, 0.0, 1.8 * 190.0, 0.9 * 190.0), &[]), poly(&turned, &[])]);
    let feat = check_all(std::slice::from_ref(&l), &SegParams { compare: true, ..params() });
    let sum = &feat.layers[0];
    assert_eq!((sum.features, sum.grids.len()), (2, 2));
    assert!((sum.cost_ratio - 1.0).abs() < 1e-6, "{sum:?}");
    let other = sum.other.as_ref().expect("compared");
    assert_eq!(other.grid, GridMode::Layer);
    assert!(other.cost > sum.cost + 0.1, "{other:?} vs {}", sum.cost);
    let lay = check_all(std::slice::from_ref(&l), &SegParams { grid: GridMode::Layer, ..params() });
    assert!((lay.layers[0].cost - other.cost).abs() < 1e-9);
    assert_eq!(lay.layers[0].pieces, other.pieces);
    // Codes name the feature: the turned lake reaches higher, so it is feature 1.
    let mut codes: Vec<&str> = feat.pieces.iter().map(|p| p.code.as_str()).collect();
    codes.sort();
    assert!(codes.iter().all(|c| c.starts_with("W1-C") || c.starts_with("W2-C")), "{codes:?}");
    assert_eq!(codes.len(), 4);
}

#[test]
fn slivers_are_merged_into_neighbours() {
    // 2.05 × 1 cells: whatever the cut, small strips merge with a neighbour.
    let l = layer("r", "R", vec![poly(&rect(0.0, 0.0, 2.05 * 190.0, 190.0), &[])]);
    let s = check_all(std::slice::from_ref(&l), &params());
    assert!(s.layers[0].smallest_piece_mm2 >= 25.0);
    assert!(s.pieces.len() <= 3);
}

#[test]
fn deterministic_and_serialisable() {
    let layers = vec![layer("l", "L", vec![l_shape()]), layer("s", "S", many_small())];
    let a = segment(&layers, &params(), &NoProgress).unwrap();
    let b = segment(&layers, &params(), &NoProgress).unwrap();
    let cfg = bincode::config::standard();
    let ea = bincode::serde::encode_to_vec(&a, cfg).unwrap();
    let eb = bincode::serde::encode_to_vec(&b, cfg).unwrap();
    assert_eq!(ea, eb);
    let (back, _): (Segmented, usize) = bincode::serde::decode_from_slice(&ea, cfg).unwrap();
    assert_eq!(bincode::serde::encode_to_vec(&back, cfg).unwrap(), ea);
    let svg = svg(&layers, &a);
    assert!(svg.starts_with("<svg") && svg.contains(&a.pieces[0].code));
    assert_eq!(pieces_as_polygons(&layers, &a).len(), a.pieces.len());
}

#[test]
fn bad_parameters_are_errors() {
    let p = SegParams { bed: Bed::Rectangle([8.0, 250.0]), ..params() };
    assert!(segment(&[], &p, &NoProgress).is_err());
    let p = SegParams { rotations: 0, ..params() };
    assert!(segment(&[], &p, &NoProgress).is_err());
}

#[test]
fn rotated_shape_is_found_by_the_rotated_grid() {
    // Figure 8 again, rotated by 30° and by 60° (both searched rotations
    // with d = 18; 60° lies outside the paper's [0, π/4]).
    for deg in [30.0f64, 60.0] {
        let a = deg.to_radians();
        let (c, s) = (a.cos(), a.sin());
        let pts: Vec<[f64; 2]> = rect(0.0, 0.0, 1.8 * 190.0, 0.9 * 190.0)
            .iter()
            .map(|p| [c * p[0] - s * p[1] + 40.0, s * p[0] + c * p[1] + 5.0])
            .collect();
        let l = layer("w", "W", vec![poly(&pts, &[])]);
        let out = check_all(std::slice::from_ref(&l), &params());
        let sum = &out.layers[0];
        assert!((sum.grids[0].rotation - a).abs() < 1e-9, "{deg}: {sum:?}");
        assert!((sum.cost_ratio - 1.0).abs() < 1e-6, "{deg}: {sum:?}");
    }
}

#[test]
fn rotations_cover_a_quarter_turn_in_five_degree_steps() {
    let r = rotations(18);
    assert_eq!(r.len(), 18);
    assert_eq!(r[0], 0.0);
    assert!((r[6].to_degrees() - 30.0).abs() < 1e-12 && (r[12].to_degrees() - 60.0).abs() < 1e-12);
    assert!((r[17].to_degrees() - 85.0).abs() < 1e-12);
}

#[test]
fn buffered_road_network() {
    use geo::Buffer;
    let mut s: u64 = 12345;
    let mut rnd = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut lines = Vec::new();
    for k in 0..30 {
        let mut p = if k % 2 == 0 { [0.0, rnd() * 450.0] } else { [rnd() * 450.0, 0.0] };
        let mut dir: f64 = if k % 2 == 0 { 0.0 } else { std::f64::consts::FRAC_PI_2 };
        let mut pts = vec![coord! { x: p[0], y: p[1] }];
        while (0.0..=450.0).contains(&p[0]) && (0.0..=450.0).contains(&p[1]) {
            dir += (rnd() - 0.5) * 0.4;
            p = [p[0] + 15.0 * dir.cos(), p[1] + 15.0 * dir.sin()];
            pts.push(coord! { x: p[0], y: p[1] });
        }
        lines.push(LineString(pts));
    }
    let area = geo_types::MultiLineString(lines).buffer(1.5);
    for r in [0.0, 0.2, 0.7] {
        for t in [[0.0, 0.0], [0.35, 0.8]] {
            let fast = configuration_cost(&area, 190.0, r, t);
            let exact = cut_cost(&area, 190.0, r, t);
            assert!((fast - exact).abs() <= 1e-6 * exact, "r {r} t {t:?}: {fast} vs {exact}");
        }
    }
    let p = SegParams { rotations: 3, translations: 4, ..params() };
    let s = check_all(&[layer("roads", "R", area.0)], &p);
    assert!(s.layers[0].cost <= s.layers[0].plain_cost);
}
