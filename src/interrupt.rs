//! Ctrl-C and SIGTERM during a build: the build's own temporary files are
//! removed from the folders it writes to (its output and the cache), then
//! the process exits 130. Files of other builds are left alone; `kill -9`
//! leaves orphans, which the next build or `cache gc` sweeps
//! ([`landscaper_cache::tmp`]).

use std::path::PathBuf;
use std::sync::{Mutex, OnceLock};

static DIRS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static INSTALLED: OnceLock<bool> = OnceLock::new();

/// Watches `dir`: on an interrupt, this process's temporary files under it
/// are removed. The handler is installed on the first call.
pub fn watch(dir: PathBuf) {
    INSTALLED.get_or_init(|| ctrlc::set_handler(on_interrupt).is_ok());
    if let Ok(mut dirs) = DIRS.lock() {
        if !dirs.contains(&dir) {
            dirs.push(dir);
        }
    }
}

fn on_interrupt() {
    let mut removed = 0;
    if let Ok(dirs) = DIRS.lock() {
        for d in dirs.iter() {
            removed += landscaper_cache::tmp::remove_own(d).0;
        }
    }
    eprintln!("interrupted: stopped; removed {removed} temporary file(s); finished files are complete");
    std::process::exit(130);
}
