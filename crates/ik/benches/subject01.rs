//! Our side of the OpenSim comparison (tools/ik-peers.sh runs both): OpenSim's gait example,
//! `subject01_walk1.trc` over the frames its IK set-up solves (0.4–1.6 s), on the body fitted
//! from `subject01_static.trc` as `mannequin body from-markers` fits it, gait2354, one thread.
//! Times `ik::solve_trial` (the model set up, every frame solved, the report) `ROUNDS` times and
//! prints one JSON object: frames, the median round's thread CPU and wall time per frame, and
//! the marker errors (RMS over all, mean of the per-frame RMS as OpenSim reports it, max).
//!
//!   cargo bench -p ik --bench subject01 -- [MARKERS_DIR] [ROUNDS]
//!
//! MARKERS_DIR defaults to $MANNEQUIN_FIXTURES/markers.

use body::{Body, Profile};
use markers::{MarkerSet, Markers};
use std::path::PathBuf;
use std::time::Instant;

#[path = "support/cpu_clock.rs"]
mod cpu_clock;
use cpu_clock::cpu_seconds;

/// The time range of subject01_Setup_IK.xml.
const FIRST_S: f64 = 0.4;
const LAST_S: f64 = 1.6;

/// The frames whose time lies in the set-up's range.
fn frames_in_range(file: &Markers) -> Markers {
    let keep: Vec<usize> = (0..file.frame_count())
        .filter(|&f| (FIRST_S - 1e-6..=LAST_S + 1e-6).contains(&file.times[f]))
        .collect();
    Markers::new(
        file.names.clone(),
        file.rate,
        keep.iter().map(|&f| file.times[f]).collect(),
        keep.iter().flat_map(|&f| file.frame(f).to_vec()).collect(),
    )
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

fn main() {
    // Cargo passes `--bench` to a bench without a harness.
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let dir = args.first().map(PathBuf::from).unwrap_or_else(|| {
        let fixtures = std::env::var("MANNEQUIN_FIXTURES").expect("MANNEQUIN_FIXTURES or a dir");
        PathBuf::from(fixtures).join("markers")
    });
    let rounds: usize = args.get(1).map_or(30, |r| r.parse().expect("ROUNDS"));

    let set = MarkerSet::named_or_file("gait2354").expect("set");
    let standing = markers::read_file(&dir.join("subject01_static.trc"), None).expect("static");
    let stature = ik::stature_from(&set, &standing).expect("head markers");
    let table = Profile::from_stature(stature, "subject01").expect("profile");
    let profile = ik::fit_size(&table, &set, &standing).expect("segments");
    let body = Body::new(profile.size.clone());
    let fitted = ik::fit_markers(&body, &profile.limits, &set, &standing).expect("fit");
    let walk = markers::read_file(&dir.join("subject01_walk1.trc"), None).expect("walk");
    let walk = frames_in_range(&walk);

    let (mut cpu, mut wall) = (Vec::new(), Vec::new());
    let mut solution = None;
    for _ in 0..rounds {
        let (start, start_cpu) = (Instant::now(), cpu_seconds(libc::CLOCK_THREAD_CPUTIME_ID));
        let solved = ik::solve_trial(&body, &profile.limits, &fitted, &walk, |_| {});
        cpu.push(cpu_seconds(libc::CLOCK_THREAD_CPUTIME_ID) - start_cpu);
        wall.push(start.elapsed().as_secs_f64());
        solution = Some(solved.expect("solve"));
    }
    let solution = solution.expect("at least one round");
    let frames = walk.frame_count();
    let report = &solution.report;
    let per_frame_ms = |seconds: Vec<f64>| 1000.0 * median(seconds) / frames as f64;
    let iterations: u32 = report.frames.iter().map(|f| f.iterations).sum();
    let line = serde_json::json!({
        "tool": "mannequin ik::solve_trial",
        "frames": frames,
        "rounds": rounds,
        "cpu_ms_per_frame": per_frame_ms(cpu),
        "ms_per_frame": per_frame_ms(wall),
        "iterations_per_frame": f64::from(iterations) / frames as f64,
        "rms_m": report.summary.rms_m,
        "rms_m_mean": report.frames.iter().map(|f| f.rms_m).sum::<f64>() / frames as f64,
        "max_m": report.summary.max_m,
        "frames_failed": report.summary.frames_failed,
    });
    println!("{line}");
}
