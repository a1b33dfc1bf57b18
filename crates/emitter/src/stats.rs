//! What the timing thread measured: the error between each action's scheduled and actual time.

use std::time::Duration;

/// Errors beyond this many µs all land in the last bucket (their maximum is still exact).
const BUCKETS_US: usize = 20_000;

/// A histogram of scheduling errors in 1 µs buckets.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TimingStats {
    buckets: Vec<u64>,
    count: u64,
    max: Duration,
}

impl Default for TimingStats {
    fn default() -> Self {
        TimingStats {
            buckets: vec![0; BUCKETS_US + 1],
            count: 0,
            max: Duration::ZERO,
        }
    }
}

impl TimingStats {
    pub fn record(&mut self, error: Duration) {
        let bucket = (error.as_micros() as usize).min(BUCKETS_US);
        self.buckets[bucket] += 1;
        self.count += 1;
        self.max = self.max.max(error);
    }

    pub fn count(&self) -> u64 {
        self.count
    }

    pub fn max(&self) -> Duration {
        self.max
    }

    /// The share (0 to 1) of actions whose error was below `limit`, to the µs.
    pub fn share_within(&self, limit: Duration) -> f64 {
        if self.count == 0 {
            return 1.0;
        }
        let buckets = (limit.as_micros() as usize).min(BUCKETS_US);
        let within: u64 = self.buckets[..buckets].iter().sum();
        within as f64 / self.count as f64
    }

    /// The error that `fraction` (0 to 1) of the actions stayed within, to the µs above.
    pub fn percentile(&self, fraction: f64) -> Duration {
        if self.count == 0 {
            return Duration::ZERO;
        }
        let wanted = ((fraction.clamp(0.0, 1.0) * self.count as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (micros, &count) in self.buckets.iter().enumerate() {
            seen += count;
            if seen >= wanted && micros < BUCKETS_US {
                let upper = Duration::from_micros(micros as u64 + 1);
                return upper.min(self.max);
            }
        }
        self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_of_a_known_spread() {
        let mut stats = TimingStats::default();
        for micros in 0..100 {
            stats.record(Duration::from_micros(micros) + Duration::from_nanos(500));
        }
        stats.record(Duration::from_millis(30));
        assert_eq!(stats.count(), 101);
        assert_eq!(stats.percentile(0.5), Duration::from_micros(51));
        assert_eq!(stats.percentile(0.99), Duration::from_micros(100));
        assert_eq!(stats.max(), Duration::from_millis(30));
        assert_eq!(stats.percentile(1.0), Duration::from_millis(30));
        assert_eq!(stats.share_within(Duration::from_micros(50)), 50.0 / 101.0);
    }
}
