//! Cycle ids: 128 bits in the ULID layout (48 bits of the end time in ms since 1970 UTC, then 80
//! bits), written as 26 characters of Crockford's base32, so that ids sort as the cycles ended.
//! The 80 bits are a 16-bit sequence number, counting the cycles of this store that ended in
//! the same millisecond, and 64 bits of the SHA-256 of the record's content. No random number
//! is drawn: the same record at the same clock value gets the same id, and the sequence,
//! taken under the store's write lock, keeps ids unique within a store; the content hash keeps
//! ids from different stations apart when their records meet in a plant's system.

use std::fmt;

const ALPHABET: &[u8; 32] = b"0123456789ABCDEFGHJKMNPQRSTVWXYZ";

/// Largest time a ULID holds, ms since 1970 (the year 10889).
pub const MAX_TIME_MS: u64 = (1 << 48) - 1;

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct CycleId(u128);

impl CycleId {
    pub fn new(time_ms: u64, sequence: u16, content: u64) -> CycleId {
        CycleId((u128::from(time_ms.min(MAX_TIME_MS)) << 80) | (u128::from(sequence) << 64) | u128::from(content))
    }

    pub fn time_ms(self) -> u64 {
        (self.0 >> 80) as u64
    }

    pub fn sequence(self) -> u16 {
        (self.0 >> 64) as u16
    }

    /// The smallest id of a millisecond: ids of cycles that ended in `time_ms` lie in
    /// [`first_of(time_ms)`, `first_of(time_ms + 1)`).
    pub fn first_of(time_ms: u64) -> CycleId {
        CycleId::new(time_ms, 0, 0)
    }

    /// Parses 26 characters of Crockford base32 (case-insensitive; I and L read as 1, O as 0).
    pub fn parse(text: &str) -> Result<CycleId, String> {
        let bad = || format!("{text:?} is not a cycle id (26 characters of Crockford base32, as `ringcenter history` lists them)");
        if text.len() != 26 {
            return Err(bad());
        }
        let mut v: u128 = 0;
        for (i, c) in text.bytes().enumerate() {
            let c = match c.to_ascii_uppercase() {
                b'I' | b'L' => b'1',
                b'O' => b'0',
                c => c,
            };
            let digit = ALPHABET.iter().position(|&a| a == c).ok_or_else(bad)? as u128;
            // The first character carries only 3 bits (26 * 5 = 130).
            if i == 0 && digit > 7 {
                return Err(bad());
            }
            v = (v << 5) | digit;
        }
        Ok(CycleId(v))
    }
}

impl fmt::Display for CycleId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut out = [0u8; 26];
        for (i, slot) in out.iter_mut().enumerate() {
            let shift = 5 * (25 - i);
            *slot = ALPHABET[((self.0 >> shift) & 31) as usize];
        }
        f.write_str(std::str::from_utf8(&out).map_err(|_| fmt::Error)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_round_trip_and_sort_by_time_then_sequence() {
        let a = CycleId::new(1_797_465_600_000, 0, u64::MAX);
        let b = CycleId::new(1_797_465_600_000, 1, 0);
        let c = CycleId::new(1_797_465_600_001, 0, 0);
        for id in [a, b, c] {
            assert_eq!(CycleId::parse(&id.to_string()), Ok(id));
            assert_eq!(id.to_string().len(), 26);
        }
        assert!(a.to_string() < b.to_string() && b.to_string() < c.to_string());
        assert_eq!(b.time_ms(), 1_797_465_600_000);
        assert_eq!(b.sequence(), 1);
        assert_eq!(CycleId::parse(&a.to_string().to_lowercase()), Ok(a));
    }

    #[test]
    fn the_time_prefix_is_the_ulid_one() {
        // ULID's specification example: 1469918176385 ms encodes as 01ARYZ6S41.
        assert!(CycleId::new(1_469_918_176_385, 0, 0).to_string().starts_with("01ARYZ6S41"));
    }

    #[test]
    fn bad_ids_are_refused_with_the_text() {
        for t in ["", "01ARYZ6S41", "01ARYZ6S41000000000000000U", "81ARYZ6S410000000000000000"] {
            let e = CycleId::parse(t).unwrap_err();
            assert!(e.contains(&format!("{t:?}")), "{e}");
        }
    }
}
