//! A keyframe clip: absolute poses at times, played once or looped, linearly interpolated.

use body::{Axis, Ground, Part, Pose};

/// Clip time is in seconds. The seed's walk spends one second per key interval, so sampling N
/// frames per second gives the seed's N frames between keyframes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Keyframe {
    pub time: f32,
    pub pose: Pose,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Repeat {
    /// Played once; held at the last key afterwards.
    Once,
    /// Periodic: the last key closes the cycle, and its time is the period.
    Loop,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    pub name: String,
    pub repeat: Repeat,
    /// At least two keys (one for a still pose played once), times strictly increasing.
    pub keys: Vec<Keyframe>,
    /// The rate the motion was captured at, frames per second; `None` for keyframes, which
    /// play at whatever rate is asked.
    pub frame_rate: Option<u32>,
    /// How the body meets the floor: keyframes by contact, captures at their own height.
    pub ground: Ground,
}

/// Where a looping clip fails to return to its start: the largest gap between its last and
/// first key.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosureGap {
    pub part: Part,
    pub axis: Axis,
    pub start: f32,
    pub end: f32,
}

impl std::fmt::Display for ClosureGap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the cycle does not return to its start: {} {} starts at {}° and ends at {}°",
            crate::clip_file::articulation_name(self.part),
            self.axis.name(),
            self.start,
            self.end
        )
    }
}

/// Most frames one play of a clip may take. Clip times are `f32` seconds, which still tell
/// frames apart at this count (half a day at 20 frames a second); more is a wrong file.
pub const MAX_FRAMES_PER_PLAY: u64 = 1_000_000;

/// A clip too long to be played frame by frame.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "clip `{name}` lasts {seconds} s: {frames:.0} frames at {frames_per_second} frames a second; \
     expected at most {MAX_FRAMES_PER_PLAY} frames a play"
)]
pub struct TooLong {
    pub name: String,
    pub seconds: f32,
    pub frames: f64,
    pub frames_per_second: u32,
}

impl Clip {
    /// Refuses a clip whose play would take more than [`MAX_FRAMES_PER_PLAY`] frames.
    pub fn check_length(&self, frames_per_second: u32) -> Result<(), TooLong> {
        let frames = f64::from(self.duration()) * f64::from(frames_per_second);
        if frames.round() <= MAX_FRAMES_PER_PLAY as f64 {
            return Ok(());
        }
        Err(TooLong {
            name: self.name.clone(),
            seconds: self.duration(),
            frames,
            frames_per_second,
        })
    }

    pub fn start(&self) -> f32 {
        self.keys.first().map_or(0.0, |k| k.time)
    }

    /// Length in seconds: one period for a loop.
    pub fn duration(&self) -> f32 {
        self.keys.last().map_or(0.0, |k| k.time) - self.start()
    }

    /// The frames to output for `cycles` plays at `frames_per_second`: a whole number of frames
    /// per period for a loop (the frame after the last is the next cycle's first); for a clip
    /// played once, every frame from its start to its end inclusive.
    pub fn frame_count(&self, frames_per_second: u32, cycles: u32) -> u64 {
        let per_play = (f64::from(self.duration()) * f64::from(frames_per_second)).round() as u64;
        match self.repeat {
            Repeat::Loop => per_play.max(1).saturating_mul(u64::from(cycles)),
            Repeat::Once => per_play.saturating_add(1),
        }
    }

    /// The time of a frame, computed from the count (never accumulated).
    pub fn frame_time(&self, frame: u64, frames_per_second: u32) -> f32 {
        (self.start() as f64 + frame as f64 / f64::from(frames_per_second)) as f32
    }

    /// The pose of a frame. A loop with a whole number of frames per period reduces the frame
    /// count first, so every cycle gives the very same poses.
    pub fn sample_frame(&self, frame: u64, frames_per_second: u32) -> Pose {
        let per_period = f64::from(self.duration()) * f64::from(frames_per_second);
        // Whole-number test by conversion: `fract` is a library call on baseline x86-64.
        if self.repeat == Repeat::Loop
            && per_period >= 1.0
            && per_period == (per_period as u64) as f64
        {
            let frame = frame % per_period as u64;
            self.interpolate(self.frame_time(frame, frames_per_second))
        } else {
            self.sample(self.frame_time(frame, frames_per_second))
        }
    }

    /// The pose at time `t`, linearly interpolated between the keys around it.
    pub fn sample(&self, t: f32) -> Pose {
        let (first, last) = (self.start(), self.start() + self.duration());
        let t = match self.repeat {
            Repeat::Loop if last > first => first + (t - first).rem_euclid(last - first),
            _ => t.clamp(first, last),
        };
        self.interpolate(t)
    }

    /// Interpolates at a time already within the keys (held at either end otherwise).
    fn interpolate(&self, t: f32) -> Pose {
        let after = self.keys.partition_point(|k| k.time <= t);
        let (a, b) = match (
            after.checked_sub(1).map(|i| &self.keys[i]),
            self.keys.get(after),
        ) {
            (Some(a), Some(b)) => (a, b),
            (Some(only), None) | (None, Some(only)) => return only.pose,
            (None, None) => return Pose::default(),
        };
        let u = (t - a.time) / (b.time - a.time);
        let mut pose = a.pose;
        for (out, to) in pose.rotations.iter_mut().zip(&b.pose.rotations) {
            *out += (*to - *out) * u;
        }
        pose.translation += (b.pose.translation - pose.translation) * u;
        pose
    }

    /// For a loop, the largest difference between its last and first key beyond 1e-4°.
    pub fn closure_gap(&self) -> Option<ClosureGap> {
        if self.repeat != Repeat::Loop {
            return None;
        }
        let (first, last) = (self.keys.first()?, self.keys.last()?);
        let mut worst: Option<(f32, ClosureGap)> = None;
        for part in Part::ALL {
            for axis in Axis::ALL {
                let (start, end) = (first.pose.angle(part, axis), last.pose.angle(part, axis));
                let gap = (end - start).abs();
                if gap > 1e-4 && worst.is_none_or(|(w, _)| gap > w) {
                    worst = Some((
                        gap,
                        ClosureGap {
                            part,
                            axis,
                            start,
                            end,
                        },
                    ));
                }
            }
        }
        worst.map(|(_, gap)| gap)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seed_data::SeedWalk;

    fn walk() -> Clip {
        SeedWalk::builtin().to_clip("walk")
    }

    #[test]
    fn a_clip_too_long_to_play_is_refused_by_name() {
        let still = Pose::default();
        let clip = Clip {
            name: "forever".into(),
            repeat: Repeat::Once,
            frame_rate: None,
            ground: Ground::Contact,
            keys: vec![
                Keyframe {
                    time: 0.0,
                    pose: still,
                },
                Keyframe {
                    time: 1e20,
                    pose: still,
                },
            ],
        };
        let error = clip.check_length(20).unwrap_err().to_string();
        assert!(
            error.starts_with("clip `forever` lasts 100000000000000000000 s")
                && error.contains("at most 1000000 frames"),
            "{error}"
        );
        assert_eq!(
            clip.frame_count(20, 1),
            u64::MAX,
            "counted without overflow"
        );
        let looped = Clip {
            repeat: Repeat::Loop,
            ..clip
        };
        assert_eq!(looped.frame_count(20, 3), u64::MAX);
        assert!(walk().check_length(200).is_ok());
    }

    #[test]
    fn seed_walk_angles_at_key_frames() {
        let clip = walk();
        let angle = |frame, part| clip.sample_frame(frame, 20).angle(part, Axis::X);
        assert_eq!(angle(0, Part::LUpperLeg), -30.0);
        assert_eq!(angle(20, Part::LUpperLeg), -15.0);
        assert_eq!(angle(40, Part::RLowerLeg), 90.0);
        assert_eq!(angle(10, Part::LUpperLeg), -22.5);
        assert_eq!(clip.frame_count(20, 1), 160);
        assert_eq!(clip.frame_count(20, 3), 480);
    }

    #[test]
    fn the_cycle_closes_and_repeats() {
        let clip = walk();
        assert_eq!(clip.closure_gap(), None);
        for frame in 0..160 {
            assert_eq!(
                clip.sample_frame(frame, 20),
                clip.sample_frame(frame + 160, 20),
                "frame {frame}"
            );
        }
        assert_eq!(clip.sample_frame(160, 20), clip.sample_frame(0, 20));
    }

    #[test]
    fn more_frames_per_interval_sample_the_same_keys() {
        let clip = walk();
        for key in 0..8u64 {
            assert_eq!(
                clip.sample_frame(key * 20, 20),
                clip.sample_frame(key * 22, 22)
            );
        }
    }

    #[test]
    fn a_clip_played_once_holds_its_ends() {
        let mut clip = walk();
        clip.repeat = Repeat::Once;
        assert_eq!(clip.sample(-1.0), clip.keys[0].pose);
        assert_eq!(clip.sample(100.0), clip.keys[8].pose);
        assert_eq!(clip.frame_count(20, 5), 161);
    }

    #[test]
    fn closure_gap_names_the_worst_joint() {
        let mut clip = walk();
        clip.keys[8].pose.set_angle(Part::RLowerLeg, Axis::X, 25.0);
        let gap = clip.closure_gap().unwrap();
        assert_eq!(
            (gap.part, gap.axis, gap.end),
            (Part::RLowerLeg, Axis::X, 25.0)
        );
        assert!(gap.to_string().contains("r_knee x"));
    }
}
