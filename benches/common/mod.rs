//! What the benches that time a node against the real data share: the
//! median of a few runs, and the example configs with a small area of each
//! at 1:2000.
#![allow(dead_code)]

use std::path::Path;
use std::time::Instant;

use landscaper_model::Config;

/// The median of `v`.
pub fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Median seconds of `runs` calls of `f`, and its last result.
pub fn timed<T>(runs: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::new();
    let mut last = None;
    for _ in 0..runs {
        let t = Instant::now();
        last = Some(f());
        times.push(t.elapsed().as_secs_f64());
    }
    (median(times), last.expect("one run"))
}

/// Each example config (`configs/NAME.json`, skipped when it or its data is
/// missing) and, after it, the same at 1:2000 over its small bbox.
pub fn configs(root: &Path, small: &[(&str, [f64; 4])]) -> Vec<(String, Config)> {
    let mut out = Vec::new();
    for &(name, small) in small {
        let path = root.join("configs").join(format!("{name}.json"));
        let Ok(cfg) = Config::load(&path) else {
            eprintln!("skipped {name}: cannot load {}", path.display());
            continue;
        };
        if cfg.inputs.dem.iter().chain(&cfg.inputs.osm).any(|p| !p.exists()) {
            eprintln!("skipped {name}: its data is missing");
            continue;
        }
        let mut at_2000 = cfg.clone();
        at_2000.scale = 2000.0;
        at_2000.region = landscaper_model::config::Region::Bbox(small);
        out.push((format!("{name} 1:{}", cfg.scale), cfg));
        out.push((format!("{name} 1:2000"), at_2000));
    }
    out
}
