//! Latency histograms for a real-time loop (the cyclictest idea): fixed log-linear buckets in
//! a plain array, so recording never allocates, locks or waits. Values are nanoseconds; the
//! buckets are exact below 16 ns and then 8 per octave, so a percentile read from a bucket's
//! upper edge is at most 12.5 % above the true value (never below it). The minimum and the
//! maximum are kept exactly.

use schemars::JsonSchema;
use serde::Serialize;

const LINEAR: usize = 16;
const SUB: usize = 8;
/// Octaves 2^4 .. 2^40 ns (1100 s): more than any loop here can be late.
const OCTAVES: usize = 37;
const BUCKETS: usize = LINEAR + OCTAVES * SUB;

/// A histogram of nanosecond values.
#[derive(Debug, Clone, Copy)]
pub struct Histogram {
    counts: [u64; BUCKETS],
    n: u64,
    min: u64,
    max: u64,
    sum: u128,
}

impl Default for Histogram {
    fn default() -> Histogram {
        Histogram { counts: [0; BUCKETS], n: 0, min: u64::MAX, max: 0, sum: 0 }
    }
}

fn bucket(v: u64) -> usize {
    if v < LINEAR as u64 {
        return v as usize;
    }
    let e = 63 - v.leading_zeros() as usize; // v in [2^e, 2^(e+1)), e >= 4
    let sub = ((v >> (e - 3)) & (SUB as u64 - 1)) as usize;
    (LINEAR + (e - 4) * SUB + sub).min(BUCKETS - 1)
}

/// The largest value that falls in bucket `i`.
fn upper(i: usize) -> u64 {
    if i < LINEAR {
        return i as u64;
    }
    let e = (i - LINEAR) / SUB + 4;
    let sub = ((i - LINEAR) % SUB) as u64;
    (1u64 << e) + ((sub + 1) << (e - 3)) - 1
}

impl Histogram {
    pub fn record(&mut self, ns: u64) {
        self.counts[bucket(ns)] += 1;
        self.n += 1;
        self.min = self.min.min(ns);
        self.max = self.max.max(ns);
        self.sum += ns as u128;
    }

    pub fn count(&self) -> u64 {
        self.n
    }

    /// The value at or below which a fraction `q` of the records lie, ns (a bucket's upper
    /// edge, capped at the exact maximum); 0 for an empty histogram.
    pub fn quantile(&self, q: f64) -> u64 {
        if self.n == 0 {
            return 0;
        }
        let rank = ((q.clamp(0.0, 1.0) * self.n as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (i, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen >= rank {
                return upper(i).min(self.max).max(self.min);
            }
        }
        self.max
    }

    /// min / p50 / p99 / p99.9 / max in microseconds.
    pub fn summary(&self) -> Summary {
        let us = |ns: u64| ns as f64 * 1e-3;
        Summary {
            count: self.n,
            min_us: if self.n == 0 { 0.0 } else { us(self.min) },
            mean_us: if self.n == 0 { 0.0 } else { self.sum as f64 / self.n as f64 * 1e-3 },
            p50_us: us(self.quantile(0.5)),
            p99_us: us(self.quantile(0.99)),
            p999_us: us(self.quantile(0.999)),
            max_us: us(self.max),
        }
    }

    /// Buckets holding records, as (upper edge ns, count), for a printed histogram.
    pub fn buckets(&self) -> impl Iterator<Item = (u64, u64)> + '_ {
        self.counts.iter().enumerate().filter(|(_, &c)| c > 0).map(|(i, &c)| (upper(i), c))
    }
}

/// What a histogram says, in microseconds.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, JsonSchema)]
pub struct Summary {
    /// Values recorded.
    pub count: u64,
    pub min_us: f64,
    pub mean_us: f64,
    pub p50_us: f64,
    pub p99_us: f64,
    /// The 99.9th percentile.
    pub p999_us: f64,
    pub max_us: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buckets_cover_their_values() {
        for v in [0u64, 1, 15, 16, 17, 31, 32, 100, 1000, 999_999, 1 << 39, u64::MAX / 2] {
            let i = bucket(v);
            assert!(v <= upper(i) || i == BUCKETS - 1, "{v} above its bucket's edge {}", upper(i));
            if i > 0 && i < BUCKETS - 1 {
                assert!(v > upper(i - 1), "{v} belongs to an earlier bucket");
            }
        }
    }

    #[test]
    fn quantiles_are_within_an_eighth_above() {
        let mut h = Histogram::default();
        for v in 1..=10_000u64 {
            h.record(v * 1000);
        }
        for (q, exact) in [(0.5, 5_000_000.0), (0.99, 9_900_000.0), (0.999, 9_990_000.0)] {
            let got = h.quantile(q) as f64;
            assert!(got >= exact && got <= exact * 1.125, "q {q}: {got} for {exact}");
        }
        let s = h.summary();
        assert_eq!((s.min_us, s.max_us, s.count), (1.0, 10_000.0, 10_000));
        assert!((s.mean_us - 5000.5).abs() < 1e-9);
        assert_eq!(Histogram::default().summary().max_us, 0.0);
    }
}
