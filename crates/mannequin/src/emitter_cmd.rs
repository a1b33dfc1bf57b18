//! `mannequin emitter list|run`: the serial ports, and an emitter driven from a simulated vsync
//! (the glasses' own test, and ours).

use std::path::PathBuf;
use std::time::Duration;

use anyhow::{bail, Result};
use emitter::{
    parse_byte, BytesProtocol, Config, Driver, Line, LinesProtocol, ModemLines, Protocol,
    VesaProtocol, VsyncSource,
};

#[derive(clap::Subcommand)]
pub enum EmitterCommand {
    /// List the serial ports with what the operating system says of them.
    List,
    /// Drive an emitter from a simulated vsync (eyes alternating at the given rate).
    Run(RunArgs),
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum ProtocolName {
    /// Modem-control glasses: DTR/RTS are the shutter signal (MEKA convention by default).
    Lines,
    /// One line, one level per eye (VESA 3-pin: high = left by default).
    Vesa,
    /// One byte per refresh naming the eye (L / R by default).
    Bytes,
    /// Our framed protocol for emitters that keep their own time (docs/emitter.md).
    Framed,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Level {
    High,
    Low,
}

#[derive(clap::Args)]
pub struct RunArgs {
    /// The serial port, ideally its /dev/serial/by-id/… link (reconnects reopen this path).
    #[arg(long)]
    port: PathBuf,
    #[arg(long, value_enum)]
    protocol: ProtocolName,
    /// The vsync to follow: simulated:HZ.
    #[arg(long, default_value = "simulated:120", value_parser = parse_simulated)]
    vsync: f64,
    /// Stop after this many seconds (default: run until interrupted).
    #[arg(long, value_parser = parse_seconds)]
    seconds: Option<f64>,
    /// Delay from the vblank to the shutter change, µs (shutter response, serial latency).
    #[arg(long, default_value_t = 0)]
    phase_us: u32,
    /// Shutter open time per refresh, µs (default: until the next refresh less the dark gap).
    #[arg(long)]
    open_us: Option<u32>,
    /// Both shutters closed for this long before each eye opens, µs.
    #[arg(long, default_value_t = 0)]
    dark_gap_us: u32,
    #[arg(long, default_value_t = 115_200)]
    baud: u32,
    /// bytes: the byte for the left eye (0x4C, 76 or L).
    #[arg(long, value_parser = parse_byte)]
    left_byte: Option<u8>,
    /// bytes: the byte for the right eye (0x52, 82 or R).
    #[arg(long, value_parser = parse_byte)]
    right_byte: Option<u8>,
    /// Open the other eye's shutter.
    #[arg(long)]
    swap_eyes: bool,
    /// Simulate a presenter that misses every N-th refresh (the previous eye stays on screen).
    #[arg(long)]
    miss_every: Option<u64>,
    /// lines: the lines asserted for the left eye (dtr+rts, dtr, rts or none).
    #[arg(long)]
    lines_left: Option<ModemLines>,
    /// lines: the lines asserted for the right eye.
    #[arg(long)]
    lines_right: Option<ModemLines>,
    /// lines: the lines asserted while idle and during the dark gap.
    #[arg(long)]
    lines_idle: Option<ModemLines>,
    /// vesa: the line that carries the eye (dtr or rts; the other one powers the adapter).
    #[arg(long)]
    vesa_line: Option<Line>,
    /// vesa: the level that means the left eye.
    #[arg(long, value_enum)]
    vesa_left: Option<Level>,
    /// Keep the timing thread at normal priority (no SCHED_FIFO attempt).
    #[arg(long)]
    no_realtime: bool,
}

/// The longest `--seconds` (11.6 days): a run of any length is "until interrupted".
const MAX_SECONDS: f64 = 1e6;

fn parse_simulated(text: &str) -> Result<f64, String> {
    // Only the simulated source exists here, so only it is offered in the messages.
    let expected = || {
        format!(
            "`{text}`: expected simulated:HZ, HZ from 1 to 1000 (`emitter run` has no \
             presenter; the viewer drives an emitter with --emitter)"
        )
    };
    if !text.starts_with("simulated:") {
        return Err(expected());
    }
    match text.parse::<VsyncSource>()? {
        VsyncSource::Simulated { hz } => Ok(hz),
        VsyncSource::Presenter => Err(expected()),
    }
}

fn parse_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(seconds) if seconds.is_finite() && seconds > 0.0 && seconds <= MAX_SECONDS => {
            Ok(seconds)
        }
        _ => Err(format!(
            "`{text}`: expected a number of seconds above 0 and at most {MAX_SECONDS} \
             (leave --seconds out to run until interrupted)"
        )),
    }
}

pub fn run(command: EmitterCommand) -> Result<()> {
    match command {
        EmitterCommand::List => list(),
        EmitterCommand::Run(args) => drive(args),
    }
}

fn list() -> Result<()> {
    let ports = emitter::list_ports()?;
    if ports.is_empty() {
        println!("no serial ports found");
    }
    for port in ports {
        println!("{}\t{}", port.path, port.description);
        for link in port.stable_links {
            println!("\tstable path: {}", link.display());
        }
    }
    Ok(())
}

fn protocol(args: &RunArgs) -> Result<Protocol> {
    // Each protocol's own flags, refused with any other protocol.
    let owned_flags = [
        (
            ProtocolName::Lines,
            args.lines_left.is_some() || args.lines_right.is_some() || args.lines_idle.is_some(),
            "--lines-left/--lines-right/--lines-idle",
            "lines",
        ),
        (
            ProtocolName::Vesa,
            args.vesa_line.is_some() || args.vesa_left.is_some(),
            "--vesa-line/--vesa-left",
            "vesa",
        ),
        (
            ProtocolName::Bytes,
            args.left_byte.is_some() || args.right_byte.is_some(),
            "--left-byte/--right-byte",
            "bytes",
        ),
    ];
    for (owner, present, flags, owner_name) in owned_flags {
        if present && owner != args.protocol {
            bail!("{flags} applies to --protocol {owner_name} only");
        }
    }
    Ok(match args.protocol {
        ProtocolName::Lines => {
            let meka = LinesProtocol::default();
            Protocol::Lines(LinesProtocol {
                left: args.lines_left.unwrap_or(meka.left),
                right: args.lines_right.unwrap_or(meka.right),
                idle: args.lines_idle.unwrap_or(meka.idle),
                open: meka.open,
            })
        }
        ProtocolName::Vesa => {
            let vesa = VesaProtocol::default();
            Protocol::Vesa(VesaProtocol {
                line: args.vesa_line.unwrap_or(vesa.line),
                left_high: args
                    .vesa_left
                    .map_or(vesa.left_high, |l| matches!(l, Level::High)),
            })
        }
        ProtocolName::Bytes => {
            let bytes = BytesProtocol::default();
            Protocol::Bytes(BytesProtocol {
                left: args.left_byte.unwrap_or(bytes.left),
                right: args.right_byte.unwrap_or(bytes.right),
            })
        }
        ProtocolName::Framed => Protocol::Framed,
    })
}

fn drive(args: RunArgs) -> Result<()> {
    let mut config = Config::new(&args.port, protocol(&args)?);
    config.baud = args.baud;
    config.vsync = VsyncSource::Simulated { hz: args.vsync };
    config.miss_every = args.miss_every;
    config.realtime = !args.no_realtime;
    config.timing.phase_offset = Duration::from_micros(args.phase_us.into());
    config.timing.open_time = args.open_us.map(|us| Duration::from_micros(us.into()));
    config.timing.dark_gap = Duration::from_micros(args.dark_gap_us.into());
    config.timing.swap_eyes = args.swap_eyes;
    let protocol_name = config.protocol.name();
    let driver = Driver::start(config)?;
    let how_long = match args.seconds {
        Some(seconds) => format!("for {seconds} s"),
        None => "until interrupted".into(),
    };
    tracing::info!(
        "driving {} with the {} protocol at a simulated {} Hz, {how_long}",
        args.port.display(),
        protocol_name,
        args.vsync
    );
    match args.seconds {
        Some(seconds) => std::thread::sleep(Duration::from_secs_f64(seconds)),
        // Interrupting ends the process; closing the port drops its lines (HUPCL).
        None => loop {
            std::thread::sleep(Duration::from_secs(3600));
        },
    }
    let report = driver.stop()?;
    println!("{report}");
    Ok(())
}
