//! `mannequin view`: the interactive stereo viewer. See docs/viewer.md.

mod app;
mod command;
mod controls;
mod ghost;
mod gpu;
mod menu;
mod newest;
mod publish;
mod script;
mod stats;
mod trial;

use std::path::PathBuf;
use std::time::Duration;

use anyhow::Context as _;
use render::swapchain::PresentMode;

use crate::motion::MotionArgs;
pub use command::StereoMode;

#[derive(clap::Args)]
pub struct ViewArgs {
    #[command(flatten)]
    pub motion: MotionArgs,
    /// How the body looks: a smooth skin, or the seed's boxes and spheres (also the
    /// Human menu and the `look` command).
    #[arg(long, value_enum, default_value = "skin")]
    pub look: crate::look::Look,
    /// Stereo mode at start: frame-sequential, anaglyph, sbs or mono. Default: frame-sequential
    /// when an emitter is configured, anaglyph otherwise.
    #[arg(long, value_parser = parse_stereo_mode)]
    pub stereo: Option<StereoMode>,
    /// Frames between keyframes at start (even; the menu changes it in steps of 2).
    #[arg(long, default_value_t = controls::DEFAULT_FRAMES, value_parser = parse_frames)]
    pub frames: u32,
    /// fifo (one image per vertical blank: needed for frame-sequential), mailbox or immediate.
    #[arg(long, default_value = "fifo", value_parser = parse_present_mode)]
    pub present_mode: PresentMode,
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Start fullscreen (on --monitor, or the window's monitor).
    #[arg(long)]
    pub fullscreen: bool,
    /// The monitor for fullscreen: its index in the start-up log, or part of its name.
    #[arg(long, value_name = "INDEX|NAME")]
    pub monitor: Option<String>,
    /// An expert's swing to play as a ghost beside --motion's (a trainee's swing), aligned
    /// through the swing events; File › Compare with… does the same.
    #[arg(long, value_name = "FILE", requires = "motion")]
    pub ghost: Option<PathBuf>,
    /// The body the ghost's motion was made on (its root travel is scaled from it); the
    /// seed's default body otherwise.
    #[arg(long, value_name = "PROFILE", requires = "ghost")]
    pub ghost_body: Option<PathBuf>,
    /// A marker trial (TRC or C3D) to draw beside the motion fitted to it (`mannequin ik`):
    /// its measured markers and the set's markers on the body, frame by frame.
    #[arg(long, value_name = "FILE", requires = "set")]
    pub markers: Option<PathBuf>,
    /// The marker set of --markers and File › Open markers: built in (seed21, gait2354) or a
    /// TOML file (see docs/markers.md).
    #[arg(long, value_name = "SET")]
    pub set: Option<String>,
    /// The marker files' vertical axis (default: y for TRC, z for C3D).
    #[arg(long, value_enum)]
    pub up: Option<crate::ik_cmd::UpArg>,
    /// Commands to run, one a line (see docs/viewer.md).
    #[arg(long, value_name = "FILE")]
    pub script: Option<PathBuf>,
    /// Write run statistics as JSON here at exit (checked at start: the folder must exist).
    #[arg(long, value_name = "FILE")]
    pub stats: Option<PathBuf>,
    /// Write every refresh's (time, eye, refresh) as JSON Lines here, from a listener thread.
    #[arg(long, value_name = "FILE")]
    pub refresh_log: Option<PathBuf>,
    /// Exit after presenting this many frames (at least 1).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub exit_after_frames: Option<u64>,
    /// Replace existing --stats and --refresh-log files (by default an existing file is an
    /// error and is kept; screenshots and saved profiles never replace a file).
    #[arg(long)]
    pub overwrite: bool,
    /// Report what the driver offers for stereo presentation, then exit.
    #[arg(long)]
    pub probe: bool,
    #[command(flatten)]
    pub emitter: EmitterArgs,
}

/// The shutter-glasses emitter, driven from the viewer's refresh reports. Every other
/// `--emitter-…` option needs `--emitter`: without it there is nothing for it to change.
#[derive(clap::Args)]
pub struct EmitterArgs {
    /// The emitter's serial port (e.g. /dev/serial/by-id/…).
    #[arg(long = "emitter", value_name = "PORT")]
    pub port: Option<PathBuf>,
    /// lines, vesa, bytes or framed.
    #[arg(long = "emitter-protocol", default_value = "lines", requires = "port")]
    pub protocol: String,
    #[arg(long = "emitter-baud", default_value_t = 115_200, requires = "port")]
    pub baud: u32,
    /// Delay from the vertical blank to the shutter change, µs.
    #[arg(long = "emitter-phase-us", default_value_t = 0, requires = "port")]
    pub phase_us: u64,
    /// How long a shutter stays open each refresh, µs (default: until the next refresh).
    #[arg(long = "emitter-open-us", requires = "port")]
    pub open_us: Option<u64>,
    /// Both shutters closed for this long before each eye opens, µs.
    #[arg(long = "emitter-dark-gap-us", default_value_t = 0, requires = "port")]
    pub dark_gap_us: u64,
    /// Open the other eye's shutter (glasses or wiring the wrong way round).
    #[arg(long = "emitter-swap", requires = "port")]
    pub swap: bool,
}

impl ViewArgs {
    fn existing(&self) -> crate::output::Existing {
        crate::output::Existing::replaced_if(self.overwrite)
    }
}

impl EmitterArgs {
    pub fn config(&self) -> anyhow::Result<Option<emitter::Config>> {
        let Some(port) = &self.port else {
            return Ok(None);
        };
        let protocol = emitter::Protocol::from_name(&self.protocol)?;
        let mut config = emitter::Config::new(port, protocol);
        config.baud = self.baud;
        config.timing = emitter::Timing {
            phase_offset: Duration::from_micros(self.phase_us),
            open_time: self.open_us.map(Duration::from_micros),
            dark_gap: Duration::from_micros(self.dark_gap_us),
            swap_eyes: self.swap,
        };
        config.validate()?;
        Ok(Some(config))
    }
}

fn parse_stereo_mode(text: &str) -> Result<StereoMode, String> {
    StereoMode::parse(text)
        .ok_or_else(|| format!("`{text}`: expected frame-sequential, anaglyph, sbs or mono"))
}

fn parse_present_mode(text: &str) -> Result<PresentMode, String> {
    PresentMode::parse(text).ok_or_else(|| format!("`{text}`: expected fifo, mailbox or immediate"))
}

fn parse_frames(text: &str) -> Result<u32, String> {
    match text.parse::<u32>() {
        Ok(n) if (2..=200).contains(&n) && n % 2 == 0 => Ok(n),
        _ => Err(format!("`{text}`: expected an even number from 2 to 200")),
    }
}

pub fn run(args: ViewArgs) -> anyhow::Result<()> {
    if args.probe {
        return probe();
    }
    crate::image_size::check(args.width, args.height).map_err(|problem| {
        anyhow::anyhow!("--width {} --height {}: {problem}", args.width, args.height)
    })?;
    app::run(args)
}

/// `--probe`: the stereo-related extensions and displays the driver offers.
fn probe() -> anyhow::Result<()> {
    let probe = render::present::probe::probe().context("probing the Vulkan driver")?;
    let yes_no = |b: bool| if b { "yes" } else { "no" };
    println!("instance extensions:");
    for e in &probe.instance_extensions {
        println!("  {:<40} {}", e.name, yes_no(e.available));
    }
    for device in &probe.devices {
        println!("device: {}", device.name);
        for e in &device.extensions {
            println!("  {:<40} {}", e.name, yes_no(e.available));
        }
        let has = |name: &str| {
            device
                .extensions
                .iter()
                .any(|e| e.available && e.name == name)
        };
        let timing = if has("VK_KHR_present_wait") && has("VK_KHR_present_id") {
            "present_wait"
        } else if has("VK_GOOGLE_display_timing") {
            "display_timing"
        } else {
            "none (eye order will be assumed from counting presents)"
        };
        println!("  timing source: {timing}");
        if device.displays.is_empty() {
            println!("  direct displays (VK_KHR_display): none");
        }
        for display in &device.displays {
            let rates: Vec<String> = display
                .refresh_millihertz
                .iter()
                .map(|mhz| format!("{:.2} Hz", f64::from(*mhz) / 1000.0))
                .collect();
            println!(
                "  direct display: {} {}x{} [{}]",
                display.name,
                display.resolution.0,
                display.resolution.1,
                rates.join(", ")
            );
        }
    }
    Ok(())
}
