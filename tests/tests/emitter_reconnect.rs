//! The port path is a symbolic link; mid-run the pty behind it goes away (an adapter unplugged)
//! and the link is pointed at a new pty (plugged back in under its by-id link). Frames must
//! resume with the right eye within a second, and the process must never stop.

mod emitter_support;

use std::time::{Duration, Instant};

use emitter_receiver::{Decoder, Frame, Refresh};
use emitter_support::{expected_right, pty, read_to_exit, read_until, spawn_run, summary_value};

fn refreshes(chunks: &[(Instant, Vec<u8>)]) -> Vec<(Instant, Refresh)> {
    let mut decoder = Decoder::new();
    chunks
        .iter()
        .flat_map(|(at, chunk)| {
            decoder
                .push(chunk)
                .into_iter()
                .filter_map(|frame| match frame {
                    Frame::Refresh(refresh) => Some((*at, refresh)),
                    Frame::Timing(_) | Frame::Hold => None,
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn an_unplugged_port_comes_back_by_path_with_the_right_eye() {
    let dir = tempfile::tempdir().unwrap();
    let link = dir.path().join("usb-emitter-if00");
    let mut first = pty();
    std::os::unix::fs::symlink(&first.path, &link).unwrap();
    let child = spawn_run(&[
        "--port",
        link.to_str().unwrap(),
        "--protocol",
        "framed",
        "--seconds",
        "4",
    ]);
    let started = Instant::now();
    let before = read_until(&mut first.master, || {
        started.elapsed() > Duration::from_millis(1200)
    });
    let before = refreshes(&before);
    assert!(
        before.len() > 50,
        "{} refreshes before the unplug",
        before.len()
    );

    // Unplug: the pty disappears; then the link points at a new one.
    drop(first);
    std::thread::sleep(Duration::from_millis(300));
    let mut second = pty();
    let new_link = dir.path().join("new-link");
    std::os::unix::fs::symlink(&second.path, &new_link).unwrap();
    std::fs::rename(&new_link, &link).unwrap();
    let repointed = Instant::now();

    let (after_chunks, output) = read_to_exit(&mut second.master, child);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "the process stopped: {stderr}");
    assert_eq!(summary_value(&stdout, "disconnects"), 1);
    assert_eq!(summary_value(&stdout, "reconnects"), 1);
    assert_eq!(stderr.matches("lost").count(), 1, "logged once: {stderr}");

    let mut decoder = Decoder::new();
    let first_frame = after_chunks
        .iter()
        .flat_map(|(_, c)| decoder.push(c))
        .next();
    assert!(
        matches!(first_frame, Some(Frame::Timing(_))),
        "timing first: {first_frame:?}"
    );
    let after = refreshes(&after_chunks);
    let (resumed_at, resumed) = after.first().expect("frames after the reconnect");
    assert!(
        *resumed_at - repointed < Duration::from_secs(1),
        "resumed after {:?}",
        *resumed_at - repointed
    );
    for (_, refresh) in &after {
        assert_eq!(
            refresh.right,
            expected_right(u64::from(refresh.refresh), None)
        );
    }
    // The clock ran on: refreshes passed while the port was away.
    let last_before = before.last().unwrap().1.refresh;
    assert!(
        resumed.refresh > last_before + 30,
        "{last_before} then {}",
        resumed.refresh
    );
}
