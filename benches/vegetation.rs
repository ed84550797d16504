//! The trees' cost on the real data: `cargo bench --bench vegetation`.
//!
//! For each example config (and a small area of each at 1:2000), times the
//! forests node (reading the OSM file for the forests) and the vegetation
//! node (the simulation), the median of a few runs, and the design stage
//! with and without the trees: the difference is the forest part of design.
//! Set `LANDSCAPER_BENCH_RUNS` to change the count (default 3).

#[path = "common/mod.rs"]
mod common;
use common::{configs, timed};

use std::path::Path;

use landscaper::pipeline::{crowns, design_params, Pipeline};
use landscaper_model::NoProgress;
use landscaper_vegetation::{simulate, VegParams};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let runs: usize = std::env::var("LANDSCAPER_BENCH_RUNS").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    println!(
        "{:<18} {:>7} {:>9} {:>10} {:>11} {:>12} {:>10}",
        "config", "trees", "forests s", "simulate s", "design s", "no trees s", "forest s"
    );
    for (name, cfg) in
        configs(root, &[("andorra", [1.575, 42.505, 1.580, 42.509]), ("bayreuth", [11.578, 49.966, 11.583, 49.970])])
    {
        let fp = landscaper_ingest::ForestParams::from_config(&cfg);
        let (t_forests, input) = timed(runs, || landscaper_ingest::forests(&fp, &NoProgress).expect("forests"));
        let vp = VegParams::from_config(&cfg.vegetation);
        let (t_sim, trees) = timed(runs, || simulate(&input, &vp, &NoProgress).expect("simulates"));
        let mut p = Pipeline::new(&cfg);
        let run = p.dag.run(None, &[p.ingest, p.triangulate, p.segment], true).expect("stages");
        let (t, tri, seg) = (
            &run.output::<landscaper_ingest::Ingested>(p.ingest).unwrap().terrain,
            run.output(p.triangulate).unwrap(),
            run.output(p.segment).unwrap(),
        );
        let crowns = crowns(&trees);
        let dp = design_params(&cfg);
        let (t_design, d) = timed(runs, || {
            landscaper_design::design_with_trees(t, tri, seg, &crowns, &dp, &NoProgress).expect("design")
        });
        let (t_plain, _) = timed(runs, || landscaper_design::design(t, tri, seg, &dp, &NoProgress).expect("design"));
        println!(
            "{name:<18} {:>7} {t_forests:>9.3} {t_sim:>10.3} {t_design:>11.2} {t_plain:>12.2} {:>10.2}",
            d.summary.trees,
            t_design - t_plain
        );
    }
}
