//! `landscaper build`: run the pipeline and write the outputs.

use std::path::{Path, PathBuf};

use landscaper_cache::Store;
use landscaper_model::Config;

use crate::dag::{RunError, StageRecord};
use crate::pipeline::Pipeline;
use crate::report::{write_atomic, PieceRecord, Report};
use rayon::prelude::*;

/// A failed command: `Input` is the user's to fix (exit 2), `Internal` is ours (exit 1).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad config or input data.
    #[error("{0}")]
    Input(String),
    /// Anything else.
    #[error("{0}")]
    Internal(String),
    /// Everything that could be built was written, but pieces are missing
    /// (exit 3).
    #[error("{0}")]
    Incomplete(String),
}

impl Error {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> u8 {
        match self {
            Error::Input(_) => 2,
            Error::Internal(_) => 1,
            Error::Incomplete(_) => 3,
        }
    }
}

impl From<RunError> for Error {
    fn from(e: RunError) -> Error {
        match e {
            RunError::Input(m) => Error::Input(m),
            RunError::Internal(m) => Error::Internal(m),
        }
    }
}

impl From<landscaper_model::ConfigError> for Error {
    fn from(e: landscaper_model::ConfigError) -> Error {
        Error::Input(e.to_string())
    }
}

/// Options of one build.
#[derive(Debug, Clone, Default)]
pub struct BuildOptions {
    /// Output directory (default: the config's `output.dir`, else `out/<name>`).
    pub out: Option<PathBuf>,
    /// Cache directory (default: [`default_cache_dir`]).
    pub cache_dir: Option<PathBuf>,
    /// Compute everything, read and write no cache.
    pub no_cache: bool,
    /// Write `OUT/debug/*.geojson`.
    pub debug_geojson: bool,
    /// No progress bars.
    pub quiet: bool,
}

/// The cache directory: `$LANDSCAPER_CACHE_DIR`, else `$XDG_CACHE_HOME/landscaper`,
/// else `~/.cache/landscaper`, else `.landscaper-cache`.
pub fn default_cache_dir() -> PathBuf {
    if let Some(d) = std::env::var_os("LANDSCAPER_CACHE_DIR") {
        return d.into();
    }
    if let Some(d) = std::env::var_os("XDG_CACHE_HOME") {
        return Path::new(&d).join("landscaper");
    }
    if let Some(h) = std::env::var_os("HOME") {
        return Path::new(&h).join(".cache").join("landscaper");
    }
    PathBuf::from(".landscaper-cache")
}

/// Opens the cache store.
pub fn open_store(dir: Option<&Path>) -> Result<Store, Error> {
    let dir = dir.map(Path::to_path_buf).unwrap_or_else(default_cache_dir);
    Store::open(&dir).map_err(|e| Error::Internal(e.to_string()))
}

/// The output directory of a build.
pub fn out_dir(cfg: &Config, opts: &BuildOptions) -> PathBuf {
    opts.out.clone().or_else(|| cfg.output.dir.clone()).unwrap_or_else(|| Path::new("out").join(cfg.name()))
}

/// Makes sure the output folder can be written before anything is built:
/// creates it, writes and removes a probe file, sweeps temporary files that
/// killed builds left in it, and watches it for interrupts.
pub fn prepare_out(out: &Path) -> Result<(), Error> {
    let what = |why: String| {
        Error::Input(format!(
            "cannot write the model to {}: {why}; choose another --out (or output.dir)",
            out.display()
        ))
    };
    if out.exists() && !out.is_dir() {
        return Err(what("it is a file, not a folder".into()));
    }
    std::fs::create_dir_all(out).map_err(|e| what(e.to_string()))?;
    tempfile::Builder::new()
        .prefix(&landscaper_cache::tmp::own_prefix())
        .tempfile_in(out)
        .map_err(|e| what(format!("cannot create a file in it ({e})")))?;
    landscaper_cache::tmp::sweep_orphans(out);
    crate::interrupt::watch(out.to_path_buf());
    Ok(())
}

/// Checks that every input file of a config exists and can be read.
pub fn check_inputs(cfg: &Config) -> Result<(), Error> {
    use std::io::Read;
    let files = cfg.inputs.dem.iter().enumerate().map(|(i, p)| (p, "dem", i));
    let files = files.chain(cfg.inputs.osm.iter().enumerate().map(|(i, p)| (p, "osm", i)));
    for (path, what, i) in files {
        let fail = |msg: String| {
            Error::Input(format!(
                "{}: inputs.{what}[{i}]: {}: {msg}; fix the path (relative paths resolve against the config's directory)",
                cfg.path.display(),
                path.display()
            ))
        };
        let mut f = std::fs::File::open(path)
            .map_err(|e| fail(format!("cannot open the {} input: {e}", what.to_uppercase())))?;
        let mut head = [0u8; 16];
        match f.read(&mut head) {
            Ok(0) => return Err(fail("the file is empty".into())),
            Ok(_) => {}
            Err(e) => return Err(fail(format!("cannot read: {e}"))),
        }
    }
    Ok(())
}

/// What `check` found: the ingest stage's figures (DEM, model size,
/// features per class) and, under `estimate`, what the model will cost
/// ([`crate::plan`]).
pub fn check(cfg: &Config, cache_dir: Option<&Path>, no_cache: bool) -> Result<serde_json::Value, Error> {
    check_inputs(cfg)?;
    // The inputs are read as a build reads them (garbage, truncation,
    // georeferencing, coverage of the region): ingest runs, and its output
    // is cached for the build (a cache that cannot be opened is skipped).
    let store = if no_cache { None } else { open_store(cache_dir).ok() };
    let mut p = Pipeline::new(cfg);
    let run = p.dag.run_only(store.as_ref(), &[p.ingest], true)?;
    let records = run.records(&p.dag);
    let mut summary = records.into_iter().find(|r| r.name == "ingest").map(|r| r.summary).unwrap_or_default();
    let ingested: &landscaper_ingest::Ingested = run.output(p.ingest).expect("asked for");
    let plan = crate::plan::plan(cfg, ingested);
    summary["estimate"] = serde_json::json!({
        "pieces": plan.pieces,
        "sessions": plan.sessions,
        "filament_g": plan.filament_g,
        "print_minutes": plan.print_minutes,
        "solid_base": !cfg.pillars.enabled,
    });
    Ok(summary)
}

/// Builds a model; returns the report that was written to `OUT/report.json`.
pub fn build(cfg: &Config, opts: &BuildOptions) -> Result<(Report, PathBuf), Error> {
    check_inputs(cfg)?;
    let out = out_dir(cfg, opts);
    prepare_out(&out)?;
    let store = if opts.no_cache { None } else { Some(open_store(opts.cache_dir.as_deref())?) };
    if let Some(s) = &store {
        landscaper_cache::tmp::sweep_orphans(s.root());
        crate::interrupt::watch(s.root().to_path_buf());
    }
    let mut p = Pipeline::new(cfg);
    let mut want = vec![p.segment, p.design, p.pack];
    if opts.debug_geojson {
        want.extend([p.ingest, p.triangulate, p.mark]);
    }
    let run = p.dag.run(store.as_ref(), &want, opts.quiet)?;
    let records: Vec<StageRecord> = run.records(&p.dag);
    let write = |rel: &str, bytes: &[u8]| write_out(&out, rel, bytes);
    if opts.debug_geojson {
        let (i, t, m) = (
            run.output(p.ingest).expect("asked for"),
            run.output(p.triangulate).expect("asked for"),
            run.output(p.mark).expect("asked for"),
        );
        write("debug/ingest.geojson", crate::debug::ingest(i).as_bytes())?;
        write("debug/mark.geojson", crate::debug::mark(i, t, m).as_bytes())?;
        let seg = run.output(p.segment).expect("asked for");
        write("debug/segment.geojson", crate::debug::segment(i, seg).as_bytes())?;
    }
    let seg: &landscaper_segment::SegmentOutput = run.output(p.segment).expect("asked for");
    write("segments.svg", landscaper_segment::svg(&seg.layers, &seg.segmented).as_bytes())?;
    let designed: &landscaper_design::Designed = run.output(p.design).expect("asked for");
    let packed: &landscaper_pack::Packed = run.output(p.pack).expect("asked for");
    let t = std::time::Instant::now();
    let mut pieces = write_pieces(cfg, &out, designed)?;
    tracing::debug!(seconds = t.elapsed().as_secs_f64(), "wrote the pieces and model.3mf");
    let t = std::time::Instant::now();
    let sessions = write_sessions(cfg, &out, designed, packed)?;
    tracing::debug!(seconds = t.elapsed().as_secs_f64(), "wrote the sessions and pictures");
    for piece in &mut pieces {
        piece.session =
            packed.sessions.iter().find(|s| s.placements.iter().any(|pl| pl.code == piece.code)).map(|s| s.index);
    }
    let sm = &packed.summary;
    let report = Report {
        model: cfg.name().to_string(),
        landscaper_version: env!("CARGO_PKG_VERSION"),
        stages: records,
        pieces,
        sessions,
        unplaced: packed.unplaced.clone(),
        removed: removed(seg, designed),
        totals: crate::report::Totals {
            pieces: sm.pieces,
            sessions: sm.sessions,
            session_reduction: sm.session_reduction,
            filament_g: sm.filament_g,
            filament_m: sm.filament_m,
            print_minutes: sm.print_minutes,
            shells: sm.shells.clone(),
        },
        materials: sm.per_material.clone(),
        max_session_hours: cfg.pack.max_session_hours,
        long_pieces: sm.long_pieces.clone(),
    };
    let json = serde_json::to_string_pretty(&report).map_err(|e| Error::Internal(e.to_string()))?;
    write("report.json", json.as_bytes())?;
    Ok((report, out))
}

/// What each layer lost on purpose, from the segment and design summaries.
fn removed(seg: &landscaper_segment::SegmentOutput, d: &landscaper_design::Designed) -> Vec<crate::report::Removed> {
    let layer_of = |code: &str| seg.segmented.pieces.iter().find(|p| p.code == code).map(|p| p.layer);
    seg.segmented
        .layers
        .iter()
        .enumerate()
        .skip(1)
        .map(|(i, l)| crate::report::Removed {
            layer: l.name.clone(),
            thin_parts: l.thin_parts,
            thin_mm2: l.thin_mm2,
            small_features: l.dropped_components,
            merged_parts: l.merged_parts,
            merged_mm2: l.merged_mm2,
            crumb_pieces: d.summary.skipped.iter().filter(|s| layer_of(&s.code) == Some(i)).count(),
            crumb_islands: d.summary.crumbs_per_layer.get(&l.name).map_or(0, |c| c.0),
            crumb_mm2: d.summary.crumbs_per_layer.get(&l.name).map_or(0.0, |c| c.1),
        })
        .collect()
}

/// The error for a build that left pieces out: each of them, why, and what
/// to do; `None` if it is complete.
pub fn incomplete(report: &Report) -> Option<Error> {
    if report.unplaced.is_empty() {
        return None;
    }
    let mut m = format!(
        "the build is incomplete: {} piece(s) could not be made printable and are in no print session \
         (everything else is written; pass --allow-incomplete to accept this with exit 0):",
        report.unplaced.len()
    );
    for u in &report.unplaced {
        m.push_str(&format!("\n  {}: {}", u.code, u.reason));
    }
    Some(Error::Incomplete(m))
}

/// Removes the files in `dir` ending in one of `exts` that are not in `keep`
/// (outputs of an earlier build that no longer exist would mislead).
fn remove_stale(dir: &Path, exts: &[&str], keep: &std::collections::BTreeSet<String>) {
    if let Ok(entries) = std::fs::read_dir(dir) {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if exts.iter().any(|x| name.ends_with(x)) && !keep.contains(&name) {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

/// Writes `bytes` to `rel` under `out` ([`write_atomic`]).
fn write_out(out: &Path, rel: &str, bytes: &[u8]) -> Result<(), Error> {
    let path = out.join(rel);
    write_atomic(&path, bytes).map_err(|e| {
        Error::Internal(format!(
            "{}: cannot write: {e}; free some space on that disk or choose another --out (or output.dir)",
            path.display()
        ))
    })
}

/// The data's attribution, for the guide: OpenStreetMap's (the ODbL asks
/// for it on every map made from its data) and the DEM's source.
pub fn credits(cfg: &Config) -> Vec<String> {
    let dem = landscaper_model::title::lines_for(cfg).pop().unwrap_or_default();
    vec![format!("Map data {} (ODbL, openstreetmap.org/copyright). {dem}.", landscaper_model::title::OSM_ATTRIBUTION)]
}

/// Writes the print sessions (`OUT/sessions/<nn>-<material>.3mf` and `.stl`),
/// `OUT/sessions.svg`, `OUT/assembly.svg` and `OUT/assembly.png`, and returns
/// the sessions' report entries.
fn write_sessions(
    cfg: &Config,
    out: &Path,
    d: &landscaper_design::Designed,
    packed: &landscaper_pack::Packed,
) -> Result<Vec<crate::report::SessionRecord>, Error> {
    let records = write_session_files(cfg, out, d, packed)?;
    let write = |rel: &str, bytes: &[u8]| write_out(out, rel, bytes);
    let assembly = landscaper_pack::assembly_svg(d, packed, &credits(cfg));
    write("assembly.svg", assembly.as_bytes())?;
    let t = std::time::Instant::now();
    let png = landscaper_pack::assembly_png(&assembly).map_err(|e| Error::Internal(e.to_string()))?;
    write("assembly.png", &png)?;
    tracing::debug!(seconds = t.elapsed().as_secs_f64(), "wrote assembly.png");
    let t = std::time::Instant::now();
    let broken: std::collections::BTreeSet<&str> = d.summary.not_manifold.iter().map(|s| s.code.as_str()).collect();
    let written: Vec<&landscaper_design::DesignedPiece> =
        d.pieces.iter().filter(|p| !broken.contains(p.code.as_str())).collect();
    if !written.is_empty() {
        let preview = landscaper_pack::preview_png(&written, landscaper_pack::PREVIEW_PX)
            .map_err(|e| Error::Internal(e.to_string()))?;
        write("preview.png", &preview)?;
        tracing::debug!(seconds = t.elapsed().as_secs_f64(), "wrote preview.png");
    }
    Ok(records)
}

/// Writes the session files (`OUT/sessions/<nn>-<material>.3mf`, and `.stl`
/// as the config's formats say) and `OUT/sessions.svg`, removes session
/// files of earlier builds, and returns the sessions' report entries.
pub fn write_session_files(
    cfg: &Config,
    out: &Path,
    d: &landscaper_design::Designed,
    packed: &landscaper_pack::Packed,
) -> Result<Vec<crate::report::SessionRecord>, Error> {
    use landscaper_model::config::Format;
    let write = |rel: &str, bytes: &[u8]| write_out(out, rel, bytes);
    let params = crate::pipeline::pack_params(cfg);
    let stl = cfg.output.formats.contains(&Format::Stl);
    // One session's files and record, and the file names to keep (in parallel: they are independent).
    let written: Vec<(Vec<String>, crate::report::SessionRecord)> = packed
        .sessions
        .par_iter()
        .map(|s| {
            let file = landscaper_pack::files::threemf_path(s);
            write(&file, &landscaper_pack::session_3mf(d, s, &params))?;
            let mut keep = vec![file.trim_start_matches("sessions/").to_string()];
            if stl {
                let stl = landscaper_pack::files::stl_path(s);
                write(&stl, &landscaper_pack::session_stl(d, s))?;
                keep.push(stl.trim_start_matches("sessions/").to_string());
            }
            let record = crate::report::SessionRecord {
                index: s.index,
                material: s.material.clone(),
                file,
                pieces: s.placements.iter().map(|p| p.code.clone()).collect(),
                filament_g: s.filament_g,
                print_minutes: s.print_minutes,
                bed_fill: s.bed_fill,
            };
            Ok((keep, record))
        })
        .collect::<Result<_, Error>>()?;
    let keep: std::collections::BTreeSet<String> = written.iter().flat_map(|(k, _)| k.iter().cloned()).collect();
    let records: Vec<crate::report::SessionRecord> = written.into_iter().map(|(_, r)| r).collect();
    remove_stale(&out.join("sessions"), &[".3mf", ".stl"], &keep);
    write("sessions.svg", landscaper_pack::sessions_svg(packed, &params).as_bytes())?;
    Ok(records)
}

/// Writes `OUT/pieces/<code>.stl` and `OUT/model.3mf` (as the config's
/// formats say), removes pieces of earlier builds that no longer exist, and
/// returns the pieces' report entries.
fn write_pieces(cfg: &Config, out: &Path, d: &landscaper_design::Designed) -> Result<Vec<PieceRecord>, Error> {
    use landscaper_model::config::Format;
    let write = |rel: &str, bytes: &[u8]| write_out(out, rel, bytes);
    let stl = cfg.output.formats.contains(&Format::Stl);
    let broken: std::collections::BTreeMap<&str, &str> =
        d.summary.not_manifold.iter().map(|s| (s.code.as_str(), s.reason.as_str())).collect();
    let printable = |p: &&landscaper_design::DesignedPiece| !broken.contains_key(p.code.as_str());
    // The pieces' files in parallel (they are independent), their records in order.
    let records: Vec<PieceRecord> = d
        .pieces
        .par_iter()
        .map(|piece| {
            let problem = broken.get(piece.code.as_str()).map(|r| format!("failed the mesh check: {r}"));
            if let Some(p) = &problem {
                tracing::warn!("piece {} is not written: {p}", piece.code);
            }
            let file = (stl && problem.is_none()).then(|| format!("pieces/{}.stl", piece.code));
            if let Some(f) = &file {
                write(f, &landscaper_design::stl::stl_bytes(&piece.solid, &piece.code))?;
            }
            Ok(PieceRecord {
                code: piece.code.clone(),
                layer: piece.layer.clone(),
                kind: piece.kind,
                material: piece.material.clone(),
                file,
                size_mm: piece.size_mm,
                triangles: piece.solid.triangles.len(),
                volume_mm3: piece.volume_mm3,
                label_mm: piece.label.as_ref().map(|l| l.height_mm),
                session: None,
                problem,
            })
        })
        .collect::<Result<_, Error>>()?;
    // Pieces of an earlier build with other codes would mislead: remove them.
    let current: std::collections::BTreeSet<String> =
        d.pieces.iter().filter(printable).map(|p| format!("{}.stl", p.code)).collect();
    remove_stale(&out.join("pieces"), &[".stl"], &current);
    if cfg.output.formats.contains(&Format::ThreeMf) {
        let objects: Vec<_> = d
            .pieces
            .iter()
            .filter(printable)
            .map(|p| (p.code.clone(), &p.solid, p.color, p.material.clone()))
            .collect();
        write("model.3mf", &landscaper_design::threemf::threemf_bytes(&objects))?;
    }
    for (what, list) in [("taller than the printer", &d.summary.too_tall), ("wider than the bed", &d.summary.too_wide)]
    {
        if !list.is_empty() {
            tracing::warn!("{} piece(s) {what}: {}", list.len(), list.join(", "));
        }
    }
    Ok(records)
}
