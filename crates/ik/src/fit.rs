//! Fitting the model to a person from a standing (static) trial, OpenSim's scale step:
//!
//! - **Size** ([`fit_size`]): the profile of the person's stature (the table's proportions) is
//!   the start; then every segment the markers span is sized to the trial. A [`Span`] is the
//!   distance between two groups of markers (a joint's two epicondyle markers stand for the
//!   joint, as in OpenSim's marker pairs): the trial is solved with the set as it is, and each
//!   measure moves until the set's markers on the solved body span what the trial's do.
//! - **Markers** ([`fit_markers`]): every marker of the set moves to where the trial has it on
//!   its part: the trial is solved, each marker's measured place is carried into its part's
//!   frame and averaged over the frames, and the solve repeats with the moved markers.

use crate::model::Model;
use crate::trial::{solve_trial, IkError};
use body::{Axis, Body, BodySize, Joint, JointLimits, Measure, Profile, Range};
use glam::Vec3;
use markers::{MarkerSet, Markers};
use Measure as M;

/// Rounds of solving and moving the markers.
const ROUNDS: usize = 3;
/// Rounds of solving and resizing: each leaves a few percent of the error before it.
const SIZE_ROUNDS: usize = 6;

#[derive(Debug, thiserror::Error)]
pub enum FitError {
    #[error(transparent)]
    Ik(#[from] IkError),
    #[error("the standing trial sizes the body out of proportion: {0}")]
    Implausible(String),
}

/// A distance the markers of a standing person decide, and the measure it sizes.
struct Span {
    measure: Measure,
    from: &'static [&'static str],
    to: &'static [&'static str],
    /// How the measure follows the span: by its difference (a length along the span) or in
    /// proportion (a width the span crosses).
    follow: Follow,
}

#[derive(Clone, Copy, PartialEq)]
enum Follow {
    Difference,
    Ratio,
}

use Follow::{Difference, Ratio};

/// The spans of the built-in sets' names (and of any set using them); each side's span counts
/// once toward the same measure. gait2354 after OpenSim's marker pairs (subject01_Setup_Scale),
/// with the arms, the shoulders and the head added; seed21 from its joint markers.
const SPANS: [Span; 30] = [
    span(M::BaseWidth, &["R.ASIS"], &["L.ASIS"], Ratio),
    span(M::TorsoWidth, &["R.Acromium"], &["L.Acromium"], Difference),
    span(
        M::UpLegHeight,
        &["R.ASIS"],
        &["R.Knee.Lat", "R.Knee.Med"],
        Difference,
    ),
    span(
        M::UpLegHeight,
        &["L.ASIS"],
        &["L.Knee.Lat", "L.Knee.Med"],
        Difference,
    ),
    span(
        M::LoLegHeight,
        &["R.Knee.Lat", "R.Knee.Med"],
        &["R.Ankle.Lat", "R.Ankle.Med"],
        Difference,
    ),
    span(
        M::LoLegHeight,
        &["L.Knee.Lat", "L.Knee.Med"],
        &["L.Ankle.Lat", "L.Ankle.Med"],
        Difference,
    ),
    span(M::Foot, &["R.Heel"], &["R.Toe.Tip"], Ratio),
    span(M::Foot, &["L.Heel"], &["L.Toe.Tip"], Ratio),
    span(
        M::TorsoHeight,
        &["R.ASIS", "L.ASIS", "V.Sacral"],
        &["Sternum"],
        Difference,
    ),
    span(M::HeadHeight, &["Sternum"], &["Top.Head"], Difference),
    span(M::HeadWidth, &["R.Temple"], &["L.Temple"], Ratio),
    span(M::UpArmHeight, &["R.Acromium"], &["R.Elbow"], Difference),
    span(M::UpArmHeight, &["L.Acromium"], &["L.Elbow"], Difference),
    span(
        M::LoArmHeight,
        &["R.Elbow"],
        &["R.Wrist.Lat", "R.Wrist.Med"],
        Difference,
    ),
    span(
        M::LoArmHeight,
        &["L.Elbow"],
        &["L.Wrist.Lat", "L.Wrist.Med"],
        Difference,
    ),
    span(M::UpLegWidth, &["R.Knee.Lat"], &["R.Knee.Med"], Ratio),
    span(M::UpLegWidth, &["L.Knee.Lat"], &["L.Knee.Med"], Ratio),
    span(M::TorsoWidth, &["r_shoulder"], &["l_shoulder"], Difference),
    span(M::UpLegHeight, &["r_hip"], &["r_knee"], Difference),
    span(M::UpLegHeight, &["l_hip"], &["l_knee"], Difference),
    span(M::LoLegHeight, &["r_knee"], &["r_ankle"], Difference),
    span(M::LoLegHeight, &["l_knee"], &["l_ankle"], Difference),
    span(M::Foot, &["r_ankle"], &["r_foot"], Ratio),
    span(M::Foot, &["l_ankle"], &["l_foot"], Ratio),
    span(M::TorsoHeight, &["spine"], &["neck"], Difference),
    span(
        M::HeadHeight,
        &["neck"],
        &["head_front", "head_left", "head_right"],
        Difference,
    ),
    span(M::UpArmHeight, &["r_shoulder"], &["r_elbow"], Difference),
    span(M::UpArmHeight, &["l_shoulder"], &["l_elbow"], Difference),
    span(M::LoArmHeight, &["r_elbow"], &["r_wrist"], Difference),
    span(M::LoArmHeight, &["l_elbow"], &["l_wrist"], Difference),
];

const fn span(
    measure: Measure,
    from: &'static [&'static str],
    to: &'static [&'static str],
    follow: Follow,
) -> Span {
    Span {
        measure,
        from,
        to,
        follow,
    }
}

/// The bony landmarks of the gait2354 names: a standing trial's pose is solved from them, the
/// clusters on the thighs and shanks (whose places differ from lab to lab) barely counting.
const LANDMARKS: [&str; 19] = [
    "R.ASIS",
    "L.ASIS",
    "V.Sacral",
    "R.Knee.Lat",
    "R.Knee.Med",
    "L.Knee.Lat",
    "L.Knee.Med",
    "R.Ankle.Lat",
    "R.Ankle.Med",
    "L.Ankle.Lat",
    "L.Ankle.Med",
    "R.Heel",
    "L.Heel",
    "R.Toe.Tip",
    "L.Toe.Tip",
    "R.Elbow",
    "L.Elbow",
    "R.Wrist.Lat",
    "L.Wrist.Lat",
];

/// How a standing trial is solved, as OpenSim's marker placer does it (subject01_Setup_Scale):
/// landmarks weigh 1000, every other marker 1, the trunk is held unbent forward or back (waist
/// and chest flexion 0), so the markers on it are placed on an upright trunk, and the toes are
/// held straight (a bent toe would shorten the heel-to-toe span the foot is sized from).
fn standing_setup(set: &MarkerSet, limits: &JointLimits) -> (MarkerSet, JointLimits) {
    let mut weighted = set.clone();
    let names: Vec<String> = LANDMARKS.iter().map(|n| n.to_string()).collect();
    let landmarks = set.match_names(&names);
    for (i, marker) in weighted.markers.iter_mut().enumerate() {
        marker.weight = if landmarks.contains(&Some(i)) {
            1000.0
        } else {
            1.0
        };
    }
    let mut held = limits.clone();
    for joint in [Joint::Waist, Joint::Chest, Joint::LToe, Joint::RToe] {
        held.get_mut(joint).axes[Axis::X.index()] = Range::new(0.0, 0.0);
    }
    (weighted, held)
}

/// The profile sized to a standing trial: `start` (the stature's table) with every measure a
/// [`Span`] of the set and the trial decides moved until the set's markers on the solved body
/// span what the trial's do; the others keep `start`'s values.
pub fn fit_size(start: &Profile, set: &MarkerSet, trial: &Markers) -> Result<Profile, FitError> {
    let still = mean_frame(trial);
    let measured = in_set_order(set, &still);
    let spans: Vec<(&Span, Vec<usize>, Vec<usize>)> = SPANS
        .iter()
        .filter_map(|s| {
            let (from, to) = (indices(set, s.from)?, indices(set, s.to)?);
            let seen = from.iter().chain(&to).all(|&i| measured[i].is_finite());
            seen.then_some((s, from, to))
        })
        .collect();
    let (weighted, held) = standing_setup(set, &start.limits);
    let mut size = start.size.clone();
    for _ in 0..SIZE_ROUNDS {
        let body = Body::new(size.clone());
        let solution = solve_trial(&body, &held, &weighted, &still, |_| {})?;
        let placed = set.place(&body);
        let model = Model::new(&body, &held, &placed);
        let frames = model.forward(&solution.states[0]);
        let virtual_markers: Vec<Vec3> = (0..set.markers.len())
            .map(|i| model.marker_position(&frames, i).as_vec3())
            .collect();
        size = resized(&size, &spans, &measured, &virtual_markers)?;
    }
    Ok(Profile {
        size,
        ..start.clone()
    })
}

/// Each spanned measure moved by the mean over its spans of what the trial asks.
fn resized(
    size: &BodySize,
    spans: &[(&Span, Vec<usize>, Vec<usize>)],
    measured: &[Vec3],
    model: &[Vec3],
) -> Result<BodySize, FitError> {
    let length = |points: &[Vec3], from: &[usize], to: &[usize]| {
        centroid(points, from).distance(centroid(points, to))
    };
    let mut resized = size.clone();
    for measure in Measure::ALL {
        let asks: Vec<f32> = spans
            .iter()
            .filter(|(s, ..)| s.measure == measure)
            .map(|(s, from, to)| {
                let (want, have) = (length(measured, from, to), length(model, from, to));
                match s.follow {
                    Difference => size.get(measure) + want - have,
                    Ratio => size.get(measure) * want / have,
                }
            })
            .collect();
        if !asks.is_empty() {
            // To 0.1 mm, as a person writes a measure (and as the stature's table does).
            let value = (asks.iter().sum::<f32>() / asks.len() as f32 * 1e4).round() / 1e4;
            resized = resized
                .with_value(measure, value)
                .map_err(FitError::Implausible)?;
        }
    }
    Ok(resized)
}

fn centroid(points: &[Vec3], of: &[usize]) -> Vec3 {
    of.iter().map(|&i| points[i]).sum::<Vec3>() / of.len() as f32
}

/// The set's markers of these names (by name or alias), if it has them all.
fn indices(set: &MarkerSet, names: &[&str]) -> Option<Vec<usize>> {
    let names: Vec<String> = names.iter().map(|n| n.to_string()).collect();
    set.match_names(&names).into_iter().collect()
}

/// The trial's markers in set order (NaN where the trial lacks one), from its one frame.
fn in_set_order(set: &MarkerSet, still: &Markers) -> Vec<Vec3> {
    let mut row = vec![Vec3::NAN; set.markers.len()];
    for (p, m) in still.frame(0).iter().zip(set.match_names(&still.names)) {
        if let Some(m) = m {
            row[m] = *p;
        }
    }
    row
}

/// A standing trial as one frame: each marker's mean over the frames it is seen in.
fn mean_frame(trial: &Markers) -> Markers {
    let positions = (0..trial.names.len())
        .map(|i| {
            let seen: Vec<Vec3> = (0..trial.frame_count())
                .map(|f| trial.frame(f)[i])
                .filter(|p| p.is_finite())
                .collect();
            if seen.is_empty() {
                Vec3::NAN
            } else {
                seen.iter().sum::<Vec3>() / seen.len() as f32
            }
        })
        .collect();
    Markers::new(trial.names.clone(), trial.rate, vec![0.0], positions)
}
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
        let (weighted, held) = standing_setup(&fitted, limits);
        let solution = solve_trial(body, &held, &weighted, trial, |_| {})?;
        let placed = fitted.place(body);
        let model = Model::new(body, &held, &placed);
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

#[cfg(test)]
mod tests {
    use super::*;
    use body::Pose;

    /// A standing person's markers of `set`, `hidden` ones never seen.
    fn standing(profile: &Profile, set: &MarkerSet, hidden: &[&str]) -> Markers {
        let body = Body::new(profile.size.clone());
        let posed = body.pose(&Pose::default());
        let recorded = set.place(&body).record(&[posed.clone(), posed], 30.0);
        let positions = (0..recorded.frame_count())
            .flat_map(|f| {
                recorded
                    .frame(f)
                    .iter()
                    .zip(&recorded.names)
                    .map(|(p, name)| {
                        if hidden.contains(&name.as_str()) {
                            Vec3::NAN
                        } else {
                            *p
                        }
                    })
            })
            .collect();
        Markers::new(
            recorded.names.clone(),
            30.0,
            recorded.times.clone(),
            positions,
        )
    }

    #[test]
    fn what_the_markers_do_not_span_keeps_the_tables_value(
    ) -> Result<(), Box<dyn std::error::Error>> {
        let set = MarkerSet::named_or_file("gait2354")?;
        let mut person = Profile::from_stature(1.75, "p")?;
        for measure in [M::UpLegHeight, M::LoLegHeight, M::UpArmHeight] {
            let value = person.size.get(measure);
            person.size.set(measure, value * 1.15)?;
        }
        // No knee markers: neither the thigh nor the shank has a span.
        let knees = ["R.Knee.Lat", "R.Knee.Med", "L.Knee.Lat", "L.Knee.Med"];
        let trial = standing(&person, &set, &knees);
        let table = Profile::from_stature(1.75, "p")?;
        let fitted = fit_size(&table, &set, &trial)?;
        for measure in [M::UpLegHeight, M::LoLegHeight] {
            assert_eq!(
                fitted.size.get(measure),
                table.size.get(measure),
                "{measure}"
            );
        }
        // With the knees seen, every segment is sized. (Without them the legs, left short,
        // skew the solved standing pose and the spans across the shoulder with it: the upper
        // arm came out 2.3 cm off.)
        let fitted = fit_size(&table, &set, &standing(&person, &set, &[]))?;
        for measure in [M::UpLegHeight, M::LoLegHeight, M::UpArmHeight] {
            let (want, got) = (person.size.get(measure), fitted.size.get(measure));
            assert!((want - got).abs() < 2e-3, "{measure} {want} vs {got}");
        }
        Ok(())
    }
}
