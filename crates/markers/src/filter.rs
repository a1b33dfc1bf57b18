//! A zero-phase low-pass of marker trajectories, as biomechanics labs filter markers before IK:
//! a second-order Butterworth run forward and then backward (fourth order, no lag), its cutoff
//! raised by Winter's correction so that the two passes together are 3 dB down at the cutoff
//! asked. Each coordinate of each marker is filtered over each run of frames without a gap on
//! its own, so gaps stay gaps and nothing is filled in across them.

use crate::data::{is_gap, Markers};
use glam::Vec3;

/// Winter's correction for a second-order filter run twice: (√2 − 1)^¼.
const TWO_PASS_CORRECTION: f64 = 0.802;

#[derive(Debug, thiserror::Error, PartialEq)]
pub enum FilterError {
    #[error(
        "a cutoff of {cutoff_hz} Hz at {rate} frames a second: expected more than 0 and below \
         {:.1} Hz (0.8 of half the rate, the two passes' correction)",
        0.5 * TWO_PASS_CORRECTION * rate
    )]
    Cutoff { cutoff_hz: f64, rate: f64 },
}

/// One pass's coefficients: y = b0 x + b1 x₋₁ + b2 x₋₂ − a1 y₋₁ − a2 y₋₂.
#[derive(Clone, Copy)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
}

impl Biquad {
    /// The second-order Butterworth low-pass by the bilinear transform, the cutoff prewarped.
    fn low_pass(cutoff_hz: f64, rate: f64) -> Biquad {
        let k = (std::f64::consts::PI * cutoff_hz / rate).tan();
        let norm = 1.0 + std::f64::consts::SQRT_2 * k + k * k;
        let b0 = k * k / norm;
        Biquad {
            b: [b0, 2.0 * b0, b0],
            a: [
                2.0 * (k * k - 1.0) / norm,
                (1.0 - std::f64::consts::SQRT_2 * k + k * k) / norm,
            ],
        }
    }

    /// Filters `x` in place, starting as if its first value had always been there.
    fn run(&self, x: &mut [f64]) {
        let Some(&first) = x.first() else {
            return;
        };
        let (mut x1, mut x2, mut y1, mut y2) = (first, first, first, first);
        for v in x.iter_mut() {
            let y =
                self.b[0] * *v + self.b[1] * x1 + self.b[2] * x2 - self.a[0] * y1 - self.a[1] * y2;
            (x2, x1, y2, y1) = (x1, *v, y1, y);
            *v = y;
        }
    }
}

/// One gapless run forward and backward, padded at each end by its reflection through the end
/// value (as `filtfilt` does) so that the ends do not ring.
fn zero_phase(filter: &Biquad, run: &[f64], pad: usize) -> Vec<f64> {
    let n = run.len();
    let pad = pad.min(n.saturating_sub(1));
    let mut x = Vec::with_capacity(n + 2 * pad);
    x.extend((1..=pad).rev().map(|k| 2.0 * run[0] - run[k]));
    x.extend_from_slice(run);
    x.extend((1..=pad).map(|k| 2.0 * run[n - 1] - run[n - 1 - k]));
    filter.run(&mut x);
    x.reverse();
    filter.run(&mut x);
    x.reverse();
    x[pad..pad + n].to_vec()
}

/// `markers` low-passed at `cutoff_hz` (zero phase, fourth order), gaps kept.
pub fn low_passed(markers: &Markers, cutoff_hz: f64) -> Result<Markers, FilterError> {
    let rate = markers.rate;
    let corrected = cutoff_hz / TWO_PASS_CORRECTION;
    if !(cutoff_hz > 0.0 && corrected < 0.5 * rate) {
        return Err(FilterError::Cutoff { cutoff_hz, rate });
    }
    let filter = Biquad::low_pass(corrected, rate);
    // A period of the cutoff, as labs pad.
    let pad = (rate / cutoff_hz).ceil() as usize;
    let (frames, count) = (markers.frame_count(), markers.names.len());
    let mut positions: Vec<Vec3> = (0..frames)
        .flat_map(|f| markers.frame(f).to_vec())
        .collect();
    for m in 0..count {
        let mut start = 0;
        while start < frames {
            if is_gap(positions[start * count + m]) {
                start += 1;
                continue;
            }
            let end = (start..frames)
                .find(|&f| is_gap(positions[f * count + m]))
                .unwrap_or(frames);
            for axis in [0, 1, 2] {
                let run: Vec<f64> = (start..end)
                    .map(|f| f64::from(positions[f * count + m][axis]))
                    .collect();
                for (f, v) in (start..end).zip(zero_phase(&filter, &run, pad)) {
                    positions[f * count + m][axis] = v as f32;
                }
            }
            start = end;
        }
    }
    Ok(Markers::new(
        markers.names.clone(),
        rate,
        markers.times.clone(),
        positions,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One marker moving along x by `x(t)` at `rate`, NaN in the frames `gap`.
    fn track(
        rate: f64,
        frames: usize,
        x: impl Fn(f64) -> f64,
        gap: std::ops::Range<usize>,
    ) -> Markers {
        let times: Vec<f64> = (0..frames).map(|f| f as f64 / rate).collect();
        let positions = times
            .iter()
            .enumerate()
            .map(|(f, &t)| {
                if gap.contains(&f) {
                    Vec3::NAN
                } else {
                    Vec3::new(x(t) as f32, 1.0, -0.5)
                }
            })
            .collect();
        Markers::new(vec!["m".into()], rate, times, positions)
    }

    fn xs(markers: &Markers) -> Vec<f32> {
        (0..markers.frame_count())
            .map(|f| markers.frame(f)[0].x)
            .collect()
    }

    #[test]
    fn a_slow_wave_passes_without_lag_and_a_fast_one_is_taken_out() {
        use std::f64::consts::TAU;
        let slow = |t: f64| 0.1 * (TAU * 1.0 * t).sin();
        let noisy = track(
            200.0,
            800,
            |t| slow(t) + 0.01 * (TAU * 40.0 * t).sin(),
            0..0,
        );
        let filtered = low_passed(&noisy, 6.0).expect("cutoff");
        // Away from the ends: the 1 Hz wave as it was (no lag), the 40 Hz one gone.
        for (f, x) in xs(&filtered).iter().enumerate().skip(100).take(600) {
            let t = f as f64 / 200.0;
            assert!(
                (f64::from(*x) - slow(t)).abs() < 1e-3,
                "frame {f}: {x} vs {}",
                slow(t)
            );
        }
        // The other coordinates are constant and stay so.
        assert!((0..800).all(|f| (filtered.frame(f)[0].y - 1.0).abs() < 1e-6));
    }

    #[test]
    fn the_cutoff_is_3_db_down() {
        use std::f64::consts::TAU;
        let wave = track(100.0, 2000, |t| (TAU * 5.0 * t).sin(), 0..0);
        let filtered = xs(&low_passed(&wave, 5.0).expect("cutoff"));
        let peak = filtered[500..1500].iter().fold(0f32, |m, x| m.max(x.abs()));
        assert!((f64::from(peak) - 0.5f64.sqrt()).abs() < 0.02, "{peak}");
    }

    #[test]
    fn gaps_stay_gaps_and_each_run_is_filtered_alone() {
        // A step across the gap: each side is constant, so neither may feel the other.
        let step = track(100.0, 60, |t| if t < 0.3 { 0.0 } else { 1.0 }, 25..35);
        let filtered = xs(&low_passed(&step, 6.0).expect("cutoff"));
        for (f, x) in filtered.iter().enumerate() {
            if (25..35).contains(&f) {
                assert!(x.is_nan(), "frame {f}");
            } else {
                let expected = if f < 25 { 0.0 } else { 1.0 };
                assert!((x - expected).abs() < 1e-6, "frame {f}: {x}");
            }
        }
    }

    #[test]
    fn a_cutoff_the_rate_cannot_carry_is_refused() {
        let still = track(100.0, 10, |_| 0.0, 0..0);
        assert!(low_passed(&still, 0.0).is_err());
        assert!(low_passed(&still, 45.0).is_err());
        assert!(low_passed(&still, f64::NAN).is_err());
        assert!(low_passed(&still, 30.0).is_ok());
    }
}
