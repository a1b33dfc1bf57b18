//! Two swings on the trainee's body, measured, their events found (or read) and aligned
//! through them: what `compare` reports and the viewer's ghost plays.

use std::path::Path;

use animation::Clip;
use anyhow::{bail, Context as _};
use body::{Body, PART_COUNT};
use swing::{Anchor, Deviation, Difference, DtwOptions, Events, Features, FrameMap, Series};

use crate::motion::load_motion;

/// One side of the comparison, measured on the trainee's body.
pub struct Side {
    pub clip: Clip,
    pub features: Features,
    pub events: Events,
    pub lead: swing::Lead,
    /// Every frame's joint angles, degrees, `PART_COUNT × 3` a frame.
    pub angles: Vec<f64>,
}

/// The two motion files, and event files that replace detection.
pub struct Sources<'a> {
    pub trainee: &'a Path,
    pub expert: &'a Path,
    pub trainee_events: Option<&'a Path>,
    pub expert_events: Option<&'a Path>,
}

pub struct Analysis {
    pub trainee: Side,
    pub expert: Side,
    /// Trainee frame ↔ expert frame.
    pub map: FrameMap,
    /// The alignment's DTW distance, degrees.
    pub distance: f64,
    /// Per joint and axis (`part × 3 + axis`), after alignment.
    pub deviations: Vec<Deviation>,
}

impl Analysis {
    /// Both motions put on `trainee_body` (the expert's made on `expert_body`), aligned as
    /// `options` say (the band applies per phase).
    pub fn new(
        sources: Sources,
        trainee_body: &Body,
        expert_body: &Body,
        options: DtwOptions,
    ) -> anyhow::Result<Analysis> {
        let trainee = side(
            sources.trainee,
            trainee_body,
            trainee_body,
            sources.trainee_events,
        )?;
        let mut expert = side(
            sources.expert,
            expert_body,
            trainee_body,
            sources.expert_events,
        )?;
        // Captures face wherever each lab's axes point: the expert is turned to face as the
        // trainee does at address, so the base's angles compare.
        let turn = facing_turn(&expert, &trainee);
        if turn != 0.0 {
            tracing::info!(
                "{}: turned {turn:.1}° about the vertical to face as the trainee does at address",
                sources.expert.display()
            );
            expert.clip.turn_about_vertical(turn);
            expert.features = Features::measure(&expert.clip, trainee_body)
                .with_context(|| format!("{}: measuring the swing", sources.expert.display()))?;
            expert.angles = joint_angles(&expert.clip, &expert.features);
        }
        if trainee.features.frame_rate != expert.features.frame_rate {
            bail!(
                "{} is at {} Hz and {} at {} Hz; compare motions captured at the same rate",
                sources.trainee.display(),
                trainee.features.frame_rate,
                sources.expert.display(),
                expert.features.frame_rate
            );
        }
        let dims = PART_COUNT * 3;
        let trainee_series = Series::new(&trainee.angles, dims)?;
        let expert_series = Series::new(&expert.angles, dims)?;
        let anchors: Vec<Anchor> = trainee
            .events
            .named()
            .iter()
            .zip(expert.events.named())
            .map(|(&(_, t), (_, e))| Anchor {
                trainee: t,
                expert: e,
            })
            .collect();
        let alignment =
            swing::align_ignoring_offsets(trainee_series, expert_series, &anchors, options)
                .context("aligning the trainee with the expert")?;
        let map = alignment.frame_map();
        let deviations =
            swing::deviations(trainee_series, expert_series, &map, Difference::Degrees)?;
        Ok(Analysis {
            trainee,
            expert,
            map,
            distance: alignment.distance(),
            deviations,
        })
    }
}

/// Loads a motion made on `own` body, puts it on `target` (root travel scaled by their
/// heights; angles carry over as they are), measures it and finds or reads its events.
fn side(path: &Path, own: &Body, target: &Body, events: Option<&Path>) -> anyhow::Result<Side> {
    let mut clip = load_motion(path, None, own)?;
    let scale = target.standing_height() / own.standing_height();
    for key in &mut clip.keys {
        key.pose.translation *= scale;
    }
    let features = Features::measure(&clip, target)
        .with_context(|| format!("{}: measuring the swing", path.display()))?;
    let events = match events {
        Some(file) => Events::load(file, features.len())?,
        None => Events::detect(&features).with_context(|| {
            format!(
                "{}: finding the swing events (set them with --events-trainee/--events-expert)",
                path.display()
            )
        })?,
    };
    let lead = swing::lead_side(&features, events.address, events.top);
    let angles = joint_angles(&clip, &features);
    Ok(Side {
        clip,
        features,
        events,
        lead,
        angles,
    })
}

/// Every measured frame's joint angles, degrees, `PART_COUNT × 3` a frame.
fn joint_angles(clip: &Clip, features: &Features) -> Vec<f64> {
    let rate = features.frame_rate;
    (0..features.len() as u64)
        .flat_map(|frame| {
            let pose = clip.sample_frame(frame, rate);
            pose.rotations
                .into_iter()
                .flat_map(|r| r.to_array().map(f64::from))
        })
        .collect()
}

/// Degrees about the vertical that turn `side`'s hip line at address onto `reference`'s.
fn facing_turn(side: &Side, reference: &Side) -> f32 {
    let hips = |s: &Side| {
        let line = s.features.frames[s.events.address].hip_line;
        glam::Vec3::new(line.x, 0.0, line.z).normalize_or_zero()
    };
    let (from, to) = (hips(side), hips(reference));
    from.cross(to).y.atan2(from.dot(to)).to_degrees()
}
