//! The buildings' cost on the real data: `cargo bench --bench roofs`.
//!
//! For each example config (and a small area of each at 1:2000), times the
//! buildings node (reading the OSM file for the footprints), the roofs node
//! (heights and straight skeletons), the median of a few runs, and the
//! design stage with and without the roofs: the difference is the building
//! part of design. Set `LANDSCAPER_BENCH_RUNS` to change the count
//! (default 3).

#[path = "common/mod.rs"]
mod common;
use common::{configs, timed};

use std::collections::BTreeMap;
use std::path::Path;

use landscaper::pipeline::{design_params, Pipeline};
use landscaper_design::Extras;
use landscaper_model::NoProgress;
use landscaper_roofs::{roofs, RoofParams};

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let runs: usize = std::env::var("LANDSCAPER_BENCH_RUNS").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    println!(
        "{:<18} {:>9} {:>11} {:>8} {:>9} {:>10} {:>11} {:>10} {:>13}",
        "config",
        "buildings",
        "buildings s",
        "roofs s",
        "design s",
        "no roofs s",
        "building s",
        "roof tris",
        "piece tris"
    );
    for (name, cfg) in
        configs(root, &[("andorra", [1.530, 42.505, 1.536, 42.509]), ("bayreuth", [11.590, 50.005, 11.596, 50.009])])
    {
        let bp = landscaper_ingest::BuildingParams::from_config(&cfg);
        let (t_read, input) = timed(runs, || landscaper_ingest::buildings(&bp, &NoProgress).expect("buildings"));
        let rp = RoofParams::from_config(&cfg);
        let (t_roofs, made) = timed(runs, || roofs(&input, &rp, &NoProgress));
        let mut p = Pipeline::new(&cfg);
        let run = p.dag.run(None, &[p.ingest, p.triangulate, p.segment], true).expect("stages");
        let (t, tri, seg) = (
            &run.output::<landscaper_ingest::Ingested>(p.ingest).unwrap().terrain,
            run.output(p.triangulate).unwrap(),
            run.output(p.segment).unwrap(),
        );
        let dp = design_params(&cfg);
        let none = BTreeMap::new();
        let with = Extras { crowns: &none, roofs: &made.roofs };
        let (t_design, d) =
            timed(runs, || landscaper_design::design_with(t, tri, seg, &with, &dp, &NoProgress).expect("design"));
        let (t_plain, _) = timed(runs, || landscaper_design::design(t, tri, seg, &dp, &NoProgress).expect("design"));
        println!(
            "{name:<18} {:>9} {t_read:>11.3} {t_roofs:>8.3} {t_design:>9.2} {t_plain:>10.2} {:>11.2} {:>10} {:>13}",
            made.roofs.len(),
            t_design - t_plain,
            made.summary.triangles,
            d.summary.building_piece_triangles
        );
    }
}
