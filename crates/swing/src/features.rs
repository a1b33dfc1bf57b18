//! Per-frame measurements of a motion played on a body: what events and metrics are read from.
//!
//! World axes are the body's: y up, a standing body faces +z, its left is +x. The pelvis is the
//! line through the hip joints, the thorax the line through the shoulder joints: their turn is
//! the line's heading about the vertical (a forward bend does not change it), unwrapped over
//! time; their tilt is the line's rise about the forward direction.

use animation::Clip;
use body::{Body, Part, PosedBody};
use glam::Vec3;

use crate::swing_error::SwingError;

/// One arm's points in the world, shoulder to the middle of the hand.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ArmPoints {
    pub shoulder: Vec3,
    pub elbow: Vec3,
    pub wrist: Vec3,
    pub hand: Vec3,
}

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FrameFeatures {
    /// Degrees about the vertical (counter-clockwise seen from above), unwrapped.
    pub pelvis_turn: f64,
    pub thorax_turn: f64,
    /// Degrees: the part's left side up about the forward direction.
    pub pelvis_tilt: f64,
    pub thorax_tilt: f64,
    /// Degrees between the spine (base to neck) and the vertical (forward or sideways bend).
    pub spine_bend: f64,
    /// The base's centre, the middle of the head, the middle of both hands.
    pub pelvis: Vec3,
    pub head: Vec3,
    pub hands: Vec3,
    /// Indexed left, right.
    pub arms: [ArmPoints; 2],
    /// From the right hip joint to the left.
    pub hip_line: Vec3,
}

/// A motion measured frame by frame at its capture rate.
#[derive(Clone, Debug)]
pub struct Features {
    pub frame_rate: u32,
    pub frames: Vec<FrameFeatures>,
    /// The body's standing height (scales distance thresholds).
    pub stature: f64,
}

impl Features {
    /// Measures every frame of `clip` (at its own rate) on `body`, grounded as the clip says.
    pub fn measure(clip: &Clip, body: &Body) -> Result<Features, SwingError> {
        let frame_rate = clip.frame_rate.ok_or(SwingError::NoFrameRate)?;
        let count = clip.frame_count(frame_rate, 1);
        let mut posed = PosedBody::default();
        let mut frames: Vec<FrameFeatures> = Vec::with_capacity(count as usize);
        for frame in 0..count {
            let pose = clip.sample_frame(frame, frame_rate);
            body.pose_into_grounded(&pose, clip.ground, &mut posed);
            let mut features = measure_frame(body, &posed);
            if let Some(before) = frames.last() {
                features.pelvis_turn = unwrap(before.pelvis_turn, features.pelvis_turn);
                features.thorax_turn = unwrap(before.thorax_turn, features.thorax_turn);
            }
            frames.push(features);
        }
        Ok(Features {
            frame_rate,
            frames,
            stature: f64::from(body.standing_height()),
        })
    }

    pub fn len(&self) -> usize {
        self.frames.len()
    }

    pub fn is_empty(&self) -> bool {
        self.frames.is_empty()
    }

    pub fn seconds(&self, frames: f64) -> f64 {
        frames / f64::from(self.frame_rate)
    }

    /// The hands' speed at each frame, m/s (central differences, one-sided at the ends).
    pub fn hand_speeds(&self) -> Vec<f64> {
        self.speeds(|f| f.hands)
    }

    /// The speed of any point, per frame, in body units per second.
    pub fn speeds(&self, point: impl Fn(&FrameFeatures) -> Vec3) -> Vec<f64> {
        let points: Vec<Vec3> = self.frames.iter().map(point).collect();
        rates(points.len(), f64::from(self.frame_rate), |a, b| {
            f64::from(points[a].distance(points[b]))
        })
    }

    /// The rate of change of any angle, degrees per second, signed.
    pub fn angular_speeds(&self, angle: impl Fn(&FrameFeatures) -> f64) -> Vec<f64> {
        let values: Vec<f64> = self.frames.iter().map(angle).collect();
        rates(values.len(), f64::from(self.frame_rate), |a, b| {
            values[b] - values[a]
        })
    }
}

/// Central differences of `change(from, to)` over frames, per second.
pub(crate) fn rates(count: usize, rate: f64, change: impl Fn(usize, usize) -> f64) -> Vec<f64> {
    (0..count)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(count.saturating_sub(1)));
            if b > a {
                change(a, b) * rate / (b - a) as f64
            } else {
                0.0
            }
        })
        .collect()
}

/// `angle` moved by whole turns to be nearest `previous`.
fn unwrap(previous: f64, angle: f64) -> f64 {
    angle - 360.0 * ((angle - previous) / 360.0).round()
}

fn measure_frame(body: &Body, posed: &PosedBody) -> FrameFeatures {
    let frame = |part: Part| posed.parts[part.index()];
    let middle = |part: Part| {
        let tip = body.end_site(part).unwrap_or(Vec3::ZERO);
        frame(part).transform_point3(tip * 0.5)
    };
    let arm = |upper: Part, lower: Part, hand: Part| ArmPoints {
        shoulder: posed.joint_position(upper),
        elbow: posed.joint_position(lower),
        wrist: posed.joint_position(hand),
        hand: middle(hand),
    };
    let arms = [
        arm(Part::LUpperArm, Part::LLowerArm, Part::LHand),
        arm(Part::RUpperArm, Part::RLowerArm, Part::RHand),
    ];
    // The lines through the hips and through the shoulders, and the spine from the base to the
    // neck: what a coach sees, whatever the parts' own frames are.
    let hips = posed.joint_position(Part::LUpperLeg) - posed.joint_position(Part::RUpperLeg);
    let shoulders = arms[0].shoulder - arms[1].shoulder;
    let spine = posed.joint_position(Part::Head) - posed.joint_position(Part::Base);
    FrameFeatures {
        pelvis_turn: turn(hips),
        thorax_turn: turn(shoulders),
        pelvis_tilt: tilt(hips),
        thorax_tilt: tilt(shoulders),
        spine_bend: f64::from(spine.normalize().y.clamp(-1.0, 1.0))
            .acos()
            .to_degrees(),
        pelvis: posed.joint_position(Part::Base),
        head: middle(Part::Head),
        hands: (arms[0].hand + arms[1].hand) / 2.0,
        arms,
        hip_line: hips,
    }
}

/// The heading of a left–right axis about the vertical: 0 for +x, counter-clockwise from above.
fn turn(lateral: Vec3) -> f64 {
    f64::from((-lateral.z).atan2(lateral.x)).to_degrees()
}

fn tilt(lateral: Vec3) -> f64 {
    f64::from(lateral.normalize().y.clamp(-1.0, 1.0))
        .asin()
        .to_degrees()
}
