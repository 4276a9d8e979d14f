//! Parsers of flag values that clap's own would word badly, and the loading of presets named by
//! flags: each error names the value, the flag and what to give instead.

use crate::exit::bad_input;

/// `--seed`: a whole number from 0 to 2^64 - 1 (negative numbers are accepted by clap so that
/// this, not "unexpected argument", answers `--seed -1`).
pub fn seed(text: &str) -> Result<u64, String> {
    text.trim()
        .parse::<u64>()
        .map_err(|_| format!("a seed is a whole number from 0 to 18446744073709551615 (2^64 - 1), not `{text}`; the same seed gives the same output"))
}

/// A part preset named by `--part`.
pub fn part(spec: &str) -> anyhow::Result<ringcenter_presets::PartPreset> {
    ringcenter_presets::load_part(spec).map_err(|e| bad_input(e.to_string()))
}

/// A station preset named by `--station`.
pub fn station(spec: &str) -> anyhow::Result<ringcenter_presets::StationPreset> {
    ringcenter_presets::load_station(spec).map_err(|e| bad_input(e.to_string()))
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_seed_is_a_u64() {
        assert_eq!(super::seed("18446744073709551615"), Ok(u64::MAX));
        let e = super::seed("-1").unwrap_err();
        assert!(e.contains("0 to 18446744073709551615") && e.contains("`-1`"), "{e}");
    }
}
