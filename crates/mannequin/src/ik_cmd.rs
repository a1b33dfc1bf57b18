//! `mannequin ik MARKERS --set SET --out FILE`: a marker file (TRC or C3D) solved into a motion
//! of the person's body (BVH on our skeleton or a clip), joint limits as hard bounds, with a
//! report of the fit per frame.

use crate::output::{check_target, Existing, Written};
use anyhow::{bail, Context as _};
use body::{Body, Profile};
use markers::{MarkerSet, UpAxis};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct IkArgs {
    /// The measured markers: a TRC or a C3D file (told by content).
    pub markers: PathBuf,
    /// The marker set: built in (seed21, gait2354) or a TOML file (see docs/markers.md).
    #[arg(long, value_name = "SET")]
    pub set: String,
    /// The person (a profile as written by `mannequin body`); the seed's body otherwise.
    #[arg(long = "body", value_name = "PROFILE")]
    pub body: Option<PathBuf>,
    /// Where to write the motion: `.bvh` (our skeleton) or `.toml` (a clip).
    #[arg(long, value_name = "FILE")]
    pub out: PathBuf,
    /// Also write the fit per frame as JSON (see docs/ik.md).
    #[arg(long, value_name = "FILE.json")]
    pub report: Option<PathBuf>,
    /// The lab's vertical axis (default: y for TRC, z for C3D).
    #[arg(long, value_enum)]
    pub up: Option<UpArg>,
    /// Low-pass the markers before solving, cutoff in Hz (zero-phase fourth-order Butterworth,
    /// gaps kept; off by default: the solve smooths over time itself, see docs/ik.md).
    #[arg(long, value_name = "HZ")]
    pub filter: Option<f64>,
    /// Replace the output files if they exist.
    #[arg(long)]
    pub overwrite: bool,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpArg {
    Y,
    Z,
}

impl From<UpArg> for UpAxis {
    fn from(up: UpArg) -> Self {
        match up {
            UpArg::Y => UpAxis::Y,
            UpArg::Z => UpAxis::Z,
        }
    }
}

#[derive(Clone, Copy)]
enum Format {
    Bvh,
    Clip,
}

fn output_format(path: &Path) -> anyhow::Result<Format> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("bvh") => Ok(Format::Bvh),
        Some(e) if e.eq_ignore_ascii_case("toml") => Ok(Format::Clip),
        _ => bail!(
            "{}: expected an output ending in .bvh or .toml",
            path.display()
        ),
    }
}

pub fn run(args: IkArgs) -> anyhow::Result<()> {
    let format = output_format(&args.out).context("--out")?;
    let existing = Existing::replaced_if(args.overwrite);
    check_target(&args.out, existing).context("--out")?;
    if let Some(report) = &args.report {
        if !report
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
        {
            bail!(
                "--report: {}: expected a file ending in .json",
                report.display()
            );
        }
        if report == &args.out {
            bail!(
                "--report: {} is also --out: expected two files",
                report.display()
            );
        }
        check_target(report, existing).context("--report")?;
    }
    let set = MarkerSet::named_or_file(&args.set).context("--set")?;
    let profile = match &args.body {
        Some(path) => Profile::load(path)?,
        None => Profile::default(),
    };
    let body = Body::new(profile.size.clone());
    let file = markers::read_file(&args.markers, args.up.map(UpAxis::from))?;
    let file = match args.filter {
        Some(hz) => markers::low_passed(&file, hz).context("--filter")?,
        None => file,
    };
    let bar = crate::render_cmd::progress_bar((ik::PASSES * file.frame_count()) as u64);
    let started = std::time::Instant::now();
    let solution = ik::solve_trial(&body, &profile.limits, &set, &file, |_| bar.inc(1))
        .with_context(|| format!("{}", args.markers.display()))?;
    bar.finish_and_clear();
    let elapsed = started.elapsed();
    let name = args
        .markers
        .file_stem()
        .map_or_else(|| "ik".into(), |s| s.to_string_lossy().into_owned());
    let clip = solution.to_clip(&name, file.rate);
    let bytes = match format {
        Format::Clip => clip.to_toml().into_bytes(),
        Format::Bvh => {
            let rate = clip.frame_rate.unwrap_or(60);
            mocap::clip_to_bvh(&clip, &body, clip.ground, rate)?.to_bytes()
        }
    };
    let mut written = Written::default();
    written.write(&args.out, &bytes, existing)?;
    if let Some(path) = &args.report {
        let json = serde_json::to_string_pretty(&solution.report)?;
        written.write(path, json.as_bytes(), existing)?;
    }
    written.keep();
    let summary = &solution.report.summary;
    tracing::info!(
        "{}: {} frames in {:.1} ms ({:.3} ms/frame); marker RMS {:.1} mm, max {:.1} mm; {} interpolated, {} not converged",
        args.markers.display(),
        file.frame_count(),
        elapsed.as_secs_f64() * 1e3,
        elapsed.as_secs_f64() * 1e3 / file.frame_count().max(1) as f64,
        summary.rms_m * 1e3,
        summary.max_m * 1e3,
        summary.frames_interpolated,
        summary.frames_not_converged
    );
    if !summary.unmatched_markers.is_empty() {
        tracing::warn!(
            "{}: markers not in set {}, left out: {}",
            args.markers.display(),
            set.name,
            summary.unmatched_markers.join(", ")
        );
    }
    Ok(())
}
