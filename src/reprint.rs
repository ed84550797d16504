//! `landscaper reprint`: new session files for some pieces of a finished
//! build (a print that failed, a piece that broke), packed from the cached
//! design output. Nothing is rebuilt: without a cached design for the
//! config as it is now, it says to build first.

use std::path::{Path, PathBuf};

use landscaper_design::Designed;
use landscaper_model::Config;
use landscaper_pack::Packed;
use serde::Serialize;

use crate::build::{open_store, Error};
use crate::pipeline::Pipeline;
use crate::report::SessionRecord;

/// What `OUT/reprint/reprint.json` holds.
#[derive(Debug, Serialize)]
pub struct Reprint {
    /// The codes asked for, in the order given.
    pub codes: Vec<String>,
    /// The new sessions (their files under `OUT/reprint/sessions/`).
    pub sessions: Vec<SessionRecord>,
    /// Pieces that could not be placed, and why (as in a build's report).
    pub unplaced: Vec<landscaper_pack::Unplaced>,
}

/// Packs the pieces `codes` of the model `cfg` describes into new sessions
/// under `out/reprint/` (the build's output directory), from the cache at
/// `cache_dir` (the default one if `None`). Returns what was written and
/// its directory.
pub fn reprint(
    cfg: &Config,
    codes: &[String],
    out: &Path,
    cache_dir: Option<&Path>,
    quiet: bool,
) -> Result<(Reprint, PathBuf), Error> {
    if codes.is_empty() {
        return Err(Error::Input("reprint: name at least one piece code (as in the file names, e.g. F12-C1R1)".into()));
    }
    let designed = cached_design(cfg, cache_dir)?;
    let subset = pick(&designed, codes)?;
    let params = crate::pipeline::pack_params(cfg);
    let progress = crate::progress::Progress::new("pack", quiet);
    let packed: Packed = landscaper_pack::pack(&subset, &params, &progress)
        .map_err(|e| Error::Internal(format!("reprint: pack: {e}")))?;
    progress.finish();
    let dir = out.join("reprint");
    crate::build::prepare_out(&dir)?;
    let sessions = crate::build::write_session_files(cfg, &dir, &subset, &packed)?;
    let reprint = Reprint { codes: codes.to_vec(), sessions, unplaced: packed.unplaced.clone() };
    let json = serde_json::to_string_pretty(&reprint).map_err(|e| Error::Internal(e.to_string()))?;
    crate::report::write_atomic(&dir.join("reprint.json"), json.as_bytes())
        .map_err(|e| Error::Internal(format!("{}: cannot write: {e}", dir.join("reprint.json").display())))?;
    Ok((reprint, dir))
}

/// The design output of `cfg` from the cache, or why there is none.
fn cached_design(cfg: &Config, cache_dir: Option<&Path>) -> Result<Designed, Error> {
    crate::build::check_inputs(cfg)?;
    let store = open_store(cache_dir)?;
    let mut p = Pipeline::new(cfg);
    let keys = p.dag.resolve()?;
    let key = keys.iter().find(|(n, _)| *n == p.design).map(|(_, k)| *k).expect("design is a stage");
    if store.summary("design", &key).is_none() {
        return Err(Error::Input(format!(
            "reprint: the cache at {} holds no design for {} as it is now: run `landscaper build {}` first (with \
             the same --cache-dir), or undo the config changes made since the build",
            store.root().display(),
            cfg.path.display(),
            cfg.path.display()
        )));
    }
    let run = p.dag.run_only(Some(&store), &[p.design], true)?;
    run.output::<Designed>(p.design).cloned().ok_or_else(|| Error::Internal("reprint: the design did not load".into()))
}

/// The pieces `codes` of `designed` (in its order), or which codes it does not have.
fn pick(designed: &Designed, codes: &[String]) -> Result<Designed, Error> {
    let unknown: Vec<&str> =
        codes.iter().filter(|c| !designed.pieces.iter().any(|p| &p.code == *c)).map(String::as_str).collect();
    if !unknown.is_empty() {
        return Err(Error::Input(format!(
            "reprint: no piece {} in this model (its {} codes are in report.json and assembly.png; codes are \
             case-sensitive)",
            unknown.join(", "),
            designed.pieces.len()
        )));
    }
    let pieces = designed.pieces.iter().filter(|p| codes.contains(&p.code)).cloned().collect();
    Ok(Designed { pieces, summary: designed.summary.clone() })
}
