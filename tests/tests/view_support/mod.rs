//! Shared by the viewer tests: a display to open windows on, the viewer run as a child
//! process (winit allows one event loop per process), and PNG comparisons.

// Each test file compiles this module on its own and uses only part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use e2e::{mannequin_bin, stderr_of};

/// A display for the viewer's window: the test run's own (CI runs under `xvfb-run`), or an
/// Xvfb started here for the rest of the test process when `DISPLAY` is unset.
pub fn display() -> &'static str {
    static DISPLAY: OnceLock<String> = OnceLock::new();
    DISPLAY.get_or_init(|| match std::env::var("DISPLAY") {
        Ok(display) if !display.is_empty() => display,
        _ => start_xvfb(),
    })
}

/// Starts Xvfb under a small shell that stops it when this test process ends.
fn start_xvfb() -> String {
    static SERVER: OnceLock<std::sync::Mutex<Child>> = OnceLock::new();
    // A display number unlikely to be taken, tried until one starts.
    for offset in 0..20 {
        let number = 200 + (std::process::id() % 500) + offset * 7;
        let socket = PathBuf::from(format!("/tmp/.X11-unix/X{number}"));
        if socket.exists() {
            continue;
        }
        let watchdog = format!(
            "Xvfb :{number} -screen 0 1920x1080x24 -nolisten tcp -noreset & x=$!; \
             while kill -0 {} 2>/dev/null && kill -0 $x 2>/dev/null; do sleep 0.5; done; kill $x",
            std::process::id()
        );
        let child = Command::new("sh")
            .args(["-c", &watchdog])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .expect("sh runs");
        let server = SERVER.get_or_init(|| std::sync::Mutex::new(child));
        let started = Instant::now();
        while started.elapsed() < Duration::from_secs(10) {
            if socket.exists() {
                return format!(":{number}");
            }
            let exited = server
                .lock()
                .map(|mut c| matches!(c.try_wait(), Ok(Some(_))));
            if exited.unwrap_or(true) {
                break;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        panic!("Xvfb (Debian package xvfb) did not start on :{number}");
    }
    panic!("no free X display number for Xvfb");
}

/// Starts `mannequin view ARGS…` in `dir` on the test display, validation on, with the people
/// library in `dir/people` (never the user's own).
pub fn spawn_view(args: &[&str], dir: &Path) -> Child {
    Command::new(mannequin_bin())
        .arg("view")
        .args(args)
        .current_dir(dir)
        .env("MANNEQUIN_LIBRARY", dir.join("people"))
        .env("DISPLAY", display())
        .env("MANNEQUIN_VALIDATION", "1")
        .env(
            "VK_DRIVER_FILES",
            std::env::var("VK_DRIVER_FILES")
                .unwrap_or_else(|_| "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json".into()),
        )
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("mannequin runs")
}

/// Runs `mannequin view ARGS…` on the test display with validation on, and a time limit.
pub fn view(args: &[&str], dir: &Path) -> Output {
    let mut child = spawn_view(args, dir);
    let started = Instant::now();
    loop {
        match child.try_wait().expect("waiting for the viewer") {
            Some(_) => break,
            None if started.elapsed() > Duration::from_secs(240) => {
                let _ = child.kill();
                let output = child.wait_with_output().expect("killed viewer");
                panic!("the viewer hung; stderr: {}", stderr_of(&output));
            }
            None => std::thread::sleep(Duration::from_millis(50)),
        }
    }
    child.wait_with_output().expect("the viewer's output")
}

/// Runs the viewer and asserts a clean exit; returns the stats file's JSON.
pub fn view_ok(args: &[&str], dir: &Path) -> (serde_json::Value, String) {
    let stats = dir.join("stats.json");
    let stats_arg = stats.to_string_lossy().into_owned();
    let output = view(&[args, &["--stats", &stats_arg]].concat(), dir);
    let stderr = stderr_of(&output);
    assert!(output.status.success(), "the viewer failed: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let text = std::fs::read_to_string(&stats).expect("the stats file");
    (serde_json::from_str(&text).expect("stats are JSON"), stderr)
}

/// Asserts the script had exactly one line refused, `refused` (for the message), and that the
/// viewer said `message` about it.
pub fn assert_only_refused(stats: &serde_json::Value, stderr: &str, refused: &str, message: &str) {
    let errors = stats["script_errors"].as_array().expect("script errors");
    assert_eq!(errors.len(), 1, "only `{refused}` is refused: {stats}");
    assert!(stderr.contains(message), "{stderr}");
}

/// An RGBA8 image.
pub struct Image {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<u8>,
}

pub fn read_png(path: &Path) -> Image {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("a PNG");
    let mut pixels = vec![0; reader.output_buffer_size().expect("a size")];
    let info = reader.next_frame(&mut pixels).expect("PNG pixels");
    assert_eq!(info.color_type, png::ColorType::Rgba, "{}", path.display());
    pixels.truncate(info.buffer_size());
    Image {
        width: info.width,
        height: info.height,
        pixels,
    }
}

/// The fraction of pixels whose colour differs by more than a few levels (lavapipe's last-bit
/// noise aside), over the image below the menu bar.
pub fn difference(a: &Image, b: &Image) -> f64 {
    assert_eq!((a.width, a.height), (b.width, b.height), "sizes differ");
    let row = a.width as usize * 4;
    let skip = MENU_BAR_ROWS * row;
    let changed = a.pixels[skip..]
        .chunks_exact(4)
        .zip(b.pixels[skip..].chunks_exact(4))
        .filter(|(p, q)| p.iter().zip(q.iter()).any(|(x, y)| x.abs_diff(*y) > 6))
        .count();
    changed as f64 / ((a.pixels.len() - skip) / 4) as f64
}

/// The menu bar's height in pixels (it is the same in every screenshot).
const MENU_BAR_ROWS: usize = 24;

/// Rows spanned by the body: pixels of clearly saturated colour (the floor, the background and
/// the menus are grey).
pub fn body_rows(image: &Image) -> (u32, u32) {
    let mut top = u32::MAX;
    let mut bottom = 0;
    for (index, pixel) in image.pixels.chunks_exact(4).enumerate() {
        let max = pixel[..3].iter().max().copied().unwrap_or(0);
        let min = pixel[..3].iter().min().copied().unwrap_or(0);
        if max - min > 60 {
            let y = index as u32 / image.width;
            top = top.min(y);
            bottom = bottom.max(y);
        }
    }
    assert!(top <= bottom, "no body in the image");
    (top, bottom)
}
