//! How structured parts of a record are kept in BLOB columns: CBOR (RFC 8949, through
//! `ciborium`), which keeps every f64 bit for bit, infinities included (JSON would turn an
//! infinite standard uncertainty into null), and, for the event stream, zstd on top. Any CBOR
//! and zstd library reads them back.

use serde::de::DeserializeOwned;
use serde::Serialize;

/// The event stream's encoding, as the `events.encoding` column names it.
pub const EVENTS_ENCODING: &str = "cbor+zstd";

/// zstd level 3 (its default): on a 0.77 kg part's event stream it writes a third of the
/// CBOR's bytes in about a millisecond (docs/records.md).
const ZSTD_LEVEL: i32 = 3;

pub fn to_cbor<T: Serialize>(value: &T) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    ciborium::into_writer(value, &mut out).map_err(|e| format!("cannot encode as CBOR: {e}"))?;
    Ok(out)
}

pub fn from_cbor<T: DeserializeOwned>(bytes: &[u8], what: &str) -> Result<T, String> {
    ciborium::from_reader(bytes).map_err(|e| format!("cannot decode its {what} (written by another version of ringcenter, or damaged): {e}"))
}

pub fn compress(raw: &[u8]) -> Result<Vec<u8>, String> {
    zstd::bulk::compress(raw, ZSTD_LEVEL).map_err(|e| format!("cannot compress: {e}"))
}

/// Decompress at most `limit` bytes (the record's stored raw size), so a damaged size cannot
/// make the reader allocate without bound.
pub fn decompress(data: &[u8], limit: usize, what: &str) -> Result<Vec<u8>, String> {
    zstd::bulk::decompress(data, limit).map_err(|e| format!("cannot decompress its {what}: {e}"))
}
