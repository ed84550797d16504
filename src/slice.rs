//! `landscaper slice`: PrusaSlicer's estimate of every session file of a
//! finished build, against the build's own (`report.json`), so a user can
//! see how far to trust the filament and time the build gives before
//! buying filament or planning nights of printing.

use std::path::{Path, PathBuf};

use landscaper_model::Config;
use landscaper_pack::slicer::{compare, Comparison};

use crate::build::Error;
use crate::report::write_atomic;

/// The sessions `report.json` in `out` lists: (file, our grams, our minutes).
fn sessions(out: &Path) -> Result<Vec<(PathBuf, f64, f64)>, Error> {
    let path = out.join("report.json");
    let bad =
        |why: String| Error::Input(format!("{}: {why}; build the model first (`landscaper build`)", path.display()));
    let text = std::fs::read_to_string(&path).map_err(|e| bad(e.to_string()))?;
    let report: serde_json::Value = serde_json::from_str(&text).map_err(|e| bad(format!("not a build report: {e}")))?;
    let list = report["sessions"].as_array().ok_or_else(|| bad("no `sessions` in it".into()))?;
    let mut out_list = Vec::with_capacity(list.len());
    for s in list {
        let num = |k: &str| s[k].as_f64().ok_or_else(|| bad(format!("a session has no `{k}`")));
        let file = s["file"].as_str().ok_or_else(|| bad("a session has no `file`".into()))?;
        let file = out.join(file);
        if !file.is_file() {
            return Err(bad(format!("its session file {} is missing", file.display())));
        }
        out_list.push((file, num("filament_g")?, num("print_minutes")?));
    }
    if out_list.is_empty() {
        return Err(bad("the build has no sessions".into()));
    }
    Ok(out_list)
}

/// Slices every session of the build of `cfg` in `out` with the printer and
/// print settings of `cfg`, writes `OUT/slicer.json` (per session: ours and
/// PrusaSlicer's filament and time) and returns the comparisons.
pub fn slice(cfg: &Config, out: &Path) -> Result<Vec<Comparison>, Error> {
    let sessions = sessions(out)?;
    let scratch = tempfile::tempdir().map_err(|e| Error::Internal(format!("cannot make a temporary folder: {e}")))?;
    let cmp = compare(&sessions, scratch.path(), &crate::pipeline::pack_params(cfg))
        .map_err(|e| Error::Internal(format!("slicing the sessions in {} failed: {e}", out.display())))?;
    let rows: Vec<serde_json::Value> = cmp
        .iter()
        .map(|c| {
            serde_json::json!({
                "session": c.session,
                "ours": { "filament_g": c.ours.0, "print_minutes": c.ours.1 },
                "prusa_slicer": { "filament_g": c.slicer.0, "print_minutes": c.slicer.1 },
            })
        })
        .collect();
    let json = serde_json::to_vec_pretty(&serde_json::json!({ "sessions": rows }))
        .map_err(|e| Error::Internal(e.to_string()))?;
    let path = out.join("slicer.json");
    write_atomic(&path, &json).map_err(|e| Error::Internal(format!("{}: cannot write: {e}", path.display())))?;
    Ok(cmp)
}

/// The totals line of a comparison table: all sessions' filament and time,
/// ours against PrusaSlicer's.
pub fn totals(cmp: &[Comparison]) -> String {
    let sum = |f: fn(&Comparison) -> f64| cmp.iter().map(f).sum::<f64>();
    let (og, ot, sg, st) = (sum(|c| c.ours.0), sum(|c| c.ours.1), sum(|c| c.slicer.0), sum(|c| c.slicer.1));
    format!(
        "{:>16}: ours {og:8.1} g {ot:8.1} min, PrusaSlicer {sg:8.1} g {st:8.1} min ({:+4.0} %, {:+4.0} %)",
        "all sessions",
        100.0 * (og / sg - 1.0),
        100.0 * (ot / st - 1.0)
    )
}
