//! The program's inputs for anything that plays the body: who (a profile) and what motion (the
//! seed's walk built in, a `data.txt`, or a clip file), with the limit checks the user asked for.

use animation::{check_limits, Clip, LimitMode, SeedWalk};
use anyhow::bail;
use body::{Body, Pose, Profile};
use std::path::{Path, PathBuf};

#[derive(clap::Args, Clone, Debug)]
pub struct MotionArgs {
    /// A keyframe file in the seed's `data.txt` format (5 lines × 15 angles).
    #[arg(long, value_name = "FILE", conflicts_with = "clip")]
    pub data: Option<PathBuf>,
    /// A clip file (TOML, see docs/ARCHITECTURE.md).
    #[arg(long, value_name = "FILE")]
    pub clip: Option<PathBuf>,
    /// A body profile (TOML) as written by `mannequin body`.
    #[arg(long = "body", value_name = "PROFILE")]
    pub body: Option<PathBuf>,
    /// What to do with joint angles beyond the person's limits.
    #[arg(long, value_enum, default_value = "warn")]
    pub limits: LimitArg,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitArg {
    Off,
    Warn,
    Strict,
}

impl From<LimitArg> for LimitMode {
    fn from(arg: LimitArg) -> Self {
        match arg {
            LimitArg::Off => LimitMode::Off,
            LimitArg::Warn => LimitMode::Warn,
            LimitArg::Strict => LimitMode::Strict,
        }
    }
}

/// A person and a motion, checked and ready to play.
pub struct Motion {
    pub profile: Profile,
    pub body: Body,
    pub clip: Clip,
}

impl Motion {
    /// Loads and checks; `frames_per_second` only serves to name frames in reports.
    pub fn load(args: &MotionArgs, frames_per_second: u32) -> anyhow::Result<Motion> {
        let profile = match &args.body {
            Some(path) => Profile::load(path)?,
            None => Profile::default(),
        };
        let (clip, source) = load_clip(args)?;
        report_problems(
            &clip,
            &profile,
            &source,
            args.limits.into(),
            frames_per_second,
        )?;
        let body = Body::new(profile.size.clone());
        Ok(Motion {
            profile,
            body,
            clip,
        })
    }

    /// The pose of a frame, held inside the person's clamped limits.
    pub fn pose(&self, frame: u64, frames_per_second: u32) -> Pose {
        self.clip
            .sample_frame(frame, frames_per_second)
            .clamped(&self.profile.limits)
    }
}

pub fn load_clip(args: &MotionArgs) -> anyhow::Result<(Clip, String)> {
    Ok(match (&args.data, &args.clip) {
        (Some(path), _) => (
            SeedWalk::load(path)?.to_clip(&file_stem(path)),
            path.display().to_string(),
        ),
        (None, Some(path)) => (Clip::load(path)?, path.display().to_string()),
        (None, None) => (Clip::seed_walk(), "the built-in seed walk".to_string()),
    })
}

fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map_or_else(|| "data".into(), |s| s.to_string_lossy().into_owned())
}

/// Limit violations and an open cycle: warnings in `warn`, an error in `strict`.
fn report_problems(
    clip: &Clip,
    profile: &Profile,
    source: &str,
    mode: LimitMode,
    frames_per_second: u32,
) -> anyhow::Result<()> {
    if mode == LimitMode::Off {
        return Ok(());
    }
    let mut problems: Vec<String> = check_limits(clip, &profile.limits)
        .iter()
        .map(|v| v.describe(frames_per_second))
        .collect();
    if let Some(gap) = clip.closure_gap() {
        problems.push(gap.to_string());
    }
    if mode == LimitMode::Strict && !problems.is_empty() {
        bail!(
            "{source}: {} problem(s) with --limits strict (limits of \"{}\"):\n  {}",
            problems.len(),
            profile.name,
            problems.join("\n  ")
        );
    }
    for problem in &problems {
        tracing::warn!("{source}: {problem}");
    }
    Ok(())
}
