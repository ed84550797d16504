//! Classified counts of both example regions against an independent reference.
//!
//! Reference: osmium-tool 1.15 and `tests/reference/osmium_class_counts.py`
//! (its docstring has the commands): the polygons `osmium export` builds from
//! a `--strategy=smart` extract of the region, whose bounding box meets the
//! region's, per class (first matching class wins).
//!
//! osmium builds an old-style multipolygon (tags on the outer way, none on the
//! relation) from the way, Landscaper from the relation: one area either way.
//! osmium does not build relations whose member ways are missing from the
//! extract; Landscaper builds them from the members present when they still
//! close. In the Bayreuth region that is one forest, relation/16600: the
//! reference below adds it.
//!
//! An object counts for Landscaper when it reaches its class: kept, dropped
//! for being below the class's `min_area_mm2`, clipped away (its bounding
//! box meets the region's but the polygon does not), or left out as
//! underground or covered.

mod common;
use common::*;

use landscaper_ingest::{run, IngestParams};
use landscaper_model::{Config, NoProgress};

fn counts(config: &str) -> Option<std::collections::BTreeMap<String, u64>> {
    let cfg = Config::load(&root().join("configs").join(config)).unwrap();
    for f in cfg.inputs.dem.iter().chain(&cfg.inputs.osm) {
        let rel = f.strip_prefix(root().join("../shared/data")).unwrap_or(f);
        shared_data(rel.to_str().unwrap())?;
    }
    let out = run(&IngestParams::from_config(&cfg), &NoProgress).unwrap();
    Some(
        out.summary
            .classes
            .iter()
            .map(|(k, c)| {
                let skipped = |why: &str| c.skipped.get(why).copied().unwrap_or(0);
                let hidden = skipped(landscaper_ingest::UNDERGROUND);
                (k.clone(), c.sources + skipped("smaller than min_area_mm2") + skipped("outside the region") + hidden)
            })
            .collect(),
    )
}

fn check(config: &str, reference: &[(&str, u64)]) {
    let Some(mine) = counts(config) else { return };
    for (class, want) in reference {
        let got = mine[*class];
        let tolerance = (*want as f64 * 0.01).floor() as u64;
        assert!(got.abs_diff(*want) <= tolerance, "{config} {class}: {got} objects, osmium {want} (±{tolerance})");
    }
}

#[test]
fn andorra_region() {
    check("andorra.json", &[("buildings", 196), ("water", 2), ("forest", 4), ("grass", 1), ("residential", 1)]);
}

#[test]
fn bayreuth_region() {
    check(
        "bayreuth.json",
        &[("buildings", 1439), ("water", 26), ("forest", 31 + 1), ("grass", 119), ("residential", 79)],
    );
}
