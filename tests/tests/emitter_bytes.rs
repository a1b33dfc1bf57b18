//! `mannequin emitter run --protocol bytes` end to end over a pseudo-terminal: one byte per
//! refresh, eyes in strict alternation but for the simulated missed refreshes, steady intervals.

mod emitter_support;

use emitter_support::{pty, read_to_exit, spawn_run, summary_value};

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

#[test]
fn one_byte_per_refresh_alternating_with_repeats_at_the_misses() {
    let mut pty = pty();
    let child = spawn_run(&[
        "--port",
        &pty.path,
        "--protocol",
        "bytes",
        "--vsync",
        "simulated:120",
        "--seconds",
        "2",
        "--miss-every",
        "10",
        "--phase-us",
        "200",
    ]);
    let (chunks, output) = read_to_exit(&mut pty.master, child);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );

    let bytes: Vec<u8> = chunks.iter().flat_map(|(_, chunk)| chunk.clone()).collect();
    assert_eq!(
        bytes.len() as u64,
        summary_value(&stdout, "eyes sent"),
        "exactly one byte per refresh"
    );
    assert!(
        (200..=245).contains(&bytes.len()),
        "{} bytes in 2 s at 120 Hz",
        bytes.len()
    );
    assert!(bytes.iter().all(|b| *b == b'L' || *b == b'R'), "{bytes:?}");
    assert_eq!(bytes[0], b'L');

    // Alternation, except that every 10th refresh repeats the eye. The exact refresh of each
    // byte is not on the wire (the framed test checks it exactly), so this checks the pattern.
    let repeats: Vec<usize> = (1..bytes.len())
        .filter(|&i| bytes[i] == bytes[i - 1])
        .collect();
    // A machine that holds the timing thread up past whole refreshes makes it skip them (never
    // send late); each skip can add or hide one repeat, so allow one per refresh not sent.
    let expected = bytes.len() / 10;
    let not_sent = 240usize.saturating_sub(bytes.len());
    assert!(
        repeats.len().abs_diff(expected) <= 2 + not_sent,
        "{} repeats, expected {expected} (refreshes not sent: {not_sent})",
        repeats.len()
    );
    // Ten refreshes apart, but where a held-up machine made the simulated clock skip ahead.
    let tens = repeats
        .windows(2)
        .filter(|pair| pair[1] - pair[0] == 10)
        .count();
    assert!(
        tens * 10 >= (repeats.len() - 1) * 6,
        "repeats at {repeats:?}"
    );

    // Steady intervals: the median gap between single-byte arrivals is one refresh.
    let single: Vec<_> = chunks
        .iter()
        .filter(|(_, chunk)| chunk.len() == 1)
        .collect();
    let gaps: Vec<f64> = single
        .windows(2)
        .map(|pair| (pair[1].0 - pair[0].0).as_secs_f64() * 1e3)
        .collect();
    let median_gap = median(gaps);
    assert!(
        (median_gap - 1000.0 / 120.0).abs() < 1.0,
        "median interval {median_gap} ms"
    );
}

#[test]
fn custom_bytes_and_swapped_eyes() {
    let mut pty = pty();
    let child = spawn_run(&[
        "--port",
        &pty.path,
        "--protocol",
        "bytes",
        "--left-byte",
        "0x31",
        "--right-byte",
        "50",
        "--swap-eyes",
        "--seconds",
        "0.5",
        "--baud",
        "9600",
    ]);
    let (chunks, output) = read_to_exit(&mut pty.master, child);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let bytes: Vec<u8> = chunks.into_iter().flat_map(|(_, chunk)| chunk).collect();
    assert!(bytes.len() > 30, "{} bytes", bytes.len());
    // Swapped: refresh 0 (left on screen) opens the right shutter.
    assert_eq!(&bytes[..4], b"2121");
    assert!(bytes.iter().all(|b| *b == b'1' || *b == b'2'));
}
