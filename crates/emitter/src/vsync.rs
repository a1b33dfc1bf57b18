//! The vsync model: a rolling least-squares fit of vblank time against refresh number, with
//! outlier rejection and a reset after a gap of more than two refreshes.

use std::collections::VecDeque;
use std::time::{Duration, Instant};

/// Refreshes the fit spans.
const WINDOW: usize = 64;
/// Refreshes before the estimate counts as locked (and before outliers are rejected).
const LOCK_AFTER: usize = 8;
/// A report further than this fraction of a period from the fit is an outlier.
const OUTLIER_FRACTION: f64 = 0.25;
/// This many outliers in a row mean the display timing changed: start again.
const OUTLIERS_BEFORE_RESET: u32 = 3;
/// A jump in the refresh counter larger than this resets the model.
const MAX_GAP: u64 = 2;

#[derive(Debug, PartialEq, Eq, Clone, Copy)]
pub(crate) enum Update {
    /// The report joined the fit.
    Accepted,
    /// The report's time was off the fit; its refresh is timed by the fit instead.
    Outlier,
    /// The model started again from this report (gap, counter went back, or timing changed).
    Reset,
    /// A refresh already seen: nothing to do.
    Repeat,
}

pub(crate) struct VsyncModel {
    /// Times are seconds since `base`, refreshes absolute.
    base: Instant,
    samples: VecDeque<(u64, f64)>,
    fit: Option<Fit>,
    last_refresh: Option<u64>,
    outliers_in_row: u32,
}

#[derive(Clone, Copy, Debug)]
struct Fit {
    mean_refresh: f64,
    mean_time: f64,
    period: f64,
}

impl VsyncModel {
    pub(crate) fn new() -> Self {
        VsyncModel {
            base: Instant::now(),
            samples: VecDeque::with_capacity(WINDOW),
            fit: None,
            last_refresh: None,
            outliers_in_row: 0,
        }
    }

    pub(crate) fn update(&mut self, refresh: u64, at: Instant) -> Update {
        let mut result = Update::Accepted;
        match self.last_refresh {
            Some(last) if refresh == last => return Update::Repeat,
            Some(last) if refresh < last || refresh - last > MAX_GAP => {
                self.reset(at);
                result = Update::Reset;
            }
            None => self.reset(at),
            Some(_) => {}
        }
        self.last_refresh = Some(refresh);
        let time = self.seconds(at);
        if let (Some(fit), true) = (self.fit, self.samples.len() >= LOCK_AFTER) {
            let residual = time - fit.predict(refresh as f64);
            if residual.abs() > OUTLIER_FRACTION * fit.period {
                self.outliers_in_row += 1;
                if self.outliers_in_row < OUTLIERS_BEFORE_RESET {
                    return Update::Outlier;
                }
                self.reset(at);
                result = Update::Reset;
            }
        }
        self.outliers_in_row = 0;
        let time = self.seconds(at);
        if self.samples.len() == WINDOW {
            self.samples.pop_front();
        }
        self.samples.push_back((refresh, time));
        self.fit = Fit::of(&self.samples);
        result
    }

    /// When refresh `refresh` starts, by the fit; with a single report, only that report's own
    /// refresh is known.
    pub(crate) fn vblank(&self, refresh: u64) -> Option<Instant> {
        let time = match self.fit {
            Some(fit) => fit.predict(refresh as f64),
            None => match self.samples.back() {
                Some(&(only, time)) if only == refresh => time,
                _ => return None,
            },
        };
        Some(if time >= 0.0 {
            self.base + Duration::from_secs_f64(time)
        } else {
            self.base - Duration::from_secs_f64(-time)
        })
    }

    pub(crate) fn period(&self) -> Option<Duration> {
        self.fit.map(|fit| Duration::from_secs_f64(fit.period))
    }

    pub(crate) fn locked(&self) -> bool {
        self.fit.is_some() && self.samples.len() >= LOCK_AFTER
    }

    fn reset(&mut self, at: Instant) {
        self.base = at;
        self.samples.clear();
        self.fit = None;
        self.outliers_in_row = 0;
    }

    fn seconds(&self, at: Instant) -> f64 {
        if at >= self.base {
            (at - self.base).as_secs_f64()
        } else {
            -(self.base - at).as_secs_f64()
        }
    }
}

impl Fit {
    fn of(samples: &VecDeque<(u64, f64)>) -> Option<Fit> {
        if samples.len() < 2 {
            return None;
        }
        let count = samples.len() as f64;
        let mean_refresh = samples.iter().map(|&(r, _)| r as f64).sum::<f64>() / count;
        let mean_time = samples.iter().map(|&(_, t)| t).sum::<f64>() / count;
        let (mut covariance, mut variance) = (0.0, 0.0);
        for &(refresh, time) in samples {
            let dx = refresh as f64 - mean_refresh;
            covariance += dx * (time - mean_time);
            variance += dx * dx;
        }
        let period = covariance / variance;
        // Reports with equal times (or time running backwards) say nothing about the period.
        (period.is_finite() && period > 0.0).then_some(Fit {
            mean_refresh,
            mean_time,
            period,
        })
    }

    fn predict(&self, refresh: f64) -> f64 {
        self.mean_time + self.period * (refresh - self.mean_refresh)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const PERIOD_US: u64 = 8333;

    fn at(start: Instant, refresh: u64, jitter_us: i64) -> Instant {
        let nominal = start + Duration::from_micros(refresh * PERIOD_US);
        if jitter_us >= 0 {
            nominal + Duration::from_micros(jitter_us as u64)
        } else {
            nominal - Duration::from_micros((-jitter_us) as u64)
        }
    }

    fn error_us(model: &VsyncModel, start: Instant, refresh: u64) -> f64 {
        let predicted = model.vblank(refresh).unwrap();
        let truth = at(start, refresh, 0);
        if predicted >= truth {
            (predicted - truth).as_secs_f64() * 1e6
        } else {
            -(truth - predicted).as_secs_f64() * 1e6
        }
    }

    #[test]
    fn fits_period_and_phase_through_jitter() {
        let start = Instant::now();
        let mut model = VsyncModel::new();
        // Deterministic jitter of up to ±300 µs.
        for refresh in 0..200u64 {
            let jitter = ((refresh * 7919) % 601) as i64 - 300;
            model.update(refresh, at(start, refresh, jitter));
        }
        assert!(model.locked());
        let period_us = model.period().unwrap().as_secs_f64() * 1e6;
        assert!(
            (period_us - PERIOD_US as f64).abs() < 5.0,
            "period {period_us} µs"
        );
        let next = error_us(&model, start, 200);
        assert!(next.abs() < 100.0, "next vblank off by {next} µs");
    }

    #[test]
    fn rejects_an_outlier_and_keeps_its_refresh_on_the_fit() {
        let start = Instant::now();
        let mut model = VsyncModel::new();
        for refresh in 0..20 {
            assert_ne!(
                model.update(refresh, at(start, refresh, 0)),
                Update::Outlier
            );
        }
        assert_eq!(model.update(20, at(start, 20, 3000)), Update::Outlier);
        assert!(error_us(&model, start, 20).abs() < 1.0);
        assert_eq!(model.update(21, at(start, 21, 0)), Update::Accepted);
    }

    #[test]
    fn resets_after_a_gap_of_more_than_two_refreshes() {
        let start = Instant::now();
        let mut model = VsyncModel::new();
        for refresh in 0..20 {
            model.update(refresh, at(start, refresh, 0));
        }
        // One missed refresh (a gap of two) keeps the fit.
        assert_eq!(model.update(21, at(start, 21, 0)), Update::Accepted);
        assert_eq!(model.update(24, at(start, 24, 0)), Update::Reset);
        assert!(!model.locked());
        assert!(model.period().is_none());
        assert!(error_us(&model, start, 24).abs() < 1.0);
        assert_eq!(model.update(24, at(start, 24, 0)), Update::Repeat);
    }

    #[test]
    fn a_change_of_timing_resets_after_three_outliers() {
        let start = Instant::now();
        let mut model = VsyncModel::new();
        for refresh in 0..20 {
            model.update(refresh, at(start, refresh, 0));
        }
        let shifted = |refresh| at(start, refresh, 4000);
        assert_eq!(model.update(20, shifted(20)), Update::Outlier);
        assert_eq!(model.update(21, shifted(21)), Update::Outlier);
        assert_eq!(model.update(22, shifted(22)), Update::Reset);
        model.update(23, shifted(23));
        let predicted = model.vblank(24).unwrap();
        let truth = shifted(24);
        let off = predicted.max(truth) - predicted.min(truth);
        assert!(off < Duration::from_micros(1), "off by {off:?}");
    }
}
