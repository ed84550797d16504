//! Trees on the forest pieces: closed solids with the cones on top, nothing
//! of them on a piece's outline, apexes at their heights, a triangle budget.

mod common;
use common::assert_printable;
use common::world::{params, world};

use std::collections::BTreeMap;

use landscaper_design::{design_with_trees, Crown, DesignParams, Surface, TinSurface, TreeStyle};
use landscaper_model::NoProgress;

/// Crowns of radius `r` over the whole region, in rows `gap` apart at the
/// rims, each row shifted by another fraction of the spacing (so that
/// crowns meet the pieces' outlines at every distance).
fn crowns_over(r: f64, gap: f64) -> Vec<Crown> {
    let d = 2.0 * r + gap;
    let n = (100.0 / d) as usize;
    let mut out = Vec::new();
    for j in 0..n {
        let shift = (j as f64 * 0.618_034).fract() * d;
        for i in 0..n {
            out.push(Crown { p: [i as f64 * d + shift, j as f64 * d + 0.123], r });
        }
    }
    out
}

fn tree_params() -> DesignParams {
    let style = TreeStyle {
        layers: vec!["forest".into()],
        height_ratio: 1.0,
        height_mm: [0.6, 4.0],
        min_crown_mm: 1.2,
        tolerance_mm: 0.1,
    };
    DesignParams { trees: Some(style), ..params(0.4) }
}

#[test]
fn forest_pieces_carry_closed_cones_that_end_inside_their_outline() {
    let (t, tri, seg) = world();
    let p = tree_params();
    let crowns: BTreeMap<String, Vec<Crown>> = [("forest".to_string(), crowns_over(0.8, 0.05))].into();
    let d = design_with_trees(&t, &tri, &seg, &crowns, &p, &NoProgress).unwrap();
    let s = &d.summary;
    assert!(s.trees > 1000, "{} trees printed", s.trees);
    assert!(s.trees_shrunk > 0 && s.trees_left_out > 0, "{s:?}");
    let tin = TinSurface::new(&tri.mesh);
    let style = p.styles.iter().find(|s| s.name == "forest").unwrap();
    let top = |x: f64, y: f64| tin.height(x, y) + style.thickness_mm - style.indent_mm;
    let forest: Vec<_> = d.pieces.iter().filter(|q| q.layer == "forest").collect();
    assert!(forest.len() >= 2, "the forest is cut into pieces");
    let mut area = 0.0;
    let mut triangles = 0;
    for q in &forest {
        assert_printable(&q.solid);
        use geo::Area;
        area += q.footprint.unsigned_area();
        triangles += q.solid.triangles.len();
        let outline: Vec<landscaper_geom::Seg> = q
            .footprint
            .0
            .iter()
            .flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
            .flat_map(|r| r.lines().map(|l| [[l.start.x, l.start.y], [l.end.x, l.end.y]]))
            .collect();
        let mut highest = 0.0f64;
        for v in &q.solid.vertices {
            let rise = v[2] - top(v[0], v[1]);
            highest = highest.max(rise);
            let on_outline = outline.iter().any(|s| landscaper_geom::point_segment_distance([v[0], v[1]], s) < 1e-3);
            assert!(!on_outline || rise < 1e-3, "{}: a tree reaches the outline at {v:?} ({rise} mm up)", q.code);
        }
        // The apex of a 1.6 mm crown stands 1.6 mm up (height = diameter).
        assert!((highest - 1.6).abs() < 1e-3, "{}: the highest apex is {highest} mm up", q.code);
    }
    let per_dm2 = triangles as f64 / area * 10_000.0;
    assert!(per_dm2 < 400_000.0, "{per_dm2:.0} triangles per 100 × 100 mm");
    assert_eq!(s.tree_piece_triangles, triangles);
}

#[test]
fn without_crowns_the_forest_prints_as_before() {
    let (t, tri, seg) = world();
    let plain = landscaper_design::design(&t, &tri, &seg, &params(0.4), &NoProgress).unwrap();
    let none = design_with_trees(&t, &tri, &seg, &BTreeMap::new(), &tree_params(), &NoProgress).unwrap();
    assert_eq!(plain.pieces, none.pieces);
    assert_eq!(none.summary.trees, 0);
}
