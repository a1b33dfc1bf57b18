//! Fitting the model to a person from a standing (static) trial, OpenSim's scale step in its
//! simplest form: the body's size comes from its stature (the highest head marker, or as
//! given), and every marker of the set moves to where the trial has it on its part: the
//! trial is solved, each marker's measured place is carried into its part's frame and
//! averaged over the frames, and the solve repeats with the moved markers.

use crate::model::Model;
use crate::trial::{solve_trial, IkError};
use body::{Body, JointLimits};
use glam::Vec3;
use markers::{MarkerSet, Markers};

/// Rounds of solving and moving the markers.
const ROUNDS: usize = 3;

/// The set with its markers where this person's static trial has them.
pub fn fit_markers(
    body: &Body,
    limits: &JointLimits,
    set: &MarkerSet,
    trial: &Markers,
) -> Result<MarkerSet, IkError> {
    let matched = set.match_names(&trial.names);
    let mut fitted = set.clone();
    for _ in 0..ROUNDS {
        let solution = solve_trial(body, limits, &fitted, trial, |_| {})?;
        let placed = fitted.place(body);
        let model = Model::new(body, limits, &placed);
        let mut sums = vec![(Vec3::ZERO, 0usize); set.markers.len()];
        for (f, state) in solution.states.iter().enumerate() {
            let frames = model.part_frames(state);
            for (p, m) in trial.frame(f).iter().zip(&matched) {
                if let (Some(m), true) = (m, p.is_finite()) {
                    let part = placed.markers[*m].part.index();
                    let local = frames[part].inverse().transform_point3(*p);
                    sums[*m].0 += local;
                    sums[*m].1 += 1;
                }
            }
        }
        let locals: Vec<Option<Vec3>> = sums
            .iter()
            .map(|(sum, n)| (*n > 0).then(|| *sum / *n as f32))
            .collect();
        fitted = fitted.moved_to(body, &locals);
    }
    Ok(fitted)
}

/// A stature from a standing trial: the highest marker of the set's head part, averaged over
/// the frames (markers on a cap or the crown sit at the top of the head).
pub fn stature_from(set: &MarkerSet, trial: &Markers) -> Option<f32> {
    let matched = set.match_names(&trial.names);
    let mut heights = Vec::new();
    for f in 0..trial.frame_count() {
        let top = trial
            .frame(f)
            .iter()
            .zip(&matched)
            .filter(|(p, m)| {
                p.is_finite() && m.is_some_and(|m| set.markers[m].part == body::Part::Head)
            })
            .map(|(p, _)| p.y)
            .fold(f32::MIN, f32::max);
        if top > f32::MIN {
            heights.push(top);
        }
    }
    (!heights.is_empty()).then(|| heights.iter().sum::<f32>() / heights.len() as f32)
}
