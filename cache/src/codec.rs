//! The one place that knows how stage outputs become bytes.
//!
//! bincode 2.0.1 through its serde bridge, with the standard (varint,
//! little-endian) configuration. bincode 3.0.0 on crates.io is a tombstone that
//! does not compile, so the workspace pins `=2.0.1`; swapping the codec means
//! changing only this module (and bumping `CODEC_VERSION`, which is part of
//! every blob header, so old blobs are recomputed rather than misread).

use serde::{de::DeserializeOwned, Serialize};

/// Bumped whenever the byte format of [`encode`] changes.
pub(crate) const CODEC_VERSION: u32 = 1;

/// A value that could not be encoded or decoded.
#[derive(Debug, thiserror::Error)]
#[error("codec: {0}")]
pub struct CodecError(pub String);

/// Serializes a value to bytes.
pub fn encode<T: Serialize>(value: &T) -> Result<Vec<u8>, CodecError> {
    bincode::serde::encode_to_vec(value, bincode::config::standard()).map_err(|e| CodecError(e.to_string()))
}

/// Deserializes a value from bytes produced by [`encode`]; trailing bytes are an error.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, CodecError> {
    let (v, used) =
        bincode::serde::decode_from_slice(bytes, bincode::config::standard()).map_err(|e| CodecError(e.to_string()))?;
    if used != bytes.len() {
        return Err(CodecError(format!("{} trailing bytes after the value", bytes.len() - used)));
    }
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_trailing_bytes() {
        let v: (String, Vec<f64>, Option<u32>) = ("x".into(), vec![1.5, -2.0], Some(7));
        let b = encode(&v).unwrap();
        assert_eq!(decode::<(String, Vec<f64>, Option<u32>)>(&b).unwrap(), v);
        let mut longer = b.clone();
        longer.push(0);
        assert!(decode::<(String, Vec<f64>, Option<u32>)>(&longer).is_err());
        assert!(decode::<(String, Vec<f64>, Option<u32>)>(&b[..b.len() - 1]).is_err());
    }
}
