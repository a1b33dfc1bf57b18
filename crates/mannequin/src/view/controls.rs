//! The viewer's settings, changed only through [`Command`]s, and the stereo camera they imply.

use render::{DepthRange, Screen, StereoCamera};

use super::command::{Control, Step, StereoMode, Switch};

/// The seed's default: 20 frames between keyframes, changed in steps of 2.
pub const DEFAULT_FRAMES: u32 = 20;
const FRAMES_STEP: u32 = 2;
const MIN_FRAMES: u32 = 2;
const MAX_FRAMES: u32 = 200;

const DEFAULT_ROTATION_DEGREES_PER_STEP: f32 = 1.0;
const ROTATION_FACTOR: f32 = 1.5;
const MIN_ROTATION: f32 = 0.1;
const MAX_ROTATION: f32 = 20.0;

/// A capture's playback speed, as the seed's SkillTec replay: a quarter to twice real time.
pub const MIN_SPEED: f32 = 0.25;
pub const MAX_SPEED: f32 = 2.0;

const ZOOM_FACTOR: f32 = 1.25;
const MIN_ZOOM: f32 = 0.25;
const MAX_ZOOM: f32 = 4.0;

const MAGNITUDE_FACTOR: f32 = 1.25;
const MIN_MAGNITUDE: f32 = 0.1;
const MAX_MAGNITUDE: f32 = 4.0;

/// The seed's parallax balance: 1 puts zero parallax on the plane through the body.
const DEFAULT_BALANCE: f32 = 1.0;
const BALANCE_STEP: f32 = 0.1;
const MAX_BALANCE: f32 = 2.0;

/// Everything the seed's menus could change, plus ours.
#[derive(Clone, Debug, PartialEq)]
pub struct Controls {
    pub rotation_on: bool,
    /// Degrees about the vertical axis per animation step.
    pub rotation_speed: f32,
    pub rotation_degrees: f32,
    pub animation_on: bool,
    /// Frames per key interval (even).
    pub frames: u32,
    /// The animation frame within the clip's cycle: at `frames` per key interval for
    /// keyframes, at the capture's own rate for a capture.
    pub frame: u64,
    /// Seconds into a capture, which plays in real time whatever the refresh rate (keyframes
    /// step one frame per stereo pair, as the seed's walk did).
    pub time_s: f64,
    /// A capture's playback speed, [`MIN_SPEED`] to [`MAX_SPEED`].
    pub speed: f32,
    /// > 1 brings the camera closer.
    pub zoom: f32,
    pub stereo_on: bool,
    /// The stereo mode used while stereo is on.
    pub stereo_mode: StereoMode,
    /// Scales the eye separation the comfort rule allows.
    pub magnitude: f32,
    /// Scales the frusta's asymmetry: 0 puts everything in front of the screen, 1 puts zero
    /// parallax through the body, more pushes it behind.
    pub balance: f32,
    pub swap_eyes: bool,
}

impl Controls {
    pub fn new(stereo_mode: StereoMode) -> Self {
        Controls {
            rotation_on: false,
            rotation_speed: DEFAULT_ROTATION_DEGREES_PER_STEP,
            rotation_degrees: 0.0,
            animation_on: true,
            frames: DEFAULT_FRAMES,
            frame: 0,
            time_s: 0.0,
            speed: 1.0,
            zoom: 1.0,
            stereo_on: stereo_mode != StereoMode::Mono,
            stereo_mode,
            magnitude: 1.0,
            balance: DEFAULT_BALANCE,
            swap_eyes: false,
        }
    }

    /// The mode actually shown: mono while stereo is off.
    pub fn effective_mode(&self) -> StereoMode {
        if self.stereo_on {
            self.stereo_mode
        } else {
            StereoMode::Mono
        }
    }

    /// Why `control` cannot act now, if it cannot: the settings of something switched off,
    /// which the menus grey out. Keys and script lines meet the same rule as the menus.
    pub fn refusal(&self, control: Control) -> Option<&'static str> {
        match control {
            Control::Frames(_) if !self.animation_on => {
                Some("the animation is off: frames change only while it runs (animation on)")
            }
            Control::RotationSpeed(_) if !self.rotation_on => {
                Some("rotation is off: its speed changes only while it turns (rotation on)")
            }
            Control::Magnitude(_) | Control::Balance(_) | Control::SwapEyes if !self.stereo_on => {
                Some("stereo is off: its settings change only while it is on (stereo on)")
            }
            _ => None,
        }
    }

    /// Applies a control, or says why it cannot act now (nothing changes then).
    pub fn apply(&mut self, control: Control) -> Result<(), &'static str> {
        if let Some(refusal) = self.refusal(control) {
            return Err(refusal);
        }
        match control {
            Control::Rotation(switch) => set(&mut self.rotation_on, switch),
            Control::RotationSpeed(step) => {
                self.rotation_speed = scale(
                    self.rotation_speed,
                    ROTATION_FACTOR,
                    step,
                    MIN_ROTATION,
                    MAX_ROTATION,
                )
            }
            Control::Animation(switch) => set(&mut self.animation_on, switch),
            Control::Frames(step) => {
                let old = self.frames;
                self.frames = match step {
                    Step::Up => (old + FRAMES_STEP).min(MAX_FRAMES),
                    Step::Down => old.saturating_sub(FRAMES_STEP).max(MIN_FRAMES),
                };
                // Keep the place in the walk: the same fraction of the cycle.
                self.frame = self.frame * u64::from(self.frames) / u64::from(old);
            }
            Control::Zoom(step) => {
                self.zoom = scale(self.zoom, ZOOM_FACTOR, step, MIN_ZOOM, MAX_ZOOM)
            }
            Control::Stereo(switch) => set(&mut self.stereo_on, switch),
            Control::StereoMode(mode) => {
                self.stereo_on = mode != StereoMode::Mono;
                if self.stereo_on {
                    self.stereo_mode = mode;
                }
            }
            Control::Magnitude(step) => {
                self.magnitude = scale(
                    self.magnitude,
                    MAGNITUDE_FACTOR,
                    step,
                    MIN_MAGNITUDE,
                    MAX_MAGNITUDE,
                )
            }
            Control::Balance(step) => {
                let delta = match step {
                    Step::Up => BALANCE_STEP,
                    Step::Down => -BALANCE_STEP,
                };
                // Rounded to the step so that + then - returns exactly.
                let steps = ((self.balance + delta) / BALANCE_STEP).round();
                self.balance = (steps * BALANCE_STEP).clamp(0.0, MAX_BALANCE);
            }
            Control::SwapEyes => self.swap_eyes = !self.swap_eyes,
            Control::Speed(speed) => self.speed = speed.clamp(MIN_SPEED, MAX_SPEED),
        }
        Ok(())
    }

    /// Advances a capture by `elapsed_s` of wall-clock time (times the speed, while playing),
    /// looping over its `duration_s`, and the turntable by one step.
    pub fn advance_time(&mut self, elapsed_s: f64, duration_s: f64, rate: u32) {
        if self.animation_on {
            let played = self.time_s + elapsed_s * f64::from(self.speed);
            self.time_s = if duration_s > 0.0 {
                played.rem_euclid(duration_s)
            } else {
                0.0
            };
            self.frame = (self.time_s * f64::from(rate)).floor() as u64;
        }
        self.turn();
    }

    /// Moves `frames` frames forward (backward when negative) within a cycle of `cycle`
    /// frames, and pauses there: the seed's "replay the scene one frame at a time".
    pub fn step(&mut self, frames: i64, cycle: u64, rate: Option<u32>) {
        let cycle = cycle.max(1) as i64;
        self.animation_on = false;
        self.frame = (self.frame as i64 + frames).rem_euclid(cycle) as u64;
        self.time_s = frame_time(self.frame, rate);
    }

    /// Jumps to `seconds` into the motion (clamped to it): the time slider.
    pub fn seek(&mut self, seconds: f64, cycle: u64, rate: Option<u32>) {
        let per_second = f64::from(rate.unwrap_or(self.frames));
        let last = cycle.max(1) - 1;
        self.frame = ((seconds.max(0.0) * per_second).round() as u64).min(last);
        self.time_s = frame_time(self.frame, rate);
    }

    /// Advances the walk and the turntable by one animation step (one stereo pair shown);
    /// `cycle_frames` is the clip's length in frames at the current `frames`.
    pub fn advance(&mut self, cycle_frames: u64) {
        if self.animation_on {
            self.frame = (self.frame + 1) % cycle_frames.max(1);
        }
        self.turn();
    }

    fn turn(&mut self) {
        if self.rotation_on {
            self.rotation_degrees = (self.rotation_degrees + self.rotation_speed) % 360.0;
        }
    }

    /// The stereo camera for these settings: `base` turned and zoomed, its separation kept
    /// comfortable for `depth` on `screen` at every zoom (the seed disabled zoom in stereo; see
    /// [`StereoCamera::zoomed`]); the magnitude then scales that comfortable separation, so
    /// the user can still ask for more or less depth.
    pub fn camera(
        &self,
        base: &StereoCamera,
        depth: DepthRange,
        aspect: f32,
        screen: &Screen,
    ) -> StereoCamera {
        let adjusted = StereoCamera {
            magnitude: 1.0,
            balance: self.balance,
            turn_deg: self.rotation_degrees,
            ..*base
        };
        let magnitude = if self.effective_mode() == StereoMode::Mono {
            0.0
        } else {
            self.magnitude
        };
        StereoCamera {
            magnitude,
            ..adjusted.zoomed(self.zoom, depth, aspect, screen)
        }
    }
}

/// Where a frame starts in a capture's time (keyframes keep no time).
fn frame_time(frame: u64, rate: Option<u32>) -> f64 {
    rate.map_or(0.0, |rate| frame as f64 / f64::from(rate))
}

fn set(flag: &mut bool, switch: Switch) {
    *flag = switch.applied_to(*flag);
}

fn scale(value: f32, factor: f32, step: Step, min: f32, max: f32) -> f32 {
    let scaled = match step {
        Step::Up => value * factor,
        Step::Down => value / factor,
    };
    scaled.clamp(min, max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controls() -> Controls {
        Controls::new(StereoMode::FrameSequential)
    }

    #[test]
    fn frames_change_in_steps_of_two_within_bounds() {
        let mut c = controls();
        c.apply(Control::Frames(Step::Up)).unwrap();
        assert_eq!(c.frames, 22);
        for _ in 0..20 {
            c.apply(Control::Frames(Step::Down)).unwrap();
        }
        assert_eq!(c.frames, MIN_FRAMES);
        assert_eq!(c.frames % 2, 0);
    }

    #[test]
    fn changing_frames_keeps_the_place_in_the_walk() {
        let mut c = controls();
        for _ in 0..40 {
            c.advance(160);
        }
        assert_eq!(c.frame, 40);
        c.apply(Control::Frames(Step::Up)).unwrap();
        assert_eq!(
            c.frame, 44,
            "a quarter of the cycle at 22 frames per interval"
        );
        for _ in 0..(8 * 22 - 44) {
            c.advance(176);
        }
        assert_eq!(c.frame, 0, "the cycle wraps");
    }

    #[test]
    fn animation_and_rotation_switch_and_change_speed() {
        let mut c = controls();
        c.apply(Control::Animation(Switch::Off)).unwrap();
        c.apply(Control::Rotation(Switch::On)).unwrap();
        c.apply(Control::RotationSpeed(Step::Up)).unwrap();
        c.advance(160);
        assert_eq!(c.frame, 0);
        assert!((c.rotation_degrees - 1.5).abs() < 1e-6);
        for _ in 0..50 {
            c.apply(Control::RotationSpeed(Step::Down)).unwrap();
        }
        assert_eq!(c.rotation_speed, MIN_ROTATION);
        let turned = c.rotation_degrees;
        c.apply(Control::Rotation(Switch::Toggle)).unwrap();
        c.advance(160);
        assert_eq!(c.rotation_degrees, turned, "rotation off stops the turn");
    }

    #[test]
    fn what_the_menus_grey_out_keys_and_scripts_cannot_change() {
        let mut c = controls();
        c.apply(Control::Animation(Switch::Off)).unwrap();
        let error = c.apply(Control::Frames(Step::Up)).unwrap_err();
        assert!(error.contains("animation is off"), "{error}");
        assert_eq!(c.frames, DEFAULT_FRAMES, "unchanged");
        assert!(c.apply(Control::RotationSpeed(Step::Up)).is_err());
        assert_eq!(c.rotation_speed, DEFAULT_ROTATION_DEGREES_PER_STEP);
        c.apply(Control::Stereo(Switch::Off)).unwrap();
        for control in [
            Control::Magnitude(Step::Up),
            Control::Balance(Step::Down),
            Control::SwapEyes,
        ] {
            assert!(c.apply(control).is_err());
        }
        assert_eq!(
            (c.magnitude, c.balance, c.swap_eyes),
            (1.0, DEFAULT_BALANCE, false)
        );
        c.apply(Control::StereoMode(StereoMode::Anaglyph)).unwrap();
        c.apply(Control::SwapEyes).unwrap();
        assert!(c.swap_eyes, "a stereo mode turns stereo on");
    }

    #[test]
    fn stereo_switches_and_modes() {
        let mut c = controls();
        c.apply(Control::Stereo(Switch::Off)).unwrap();
        assert_eq!(c.effective_mode(), StereoMode::Mono);
        c.apply(Control::Stereo(Switch::On)).unwrap();
        assert_eq!(c.effective_mode(), StereoMode::FrameSequential);
        c.apply(Control::StereoMode(StereoMode::Anaglyph)).unwrap();
        assert_eq!(c.effective_mode(), StereoMode::Anaglyph);
        c.apply(Control::StereoMode(StereoMode::Mono)).unwrap();
        assert!(!c.stereo_on);
        c.apply(Control::Stereo(Switch::Toggle)).unwrap();
        assert_eq!(
            c.effective_mode(),
            StereoMode::Anaglyph,
            "the last stereo mode comes back"
        );
        c.apply(Control::SwapEyes).unwrap();
        assert!(c.swap_eyes);
    }

    const ASPECT: f32 = 16.0 / 9.0;

    /// The seed's body, about 2.6 units tall, walking through z = ±0.6.
    fn body_depth() -> DepthRange {
        DepthRange {
            nearest_z: 0.6,
            farthest_z: -0.6,
        }
    }

    #[test]
    fn zooming_in_stereo_keeps_the_parallax_comfortable() {
        let screen = Screen::default();
        let base = StereoCamera::default();
        let mut c = controls();
        let mut distances = Vec::new();
        for _ in 0..6 {
            let camera = c.camera(&base, body_depth(), ASPECT, &screen);
            let report = camera.check_parallax(body_depth(), ASPECT, &screen);
            assert!(report.comfortable(), "zoom {}: {report:?}", c.zoom);
            assert!(camera.separation() > 0.0, "still stereo at zoom {}", c.zoom);
            distances.push(camera.plane_distance());
            c.apply(Control::Zoom(Step::Up)).unwrap();
        }
        assert!(
            distances.windows(2).all(|w| w[1] < w[0]),
            "zoom in moves closer"
        );
        // The seed's plain dolly (same separation, closer camera) breaks the limit.
        let far = controls().camera(&base, body_depth(), ASPECT, &screen);
        let near = c.camera(&base, body_depth(), ASPECT, &screen);
        let dolly = StereoCamera {
            eye_separation: far.eye_separation,
            ..near
        };
        assert!(!dolly
            .check_parallax(body_depth(), ASPECT, &screen)
            .comfortable());
    }

    #[test]
    fn magnitude_balance_and_rotation_reach_the_camera() {
        let screen = Screen::default();
        let base = StereoCamera::default();
        let mut c = controls();
        let before = c.camera(&base, body_depth(), ASPECT, &screen);
        c.apply(Control::Magnitude(Step::Down)).unwrap();
        c.apply(Control::Balance(Step::Up)).unwrap();
        c.apply(Control::Rotation(Switch::On)).unwrap();
        c.advance(160);
        let after = c.camera(&base, body_depth(), ASPECT, &screen);
        assert!(after.separation() < before.separation());
        assert!((after.balance - 1.1).abs() < 1e-6);
        assert!((after.turn_deg - 1.0).abs() < 1e-6);
        c.apply(Control::Balance(Step::Down)).unwrap();
        assert_eq!(c.balance, DEFAULT_BALANCE, "+ then - returns exactly");
        for _ in 0..30 {
            c.apply(Control::Balance(Step::Down)).unwrap();
        }
        assert_eq!(c.balance, 0.0);
        c.apply(Control::Stereo(Switch::Off)).unwrap();
        let mono = c.camera(&base, body_depth(), ASPECT, &screen);
        assert_eq!(mono.separation(), 0.0);
    }

    #[test]
    fn a_capture_plays_in_real_time_at_any_speed_and_loops() {
        let mut c = controls();
        c.advance_time(0.5, 2.0, 120);
        assert_eq!(c.frame, 60);
        c.apply(Control::Speed(0.25)).unwrap();
        c.advance_time(1.0, 2.0, 120);
        assert_eq!(c.frame, 90);
        c.apply(Control::Speed(9.0)).unwrap();
        assert_eq!(c.speed, MAX_SPEED);
        c.advance_time(1.0, 2.0, 120);
        assert!((c.time_s - 0.75).abs() < 1e-9, "loops: {}", c.time_s);
        c.apply(Control::Animation(Switch::Off)).unwrap();
        c.advance_time(1.0, 2.0, 120);
        assert!((c.time_s - 0.75).abs() < 1e-9, "paused");
    }

    #[test]
    fn stepping_pauses_and_wraps_and_seeking_clamps() {
        let mut c = controls();
        c.step(-1, 240, Some(120));
        assert!(!c.animation_on);
        assert_eq!(c.frame, 239);
        assert!((c.time_s - 239.0 / 120.0).abs() < 1e-9);
        c.step(2, 240, Some(120));
        assert_eq!(c.frame, 1);
        c.seek(1.5, 240, Some(120));
        assert_eq!(c.frame, 180);
        c.seek(100.0, 240, Some(120));
        assert_eq!(c.frame, 239);
        // Keyframes seek at `frames` per key interval.
        c.seek(2.0, 160, None);
        assert_eq!(c.frame, 40);
    }
}
