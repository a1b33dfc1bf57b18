//! Shared by the `render_*` tests: running `mannequin render`, reading PNGs, finding the body
//! in an image, and comparing against reference images with a tolerance.

#![allow(dead_code)] // each test file uses its own subset
// Test support: a failed unwrap is the test failing.
#![allow(clippy::unwrap_used)]

use std::path::{Path, PathBuf};

use e2e::{mannequin_bin, stderr_of, workspace_root};

/// Set to `1` to write the current renders as the new reference images.
pub const UPDATE_ENV: &str = "MANNEQUIN_UPDATE_REFERENCES";

pub struct Image {
    pub width: u32,
    pub height: u32,
    /// RGBA, 8 bits a channel.
    pub pixels: Vec<u8>,
}

impl Image {
    pub fn pixel(&self, x: u32, y: u32) -> [u8; 4] {
        let i = ((y * self.width + x) * 4) as usize;
        [
            self.pixels[i],
            self.pixels[i + 1],
            self.pixels[i + 2],
            self.pixels[i + 3],
        ]
    }
}

pub fn read_png(path: &Path) -> Image {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().unwrap();
    let mut pixels = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut pixels).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba, "{}", path.display());
    pixels.truncate(info.buffer_size());
    Image {
        width: info.width,
        height: info.height,
        pixels,
    }
}

pub fn write_png(path: &Path, image: &Image) {
    let file = std::fs::File::create(path).unwrap();
    let mut encoder = png::Encoder::new(std::io::BufWriter::new(file), image.width, image.height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(&image.pixels).unwrap();
}

/// Runs `mannequin render ARGS… --out OUT` and asserts success.
pub fn render(args: &[&str], out: &Path) {
    let mut all = vec!["render", "--limits", "off"];
    all.extend_from_slice(args);
    let out = out.to_string_lossy().into_owned();
    all.extend_from_slice(&["--out", &out]);
    // Always under the validation layer, whose errors fail the run.
    let output = std::process::Command::new(mannequin_bin())
        .args(&all)
        .env("MANNEQUIN_VALIDATION", "1")
        .output()
        .unwrap();
    let stderr = stderr_of(&output);
    assert!(
        output.status.success(),
        "mannequin {all:?} failed: {stderr}"
    );
    assert!(
        !stderr.contains("ERROR"),
        "validation or other errors: {stderr}"
    );
}

/// The body's pixels: every part is clearly coloured, the floor and background are grey.
pub fn is_body(pixel: [u8; 4]) -> bool {
    let max = pixel[0].max(pixel[1]).max(pixel[2]);
    let min = pixel[0].min(pixel[1]).min(pixel[2]);
    max - min > 40
}

/// Mean x (pixel centres) and count of the body's pixels.
pub fn body_centroid_x(image: &Image) -> (f64, usize) {
    let (mut sum, mut count) = (0.0, 0usize);
    for y in 0..image.height {
        for x in 0..image.width {
            if is_body(image.pixel(x, y)) {
                sum += f64::from(x) + 0.5;
                count += 1;
            }
        }
    }
    assert!(count > 100, "the body is in the image ({count} pixels)");
    (sum / count as f64, count)
}

/// Where failing comparisons leave the actual and difference images.
pub fn output_dir() -> PathBuf {
    let dir = workspace_root().join("tests/output");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A channel difference above this marks a pixel as different (lavapipe differs in the last
/// bits, and a triangle edge may move by a pixel between driver versions).
const PIXEL_TOLERANCE: u8 = 24;
/// At most this fraction of pixels may differ.
const DIFFERENT_FRACTION: f64 = 0.005;

/// Compares `actual` with `tests/reference/NAME`. On failure, writes the actual image and a
/// difference image (differing pixels red on a dimmed copy) under tests/output/.
pub fn compare_with_reference(actual_path: &Path, name: &str) {
    let reference_path = workspace_root().join("tests/reference").join(name);
    if std::env::var(UPDATE_ENV).is_ok_and(|v| v == "1") {
        std::fs::copy(actual_path, &reference_path).unwrap();
        eprintln!("updated {}", reference_path.display());
        return;
    }
    assert!(
        reference_path.exists(),
        "no reference {}; run with {UPDATE_ENV}=1 to create it",
        reference_path.display()
    );
    let actual = read_png(actual_path);
    let expected = read_png(&reference_path);
    assert_eq!(
        (actual.width, actual.height),
        (expected.width, expected.height),
        "{name}: size"
    );
    let mut diff = Image {
        width: actual.width,
        height: actual.height,
        pixels: Vec::with_capacity(actual.pixels.len()),
    };
    let mut different = 0usize;
    for (a, e) in actual
        .pixels
        .chunks_exact(4)
        .zip(expected.pixels.chunks_exact(4))
    {
        let worst = (0..3).map(|i| a[i].abs_diff(e[i])).max().unwrap_or(0);
        if worst > PIXEL_TOLERANCE {
            different += 1;
            diff.pixels.extend_from_slice(&[255, 0, 0, 255]);
        } else {
            diff.pixels
                .extend_from_slice(&[e[0] / 3, e[1] / 3, e[2] / 3, 255]);
        }
    }
    let total = (actual.width * actual.height) as usize;
    let fraction = different as f64 / total as f64;
    if fraction > DIFFERENT_FRACTION {
        let dir = output_dir();
        let actual_out = dir.join(format!("actual-{name}"));
        let diff_out = dir.join(format!("diff-{name}"));
        std::fs::copy(actual_path, &actual_out).unwrap();
        write_png(&diff_out, &diff);
        panic!(
            "{name}: {different} of {total} pixels differ ({:.2}% > {:.2}%); see {} and {}",
            fraction * 100.0,
            DIFFERENT_FRACTION * 100.0,
            actual_out.display(),
            diff_out.display()
        );
    }
}
