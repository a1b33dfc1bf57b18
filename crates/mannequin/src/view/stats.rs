//! `--stats FILE`: what the viewer did, written as JSON at exit.

use std::path::Path;
use std::time::Duration;

use anyhow::Context as _;
use render::present::EyeStats;
use serde::Serialize;

/// A script line that could not be run.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct ScriptError {
    pub line: usize,
    pub message: String,
}

/// Where one present's CPU time went.
#[derive(Clone, Copy, Debug, Default)]
pub struct FramePhases {
    /// Script lines and queued commands, animation step, pose, scene.
    pub scene: Duration,
    /// egui: the menus' layout and tessellation.
    pub menus: Duration,
    /// Texture uploads, recording the eyes, composition and menus, submit.
    pub recording: Duration,
}

impl FramePhases {
    fn total(&self) -> Duration {
        self.scene + self.menus + self.recording
    }
}

/// CPU time of the render loop per present: the whole frame less the time blocked on the
/// GPU and the display (fence, feedback, present call).
#[derive(Clone, Debug, Default)]
pub struct CpuTimes {
    samples: Vec<Duration>,
    sums: FramePhases,
    longest_scene: Duration,
}

impl CpuTimes {
    pub fn record(&mut self, phases: FramePhases) {
        self.samples.push(phases.total());
        self.sums.scene += phases.scene;
        self.longest_scene = self.longest_scene.max(phases.scene);
        self.sums.menus += phases.menus;
        self.sums.recording += phases.recording;
    }

    fn summary(&self) -> CpuSummary {
        let mut sorted: Vec<f64> = self.samples.iter().map(|d| d.as_secs_f64() * 1e6).collect();
        sorted.sort_by(f64::total_cmp);
        let percentile = |p: f64| -> f64 {
            if sorted.is_empty() {
                return 0.0;
            }
            let index = ((sorted.len() - 1) as f64 * p).round() as usize;
            sorted[index]
        };
        let mean = if sorted.is_empty() {
            0.0
        } else {
            sorted.iter().sum::<f64>() / sorted.len() as f64
        };
        let mean_of = |sum: Duration| {
            if sorted.is_empty() {
                0.0
            } else {
                sum.as_secs_f64() * 1e6 / sorted.len() as f64
            }
        };
        CpuSummary {
            samples: sorted.len(),
            mean_us: mean,
            median_us: percentile(0.5),
            p99_us: percentile(0.99),
            max_us: percentile(1.0),
            mean_scene_us: mean_of(self.sums.scene),
            mean_menus_us: mean_of(self.sums.menus),
            mean_recording_us: mean_of(self.sums.recording),
            max_scene_us: self.longest_scene.as_secs_f64() * 1e6,
        }
    }
}

#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct CpuSummary {
    pub samples: usize,
    pub mean_us: f64,
    pub median_us: f64,
    pub p99_us: f64,
    /// The longest frame.
    pub max_us: f64,
    /// The mean's parts: see [`FramePhases`].
    pub mean_scene_us: f64,
    pub mean_menus_us: f64,
    pub mean_recording_us: f64,
    /// The longest scene phase: a skin made inside the frame would show here.
    pub max_scene_us: f64,
}

/// Everything the stats file holds.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct Stats {
    pub frames_presented: u64,
    /// Eyes of the first 64 refreshes, `L`/`R`.
    pub eye_sequence: String,
    pub present_mode: String,
    pub timing_source: String,
    /// `observed` (presentation feedback) or `assumed` (presents counted).
    pub eye_order: &'static str,
    pub repeated_refreshes: u64,
    pub late_feedback: u64,
    pub refreshes: u64,
    pub stereo_mode: String,
    pub swap_eyes: bool,
    /// The person at exit: name and the measures that were set (the others follow them).
    pub body_name: String,
    pub body_measures: std::collections::BTreeMap<String, f32>,
    /// The menu bar's count at exit: keys and axes of the clip outside the person's limits.
    pub limit_violations: usize,
    pub width: u32,
    pub height: u32,
    pub swapchain_recreations: u64,
    /// Whether the Khronos validation layer watched the run (`MANNEQUIN_VALIDATION=1`).
    pub validation_enabled: bool,
    pub validation_errors: u64,
    pub script_errors: Vec<ScriptError>,
    pub screenshots: Vec<String>,
    /// Refresh reports a listener's full queue turned away (the render loop never waits).
    pub reports_dropped: u64,
    pub elapsed_seconds: f64,
    pub presents_per_second: f64,
    /// CPU time per present of the render loop itself (commands, animation, menus, recording,
    /// submit), without the time blocked on the GPU and the display.
    pub cpu_per_present: CpuSummary,
    /// The marker trial, and what its last frame drew (`null` without one).
    pub markers: Option<super::trial::TrialStats>,
}

/// The parts of the stats that are not in the eye book.
pub struct RunFacts<'a> {
    pub present_mode: &'a str,
    pub stereo_mode: &'a str,
    pub swap_eyes: bool,
    pub profile: &'a body::Profile,
    pub limit_violations: usize,
    pub extent: (u32, u32),
    pub swapchain_recreations: u64,
    pub validation_enabled: bool,
    pub validation_errors: u64,
    pub script_errors: &'a [ScriptError],
    pub screenshots: &'a [String],
    pub reports_dropped: u64,
    pub elapsed: Duration,
    pub cpu: &'a CpuTimes,
    pub markers: Option<super::trial::TrialStats>,
}

impl Stats {
    pub fn new(eyes: &EyeStats, facts: RunFacts<'_>) -> Stats {
        let seconds = facts.elapsed.as_secs_f64();
        Stats {
            frames_presented: eyes.presents,
            eye_sequence: eyes.eye_sequence.clone(),
            present_mode: facts.present_mode.to_string(),
            timing_source: eyes.timing_source.name().to_string(),
            eye_order: if eyes.timing_source.is_observed() {
                "observed"
            } else {
                "assumed"
            },
            repeated_refreshes: eyes.repeated_refreshes,
            late_feedback: eyes.late_feedback,
            refreshes: eyes.refreshes,
            stereo_mode: facts.stereo_mode.to_string(),
            swap_eyes: facts.swap_eyes,
            body_name: facts.profile.name.clone(),
            body_measures: facts
                .profile
                .size
                .set_measures()
                .map(|(measure, value)| (measure.name().to_string(), value))
                .collect(),
            limit_violations: facts.limit_violations,
            width: facts.extent.0,
            height: facts.extent.1,
            swapchain_recreations: facts.swapchain_recreations,
            validation_enabled: facts.validation_enabled,
            validation_errors: facts.validation_errors,
            script_errors: facts.script_errors.to_vec(),
            screenshots: facts.screenshots.to_vec(),
            reports_dropped: facts.reports_dropped,
            elapsed_seconds: seconds,
            presents_per_second: if seconds > 0.0 {
                eyes.presents as f64 / seconds
            } else {
                0.0
            },
            cpu_per_present: facts.cpu.summary(),
            markers: facts.markers,
        }
    }

    /// Writes the JSON beside `path` first, then renames it into place.
    pub fn write(&self, path: &Path, existing: crate::output::Existing) -> anyhow::Result<()> {
        let json = serde_json::to_string_pretty(self).context("encoding the stats")?;
        crate::output::write_file(path, json.as_bytes(), existing)
            .with_context(|| format!("writing the stats to {}", path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use render::present::TimingSource;

    #[test]
    fn stats_carry_the_eye_book_and_say_when_the_order_is_assumed() {
        let eyes = EyeStats {
            presents: 300,
            refreshes: 300,
            repeated_refreshes: 0,
            late_feedback: 0,
            eye_sequence: "LR".repeat(32),
            timing_source: TimingSource::None,
        };
        let mut cpu = CpuTimes::default();
        for micros in [100, 200, 300] {
            cpu.record(FramePhases {
                scene: Duration::from_micros(10),
                menus: Duration::from_micros(micros - 40),
                recording: Duration::from_micros(30),
            });
        }
        let stats = Stats::new(
            &eyes,
            RunFacts {
                present_mode: "fifo",
                stereo_mode: "frame-sequential",
                swap_eyes: false,
                profile: &body::Profile::default(),
                limit_violations: 0,
                extent: (640, 360),
                swapchain_recreations: 1,
                validation_enabled: true,
                validation_errors: 0,
                script_errors: &[],
                screenshots: &[],
                reports_dropped: 0,
                elapsed: Duration::from_secs(2),
                cpu: &cpu,
                markers: None,
            },
        );
        let json: serde_json::Value =
            serde_json::from_str(&serde_json::to_string(&stats).unwrap()).unwrap();
        assert_eq!(json["frames_presented"], 300);
        assert_eq!(json["timing_source"], "none");
        assert_eq!(json["eye_order"], "assumed");
        assert_eq!(json["presents_per_second"], 150.0);
        assert_eq!(json["cpu_per_present"]["median_us"], 200.0);
        assert_eq!(json["cpu_per_present"]["mean_scene_us"], 10.0);
        assert_eq!(json["cpu_per_present"]["mean_menus_us"], 160.0);
        assert_eq!(json["eye_sequence"].as_str().map(str::len), Some(64));
        assert_eq!(json["body_measures"]["torso_height"], 0.8);
    }
}
