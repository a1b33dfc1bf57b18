//! `mannequin render`: frames of the animated body to PNG, headless, mono or stereo.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::str::FromStr;

use anyhow::{bail, Context as _};
use body::PosedBody;
use glam::Vec3;
use render::{
    Context, ContextOptions, OffscreenOptions, OffscreenRenderer, Output, Scene, Screen,
    StereoCamera,
};

use crate::look::Look;
use crate::motion::{Motion, MotionArgs};
use crate::output::{check_free, check_target, encode_png, Existing, Written};
use crate::scene::{body_scene, default_camera, skin_color, skin_scene, SkinSurface};

/// Frames per key interval (per clip second), the seed's FRAMES default.
const FRAMES_PER_KEY: u32 = 20;
/// Most frames one run renders (an hour and a half at 20 frames a second): a longer range is
/// a slip of the keyboard, and each of its files is checked before the first is rendered.
const MAX_FRAMES_PER_RUN: u64 = 100_000;

#[derive(clap::Args)]
pub struct RenderArgs {
    #[command(flatten)]
    pub motion: MotionArgs,
    /// The frame to render (20 frames per key interval; one walk cycle is frames 0..160).
    #[arg(long, value_name = "F", conflicts_with = "frames")]
    pub frame: Option<u64>,
    /// Render frames A to B (B excluded; `A..=B` includes it) as a numbered PNG sequence
    /// into the folder given by --out.
    #[arg(long, value_name = "A..B")]
    pub frames: Option<FrameRange>,
    /// Size of each output image in pixels.
    #[arg(long, value_name = "WxH", default_value = "1280x720")]
    pub size: Size,
    /// What to draw: one view, one eye, both eyes as two files, side by side, or a red-cyan
    /// anaglyph.
    #[arg(long, value_enum, default_value = "sbs")]
    pub stereo: StereoMode,
    /// World z of the zero-parallax plane (0 passes through the body; > 0 in front of it).
    #[arg(
        long,
        value_name = "Z",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub zero_parallax_z: f32,
    /// Overall separation of the two eyes, world units (default: comfortable for the body).
    #[arg(long, value_name = "C", allow_negative_numbers = true)]
    pub eye_separation: Option<f32>,
    /// World z of the camera on the +z axis (default: the whole body in frame).
    #[arg(long, value_name = "D", allow_negative_numbers = true)]
    pub camera_distance: Option<f32>,
    /// Turn the body about the vertical axis, degrees (the seed's rotation).
    #[arg(
        long,
        value_name = "DEGREES",
        default_value_t = 0.0,
        allow_negative_numbers = true
    )]
    pub turn: f32,
    /// Output PNG, or the folder for --frames.
    #[arg(long, value_name = "PATH")]
    pub out: PathBuf,
    /// Use this Vulkan device (index or part of its name; also MANNEQUIN_DEVICE).
    #[arg(long, value_name = "DEVICE")]
    pub device: Option<String>,
    /// Draw the two eyes in two passes even where multiview is available.
    #[arg(long)]
    pub two_passes: bool,
    /// Replace PNGs that already exist (by default an existing file is an error and is kept).
    #[arg(long)]
    pub overwrite: bool,
    /// How the body looks: a smooth skin, or the seed's boxes and spheres.
    #[arg(long, value_enum, default_value = "skin")]
    pub look: Look,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum StereoMode {
    Mono,
    Left,
    Right,
    Pair,
    Sbs,
    Anaglyph,
}

impl StereoMode {
    fn output(self) -> Output {
        match self {
            StereoMode::Mono => Output::Mono,
            StereoMode::Left => Output::Left,
            StereoMode::Right => Output::Right,
            StereoMode::Pair => Output::Pair,
            StereoMode::Sbs => Output::SideBySide,
            StereoMode::Anaglyph => Output::Anaglyph,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Size {
    pub width: u32,
    pub height: u32,
}

impl FromStr for Size {
    type Err = String;

    fn from_str(text: &str) -> Result<Size, String> {
        let expected = || format!("`{text}` is not a size; expected WIDTHxHEIGHT, e.g. 1280x720");
        let (w, h) = text.split_once(['x', 'X']).ok_or_else(expected)?;
        let (width, height) = match (w.trim().parse::<u32>(), h.trim().parse::<u32>()) {
            (Ok(width), Ok(height)) => (width, height),
            _ => return Err(expected()),
        };
        crate::image_size::check(width, height)
            .map_err(|problem| format!("`{text}`: {problem}"))?;
        Ok(Size { width, height })
    }
}

/// Frames `start..end` (end excluded).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameRange {
    pub start: u64,
    pub end: u64,
}

impl FromStr for FrameRange {
    type Err = String;

    fn from_str(text: &str) -> Result<FrameRange, String> {
        let expected = || format!("`{text}` is not a frame range; expected A..B or A..=B");
        let (start, end, inclusive) = match text.split_once("..=") {
            Some((a, b)) => (a, b, true),
            None => {
                let (a, b) = text.split_once("..").ok_or_else(expected)?;
                (a, b, false)
            }
        };
        let (start, end) = match (start.trim().parse::<u64>(), end.trim().parse::<u64>()) {
            (Ok(start), Ok(end)) => (start, end.checked_add(u64::from(inclusive))),
            _ => return Err(expected()),
        };
        let end = end.ok_or_else(|| format!("`{text}`: the last frame is {}", u64::MAX - 1))?;
        if end <= start {
            return Err(format!("`{text}`: the range holds no frame"));
        }
        Ok(FrameRange { start, end })
    }
}

pub fn run(args: RenderArgs) -> anyhow::Result<()> {
    let motion = Motion::load(&args.motion, FRAMES_PER_KEY)?;
    let output = args.stereo.output();
    let stature = motion.body.standing_height();
    let camera = camera(&args, stature)?;
    let existing = Existing::replaced_if(args.overwrite);
    let plan = Plan::new(&args, existing)?;
    let ctx = Context::new(&ContextOptions {
        device: args.device.clone(),
        ..ContextOptions::default()
    })?;
    let mut renderer = OffscreenRenderer::new(
        &ctx,
        &OffscreenOptions {
            width: args.size.width,
            height: args.size.height,
            output,
            multiview: !args.two_passes,
        },
    )
    .with_context(|| format!("--size {}x{}", args.size.width, args.size.height))?;
    let surface = match args.look {
        Look::Skin => Some(SkinSurface::new(&ctx, &motion.body)?),
        Look::Mannequin => None,
    };
    if output != Output::Mono {
        warn_if_uncomfortable(&motion, surface.as_ref(), &camera, &args, plan.frames.start);
    }
    // Every file of this run, removed again (with a folder it made) if the run fails.
    let mut written = plan.start_writing()?;
    let progress = progress_bar(plan.frames.end - plan.frames.start);
    for frame in plan.frames.clone() {
        let (scene, centre) = frame_scene(&motion, surface.as_ref(), frame);
        let camera = StereoCamera { centre, ..camera };
        let images = renderer.render(&scene, &camera)?;
        for (image, path) in images.iter().zip(plan.paths(frame)) {
            let bytes = encode_png(image.width, image.height, &image.pixels)?;
            written.write(&path, &bytes, existing)?;
        }
        progress.inc(1);
    }
    progress.finish_and_clear();
    // With validation asked for (MANNEQUIN_VALIDATION=1), its errors make the run fail.
    let errors = ctx.validation_errors();
    if errors > 0 {
        bail!("the Vulkan validation layer reported {errors} error(s), logged above");
    }
    written.keep();
    Ok(())
}

/// The frames to render and where each goes, every target checked before anything is made.
struct Plan {
    frames: std::ops::Range<u64>,
    /// `--out` for one frame, the folder for a sequence.
    out: PathBuf,
    /// The sequence's folder is made when writing starts.
    make_folder: bool,
    sequence: bool,
    pair: bool,
    digits: usize,
}

impl Plan {
    fn new(args: &RenderArgs, existing: Existing) -> anyhow::Result<Plan> {
        let (frames, out, make_folder, sequence) = match args.frames {
            None => {
                let frame = args.frame.unwrap_or(0);
                let end = frame.checked_add(1).with_context(|| {
                    format!("--frame {frame}: the last frame is {}", u64::MAX - 1)
                })?;
                (frame..end, png_path(&args.out)?, false, false)
            }
            Some(range) => {
                let count = range.end - range.start;
                if count > MAX_FRAMES_PER_RUN {
                    bail!(
                        "--frames {}..{}: {count} frames; one run renders at most \
                         {MAX_FRAMES_PER_RUN} (split the range)",
                        range.start,
                        range.end
                    );
                }
                let folder = &args.out;
                let make_folder = match std::fs::metadata(folder) {
                    Ok(metadata) if metadata.is_dir() => false,
                    Ok(_) => bail!(
                        "--out {}: --frames writes into a folder, and this is a file",
                        folder.display()
                    ),
                    // The folder's own folder must take it.
                    Err(_) => {
                        check_target(folder, Existing::Keep)?;
                        true
                    }
                };
                (range.start..range.end, folder.clone(), make_folder, true)
            }
        };
        let plan = Plan {
            digits: frames.end.saturating_sub(1).to_string().len().max(4),
            frames,
            out,
            make_folder,
            sequence,
            pair: args.stereo == StereoMode::Pair,
        };
        if !plan.make_folder {
            for (index, frame) in plan.frames.clone().enumerate() {
                for path in plan.paths(frame) {
                    // The folder is tried once; then only whether each name is free.
                    if index == 0 {
                        check_target(&path, existing)?;
                    } else {
                        check_free(&path, existing)?;
                    }
                }
            }
        }
        Ok(plan)
    }

    /// The files one frame becomes.
    fn paths(&self, frame: u64) -> Vec<PathBuf> {
        let path = if self.sequence {
            let digits = self.digits;
            self.out.join(format!("frame-{frame:0digits$}.png"))
        } else {
            self.out.clone()
        };
        eye_paths(&path, self.pair)
    }

    fn start_writing(&self) -> anyhow::Result<Written> {
        let mut written = Written::default();
        if self.make_folder {
            written.make_folder(&self.out)?;
        }
        Ok(written)
    }
}

/// `--out` for one image: a `.png` name, given or added.
fn png_path(out: &Path) -> anyhow::Result<PathBuf> {
    if out.is_dir() {
        bail!(
            "--out {}: is a directory; give a PNG file name (or use --frames)",
            out.display()
        );
    }
    match out.extension() {
        None => Ok(out.with_extension("png")),
        Some(extension) if extension.eq_ignore_ascii_case("png") => Ok(out.to_path_buf()),
        Some(extension) => bail!(
            "--out {}: render writes PNG only, not .{}; expected a name ending in .png",
            out.display(),
            extension.to_string_lossy()
        ),
    }
}

/// `PATH`, or for a pair `PATH` with `-left` and `-right` before the extension.
fn eye_paths(path: &Path, pair: bool) -> Vec<PathBuf> {
    if !pair {
        return vec![path.to_path_buf()];
    }
    let stem = path
        .file_stem()
        .unwrap_or_default()
        .to_string_lossy()
        .into_owned();
    let extension = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    ["left", "right"]
        .map(|eye| path.with_file_name(format!("{stem}-{eye}{extension}")))
        .to_vec()
}

fn camera(args: &RenderArgs, stature: f32) -> anyhow::Result<StereoCamera> {
    let defaults = default_camera(stature, glam::Vec3::ZERO);
    let camera = StereoCamera {
        zero_parallax_z: args.zero_parallax_z,
        eye_separation: args.eye_separation.unwrap_or(defaults.eye_separation),
        camera_distance: args.camera_distance.unwrap_or(defaults.camera_distance),
        turn_deg: args.turn,
        ..defaults
    };
    camera.check().map_err(|problem| {
        anyhow::anyhow!(
            "--zero-parallax-z {} --camera-distance {} --eye-separation {} --turn {}: {problem}",
            camera.zero_parallax_z,
            camera.camera_distance,
            camera.eye_separation,
            camera.turn_deg
        )
    })?;
    Ok(camera)
}

/// The scene of one frame in the look asked for (the skin when `surface` is given), and the
/// centre the view follows.
fn frame_scene(motion: &Motion, surface: Option<&SkinSurface>, frame: u64) -> (Scene, Vec3) {
    let mut posed = PosedBody::default();
    motion.pose_into(frame, motion.frames_per_second(FRAMES_PER_KEY), &mut posed);
    let centre = motion.view_centre(&posed);
    let scene = match surface {
        Some(surface) => skin_scene(
            &motion.body,
            surface,
            &mut posed,
            motion.ground,
            centre,
            |part| skin_color(part, &[]),
        ),
        None => body_scene(&motion.body, &posed, centre),
    };
    (scene, centre)
}

/// A warning (not an error: the user may want it) when the scene's parallax would be
/// uncomfortable on a typical monitor.
fn warn_if_uncomfortable(
    motion: &Motion,
    surface: Option<&SkinSurface>,
    camera: &StereoCamera,
    args: &RenderArgs,
    frame: u64,
) {
    let (scene, centre) = frame_scene(motion, surface, frame);
    let camera = &StereoCamera { centre, ..*camera };
    let aspect = args.size.width as f32 / args.size.height as f32;
    // Side by side, each eye's image fills half the picture, and so half the screen.
    let (aspect, screen) = match args.stereo {
        StereoMode::Sbs => (
            aspect * 0.5,
            Screen {
                width_mm: Screen::default().width_mm * 0.5,
                ..Screen::default()
            },
        ),
        _ => (aspect, Screen::default()),
    };
    if let Some(depth) = scene.depth_range(camera) {
        let report = camera.check_parallax(depth, aspect, &screen);
        if !report.comfortable() {
            tracing::warn!(
                "parallax beyond comfort on a {} mm wide screen seen from {} mm: nearest {:.1} mm, \
                 farthest {:.1} mm (limits -{:.1} and +{:.1} mm); lower --eye-separation or move \
                 --zero-parallax-z toward the body",
                screen.width_mm,
                screen.viewer_distance_mm,
                report.nearest_mm,
                report.farthest_mm,
                report.negative_limit_mm,
                report.positive_limit_mm
            );
        }
    }
}

pub(crate) fn progress_bar(frames: u64) -> indicatif::ProgressBar {
    if frames > 1 && std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(frames)
    } else {
        indicatif::ProgressBar::hidden()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_refuse_the_impossible() {
        assert_eq!(
            "640x480".parse::<Size>(),
            Ok(Size {
                width: 640,
                height: 480
            })
        );
        for bad in [
            "0x480",
            "640x0",
            "640",
            "axb",
            "-1x5",
            "20000x10",
            "16000x16000",
        ] {
            assert!(bad.parse::<Size>().is_err(), "{bad}");
        }
    }

    #[test]
    fn frame_ranges_parse() {
        assert_eq!(
            "3..7".parse::<FrameRange>(),
            Ok(FrameRange { start: 3, end: 7 })
        );
        assert_eq!(
            "3..=7".parse::<FrameRange>(),
            Ok(FrameRange { start: 3, end: 8 })
        );
        for bad in [
            "7..3",
            "3..3",
            "3",
            "a..b",
            "..4",
            "0..=18446744073709551615",
        ] {
            assert!(bad.parse::<FrameRange>().is_err(), "{bad}");
        }
    }

    #[test]
    fn an_image_name_ends_in_png_or_gets_it() {
        assert_eq!(png_path(Path::new("pp")).unwrap(), PathBuf::from("pp.png"));
        assert_eq!(
            png_path(Path::new("a/b.PNG")).unwrap(),
            PathBuf::from("a/b.PNG")
        );
        let error = png_path(Path::new("x.jpg")).unwrap_err().to_string();
        assert!(
            error.contains("not .jpg") && error.contains(".png"),
            "{error}"
        );
    }

    #[test]
    fn a_pair_names_its_eyes_before_the_extension() {
        let paths = eye_paths(Path::new("out/walk.png"), true);
        assert_eq!(
            paths,
            vec![
                PathBuf::from("out/walk-left.png"),
                PathBuf::from("out/walk-right.png")
            ]
        );
        assert_eq!(
            eye_paths(Path::new("walk"), true)[1],
            PathBuf::from("walk-right")
        );
        assert_eq!(
            eye_paths(Path::new("walk.png"), false),
            vec![PathBuf::from("walk.png")]
        );
    }
}
