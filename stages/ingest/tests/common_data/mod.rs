//! Locating the shared real test data (`/work/shared/data` in the
//! development layout, `../shared/data` from the workspace root).

use std::path::{Path, PathBuf};

/// Root of the shared data directory.
pub fn data_root() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data")).to_path_buf()
}

/// The path of a data file relative to the data root, or `None` (after
/// printing "skipped: missing <path>") when it is missing. Under CI a
/// missing file is a test failure.
#[allow(dead_code)]
pub fn data_file(rel: &str) -> Option<PathBuf> {
    let p = data_root().join(rel);
    if p.is_file() {
        return Some(p);
    }
    landscaper_model::skip(&format!("missing test data {} (see ../shared/data/README.md)", p.display()));
    None
}
