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

/// One line of `--refresh-log`.
struct Logged {
    refresh: u64,
    right: bool,
    frame_sequential: bool,
}

fn refresh_log(path: &std::path::Path) -> Vec<Logged> {
    std::fs::read_to_string(path)
        .expect("the refresh log")
        .lines()
        .map(|line| {
            let value: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
            Logged {
                refresh: value["refresh"].as_u64().expect("refresh"),
                right: value["eye"] == "R",
                frame_sequential: value["frame_sequential"].as_bool().expect("the kind"),
            }
        })
        .collect()
}

#[test]
fn the_glasses_hold_open_outside_frame_sequential_and_resume_on_the_right_eye() {
    use emitter_receiver::{Decoder, Frame};

    let mut pty = pty();
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("modes.txt");
    // Frame-sequential → anaglyph → frame-sequential → sbs → mono → frame-sequential.
    std::fs::write(
        &script,
        "wait 40\nstereo mode anaglyph\nwait 40\nstereo mode frame-sequential\nwait 40\n\
         stereo mode sbs\nwait 30\nstereo mode mono\nwait 30\nstereo mode frame-sequential\n\
         wait 40\nquit\n",
    )
    .unwrap();
    let log = dir.path().join("refreshes.jsonl");
    let mut child = view_support::spawn_view(
        &[
            "--emitter",
            &pty.path,
            "--emitter-protocol",
            "framed",
            "--width",
            "320",
            "--height",
            "240",
            "--script",
            &script.to_string_lossy(),
            "--refresh-log",
            &log.to_string_lossy(),
        ],
        dir.path(),
    );
    let started = Instant::now();
    let mut exited_at: Option<Instant> = None;
    let chunks = read_until(&mut pty.master, || {
        if exited_at.is_none() && child.try_wait().ok().flatten().is_some() {
            exited_at = Some(Instant::now());
        }
        assert!(
            started.elapsed() < Duration::from_secs(180),
            "the viewer hung"
        );
        exited_at.is_some_and(|at| at.elapsed() > Duration::from_millis(200))
    });
    let output = child.wait_with_output().expect("mannequin ran");
    let stderr = e2e::stderr_of(&output);
    assert!(output.status.success(), "{stderr}");

    let mut decoder = Decoder::new();
    let frames: Vec<Frame> = chunks.iter().flat_map(|(_, c)| decoder.push(c)).collect();
    assert_eq!((decoder.crc_errors, decoder.skipped_bytes), (0, 0));
    let logged = refresh_log(&log);
    let by_refresh = |refresh: u32| logged.iter().find(|l| l.refresh as u32 == refresh);

    // The stream: runs of refreshes, each after a timing frame, separated by holds.
    let mut runs: Vec<Vec<(u32, bool)>> = Vec::new();
    let mut held = true;
    for frame in &frames {
        match frame {
            Frame::Hold => held = true,
            Frame::Timing(_) => {}
            Frame::Refresh(refresh) => {
                if held {
                    runs.push(Vec::new());
                    held = false;
                }
                runs.last_mut()
                    .unwrap()
                    .push((refresh.refresh, refresh.right));
            }
        }
    }
    let holds = frames.iter().filter(|f| matches!(f, Frame::Hold)).count();
    assert!(holds >= 2, "{holds} hold frames");
    assert_eq!(
        runs.len(),
        3,
        "three frame-sequential stretches: {frames:?}"
    );

    // The log's own frame-sequential stretches: the emitter's start exactly where they do.
    let mut stretches: Vec<u64> = Vec::new();
    for (index, line) in logged.iter().enumerate() {
        let starts = index == 0 || !logged[index - 1].frame_sequential;
        if line.frame_sequential && starts {
            stretches.push(line.refresh);
        }
    }
    assert_eq!(
        stretches.len(),
        3,
        "the script's three frame-sequential stretches"
    );
    for (run, &first) in runs.iter().zip(&stretches) {
        assert_eq!(
            u64::from(run[0].0),
            first,
            "a stretch resumes on its first refresh"
        );
    }
    let mut sent = 0;
    for &(refresh, right) in runs.iter().flatten() {
        let line = by_refresh(refresh).expect("the emitter's refresh is in the log");
        assert!(line.frame_sequential, "refresh {refresh} showed both eyes");
        assert_eq!(line.right, right, "refresh {refresh}: the eye on screen");
        sent += 1;
    }
    let frame_sequential = logged.iter().filter(|l| l.frame_sequential).count();
    assert!(
        sent * 10 >= frame_sequential * 9,
        "{sent} of {frame_sequential} frame-sequential refreshes reached the emitter"
    );
}
