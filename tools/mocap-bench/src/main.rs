//! `mocap-bench make SOURCE OUT MB`: a valid BVH of about MB megabytes, SOURCE's hierarchy with
//! its motion repeated and the `Frames:` count to match.
//! `mocap-bench parse ours|bvh_anim|bvh_anim-bytes FILE`: one parse in this process, then one
//! line `parser seconds cpu_seconds frames peak_rss_kib` (wall and user+system time of the
//! parse; VmHWM, the process's peak resident memory). `bvh_anim` streams from a `BufReader`
//! like ours; `bvh_anim-bytes` reads the file whole first (`from_bytes`).
//! `mocap-bench run FILE ROUNDS`: each parser ROUNDS times, alternating, each in a fresh child
//! process, and a table of MB/s and peak RSS with the ratios.

use std::io::{BufRead, BufReader, Write};
use std::process::Command;
use std::time::Instant;

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        [_, "make", source, out, megabytes] => make(source, out, megabytes),
        [_, "parse", parser, file] => parse(parser, file),
        [_, "run", file, rounds] => run(file, rounds),
        _ => Err("usage: mocap-bench make SOURCE OUT MB | parse PARSER FILE | run FILE ROUNDS".into()),
    }
}

fn make(source: &str, out: &str, megabytes: &str) -> Result<(), String> {
    let text = std::fs::read_to_string(source).map_err(|e| format!("{source}: {e}"))?;
    let target: usize = megabytes.parse().map_err(|_| "MB is a whole number")?;
    let motion = text.find("MOTION").ok_or("no MOTION")?;
    let (hierarchy, rest) = text.split_at(motion);
    let mut lines = rest.split_inclusive('\n');
    let _ = (lines.next(), lines.next()); // MOTION, Frames:
    let frame_time = lines.next().ok_or("no Frame Time")?;
    let frames: Vec<&str> = lines.filter(|l| !l.trim().is_empty()).collect();
    let frame_bytes: usize = frames.iter().map(|l| l.len()).sum();
    let repeats = (target << 20).div_ceil(frame_bytes);
    let mut file = std::io::BufWriter::new(std::fs::File::create(out).map_err(|e| e.to_string())?);
    let count = repeats * frames.len();
    write!(file, "{hierarchy}MOTION\r\nFrames: {count}\r\n{frame_time}").map_err(|e| e.to_string())?;
    for _ in 0..repeats {
        for line in &frames {
            file.write_all(line.as_bytes()).map_err(|e| e.to_string())?;
        }
    }
    file.flush().map_err(|e| e.to_string())?;
    eprintln!("{out}: {count} frames");
    Ok(())
}

fn parse(parser: &str, file: &str) -> Result<(), String> {
    let start = Instant::now();
    let cpu_start = cpu_seconds();
    let frames = match parser {
        "ours" => mocap::read_file(file.as_ref()).map_err(|e| e.to_string())?.frame_count(),
        "bvh_anim" => {
            let reader = BufReader::new(std::fs::File::open(file).map_err(|e| e.to_string())?);
            bvh_anim::from_reader(reader).map_err(|e| e.to_string())?.frames().len()
        }
        "bvh_anim-bytes" => {
            let bytes = std::fs::read(file).map_err(|e| e.to_string())?;
            bvh_anim::from_bytes(&bytes).map_err(|e| e.to_string())?.frames().len()
        }
        _ => return Err(format!("unknown parser {parser}")),
    };
    let seconds = start.elapsed().as_secs_f64();
    let cpu = cpu_seconds() - cpu_start;
    println!("{parser} {seconds} {cpu} {frames} {}", peak_rss_kib()?);
    Ok(())
}

fn peak_rss_kib() -> Result<u64, String> {
    let status = std::fs::read_to_string("/proc/self/status").map_err(|e| e.to_string())?;
    status
        .lines()
        .find_map(|l| l.strip_prefix("VmHWM:"))
        .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        .ok_or_else(|| "no VmHWM in /proc/self/status".into())
}

/// User + system time of this process so far.
fn cpu_seconds() -> f64 {
    // SAFETY: getrusage only writes the struct it is given.
    let usage = unsafe {
        let mut usage: libc::rusage = std::mem::zeroed();
        libc::getrusage(libc::RUSAGE_SELF, &mut usage);
        usage
    };
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

struct Sample {
    seconds: f64,
    cpu: f64,
    rss_kib: u64,
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn run(file: &str, rounds: &str) -> Result<(), String> {
    let rounds: usize = rounds.parse().map_err(|_| "ROUNDS is a whole number")?;
    let megabytes = std::fs::metadata(file).map_err(|e| e.to_string())?.len() as f64 / 1e6;
    let me = std::env::current_exe().map_err(|e| e.to_string())?;
    let parsers = ["ours", "bvh_anim", "bvh_anim-bytes"];
    let mut samples: Vec<Vec<Sample>> = parsers.iter().map(|_| Vec::new()).collect();
    let mut frames = vec![0usize; parsers.len()];
    for _ in 0..rounds {
        for (i, parser) in parsers.iter().enumerate() {
            let output = Command::new(&me)
                .args(["parse", parser, file])
                .output()
                .map_err(|e| e.to_string())?;
            if !output.status.success() {
                return Err(format!("{parser}: {}", String::from_utf8_lossy(&output.stderr)));
            }
            let line = output.stdout.lines().next().ok_or("no output")?.map_err(|e| e.to_string())?;
            let fields: Vec<&str> = line.split_whitespace().collect();
            let [_, seconds, cpu, count, rss] = fields.as_slice() else {
                return Err(format!("odd output {line:?}"));
            };
            frames[i] = count.parse().map_err(|_| "frames")?;
            samples[i].push(Sample {
                seconds: seconds.parse().map_err(|_| "seconds")?,
                cpu: cpu.parse().map_err(|_| "cpu")?,
                rss_kib: rss.parse().map_err(|_| "rss")?,
            });
        }
    }
    if frames.iter().any(|&f| f != frames[0]) {
        return Err(format!("the parsers disagree on the frame count: {frames:?}"));
    }
    println!("{file}: {megabytes:.1} MB, {} frames, {rounds} rounds each", frames[0]);
    println!("{:<15} {:>14} {:>14} {:>14}", "parser", "MB/s wall", "MB/s CPU", "peak RSS MiB");
    let mut medians = Vec::new();
    for (parser, samples) in parsers.iter().zip(&samples) {
        let wall = median(samples.iter().map(|s| megabytes / s.seconds).collect());
        let cpu = median(samples.iter().map(|s| megabytes / s.cpu.max(1e-9)).collect());
        let rss = median(samples.iter().map(|s| s.rss_kib as f64 / 1024.0).collect());
        println!("{parser:<15} {wall:>14.0} {cpu:>14.0} {rss:>14.1}");
        medians.push((wall, cpu, rss));
    }
    let ours = medians[0];
    for (parser, peer) in parsers.iter().zip(&medians).skip(1) {
        println!(
            "ours / {parser}: throughput {:.1}× wall, {:.1}× CPU; peak RSS {:.2}×",
            ours.0 / peer.0,
            ours.1 / peer.1,
            ours.2 / peer.2
        );
    }
    Ok(())
}
