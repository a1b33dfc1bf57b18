//! A marker trial beside the motion fitted to it (`--markers`, File › Open markers…): each
//! measured marker of the current frame as a small sphere in one colour, and the set's markers
//! on the posed body in another, so the fit can be seen. The motion's time is the trial's time
//! from its first frame (as `mannequin ik` writes it), and the measured markers move with every
//! shift the viewer gives the capture's world: a retargeted BVH's start and floor, and
//! grounding by contact.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use body::{Body, Ground, Part, Pose, PosedBody};
use glam::{Mat4, Quat, Vec3};
use markers::{MarkerSet, Markers, PlacedSet, UpAxis};
use render::{Primitive, Shape};
use serde::Serialize;

use crate::motion::Motion;

/// The measured markers' colour (linear RGB) and the model's: OpenSim's blue and pink, both
/// bright in either eye of an anaglyph.
const MEASURED_COLOR: [f32; 4] = [0.0, 0.55, 1.0, 1.0];
const MODEL_COLOR: [f32; 4] = [1.0, 0.35, 0.75, 1.0];
/// A measured marker's radius per unit of stature (about 1.5 cm on a 1.75 m person).
const MARKER_RADIUS_PER_STATURE: f32 = 0.0085;
/// The model's markers are smaller: one that fits hides inside its measured marker.
const MODEL_RADIUS_SHARE: f32 = 0.7;

pub struct Trial {
    file: PathBuf,
    measured: Markers,
    set: MarkerSet,
    /// The set on the current body.
    placed: PlacedSet,
    /// For each of the file's markers, the set's marker it is.
    matched: Vec<Option<usize>>,
    /// The set's markers the file has.
    shared: Vec<usize>,
    /// The current pose as the capture placed it (scratch).
    captured: PosedBody,
    pub shown: bool,
    /// What the last frame drew.
    pub drawn: Option<Drawn>,
}

/// One frame's markers as drawn: the viewer's stats report it.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Drawn {
    /// The trial's frame (from 0).
    pub frame: usize,
    pub measured: usize,
    pub model: usize,
    /// Between each measured marker and the model's, over the markers both have (metres in
    /// the body's units).
    pub mean_distance_m: f64,
    pub max_distance_m: f64,
}

/// What `--stats` says about the markers.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct TrialStats {
    pub file: String,
    pub set: String,
    pub shown: bool,
    pub last_frame: Option<Drawn>,
}

impl Trial {
    /// The trial in `path` (TRC or C3D; `up` overrides its format's vertical axis), its
    /// markers matched to `set` (`--set`) placed on `body`.
    pub fn load(
        path: &Path,
        up: Option<UpAxis>,
        set: Option<&MarkerSet>,
        body: &Body,
    ) -> anyhow::Result<Trial> {
        let set = set.context(
            "no marker set: start the viewer with --set SET (seed21, gait2354 or a TOML file)",
        )?;
        let measured = markers::read_file(path, up)?;
        let matched = set.match_names(&measured.names);
        if matched.iter().all(Option::is_none) {
            anyhow::bail!(
                "{}: none of its markers ({}) is in set {}: expected a trial recorded with it",
                path.display(),
                measured.names.join(", "),
                set.name
            );
        }
        let (unknown, _) = markers::set::unmatched(set, &measured);
        if !unknown.is_empty() {
            tracing::info!(
                "{}: markers not in set {} (drawn, without a model marker): {}",
                path.display(),
                set.name,
                unknown.join(", ")
            );
        }
        tracing::info!(
            "{}: {} markers over {} frames at {} Hz, set {}",
            path.display(),
            measured.names.len(),
            measured.frame_count(),
            measured.rate,
            set.name
        );
        let shared = (0..set.markers.len())
            .filter(|m| matched.contains(&Some(*m)))
            .collect();
        Ok(Trial {
            file: path.to_path_buf(),
            placed: set.place(body),
            set: set.clone(),
            matched,
            shared,
            captured: PosedBody::default(),
            measured,
            shown: true,
            drawn: None,
        })
    }

    /// The body changed: the set's markers go where they sit on the new one.
    pub fn place_on(&mut self, body: &Body) {
        self.placed = self.set.place(body);
    }

    /// The trial's frame `time_s` into the motion (held at the ends).
    fn frame_at(&self, time_s: f64, first: usize) -> usize {
        let frame = (time_s.max(0.0) * self.measured.rate).round() as usize + first;
        frame.min(self.measured.frame_count().saturating_sub(1))
    }

    /// The markers at `time_s` into `motion`, whose body stands in `pose` placed as `posed`
    /// (after any grounding): measured ones moved as the capture's world was, and the model's.
    pub fn primitives(
        &mut self,
        motion: &Motion,
        time_s: f64,
        pose: &Pose,
        posed: &PosedBody,
    ) -> Vec<Primitive> {
        let frame = self.frame_at(time_s, motion.first_source_frame());
        // The viewer's grounding of this pose, against the capture's own placement of it.
        let body = &motion.body;
        body.pose_into_grounded(pose, Ground::Capture, &mut self.captured);
        let grounding = posed.joint_position(Part::Base) - self.captured.joint_position(Part::Base);
        let model: Vec<Vec3> = self.placed.positions(posed).collect();
        let radius = MARKER_RADIUS_PER_STATURE * body.standing_height();
        let mut primitives = Vec::new();
        let mut distances = Vec::new();
        for (point, matched) in self.measured.frame(frame).iter().zip(&self.matched) {
            if markers::data::is_gap(*point) {
                continue;
            }
            let at = motion.source_point(time_s, *point) + grounding;
            primitives.push(sphere(at, radius, MEASURED_COLOR));
            if let Some(m) = *matched {
                distances.push(f64::from(at.distance(model[m])));
            }
        }
        let measured = primitives.len();
        // The model's markers the file has, also in frames where the file has a gap.
        primitives.extend(
            self.shared
                .iter()
                .map(|&m| sphere(model[m], radius * MODEL_RADIUS_SHARE, MODEL_COLOR)),
        );
        self.drawn = Some(Drawn {
            frame,
            measured,
            model: self.shared.len(),
            mean_distance_m: distances.iter().sum::<f64>() / distances.len().max(1) as f64,
            max_distance_m: distances.iter().copied().fold(0.0, f64::max),
        });
        primitives
    }

    pub fn stats(&self) -> TrialStats {
        TrialStats {
            file: self.file.display().to_string(),
            set: self.set.name.clone(),
            shown: self.shown,
            last_frame: self.drawn.clone(),
        }
    }
}

fn sphere(at: Vec3, radius: f32, color: [f32; 4]) -> Primitive {
    Primitive {
        shape: Shape::Sphere,
        transform: Mat4::from_scale_rotation_translation(Vec3::splat(radius), Quat::IDENTITY, at),
        color,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use body::Profile;

    /// Three frames at 10 Hz of the seed21 set on the default body, standing.
    fn trial() -> Trial {
        let set = MarkerSet::named_or_file("seed21").expect("built in");
        let body = Body::new(Profile::default().size);
        let placed = set.place(&body);
        let standing = body.pose(&Pose::default());
        let recorded = placed.record(&[standing.clone(), standing.clone(), standing], 10.0);
        let matched = set.match_names(&recorded.names);
        Trial {
            file: "standing.trc".into(),
            shared: (0..set.markers.len()).collect(),
            captured: PosedBody::default(),
            measured: recorded,
            placed,
            set,
            matched,
            shown: true,
            drawn: None,
        }
    }

    #[test]
    fn the_trial_frame_follows_the_motion_time_and_holds_at_the_ends() {
        let trial = trial();
        assert_eq!(trial.frame_at(0.0, 0), 0);
        assert_eq!(trial.frame_at(0.14, 0), 1);
        assert_eq!(trial.frame_at(0.16, 0), 2);
        assert_eq!(trial.frame_at(0.1, 1), 2, "a reference frame left out");
        assert_eq!(trial.frame_at(5.0, 0), 2);
        assert_eq!(trial.frame_at(-1.0, 0), 0);
    }
}
