//! The program's inputs for anything that plays the body: who (a profile) and what motion (the
//! seed's walk built in, a `data.txt`, a clip file or a motion capture retargeted onto the
//! person), with the limit checks the user asked for.

use animation::{check_limits, describe_all, Clip, LimitMode, SeedWalk};
use anyhow::{bail, Context as _};
use body::{Body, Ground, Pose, PosedBody, Profile};
use glam::Vec3;
use mocap::SourcePlacement;
use std::path::{Path, PathBuf};

use crate::people::LibraryArgs;

#[derive(clap::Args, Clone, Debug)]
pub struct MotionArgs {
    /// A motion: a BVH capture (retargeted onto the body), a clip (TOML) or the seed's
    /// `data.txt`, told apart by content.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["data", "clip"])]
    pub motion: Option<PathBuf>,
    /// A keyframe file in the seed's `data.txt` format (5 lines × 15 angles).
    #[arg(long, value_name = "FILE", conflicts_with = "clip")]
    pub data: Option<PathBuf>,
    /// A clip file (TOML, see docs/ARCHITECTURE.md).
    #[arg(long, value_name = "FILE")]
    pub clip: Option<PathBuf>,
    /// For a BVH capture: which of its joints drives which of ours (TOML, "their joint" =
    /// "our joint"); built-in maps for CMU, Mixamo and Daz names, a heuristic otherwise.
    #[arg(long, value_name = "FILE", requires = "motion")]
    pub map: Option<PathBuf>,
    /// How the body meets the floor: contact (the lowest point on the floor; keyframes'
    /// default) or capture (the root's height as recorded, scaled; captures' default).
    #[arg(long, value_enum)]
    pub ground: Option<GroundArg>,
    /// A body profile (TOML) as written by `mannequin body`.
    #[arg(long = "body", value_name = "PROFILE", conflicts_with = "person")]
    pub body: Option<PathBuf>,
    /// A person from the people library, by name (see `mannequin body list`).
    #[arg(long, value_name = "NAME")]
    pub person: Option<String>,
    #[command(flatten)]
    pub library: LibraryArgs,
    /// What to do with joint angles beyond the person's limits.
    #[arg(long, value_enum, default_value = "warn")]
    pub limits: LimitArg,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum GroundArg {
    Contact,
    Capture,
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
    /// How the body meets the floor (the clip's own, unless `--ground` says otherwise).
    pub ground: Ground,
    /// Where the view centres: `None` to follow the body (a motion that travels), else the
    /// middle of the ground the motion covers (one that stays in place, such as a swing, whose
    /// sway must stay visible).
    fixed_centre: Option<Vec3>,
    /// The motion file and joint map it came from, to retarget a capture again when the body
    /// changes.
    file: Option<(PathBuf, Option<PathBuf>)>,
    /// Where a retargeted capture's world went (`None`: the clip is in its file's own world).
    placement: Option<SourcePlacement>,
}

impl Motion {
    /// Loads and checks; `frames_per_second` names frames in reports for clips without a rate
    /// of their own.
    pub fn load(args: &MotionArgs, frames_per_second: u32) -> anyhow::Result<Motion> {
        let profile = match (&args.body, &args.person) {
            (Some(path), _) => Profile::load(path)?,
            (None, Some(name)) => args.library.open()?.get(name)?.profile,
            (None, None) => Profile::default(),
        };
        let body = Body::new(profile.size.clone());
        let (Loaded { clip, placement }, source) = load_clip(args, &body)?;
        check_length(&clip, &source, clip.frame_rate.unwrap_or(frames_per_second))?;
        report_problems(
            &clip,
            &profile,
            &source,
            args.limits.into(),
            clip.frame_rate.unwrap_or(frames_per_second),
        )?;
        let ground = match args.ground {
            Some(GroundArg::Contact) => Ground::Contact,
            Some(GroundArg::Capture) => Ground::Capture,
            None => clip.ground,
        };
        let fixed_centre = fixed_view_centre(&clip, body.standing_height());
        Ok(Motion {
            profile,
            body,
            clip,
            ground,
            fixed_centre,
            file: args.motion.clone().map(|path| (path, args.map.clone())),
            placement,
        })
    }

    /// Plays `clip` from now on, grounded as it says.
    pub fn set_clip(&mut self, clip: Clip) {
        self.ground = clip.ground;
        self.fixed_centre = fixed_view_centre(&clip, self.body.standing_height());
        self.clip = clip;
        self.file = None;
        self.placement = None;
    }

    /// Any motion file, told by content; a capture is retargeted onto the current body.
    /// Keyframes must be playable at `frames_per_second`.
    pub fn load_file(&mut self, path: &Path, frames_per_second: u32) -> anyhow::Result<()> {
        let loaded = load_placed(path, None, &self.body)?;
        let rate = loaded.clip.frame_rate.unwrap_or(frames_per_second);
        check_length(&loaded.clip, &path.display().to_string(), rate)?;
        self.set_clip(loaded.clip);
        self.file = Some((path.to_path_buf(), None));
        self.placement = loaded.placement;
        Ok(())
    }

    /// The motion file being played, if it came from one.
    pub fn file(&self) -> Option<&Path> {
        self.file.as_ref().map(|(path, _)| path.as_path())
    }

    /// Another person (or new sizes): a capture from a file is retargeted onto the new body, so
    /// its travel and floor contact fit it.
    pub fn set_profile(&mut self, profile: Profile) -> anyhow::Result<()> {
        let body = Body::new(profile.size.clone());
        if let Some((path, map)) = &self.file {
            let loaded = load_placed(path, map.as_deref(), &body)?;
            self.fixed_centre = fixed_view_centre(&loaded.clip, body.standing_height());
            self.clip = loaded.clip;
            self.placement = loaded.placement;
        }
        self.body = body;
        self.profile = profile;
        Ok(())
    }

    /// Where a point recorded with the motion file (markers of the same capture, in its
    /// world) is `time_s` into the clip, before the body is grounded: through the retargeting
    /// of a capture, as it is for a clip.
    pub fn source_point(&self, time_s: f64, p: Vec3) -> Vec3 {
        match (&self.placement, self.clip.frame_rate) {
            (Some(placement), Some(rate)) => {
                placement.point((time_s * f64::from(rate)).round() as usize, p)
            }
            _ => p,
        }
    }

    /// The motion file's frame of the clip's first key (a capture's reference pose left out).
    pub fn first_source_frame(&self) -> usize {
        self.placement.as_ref().map_or(0, |p| p.first_frame)
    }

    /// The rate to play at: the capture's own, or `asked` for keyframes.
    pub fn frames_per_second(&self, asked: u32) -> u32 {
        self.clip.frame_rate.unwrap_or(asked)
    }

    /// The pose of a frame, held inside the person's clamped limits.
    pub fn pose(&self, frame: u64, frames_per_second: u32) -> Pose {
        self.sample(frame, frames_per_second)
            .clamped(&self.profile.limits)
    }

    /// The pose of a frame as the clip has it, limits aside.
    pub fn sample(&self, frame: u64, frames_per_second: u32) -> Pose {
        self.clip.sample_frame(frame, frames_per_second)
    }

    /// The floor point the view centres on for a posed frame of this motion.
    pub fn view_centre(&self, posed: &PosedBody) -> Vec3 {
        self.fixed_centre.unwrap_or_else(|| {
            let base = posed.joint_position(body::Part::Base);
            Vec3::new(base.x, 0.0, base.z)
        })
    }

    /// The body posed and grounded at a frame.
    pub fn pose_into(&self, frame: u64, frames_per_second: u32, out: &mut PosedBody) {
        self.place(&self.pose(frame, frames_per_second), out);
    }

    /// The body in `pose`, grounded as this motion is.
    pub fn place(&self, pose: &Pose, out: &mut PosedBody) {
        self.body.pose_into_grounded(pose, self.ground, out);
    }
}

/// What a motion file holds, told from its first words.
enum MotionKind {
    Bvh,
    SeedData,
    Clip,
}

fn motion_kind(path: &Path, text: &str) -> anyhow::Result<MotionKind> {
    let first = text.split_whitespace().next().unwrap_or("");
    if first.eq_ignore_ascii_case("HIERARCHY") {
        Ok(MotionKind::Bvh)
    } else if !first.is_empty() && first.parse::<f64>().is_ok() {
        Ok(MotionKind::SeedData)
    } else if text.contains("[[key]]") {
        Ok(MotionKind::Clip)
    } else {
        bail!(
            "{}: not a motion file: expected a BVH capture (starting with HIERARCHY), a clip \
             (TOML with [[key]] tables) or the seed's data.txt (5 lines of 15 numbers)",
            path.display()
        )
    }
}

/// A clip, and where its capture's world went when it was retargeted.
pub struct Loaded {
    pub clip: Clip,
    pub placement: Option<SourcePlacement>,
}

impl From<Clip> for Loaded {
    fn from(clip: Clip) -> Loaded {
        Loaded {
            clip,
            placement: None,
        }
    }
}

pub fn load_clip(args: &MotionArgs, body: &Body) -> anyhow::Result<(Loaded, String)> {
    if let Some(path) = &args.motion {
        return Ok((
            load_placed(path, args.map.as_deref(), body)?,
            path.display().to_string(),
        ));
    }
    let (clip, source) = match (&args.data, &args.clip) {
        (Some(path), _) => (
            SeedWalk::load(path)?.to_clip(&file_stem(path)),
            path.display().to_string(),
        ),
        (None, Some(path)) => (Clip::load(path)?, path.display().to_string()),
        (None, None) => (Clip::seed_walk(), "the built-in seed walk".to_string()),
    };
    Ok((clip.into(), source))
}

/// Any motion file, by content; a capture is retargeted onto `body`.
pub fn load_motion(path: &Path, map: Option<&Path>, body: &Body) -> anyhow::Result<Clip> {
    Ok(load_placed(path, map, body)?.clip)
}

/// As [`load_motion`], with where a capture's world went.
fn load_placed(path: &Path, map: Option<&Path>, body: &Body) -> anyhow::Result<Loaded> {
    let text = body::read_text(path)?;
    Ok(match motion_kind(path, &text)? {
        MotionKind::SeedData => SeedWalk::parse(&text, path)?
            .to_clip(&file_stem(path))
            .into(),
        MotionKind::Clip => Clip::parse_toml(&text, path)?.into(),
        MotionKind::Bvh => {
            let bvh = mocap::read(text.as_bytes(), &path.display().to_string())?;
            let joint_map = match map {
                Some(map) => mocap::JointMap::load(map, bvh.skeleton())?,
                None => mocap::JointMap::detect(bvh.skeleton())
                    .with_context(|| format!("{}: retargeting", path.display()))?,
            };
            let retargeted = mocap::retarget(&bvh, joint_map, body, &file_stem(path))
                .with_context(|| format!("{}: retargeting", path.display()))?;
            if retargeted.skipped_reference_frame() {
                tracing::info!(
                    "{}: frame 0 is a reference pose (a jump to frame 1 far beyond the motion's own); it is left out",
                    path.display()
                );
            }
            tracing::info!(
                "{}: {} frames at {} Hz, joints mapped by the {} map",
                path.display(),
                retargeted.clip.keys.len(),
                retargeted.clip.frame_rate.unwrap_or(0),
                retargeted.map.kind
            );
            Loaded {
                clip: retargeted.clip,
                placement: Some(retargeted.placement),
            }
        }
    })
}

/// The middle of the ground a motion covers, unless it travels further than half the body's
/// height (then the view follows it).
fn fixed_view_centre(clip: &Clip, stature: f32) -> Option<Vec3> {
    let (low, high) = clip.keys.iter().fold(
        (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)),
        |(low, high), key| {
            (
                low.min(key.pose.translation),
                high.max(key.pose.translation),
            )
        },
    );
    let extent = (high - low).max(Vec3::ZERO);
    (extent.x.max(extent.z) <= 0.5 * stature).then(|| {
        let middle = (low + high) / 2.0;
        Vec3::new(middle.x, 0.0, middle.z)
    })
}

/// A clip of more frames than can be played is refused, naming its source.
pub fn check_length(clip: &Clip, source: &str, frames_per_second: u32) -> anyhow::Result<()> {
    clip.check_length(frames_per_second)
        .map_err(|too_long| anyhow::anyhow!("{source}: {too_long}"))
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
    let mut problems = describe_all(&check_limits(clip, &profile.limits), frames_per_second);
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
