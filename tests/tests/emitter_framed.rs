//! `mannequin emitter run --protocol framed` end to end over a pseudo-terminal, decoded by the
//! reference receiver: timing first, then one frame per refresh with the eye on screen.

mod emitter_support;

use emitter_receiver::{Decoder, Frame, Refresh, Timing};
use emitter_support::{expected_right, pty, read_to_exit, spawn_run, summary_value};

#[test]
fn framed_stream_carries_timing_and_the_eye_of_every_refresh() {
    let mut pty = pty();
    let child = spawn_run(&[
        "--port",
        &pty.path,
        "--protocol",
        "framed",
        "--vsync",
        "simulated:120",
        "--seconds",
        "1.5",
        "--miss-every",
        "6",
        "--phase-us",
        "500",
        "--dark-gap-us",
        "300",
        "--open-us",
        "6000",
        "--swap-eyes",
    ]);
    let (chunks, output) = read_to_exit(&mut pty.master, child);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );

    let mut decoder = Decoder::new();
    let frames: Vec<Frame> = chunks
        .iter()
        .flat_map(|(_, chunk)| decoder.push(chunk))
        .collect();
    assert_eq!(decoder.crc_errors, 0);
    assert_eq!(decoder.skipped_bytes, 0);
    let Some(Frame::Timing(first)) = frames.first() else {
        panic!(
            "the stream must start with the timing: {:?}",
            frames.first()
        );
    };
    assert_eq!(
        (
            first.phase_us,
            first.open_us,
            first.dark_gap_us,
            first.swap_eyes
        ),
        (500, 6000, 300, true)
    );
    let timings: Vec<&Timing> = frames
        .iter()
        .filter_map(|f| {
            if let Frame::Timing(t) = f {
                Some(t)
            } else {
                None
            }
        })
        .collect();
    assert!(timings.len() >= 3, "timing repeated every 64 refreshes");
    assert!(
        timings
            .iter()
            .any(|t| t.period_ns.abs_diff(8_333_333) < 2000),
        "the period estimate: {timings:?}"
    );

    let refreshes: Vec<&Refresh> = frames
        .iter()
        .filter_map(|f| {
            if let Frame::Refresh(r) = f {
                Some(r)
            } else {
                None
            }
        })
        .collect();
    assert_eq!(refreshes.len() as u64, summary_value(&stdout, "eyes sent"));
    assert!(refreshes.len() > 150, "{} refreshes", refreshes.len());
    for pair in refreshes.windows(2) {
        assert!(pair[1].refresh > pair[0].refresh, "refresh numbers go up");
    }
    // The eye on screen (unswapped: the receiver applies the swap), repeats at the misses.
    for refresh in &refreshes {
        let number = u64::from(refresh.refresh);
        assert_eq!(
            refresh.right,
            expected_right(number, Some(6)),
            "refresh {number}"
        );
    }
    let repeats = refreshes
        .windows(2)
        .filter(|p| p[0].right == p[1].right)
        .count();
    assert!(
        repeats >= refreshes.len() / 6 - 2,
        "{repeats} repeated eyes"
    );
    assert!(refreshes.iter().filter(|r| r.locked).count() > refreshes.len() / 2);
    let prompt = refreshes
        .iter()
        .filter(|r| r.since_vblank_us < 1000)
        .count();
    assert!(prompt * 2 > refreshes.len(), "frames written at the vblank");
}
