//! Cache keys: blake3 hashes over length-prefixed fields.

use std::fmt;

/// A 32-byte content key, shown as 64 hex digits.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Key(pub [u8; 32]);

impl Key {
    /// The key as lowercase hex.
    pub fn hex(&self) -> String {
        let mut s = String::with_capacity(64);
        for b in self.0 {
            s.push_str(&format!("{b:02x}"));
        }
        s
    }

    /// Parses 64 hex digits.
    pub fn from_hex(s: &str) -> Option<Key> {
        if s.len() != 64 {
            return None;
        }
        let mut k = [0u8; 32];
        for (i, b) in k.iter_mut().enumerate() {
            *b = u8::from_str_radix(s.get(2 * i..2 * i + 2)?, 16).ok()?;
        }
        Some(Key(k))
    }

    /// The first 12 hex digits, for tables.
    pub fn short(&self) -> String {
        self.hex()[..12].to_string()
    }
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.hex())
    }
}

impl fmt::Debug for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Key({})", self.short())
    }
}

/// Builds a [`Key`] from a sequence of fields. Every field is prefixed with its
/// length and a tag, so `("ab", "c")` and `("a", "bc")` give different keys.
pub struct KeyBuilder(blake3::Hasher);

impl KeyBuilder {
    /// Starts a key in a domain (e.g. `"landscaper-stage-v1"`).
    pub fn new(domain: &str) -> Self {
        let mut k = KeyBuilder(blake3::Hasher::new());
        k.field("domain", domain.as_bytes());
        k
    }

    /// Adds a named field.
    pub fn field(&mut self, tag: &str, bytes: &[u8]) -> &mut Self {
        for part in [tag.as_bytes(), bytes] {
            self.0.update(&(part.len() as u64).to_le_bytes());
            self.0.update(part);
        }
        self
    }

    /// Adds another key.
    pub fn key(&mut self, tag: &str, key: &Key) -> &mut Self {
        self.field(tag, &key.0)
    }

    /// The finished key.
    pub fn finish(&self) -> Key {
        Key(*self.0.finalize().as_bytes())
    }
}

/// The blake3 hash of a file's contents, read in chunks.
pub fn hash_file(path: &std::path::Path) -> std::io::Result<Key> {
    let mut h = blake3::Hasher::new();
    h.update_reader(std::fs::File::open(path)?)?;
    Ok(Key(*h.finalize().as_bytes()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_delimited() {
        let a = KeyBuilder::new("d").field("x", b"ab").field("x", b"c").finish();
        let b = KeyBuilder::new("d").field("x", b"a").field("x", b"bc").finish();
        assert_ne!(a, b);
        assert_eq!(Key::from_hex(&a.hex()), Some(a));
        assert_eq!(Key::from_hex("zz"), None);
    }
}
