//! The simulation on squares of forest: crowns and densities against the
//! species, the printed minimum at small scales, the interaction rule,
//! determinism.

use geo_types::{polygon, MultiPolygon};
use landscaper_model::vegetation::{ClearLine, Forest, ForestInput, Vegetation};
use landscaper_model::{NoProgress, SourceRef};
use landscaper_vegetation::{simulate, Trees, VegParams};

/// A square forest `side_m` wide at 1:`scale`, with `lines` to keep clear of.
fn square(side_m: f64, scale: f64, lines: Vec<ClearLine>) -> ForestInput {
    let mm = 1000.0 / scale;
    let s = side_m * mm;
    let area = MultiPolygon(vec![polygon![(x: 0.0, y: 0.0), (x: s, y: 0.0), (x: s, y: s), (x: 0.0, y: s)]]);
    let source = SourceRef { kind: "way".into(), id: 42 };
    let forests = vec![Forest { class: "forest".into(), source, area, leaf_type: None }];
    ForestInput { mm_per_m: mm, forests, clear_lines: lines, clear_areas: MultiPolygon(vec![]) }
}

fn run(input: &ForestInput, p: &VegParams) -> Trees {
    simulate(input, p, &NoProgress).expect("simulates")
}

fn params() -> VegParams {
    VegParams::from_config(&Vegetation::default())
}

/// No two crowns closer than α (r_i + r_j).
fn assert_spaced(t: &Trees, alpha: f64) {
    for (i, a) in t.trees.iter().enumerate() {
        for b in &t.trees[i + 1..] {
            let d = ((a.p[0] - b.p[0]).powi(2) + (a.p[1] - b.p[1]).powi(2)).sqrt();
            assert!(d >= alpha * (a.r + b.r) - 1e-9, "crowns {a:?} and {b:?} are {d} mm apart");
        }
    }
}

#[test]
fn a_hectare_at_1_2000_has_the_species_crowns_and_density() {
    let t = run(&square(100.0, 2000.0, vec![]), &params());
    let f = &t.summary.per_forest[0];
    eprintln!("{f:?}");
    let pine = &Vegetation::default().species["needleleaved"];
    assert!((f.mean_crown_m / pine.crown_mean_m - 1.0).abs() <= 0.15, "mean crown {} m", f.mean_crown_m);
    assert!((f.density_per_ha / pine.density_per_ha - 1.0).abs() <= 0.2, "density {} /ha", f.density_per_ha);
    assert_spaced(&t, 1.0);
}

#[test]
fn every_default_species_has_its_crowns_and_density() {
    for leaf in ["needleleaved", "broadleaved", "mixed"] {
        let mut input = square(200.0, 2000.0, vec![]);
        input.forests[0].leaf_type = Some(leaf.into());
        let t = run(&input, &params());
        let f = &t.summary.per_forest[0];
        let sp = &Vegetation::default().species[leaf];
        eprintln!("{leaf}: {f:?}");
        assert_eq!(f.species, sp.name);
        assert!((f.mean_crown_m / sp.crown_mean_m - 1.0).abs() <= 0.15, "{leaf}: mean crown {} m", f.mean_crown_m);
        assert!((f.density_per_ha / sp.density_per_ha - 1.0).abs() <= 0.2, "{leaf}: density {} /ha", f.density_per_ha);
    }
}

#[test]
fn at_1_10000_symbolic_trees_keep_the_printed_minimum_crown() {
    let p = params();
    let t = run(&square(400.0, 10000.0, vec![]), &p);
    let f = &t.summary.per_forest[0];
    eprintln!("{f:?}");
    assert!(f.symbolic > 3.0, "scaled up {}", f.symbolic);
    assert!(t.trees.len() > 100, "{} trees", t.trees.len());
    assert!(t.trees.iter().all(|t| 2.0 * t.r >= p.min_crown_mm - 1e-9), "a crown under {} mm", p.min_crown_mm);
    assert!(
        (f.density_per_ha / f.target_per_ha - 1.0).abs() <= 0.2,
        "density {} /ha of {}",
        f.density_per_ha,
        f.target_per_ha
    );
    assert_spaced(&t, 1.0);
}

#[test]
fn a_wider_interaction_spaces_the_crowns_further() {
    let mut p = params();
    p.interaction = 1.3;
    let t = run(&square(100.0, 2000.0, vec![]), &p);
    assert!(t.trees.len() > 100);
    assert_spaced(&t, 1.3);
}

#[test]
fn the_same_seed_gives_the_same_trees_and_another_seed_others() {
    let input = square(100.0, 2000.0, vec![]);
    let (a, b) = (run(&input, &params()), run(&input, &params()));
    assert_eq!(a, b);
    let mut p = params();
    p.seed = 1;
    assert_ne!(run(&input, &p).trees, a.trees);
}

#[test]
fn crowns_keep_clear_of_a_road_through_the_forest() {
    let mm = 0.5;
    let road = ClearLine { points: vec![[0.0, 50.0 * mm], [100.0 * mm, 50.0 * mm]], half_width_mm: 3.0 * mm };
    let t = run(&square(100.0, 2000.0, vec![road]), &params());
    assert!(t.trees.len() > 100);
    for tr in &t.trees {
        assert!((tr.p[1] - 25.0).abs() >= tr.r + 1.5 - 1e-9, "{tr:?} is on the road");
    }
    // Every crown inside the square.
    assert!(t.trees.iter().all(|t| t.p[0] - t.r >= -1e-9 && t.p[0] + t.r <= 50.0 + 1e-9));
}
