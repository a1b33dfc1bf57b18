//! `mannequin convert IN OUT`: a motion from one format to another on a person's body. The
//! input is told by content (BVH, clip TOML, the seed's data.txt; a capture is retargeted onto
//! the body), the output by OUT's extension: `.bvh` (our skeleton) or `.toml` (a clip).

use crate::motion::load_motion;
use crate::output::{write_file, Existing};
use anyhow::bail;
use body::{Body, Profile};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct ConvertArgs {
    /// The motion to read: `.bvh`, a clip `.toml` or a `data.txt`.
    pub input: PathBuf,
    /// Where to write: `.bvh` or `.toml`. An existing file is kept unless --overwrite.
    pub output: PathBuf,
    /// The body the motion is put on (TOML profile); the seed's default body otherwise.
    #[arg(long = "body", value_name = "PROFILE")]
    pub body: Option<PathBuf>,
    /// For a BVH input: its joints → ours (TOML, "their joint" = "our joint").
    #[arg(long, value_name = "FILE")]
    pub map: Option<PathBuf>,
    /// Frames per second for keyframes written as BVH (a capture keeps its own rate).
    #[arg(long, default_value_t = 20, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub frames: u32,
    /// Replace OUT if it exists.
    #[arg(long)]
    pub overwrite: bool,
}

enum Format {
    Bvh,
    Clip,
}

pub fn run(args: ConvertArgs) -> anyhow::Result<()> {
    let format = match args.output.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("bvh") => Format::Bvh,
        Some(e) if e.eq_ignore_ascii_case("toml") => Format::Clip,
        _ => bail!(
            "{}: expected an output ending in .bvh or .toml",
            args.output.display()
        ),
    };
    let profile = match &args.body {
        Some(path) => Profile::load(path)?,
        None => Profile::default(),
    };
    let body = Body::new(profile.size.clone());
    let clip = load_motion(&args.input, args.map.as_deref(), &body)?;
    let bytes = match format {
        Format::Clip => clip.to_toml().into_bytes(),
        Format::Bvh => {
            let rate = clip.frame_rate.unwrap_or(args.frames);
            mocap::clip_to_bvh(&clip, &body, clip.ground, rate)?.to_bytes()
        }
    };
    let existing = if args.overwrite {
        Existing::Replace
    } else {
        Existing::Keep
    };
    write_file(&args.output, &bytes, existing)
}
