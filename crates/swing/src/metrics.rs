//! What coaches measure on a swing, from its features and events: tempo, turns, X-factor, pelvis
//! and head movement, posture, arm angles and the kinematic sequence.
//!
//! Turns are degrees toward the trail side from address (the backswing is positive, a pelvis open
//! to the target at impact negative). Distances are percent of the body's standing height, so a
//! trainee and an expert on the same body compare directly (on a body made from a stature in
//! metres, 1 % of 1.8 m is 1.8 cm).

use glam::Vec3;

use crate::events::{Events, Lead};
use crate::features::{rates, Features, FrameFeatures};

/// Backswing and downswing durations and their ratio (tour players ≈ 3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tempo {
    /// Address to top, seconds.
    pub backswing_s: f64,
    /// Top to impact, seconds.
    pub downswing_s: f64,
    pub ratio: f64,
}

impl Tempo {
    pub fn of(features: &Features, events: &Events) -> Tempo {
        let backswing_s = features.seconds((events.top - events.address) as f64);
        let downswing_s = features.seconds((events.impact - events.top) as f64);
        Tempo {
            backswing_s,
            downswing_s,
            ratio: if downswing_s > 0.0 {
                backswing_s / downswing_s
            } else {
                f64::INFINITY
            },
        }
    }
}

/// One measured quantity.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    pub name: String,
    pub value: f64,
    pub unit: &'static str,
}

/// A segment's peak angular speed in the downswing.
#[derive(Clone, Debug, PartialEq)]
pub struct SequencePeak {
    pub segment: &'static str,
    pub deg_per_s: f64,
    pub frame: usize,
    /// Milliseconds from impact (negative before it).
    pub ms_from_impact: f64,
}

/// The segments of the kinematic sequence, in the order a good swing peaks.
pub const SEQUENCE: [&str; 4] = ["pelvis", "thorax", "lead_arm", "hands"];

/// The angular speed of every sequence segment over the motion, degrees per second: the pelvis
/// and thorax turning about the vertical, the lead upper arm and the lead hand's direction.
pub fn segment_speeds(features: &Features, lead: Lead) -> [Vec<f64>; 4] {
    let arm = lead.arm();
    let turning = |turn: fn(&FrameFeatures) -> f64| {
        features
            .angular_speeds(turn)
            .into_iter()
            .map(f64::abs)
            .collect()
    };
    [
        turning(|f| f.pelvis_turn),
        turning(|f| f.thorax_turn),
        direction_speeds(features, |f| f.arms[arm].elbow - f.arms[arm].shoulder),
        direction_speeds(features, |f| f.arms[arm].hand - f.arms[arm].wrist),
    ]
}

/// Peak of each segment's speed from the top to a tenth of a second after impact.
pub fn kinematic_sequence(features: &Features, events: &Events, lead: Lead) -> Vec<SequencePeak> {
    let end = (events.impact + features.frame_rate as usize / 10 + 1).min(features.len());
    segment_speeds(features, lead)
        .iter()
        .zip(SEQUENCE)
        .map(|(speeds, segment)| {
            let frame = (events.top..end)
                .max_by(|&a, &b| speeds[a].total_cmp(&speeds[b]))
                .unwrap_or(events.top);
            SequencePeak {
                segment,
                deg_per_s: speeds[frame],
                frame,
                ms_from_impact: 1000.0 * features.seconds(frame as f64 - events.impact as f64),
            }
        })
        .collect()
}

/// A quantity coaches follow through the swing, one value per frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub name: &'static str,
    pub unit: &'static str,
    pub values: Vec<f64>,
}

/// The swing's measured quantities frame by frame, in a fixed order (the same names for every
/// swing): turns toward the trail side and X-factor from address, the pelvis's travel toward the
/// target and up, the head's distance from where it was, the spine's bend, the lead elbow's bend
/// and wrist's hinge.
pub fn curves(features: &Features, events: &Events, lead: Lead) -> [Curve; 9] {
    let frames = &features.frames;
    let address = &frames[events.address];
    // Turning toward the trail side: clockwise seen from above for a right-handed golfer.
    let trail = match lead {
        Lead::Left => -1.0,
        Lead::Right => 1.0,
    };
    // Toward the target: the lead side of the hip line at address, horizontal.
    let hips = address.hip_line;
    let left = Vec3::new(hips.x, 0.0, hips.z).normalize_or_zero();
    let target = if lead == Lead::Left { left } else { -left };
    let percent = |d: f32| 100.0 * f64::from(d) / features.stature;
    let arm = lead.arm();
    let curve = |name, unit, value: &dyn Fn(&FrameFeatures) -> f64| Curve {
        name,
        unit,
        values: frames.iter().map(value).collect(),
    };
    let pelvis_turn = |f: &FrameFeatures| trail * (f.pelvis_turn - address.pelvis_turn);
    let thorax_turn = |f: &FrameFeatures| trail * (f.thorax_turn - address.thorax_turn);
    [
        curve("pelvis_turn", "deg", &pelvis_turn),
        curve("thorax_turn", "deg", &thorax_turn),
        curve("x_factor", "deg", &|f| thorax_turn(f) - pelvis_turn(f)),
        curve("pelvis_toward_target", "% height", &|f| {
            percent((f.pelvis - address.pelvis).dot(target))
        }),
        curve("pelvis_lift", "% height", &|f| {
            percent(f.pelvis.y - address.pelvis.y)
        }),
        curve("head_movement", "% height", &|f| {
            percent(f.head.distance(address.head))
        }),
        curve("spine_bend", "deg", &|f| f.spine_bend),
        curve("lead_elbow_bend", "deg", &|f| {
            let a = f.arms[arm];
            angle_between(a.elbow - a.shoulder, a.wrist - a.elbow)
        }),
        curve("lead_wrist_hinge", "deg", &|f| {
            let a = f.arms[arm];
            angle_between(a.wrist - a.elbow, a.hand - a.wrist)
        }),
    ]
}

/// Every metric of one swing, in a fixed order (the same names for every swing): the
/// [`curves`] read at the events, the X-factor's stretch, the tempo and the kinematic sequence.
pub fn metrics(features: &Features, events: &Events, lead: Lead) -> Vec<Metric> {
    let [pelvis_turn, thorax_turn, x_factor, toward_target, lift, head, spine, elbow, wrist] =
        curves(features, events, lead).map(|curve| curve.values);
    let (address, top, impact) = (events.address, events.top, events.impact);
    let stretch = x_factor[top..=impact]
        .iter()
        .copied()
        .fold(f64::MIN, f64::max)
        - x_factor[top];
    let head_max = head[address..=impact].iter().copied().fold(0.0, f64::max);
    let tempo = Tempo::of(features, events);
    let mut out = vec![
        ("tempo_backswing", tempo.backswing_s, "s"),
        ("tempo_downswing", tempo.downswing_s, "s"),
        ("tempo_ratio", tempo.ratio, "ratio"),
        ("pelvis_turn_top", pelvis_turn[top], "deg"),
        ("pelvis_turn_impact", pelvis_turn[impact], "deg"),
        ("thorax_turn_top", thorax_turn[top], "deg"),
        ("thorax_turn_impact", thorax_turn[impact], "deg"),
        ("x_factor_top", x_factor[top], "deg"),
        ("x_factor_stretch", stretch, "deg"),
        ("pelvis_sway_top", toward_target[top], "% height"),
        ("pelvis_slide_impact", toward_target[impact], "% height"),
        ("pelvis_lift_top", lift[top], "% height"),
        ("pelvis_lift_impact", lift[impact], "% height"),
        ("head_movement_top", head[top], "% height"),
        ("head_movement_impact", head[impact], "% height"),
        ("head_movement_max", head_max, "% height"),
        ("spine_bend_address", spine[address], "deg"),
        ("lead_elbow_bend_top", elbow[top], "deg"),
        ("lead_elbow_bend_impact", elbow[impact], "deg"),
        ("lead_wrist_hinge_top", wrist[top], "deg"),
        ("lead_wrist_hinge_impact", wrist[impact], "deg"),
    ]
    .into_iter()
    .map(|(name, value, unit)| Metric {
        name: name.to_string(),
        value,
        unit,
    })
    .collect::<Vec<_>>();
    for peak in kinematic_sequence(features, events, lead) {
        out.push(Metric {
            name: format!("peak_speed_{}", peak.segment),
            value: peak.deg_per_s,
            unit: "deg/s",
        });
        out.push(Metric {
            name: format!("peak_time_{}", peak.segment),
            value: peak.ms_from_impact,
            unit: "ms from impact",
        });
    }
    out
}

/// The angle between two directions, degrees (0 for parallel, straight joints).
fn angle_between(a: Vec3, b: Vec3) -> f64 {
    f64::from(
        a.normalize_or_zero()
            .dot(b.normalize_or_zero())
            .clamp(-1.0, 1.0),
    )
    .acos()
    .to_degrees()
}

/// The angular speed of a direction over the frames, degrees per second.
fn direction_speeds(features: &Features, direction: impl Fn(&FrameFeatures) -> Vec3) -> Vec<f64> {
    let directions: Vec<Vec3> = features.frames.iter().map(direction).collect();
    rates(directions.len(), f64::from(features.frame_rate), |a, b| {
        angle_between(directions[a], directions[b])
    })
}
