//! What the timing thread measured: the error between each action's scheduled and actual time.

use std::time::Duration;

/// 1 µs buckets up to here…
const FINE_US: u64 = 10_000;
/// …then 100 µs buckets up to here; beyond, one last bucket (the maximum stays exact).
const COARSE_STEP_US: u64 = 100;
const COARSE_END_US: u64 = 1_000_000;
const BUCKETS: usize = (FINE_US + (COARSE_END_US - FINE_US) / COARSE_STEP_US + 1) as usize;

/// A histogram of scheduling errors: 1 µs resolution to 10 ms, 100 µs to 1 s.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TimingStats {
    buckets: Vec<u64>,
    count: u64,
    max: Duration,
}

impl Default for TimingStats {
    fn default() -> Self {
        TimingStats {
            buckets: vec![0; BUCKETS],
            count: 0,
            max: Duration::ZERO,
        }
    }
}

fn bucket_of(error: Duration) -> usize {
    let micros = error.as_micros().min(u128::from(COARSE_END_US)) as u64;
    let index = if micros < FINE_US {
        micros
    } else {
        FINE_US + (micros - FINE_US) / COARSE_STEP_US
    };
    (index as usize).min(BUCKETS - 1)
}

/// The smallest error that no longer falls in bucket `index`.
fn bucket_end(index: usize) -> Duration {
    let index = index as u64;
    Duration::from_micros(if index < FINE_US {
        index + 1
    } else {
        FINE_US + (index - FINE_US + 1) * COARSE_STEP_US
    })
}

impl TimingStats {
    pub fn record(&mut self, error: Duration) {
        self.buckets[bucket_of(error)] += 1;
        self.count += 1;
        self.max = self.max.max(error);
    }

    pub fn count(&self) -> u64 {
        self.count
    }

    pub fn max(&self) -> Duration {
        self.max
    }

    /// The share (0 to 1) of actions whose error was below `limit` (to the bucket).
    pub fn share_within(&self, limit: Duration) -> f64 {
        if self.count == 0 {
            return 1.0;
        }
        let within: u64 = self.buckets[..bucket_of(limit)].iter().sum();
        within as f64 / self.count as f64
    }

    /// The error that `fraction` (0 to 1) of the actions stayed within, to the bucket above.
    pub fn percentile(&self, fraction: f64) -> Duration {
        if self.count == 0 {
            return Duration::ZERO;
        }
        let wanted = ((fraction.clamp(0.0, 1.0) * self.count as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (index, &count) in self.buckets.iter().enumerate() {
            seen += count;
            if seen >= wanted && index < BUCKETS - 1 {
                return bucket_end(index).min(self.max);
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

    #[test]
    fn long_errors_keep_100_us_resolution() {
        let mut stats = TimingStats::default();
        for millis in [12, 40, 41, 300] {
            stats.record(Duration::from_millis(millis) + Duration::from_micros(30));
        }
        stats.record(Duration::from_secs(5));
        assert_eq!(stats.percentile(0.5), Duration::from_micros(41_100));
        assert_eq!(stats.percentile(0.8), Duration::from_micros(300_100));
        assert_eq!(stats.percentile(1.0), Duration::from_secs(5));
        assert_eq!(stats.share_within(Duration::from_millis(41)), 0.4);
    }
}
