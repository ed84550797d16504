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
    /// The print sessions, one material each.
    pub sessions: Vec<SessionRecord>,
    /// Pieces in no session, and why: with any, the build is incomplete
    /// (exit 3 unless `--allow-incomplete`).
    pub unplaced: Vec<landscaper_pack::Unplaced>,
    /// What was left out on purpose, per layer: too thin, too small, crumbs.
    pub removed: Vec<Removed>,
    /// Sums over the sessions.
    pub totals: Totals,
    /// Per material in the order to print (the base first): its sessions,
    /// the filament it takes and the filament to buy.
    pub materials: Vec<landscaper_pack::MaterialCount>,
    /// The longest session allowed (`pack.max_session_hours`).
    pub max_session_hours: f64,
    /// Pieces that alone print longer than that: each is a session of its own.
    pub long_pieces: Vec<String>,
}

/// What a layer lost on purpose (not a failure: the build says so and
/// exits 0).
#[derive(Debug, Default, Serialize)]
pub struct Removed {
    /// The layer.
    pub layer: String,
    /// Parts narrower than the layer's minimum printed width plus its
    /// clearance (necks, slivers), and their area (mm²).
    pub thin_parts: usize,
    /// See `thin_parts`.
    pub thin_mm2: f64,
    /// Features smaller than `segmentation.min_printable_area_mm2`.
    pub small_features: usize,
    /// Thin or small parts given to the neighbouring layer they shared the
    /// longest boundary with (not lost from the model), and their area (mm²).
    pub merged_parts: usize,
    /// See `merged_parts`.
    pub merged_mm2: f64,
    /// Whole pieces that were crumbs (nothing printable left after the
    /// offset), islands of kept pieces dropped as crumbs, and the area
    /// (mm², before the offset) of all of them.
    pub crumb_pieces: usize,
    /// See `crumb_pieces`.
    pub crumb_islands: usize,
    /// See `crumb_pieces`.
    pub crumb_mm2: f64,
}

impl Removed {
    fn is_empty(&self) -> bool {
        self.thin_parts + self.small_features + self.crumb_pieces + self.crumb_islands + self.merged_parts == 0
    }
}

/// A print session in `report.json`.
#[derive(Debug, Serialize)]
pub struct SessionRecord {
    /// 1, 2, …: the order to print in.
    pub index: usize,
    /// Its one material.
    pub material: String,
    /// Its 3MF plate, relative to the output directory (an STL beside it).
    pub file: String,
    /// The codes of its pieces.
    pub pieces: Vec<String>,
    /// Filament (g of PLA).
    pub filament_g: f64,
    /// Estimated print time (minutes).
    pub print_minutes: f64,
    /// Fraction of the bed covered by the pieces' footprints.
    pub bed_fill: f64,
}

/// Sums over all sessions.
#[derive(Debug, Serialize)]
pub struct Totals {
    /// Printable pieces.
    pub pieces: usize,
    /// Print sessions.
    pub sessions: usize,
    /// Sessions saved against printing one piece per session (fraction).
    pub session_reduction: f64,
    /// Filament (g of PLA).
    pub filament_g: f64,
    /// Filament (m of 1.75 mm).
    pub filament_m: f64,
    /// Estimated print time (minutes), setup of each session included.
    pub print_minutes: f64,
    /// Shells on pillars against the solid base pieces they replace
    /// (filament and time of each piece alone), if any piece is a shell.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shells: Option<landscaper_pack::ShellSavings>,
}

/// A piece in `report.json`.
#[derive(Debug, Serialize)]
pub struct PieceRecord {
    /// Its code (engraved into its bottom where it fits; see `label_mm`).
    pub code: String,
    /// The layer (class name, or `base`).
    pub layer: String,
    /// `solid`, `shell` (a base piece printed as a thin shell) or `pillar`
    /// (carrying a shell; printed lying down).
    pub kind: landscaper_design::PieceKind,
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
    /// Letter height (mm) of the code engraved into its bottom, if it is.
    pub label_mm: Option<f64>,
    /// The print session it is in.
    pub session: Option<usize>,
    /// Why the piece has no file: it failed the mesh check; its solid is not
    /// written.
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
            let summary = brief(r.name, &r.summary);
            s.push_str(&format!("{:<12} {:<5} {:<13} {:>9.3}  {}\n", r.name, cache, &r.key[..12], r.seconds, summary));
        }
        let t = &self.totals;
        s.push_str(&format!(
            "model: {} pieces in {} print sessions, {:.2} kg of filament, {:.1} h of printing\n",
            t.pieces,
            t.sessions,
            t.filament_g / 1000.0,
            t.print_minutes / 60.0
        ));
        self.push_materials(&mut s);
        if self.removed.iter().any(|r| !r.is_empty()) {
            s.push_str("left out as too thin or small (report.json has each), or given to a neighbouring layer:\n");
        }
        for r in self.removed.iter().filter(|r| !r.is_empty()) {
            let mut parts = Vec::new();
            let mut add = |n: usize, what: &str, mm2: Option<f64>| {
                if n > 0 {
                    let area = mm2.map(|a| format!(" ({a:.1} mm²)")).unwrap_or_default();
                    parts.push(format!("{n} {what}{area}"));
                }
            };
            add(r.thin_parts, "thin part(s)", Some(r.thin_mm2));
            add(r.small_features, "small feature(s)", None);
            add(r.crumb_pieces + r.crumb_islands, "crumb(s)", Some(r.crumb_mm2));
            add(r.merged_parts, "part(s) given to neighbouring layers", Some(r.merged_mm2));
            s.push_str(&format!("  {}: {}\n", r.layer, parts.join(", ")));
        }
        if !self.unplaced.is_empty() {
            s.push_str(&format!("INCOMPLETE: {} piece(s) in no print session (see stderr):", self.unplaced.len()));
            for u in &self.unplaced {
                s.push_str(&format!(" {}", u.code));
            }
            s.push('\n');
        }
        if let Some(sh) = &self.totals.shells {
            s.push_str(&format!(
                "shells on pillars: {} shells, {} pillars: {:.0} g and {:.1} h of printing, against {:.0} g and \
                 {:.1} h for solid base pieces (saves {:.0} g, {:.1} h)\n",
                sh.shells,
                sh.pillars,
                sh.shelled_g,
                sh.shelled_minutes / 60.0,
                sh.solid_g,
                sh.solid_minutes / 60.0,
                sh.solid_g - sh.shelled_g,
                (sh.solid_minutes - sh.shelled_minutes) / 60.0
            ));
        }
        s.push_str(
            "open first: preview.png (the model), assembly.png (where each piece goes), sessions/ (the plates)\n",
        );
        s
    }

    /// Per material its sessions, filament (to buy) and hours; the pieces
    /// longer than a session alone.
    fn push_materials(&self, s: &mut String) {
        for m in &self.materials {
            let last = m.first_session + m.sessions.saturating_sub(1);
            let which = match m.sessions {
                1 => format!("session {last}"),
                _ => format!("sessions {}–{last}", m.first_session),
            };
            s.push_str(&format!(
                "  {}: {which}, {:.2} kg (buy {:.1} kg), {:.1} h\n",
                m.material,
                m.filament_g / 1000.0,
                m.buy_kg,
                m.print_minutes / 60.0
            ));
        }
        if !self.long_pieces.is_empty() {
            s.push_str(&format!(
                "longer than {} h alone, each in a session of its own: {}\n",
                self.max_session_hours,
                self.long_pieces.join(" ")
            ));
        }
    }
}

/// A stage's figures in a few words, for the closing table (report.json
/// has them all).
fn brief(stage: &str, s: &serde_json::Value) -> String {
    let n = |v: &serde_json::Value| v.as_f64().unwrap_or(0.0);
    let count = |v: &serde_json::Value| v.as_array().map_or(0, Vec::len);
    match stage {
        "ingest" => format!(
            "{} × {} mm from a {} × {} DEM, {} OSM features kept",
            n(&s["model_size_mm"][0]).round(),
            n(&s["model_size_mm"][1]).round(),
            s["dem_size"][0],
            s["dem_size"][1],
            s["osm"]["kept"].as_u64().unwrap_or(0)
        ),
        "triangulate" => format!(
            "{} triangles, within {:.3} mm of the DEM",
            s["triangles"].as_u64().unwrap_or(0),
            n(&s["max_error_mm"])
        ),
        "mark" => format!(
            "{} classes over {} triangles, {} overlaps decided by priority",
            count(&s["classes"]),
            s["triangles"].as_u64().unwrap_or(0),
            s["overlaps_by_priority"].as_u64().unwrap_or(0)
        ),
        "segment" => format!(
            "{} layers cut on {:.0} mm cells into {} pieces",
            count(&s["layers"]),
            n(&s["cell_mm"]),
            count(&s["pieces"])
        ),
        "forests" => format!(
            "{} forests, {} paths and {} areas to keep clear of",
            s["forests"].as_u64().unwrap_or(0),
            s["clear_lines"].as_u64().unwrap_or(0),
            s["clear_areas"].as_u64().unwrap_or(0)
        ),
        "vegetation" => format!(
            "{} trees of {} simulated in {} steps, crowns {:.2} mm on average",
            s["trees"].as_u64().unwrap_or(0),
            s["simulated"].as_u64().unwrap_or(0),
            s["steps"].as_u64().unwrap_or(0),
            n(&s["mean_crown_mm"])
        ),
        "buildings" => format!("{} building footprints", s["footprints"].as_u64().unwrap_or(0)),
        "roofs" => {
            let shapes = s["by_shape"].as_object().map_or(String::new(), |m| {
                m.iter().map(|(k, v)| format!("{} {k}", v.as_u64().unwrap_or(0))).collect::<Vec<_>>().join(", ")
            });
            let fell = s["ridge_fallbacks"].as_u64().unwrap_or(0) + s["flat_fallbacks"].as_u64().unwrap_or(0);
            format!("{} roofs ({shapes}), {fell} fallbacks", s["buildings"].as_u64().unwrap_or(0))
        }
        "design" => {
            let per_layer = s["pieces_per_layer"].as_object();
            let pieces: u64 = per_layer.map_or(0, |m| m.values().filter_map(|v| v.as_u64()).sum());
            let trees = match s["trees"].as_u64().unwrap_or(0) {
                0 => String::new(),
                t => format!(", {t} trees"),
            };
            format!("{pieces} solids, {} triangles{trees}", s["triangles"].as_u64().unwrap_or(0))
        }
        "pack" => format!(
            "{} print sessions for {} pieces",
            s["sessions"].as_u64().unwrap_or(0),
            s["pieces"].as_u64().unwrap_or(0)
        ),
        _ => String::new(),
    }
}

/// Writes `bytes` to `path` atomically: a temporary file in the same
/// directory, then a rename, so no reader ever sees half a file. A file that
/// already holds exactly `bytes` is left alone (a warm rebuild rewrites
/// nothing, and tools that watch modification times see no change).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if std::fs::metadata(path).is_ok_and(|m| m.len() == bytes.len() as u64)
        && std::fs::read(path).is_ok_and(|old| old == bytes)
    {
        return Ok(());
    }
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let mut builder = tempfile::Builder::new();
    let prefix = landscaper_cache::tmp::own_prefix();
    builder.prefix(&prefix);
    // Readable by others as the umask allows, like any file the user writes
    // (a temporary file is otherwise private).
    #[cfg(unix)]
    builder.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    let mut tmp = builder.tempfile_in(dir)?;
    tmp.write_all(bytes)?;
    tmp.as_file().sync_all()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}
