//! Shared by the emitter end-to-end tests: a pseudo-terminal for `mannequin emitter run` to
//! drive, and a reader that timestamps what arrives on the other end.

// Each test file compiles this module on its own and uses only part of it.
#![allow(dead_code)]

use std::io::Read;
use std::os::fd::AsRawFd;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use serialport::{SerialPort, TTYPort};

pub struct Pty {
    pub master: TTYPort,
    /// Held so the pty stays usable until the driver has it open.
    pub slave: TTYPort,
    pub path: String,
}

pub fn pty() -> Pty {
    let (mut master, slave) = TTYPort::pair().expect("a pseudo-terminal pair");
    // `pair` opens both ends without close-on-exec: a child would inherit the master and keep
    // the pty alive after the test closes it, so "unplugging" would never reach the driver.
    for fd in [master.as_raw_fd(), slave.as_raw_fd()] {
        // SAFETY: F_SETFD on a descriptor this function owns.
        let result = unsafe { libc::fcntl(fd, libc::F_SETFD, libc::FD_CLOEXEC) };
        assert_eq!(result, 0, "fcntl(FD_CLOEXEC) failed");
    }
    master
        .set_timeout(Duration::from_millis(20))
        .expect("the master takes a timeout");
    let path = slave.name().expect("the pty has a name");
    Pty {
        master,
        slave,
        path,
    }
}

/// Starts `mannequin emitter run ARGS…`.
pub fn spawn_run(args: &[&str]) -> Child {
    Command::new(e2e::mannequin_bin())
        .args(["emitter", "run"])
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("mannequin starts")
}

/// Reads `master` until `done` says stop, each chunk with its arrival time.
pub fn read_until(master: &mut TTYPort, mut done: impl FnMut() -> bool) -> Vec<(Instant, Vec<u8>)> {
    let mut chunks = Vec::new();
    let mut buffer = [0u8; 512];
    while !done() {
        if let Ok(count) = master.read(&mut buffer) {
            if count > 0 {
                chunks.push((Instant::now(), buffer[..count].to_vec()));
            }
        }
    }
    chunks
}

/// Reads until the child has exited (plus a little, for bytes in flight), then collects it.
pub fn read_to_exit(master: &mut TTYPort, mut child: Child) -> (Vec<(Instant, Vec<u8>)>, Output) {
    let mut exited_at: Option<Instant> = None;
    let chunks = read_until(master, || {
        if exited_at.is_none() && child.try_wait().ok().flatten().is_some() {
            exited_at = Some(Instant::now());
        }
        exited_at.is_some_and(|at| at.elapsed() > Duration::from_millis(200))
    });
    let output = child.wait_with_output().expect("mannequin ran");
    (chunks, output)
}

/// The number after `label: ` in the run's summary.
pub fn summary_value(stdout: &str, label: &str) -> u64 {
    stdout
        .lines()
        .find_map(|line| line.strip_prefix(&format!("{label}: ")))
        .and_then(|value| value.trim().parse().ok())
        .unwrap_or_else(|| panic!("no `{label}` in the summary: {stdout}"))
}

/// The eye of refresh `refresh` (true = right) from the simulated presenter that misses every
/// `miss_every`-th refresh: it alternates with each image actually presented.
pub fn expected_right(refresh: u64, miss_every: Option<u64>) -> bool {
    let presents = refresh - miss_every.map_or(0, |n| refresh / n);
    presents % 2 == 1
}
