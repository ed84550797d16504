//! Blobs on disk, one file per (stage, key).
//!
//! Layout: `DIR/v1/<stage>/<key hex>.blob`. A blob is a 128-byte header
//! (magic, versions, lengths, the key, blake3 checksums of the summary and of
//! the payload), then the stage's summary (JSON text) and the payload.
//!
//! Writes go to a unique temporary file in the same directory, are flushed,
//! and then renamed over the final name, so a reader sees either nothing or a
//! whole blob, and two builds writing the same key at the same time both
//! succeed (the contents are equal by construction). A blob that fails its
//! checks is reported as [`Lookup::Corrupt`] and never trusted.

use std::fs;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::codec::CODEC_VERSION;
use crate::key::Key;

const MAGIC: &[u8; 8] = b"LSCACHE\0";
const HEADER_VERSION: u32 = 1;
const HEADER_LEN: usize = 128;

/// A failure of the store itself (not of a blob's contents).
#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// An I/O operation on the cache directory failed.
    #[error("cache {path}: {what}: {source}; check permissions and free space, or pass --no-cache")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// What was being done.
        what: &'static str,
        /// The cause.
        source: std::io::Error,
    },
}

/// A blob read back from the store.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Blob {
    /// The stage's summary, as JSON text.
    pub summary: String,
    /// The encoded stage output.
    pub payload: Vec<u8>,
}

/// The result of a lookup.
#[derive(Debug)]
pub enum Lookup {
    /// A blob that passed every check.
    Hit(Blob),
    /// No blob for this key.
    Miss,
    /// A blob exists but is damaged; the reason says how. It has been removed.
    Corrupt(String),
}

/// Counts of what the store holds.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Stats {
    /// Per stage: (name, blobs, bytes), sorted by name.
    pub stages: Vec<(String, u64, u64)>,
    /// Orphaned temporary files (of builds that were killed): (files, bytes).
    /// `gc` and `clear` remove them.
    pub orphans: (u64, u64),
}

impl Stats {
    /// Total blobs and bytes.
    pub fn total(&self) -> (u64, u64) {
        self.stages.iter().fold((0, 0), |(n, b), s| (n + s.1, b + s.2))
    }
}

/// The on-disk store.
#[derive(Debug, Clone)]
pub struct Store {
    root: PathBuf,
}

static TMP_COUNTER: AtomicU64 = AtomicU64::new(0);

fn io<'a>(path: &'a Path, what: &'static str) -> impl FnOnce(std::io::Error) -> StoreError + 'a {
    move |source| StoreError::Io { path: path.to_path_buf(), what, source }
}

impl Store {
    /// Opens (creating if needed) a store rooted at `dir`.
    pub fn open(dir: &Path) -> Result<Store, StoreError> {
        let root = dir.join("v1");
        fs::create_dir_all(&root).map_err(io(&root, "cannot create the cache directory"))?;
        Ok(Store { root })
    }

    /// The directory blobs live in.
    pub fn root(&self) -> &Path {
        &self.root
    }

    fn path(&self, stage: &str, key: &Key) -> PathBuf {
        self.root.join(stage).join(format!("{}.blob", key.hex()))
    }

    /// Stores a blob atomically.
    pub fn put(&self, stage: &str, key: &Key, summary: &str, payload: &[u8]) -> Result<(), StoreError> {
        let dir = self.root.join(stage);
        fs::create_dir_all(&dir).map_err(io(&dir, "cannot create the stage directory"))?;
        let mut header = Vec::with_capacity(HEADER_LEN);
        header.extend_from_slice(MAGIC);
        header.extend_from_slice(&HEADER_VERSION.to_le_bytes());
        header.extend_from_slice(&CODEC_VERSION.to_le_bytes());
        header.extend_from_slice(&(summary.len() as u64).to_le_bytes());
        header.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        header.extend_from_slice(blake3::hash(summary.as_bytes()).as_bytes());
        header.extend_from_slice(blake3::hash(payload).as_bytes());
        header.extend_from_slice(&key.0);
        debug_assert_eq!(header.len(), HEADER_LEN);

        let n = TMP_COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!("{}{}-{n}", crate::tmp::own_prefix(), key.short()));
        let write = || -> std::io::Result<()> {
            let mut f = fs::File::create(&tmp)?;
            f.write_all(&header)?;
            f.write_all(summary.as_bytes())?;
            f.write_all(payload)?;
            f.sync_all()?;
            Ok(())
        };
        if let Err(e) = write() {
            let _ = fs::remove_file(&tmp);
            return Err(io(&tmp, "cannot write a blob")(e));
        }
        let dest = self.path(stage, key);
        fs::rename(&tmp, &dest).map_err(|e| {
            let _ = fs::remove_file(&tmp);
            io(&dest, "cannot move a blob into place")(e)
        })
    }

    /// Reads and checks a blob. A damaged blob is deleted and reported.
    pub fn get(&self, stage: &str, key: &Key) -> Result<Lookup, StoreError> {
        let path = self.path(stage, key);
        let bytes = match fs::read(&path) {
            Ok(b) => b,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Lookup::Miss),
            Err(e) => return Err(io(&path, "cannot read a blob")(e)),
        };
        match check(&bytes, key, true) {
            Ok((summary, payload)) => Ok(Lookup::Hit(Blob {
                summary: String::from_utf8_lossy(summary).into_owned(),
                payload: payload.to_vec(),
            })),
            Err(reason) => {
                let _ = fs::remove_file(&path);
                Ok(Lookup::Corrupt(format!("{}: {reason}", path.display())))
            }
        }
    }

    /// Checks a blob as [`get`](Self::get) does, without decoding or
    /// removing it: `None` when there is none, else whether it is whole
    /// (the reason when it is not).
    pub fn verify(&self, stage: &str, key: &Key) -> Option<Result<(), String>> {
        let bytes = fs::read(self.path(stage, key)).ok()?;
        Some(check(&bytes, key, true).map(|_| ()))
    }

    /// Reads only a blob's summary (header and summary checksum checked,
    /// payload not read): `None` when there is no blob, else the summary or
    /// why the blob is damaged (empty, short, a bad header or checksum).
    pub fn summary(&self, stage: &str, key: &Key) -> Option<Result<String, String>> {
        let path = self.path(stage, key);
        let mut f = fs::File::open(&path).ok()?;
        let damaged = |why: String| Some(Err(format!("{}: {why}", path.display())));
        let mut header = vec![0u8; HEADER_LEN];
        if let Err(e) = f.read_exact(&mut header) {
            return damaged(format!("shorter than its header ({e})"));
        }
        let slen = u64::from_le_bytes(header[16..24].try_into().expect("8 bytes")) as usize;
        if slen > 64 << 20 {
            return damaged(format!("a summary of {slen} bytes"));
        }
        let mut s = vec![0u8; slen];
        if let Err(e) = f.read_exact(&mut s) {
            return damaged(format!("shorter than its summary ({e})"));
        }
        header.extend_from_slice(&s);
        match check(&header, key, false) {
            Ok((summary, _)) => Some(Ok(String::from_utf8_lossy(summary).into_owned())),
            Err(why) => damaged(why),
        }
    }

    /// What the store holds, per stage.
    pub fn stats(&self) -> Result<Stats, StoreError> {
        let mut stats = Stats::default();
        for (stage, files) in self.list()? {
            let (blobs, orphans): (Vec<_>, Vec<_>) = files.iter().partition(|(_, key, _)| key.is_some());
            let bytes = blobs.iter().map(|(_, _, len)| *len).sum();
            stats.stages.push((stage, blobs.len() as u64, bytes));
            stats.orphans.0 += orphans.len() as u64;
            stats.orphans.1 += orphans.iter().map(|(_, _, len)| *len).sum::<u64>();
        }
        Ok(stats)
    }

    /// Removes every blob. Returns (blobs, bytes) removed.
    pub fn clear(&self) -> Result<(u64, u64), StoreError> {
        self.gc(&|_, _| false)
    }

    /// Removes every blob for which `keep(stage, key)` is false, and stale
    /// temporary files. Returns (blobs, bytes) removed.
    pub fn gc(&self, keep: &dyn Fn(&str, &Key) -> bool) -> Result<(u64, u64), StoreError> {
        let (mut n, mut bytes) = (0, 0);
        for (stage, blobs) in self.list()? {
            for (path, key, len) in blobs {
                if key.is_none_or(|k| !keep(&stage, &k)) {
                    fs::remove_file(&path).map_err(io(&path, "cannot remove a blob"))?;
                    n += 1;
                    bytes += len;
                }
            }
        }
        Ok((n, bytes))
    }

    /// Every file per stage: (path, key if the name is a valid blob name, length).
    #[allow(clippy::type_complexity)]
    fn list(&self) -> Result<Vec<(String, Vec<(PathBuf, Option<Key>, u64)>)>, StoreError> {
        let mut out = Vec::new();
        let rd = fs::read_dir(&self.root).map_err(io(&self.root, "cannot list the cache"))?;
        let mut dirs: Vec<_> = rd.filter_map(|e| e.ok()).filter(|e| e.path().is_dir()).collect();
        dirs.sort_by_key(|e| e.file_name());
        for d in dirs {
            let stage = d.file_name().to_string_lossy().into_owned();
            let mut blobs = Vec::new();
            let rd = fs::read_dir(d.path()).map_err(io(&self.root, "cannot list the cache"))?;
            for e in rd.filter_map(|e| e.ok()) {
                let name = e.file_name().to_string_lossy().into_owned();
                let len = e.metadata().map(|m| m.len()).unwrap_or(0);
                let key = name.strip_suffix(".blob").and_then(Key::from_hex);
                // Temporary files of a build still running are not orphans: leave them alone.
                let stale_tmp = e.metadata().is_ok_and(|m| crate::tmp::is_orphan(&name, &m));
                if key.is_some() || stale_tmp {
                    blobs.push((e.path(), key, len));
                }
            }
            blobs.sort();
            out.push((stage, blobs));
        }
        Ok(out)
    }
}

/// Checks a blob's bytes; returns (summary, payload).
fn check<'a>(b: &'a [u8], key: &Key, with_payload: bool) -> Result<(&'a [u8], &'a [u8]), String> {
    if b.len() < HEADER_LEN {
        return Err(format!("truncated: {} bytes, shorter than the {HEADER_LEN}-byte header", b.len()));
    }
    if &b[0..8] != MAGIC {
        return Err("not a Landscaper cache blob (bad magic)".into());
    }
    let u32_at = |i: usize| u32::from_le_bytes(b[i..i + 4].try_into().unwrap());
    let u64_at = |i: usize| u64::from_le_bytes(b[i..i + 8].try_into().unwrap());
    if u32_at(8) != HEADER_VERSION || u32_at(12) != CODEC_VERSION {
        return Err(format!("written by another format version ({}/{})", u32_at(8), u32_at(12)));
    }
    if b[96..128] != key.0 {
        return Err("header names another key".into());
    }
    let (slen, plen) = (u64_at(16), u64_at(24));
    let s_end = (HEADER_LEN as u64).checked_add(slen).ok_or("bad length")?;
    let p_end = s_end.checked_add(plen).ok_or("bad length")?;
    let need = if with_payload { p_end } else { s_end };
    if (b.len() as u64) < need || (with_payload && b.len() as u64 != p_end) {
        return Err(format!("truncated or padded: {} bytes, the header says {p_end}", b.len()));
    }
    let summary = &b[HEADER_LEN..s_end as usize];
    if blake3::hash(summary).as_bytes() != &b[32..64] {
        return Err("summary checksum mismatch".into());
    }
    if !with_payload {
        return Ok((summary, &[]));
    }
    let payload = &b[s_end as usize..p_end as usize];
    if blake3::hash(payload).as_bytes() != &b[64..96] {
        return Err("payload checksum mismatch".into());
    }
    Ok((summary, payload))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::key::KeyBuilder;

    fn key(s: &str) -> Key {
        KeyBuilder::new("t").field("s", s.as_bytes()).finish()
    }

    #[test]
    fn put_get_miss() {
        let d = tempfile::tempdir().unwrap();
        let s = Store::open(d.path()).unwrap();
        assert!(matches!(s.get("a", &key("1")).unwrap(), Lookup::Miss));
        s.put("a", &key("1"), "{\"n\":1}", b"hello").unwrap();
        match s.get("a", &key("1")).unwrap() {
            Lookup::Hit(b) => assert_eq!((b.summary.as_str(), b.payload.as_slice()), ("{\"n\":1}", &b"hello"[..])),
            other => panic!("{other:?}"),
        }
        assert_eq!(s.summary("a", &key("1")), Some(Ok("{\"n\":1}".to_string())));
        assert_eq!(s.stats().unwrap().total(), (1, (HEADER_LEN + 7 + 5) as u64));
    }

    #[test]
    fn every_truncation_and_every_flipped_byte_is_detected() {
        let d = tempfile::tempdir().unwrap();
        let s = Store::open(d.path()).unwrap();
        let k = key("x");
        s.put("a", &k, "{}", b"some payload bytes").unwrap();
        let path = s.path("a", &k);
        let good = fs::read(&path).unwrap();
        for cut in 0..good.len() {
            fs::write(&path, &good[..cut]).unwrap();
            assert!(matches!(s.get("a", &k).unwrap(), Lookup::Corrupt(_)), "truncated at {cut}");
            assert!(!path.exists(), "a corrupt blob is removed");
        }
        for i in 0..good.len() {
            let mut bad = good.clone();
            bad[i] ^= 0x40;
            fs::write(&path, &bad).unwrap();
            assert!(matches!(s.verify("a", &k), Some(Err(_))), "verify: flipped byte {i}");
            assert!(path.exists(), "verify leaves the blob");
            assert!(matches!(s.get("a", &k).unwrap(), Lookup::Corrupt(_)), "flipped byte {i}");
        }
        assert_eq!(s.verify("a", &k), None);
        fs::write(&path, &good).unwrap();
        assert_eq!(s.verify("a", &k), Some(Ok(())));
        let mut padded = good.clone();
        padded.push(0);
        fs::write(&path, &padded).unwrap();
        assert!(matches!(s.get("a", &k).unwrap(), Lookup::Corrupt(_)));
        // A blob renamed to another key's name is not trusted either.
        fs::write(s.path("a", &key("y")), &good).unwrap();
        assert!(matches!(s.get("a", &key("y")).unwrap(), Lookup::Corrupt(_)));
    }

    #[test]
    fn concurrent_writers_of_one_key() {
        let d = tempfile::tempdir().unwrap();
        let s = Store::open(d.path()).unwrap();
        let k = key("same");
        let payload = vec![7u8; 1 << 20];
        std::thread::scope(|sc| {
            for _ in 0..8 {
                sc.spawn(|| {
                    for _ in 0..5 {
                        s.put("a", &k, "{}", &payload).unwrap();
                        match s.get("a", &k).unwrap() {
                            Lookup::Hit(b) => assert_eq!(b.payload, payload),
                            other => panic!("{other:?}"),
                        }
                    }
                });
            }
        });
        let names: Vec<_> = fs::read_dir(s.root().join("a")).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names.len(), 1, "no temporary files left behind: {names:?}");
    }

    #[test]
    fn gc_keeps_only_live_keys() {
        let d = tempfile::tempdir().unwrap();
        let s = Store::open(d.path()).unwrap();
        for n in ["1", "2", "3"] {
            s.put("a", &key(n), "{}", n.as_bytes()).unwrap();
        }
        s.put("b", &key("1"), "{}", b"b").unwrap();
        let live = key("2");
        let (removed, _) = s.gc(&|stage, k| stage == "a" && *k == live).unwrap();
        assert_eq!(removed, 3);
        assert!(
            s.verify("a", &live) == Some(Ok(()))
                && s.verify("a", &key("1")).is_none()
                && s.verify("b", &key("1")).is_none()
        );
        assert_eq!(s.clear().unwrap().0, 1);
        assert_eq!(s.stats().unwrap().total(), (0, 0));
    }
}
