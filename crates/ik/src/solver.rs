//! One frame: minimise Σ wᵢ‖x̂ᵢ(q) − xᵢ‖² over the variables inside their bounds, by a projected
//! Levenberg–Marquardt with an active set. A variable sitting at a bound whose gradient pushes
//! it outward is held there for the step; the others take the damped Gauss–Newton step, and
//! the result is projected into the bounds. Every iterate is feasible, so the solution never
//! leaves a joint's range, and a joint the data push past its range ends exactly on it.
//!
//! A weak prior ω Σ qⱼ² (OpenSim's coordinate tasks, toward the standing pose) decides what
//! the markers cannot: how a bend splits between the waist and the chest when no marker sits
//! on the abdomen, a wrist with no marker on the hand. It is small enough that a joint the
//! markers do see moves by hundredths of a degree for it.

use crate::model::{Model, State, VARS};
use glam::{DVec3, Vec3};

#[derive(Clone, Copy, Debug)]
pub struct Settings {
    pub max_iterations: u32,
    /// Converged when an accepted step lowers the cost by less than this fraction.
    pub relative_tolerance: f64,
    /// ω of the prior, m² of weighted marker error per degree² of joint angle.
    pub prior_weight: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_iterations: 200,
            relative_tolerance: 1e-6,
            prior_weight: 1e-7,
        }
    }
}

/// How one frame's solve went.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outcome {
    pub iterations: u32,
    pub converged: bool,
    /// Σ wᵢ‖x̂ᵢ − xᵢ‖² at the solution.
    pub cost: f64,
}

/// The weighted squared error and, with `linear`, its Gauss–Newton normal equations
/// (`hessian` = JᵀWJ, `gradient` = JᵀW r).
struct Linear {
    hessian: Vec<f64>,
    gradient: [f64; VARS],
}

/// ω Σ qⱼ² over the joint angles that can move.
fn prior(model: &Model, state: &State, weight: f64) -> f64 {
    let free = state
        .angles
        .iter()
        .enumerate()
        .filter(|(k, _)| model.is_free(6 + k));
    weight * free.map(|(_, q)| q * q).sum::<f64>()
}

fn cost(model: &Model, state: &State, measured: &[Vec3], prior_weight: f64) -> f64 {
    let frames = model.forward(state);
    prior(model, state, prior_weight)
        + measured
            .iter()
            .enumerate()
            .filter(|(_, x)| x.is_finite())
            .map(|(i, x)| {
                model.weight(i)
                    * model
                        .marker_position(&frames, i)
                        .distance_squared(x.as_dvec3())
            })
            .sum::<f64>()
}

fn linearise(
    model: &Model,
    state: &State,
    measured: &[Vec3],
    prior_weight: f64,
    out: &mut Linear,
) -> f64 {
    out.hessian.fill(0.0);
    out.gradient = [0.0; VARS];
    for (k, q) in state.angles.iter().enumerate() {
        if model.is_free(6 + k) {
            out.gradient[6 + k] = prior_weight * q;
            out.hessian[(6 + k) * VARS + 6 + k] = prior_weight;
        }
    }
    let frames = model.forward(state);
    let mut total = prior(model, state, prior_weight);
    let mut columns: Vec<(usize, DVec3)> = Vec::with_capacity(32);
    for (i, x) in measured.iter().enumerate() {
        if !x.is_finite() {
            continue;
        }
        let w = model.weight(i);
        let at = model.marker_position(&frames, i);
        let residual = at - x.as_dvec3();
        total += w * residual.length_squared();
        columns.clear();
        model.derivatives(&frames, state, i, at, |var, d| columns.push((var, d)));
        for (a, &(va, da)) in columns.iter().enumerate() {
            out.gradient[va] += w * da.dot(residual);
            for &(vb, db) in &columns[..=a] {
                let h = w * da.dot(db);
                out.hessian[va * VARS + vb] += h;
                if va != vb {
                    out.hessian[vb * VARS + va] += h;
                }
            }
        }
    }
    total
}

/// Solves `a x = b` for a symmetric positive definite `a` (n × n, row-major) in place;
/// `false` if `a` is not positive definite.
fn cholesky_solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    true
}

/// Scratch space for solving frames one after another without allocating.
pub struct Solver<'a> {
    model: &'a Model,
    settings: Settings,
    linear: Linear,
    reduced: Vec<f64>,
}

impl<'a> Solver<'a> {
    pub fn new(model: &'a Model, settings: Settings) -> Solver<'a> {
        Solver {
            model,
            settings,
            linear: Linear {
                hessian: vec![0.0; VARS * VARS],
                gradient: [0.0; VARS],
            },
            reduced: Vec::with_capacity(VARS * VARS),
        }
    }

    pub fn model(&self) -> &Model {
        self.model
    }

    /// Improves `state` (the warm start: the previous frame's solution) towards the markers
    /// `measured` (in set order, NaN where missing).
    pub fn solve(&mut self, state: &mut State, measured: &[Vec3]) -> Outcome {
        let model = self.model;
        *state = model.projected(state);
        let mut lambda = 1e-3;
        let mut current = linearise(
            model,
            state,
            measured,
            self.settings.prior_weight,
            &mut self.linear,
        );
        let mut free: Vec<usize> = Vec::with_capacity(VARS);
        for iteration in 1..=self.settings.max_iterations {
            let g = &self.linear.gradient;
            free.clear();
            free.extend((0..VARS).filter(|&v| {
                let at_lower = v >= 6 && state.angles[v - 6] <= model.lower[v] && g[v] > 0.0;
                let at_upper = v >= 6 && state.angles[v - 6] >= model.upper[v] && g[v] < 0.0;
                (v < 6 || model.is_free(v)) && !at_lower && !at_upper
            }));
            let n = free.len();
            let scale = (0..n)
                .map(|i| self.linear.hessian[free[i] * VARS + free[i]])
                .fold(0.0, f64::max)
                .max(1e-300);
            let mut accepted = None;
            for _ in 0..12 {
                self.reduced.clear();
                for &a in &free {
                    for &b in &free {
                        self.reduced.push(self.linear.hessian[a * VARS + b]);
                    }
                }
                for i in 0..n {
                    // Marquardt's scaling, with a floor so that a variable no marker sees
                    // stays where it is instead of making the system singular.
                    self.reduced[i * n + i] += lambda * (self.reduced[i * n + i] + 1e-9 * scale);
                }
                let mut rhs: Vec<f64> = free.iter().map(|&v| -g[v]).collect();
                if cholesky_solve(&mut self.reduced, &mut rhs, n) {
                    let mut step = [0.0; VARS];
                    for (&v, s) in free.iter().zip(&rhs) {
                        step[v] = *s;
                    }
                    let trial = model.stepped(state, &step);
                    let trial_cost = cost(model, &trial, measured, self.settings.prior_weight);
                    if trial_cost < current && trial.is_finite() {
                        accepted = Some((trial, trial_cost));
                        lambda = (lambda * 0.2).max(1e-12);
                        break;
                    }
                }
                lambda *= 10.0;
            }
            let Some((next, next_cost)) = accepted else {
                // No step lowers the cost: a (bounded) minimum to the precision of the model.
                return Outcome {
                    iterations: iteration,
                    converged: true,
                    cost: current,
                };
            };
            let decrease = current - next_cost;
            *state = next;
            current = linearise(
                model,
                state,
                measured,
                self.settings.prior_weight,
                &mut self.linear,
            );
            if decrease <= self.settings.relative_tolerance * current + 1e-18 {
                return Outcome {
                    iterations: iteration,
                    converged: true,
                    cost: current,
                };
            }
        }
        Outcome {
            iterations: self.settings.max_iterations,
            converged: false,
            cost: current,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cholesky_solves_a_small_system() {
        let mut a = vec![4.0, 2.0, 2.0, 3.0];
        let mut b = vec![2.0, 1.0];
        assert!(cholesky_solve(&mut a, &mut b, 2));
        assert!((b[0] - 0.5).abs() < 1e-12 && b[1].abs() < 1e-12, "{b:?}");
        let mut singular = vec![1.0, 1.0, 1.0, 1.0];
        assert!(!cholesky_solve(&mut singular, &mut [1.0, 2.0], 2));
    }
}
