//! Temporary files, named after the process that writes them
//! (`.tmp-<pid>-…`), so that a build can remove its own when interrupted and
//! sweep only orphans: files whose writer is gone, or older than an hour.
//! Builds sharing a folder or a cache never remove each other's files.

use std::fs;
use std::path::Path;
use std::time::Duration;

/// What every temporary file's name starts with.
pub(crate) const PREFIX: &str = ".tmp-";

/// A temporary file older than this is an orphan whoever wrote it.
pub(crate) const MAX_AGE: Duration = Duration::from_secs(3600);

/// The name prefix of this process's temporary files: `.tmp-<pid>-`.
pub fn own_prefix() -> String {
    format!("{PREFIX}{}-", std::process::id())
}

/// The writer's process id in a temporary file's name.
fn owner(name: &str) -> Option<u32> {
    name.strip_prefix(PREFIX)?.split('-').next()?.parse().ok()
}

/// Whether process `pid` is running, if this system can tell.
fn alive(pid: u32) -> Option<bool> {
    let proc = Path::new("/proc");
    proc.join("self").exists().then(|| proc.join(pid.to_string()).exists())
}

/// Whether the file `name` with metadata `meta` is a temporary file nobody
/// will finish: its writer is not running, or it is older than [`MAX_AGE`].
/// This process's own files are never orphans.
pub(crate) fn is_orphan(name: &str, meta: &fs::Metadata) -> bool {
    if !name.starts_with(PREFIX) || !meta.is_file() {
        return false;
    }
    let pid = owner(name);
    if pid == Some(std::process::id()) {
        return false;
    }
    let old = meta.modified().ok().and_then(|t| t.elapsed().ok()).is_some_and(|age| age > MAX_AGE);
    old || pid.and_then(alive) == Some(false)
}

/// Removes the temporary files in `dir` and its subfolders for which `pick`
/// holds; returns (files, bytes) removed. Unreadable folders are skipped.
fn remove_where(dir: &Path, pick: &dyn Fn(&str, &fs::Metadata) -> bool) -> (u64, u64) {
    let (mut n, mut bytes) = (0, 0);
    let Ok(rd) = fs::read_dir(dir) else { return (0, 0) };
    for e in rd.filter_map(|e| e.ok()) {
        let Ok(meta) = e.metadata() else { continue };
        let name = e.file_name().to_string_lossy().into_owned();
        if meta.is_dir() {
            let (a, b) = remove_where(&e.path(), pick);
            n += a;
            bytes += b;
        } else if pick(&name, &meta) && fs::remove_file(e.path()).is_ok() {
            n += 1;
            bytes += meta.len();
        }
    }
    (n, bytes)
}

/// Removes the orphaned temporary files under `dir`; returns (files, bytes).
pub fn sweep_orphans(dir: &Path) -> (u64, u64) {
    remove_where(dir, &is_orphan)
}

/// Removes this process's own temporary files under `dir` (when it is
/// interrupted); returns (files, bytes).
pub fn remove_own(dir: &Path) -> (u64, u64) {
    let own = own_prefix();
    remove_where(dir, &|name, _| name.starts_with(&own))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orphans_are_files_of_dead_writers() {
        let d = tempfile::tempdir().unwrap();
        let sub = d.path().join("sessions");
        fs::create_dir(&sub).unwrap();
        // No process has this id on Linux (pid_max is at most 2^22).
        let dead = sub.join(".tmp-4294967290-abc");
        let mine = sub.join(format!("{}x", own_prefix()));
        let other = sub.join(format!(".tmp-{}-y", std::os::unix::process::parent_id()));
        let plain = sub.join("01-base.stl");
        for f in [&dead, &mine, &other, &plain] {
            fs::write(f, b"1234").unwrap();
        }
        let meta = |p: &Path| fs::metadata(p).unwrap();
        assert!(is_orphan(".tmp-4294967290-abc", &meta(&dead)));
        assert!(!is_orphan(&mine.file_name().unwrap().to_string_lossy(), &meta(&mine)));
        assert_eq!(sweep_orphans(d.path()), (1, 4));
        assert!(!dead.exists() && mine.exists() && other.exists() && plain.exists());
        assert_eq!(remove_own(d.path()), (1, 4));
        assert!(!mine.exists() && other.exists() && plain.exists());
    }
}
