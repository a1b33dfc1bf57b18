//! `mannequin view --emitter PTY`: the viewer's refresh reports drive the emitter driver, whose
//! bytes arrive on the other end of a pseudo-terminal.

#[path = "emitter_support/mod.rs"]
mod emitter_support;
mod view_support;

use std::time::{Duration, Instant};

use emitter_support::{pty, read_until};
use view_support::display;

#[test]
fn the_viewer_drives_the_emitter_with_the_eye_on_screen() {
    let mut pty = pty();
    let dir = tempfile::tempdir().unwrap();
    let stats = dir.path().join("stats.json");
    let mut child = std::process::Command::new(e2e::mannequin_bin())
        .args([
            "view",
            "--emitter",
            &pty.path,
            "--emitter-protocol",
            "bytes",
            "--exit-after-frames",
            "150",
            "--width",
            "320",
            "--height",
            "240",
            "--stats",
            &stats.to_string_lossy(),
        ])
        .env("DISPLAY", display())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("mannequin starts");
    let started = Instant::now();
    let mut exited_at: Option<Instant> = None;
    let chunks = read_until(&mut pty.master, || {
        if exited_at.is_none() && child.try_wait().ok().flatten().is_some() {
            exited_at = Some(Instant::now());
        }
        assert!(
            started.elapsed() < Duration::from_secs(120),
            "the viewer hung"
        );
        exited_at.is_some_and(|at| at.elapsed() > Duration::from_millis(200))
    });
    let output = child.wait_with_output().expect("mannequin ran");
    let stderr = e2e::stderr_of(&output);
    assert!(output.status.success(), "{stderr}");
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&stats).unwrap()).unwrap();
    // With an emitter, frame-sequential is the default.
    assert_eq!(stats["stereo_mode"], "frame-sequential", "{stats}");
    assert!(stderr.contains("emitter"), "{stderr}");

    let bytes: Vec<u8> = chunks.iter().flat_map(|(_, c)| c.clone()).collect();
    assert!(bytes.iter().all(|b| *b == b'L' || *b == b'R'), "{bytes:?}");
    // The driver keeps its own clock fitted to the reports, and lavapipe under Xvfb presents
    // irregularly, so an occasional refresh is sent late or twice; the eyes it sends are the
    // viewer's strict alternation nearly everywhere.
    assert!(
        bytes.len() >= 75,
        "only {} of 150 eyes arrived",
        bytes.len()
    );
    let alternating = bytes.windows(2).filter(|w| w[0] != w[1]).count();
    assert!(
        alternating * 10 >= (bytes.len() - 1) * 8,
        "{alternating} alternations in {}: {}",
        bytes.len(),
        String::from_utf8_lossy(&bytes)
    );
}
