//! `emitter-receiver --input` decodes what the driver's encoder writes, garbage and all.

use std::process::Command;

use emitter::frame::{encode_config, encode_eye, FrameConfig, FrameEye};
use emitter::Eye;

#[test]
fn decodes_a_capture_and_applies_swap_eyes() {
    let mut stream = encode_config(&FrameConfig {
        period_ns: 8_333_333,
        phase_us: 500,
        open_us: 0,
        dark_gap_us: 250,
        swap_eyes: true,
    });
    stream.extend([0x00, 0xFF]);
    for (refresh, eye) in [(0, Eye::Left), (1, Eye::Right), (2, Eye::Right)] {
        stream.extend(encode_eye(&FrameEye {
            eye,
            refresh,
            since_vblank_us: 12,
            locked: refresh > 0,
        }));
    }
    let dir = std::env::temp_dir().join(format!("emitter-receiver-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let capture = dir.join("capture.bin");
    std::fs::write(&capture, &stream).expect("capture written");

    let output = Command::new(env!("CARGO_BIN_EXE_emitter-receiver"))
        .arg("--input")
        .arg(&capture)
        .output()
        .expect("the receiver runs");
    std::fs::remove_dir_all(&dir).expect("temp dir removed");
    assert!(output.status.success());
    let stdout = String::from_utf8_lossy(&output.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines,
        [
            "timing period_ns=8333333 phase_us=500 open_us=0 dark_gap_us=250 swap_eyes=true",
            "refresh 0 eye=left shutter=right since_vblank_us=12 locked=false",
            "refresh 1 eye=right shutter=left since_vblank_us=12 locked=true",
            "refresh 2 eye=right shutter=left since_vblank_us=12 locked=true",
        ]
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("frames 4, crc errors 0, skipped bytes 2"),
        "{stderr}"
    );
}

#[test]
fn a_missing_input_is_a_clear_error() {
    let output = Command::new(env!("CARGO_BIN_EXE_emitter-receiver"))
        .args(["--input", "/nonexistent/capture.bin"])
        .output()
        .expect("the receiver runs");
    assert_eq!(output.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&output.stderr).contains("/nonexistent/capture.bin"));
}
