//! Runs the emitter driver on a simulated vsync (120 Hz by default) with every core loaded by
//! busy threads, and reports the error between scheduled and actual toggle times and the eye
//! errors. The framed protocol goes over a real pseudo-terminal pair, so every toggle is a
//! real write, and the reference decoder on the other end checks the eye of every refresh.
//!
//! `--baseline` runs the same sleep-then-spin wait on a bare real-time thread instead of the
//! driver, then spins and records every stretch the thread did not run at all: the floor this
//! machine sets.
//!
//! ```text
//! cargo run --release -p emitter-receiver --bin emitter-bench -- [--seconds 12] [--hz 120]
//!     [--load-threads N] [--miss-every 7] [--spin-us 500] [--no-realtime] [--baseline]
//! ```

use std::io::Read;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use clap::Parser;
use emitter::{Config, Driver, Protocol, TimingStats, VsyncSource};
use emitter_receiver::{Decoder, Frame};
use serialport::{SerialPort, TTYPort};

#[derive(Parser)]
#[command(name = "emitter-bench", about = "Emitter timing under load")]
struct Args {
    #[arg(long, default_value_t = 12.0)]
    seconds: f64,
    #[arg(long, default_value_t = 120.0)]
    hz: f64,
    /// Busy threads (default: one per core).
    #[arg(long)]
    load_threads: Option<usize>,
    /// The simulated presenter misses every N-th refresh (the eye repeats).
    #[arg(long, default_value_t = 7)]
    miss_every: u64,
    /// Spin margin before each toggle, µs (default: the driver's).
    #[arg(long)]
    spin_us: Option<u64>,
    #[arg(long)]
    no_realtime: bool,
    /// Time a bare sleep-then-spin loop instead of the driver.
    #[arg(long)]
    baseline: bool,
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(2),
        Err(error) => {
            eprintln!("error: {error:#}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<bool> {
    let args = Args::parse();
    if !(args.seconds > 0.0 && args.hz >= 1.0 && args.miss_every >= 2) {
        bail!("expected --seconds above 0, --hz of 1 or more and --miss-every of 2 or more");
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let load_threads = args.load_threads.unwrap_or(cores);
    let mut config = Config::new("", Protocol::Framed);
    if let Some(spin) = args.spin_us {
        config.spin_margin = Duration::from_micros(spin);
    }
    config.realtime = !args.no_realtime;
    config.vsync = VsyncSource::Simulated { hz: args.hz };
    config.miss_every = Some(args.miss_every);

    let stop_load = Arc::new(AtomicBool::new(false));
    let loaders: Vec<_> = (0..load_threads).map(|_| busy_thread(&stop_load)).collect();
    println!(
        "emitter-bench: {}, simulated {} Hz, miss every {}, {} s, {} busy threads on {} cores, spin {} µs",
        if args.baseline { "bare sleep-then-spin loop" } else { "driver, framed over a pty" },
        args.hz,
        args.miss_every,
        args.seconds,
        load_threads,
        cores,
        config.spin_margin.as_micros()
    );
    let passed = if args.baseline {
        baseline(&args, &config);
        true
    } else {
        drive(&args, config)?
    };
    stop_load.store(true, Ordering::Relaxed);
    for loader in loaders {
        let _ = loader.join();
    }
    Ok(passed)
}

fn busy_thread(stop: &Arc<AtomicBool>) -> std::thread::JoinHandle<()> {
    let stop = Arc::clone(stop);
    std::thread::spawn(move || {
        let mut x = 1u64;
        while !stop.load(Ordering::Relaxed) {
            for _ in 0..10_000 {
                x = std::hint::black_box(x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1));
            }
        }
    })
}

fn print_timing(what: &str, stats: &TimingStats) {
    println!(
        "{what} over {} toggles: p50 {} µs, p99 {} µs, max {} µs; within 50 µs {:.2} %, within 250 µs {:.2} %",
        stats.count(),
        stats.percentile(0.5).as_micros(),
        stats.percentile(0.99).as_micros(),
        stats.max().as_micros(),
        100.0 * stats.share_within(Duration::from_micros(50)),
        100.0 * stats.share_within(Duration::from_micros(250))
    );
}

fn drive(args: &Args, mut config: Config) -> Result<bool> {
    let (mut master, slave) = TTYPort::pair().context("opening a pseudo-terminal pair")?;
    config.port = slave
        .name()
        .context("the pseudo-terminal has no name")?
        .into();
    master.set_timeout(Duration::from_millis(100))?;
    let stop_reader = Arc::new(AtomicBool::new(false));
    let reader = {
        let stop = Arc::clone(&stop_reader);
        std::thread::spawn(move || {
            let mut decoder = Decoder::new();
            let mut refreshes = Vec::new();
            let mut buffer = [0u8; 512];
            while !stop.load(Ordering::Relaxed) {
                if let Ok(count) = master.read(&mut buffer) {
                    for frame in decoder.push(&buffer[..count]) {
                        if let Frame::Refresh(refresh) = frame {
                            refreshes.push(refresh);
                        }
                    }
                }
            }
            (refreshes, decoder.crc_errors)
        })
    };

    let driver = Driver::start(config)?;
    std::thread::sleep(Duration::from_secs_f64(args.seconds));
    let report = driver.stop()?;
    std::thread::sleep(Duration::from_millis(300));
    stop_reader.store(true, Ordering::Relaxed);
    let (refreshes, crc_errors) = reader
        .join()
        .map_err(|_| anyhow::anyhow!("the reader thread panicked"))?;

    // Refresh k shows the left eye when the number of presents so far (k less the misses)
    // is even.
    let expected_right = |refresh: u64| (refresh - refresh / args.miss_every) % 2 == 1;
    let eye_errors = refreshes
        .iter()
        .filter(|r| r.right != expected_right(u64::from(r.refresh)))
        .count();
    let missing = refreshes
        .windows(2)
        .map(|pair| u64::from(pair[1].refresh.saturating_sub(pair[0].refresh)).saturating_sub(1))
        .sum::<u64>();

    println!(
        "machine: {} cores, {}",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        cpu_model()
    );
    println!("priority: {}", report.priority);
    print_timing("scheduling error", &report.timing);
    println!(
        "refreshes received {}, eye errors {}, crc errors {}, refreshes skipped by a held-up thread {}, write timeouts {}",
        refreshes.len(),
        eye_errors,
        crc_errors,
        missing,
        report.write_timeouts
    );
    Ok(eye_errors == 0 && crc_errors == 0 && refreshes.len() as u64 == report.eyes_sent)
}

/// The same wait as the driver's timing thread, with nothing else: the machine's own floor.
fn baseline(args: &Args, config: &Config) {
    let spin = config.spin_margin;
    let realtime = config.realtime;
    let period = Duration::from_secs_f64(1.0 / args.hz);
    let seconds = args.seconds;
    let measured = std::thread::spawn(move || -> (TimingStats, (Duration, Vec<Duration>)) {
        if realtime {
            let param = libc::sched_param { sched_priority: 40 };
            // SAFETY: pid 0 is this thread; `param` outlives the call.
            let ok = unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } == 0;
            println!(
                "priority: {}",
                if ok {
                    "SCHED_FIFO 40"
                } else {
                    "normal (refused)"
                }
            );
        }
        let mut stats = TimingStats::default();
        let start = Instant::now();
        let mut target = start + period;
        while target < start + Duration::from_secs_f64(seconds) {
            let wake = target - spin;
            let now = Instant::now();
            if wake > now {
                std::thread::sleep(wake - now);
            }
            while Instant::now() < target {
                std::hint::spin_loop();
            }
            stats.record(Instant::now() - target);
            // Like the driver's simulated clock: a held-up thread skips the refreshes it missed.
            while target <= Instant::now() {
                target += period;
            }
        }
        let wake_ups = stats;
        (wake_ups, cpu_losses(seconds))
    });
    if let Ok((wake_ups, (spun, gaps))) = measured.join() {
        print_timing("wake-up error", &wake_ups);
        let lost: Duration = gaps.iter().sum();
        println!(
            "CPU taken from a spinning thread: {} gaps over 250 µs in {:.1} s, {} ms in all, largest {} ms",
            gaps.len(),
            spun.as_secs_f64(),
            lost.as_millis(),
            gaps.iter().max().map_or(0, |gap| gap.as_millis())
        );
    }
}

/// Spins (in 0.8 s stretches, below the kernel's real-time throttling) and collects every
/// gap between two clock readings over 250 µs: time the thread did not run at all.
fn cpu_losses(seconds: f64) -> (Duration, Vec<Duration>) {
    let mut gaps = Vec::new();
    let mut spun = Duration::ZERO;
    while spun.as_secs_f64() < seconds {
        let start = Instant::now();
        let mut last = start;
        while last - start < Duration::from_millis(800) {
            let now = Instant::now();
            if now - last > Duration::from_micros(250) {
                gaps.push(now - last);
            }
            last = now;
        }
        spun += last - start;
        std::thread::sleep(Duration::from_millis(200));
    }
    (spun, gaps)
}

fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|info| {
            info.lines()
                .find(|line| line.starts_with("model name"))
                .and_then(|line| line.split(':').nth(1))
                .map(|name| name.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into())
}
