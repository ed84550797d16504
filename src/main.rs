//! The `landscaper` command line.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use landscaper::build::{open_store, BuildOptions, Error};
use landscaper::pipeline::Pipeline;
use landscaper_model::Config;

#[derive(Parser)]
#[command(name = "landscaper", version, about = "Turns a piece of the Earth into a 3D-printable scale model")]
struct Cli {
    /// More log output (-v: info, -vv: debug of Landscaper's own crates,
    /// -vvv: debug of everything). RUST_LOG overrides.
    #[arg(short, long, action = clap::ArgAction::Count, global = true)]
    verbose: u8,
    /// Only errors; no progress bars, no table.
    #[arg(short, long, global = true)]
    quiet: bool,
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Build a model from a config.
    Build {
        /// The model config (JSON).
        config: PathBuf,
        /// Output directory.
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        cache: CacheOpts,
        /// Also write OUT/debug/<stage>.geojson.
        #[arg(long)]
        debug_geojson: bool,
        /// Exit 0 even if pieces could not be made printable (they are
        /// listed on stderr and in report.json either way).
        #[arg(long)]
        allow_incomplete: bool,
    },
    /// Build a complete model of an embedded synthetic valley (no files
    /// needed): its inputs go to OUT/input/, the model to OUT.
    Demo {
        /// Output directory (default out/demo).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        cache: CacheOpts,
    },
    /// Build a fit-test coupon to print before a model: beds at five
    /// clearances around the config's `fit_offset_mm` and a path at its
    /// narrowest; OUT/coupon.txt says how to read it.
    Coupon {
        /// The model config whose printer, clearance, base, labels, print
        /// settings and layer styles the coupon takes (default: the defaults).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Output directory (default out/coupon).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        cache: CacheOpts,
    },
    /// Pack some pieces of a finished build into new session files
    /// (OUT/reprint/), from the cache: for a failed print or a broken piece.
    Reprint {
        /// The model config (JSON) the build used.
        config: PathBuf,
        /// The codes of the pieces to print again (as their files are named).
        #[arg(required = true)]
        codes: Vec<String>,
        /// The build's output directory (default: as the build's).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The cache directory the build used.
        #[arg(long)]
        cache_dir: Option<PathBuf>,
    },
    /// Validate a config and read its inputs as a build would (the first stage, cached for the build), without building.
    Check {
        /// The model config (JSON).
        config: PathBuf,
        #[command(flatten)]
        cache: CacheOpts,
    },
    /// Slice every session file of a finished build with PrusaSlicer (which
    /// must be installed) and compare its filament and time with the
    /// build's; writes OUT/slicer.json.
    Slice {
        /// The model config (JSON) the build was made from.
        config: PathBuf,
        /// The build's output directory (default: as `build`).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Print the config's JSON Schema.
    Schema,
    /// Show the stage DAG with each stage's cache key and whether it is cached.
    Stages {
        /// The model config (JSON).
        config: PathBuf,
        /// Cache directory.
        #[arg(long)]
        cache_dir: Option<PathBuf>,
        /// Print the DAG as a Graphviz graph instead (`| dot -Tsvg`).
        #[arg(long)]
        dot: bool,
    },
    /// Inspect or clean the cache.
    Cache {
        #[command(subcommand)]
        cmd: CacheCmd,
        /// Cache directory.
        #[arg(long, global = true)]
        cache_dir: Option<PathBuf>,
    },
}

/// Where the cache is, and whether to use it.
#[derive(Args)]
struct CacheOpts {
    /// Cache directory (default $LANDSCAPER_CACHE_DIR or ~/.cache/landscaper).
    #[arg(long)]
    cache_dir: Option<PathBuf>,
    /// Recompute every stage; read and write no cache.
    #[arg(long)]
    no_cache: bool,
}

#[derive(Subcommand)]
enum CacheCmd {
    /// Blobs and bytes per stage.
    Stats,
    /// Remove everything.
    Clear,
    /// Keep only what the given configs' current keys reach.
    Gc {
        /// Configs whose current outputs to keep.
        configs: Vec<PathBuf>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    init_logging(cli.verbose, cli.quiet);
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

/// Exit 3 for a build that left pieces out, unless that is allowed (then
/// the pieces are still listed).
fn finish(report: &landscaper::report::Report, allow_incomplete: bool) -> Result<(), Error> {
    match landscaper::build::incomplete(report) {
        Some(e) if allow_incomplete => {
            eprintln!("warning: {e}");
            Ok(())
        }
        Some(e) => Err(e),
        None => Ok(()),
    }?;
    if !report.long_pieces.is_empty() {
        eprintln!(
            "note: {} take(s) longer than pack.max_session_hours ({} h) alone: each is a session of its own \
             (shells on pillars, `pillars.enabled`, print tall base pieces faster; a smaller printer.bed cuts \
             smaller pieces)",
            report.long_pieces.join(", "),
            report.max_session_hours
        );
    }
    Ok(())
}

fn init_logging(verbose: u8, quiet: bool) {
    // Debug output is ours only: the geometry crates log every step of their
    // algorithms at debug level.
    let level = match (quiet, verbose) {
        (true, _) => "error",
        (_, 0) => "warn",
        (_, 1) => "info",
        (_, 2) => {
            "warn,landscaper=debug,landscaper_cache=debug,landscaper_ingest=debug,landscaper_triangulate=debug,\
                   landscaper_mark=debug,landscaper_segment=debug,landscaper_design=debug,landscaper_pack=debug"
        }
        _ => "debug",
    };
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(level));
    // Colours only for a terminal, and never with NO_COLOR set (https://no-color.org).
    use std::io::IsTerminal;
    let ansi = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty());
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_target(false)
        .with_ansi(ansi)
        .init();
}

fn run(cli: Cli) -> Result<(), Error> {
    match cli.cmd {
        Cmd::Build { config, out, cache: CacheOpts { cache_dir, no_cache }, debug_geojson, allow_incomplete } => {
            let cfg = Config::load(&config)?;
            let opts = BuildOptions { out, cache_dir, no_cache, debug_geojson, quiet: cli.quiet };
            let (report, out) = landscaper::build(&cfg, &opts)?;
            if !cli.quiet {
                print!("{}", report.table());
                println!("wrote {}", out.join("report.json").display());
            }
            finish(&report, allow_incomplete)
        }
        Cmd::Reprint { config, codes, out, cache_dir } => reprint(&config, &codes, out, cache_dir, cli.quiet),
        Cmd::Demo { out, cache } => demo(out, cache, cli.quiet),
        Cmd::Coupon { config, out, cache } => coupon(config.as_deref(), out, cache, cli.quiet),
        Cmd::Check { config, cache } => check(&config, cache, cli.quiet),
        Cmd::Slice { config, out } => {
            let cfg = Config::load(&config)?;
            let out = landscaper::build::out_dir(&cfg, &BuildOptions { out, ..BuildOptions::default() });
            let cmp = landscaper::slice::slice(&cfg, &out)?;
            for c in &cmp {
                println!("{c}");
            }
            println!("{}", landscaper::slice::totals(&cmp));
            Ok(())
        }
        Cmd::Schema => {
            let schema = schemars::schema_for!(Config);
            println!("{}", serde_json::to_string_pretty(&schema).map_err(|e| Error::Internal(e.to_string()))?);
            Ok(())
        }
        Cmd::Stages { config, cache_dir, dot } => stages(&config, cache_dir, dot),
        Cmd::Cache { cmd, cache_dir } => cache(cmd, cache_dir),
    }
}

/// `landscaper reprint`: the named pieces of a finished build in new sessions.
fn reprint(
    config: &Path,
    codes: &[String],
    out: Option<PathBuf>,
    cache_dir: Option<PathBuf>,
    quiet: bool,
) -> Result<(), Error> {
    let cfg = Config::load(config)?;
    let out = landscaper::build::out_dir(&cfg, &BuildOptions { out, ..BuildOptions::default() });
    let (r, dir) = landscaper::reprint::reprint(&cfg, codes, &out, cache_dir.as_deref(), quiet)?;
    if !quiet {
        for s in &r.sessions {
            println!("{}: {} ({:.0} g, {:.1} h)", s.file, s.pieces.join(" "), s.filament_g, s.print_minutes / 60.0);
        }
        println!("wrote {}", dir.join("reprint.json").display());
    }
    if r.unplaced.is_empty() {
        return Ok(());
    }
    let why: Vec<String> = r.unplaced.iter().map(|u| format!("{} ({})", u.code, u.reason)).collect();
    Err(Error::Incomplete(format!("{} piece(s) fit no plate: {}", r.unplaced.len(), why.join("; "))))
}

/// `landscaper demo`: writes the embedded valley's inputs, then builds it.
fn demo(out: Option<PathBuf>, CacheOpts { cache_dir, no_cache }: CacheOpts, quiet: bool) -> Result<(), Error> {
    let out = out.unwrap_or_else(|| PathBuf::from("out").join("demo"));
    landscaper::build::prepare_out(&out)?;
    let input = out.join("input");
    let config = landscaper::demo::write_inputs(&input)
        .map_err(|e| Error::Internal(format!("{}: cannot write the demo inputs: {e}", input.display())))?;
    let cfg = Config::load(&config)?;
    let opts = BuildOptions { out: Some(out), cache_dir, no_cache, debug_geojson: false, quiet };
    let (report, out) = landscaper::build(&cfg, &opts)?;
    if !quiet {
        print!("{}", report.table());
        println!("wrote {} (inputs: {})", out.join("report.json").display(), config.display());
    }
    finish(&report, false)
}

/// `landscaper coupon`: writes the fit test's inputs for the model `config`
/// describes (or the defaults), builds it and says how to read it.
fn coupon(config: Option<&Path>, out: Option<PathBuf>, cache: CacheOpts, quiet: bool) -> Result<(), Error> {
    let source = match config {
        Some(p) => Config::load(p)?,
        None => landscaper::coupon::defaults(),
    };
    let out = out.unwrap_or_else(|| PathBuf::from("out").join("coupon"));
    landscaper::build::prepare_out(&out)?;
    let input = out.join("input");
    let coupon = landscaper::coupon::write_inputs(&input, &source)
        .map_err(|e| Error::Internal(format!("{}: cannot write the coupon's inputs: {e}", input.display())))?;
    let cfg = Config::load(&coupon.config)?;
    let opts = BuildOptions {
        out: Some(out),
        cache_dir: cache.cache_dir,
        no_cache: cache.no_cache,
        quiet,
        ..Default::default()
    };
    let (report, out) = landscaper::build(&cfg, &opts)?;
    let text = landscaper::coupon::guide(&coupon, report.totals.print_minutes);
    let path = out.join("coupon.txt");
    landscaper::report::write_atomic(&path, text.as_bytes())
        .map_err(|e| Error::Internal(format!("{}: cannot write: {e}", path.display())))?;
    if !quiet {
        print!("{}\n{text}", report.table());
        println!("wrote {} (inputs: {})", path.display(), coupon.config.display());
    }
    finish(&report, false)
}

/// `landscaper check`: the config and its inputs, read as a build would.
fn check(config: &Path, CacheOpts { cache_dir, no_cache }: CacheOpts, quiet: bool) -> Result<(), Error> {
    let cfg = Config::load(config)?;
    let summary = landscaper::build::check(&cfg, cache_dir.as_deref(), no_cache)?;
    if !quiet {
        println!(
            "{}: ok ({} DEM file(s), {} OSM file(s), {} feature classes)",
            config.display(),
            cfg.inputs.dem.len(),
            cfg.inputs.osm.len(),
            cfg.features.len()
        );
        print!("{}", check_lines(&summary));
    }
    Ok(())
}

/// `landscaper stages`: the DAG with every stage's key and whether it is
/// cached, or (`dot`) the DAG as a Graphviz graph.
fn stages(config: &Path, cache_dir: Option<PathBuf>, dot: bool) -> Result<(), Error> {
    let cfg = Config::load(config)?;
    let mut p = Pipeline::new(&cfg);
    if dot {
        print!("{}", p.dag.dot());
        return Ok(());
    }
    let keys = p.dag.resolve()?;
    let store = open_store(cache_dir.as_deref())?;
    println!("{:<12} {:<64} {:<7} after", "stage", "key", "cached");
    for (n, key) in keys {
        let node = p.dag.node(n);
        let deps: Vec<_> = p.dag.deps(n).into_iter().map(|d| p.dag.node(d).name).collect();
        // A damaged blob is not a cached output: the build recomputes it.
        let cached = match store.verify(node.name, &key) {
            None => "no",
            Some(Ok(())) => "yes",
            Some(Err(_)) => "damaged",
        };
        println!("{:<12} {:<64} {:<7} {}", node.name, key.hex(), cached, deps.join(", "));
    }
    Ok(())
}

/// `landscaper cache …`: stats, clear, gc.
fn cache(cmd: CacheCmd, cache_dir: Option<PathBuf>) -> Result<(), Error> {
    let store = open_store(cache_dir.as_deref())?;
    match cmd {
        CacheCmd::Stats => {
            let stats = store.stats().map_err(|e| Error::Internal(e.to_string()))?;
            println!("cache {}", store.root().display());
            for (stage, n, bytes) in &stats.stages {
                println!("{stage:<12} {n:>6} blobs {:>12}", human(*bytes));
            }
            let (n, bytes) = stats.total();
            println!("{:<12} {n:>6} blobs {:>12}", "total", human(bytes));
            if stats.orphans.0 > 0 {
                println!(
                    "{:<12} {:>6} files {:>12} (temporary files of killed builds: `cache gc` removes them)",
                    "orphans",
                    stats.orphans.0,
                    human(stats.orphans.1)
                );
            }
        }
        CacheCmd::Clear => {
            let (n, bytes) = store.clear().map_err(|e| Error::Internal(e.to_string()))?;
            println!("removed {n} blobs ({})", human(bytes));
        }
        CacheCmd::Gc { configs } => {
            let mut live = std::collections::BTreeSet::new();
            for c in &configs {
                let cfg = Config::load(c)?;
                let mut p = Pipeline::new(&cfg);
                for (n, key) in p.dag.resolve()? {
                    live.insert((p.dag.node(n).name.to_string(), key));
                }
            }
            let (n, bytes) = store
                .gc(&|stage, key| live.contains(&(stage.to_string(), *key)))
                .map_err(|e| Error::Internal(e.to_string()))?;
            println!("removed {n} blobs ({}); kept what {} config(s) reach", human(bytes), configs.len());
        }
    }
    Ok(())
}

/// The figures of `check` a user wants before building: the region's size
/// as a model, its height, the DEM and what OSM gave.
fn check_lines(s: &serde_json::Value) -> String {
    let f = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
    let mut out = String::new();
    if let Some([w, d]) = s["model_size_mm"].as_array().map(|a| [f(&a[0]), f(&a[1])]) {
        out +=
            &format!("model: {w:.0} × {d:.0} mm at 1:{:.0}, up to {:.0} mm tall\n", f(&s["scale"]), f(&s["max_z_mm"]));
    }
    if let (Some(r), Some(b)) = (s["region_lon_lat"].as_array(), s["dem_bounds"].as_array()) {
        let (r, b): (Vec<f64>, Vec<f64>) = (r.iter().map(f).collect(), b.iter().map(f).collect());
        out += &format!(
            "region: lon {:.4}..{:.4}, lat {:.4}..{:.4}; the DEM covers {:.4}..{:.4}, {:.4}..{:.4} in {}\n",
            r[0],
            r[2],
            r[1],
            r[3],
            b[0],
            b[2],
            b[1],
            b[3],
            s["dem_crs"].as_str().unwrap_or("?")
        );
    }
    if let Some(e) = s["elevation_m"].as_array() {
        let grid = &s["grid"];
        out += &format!(
            "terrain: {:.0}–{:.0} m, {} × {} samples {:.1} m apart{}, in {}\n",
            f(&e[0]),
            f(&e[1]),
            grid[0],
            grid[1],
            f(&s["spacing_m"]),
            averaged(f(&s["dem_spacing_m"]), f(&s["spacing_m"])),
            s["crs"].as_str().unwrap_or("?")
        );
    }
    if let Some(classes) = s["classes"].as_object() {
        let list: Vec<String> = classes
            .iter()
            .filter(|(_, c)| c["areas"].as_u64().unwrap_or(0) > 0)
            .map(|(name, c)| format!("{name} {}", c["areas"]))
            .collect();
        out += &format!("features: {}\n", if list.is_empty() { "none".to_string() } else { list.join(", ") });
    }
    let e = &s["estimate"];
    if let (Some(pieces), Some(sessions)) = (e["pieces"].as_u64(), e["sessions"].as_u64()) {
        out += &format!(
            "estimate: about {pieces} pieces in {sessions} print sessions, {:.1} kg of filament, {:.0} h of \
             printing (within about 30 %{}; the build reports the exact figures)\n",
            f(&e["filament_g"]) / 1000.0,
            f(&e["print_minutes"]) / 60.0,
            if e["solid_base"] == false { ", for a solid base: shells on pillars take less" } else { "" }
        );
    }
    out
}

fn human(bytes: u64) -> String {
    match bytes {
        b if b >= 1 << 30 => format!("{:.1} GiB", b as f64 / (1u64 << 30) as f64),
        b if b >= 1 << 20 => format!("{:.1} MiB", b as f64 / (1u64 << 20) as f64),
        b if b >= 1 << 10 => format!("{:.1} KiB", b as f64 / 1024.0),
        b => format!("{b} B"),
    }
}

/// " (the DEM's 1.0 m averaged)" where the grid is coarser than the DEM by
/// `inputs.dem_resolution_mm`.
fn averaged(dem_m: f64, grid_m: f64) -> String {
    if dem_m > 0.0 && grid_m >= 2.0 * dem_m * (1.0 - 1e-9) {
        format!(" (the DEM's {dem_m:.1} m averaged)")
    } else {
        String::new()
    }
}
