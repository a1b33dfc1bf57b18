//! `emitter-receiver`: decodes the emitter's framed protocol from a serial port or a file and
//! prints one line per frame, with the shutter each refresh opens (after swap-eyes).
//!
//! ```text
//! emitter-receiver --port /dev/ttyUSB0 [--baud 115200] [--seconds 10]
//! emitter-receiver --input capture.bin      (or --input - for standard input)
//! ```

use std::io::Read;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use clap::Parser;
use emitter_receiver::{Decoder, Frame};

#[derive(Parser)]
#[command(
    name = "emitter-receiver",
    about = "Decode the emitter's framed protocol"
)]
struct Args {
    /// Serial port to read.
    #[arg(long, conflicts_with = "input")]
    port: Option<String>,
    /// File with captured bytes, or - for standard input.
    #[arg(long)]
    input: Option<PathBuf>,
    #[arg(long, default_value_t = 115_200)]
    baud: u32,
    /// Stop reading the port after this many seconds.
    #[arg(long)]
    seconds: Option<f64>,
}

struct Printer {
    decoder: Decoder,
    swap_eyes: bool,
    frames: u64,
}

impl Printer {
    fn feed(&mut self, bytes: &[u8]) {
        for frame in self.decoder.push(bytes) {
            self.frames += 1;
            match frame {
                Frame::Timing(timing) => {
                    self.swap_eyes = timing.swap_eyes;
                    println!(
                        "timing period_ns={} phase_us={} open_us={} dark_gap_us={} swap_eyes={}",
                        timing.period_ns,
                        timing.phase_us,
                        timing.open_us,
                        timing.dark_gap_us,
                        timing.swap_eyes
                    );
                }
                Frame::Hold => println!("hold shutters=open"),
                Frame::Refresh(refresh) => {
                    let name = |right: bool| if right { "right" } else { "left" };
                    println!(
                        "refresh {} eye={} shutter={} since_vblank_us={} locked={}",
                        refresh.refresh,
                        name(refresh.right),
                        name(refresh.right != self.swap_eyes),
                        refresh.since_vblank_us,
                        refresh.locked
                    );
                }
            }
        }
    }
}

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(error) => {
            eprintln!("error: {error:#}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> Result<()> {
    let args = Args::parse();
    let mut printer = Printer {
        decoder: Decoder::new(),
        swap_eyes: false,
        frames: 0,
    };
    match (&args.port, &args.input) {
        (Some(port), None) => read_port(port, &args, &mut printer)?,
        (None, Some(input)) => {
            let mut bytes = Vec::new();
            if input.as_os_str() == "-" {
                std::io::stdin()
                    .read_to_end(&mut bytes)
                    .context("reading standard input")?;
            } else {
                bytes =
                    std::fs::read(input).with_context(|| format!("reading {}", input.display()))?;
            }
            printer.feed(&bytes);
        }
        _ => bail!("give --port PATH or --input FILE"),
    }
    eprintln!(
        "frames {}, crc errors {}, skipped bytes {}",
        printer.frames, printer.decoder.crc_errors, printer.decoder.skipped_bytes
    );
    Ok(())
}

fn read_port(port: &str, args: &Args, printer: &mut Printer) -> Result<()> {
    let mut serial = serialport::new(port, args.baud)
        .timeout(Duration::from_millis(100))
        .open()
        .with_context(|| format!("opening serial port {port}"))?;
    let until = args
        .seconds
        .map(|s| Instant::now() + Duration::from_secs_f64(s));
    let mut buffer = [0u8; 256];
    while until.is_none_or(|until| Instant::now() < until) {
        match serial.read(&mut buffer) {
            Ok(count) => printer.feed(&buffer[..count]),
            Err(error) if error.kind() == std::io::ErrorKind::TimedOut => {}
            Err(error) => return Err(error).with_context(|| format!("reading {port}")),
        }
    }
    Ok(())
}
