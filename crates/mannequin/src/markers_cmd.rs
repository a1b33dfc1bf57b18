//! `mannequin markers`: the markers a motion would carry on a person's body, as a TRC file (the
//! ground truth for inverse kinematics, and a way to look at a marker set).

use crate::motion::{Motion, MotionArgs};
use crate::output::{check_target, write_file, Existing};
use anyhow::{bail, Context as _};
use body::PosedBody;
use markers::MarkerSet;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct MarkersArgs {
    #[command(flatten)]
    pub motion: MotionArgs,
    /// The marker set: built in (seed21, gait2354) or a TOML file (see docs/markers.md).
    #[arg(long, value_name = "SET")]
    pub set: String,
    /// Where to write the markers (TRC, millimetres, Y-up).
    #[arg(long, value_name = "FILE.trc")]
    pub out: PathBuf,
    /// Frames per second for keyframes (a capture keeps its own rate).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub frames: u32,
    /// Replace FILE.trc if it exists.
    #[arg(long)]
    pub overwrite: bool,
}

pub fn run(args: MarkersArgs) -> anyhow::Result<()> {
    if !args
        .out
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("trc"))
    {
        bail!("{}: expected an output ending in .trc", args.out.display());
    }
    let existing = Existing::replaced_if(args.overwrite);
    check_target(&args.out, existing).context("--out")?;
    let set = MarkerSet::named_or_file(&args.set).context("--set")?;
    let motion = Motion::load(&args.motion, args.frames)?;
    let rate = motion.frames_per_second(args.frames);
    let frames = motion.clip.frame_count(rate, 1);
    let placed = set.place(&motion.body);
    let posed: Vec<PosedBody> = (0..frames)
        .map(|frame| {
            let mut posed = PosedBody::default();
            motion.pose_into(frame, rate, &mut posed);
            posed
        })
        .collect();
    let recorded = placed.record(&posed, f64::from(rate));
    let name = args
        .out
        .file_name()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    write_file(
        &args.out,
        markers::trc::write(&recorded, &name).as_bytes(),
        existing,
    )?;
    tracing::info!(
        "{}: {} markers of set {} over {frames} frames at {rate} Hz",
        args.out.display(),
        placed.names.len(),
        set.name
    );
    Ok(())
}
