//! The run report: `OUT/report.json` and the table printed to the terminal.

use std::io::Write;
use std::path::Path;

use serde::Serialize;

use crate::dag::{CacheState, StageRecord};

/// What `report.json` holds.
#[derive(Debug, Serialize)]
pub struct Report {
    /// The model's name.
    pub model: String,
    /// Landscaper's version.
    pub landscaper_version: &'static str,
    /// One entry per stage, in the order they run.
    pub stages: Vec<StageRecord>,
    /// One entry per printable piece.
    pub pieces: Vec<PieceRecord>,
}

/// A piece in `report.json`.
#[derive(Debug, Serialize)]
pub struct PieceRecord {
    /// Its code (also engraved on it, in a later issue).
    pub code: String,
    /// The layer (class name, or `base`).
    pub layer: String,
    /// The material it prints in.
    pub material: String,
    /// Its STL file, relative to the output directory.
    pub file: Option<String>,
    /// Extent in mm.
    pub size_mm: [f64; 3],
    /// Triangles of its mesh.
    pub triangles: usize,
    /// Volume in mm³.
    pub volume_mm3: f64,
    /// Why the piece has no file: it failed the mesh check (a known design
    /// defect being worked on); its solid is not written.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub problem: Option<String>,
}

impl Report {
    /// The table printed after a build.
    pub fn table(&self) -> String {
        let mut s = format!("{:<12} {:<5} {:<13} {:>9}  summary\n", "stage", "cache", "key", "seconds");
        for r in &self.stages {
            let cache = match r.cache {
                CacheState::Hit => "hit",
                CacheState::Miss => "miss",
            };
            let mut summary = r.summary.to_string();
            if summary.len() > 100 {
                let mut cut = 97;
                while !summary.is_char_boundary(cut) {
                    cut -= 1;
                }
                summary.truncate(cut);
                summary.push_str("...");
            }
            s.push_str(&format!("{:<12} {:<5} {:<13} {:>9.3}  {}\n", r.name, cache, &r.key[..12], r.seconds, summary));
        }
        s
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same
/// directory, then a rename, so no reader ever sees half a file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let mut tmp = tempfile::NamedTempFile::new_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}
