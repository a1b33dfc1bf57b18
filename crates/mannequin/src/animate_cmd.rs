//! `mannequin animate`: every frame's pose as JSON Lines on stdout.

use crate::motion::{Motion, MotionArgs};
use crate::output::{check_target, write_file, Existing};
use animation::MAX_FRAMES_PER_PLAY;
use anyhow::{bail, Context as _};
use body::{Axis, Joint, Part, PosedBody};
use serde::ser::{Serialize, SerializeMap, Serializer};
use std::io::Write;

#[derive(clap::Args)]
pub struct AnimateArgs {
    #[command(flatten)]
    pub motion: MotionArgs,
    /// Frames between two keyframes (frames per clip second).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub frames: u32,
    /// Also write the numbers read from `--data` back to FILE in the same layout (the seed's
    /// `test.txt` echo). An existing FILE is an error and is kept.
    #[arg(long, value_name = "FILE", requires = "data")]
    pub echo: Option<std::path::PathBuf>,
    /// How many times to play a looping clip.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub cycles: u32,
}

pub fn run(args: AnimateArgs) -> anyhow::Result<()> {
    if let Some(echo) = &args.echo {
        check_target(echo, Existing::Keep).context("--echo")?;
    }
    let motion = Motion::load(&args.motion, args.frames)?;
    // A capture plays once at its own rate: one line per captured frame.
    let rate = motion.frames_per_second(args.frames);
    let frame_count = match motion.clip.frame_rate {
        Some(_) => motion.clip.frame_count(rate, 1),
        None => motion.clip.frame_count(rate, args.cycles),
    };
    if frame_count > MAX_FRAMES_PER_PLAY {
        bail!(
            "--frames {} --cycles {}: {frame_count} frames; one run prints at most \
             {MAX_FRAMES_PER_PLAY}",
            args.frames,
            args.cycles
        );
    }
    if let (Some(echo), Some(data)) = (&args.echo, &args.motion.data) {
        let text = animation::SeedWalk::load(data)?.to_text();
        write_file(echo, text.as_bytes(), Existing::Keep).context("--echo")?;
    }
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut posed = PosedBody::default();
    for frame in 0..frame_count {
        let pose = motion.pose(frame, rate);
        motion
            .body
            .pose_into_grounded(&pose, motion.ground, &mut posed);
        let line = FrameLine {
            frame,
            time: f64::from(motion.clip.frame_time(frame, rate)),
            angles: Angles(&pose),
            rotations: Rotations(&pose),
            joints: Joints(&posed),
            base_y: posed.base_y,
            min_y: posed.min_y,
        };
        let written = serde_json::to_writer(&mut out, &line)
            .map_err(std::io::Error::from)
            .and_then(|()| out.write_all(b"\n"));
        if let Err(error) = written {
            return quiet_on_closed_pipe(error);
        }
    }
    out.flush().or_else(quiet_on_closed_pipe)
}

/// A reader that stops early (`| head`) is not an error.
fn quiet_on_closed_pipe(error: std::io::Error) -> anyhow::Result<()> {
    if error.kind() == std::io::ErrorKind::BrokenPipe {
        Ok(())
    } else {
        Err(anyhow::Error::new(error).context("writing to standard output"))
    }
}

#[derive(serde::Serialize)]
struct FrameLine<'a> {
    frame: u64,
    /// Seconds from the motion's start.
    time: f64,
    angles: Angles<'a>,
    rotations: Rotations<'a>,
    joints: Joints<'a>,
    base_y: f32,
    min_y: f32,
}

/// The 15 `data.txt` columns, x-axis degrees, in column order.
struct Angles<'a>(&'a body::Pose);

impl Serialize for Angles<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let columns = Part::seed_columns();
        let mut map = serializer.serialize_map(Some(columns.len()))?;
        for &part in columns {
            if let Some(name) = part.column_name() {
                map.serialize_entry(name, &self.0.angle(part, Axis::X))?;
            }
        }
        map.end()
    }
}

/// Every articulation's `[x, y, z]` degrees in our order (Rx · Ry · Rz), named as in clip
/// files: `base` for the root, then each joint.
struct Rotations<'a>(&'a body::Pose);

impl Serialize for Rotations<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(Part::ALL.len()))?;
        for part in Part::TOP_DOWN {
            let name = animation::clip_file::articulation_name(part);
            map.serialize_entry(name, &self.0.rotations[part.index()].to_array())?;
        }
        map.end()
    }
}

/// World positions: the base's centre, then every joint.
struct Joints<'a>(&'a PosedBody);

impl Serialize for Joints<'_> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut map = serializer.serialize_map(Some(Joint::ALL.len() + 1))?;
        map.serialize_entry("base", &self.0.joint_position(Part::Base).to_array())?;
        for joint in Joint::ALL {
            map.serialize_entry(
                joint.name(),
                &self.0.joint_position(joint.child()).to_array(),
            )?;
        }
        map.end()
    }
}
