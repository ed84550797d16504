//! Per-stage timings on the real data: `cargo bench --bench stages`.
//!
//! For each example config, runs the whole pipeline uncached a few times and
//! reports the median seconds of every stage, then a warm (all cached) build and
//! a warm build after a fit-offset change (design and pack rerun), and one
//! with shells on pillars switched on.
//! Where `osmium` is installed, times `osmium export` of the same OSM file as
//! a reference for ingest. Set `LANDSCAPER_BENCH_RUNS` to change the count;
//! `configs/juan_de_fuca.json` (6.5 M DEM samples) runs once. Segmentation is
//! also timed layer by layer.

use std::path::Path;
use std::time::Instant;

use landscaper::build::{build, BuildOptions};
use landscaper::dag::CacheState;
use landscaper_model::Config;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let runs: usize = std::env::var("LANDSCAPER_BENCH_RUNS").ok().and_then(|s| s.parse().ok()).unwrap_or(5);
    let tmp = tempfile::tempdir().expect("temp dir");
    println!("{:<10} {:<12} {:>10} {:>10}", "config", "stage", "median s", "min s");
    for name in ["andorra", "bayreuth", "juan_de_fuca"] {
        let runs = if name == "juan_de_fuca" { 1 } else { runs };
        let path = root.join("configs").join(format!("{name}.json"));
        let cfg = match Config::load(&path) {
            Ok(c) => c,
            Err(e) => {
                eprintln!("skipped {name}: {e}");
                continue;
            }
        };
        if let Some(missing) = cfg.inputs.dem.iter().chain(&cfg.inputs.osm).find(|p| !p.exists()) {
            eprintln!("skipped {name}: missing {}", missing.display());
            continue;
        }
        let out = tmp.path().join(name);
        let cold = BuildOptions { out: Some(out.clone()), no_cache: true, quiet: true, ..Default::default() };
        let mut per_stage: Vec<(&'static str, Vec<f64>)> = Vec::new();
        let mut totals = Vec::new();
        for _ in 0..runs {
            let t = Instant::now();
            let (report, _) = build(&cfg, &cold).expect("build");
            totals.push(t.elapsed().as_secs_f64());
            for r in report.stages {
                match per_stage.iter_mut().find(|(n, _)| *n == r.name) {
                    Some((_, v)) => v.push(r.seconds),
                    None => per_stage.push((r.name, vec![r.seconds])),
                }
            }
        }
        for (stage, v) in &per_stage {
            let min = v.iter().copied().fold(f64::INFINITY, f64::min);
            println!("{name:<10} {stage:<12} {:>10.3} {min:>10.3}", median(v.clone()));
        }
        println!("{name:<10} {:<12} {:>10.3}", "build cold", median(totals));
        let warm = BuildOptions {
            out: Some(out),
            cache_dir: Some(tmp.path().join("cache")),
            quiet: true,
            ..Default::default()
        };
        build(&cfg, &warm).expect("build");
        let t = Instant::now();
        let (report, _) = build(&cfg, &warm).expect("build");
        assert!(report.stages.iter().all(|s| s.cache == CacheState::Hit));
        println!("{name:<10} {:<12} {:>10.3}", "build warm", t.elapsed().as_secs_f64());
        // Tuning the fit offset: design and pack rerun, the rest hits.
        let mut tuned = cfg.clone();
        tuned.fit_offset_mm += 0.1;
        let t = Instant::now();
        let (report, _) = build(&tuned, &warm).expect("build");
        let reran: Vec<&str> = report.stages.iter().filter(|s| s.cache != CacheState::Hit).map(|s| s.name).collect();
        assert_eq!(reran, ["design", "pack"]);
        println!("{name:<10} {:<12} {:>10.3}", "offset +0.1", t.elapsed().as_secs_f64());
        // Shells on pillars: design and pack rerun.
        let mut shells = tuned.clone();
        shells.pillars.enabled = true;
        let t = Instant::now();
        let (report, _) = build(&shells, &warm).expect("build");
        let design = report.stages.iter().find(|s| s.name == "design").map_or(0.0, |s| s.seconds);
        println!(
            "{name:<10} {:<12} {:>10.3}            design {design:.3} s, {} shells",
            "pillars on",
            t.elapsed().as_secs_f64(),
            report.totals.shells.as_ref().map_or(0, |s| s.shells)
        );
        segment_per_layer(name, &cfg);
        for osm in &cfg.inputs.osm {
            let t = Instant::now();
            let status = std::process::Command::new("osmium")
                .args(["export", "-O", "-f", "geojsonseq", "-o"])
                .arg(tmp.path().join("osmium.geojsonseq"))
                .arg(osm)
                .status();
            if matches!(status, Ok(s) if s.success()) {
                println!("{name:<10} {:<12} {:>10.3}", "osmium exp.", t.elapsed().as_secs_f64());
            }
        }
    }
}

/// Times the segment search of every layer on its own.
fn segment_per_layer(name: &str, cfg: &Config) {
    let mut p = landscaper::pipeline::Pipeline::new(cfg);
    let run = p.dag.run(None, &[p.segment], true).expect("build");
    let seg: &landscaper_segment::SegmentOutput = run.output(p.segment).expect("segment output");
    let params = landscaper::pipeline::segment_params(cfg);
    for layer in &seg.layers {
        let t = Instant::now();
        let out = landscaper_segment::segment(std::slice::from_ref(layer), &params, &landscaper_model::NoProgress)
            .expect("segment");
        println!(
            "{name:<10} {:<12} {:>10.3}            segment {} pieces",
            layer.name,
            t.elapsed().as_secs_f64(),
            out.pieces.len()
        );
    }
}
