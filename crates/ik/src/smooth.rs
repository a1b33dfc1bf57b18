//! Smoothing over time. Each frame solved on its own carries the markers' noise into its
//! angles, most into the angles the markers determine least (a forearm's turn, from markers
//! a few centimetres off the bone). After that first pass, each joint angle's track over the
//! frames is smoothed, each frame weighted by how well its markers determine that angle (the
//! inverse of its variance, [`Solver::variances`]), with a penalty on its angular
//! acceleration: the less an angle is determined, the lower the frequencies kept. Each frame
//! is then solved again with a prior toward what the other frames say of its angles (the
//! smoothed track with its own markers' share taken out, which its solve puts back), so every
//! frame still ends inside every range (the bounds are the solver's, nothing is clamped).

use crate::model::State;
use crate::solver::{Outcome, Prior, Settings, Solver};
use body::JOINT_COUNT;
use glam::{DVec3, Vec3};

/// The lowest cutoff frequency the smoothing may take an angle to, Hz.
pub const MIN_CUTOFF_HZ: f64 = 1.25;
/// The time over which the track's second differences are measured, seconds.
pub const STRIDE_S: f64 = 0.1;
/// The true second differences are taken to be at least those of this angular acceleration,
/// degrees per second² (a track the noise seems to explain entirely is not flattened).
pub const ACCELERATION_FLOOR: f64 = 100.0;

/// The track `x` minimising Σ wᵢ (xᵢ − valueᵢ)² + λ Σ (xᵢ₋₁ − 2xᵢ + xᵢ₊₁)², and the variance
/// of each xᵢ under that quadratic (the diagonal of the system's inverse), by a banded
/// Cholesky factorisation; `None` when the weights do not pin it (fewer than two frames).
fn smoothed(values: &[f64], weights: &[f64], lambda: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    let n = values.len();
    // band[i][d] is the entry (i, i − d) of the system, then of its factor L.
    let mut band: Vec<[f64; 3]> = weights.iter().map(|&w| [w, 0.0, 0.0]).collect();
    for g in 1..n.saturating_sub(1) {
        let c = [1.0, -2.0, 1.0];
        for a in 0..3 {
            for b in 0..=a {
                band[g - 1 + a][a - b] += lambda[g] * c[a] * c[b];
            }
        }
    }
    for i in 0..n {
        for d in (0..3).rev().filter(|&d| d <= i) {
            let j = i - d;
            let mut sum = band[i][d];
            for k in i.saturating_sub(2)..j {
                sum -= band[i][i - k] * band[j][j - k];
            }
            if d == 0 {
                if sum.is_nan() || sum <= 1e-12 * band[i][0].abs().max(f64::MIN_POSITIVE) {
                    return None;
                }
                band[i][0] = sum.sqrt();
            } else {
                band[i][d] = sum / band[j][0];
            }
        }
    }
    let mut x: Vec<f64> = values.iter().zip(weights).map(|(v, w)| v * w).collect();
    for i in 0..n {
        for k in i.saturating_sub(2)..i {
            x[i] -= band[i][i - k] * x[k];
        }
        x[i] /= band[i][0];
    }
    for i in (0..n).rev() {
        for k in i + 1..(i + 3).min(n) {
            x[i] -= band[k][k - i] * x[k];
        }
        x[i] /= band[i][0];
    }
    // Takahashi's recursion for the inverse Σ within the band, last row first:
    // Σᵢⱼ = δᵢⱼ / Lᵢᵢ² − Σₖ Lₖᵢ Σₖⱼ / Lᵢᵢ over k = i + 1 ..= i + 2.
    let mut inverse: Vec<[f64; 3]> = vec![[0.0; 3]; n]; // inverse[i][d] = Σ(i, i + d)
    let sigma = |inv: &[[f64; 3]], a: usize, b: usize| {
        let (lo, hi) = (a.min(b), a.max(b));
        inv[lo][hi - lo]
    };
    for i in (0..n).rev() {
        for d in (0..3).rev().filter(|&d| i + d < n) {
            let j = i + d;
            let mut sum = if d == 0 { 1.0 / band[i][0] } else { 0.0 };
            for k in i + 1..(i + 3).min(n) {
                sum -= band[k][k - i] * sigma(&inverse, k, j);
            }
            inverse[i][d] = sum / band[i][0];
        }
    }
    Some((x, inverse.iter().map(|row| row[0]).collect()))
}

/// The variance of the markers' noise per coordinate (m², weighted): what of the first pass's
/// residuals changes from frame to frame (a model's misfit, as soft tissue moving over the
/// bone, is as smooth as the motion and is not noise), scaled up by the share of the noise
/// that the solve absorbed into its variables.
fn marker_noise(
    solver: &Solver,
    measured: &[Vec<Vec3>],
    states: &[Option<State>],
    outcomes: &[Option<Outcome>],
) -> f64 {
    let model = solver.model();
    let residuals: Vec<Option<Vec<DVec3>>> = states
        .iter()
        .zip(measured)
        .map(|(s, row)| {
            let frames = model.forward(s.as_ref()?);
            Some(
                row.iter()
                    .enumerate()
                    .map(|(i, x)| model.marker_position(&frames, i) - x.as_dvec3())
                    .collect(),
            )
        })
        .collect();
    let (mut squares, mut count) = (0.0, 0usize);
    for f in 1..residuals.len().saturating_sub(1) {
        let (Some(a), Some(b), Some(c)) = (&residuals[f - 1], &residuals[f], &residuals[f + 1])
        else {
            continue;
        };
        for i in 0..b.len() {
            let d = a[i] - 2.0 * b[i] + c[i];
            if d.is_finite() {
                squares += model.weight(i) * d.length_squared();
                count += 1;
            }
        }
    }
    let (mut coordinates, mut solved) = (0.0, 0.0);
    for (o, row) in outcomes.iter().zip(measured) {
        if o.is_some() {
            coordinates += 3.0 * row.iter().filter(|p| p.is_finite()).count() as f64;
            solved += model.order().len() as f64;
        }
    }
    let kept = (1.0 - solved / coordinates.max(1.0)).max(0.1);
    // Independent noise of variance σ² per coordinate gives a second difference of 6σ².
    if count == 0 {
        0.0
    } else {
        squares / (18.0 * count as f64 * kept)
    }
}

/// Smooths the solved frames' joint angles and solves each again toward them; `progress` is
/// told each frame solved again, as `frames + f`.
pub fn smooth(
    solver: &mut Solver,
    measured: &[Vec<Vec3>],
    states: &mut [Option<State>],
    outcomes: &mut [Option<Outcome>],
    rate: f64,
    settings: &Settings,
    progress: &mut impl FnMut(usize),
) {
    // Fewer than three frames have no acceleration to weigh.
    if states.len() < 3 || !(rate.is_finite() && rate > 0.0) {
        return;
    }
    let standing = Prior::standing(settings.prior_weight);
    let variances: Vec<Option<[f64; 3 * JOINT_COUNT]>> = states
        .iter()
        .zip(measured)
        .map(|(s, m)| s.map(|s| solver.variances(&s, m, &standing)))
        .collect();
    let noise = marker_noise(solver, measured, states, outcomes);
    let mut priors = vec![standing; states.len()];
    for k in 0..3 * JOINT_COUNT {
        let values: Vec<f64> = states
            .iter()
            .map(|s| s.map_or(0.0, |s| s.angles[k]))
            .collect();
        // How well each frame's markers determine the angle: the inverse of its variance.
        let weights: Vec<f64> = variances
            .iter()
            .map(|v| v.map_or(0.0, |v| if v[k] > 0.0 { 1.0 / v[k] } else { 0.0 }))
            .collect();
        let lambda = acceleration_weights(&values, &weights, noise, rate);
        let Some((track, posterior)) = smoothed(&values, &weights, &lambda) else {
            continue;
        };
        // What the other frames say of frame f: the smoothed track with frame f's own
        // markers taken out, which its solve puts back with their correlations.
        for (f, prior) in priors.iter_mut().enumerate() {
            let precision = (1.0 / posterior[f] - weights[f]).max(0.0);
            if precision > 0.0 && precision.is_finite() {
                let mean = (track[f] / posterior[f] - weights[f] * values[f]) / precision;
                prior.weight[k] = precision + settings.prior_weight;
                prior.target[k] = mean * precision / prior.weight[k];
            }
        }
    }
    for f in 0..states.len() {
        progress(states.len() + f);
        let (Some(mut state), Some(before)) = (states[f], outcomes[f]) else {
            continue;
        };
        let outcome = solver.solve_with(&mut state, &measured[f], &priors[f]);
        if state.is_finite() {
            states[f] = Some(state);
            outcomes[f] = Some(Outcome {
                iterations: before.iterations + outcome.iterations,
                ..outcome
            });
        }
    }
}

/// The weight λ of each frame's second difference of one angle's track: the markers' noise
/// over the power of the track's true second differences (a Wiener filter's ratio), that power
/// being what the first pass's second differences hold beyond the noise the variances put in
/// them. Capped so that no frame is smoothed below [`MIN_CUTOFF_HZ`] of what its own markers
/// say: each angle is smoothed alone, its variance taking in every other joint's uncertainty,
/// so what the markers decide of two joints together (an upper arm's twist with the forearm's
/// turn) would be smoothed as loosely as each of them is known alone.
fn acceleration_weights(values: &[f64], weights: &[f64], noise: f64, rate: f64) -> Vec<f64> {
    // Second differences over `stride` frames: at a high rate one frame's is all noise (the
    // motion's shrinks with the square of the step, the noise's does not), so it is taken over
    // about STRIDE_S and scaled back to one frame's.
    let stride = ((STRIDE_S * rate).round() as usize).max(1);
    let (mut power, mut count) = (0.0, 0usize);
    for f in stride..values.len().saturating_sub(stride) {
        let spread = [weights[f - stride], weights[f], weights[f + stride]];
        if spread.iter().all(|&w| w > 0.0) {
            let d = values[f - stride] - 2.0 * values[f] + values[f + stride];
            power += d * d - noise * (1.0 / spread[0] + 4.0 / spread[1] + 1.0 / spread[2]);
            count += 1;
        }
    }
    let power = power / (stride as f64).powi(4);
    let floor = (ACCELERATION_FLOOR / (rate * rate)).powi(2);
    let power = if count > 0 {
        (power / count as f64).max(floor)
    } else {
        floor
    };
    let gain = (2.0 * (std::f64::consts::PI * MIN_CUTOFF_HZ / rate).sin()).powi(4);
    weights
        .iter()
        .map(|&w| (noise / power).min(w / gain))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The dense system of [`smoothed`] and its inverse by Gauss–Jordan.
    fn dense(weights: &[f64], lambda: &[f64]) -> (Vec<Vec<f64>>, Vec<Vec<f64>>) {
        let n = weights.len();
        let mut a = vec![vec![0.0; n]; n];
        for (i, w) in weights.iter().enumerate() {
            a[i][i] += w;
        }
        for (g, l) in lambda.iter().enumerate().take(n - 1).skip(1) {
            let c = [(g - 1, 1.0), (g, -2.0), (g + 1, 1.0)];
            for (i, ci) in c {
                for (j, cj) in c {
                    a[i][j] += l * ci * cj;
                }
            }
        }
        let mut m = a.clone();
        let mut inverse: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
            .collect();
        for c in 0..n {
            let pivot = m[c][c];
            for j in 0..n {
                m[c][j] /= pivot;
                inverse[c][j] /= pivot;
            }
            for r in (0..n).filter(|&r| r != c) {
                let factor = m[r][c];
                for j in 0..n {
                    m[r][j] -= factor * m[c][j];
                    inverse[r][j] -= factor * inverse[c][j];
                }
            }
        }
        (a, inverse)
    }

    #[test]
    fn the_banded_smoother_solves_its_system_and_gives_its_inverse_diagonal() {
        let values = [1.0, 3.0, -2.0, 0.5, 4.0, 4.5, -1.0, 2.0];
        // A frame without a solve (weight 0) in the middle.
        let weights = [2.0, 1.0, 0.5, 0.0, 3.0, 1.0, 0.2, 1.5];
        let lambda = [0.0, 4.0, 1.0, 10.0, 0.3, 2.0, 5.0, 0.0];
        let (track, variance) = smoothed(&values, &weights, &lambda).expect("pinned");
        let (a, inverse) = dense(&weights, &lambda);
        for i in 0..values.len() {
            let back: f64 = (0..values.len()).map(|j| a[i][j] * track[j]).sum();
            assert!((back - weights[i] * values[i]).abs() < 1e-9, "row {i}");
            assert!(
                (variance[i] - inverse[i][i]).abs() < 1e-9 * inverse[i][i],
                "{i}"
            );
        }
        // One frame alone does not pin a line.
        let mut lone = [0.0; 8];
        lone[2] = 1.0;
        assert!(smoothed(&values, &lone, &lambda).is_none());
    }
}
