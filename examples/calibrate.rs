//! The print estimate against PrusaSlicer, session by session: builds each
//! config (or the demo, for `demo`) into a temporary directory, slices every
//! session file and prints both estimates and the errors. The constants of
//! `PackParams::default()` are fitted to this table.
//! `cargo run --release --example calibrate -- demo configs/andorra.json configs/bayreuth.json`

use landscaper::build::{build, BuildOptions};
use landscaper_model::Config;
use landscaper_pack::slicer;

fn main() {
    let scratch = tempfile::tempdir().expect("temporary directory");
    let mut all = Vec::new();
    for (k, arg) in std::env::args().skip(1).enumerate() {
        let out = scratch.path().join(format!("model-{k}"));
        let cfg_path = if arg == "demo" {
            landscaper::demo::write_inputs(&scratch.path().join(format!("input-{k}"))).expect("demo inputs")
        } else {
            arg.clone().into()
        };
        let cfg = Config::load(&cfg_path).unwrap_or_else(|e| panic!("{arg}: {e}"));
        let opts = BuildOptions { out: Some(out.clone()), quiet: true, ..BuildOptions::default() };
        let (report, _) = build(&cfg, &opts).unwrap_or_else(|e| panic!("{arg}: {e}"));
        let sessions: Vec<_> =
            report.sessions.iter().map(|s| (out.join(&s.file), s.filament_g, s.print_minutes)).collect();
        let gcode = scratch.path().join(format!("gcode-{k}"));
        std::fs::create_dir_all(&gcode).expect("G-code directory");
        let cmp = slicer::compare(&sessions, &gcode, &landscaper::pipeline::pack_params(&cfg))
            .unwrap_or_else(|e| panic!("{arg}: {e}"));
        for c in cmp {
            println!("{arg:>24} {c}");
            let (g, t) = c.errors();
            all.push((g, t));
        }
    }
    let within = all.iter().filter(|(g, t)| g.abs() <= 0.15 && t.abs() <= 0.15).count();
    let rms = |f: fn(&(f64, f64)) -> f64| (all.iter().map(|e| f(e) * f(e)).sum::<f64>() / all.len() as f64).sqrt();
    println!(
        "{} sessions, {within} within ±15 % in both; rms filament {:.1} %, time {:.1} %",
        all.len(),
        rms(|e| e.0) * 100.0,
        rms(|e| e.1) * 100.0
    );
}
