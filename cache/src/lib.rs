//! Landscaper's content-addressed store for stage outputs: what lets a
//! rebuild skip every stage whose inputs did not change (an engineering
//! addition, not part of the paper's pipeline).
//!
//! * [`KeyBuilder`]: blake3 [`Key`]s over length-prefixed fields.
//! * [`codec`]: the one module that turns values into bytes (bincode 2.0.1).
//! * [`Store`]: blobs on disk, checksummed, written atomically, safe to share
//!   between builds running at the same time.
//! * [`tmp`]: temporary files named after their writer, and orphan sweeps.
//!
//! ```
//! use landscaper_cache::{KeyBuilder, Store};
//! let dir = tempfile::tempdir().unwrap();
//! let store = Store::open(dir.path()).unwrap();
//! let key = KeyBuilder::new("example").field("param", b"0.4").finish();
//! store.put("ingest", &key, "{}", b"payload").unwrap();
//! let landscaper_cache::Lookup::Hit(blob) = store.get("ingest", &key).unwrap() else { panic!() };
//! assert_eq!(blob.payload, b"payload");
//! ```
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod codec;
mod key;
mod store;
pub mod tmp;

pub use key::{hash_file, Key, KeyBuilder};
pub use store::{Blob, Lookup, Stats, Store, StoreError};
