//! `dtw-bench write DIR`: the benchmark's series, as raw little-endian f64 files (frames × dims,
//! row-major) and `DIR/series.json` naming their shapes.
//! `dtw-bench time DIR`: times `swing::distance` on them (wall clock and thread CPU time), one
//! JSON line per case.
//! `tools/peers-dtw.sh` runs both and times dtaidistance on the same files.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{bail, Context, Result};
use clap::{Parser, Subcommand};
use serde_json::json;
use swing::{DtwOptions, Series};

const DIMS: usize = 54;

#[derive(Parser)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Write the series into DIR.
    Write { dir: PathBuf },
    /// Time the DTW distance on the series in DIR.
    Time {
        dir: PathBuf,
        /// Timed samples per case (each long enough to measure: one call or a batch).
        #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u64).range(1..))]
        samples: u64,
    },
}

/// The series (name, frames, shapes seed, tempo): two 1,000-frame recordings of the same motion
/// at different tempi, and an unequal pair that checks the window's handling of lengths.
const SERIES: [(&str, usize, u64, f64); 4] = [
    ("long-a", 1000, 1, 1.0),
    ("long-b", 1000, 1, 0.93),
    ("uneven-a", 1000, 2, 1.0),
    ("uneven-b", 870, 2, 0.9),
];

/// (first, second, window) of each timed case: the two the targets are about, then distance
/// checks of narrow windows (which cut the best path off) and unequal lengths either way round.
const CASES: [(&str, &str, Option<usize>); 7] = [
    ("long-a", "long-b", None),
    ("long-a", "long-b", Some(100)),
    ("long-a", "long-b", Some(10)),
    ("uneven-a", "uneven-b", None),
    ("uneven-a", "uneven-b", Some(100)),
    ("uneven-a", "uneven-b", Some(3)),
    ("uneven-b", "uneven-a", Some(1)),
];

fn main() -> Result<()> {
    match Cli::parse().command {
        Command::Write { dir } => write(&dir),
        Command::Time { dir, samples } => time(&dir, samples),
    }
}

/// Joint-angle-like curves (degrees): each dimension an offset plus harmonics of a slow swing
/// whose amplitudes fall off as 1/k², played at `tempo` with a slow drift that differs between
/// tempi, so a pair needs real warping both ways.
fn joint_curves(frames: usize, seed: u64, tempo: f64) -> Vec<f64> {
    let mut state = seed.wrapping_mul(0x2545_F491_4F6C_DD1D) | 1;
    let mut unit = move || {
        // xorshift64*
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    };
    let dims: Vec<(f64, [f64; 5], [f64; 5])> = (0..DIMS)
        .map(|_| {
            let offset = unit() * 140.0 - 70.0;
            let amplitude =
                std::array::from_fn(|k| (15.0 + 25.0 * unit()) / ((k + 1) * (k + 1)) as f64);
            let phase = std::array::from_fn(|_| unit() * std::f64::consts::TAU);
            (offset, amplitude, phase)
        })
        .collect();
    let mut values = Vec::with_capacity(frames * DIMS);
    for i in 0..frames {
        let t = (i as f64 * tempo + 12.0 * (i as f64 * tempo / 160.0).sin() * tempo) / 90.0;
        for (offset, amplitude, phase) in &dims {
            let harmonics: f64 = (0..5)
                .map(|k| amplitude[k] * ((k + 1) as f64 * t + phase[k]).sin())
                .sum();
            values.push(offset + harmonics);
        }
    }
    values
}

fn write(dir: &Path) -> Result<()> {
    let mut shapes = serde_json::Map::new();
    for (name, frames, seed, tempo) in SERIES {
        let values = joint_curves(frames, seed, tempo);
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let path = dir.join(format!("{name}.f64"));
        std::fs::write(&path, bytes).with_context(|| format!("writing {}", path.display()))?;
        shapes.insert(
            name.into(),
            json!({ "file": format!("{name}.f64"), "frames": frames, "dims": DIMS }),
        );
    }
    let index = dir.join("series.json");
    std::fs::write(&index, serde_json::to_string_pretty(&shapes)?)
        .with_context(|| format!("writing {}", index.display()))?;
    Ok(())
}

fn read(dir: &Path, name: &str) -> Result<Vec<f64>> {
    let path = dir.join(format!("{name}.f64"));
    let bytes = std::fs::read(&path)
        .with_context(|| format!("reading {} (run `dtw-bench write` first)", path.display()))?;
    if !bytes.len().is_multiple_of(8 * DIMS) {
        bail!(
            "{}: {} bytes is not whole frames of {DIMS} f64 values",
            path.display(),
            bytes.len()
        );
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|b| f64::from_le_bytes(b.try_into().expect("chunks of 8")))
        .collect())
}

/// CPU time of this thread: what a call costs when other work shares the cores.
fn thread_cpu_seconds() -> f64 {
    let mut now = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `now` is a valid timespec to write; the clock id is a constant the kernel knows.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) };
    assert_eq!(
        status, 0,
        "the thread CPU clock is always available on Linux"
    );
    now.tv_sec as f64 + now.tv_nsec as f64 * 1e-9
}

fn time(dir: &Path, samples: u64) -> Result<()> {
    for (first, second, window) in CASES {
        let (a, b) = (read(dir, first)?, read(dir, second)?);
        let (a, b) = (Series::new(&a, DIMS)?, Series::new(&b, DIMS)?);
        let options = DtwOptions {
            window,
            derivative: false,
        };
        let run = || swing::distance(a, b, options);
        let start = Instant::now();
        let distance = run()?;
        // Batches of at least 20 ms, so that the clocks' resolution does not matter.
        let batch = (Duration::from_millis(20).as_secs_f64() / start.elapsed().as_secs_f64())
            .ceil()
            .max(1.0) as usize;
        let (mut wall, mut cpu): (Vec<f64>, Vec<f64>) = (0..samples)
            .map(|_| {
                let (start, start_cpu) = (Instant::now(), thread_cpu_seconds());
                for _ in 0..batch {
                    std::hint::black_box(run().ok());
                }
                let per_call = |seconds: f64| seconds * 1e3 / batch as f64;
                (
                    per_call(start.elapsed().as_secs_f64()),
                    per_call(thread_cpu_seconds() - start_cpu),
                )
            })
            .unzip();
        wall.sort_by(f64::total_cmp);
        cpu.sort_by(f64::total_cmp);
        println!(
            "{}",
            json!({
                "first": first, "second": second, "window": window, "distance": distance,
                "ms_min": wall[0], "ms_median": wall[wall.len() / 2],
                "cpu_ms_min": cpu[0], "cpu_ms_median": cpu[cpu.len() / 2],
                "calls": batch as u64 * samples,
            })
        );
    }
    Ok(())
}
