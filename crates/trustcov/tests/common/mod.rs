//! Shared by the integration tests: the property-test configuration.

use proptest::test_runner::{Config, RngAlgorithm, RngSeed};

/// The seed of every property test when `PROPTEST_RNG_SEED` is not set.
pub const DEFAULT_PROPTEST_SEED: u64 = 20_170_913;

/// A property-test configuration with `cases` cases, the ChaCha generator and
/// a fixed seed: `PROPTEST_RNG_SEED` when set (to hunt with other seeds),
/// otherwise [`DEFAULT_PROPTEST_SEED`]. The seed is printed (shown with the
/// output of a failing test), so a failure can be replayed with
/// `PROPTEST_RNG_SEED=<seed> cargo test --release ...`.
pub fn proptest_config(cases: u32) -> Config {
    let mut config = Config::with_cases(cases);
    config.rng_algorithm = RngAlgorithm::ChaCha;
    if matches!(config.rng_seed, RngSeed::Random) {
        config.rng_seed = RngSeed::Fixed(DEFAULT_PROPTEST_SEED);
    }
    eprintln!(
        "proptest: seed {} (ChaCha, {cases} cases); replay with PROPTEST_RNG_SEED",
        config.rng_seed
    );
    config
}
