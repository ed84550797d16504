//! A layer piece whose footprint falls into several bodies where segment
//! did not foresee it (here: a segment piece of two separate squares, as a
//! neck the offset closes or a pinch leaves) is made into one piece per
//! body: the largest keeps the code, the others are `CODE-2`, … .

mod common;

use common::world::{params, world};
use geo::Area;
use geo_types::MultiPolygon;
use landscaper_design::{check, design};
use landscaper_model::NoProgress;
use landscaper_triangulate::synthetic::rect;

#[test]
fn a_piece_of_two_bodies_becomes_two_pieces_with_codes() {
    let (t, tri, mut seg) = world();
    let water = seg.layers.iter().position(|l| l.name == "water").unwrap();
    let k = seg.segmented.pieces.iter().position(|p| p.layer == water).unwrap();
    let code = seg.segmented.pieces[k].code.clone();
    // Inside the lake (20..45 mm square): 8 × 20 and 12 × 20 mm, 1 mm apart.
    let two = MultiPolygon(vec![rect(22.0, 22.0, 30.0, 42.0), rect(31.0, 22.0, 43.0, 42.0)]);
    seg.segmented.pieces[k].area_mm2 = two.unsigned_area();
    seg.segmented.pieces[k].area = two;
    let d = design(&t, &tri, &seg, &params(0.4), &NoProgress).unwrap();
    let mine: Vec<_> = d.pieces.iter().filter(|p| p.code == code || p.code.starts_with(&format!("{code}-"))).collect();
    let codes: Vec<&str> = mine.iter().map(|p| p.code.as_str()).collect();
    assert_eq!(codes, [code.clone(), format!("{code}-2")], "{codes:?}");
    for p in &mine {
        let r = check(&p.solid);
        r.is_printable([1000.0; 3]).unwrap_or_else(|e| panic!("{}: {e}", p.code));
        assert_eq!(p.footprint.0.len(), 1, "{}: one body", p.code);
    }
    // The larger (12 × 20 less 0.2 mm a side) keeps the code.
    let a = |i: usize| mine[i].footprint.unsigned_area();
    assert!((a(0) - 11.6 * 19.6).abs() < 0.1 && (a(1) - 7.6 * 19.6).abs() < 0.1, "{} {}", a(0), a(1));
    assert!(d.summary.not_manifold.is_empty(), "{:?}", d.summary.not_manifold);
}
