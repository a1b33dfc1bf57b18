//! One frame: minimise Σ wᵢ‖x̂ᵢ(q) − xᵢ‖² over the variables inside their bounds, by a projected
//! Levenberg–Marquardt with an active set. A variable sitting at a bound whose gradient pushes
//! it outward is held there for the step; the others take the damped Gauss–Newton step, and
//! the result is projected into the bounds. Every iterate is feasible, so the solution never
//! leaves a joint's range, and a joint the data push past its range ends exactly on it.
//!
//! A prior Σ ωⱼ (qⱼ − tⱼ)² (OpenSim's coordinate tasks) decides what the markers cannot: how a
//! bend splits between the waist and the chest when no marker sits on the abdomen, an arm's
//! twist when the elbow is straight. The caller says toward what: standing, the previous
//! frame, or the trial's smoothed angles (crate::smooth).

use crate::model::{Model, State, Twist, DEPTH, VARS};
use body::{Part, JOINT_COUNT, PART_COUNT};
use glam::{DMat3, DVec3, Vec3};

#[derive(Clone, Copy, Debug)]
pub struct Settings {
    pub max_iterations: u32,
    /// Converged when an accepted step lowers the cost by less than this fraction.
    pub relative_tolerance: f64,
    /// ω of the weak prior toward standing or the previous frame, m² of weighted marker error
    /// per degree² of joint angle.
    pub prior_weight: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            max_iterations: 200,
            relative_tolerance: 1e-5,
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

/// The Gauss–Newton normal equations (`hessian` = JᵀWJ, `gradient` = JᵀW r) in the tree's own
/// layout: `hessian[v][d]` couples variable `v` with the `d`-th variable of its chain (`d` = 0:
/// itself). Two variables on different branches (an arm's and a leg's) move no marker
/// together, so these are all the entries that are not zero.
#[derive(Clone)]
struct Normal {
    hessian: [[f64; DEPTH]; VARS],
    gradient: [f64; VARS],
}

impl Normal {
    fn zero() -> Normal {
        Normal {
            hessian: [[0.0; DEPTH]; VARS],
            gradient: [0.0; VARS],
        }
    }
}

/// Where the prior pulls the joint angles (degrees, [`State::angles`]' layout) and how hard:
/// Σ ωⱼ (qⱼ − tⱼ)², ω in m² of weighted marker error per degree².
#[derive(Clone, Copy, Debug)]
pub struct Prior {
    pub target: [f64; 3 * JOINT_COUNT],
    pub weight: [f64; 3 * JOINT_COUNT],
}

impl Prior {
    /// Toward the standing pose.
    pub fn standing(weight: f64) -> Prior {
        Prior::toward([0.0; 3 * JOINT_COUNT], weight)
    }

    /// Toward `target`, every angle with the same weight.
    pub fn toward(target: [f64; 3 * JOINT_COUNT], weight: f64) -> Prior {
        Prior {
            target,
            weight: [weight; 3 * JOINT_COUNT],
        }
    }

    /// Σ ωⱼ (qⱼ − tⱼ)² over the joint angles that can move.
    fn cost(&self, model: &Model, state: &State) -> f64 {
        (0..3 * JOINT_COUNT)
            .filter(|k| model.is_free(6 + k))
            .map(|k| self.weight[k] * (state.angles[k] - self.target[k]).powi(2))
            .sum()
    }
}

fn cost(model: &Model, state: &State, measured: &[Vec3], prior: &Prior) -> f64 {
    let frames = model.forward(state);
    prior.cost(model, state)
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

/// What the normal equations need of the markers of one part's subtree, which every variable
/// above moves alike: with `p` a marker's place from [`Model::centre`], `r` its
/// residual and `w` its weight, Σw, Σw p, Σw p pᵀ, Σw r and Σw p × r. The point masses of the
/// composite rigid body algorithm, so that a Hessian entry costs the same for one marker as for
/// ten.
#[derive(Clone, Copy)]
struct Moments {
    weight: f64,
    first: DVec3,
    second: DMat3,
    residual: DVec3,
    torque: DVec3,
}

impl Moments {
    // Not derived: glam's default matrix is the identity.
    const ZERO: Moments = Moments {
        weight: 0.0,
        first: DVec3::ZERO,
        second: DMat3::ZERO,
        residual: DVec3::ZERO,
        torque: DVec3::ZERO,
    };

    fn add(&mut self, w: f64, p: DVec3, r: DVec3) {
        self.weight += w;
        self.first += w * p;
        self.second += DMat3::from_cols(p * p.x, p * p.y, p * p.z) * w;
        self.residual += w * r;
        self.torque += w * p.cross(r);
    }

    fn merge(&mut self, other: &Moments) {
        self.weight += other.weight;
        self.first += other.first;
        self.second += other.second;
        self.residual += other.residual;
        self.torque += other.torque;
    }

    /// `u` with Σw (t·J)(s·J) = u · s for every twist `s`: Σw (v + ω × p)·(v' + ω' × p).
    fn times(&self, t: &Twist) -> Twist {
        let trace = self.second.x_axis.x + self.second.y_axis.y + self.second.z_axis.z;
        Twist {
            angular: self.first.cross(t.linear) + trace * t.angular - self.second * t.angular,
            linear: self.weight * t.linear + t.angular.cross(self.first),
        }
    }

    /// Σw (v + ω × p)·r.
    fn gradient(&self, t: &Twist) -> f64 {
        t.linear.dot(self.residual) + t.angular.dot(self.torque)
    }
}

fn dot(a: &Twist, b: &Twist) -> f64 {
    a.angular.dot(b.angular) + a.linear.dot(b.linear)
}

/// The cost at `state` and, in `out`, its normal equations: each entry from the moments of the
/// markers below the deeper of its two variables.
fn linearise(
    model: &Model,
    state: &State,
    measured: &[Vec3],
    prior: &Prior,
    out: &mut Normal,
) -> f64 {
    let frames = model.forward(state);
    let centre = model.centre(&frames);
    let mut moments = [Moments::ZERO; PART_COUNT];
    let mut total = prior.cost(model, state);
    for (i, x) in measured.iter().enumerate() {
        if !x.is_finite() {
            continue;
        }
        let w = model.weight(i);
        let at = model.marker_position(&frames, i);
        let residual = at - x.as_dvec3();
        total += w * residual.length_squared();
        moments[model.marker_part(i).index()].add(w, at - centre, residual);
    }
    for part in Part::TOP_DOWN.iter().rev() {
        if let Some(parent) = part.parent() {
            let below = moments[part.index()];
            moments[parent.index()].merge(&below);
        }
    }
    let twists = model.twists(&frames);
    for &v in model.order() {
        let subtree = &moments[model.var_part(v).index()];
        let (weight, off) = if v >= 6 {
            (
                prior.weight[v - 6],
                state.angles[v - 6] - prior.target[v - 6],
            )
        } else {
            (0.0, 0.0)
        };
        out.gradient[v] = subtree.gradient(&twists[v]) + weight * off;
        let u = subtree.times(&twists[v]);
        for (h, &other) in out.hessian[v].iter_mut().zip(model.chain(v)) {
            *h = dot(&u, &twists[other]);
        }
        out.hessian[v][0] += weight;
    }
    total
}

/// Factorises a symmetric positive definite `a` in [`Normal`]'s layout in place, by
/// Featherstone's LᵀL factorisation for branching chains: leaves first, it fills in nothing,
/// so it costs Σ depth² instead of the dense n³. Only the variables of `model.order()` take
/// part. `false` if `a` is not positive definite.
fn tree_factorise(model: &Model, a: &mut [[f64; DEPTH]; VARS]) -> bool {
    for &k in model.order().iter().rev() {
        let chain = model.chain(k);
        let pivot = a[k][0];
        if !(pivot > 0.0 && pivot < f64::INFINITY) {
            return false;
        }
        let diagonal = pivot.sqrt();
        a[k][0] = diagonal;
        let inverse = 1.0 / diagonal;
        for value in &mut a[k][1..chain.len()] {
            *value *= inverse;
        }
        let row = a[k];
        for (d, &ancestor) in chain.iter().enumerate().skip(1) {
            // a[ancestor][e] couples it with chain[d + e], its e-th ancestor.
            for (value, l) in a[ancestor].iter_mut().zip(&row[d..chain.len()]) {
                *value -= row[d] * l;
            }
        }
    }
    true
}

/// Solves `a x = b` in place with `a` factorised by [`tree_factorise`].
fn tree_substitute(model: &Model, a: &[[f64; DEPTH]; VARS], b: &mut [f64; VARS]) {
    // Lᵀ y = b, leaves first; then L x = y, root first.
    for &k in model.order().iter().rev() {
        let chain = model.chain(k);
        b[k] /= a[k][0];
        for (d, &ancestor) in chain.iter().enumerate().skip(1) {
            b[ancestor] -= a[k][d] * b[k];
        }
    }
    for &k in model.order() {
        let chain = model.chain(k);
        for (d, &ancestor) in chain.iter().enumerate().skip(1) {
            b[k] -= a[k][d] * b[ancestor];
        }
        b[k] /= a[k][0];
    }
}

/// The entries `v, w` of the inverse of `a` factorised by [`tree_factorise`] for every `w` of
/// `v`'s chain, in the chain's order: [`tree_substitute`] of the unit vector of `v`, which
/// touches only that chain.
fn tree_inverse_column(model: &Model, a: &[[f64; DEPTH]; VARS], v: usize) -> [f64; DEPTH] {
    let chain = model.chain(v);
    let n = chain.len();
    let mut y = [0.0; DEPTH];
    y[0] = 1.0;
    for (j, &k) in chain.iter().enumerate() {
        y[j] /= a[k][0];
        for e in 1..n - j {
            y[j + e] -= a[k][e] * y[j];
        }
    }
    for (j, &k) in chain.iter().enumerate().rev() {
        for e in 1..n - j {
            y[j] -= a[k][e] * y[j + e];
        }
        y[j] /= a[k][0];
    }
    y
}

/// Solves `a x = b` in place for a symmetric positive definite `a` in [`Normal`]'s layout.
/// `false` if `a` is not positive definite.
fn tree_solve(model: &Model, a: &mut [[f64; DEPTH]; VARS], b: &mut [f64; VARS]) -> bool {
    let factorised = tree_factorise(model, a);
    if factorised {
        tree_substitute(model, a, b);
    }
    factorised
}

/// Scratch space for solving frames one after another without allocating.
pub struct Solver<'a> {
    model: &'a Model,
    settings: Settings,
    normal: Normal,
    /// The damped system of one step.
    damped: Normal,
}

impl<'a> Solver<'a> {
    pub fn new(model: &'a Model, settings: Settings) -> Solver<'a> {
        Solver {
            model,
            settings,
            normal: Normal::zero(),
            damped: Normal::zero(),
        }
    }

    pub fn model(&self) -> &Model {
        self.model
    }

    /// The damped Gauss–Newton step over the variables not `held`, or `None` when that system
    /// is not positive definite.
    fn step(&mut self, held: &[bool; VARS], lambda: f64, scale: f64) -> Option<[f64; VARS]> {
        let model = self.model;
        let (normal, damped) = (&self.normal, &mut self.damped);
        for &v in model.order() {
            let chain = model.chain(v);
            if held[v] {
                // 1 on the diagonal, 0 elsewhere and in b: the step leaves it where it is.
                damped.hessian[v] = [0.0; DEPTH];
                damped.hessian[v][0] = 1.0;
                damped.gradient[v] = 0.0;
                continue;
            }
            for (d, &other) in chain.iter().enumerate() {
                damped.hessian[v][d] = if held[other] {
                    0.0
                } else {
                    normal.hessian[v][d]
                };
            }
            // Marquardt's scaling, with a floor so that a variable no marker sees stays where
            // it is instead of making the system singular.
            let diagonal = normal.hessian[v][0];
            damped.hessian[v][0] = diagonal + lambda * (diagonal + 1e-9 * scale);
            damped.gradient[v] = -normal.gradient[v];
        }
        tree_solve(model, &mut damped.hessian, &mut damped.gradient).then_some(damped.gradient)
    }

    /// [`Solver::step`], solved again if it would push a variable that sits on a bound through
    /// it: that one is held too (the gradient alone misses the ones their neighbours push).
    fn step_within_bounds(
        &mut self,
        state: &State,
        held: &mut [bool; VARS],
        lambda: f64,
        scale: f64,
    ) -> Option<[f64; VARS]> {
        let model = self.model;
        let step = self.step(held, lambda, scale)?;
        let mut pushed = false;
        for &v in model.order().iter().filter(|&&v| v >= 6) {
            let angle = state.angles[v - 6];
            let through = (angle <= model.lower[v] && step[v] < 0.0)
                || (angle >= model.upper[v] && step[v] > 0.0);
            if through && !held[v] {
                held[v] = true;
                pushed = true;
            }
        }
        if pushed {
            self.step(held, lambda, scale)
        } else {
            Some(step)
        }
    }

    /// How uncertain each joint angle of `state` is, given the markers `measured` and `prior`
    /// (degrees² per m² of weighted marker error): given its joint's other axes and nothing of
    /// the other variables. From the inverse of the Gauss–Newton Hessian, each joint's block
    /// (every other variable's uncertainty taken in: the split of a bend between waist and
    /// chest stays as loose as the markers leave it), conditioned on the joint's other axes:
    /// a joint's axes are read together from the same markers, and where two of them nearly
    /// align (a shoulder lifted high) each is loose alone while their sum is not. Infinite for
    /// the angles not solved.
    pub fn variances(
        &mut self,
        state: &State,
        measured: &[Vec3],
        prior: &Prior,
    ) -> [f64; 3 * JOINT_COUNT] {
        let model = self.model;
        let mut out = [f64::INFINITY; 3 * JOINT_COUNT];
        linearise(model, state, measured, prior, &mut self.normal);
        let factor = &mut self.damped.hessian;
        *factor = self.normal.hessian;
        if !tree_factorise(model, factor) {
            return out;
        }
        // Each joint's block of the inverse (its axes that are solved; the identity elsewhere,
        // which leaves the others' entries of its inverse as they are).
        let mut blocks = [DMat3::IDENTITY; JOINT_COUNT];
        for &v in model.order().iter().filter(|&&v| v >= 6) {
            let column = tree_inverse_column(model, factor, v);
            let (joint, axis) = ((v - 6) / 3, (v - 6) % 3);
            for (&w, &entry) in model.chain(v).iter().zip(&column) {
                if w >= 6 && (w - 6) / 3 == joint {
                    let other = (w - 6) % 3;
                    blocks[joint].col_mut(axis)[other] = entry;
                    blocks[joint].col_mut(other)[axis] = entry;
                }
            }
        }
        for &v in model.order().iter().filter(|&&v| v >= 6) {
            let (joint, axis) = ((v - 6) / 3, (v - 6) % 3);
            out[v - 6] = 1.0 / blocks[joint].inverse().col(axis)[axis];
        }
        out
    }

    /// Improves `state` (the warm start: the previous frame's solution) towards the markers
    /// `measured` (in set order, NaN where missing), with the settings' prior toward standing.
    pub fn solve(&mut self, state: &mut State, measured: &[Vec3]) -> Outcome {
        let prior = Prior::standing(self.settings.prior_weight);
        self.solve_with(state, measured, &prior)
    }

    /// [`Solver::solve`] with another prior.
    pub fn solve_with(&mut self, state: &mut State, measured: &[Vec3], prior: &Prior) -> Outcome {
        let model = self.model;
        *state = model.projected(state);
        let mut lambda = 1e-3;
        let mut current = linearise(model, state, measured, prior, &mut self.normal);
        for iteration in 1..=self.settings.max_iterations {
            let g = &self.normal.gradient;
            let mut held = [false; VARS];
            for &v in model.order().iter().filter(|&&v| v >= 6) {
                let angle = state.angles[v - 6];
                held[v] = (angle <= model.lower[v] && g[v] > 0.0)
                    || (angle >= model.upper[v] && g[v] < 0.0);
            }
            let scale = model
                .order()
                .iter()
                .filter(|&&v| !held[v])
                .map(|&v| self.normal.hessian[v][0])
                .fold(0.0, f64::max)
                .max(1e-300);
            let mut accepted = None;
            for _ in 0..12 {
                if let Some(step) = self.step_within_bounds(state, &mut held, lambda, scale) {
                    let trial = model.stepped(state, &step);
                    let trial_cost = cost(model, &trial, measured, prior);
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
            if decrease <= self.settings.relative_tolerance * next_cost + 1e-18 {
                return Outcome {
                    iterations: iteration,
                    converged: true,
                    cost: next_cost,
                };
            }
            current = linearise(model, state, measured, prior, &mut self.normal);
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
    use body::{Body, Profile};

    /// `a x` for `a` in [`Normal`]'s layout (each stored entry stands for two, but the diagonal).
    fn times(model: &Model, a: &[[f64; DEPTH]; VARS], x: &[f64; VARS]) -> [f64; VARS] {
        let mut out = [0.0; VARS];
        for &v in model.order() {
            for (d, &other) in model.chain(v).iter().enumerate() {
                out[v] += a[v][d] * x[other];
                if d > 0 {
                    out[other] += a[v][d] * x[v];
                }
            }
        }
        out
    }

    /// gait2354 on a 1.75 m person, standing turned a little, and every marker 1 cm off along a
    /// different direction.
    fn problem() -> (Model, State, Vec<Vec3>) {
        let profile = Profile::from_stature(1.75, "t").expect("profile");
        let body = Body::new(profile.size.clone());
        let set = markers::MarkerSet::named_or_file("gait2354").expect("set");
        let model = Model::new(&body, &profile.limits, &set.place(&body));
        let mut state = State {
            translation: DVec3::new(0.4, 0.0, -1.0),
            root: glam::DQuat::from_rotation_y(0.7),
            ..State::default()
        };
        state.angles[3 * body::Joint::LKnee.index()] = 40.0;
        let frames = model.forward(&state);
        let measured = (0..model.marker_count())
            .map(|i| {
                let off = DVec3::new((i as f64).sin(), (i as f64).cos(), 0.5) * 0.01;
                (model.marker_position(&frames, i) + off).as_vec3()
            })
            .collect();
        (model, state, measured)
    }

    /// [`problem`]'s normal equations with a prior toward standing of `prior_weight`.
    fn linearised(prior_weight: f64) -> (Model, State, Vec<Vec3>, Normal) {
        let (model, state, measured) = problem();
        let mut normal = Normal::zero();
        let prior = Prior::standing(prior_weight);
        linearise(&model, &state, &measured, &prior, &mut normal);
        (model, state, measured, normal)
    }

    #[test]
    fn the_moments_give_the_jacobians_normal_equations() {
        let (model, state, measured, normal) = linearised(0.0);
        let frames = model.forward(&state);
        let twists = model.twists(&frames);
        // JᵀWJ and JᵀW r marker by marker, every solved variable's column.
        let mut hessian = vec![[0.0; VARS]; VARS];
        let mut gradient = [0.0; VARS];
        for (i, x) in measured.iter().enumerate() {
            let at = model.marker_position(&frames, i);
            let residual = at - x.as_dvec3();
            let chain: Vec<Part> =
                std::iter::successors(Some(model.marker_part(i)), |p| p.parent()).collect();
            let column = |v: usize| {
                if chain.contains(&model.var_part(v)) {
                    twists[v].at(at - model.centre(&frames))
                } else {
                    DVec3::ZERO
                }
            };
            for &a in model.order() {
                gradient[a] += model.weight(i) * column(a).dot(residual);
                for &b in model.order() {
                    hessian[a][b] += model.weight(i) * column(a).dot(column(b));
                }
            }
        }
        let largest = hessian
            .iter()
            .flatten()
            .fold(0.0, |m: f64, h| m.max(h.abs()));
        for &v in model.order() {
            assert!((normal.gradient[v] - gradient[v]).abs() < 1e-12 * largest.max(1.0));
            for (d, &other) in model.chain(v).iter().enumerate() {
                let (ours, direct) = (normal.hessian[v][d], hessian[v][other]);
                assert!(
                    (ours - direct).abs() < 1e-12 * largest,
                    "{v}, {other}: {ours} vs {direct}"
                );
            }
        }
    }

    #[test]
    fn the_tree_factorisation_solves_the_normal_equations() {
        let (model, _, _, mut normal) = linearised(1e-7);
        let original = normal.clone();
        let mut x = normal.gradient;
        assert!(tree_solve(&model, &mut normal.hessian, &mut x));
        let back = times(&model, &original.hessian, &x);
        let largest = original
            .gradient
            .iter()
            .fold(0.0, |m: f64, g| m.max(g.abs()));
        for &v in model.order() {
            assert!(
                (back[v] - original.gradient[v]).abs() < 1e-9 * largest,
                "variable {v}: {} vs {}",
                back[v],
                original.gradient[v]
            );
        }
        // The inverse's diagonal, from the factor, as a full solve of each unit vector has it.
        for &v in model.order() {
            let mut unit = [0.0; VARS];
            unit[v] = 1.0;
            tree_substitute(&model, &normal.hessian, &mut unit);
            let diagonal = tree_inverse_column(&model, &normal.hessian, v)[0];
            assert!((diagonal - unit[v]).abs() <= 1e-9 * unit[v].abs(), "{v}");
        }
        let mut singular = [[0.0; DEPTH]; VARS];
        assert!(!tree_solve(&model, &mut singular, &mut [1.0; VARS]));
    }
}
