//! Poses over time: the seed's `data.txt` walk, keyframe clips and their file format, sampling,
//! and checks against a person's joint limits. Knows the body's names, nothing of rendering.

pub mod check;
pub mod clip;
pub mod clip_file;
pub mod seed_data;
mod turn;

pub use check::{check_limits, describe_all, LimitMode, Violation};
pub use clip::{Clip, ClosureGap, Keyframe, Repeat, TooLong, MAX_FRAMES_PER_PLAY};
pub use clip_file::ClipError;
pub use seed_data::{DataError, SeedWalk};

impl Clip {
    /// The seed's walk (thesis §5.2.1), built in.
    pub fn seed_walk() -> Clip {
        SeedWalk::builtin().to_clip("seed walk")
    }
}
