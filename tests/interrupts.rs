//! Builds that are interrupted (SIGTERM, SIGINT) or killed (`kill -9`) at
//! points across the demo's build leave no temporary file once the next
//! build has run, and that build's outputs are those of a clean build; an
//! output folder that cannot be written is found before anything is built;
//! outputs follow the umask.

mod common;

use common::{files, temporaries};

use std::os::unix::fs::PermissionsExt;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Duration;

/// Starts the demo build into `out` with cache `cache`, sends `signal` after
/// `after`, and returns the exit code (`None` if killed by the signal).
fn interrupt(out: &Path, cache: &Path, signal: &str, after: Duration) -> Option<i32> {
    let mut child = Command::new(env!("CARGO_BIN_EXE_landscaper"))
        .args(["demo", "-q", "--out", out.to_str().unwrap(), "--cache-dir", cache.to_str().unwrap()])
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(after);
    let _ = Command::new("kill").args([signal, &child.id().to_string()]).status();
    child.wait().unwrap().code()
}

#[test]
fn interrupted_and_killed_builds_leave_nothing_behind() {
    let dir = tempfile::tempdir().unwrap();
    let clean = dir.path().join("clean");
    let o = Command::new("sh")
        .arg("-c")
        .arg(format!(
            "umask 022; exec {} demo -q --no-cache --out {}",
            env!("CARGO_BIN_EXE_landscaper"),
            clean.display()
        ))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", common::stderr(&o));
    let mode = std::fs::metadata(clean.join("report.json")).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o644, "outputs follow the umask (022)");
    let want = files(&clean);
    let (out, cache) = (dir.path().join("out"), dir.path().join("cache"));
    // 24 points across a cold build (the cache fills as they go, so later
    // ones land in the output phase): 20 `kill -9`, 2 SIGTERM, 2 SIGINT.
    for k in 0..24u64 {
        let signal = match k % 6 {
            5 if k % 12 == 5 => "-TERM",
            5 => "-INT",
            _ => "-KILL",
        };
        let code = interrupt(&out, &cache, signal, Duration::from_millis(150 + 330 * k));
        if signal != "-KILL" {
            assert!(matches!(code, Some(130) | Some(0)), "{signal} at point {k}: exit {code:?}");
            if code == Some(130) {
                assert_eq!(temporaries(&out), Vec::<String>::new(), "{signal} at point {k} left temporary files");
            }
        }
    }
    let o = common::landscaper(&["demo", "-q", "--out", out.to_str().unwrap(), "--cache-dir", cache.to_str().unwrap()]);
    assert!(o.status.success(), "{}", common::stderr(&o));
    assert_eq!(temporaries(&out), Vec::<String>::new());
    assert_eq!(temporaries(&cache), Vec::<String>::new());
    let got = files(&out);
    assert_eq!(got.keys().collect::<Vec<_>>(), want.keys().collect::<Vec<_>>());
    for (rel, bytes) in &want {
        assert!(got[rel] == *bytes, "{rel} differs from a clean build's");
    }
}

#[test]
fn an_output_folder_that_cannot_be_written_is_found_first() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a-file");
    std::fs::write(&file, b"x").unwrap();
    let o = common::landscaper(&["demo", "-q", "--out", file.to_str().unwrap(), "--no-cache"]);
    let err = common::stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("is a file, not a folder") && err.contains("choose another --out"), "{err}");
    assert_eq!(std::fs::read(&file).unwrap(), b"x");
}
