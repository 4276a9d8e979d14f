//! Property tests run on a fixed seed so that CI is deterministic: the same commit passes or
//! fails the same way every time. Set PROPTEST_RNG_SEED (and PROPTEST_CASES) to explore.

use proptest::test_runner::{Config, RngSeed};

pub fn seeded(cases: Option<u32>) -> Config {
    let mut config = Config::default();
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        config.rng_seed = RngSeed::Fixed(20261217);
    }
    if let Some(n) = cases {
        if std::env::var_os("PROPTEST_CASES").is_none() {
            config.cases = n;
        }
    }
    config
}
