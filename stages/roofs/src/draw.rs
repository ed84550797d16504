//! Deterministic per-building draws: blake3 of the seed, the OSM object and
//! what the number is for.

use landscaper_model::SourceRef;

/// A number in [0, 1) for building `source`'s `salt` draw.
pub(crate) fn unit(seed: u64, source: &SourceRef, salt: &str) -> f64 {
    let mut h = blake3::Hasher::new();
    h.update(b"landscaper-roofs-v1");
    h.update(&seed.to_le_bytes());
    h.update(source.kind.as_bytes());
    h.update(&source.id.to_le_bytes());
    h.update(salt.as_bytes());
    let b = h.finalize();
    let mut x = [0u8; 8];
    x.copy_from_slice(&b.as_bytes()[..8]);
    (u64::from_le_bytes(x) >> 11) as f64 / (1u64 << 53) as f64
}
