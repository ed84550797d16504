//! Bad inputs and faults, one table: broken input files (empty, truncated,
//! garbage: GeoTIFF, OSM XML, OSM PBF), damaged cache blobs (a flipped byte,
//! truncated, padded, empty), an unusable or read-only cache, an output folder that is a
//! file or runs out of room, and leftovers of killed builds. Each case gives
//! its exit code and a message naming what is wrong, never a panic, leaves
//! no temporary file behind, and the next build (or the build itself, where
//! it succeeds despite the fault) is byte-identical to a clean one; a build
//! that fails writes nothing, or the next build is run and compared. Two
//! builds at once on one cache both succeed.

mod common;

use std::collections::BTreeMap;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{files, stderr, temporaries};

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().map(|e| e.unwrap()) {
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &to.join(e.file_name()));
        } else {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

/// What every case shares: the demo's inputs, a clean build's files and a
/// cache a build has filled.
struct Ctx {
    inputs: PathBuf,
    cache: PathBuf,
    want: BTreeMap<String, Vec<u8>>,
}

/// Where one case runs: its folder, its output folder and its cache.
struct Case {
    dir: PathBuf,
    out: PathBuf,
    cache: PathBuf,
}

impl Case {
    /// `landscaper build` of `config` into the case's out and cache, under
    /// `sh`: `prefix` runs the binary ([`exec`], after a file size limit, or
    /// as another user).
    fn build(&self, config: &Path, prefix: &str) -> Output {
        let cmd = format!("{prefix} build {:?} --out {:?} --cache-dir {:?}", config, self.out, self.cache);
        Command::new("sh").arg("-c").arg(cmd).env("NO_COLOR", "1").output().unwrap()
    }

    /// A copy of the demo's inputs with `file` replaced by `bytes`; the config.
    fn inputs_with(&self, ctx: &Ctx, file: &str, bytes: &[u8]) -> PathBuf {
        let dir = self.dir.join("input");
        copy_dir(&ctx.inputs, &dir);
        std::fs::write(dir.join(file), bytes).unwrap();
        dir.join("demo.json")
    }

    /// A config reading the demo's DEM and the OSM file `osm` (written into the case).
    fn osm_config(&self, ctx: &Ctx, name: &str, osm: &[u8]) -> PathBuf {
        let dir = self.dir.join("input");
        copy_dir(&ctx.inputs, &dir);
        std::fs::write(dir.join(name), osm).unwrap();
        let text =
            std::fs::read_to_string(dir.join("demo.json")).unwrap().replace("\"demo.osm\"", &format!("{name:?}"));
        std::fs::write(dir.join("broken.json"), text).unwrap();
        dir.join("broken.json")
    }

    /// The case's cache: a copy of the filled one, `damage` applied to the
    /// blob of `stage`.
    fn damaged_cache(&self, ctx: &Ctx, stage: &str, damage: fn(&mut Vec<u8>)) {
        copy_dir(&ctx.cache, &self.cache);
        let dir = self.cache.join("v1").join(stage);
        let blob = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.extension().is_some_and(|e| e == "blob"));
        let blob = blob.unwrap_or_else(|| panic!("no {stage} blob in {}", dir.display()));
        let mut bytes = std::fs::read(&blob).unwrap();
        damage(&mut bytes);
        std::fs::write(&blob, bytes).unwrap();
    }
}

/// One row: how to set the case up, the exit code and what stderr must say.
struct Row {
    name: &'static str,
    setup: Setup,
    code: i32,
    says: &'static [&'static str],
}

/// Runs the binary under test.
fn exec() -> String {
    format!("exec {:?}", env!("CARGO_BIN_EXE_landscaper"))
}

fn demo_config(ctx: &Ctx) -> PathBuf {
    ctx.inputs.join("demo.json")
}

fn osm_pbf(ctx: &Ctx) -> Vec<u8> {
    let pbf = ctx.inputs.parent().unwrap().join("demo.osm.pbf");
    if !pbf.exists() {
        let o =
            Command::new("osmium").arg("cat").arg(ctx.inputs.join("demo.osm")).arg("-o").arg(&pbf).output().unwrap();
        assert!(o.status.success(), "osmium cat: {}", String::from_utf8_lossy(&o.stderr));
    }
    std::fs::read(pbf).unwrap()
}

const DEM: &str = "demo_dem.tif";
const OSM: &str = "demo.osm";

/// How a row sets its case up.
enum Setup {
    /// The demo's input `file` replaced by what the function makes of it.
    Input(&'static str, fn(Vec<u8>) -> Vec<u8>),
    /// The demo's OSM data as PBF (osmium), then damaged by the function.
    Pbf(fn(Vec<u8>) -> Vec<u8>),
    /// The filled cache, with the blob of a stage damaged.
    Blob(&'static str, fn(&mut Vec<u8>)),
    /// Anything else: the config to build and the command prefix.
    Other(fn(&Ctx, &Case) -> (PathBuf, String)),
}

impl Setup {
    fn apply(&self, x: &Ctx, c: &Case) -> (PathBuf, String) {
        match self {
            Setup::Input(file, f) => (c.inputs_with(x, file, &f(std::fs::read(x.inputs.join(file)).unwrap())), exec()),
            Setup::Pbf(f) => (c.osm_config(x, "demo.osm.pbf", &f(osm_pbf(x))), exec()),
            Setup::Blob(stage, damage) => {
                c.damaged_cache(x, stage, *damage);
                (demo_config(x), exec())
            }
            Setup::Other(f) => f(x, c),
        }
    }
}

fn half(mut b: Vec<u8>) -> Vec<u8> {
    b.truncate(b.len() / 2);
    b
}

fn rows() -> Vec<Row> {
    use Setup::{Blob, Input, Other, Pbf};
    let row = |name, setup, code, says| Row { name, setup, code, says };
    let recomputed: &'static [&'static str] = &["cache blob", "recomputing"];
    vec![
        row("empty DEM", Input(DEM, |_| Vec::new()), 2, &[DEM, "empty"]),
        row("truncated DEM", Input(DEM, half), 2, &[DEM]),
        row("garbage DEM", Input(DEM, |_| b"this is not a GeoTIFF at all, only text".to_vec()), 2, &[DEM]),
        row("empty OSM XML", Input(OSM, |_| Vec::new()), 2, &[OSM, "empty"]),
        row("truncated OSM XML", Input(OSM, half), 2, &[OSM, "malformed OSM XML", "downloaded completely"]),
        row("garbage OSM XML", Input(OSM, |_| b"<osm><node id='1' lat='x' lon='y'/></osm>".to_vec()), 2, &[OSM]),
        row("truncated OSM PBF", Pbf(half), 2, &["demo.osm.pbf"]),
        row("garbage OSM PBF", Pbf(|_| vec![0, 0, 0, 13, 0xff, 0xfe, 1, 2, 3, 4, 5, 6, 7, 8]), 2, &["demo.osm.pbf"]),
        row(
            "a flipped byte in a cache blob",
            Blob("pack", |b| {
                let i = b.len() / 2;
                b[i] ^= 0x5a
            }),
            0,
            recomputed,
        ),
        row("a truncated cache blob", Blob("segment", |b| b.truncate(b.len() / 3)), 0, recomputed),
        row("a padded cache blob", Blob("design", |b| b.extend_from_slice(&[0; 17])), 0, recomputed),
        row("an empty cache blob", Blob("triangulate", Vec::clear), 0, recomputed),
        Row {
            name: "a cache folder that is a file",
            setup: Other(|x, c| {
                std::fs::write(&c.cache, b"x").unwrap();
                (demo_config(x), exec())
            }),
            code: 1,
            says: &["cannot create the cache directory", "--no-cache"],
        },
        Row {
            // Root ignores permissions: it builds as nobody then.
            name: "a read-only cache",
            setup: Other(|x, c| {
                std::fs::create_dir_all(c.cache.join("v1")).unwrap();
                for d in [&c.dir, &x.inputs.parent().unwrap().to_path_buf()] {
                    std::fs::set_permissions(d, std::fs::Permissions::from_mode(0o777)).unwrap();
                }
                for d in [c.cache.join("v1"), c.cache.clone()] {
                    std::fs::set_permissions(d, std::fs::Permissions::from_mode(0o555)).unwrap();
                }
                if Command::new("id").arg("-u").output().unwrap().stdout != b"0\n" {
                    return (demo_config(x), exec());
                }
                // A copy of the binary, where nobody can run it.
                let bin = c.dir.join("landscaper");
                std::fs::copy(env!("CARGO_BIN_EXE_landscaper"), &bin).unwrap();
                (demo_config(x), format!("exec setpriv --reuid=65534 --regid=65534 --clear-groups {bin:?}"))
            }),
            code: 0,
            says: &["could not store the output", "Permission denied", "without the cache"],
        },
        Row {
            name: "an output folder that is a file",
            setup: Other(|x, c| {
                std::fs::write(&c.out, b"x").unwrap();
                (demo_config(x), exec())
            }),
            code: 2,
            says: &["is a file, not a folder", "choose another --out"],
        },
        Row {
            // A file size limit stands in for a full disk: writes fail part way.
            name: "an output folder that runs out of room",
            setup: Other(|x, c| {
                copy_dir(&x.cache, &c.cache);
                (demo_config(x), format!("trap '' XFSZ; ulimit -f 400; {}", exec()))
            }),
            code: 1,
            says: &["cannot write", "File too large", "free some space"],
        },
        Row {
            name: "temporary files of a killed build",
            setup: Other(|x, c| {
                copy_dir(&x.cache, &c.cache);
                std::fs::create_dir_all(c.out.join("sessions")).unwrap();
                // No process has pid 999999999 (above Linux's pid_max): the writer is gone.
                std::fs::write(c.out.join("sessions/.tmp-999999999-abc"), b"half a file").unwrap();
                std::fs::write(c.cache.join("v1/pack/.tmp-999999999-0123456789ab-0"), b"half a blob").unwrap();
                (demo_config(x), exec())
            }),
            code: 0,
            says: &[],
        },
    ]
}

#[test]
fn every_fault_gives_its_code_and_message_and_leaves_nothing_behind() {
    if !common::tool("osmium") {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let inputs = dir.path().join("inputs");
    landscaper::demo::write_inputs(&inputs).unwrap();
    let clean =
        Case { dir: dir.path().join("clean"), out: dir.path().join("clean/out"), cache: dir.path().join("cache") };
    let o = clean.build(&inputs.join("demo.json"), &exec());
    assert!(o.status.success(), "{}", stderr(&o));
    let ctx = Ctx { want: files(&clean.out), inputs, cache: clean.cache };
    let mut failures = Vec::new();
    for (i, row) in rows().into_iter().enumerate() {
        let d = dir.path().join(format!("case{i}"));
        std::fs::create_dir_all(&d).unwrap();
        let case = Case { out: d.join("out"), cache: d.join("cache"), dir: d };
        let (config, prefix) = row.setup.apply(&ctx, &case);
        let o = case.build(&config, &prefix);
        if case.cache.is_dir() {
            // (a read-only cache becomes removable again)
            for d in [case.cache.clone(), case.cache.join("v1")].iter().filter(|d| d.is_dir()) {
                std::fs::set_permissions(d, std::fs::Permissions::from_mode(0o755)).unwrap();
            }
        }
        let err = stderr(&o);
        let mut fail = |what: String| failures.push(format!("{}: {what}\n{err}", row.name));
        if o.status.code() != Some(row.code) {
            fail(format!("exit {:?}, not {}", o.status.code(), row.code));
        }
        if err.contains("panicked") {
            fail("panicked".into());
        }
        for s in row.says.iter().filter(|s| !err.contains(**s)) {
            fail(format!("stderr does not say {s:?}"));
        }
        let left: Vec<String> = [&case.out, &case.cache].iter().flat_map(|d| temporaries(d)).collect();
        if !left.is_empty() {
            fail(format!("left {left:?}"));
        }
        // The next build, with the demo's own inputs, as a clean one (a
        // build that succeeded despite the fault is compared itself).
        // A failed build that wrote nothing leaves the next one a clean start.
        let wrote = case.out.is_dir() && !files(&case.out).is_empty();
        if row.code != 0 && !wrote {
            continue;
        }
        if row.code != 0 {
            for p in [&case.out, &case.cache] {
                if p.is_file() {
                    std::fs::remove_file(p).unwrap();
                }
            }
            let o = case.build(&demo_config(&ctx), &exec());
            if !o.status.success() {
                failures.push(format!("{}: the next build failed: {}", row.name, stderr(&o)));
                continue;
            }
        }
        let got = files(&case.out);
        let differ: Vec<&String> =
            ctx.want.iter().filter(|(rel, bytes)| got.get(*rel) != Some(bytes)).map(|(rel, _)| rel).collect();
        if !differ.is_empty() || got.len() != ctx.want.len() {
            failures.push(format!("{}: the next build differs from a clean one in {differ:?}", row.name));
        }
        if !temporaries(&case.out).is_empty() || !temporaries(&case.cache).is_empty() {
            failures.push(format!("{}: temporary files after the next build", row.name));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// Two builds of one model at once, on one cache, into two folders: both
/// finish, and both have a clean build's files.
#[test]
fn two_builds_at_once_on_one_cache() {
    let dir = tempfile::tempdir().unwrap();
    let config = landscaper::demo::write_inputs(&dir.path().join("inputs")).unwrap();
    let clean = Case { dir: dir.path().join("c"), out: dir.path().join("c/out"), cache: dir.path().join("c/cache") };
    let o = Command::new(env!("CARGO_BIN_EXE_landscaper"))
        .args(["build", "-q", "--no-cache", "--out"])
        .arg(&clean.out)
        .arg(&config)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    let want = files(&clean.out);
    let cache = dir.path().join("shared-cache");
    let start = |out: &Path| {
        Command::new(env!("CARGO_BIN_EXE_landscaper"))
            .args(["build", "-q", "--out"])
            .arg(out)
            .arg("--cache-dir")
            .arg(&cache)
            .arg(&config)
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let (pa, pb) = (start(&a), start(&b));
    for (p, out) in [(pa, &a), (pb, &b)] {
        let o = p.wait_with_output().unwrap();
        assert!(o.status.success(), "{}: {}", out.display(), stderr(&o));
        assert!(files(out) == want, "{} differs from a clean build", out.display());
        assert_eq!(temporaries(out), Vec::<String>::new());
    }
    assert_eq!(temporaries(&cache), Vec::<String>::new());
}
