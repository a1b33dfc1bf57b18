//! Throughput over many trials: `TRIALS` noisy seed walks (160 frames each, a different jitter
//! per trial) on a 1.75 m person, solved one after another on one thread, then one trial per
//! thread with rayon (as many threads as cores). Prints per set: trials/s and frames/s of each,
//! their ratio, and the CPU time per frame (thread CPU single-threaded, process CPU parallel).
//!
//!   cargo bench -p ik --bench throughput -- [TRIALS]

use body::{Body, Profile};
use markers::{MarkerSet, Markers};
use rayon::prelude::*;
use std::time::Instant;

#[path = "support/noisy_walk.rs"]
mod noisy_walk;
use noisy_walk::noisy_walk;
#[path = "support/cpu_clock.rs"]
mod cpu_clock;
use cpu_clock::cpu_seconds;

/// Wall and CPU seconds of `work` on `clock`.
fn timed(clock: libc::clockid_t, work: impl FnOnce()) -> (f64, f64) {
    let (start, start_cpu) = (Instant::now(), cpu_seconds(clock));
    work();
    (
        start.elapsed().as_secs_f64(),
        cpu_seconds(clock) - start_cpu,
    )
}

fn main() {
    let args: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| a != "--bench")
        .collect();
    let trials: u64 = args.first().map_or(64, |t| t.parse().expect("TRIALS"));
    let profile = Profile::from_stature(1.75, "bench").expect("profile");
    let body = Body::new(profile.size.clone());
    let threads = rayon::current_num_threads();
    println!("{trials} trials of 160 frames; rayon on {threads} threads");
    println!("| set | run | wall | trials/s | frames/s | CPU per frame | vs one thread |");
    println!("|---|---|---|---|---|---|---|");
    for name in ["seed21", "gait2354"] {
        let set = MarkerSet::named_or_file(name).expect("set");
        let files: Vec<Markers> = (0..trials).map(|t| noisy_walk(&body, &set, t)).collect();
        let frames: usize = files.iter().map(Markers::frame_count).sum();
        let solve = |file: &Markers| {
            let solution = ik::solve_trial(&body, &profile.limits, &set, file, |_| {});
            assert_eq!(solution.expect("solve").report.summary.frames_failed, 0);
        };
        let one = timed(libc::CLOCK_THREAD_CPUTIME_ID, || {
            files.iter().for_each(solve)
        });
        let many = timed(libc::CLOCK_PROCESS_CPUTIME_ID, || {
            files.par_iter().for_each(solve)
        });
        for (run, (wall, cpu)) in [
            ("1 thread", one),
            (format!("rayon, {threads}").as_str(), many),
        ] {
            println!(
                "| {name} | {run} | {wall:.2} s | {:.0} | {:.0} | {:.3} ms | {:.2}× |",
                trials as f64 / wall,
                frames as f64 / wall,
                1000.0 * cpu / frames as f64,
                one.0 / wall,
            );
        }
    }
}
