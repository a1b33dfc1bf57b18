//! A whole trial: the file's markers matched to the set, frame after frame solved from the
//! previous one, frames with too few markers filled in between their neighbours and marked,
//! and the report of how well every frame fits.

use crate::model::{joint_var, Model, State};
use crate::smooth::smooth;
use crate::solver::{Outcome, Prior, Settings, Solver};
use animation::{Clip, Keyframe, Repeat};
use body::{Axis, Body, Ground, Joint, JointLimits};
use glam::{DQuat, DVec3, Vec3};
use markers::{MarkerSet, Markers};
use serde::Serialize;

/// A frame is solved when at least this share of the set's markers (that the file has) is seen.
pub const MIN_SEEN_SHARE: f64 = 0.5;
/// ... and never with fewer than this many.
pub const MIN_SEEN: usize = 4;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Status {
    Solved,
    /// Too few markers: the pose lies between the nearest solved frames.
    Interpolated,
    /// The solver stopped at its iteration cap; the pose is its last iterate.
    NotConverged,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrameReport {
    pub frame: usize,
    pub time: f64,
    pub status: Status,
    pub rms_m: f64,
    pub max_m: f64,
    pub worst_marker: Option<String>,
    pub at_limit: Vec<String>,
    pub markers_used: usize,
    pub iterations: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub rms_m: f64,
    pub max_m: f64,
    /// Frames not solved from their own markers: interpolated or not converged.
    pub frames_failed: usize,
    pub frames_interpolated: usize,
    pub frames_not_converged: usize,
    /// The file's markers the set does not know (left out of the fit).
    pub unmatched_markers: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub frames: Vec<FrameReport>,
    pub summary: Summary,
}

#[derive(Debug, thiserror::Error)]
pub enum IkError {
    #[error(
        "the file's markers and set {set} share {shared} names; expected at least {MIN_SEEN} \
         (the file has {file_names})"
    )]
    TooFewShared {
        set: String,
        shared: usize,
        file_names: String,
    },
}

pub struct Solution {
    pub states: Vec<State>,
    pub report: Report,
}

impl Solution {
    /// The motion to play: one key per frame at the file's rate, the root as captured.
    pub fn to_clip(&self, name: &str, rate: f64) -> Clip {
        let keys = self
            .states
            .iter()
            .enumerate()
            .map(|(f, s)| Keyframe {
                time: (f as f64 / rate) as f32,
                pose: s.to_pose(),
            })
            .collect::<Vec<_>>();
        let mut keys = keys;
        if keys.len() == 1 {
            // A clip needs two keys; a still frame holds for one frame's time.
            let mut still = keys[0];
            still.time = (1.0 / rate) as f32;
            keys.push(still);
        }
        Clip {
            name: name.to_string(),
            repeat: Repeat::Once,
            keys,
            frame_rate: Some(rate.round().clamp(1.0, 1e6) as u32),
            ground: Ground::Capture,
        }
    }
}

/// Each set marker's position in every frame of the file (NaN where missing or unknown).
fn measured_in_set_order(set: &MarkerSet, file: &Markers) -> Vec<Vec<Vec3>> {
    let matched = set.match_names(&file.names);
    (0..file.frame_count())
        .map(|f| {
            let mut row = vec![Vec3::NAN; set.markers.len()];
            for (p, m) in file.frame(f).iter().zip(&matched) {
                if let Some(m) = m {
                    row[*m] = *p;
                }
            }
            row
        })
        .collect()
}

/// The first frame has no previous one: the body stands upright facing each of four headings,
/// moved onto the markers' centroid, and the best fit is kept.
fn first_guess(solver: &mut Solver, measured: &[Vec3]) -> (State, Outcome) {
    let mut best = from_heading(solver, measured, 0);
    for quarter in 1..4 {
        let other = from_heading(solver, measured, quarter);
        if other.1.cost < best.1.cost {
            best = other;
        }
    }
    best
}

fn from_heading(solver: &mut Solver, measured: &[Vec3], quarter: u8) -> (State, Outcome) {
    let model = solver.model();
    let seen: Vec<usize> = (0..measured.len())
        .filter(|&i| measured[i].is_finite())
        .collect();
    let mut state = State {
        root: DQuat::from_rotation_y(f64::from(quarter) * std::f64::consts::FRAC_PI_2),
        ..State::default()
    };
    let frames = model.forward(&state);
    let count = seen.len().max(1) as f64;
    let target = seen.iter().map(|&i| measured[i].as_dvec3()).sum::<DVec3>() / count;
    let model_centre = seen
        .iter()
        .map(|&i| model.marker_position(&frames, i))
        .sum::<DVec3>()
        / count;
    state.translation = target - model_centre;
    let outcome = solver.solve(&mut state, measured);
    (state, outcome)
}

/// How many times [`solve_trial`] solves each frame: on its own, then smoothed over time.
pub const PASSES: usize = 2;

/// Solves every frame of `file` on `body` with the set's markers, joint limits as bounds.
/// `progress` is told each step done, `pass × frames + frame`, [`PASSES`] × frames steps in all.
pub fn solve_trial(
    body: &Body,
    limits: &JointLimits,
    set: &MarkerSet,
    file: &Markers,
    mut progress: impl FnMut(usize),
) -> Result<Solution, IkError> {
    let placed = set.place(body);
    let model = Model::new(body, limits, &placed);
    let settings = Settings::default();
    let mut solver = Solver::new(&model, settings);
    let measured = measured_in_set_order(set, file);
    let (unmatched, missing) = markers::set::unmatched(set, file);
    let shared = set.markers.len() - missing.len();
    if shared < MIN_SEEN {
        return Err(IkError::TooFewShared {
            set: set.name.clone(),
            shared,
            file_names: file.names.join(", "),
        });
    }
    let needed = MIN_SEEN.max((MIN_SEEN_SHARE * shared as f64).ceil() as usize);
    let mut states: Vec<Option<State>> = Vec::with_capacity(file.frame_count());
    let mut outcomes = Vec::with_capacity(file.frame_count());
    let mut previous: Option<State> = None;
    for (f, row) in measured.iter().enumerate() {
        let seen = row.iter().filter(|p| p.is_finite()).count();
        if seen < needed {
            states.push(None);
            outcomes.push(None);
        } else {
            let (state, outcome) = match previous {
                None => first_guess(&mut solver, row),
                Some(mut state) => {
                    // Toward the previous frame, not standing: a prior toward standing pulls
                    // large angles in (a golf swing's lead arm by a quarter).
                    let prior = Prior::toward(state.angles, settings.prior_weight);
                    let outcome = solver.solve_with(&mut state, row, &prior);
                    (state, outcome)
                }
            };
            // Never NaN: a solve that went non-finite keeps the warm start, reported as not
            // converged.
            let (state, outcome) = if state.is_finite() {
                (state, outcome)
            } else {
                (
                    previous.unwrap_or_default(),
                    Outcome {
                        converged: false,
                        ..outcome
                    },
                )
            };
            previous = Some(state);
            states.push(Some(state));
            outcomes.push(Some(outcome));
        }
        progress(f);
    }
    smooth(
        &mut solver,
        &measured,
        &mut states,
        &mut outcomes,
        file.rate,
        &settings,
        &mut progress,
    );
    let states = filled(&states);
    let report = report(&model, set, file, &measured, &states, &outcomes, unmatched);
    Ok(Solution { states, report })
}

/// Frames without a solve, filled between the nearest solved frames (held at the ends).
fn filled(states: &[Option<State>]) -> Vec<State> {
    let solved: Vec<usize> = (0..states.len()).filter(|&f| states[f].is_some()).collect();
    (0..states.len())
        .map(|f| {
            if let Some(s) = states[f] {
                return s;
            }
            let before = solved.iter().rev().find(|&&s| s < f).copied();
            let after = solved.iter().find(|&&s| s > f).copied();
            let get = |i: usize| states[i].unwrap_or_default();
            match (before, after) {
                (Some(a), Some(b)) => get(a).lerp(&get(b), (f - a) as f64 / (b - a) as f64),
                (Some(a), None) => get(a),
                (None, Some(b)) => get(b),
                (None, None) => State::default(),
            }
        })
        .collect()
}

/// Joint axes sitting on a bound of a range that is not a single value, as `"l_knee x"`.
fn at_limit(model: &Model, state: &State) -> Vec<String> {
    let mut out = Vec::new();
    for joint in Joint::ALL {
        for axis in Axis::ALL {
            let v = joint_var(joint, axis);
            let angle = state.angles[v - 6];
            if model.is_free(v) && (angle <= model.lower[v] || angle >= model.upper[v]) {
                out.push(format!("{} {}", joint.name(), axis.name()));
            }
        }
    }
    out
}

fn report(
    model: &Model,
    set: &MarkerSet,
    file: &Markers,
    measured: &[Vec<Vec3>],
    states: &[State],
    outcomes: &[Option<Outcome>],
    unmatched_markers: Vec<String>,
) -> Report {
    let mut frames = Vec::with_capacity(states.len());
    let (mut sum_squares, mut count, mut max_all) = (0.0, 0usize, 0f64);
    for (f, (state, row)) in states.iter().zip(measured).enumerate() {
        let posed = model.forward(state);
        let errors: Vec<(usize, f64)> = (0..row.len())
            .filter(|&i| row[i].is_finite())
            .map(|i| {
                (
                    i,
                    model.marker_position(&posed, i).distance(row[i].as_dvec3()),
                )
            })
            .collect();
        let squares: f64 = errors.iter().map(|(_, e)| e * e).sum();
        let worst = errors
            .iter()
            .copied()
            .fold(None, |w: Option<(usize, f64)>, e| {
                if w.is_none_or(|w| e.1 > w.1) {
                    Some(e)
                } else {
                    w
                }
            });
        let status = match outcomes[f] {
            None => Status::Interpolated,
            Some(o) if !o.converged => Status::NotConverged,
            Some(_) => Status::Solved,
        };
        if status != Status::Interpolated {
            sum_squares += squares;
            count += errors.len();
            max_all = max_all.max(worst.map_or(0.0, |w| w.1));
        }
        frames.push(FrameReport {
            frame: f,
            time: file.times[f],
            status,
            rms_m: if errors.is_empty() {
                0.0
            } else {
                (squares / errors.len() as f64).sqrt()
            },
            max_m: worst.map_or(0.0, |w| w.1),
            worst_marker: worst.map(|(i, _)| set.markers[i].name.clone()),
            at_limit: at_limit(model, state),
            markers_used: if status == Status::Interpolated {
                0
            } else {
                errors.len()
            },
            iterations: outcomes[f].map_or(0, |o| o.iterations),
        });
    }
    let interpolated = frames
        .iter()
        .filter(|f| f.status == Status::Interpolated)
        .count();
    let not_converged = frames
        .iter()
        .filter(|f| f.status == Status::NotConverged)
        .count();
    Report {
        summary: Summary {
            rms_m: if count == 0 {
                0.0
            } else {
                (sum_squares / count as f64).sqrt()
            },
            max_m: max_all,
            frames_failed: interpolated + not_converged,
            frames_interpolated: interpolated,
            frames_not_converged: not_converged,
            unmatched_markers,
        },
        frames,
    }
}
