//! The winit application: window, input, the frame loop, commands from the script, the menus
//! and the keyboard, and what is written at exit.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Instant;

use animation::check_limits;
use animation::{Clip, SeedWalk};
use anyhow::Context as _;
use body::{Axis, Body, BodySize, Joint, JointLimits, Measure, Part, PosedBody, Profile};
use render::present::letter;
use render::swapchain::PresentMode;
use render::{DepthRange, Scene, Screen, StereoCamera};
use winit::application::ApplicationHandler;
use winit::dpi::PhysicalSize;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::keyboard::ModifiersState;
use winit::monitor::MonitorHandle;
use winit::window::{Fullscreen, Window, WindowId};

use super::command::{Command, StereoMode, Switch};
use super::controls::Controls;
use super::ghost::{Ghost, GHOST_COLOR};
use super::gpu::{FrameRequest, UiFrame, WindowGpu};
use super::menu::{shortcut, Beside, GhostMenu, Menus, Person, Shortcut, Timeline};
use super::newest::Newest;
use super::publish::{Publisher, Refresh};
use super::script::Script;
use super::stats::{CpuTimes, FramePhases, RunFacts, ScriptError, Stats};
use super::trial::Trial;
use super::ViewArgs;
use crate::look::Look;
use crate::motion::Motion;
use crate::output::{check_target, write_file, Existing};
use crate::people::{same_name, Library, Saved};
use crate::scene::{
    default_camera, painted_body_scene, range_arc, skin_color, skin_scene, tinted_body_scene,
    BodySkin, SkinSurface,
};

/// What the ghost's commands say without one.
const NO_GHOST: &str =
    "no ghost: open an expert's swing with File › Compare with… (ghost load FILE)";
/// What the markers' commands say without a trial.
const NO_TRIAL: &str = "no markers: open a trial with File › Open markers… (markers load FILE)";

/// Below this, frame-sequential stereo flickers (60 Hz per eye is the floor).
const MIN_STEREO_REFRESH_HZ: f64 = 100.0;

pub fn run(args: ViewArgs) -> anyhow::Result<()> {
    let event_loop = EventLoop::new().context("opening the display (is DISPLAY set?)")?;
    event_loop.set_control_flow(ControlFlow::Poll);
    let mut app = App::new(args)?;
    event_loop
        .run_app(&mut app)
        .context("running the window's event loop")?;
    app.finish()
}

/// The window and everything drawn in it; created once the event loop runs.
struct Windowed {
    // Dropped in this order: the GPU state before the window it presents to.
    gpu: WindowGpu,
    egui: egui_winit::State,
    window: Arc<Window>,
}

struct App {
    args: ViewArgs,
    motion: Motion,
    controls: Controls,
    script: Option<Script>,
    script_name: String,
    script_errors: Vec<ScriptError>,
    screenshots: Vec<String>,
    /// Commands from the menus and keys, run at the start of the next frame.
    pending: Vec<Command>,
    screenshot_request: Option<PathBuf>,
    /// The script line of the screenshot being taken (`None`: the menus or a key asked).
    screenshot_line: Option<usize>,
    /// The script line being run, while it runs.
    running_line: Option<usize>,
    menus: Menus,
    library: Library,
    /// Keys of the clip outside the person's limits (the menu bar shows the count).
    violations: usize,
    /// The range `limit show` asked to draw.
    shown_range: Option<(Joint, Axis)>,
    /// An expert's swing played beside the trainee's (`--ghost`, `ghost load`).
    ghost: Option<Ghost>,
    /// The body the ghost's motion was made on.
    ghost_body: Body,
    ghost_posed: PosedBody,
    /// The marker set of `--set`, for the trials opened.
    marker_set: Option<markers::MarkerSet>,
    /// A marker trial drawn beside the motion (`--markers`, `markers load`).
    trial: Option<Trial>,
    /// The menus as last drawn, reused until input, a command or egui asks for a new layout.
    ui: Option<UiFrame>,
    ui_dirty: bool,
    ui_repaint_at: Option<Instant>,
    modifiers: ModifiersState,
    posed: PosedBody,
    /// The skin look's surface (the newest made), and the one it replaced, kept until the
    /// next replacement so no frame in flight loses its mesh.
    skin: Option<SkinSurface>,
    retired_skin: Option<SkinSurface>,
    /// Makes the skin off the render loop; the measures last asked of it.
    skin_maker: Newest<Body, BodySkin>,
    skin_asked: Option<BodySize>,
    /// The floor point the view is centred on (it follows a travelling body).
    view_centre: glam::Vec3,
    scene: Scene,
    pairs_shown: u64,
    /// When the last stereo pair was posed: a capture plays by the clock.
    last_pair: Instant,
    publisher: Publisher,
    /// The refresh log's lines, gathered on a thread of their own.
    refresh_log: Option<JoinHandle<anyhow::Result<Vec<u8>>>>,
    emitter: Option<emitter::Driver>,
    windowed: Option<Windowed>,
    started: Instant,
    cpu: CpuTimes,
    error: Option<anyhow::Error>,
}

impl App {
    fn new(args: ViewArgs) -> anyhow::Result<App> {
        // Outputs first: a run whose figures cannot be written is refused before it starts.
        for path in [&args.stats, &args.refresh_log].into_iter().flatten() {
            check_target(path, args.existing())?;
        }
        let motion = Motion::load(&args.motion, args.frames)?;
        let emitter_config = args.emitter.config()?;
        let mode = args.stereo.unwrap_or(if emitter_config.is_some() {
            StereoMode::FrameSequential
        } else {
            StereoMode::Anaglyph
        });
        let mut controls = Controls::new(mode);
        controls.frames = args.frames;
        let (script, script_name) = match &args.script {
            Some(path) => {
                let text = body::read_text(path)?;
                (Some(Script::parse(&text)), path.display().to_string())
            }
            None => (None, String::new()),
        };
        let library = args.motion.library.open()?;
        let violations = check_limits(&motion.clip, &motion.profile.limits).len();
        let mut publisher = Publisher::default();
        let emitter = match emitter_config {
            Some(config) => {
                let port = config.port.display().to_string();
                let driver = emitter::Driver::start(config)
                    .with_context(|| format!("starting the emitter on {port}"))?;
                publisher.attach_emitter(driver.reporter());
                tracing::info!(port, "emitter driven from the viewer's refresh reports");
                Some(driver)
            }
            None => None,
        };
        let refresh_log = args
            .refresh_log
            .clone()
            .map(|_| spawn_refresh_log(publisher.subscribe()));
        let ghost_body = match &args.ghost_body {
            Some(path) => Body::new(Profile::load(path)?.size),
            None => Body::new(BodySize::default()),
        };
        let ghost = match &args.ghost {
            Some(expert) => Some(load_ghost(&motion, expert, &ghost_body)?),
            None => None,
        };
        let marker_set = match &args.set {
            Some(set) => Some(markers::MarkerSet::named_or_file(set).context("--set")?),
            None => None,
        };
        let trial = match &args.markers {
            Some(path) => Some(
                Trial::load(
                    path,
                    args.up.map(Into::into),
                    marker_set.as_ref(),
                    &motion.body,
                )
                .context("--markers")?,
            ),
            None => None,
        };
        let skin_maker = Newest::start("skin maker", |body: Body| BodySkin::new(&body))?;
        let mut app = App {
            args,
            motion,
            controls,
            script,
            script_name,
            script_errors: Vec::new(),
            screenshots: Vec::new(),
            pending: Vec::new(),
            screenshot_request: None,
            menus: Menus::new(library.clone()),
            library,
            violations,
            shown_range: None,
            ghost,
            ghost_body,
            ghost_posed: PosedBody::default(),
            marker_set,
            trial,
            screenshot_line: None,
            running_line: None,
            ui: None,
            ui_dirty: true,
            ui_repaint_at: None,
            modifiers: ModifiersState::empty(),
            posed: PosedBody::default(),
            skin: None,
            retired_skin: None,
            skin_maker,
            skin_asked: None,
            view_centre: glam::Vec3::ZERO,
            scene: Scene::default(),
            pairs_shown: 0,
            last_pair: Instant::now(),
            publisher,
            refresh_log,
            emitter,
            windowed: None,
            started: Instant::now(),
            cpu: CpuTimes::default(),
            error: None,
        };
        // Made while the window opens, so the first frames have it.
        app.ask_for_skin()?;
        Ok(app)
    }

    /// After the event loop: last screenshot, stats, listeners, emitter.
    fn finish(mut self) -> anyhow::Result<()> {
        if let Some(windowed) = &mut self.windowed {
            if let Some(written) = windowed.gpu.finish() {
                self.note_screenshot(written);
            }
        }
        let stats = self.windowed.as_ref().map(|w| {
            let extent = w.gpu.extent();
            let eyes = w.gpu.eye_stats();
            Stats::new(
                &eyes,
                RunFacts {
                    present_mode: w.gpu.present_mode().name(),
                    stereo_mode: self.controls.effective_mode().name(),
                    swap_eyes: self.controls.swap_eyes,
                    profile: &self.motion.profile,
                    limit_violations: self.violations,
                    extent: (extent.width, extent.height),
                    swapchain_recreations: w.gpu.recreations,
                    validation_enabled: w.gpu.validation_enabled(),
                    validation_errors: w.gpu.validation_errors(),
                    script_errors: &self.script_errors,
                    screenshots: &self.screenshots,
                    reports_dropped: self.publisher.dropped,
                    elapsed: self.started.elapsed(),
                    cpu: &self.cpu,
                    markers: self.trial.as_ref().map(Trial::stats),
                },
            )
        });
        // The GPU state and the window go before the listeners are told to stop.
        self.windowed = None;
        drop(std::mem::take(&mut self.publisher));
        let log = match self.refresh_log.take().map(JoinHandle::join) {
            Some(Ok(log)) => Some(log?),
            Some(Err(_)) => anyhow::bail!("the refresh log thread panicked"),
            None => None,
        };
        if let Some(driver) = self.emitter.take() {
            let report = driver.stop().context("stopping the emitter")?;
            tracing::info!("emitter: {report}");
        }
        // A failed run writes no figures: they would describe a run that did not happen.
        if let Some(error) = self.error {
            return Err(error);
        }
        if let (Some(log), Some(path)) = (log, &self.args.refresh_log) {
            write_file(path, &log, self.args.existing())
                .with_context(|| format!("the refresh log {}", path.display()))?;
        }
        if let (Some(stats), Some(path)) = (&stats, &self.args.stats) {
            stats.write(path, self.args.existing())?;
        }
        if let Some(stats) = stats {
            tracing::info!(
                frames = stats.frames_presented,
                presents_per_second = format!("{:.1}", stats.presents_per_second),
                eye_order = stats.eye_order,
                validation_errors = stats.validation_errors,
                "viewer closed"
            );
        }
        Ok(())
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, error: anyhow::Error) {
        self.error.get_or_insert(error);
        event_loop.exit();
    }

    fn open_window(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        let monitors: Vec<MonitorHandle> = event_loop.available_monitors().collect();
        for (index, monitor) in monitors.iter().enumerate() {
            tracing::info!(
                index,
                name = monitor.name().unwrap_or_default(),
                refresh_hz = monitor
                    .refresh_rate_millihertz()
                    .map(|m| f64::from(m) / 1000.0),
                "monitor"
            );
        }
        let mut attributes = Window::default_attributes()
            .with_title("Mannequin")
            .with_inner_size(PhysicalSize::new(self.args.width, self.args.height));
        let fullscreen_on = if self.args.fullscreen {
            let monitor = choose_monitor(&monitors, self.args.monitor.as_deref())?;
            if let Some(monitor) = &monitor {
                attributes = attributes
                    .with_position(monitor.position())
                    .with_inner_size(monitor.size());
            }
            Some(monitor)
        } else {
            None
        };
        let window = Arc::new(
            event_loop
                .create_window(attributes)
                .context("creating the viewer window")?,
        );
        if let Some(monitor) = fullscreen_on {
            go_fullscreen(&window, monitor);
        }
        let gpu = WindowGpu::new(&window, self.args.present_mode)?;
        self.warn_about_refresh(&gpu);
        let context = egui::Context::default();
        let egui = egui_winit::State::new(
            context,
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            None,
        );
        self.started = Instant::now();
        self.windowed = Some(Windowed { gpu, egui, window });
        Ok(())
    }

    fn warn_about_refresh(&self, gpu: &WindowGpu) {
        if self.controls.effective_mode() != StereoMode::FrameSequential {
            return;
        }
        if gpu.present_mode() != PresentMode::Fifo {
            tracing::warn!(
                "present mode {} may replace or tear images: frame-sequential stereo needs fifo \
                 (one image per vertical blank)",
                gpu.present_mode().name()
            );
        }
        match gpu.refresh_period() {
            Some(period) if 1.0 / period.as_secs_f64() < MIN_STEREO_REFRESH_HZ => tracing::warn!(
                "the display refreshes at {:.1} Hz: frame-sequential stereo needs at least {} Hz \
                 (60 per eye) or it flickers",
                1.0 / period.as_secs_f64(),
                MIN_STEREO_REFRESH_HZ
            ),
            Some(_) => {}
            None => tracing::warn!("the display's refresh rate is unknown"),
        }
    }

    /// One frame: commands, animation, menus, drawing, presenting, reports.
    fn frame(&mut self, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        let frame_started = Instant::now();
        self.run_due_commands(event_loop);
        let Some(windowed) = self.windowed.as_ref() else {
            return Ok(());
        };
        let mode = self.controls.effective_mode();
        let extent = windowed.gpu.extent();
        let new_pair = mode != StereoMode::FrameSequential
            || windowed.gpu.next_eye() == render::Eye::Left
            || !windowed.gpu.has_pair(mode);
        if new_pair {
            let now = Instant::now();
            if self.pairs_shown > 0 {
                match self.motion.clip.frame_rate {
                    Some(rate) => {
                        let elapsed = now.duration_since(self.last_pair).as_secs_f64();
                        let duration = f64::from(self.motion.clip.duration());
                        self.controls.advance_time(elapsed, duration, rate);
                    }
                    None => self.controls.advance(self.cycle_frames()),
                }
            }
            self.last_pair = now;
            self.pairs_shown += 1;
            self.refresh_skin()?;
            self.scene = self.pose_scene();
        }
        let camera = self.camera(mode, extent);
        let rate = f64::from(self.motion.frames_per_second(self.controls.frames));
        let timeline = Timeline {
            position_s: self.controls.frame as f64 / rate,
            duration_s: self.cycle_frames().saturating_sub(1) as f64 / rate,
        };
        let scene_done = Instant::now();
        let Some(windowed) = self.windowed.as_mut() else {
            return Ok(());
        };
        let repaint_due = self.ui_repaint_at.is_some_and(|at| at <= scene_done);
        if self.ui_dirty || repaint_due || self.ui.is_none() {
            self.menus.look = self.args.look;
            let (ui, repaint_after) = draw_menus(
                windowed,
                &mut self.menus,
                &self.controls,
                &Person {
                    profile: &self.motion.profile,
                    violations: self.violations,
                },
                timeline,
                Beside {
                    ghost: self.ghost.as_ref().map(|ghost| GhostMenu {
                        shown: ghost.shown,
                        heat_shown: ghost.heat_shown,
                        beside: ghost.beside,
                    }),
                    markers_shown: self.trial.as_ref().map(|trial| trial.shown),
                },
                &mut self.pending,
            );
            self.ui = Some(ui);
            self.ui_dirty = repaint_after.is_some_and(|delay| delay.is_zero());
            self.ui_repaint_at = repaint_after.and_then(|delay| scene_done.checked_add(delay));
        }
        let menus_done = Instant::now();
        let outcome = windowed.gpu.frame(FrameRequest {
            scene: &self.scene,
            camera,
            mode,
            swap_eyes: self.controls.swap_eyes,
            new_pair,
            ui: self.ui.as_mut(),
            screenshot: self.screenshot_request.take(),
        })?;
        let presented = windowed.gpu.eye_stats().presents;
        if let Some((image, _)) = outcome.presented {
            self.publisher
                .presented(image, mode == StereoMode::FrameSequential);
        }
        for report in &outcome.reports {
            self.publisher.publish(report);
        }
        if let Some(written) = outcome.screenshot_written {
            self.note_screenshot(written);
        }
        if let Some(path) = outcome.screenshot_not_taken {
            self.screenshot_request = Some(path);
        }
        if outcome.presented.is_none() {
            // Minimised (no area to draw) or just rebuilt: do not spin the CPU meanwhile.
            std::thread::sleep(std::time::Duration::from_millis(5));
        } else {
            self.cpu.record(FramePhases {
                scene: scene_done - frame_started,
                menus: menus_done - scene_done,
                recording: menus_done.elapsed().saturating_sub(outcome.waited),
            });
            // A script sees what it asked for: its frames count once the skin fits the body.
            let skin_pending = self.skin_pending();
            if let Some(script) = self.script.as_mut().filter(|_| !skin_pending) {
                script.frame_presented();
            }
            if self.args.exit_after_frames.is_some_and(|n| presented >= n) {
                event_loop.exit();
            }
        }
        Ok(())
    }

    /// With the skin look, asks for the skin of the body's measures (at start, after a size
    /// change) and uploads a skin the maker has finished; the frame never waits for one; until
    /// it comes, the skin it has (or the mannequin) is drawn.
    fn refresh_skin(&mut self) -> anyhow::Result<()> {
        self.ask_for_skin()?;
        let Some(windowed) = self.windowed.as_ref() else {
            return Ok(());
        };
        if let Some(made) = self.skin_maker.take()? {
            let surface = SkinSurface::upload(windowed.gpu.context(), made)?;
            self.retired_skin = self.skin.replace(surface);
        }
        Ok(())
    }

    /// With the skin look, asks the maker for the body's skin unless it was asked already.
    fn ask_for_skin(&mut self) -> anyhow::Result<()> {
        let size = self.motion.body.size();
        if self.args.look == Look::Skin && self.skin_asked.as_ref() != Some(size) {
            self.skin_maker.request(self.motion.body.clone())?;
            self.skin_asked = Some(size.clone());
        }
        Ok(())
    }

    /// With the skin look, whether the skin drawn is not (yet) the body's.
    fn skin_pending(&self) -> bool {
        self.args.look == Look::Skin
            && !self
                .skin
                .as_ref()
                .is_some_and(|s| s.fits(&self.motion.body))
    }

    /// The body at the current frame, its parts outside their limits tinted, and the range
    /// the joint limits dialog (or the script) is looking at.
    fn pose_scene(&mut self) -> Scene {
        let limits = &self.motion.profile.limits;
        let rate = self.motion.frames_per_second(self.controls.frames);
        let sampled = self.motion.sample(self.controls.frame, rate);
        let pose = sampled.clamped(limits);
        self.motion.place(&pose, &mut self.posed);
        self.view_centre = self.motion.view_centre(&self.posed);
        let tinted: Vec<Part> = limits.violated_by(&sampled).map(Joint::child).collect();
        let (body, centre) = (&self.motion.body, self.view_centre);
        let heat = self.ghost.as_ref().filter(|ghost| ghost.heat_shown);
        let skin = self.skin.as_ref().filter(|_| self.args.look == Look::Skin);
        let mut scene = match (skin, heat) {
            (Some(surface), _) => {
                let ground = self.motion.ground;
                skin_scene(
                    body,
                    surface,
                    &mut self.posed,
                    ground,
                    centre,
                    |part| match heat {
                        Some(ghost) => ghost.heat(part),
                        None => skin_color(part, &tinted),
                    },
                )
            }
            (None, Some(ghost)) => {
                painted_body_scene(body, &self.posed, centre, |part, _| ghost.heat(part))
            }
            (None, None) => tinted_body_scene(body, &self.posed, centre, &tinted),
        };
        if let Some(ghost) = self.ghost.as_ref().filter(|ghost| ghost.shown) {
            ghost.pose(
                &self.motion.body,
                self.controls.frame,
                &mut self.ghost_posed,
            );
            match skin {
                Some(surface) => scene.skinned.push(surface.draw_ghost(
                    &mut self.ghost_posed,
                    ghost.ground(),
                    GHOST_COLOR,
                )),
                None => scene
                    .primitives
                    .extend(ghost.primitives(&self.motion.body, &self.ghost_posed)),
            }
        }
        if let Some(trial) = &mut self.trial {
            if trial.shown {
                let time_s = self.controls.frame as f64 / f64::from(rate);
                scene
                    .primitives
                    .extend(trial.primitives(&self.motion, time_s, &pose, &self.posed));
            } else {
                trial.drawn = None;
            }
        }
        if let Some((joint, axis)) = self.menus.focused_range().or(self.shown_range) {
            let range = limits.get(joint).range(axis);
            scene.primitives.extend(range_arc(
                &self.motion.body,
                &pose,
                &self.posed,
                joint,
                axis,
                range,
            ));
        }
        scene
    }

    fn camera(&self, mode: StereoMode, extent: render::ash::vk::Extent2D) -> StereoCamera {
        let width = if mode == StereoMode::SideBySide {
            extent.width / 2
        } else {
            extent.width
        };
        let aspect = width.max(1) as f32 / extent.height.max(1) as f32;
        let base = StereoCamera {
            turn_deg: self.controls.rotation_degrees,
            ..default_camera(self.motion.body.standing_height(), self.view_centre)
        };
        let depth = self.scene.depth_range(&base).unwrap_or(DepthRange {
            nearest_z: base.zero_parallax_z,
            farthest_z: base.zero_parallax_z,
        });
        self.controls
            .camera(&base, depth, aspect, &Screen::default())
    }

    fn run_due_commands(&mut self, event_loop: &ActiveEventLoop) {
        let due = self.script.as_mut().map(Script::due).unwrap_or_default();
        // The menus show the settings (check marks, the status line): draw them again.
        self.ui_dirty |= !due.is_empty() || !self.pending.is_empty();
        let last_lines = !due.is_empty() && self.script.as_ref().is_some_and(Script::finished);
        for line in due {
            match line.command {
                Ok(command) => {
                    self.running_line = Some(line.number);
                    let result = self.execute(command, event_loop);
                    self.running_line = None;
                    if let Err(error) = result {
                        self.script_error(line.number, format!("{error:#}"));
                    }
                }
                Err(error) => self.script_error(line.number, error.to_string()),
            }
        }
        if last_lines {
            tracing::info!("{}: every line has run", self.script_name);
        }
        for command in std::mem::take(&mut self.pending) {
            if let Err(error) = self.execute(command, event_loop) {
                tracing::warn!("{error:#}");
                self.menus.message = Some(format!("{error:#}"));
            }
        }
    }

    fn script_error(&mut self, line: usize, message: String) {
        tracing::warn!("{}:{line}: {message}", self.script_name);
        self.script_errors.push(ScriptError { line, message });
    }

    fn note_screenshot(&mut self, written: anyhow::Result<PathBuf>) {
        match written {
            Ok(path) => {
                tracing::info!("screenshot written to {}", path.display());
                self.screenshots.push(path.display().to_string());
            }
            Err(error) => match self.screenshot_line.take() {
                Some(line) => self.script_error(line, format!("screenshot failed: {error:#}")),
                None => {
                    tracing::warn!("screenshot failed: {error:#}");
                    self.menus.message = Some(format!("screenshot failed: {error:#}"));
                }
            },
        }
    }

    /// Runs one command; an error says what was wrong and changes nothing.
    fn execute(&mut self, command: Command, event_loop: &ActiveEventLoop) -> anyhow::Result<()> {
        match command {
            Command::Control(control) => {
                self.controls.apply(control).map_err(anyhow::Error::msg)?
            }
            Command::Size { measure, value } => {
                let measure = Measure::from_name(&measure).with_context(|| {
                    let names: Vec<&str> = Measure::ALL.iter().map(|m| m.name()).collect();
                    format!(
                        "unknown measure `{measure}`; expected one of: {}",
                        names.join(", ")
                    )
                })?;
                let mut profile = self.motion.profile.clone();
                profile.size = profile
                    .size
                    .with_value(measure, value)
                    .map_err(anyhow::Error::msg)?;
                self.set_profile(profile)?;
            }
            Command::SizeRestore => {
                let mut profile = self.motion.profile.clone();
                profile.size = BodySize::default();
                self.set_profile(profile)?;
            }
            Command::BodyName(name) => {
                let mut profile = self.motion.profile.clone();
                profile.name = name;
                profile.check_plausible().map_err(anyhow::Error::msg)?;
                self.motion.profile = profile;
            }
            Command::BodyLoad(path) => self.set_profile(Profile::load(&path)?)?,
            Command::BodySave(path) => {
                let text = self.motion.profile.to_toml();
                write_file(&path, text.as_bytes(), Existing::Keep)?;
                tracing::info!("body profile saved to {}", path.display());
            }
            Command::PersonLoad(name) => {
                let person = self.library.get(&name)?;
                tracing::info!(
                    "\"{}\" loaded from {}",
                    person.profile.name,
                    person.file.display()
                );
                self.set_profile(person.profile)?;
                self.menus.person_changed(&Person {
                    profile: &self.motion.profile,
                    violations: self.violations,
                });
            }
            Command::PersonSave(replace) => {
                let saved = self.library.save(&self.motion.profile, replace)?;
                let done = match saved {
                    Saved::Created(_) => "kept in the library",
                    Saved::Replaced(_) => "replaced in the library",
                    Saved::Unchanged(_) => "already in the library",
                };
                tracing::info!(
                    "\"{}\" {done}: {}",
                    self.motion.profile.name,
                    saved.file().display()
                );
                self.menus.library_changed();
            }
            Command::PersonRename { old, new } => {
                let person = self.library.rename(&old, &new)?;
                tracing::info!("\"{old}\" renamed \"{}\"", person.profile.name);
                if same_name(&self.motion.profile.name, &old) {
                    self.motion.profile.name = person.profile.name;
                }
                self.menus.library_changed();
            }
            Command::PersonDelete(name) => {
                let trashed = self.library.delete(&name)?;
                tracing::info!("\"{name}\" moved to {}", trashed.display());
                self.menus.library_changed();
            }
            Command::Limit {
                joint,
                axis,
                min,
                max,
            } => {
                let mut limits = self.motion.profile.limits.clone();
                limits.get_mut(joint).axes[axis.index()] = body::Range::new(min, max);
                self.set_limits(limits);
            }
            Command::LimitClamped { joint, clamped } => {
                let mut limits = self.motion.profile.limits.clone();
                limits.get_mut(joint).clamped = clamped;
                self.set_limits(limits);
            }
            Command::LimitsRestore => self.set_limits(JointLimits::default()),
            Command::LimitShow(shown) => self.shown_range = shown,
            Command::DataLoad(path) => {
                let clip = SeedWalk::load(&path)?.to_clip(&file_stem(&path));
                self.set_clip(clip, &path)?;
            }
            Command::ClipLoad(path) => {
                let clip = Clip::load(&path)?;
                self.set_clip(clip, &path)?;
            }
            Command::MotionLoad(path) => {
                self.motion.load_file(&path, self.controls.frames)?;
                self.rewind();
                self.drop_ghost("a new motion");
            }
            Command::GhostLoad(path) => {
                self.ghost = Some(load_ghost(&self.motion, &path, &self.ghost_body)?);
            }
            Command::MarkersLoad(path) => {
                let up = self.args.up.map(Into::into);
                let set = self.marker_set.as_ref();
                self.trial = Some(Trial::load(&path, up, set, &self.motion.body)?);
            }
            Command::Markers(switch) => {
                let trial = self.trial.as_mut().context(NO_TRIAL)?;
                trial.shown = switch.applied_to(trial.shown);
            }
            Command::Look(look) => self.args.look = look,
            Command::Ghost(switch) => {
                let ghost = self.ghost.as_mut().context(NO_GHOST)?;
                ghost.shown = switch.applied_to(ghost.shown);
            }
            Command::GhostBeside(switch) => {
                let ghost = self.ghost.as_mut().context(NO_GHOST)?;
                ghost.beside = switch.applied_to(ghost.beside);
            }
            Command::DeviationColors(switch) => {
                let ghost = self.ghost.as_mut().context(NO_GHOST)?;
                ghost.heat_shown = switch.applied_to(ghost.heat_shown);
            }
            Command::Event(name) => {
                let frame = self.ghost.as_ref().context(NO_GHOST)?.event_frame(&name)?;
                let rate = self.motion.clip.frame_rate;
                let frames = frame as i64 - self.controls.frame as i64;
                self.controls.step(frames, self.cycle_frames(), rate);
            }
            Command::StepFrames(frames) => {
                let rate = self.motion.clip.frame_rate;
                self.controls.step(frames, self.cycle_frames(), rate);
            }
            Command::Seek(seconds) => {
                let rate = self.motion.clip.frame_rate;
                self.controls.seek(seconds, self.cycle_frames(), rate);
            }
            Command::Wait(_) => {}
            Command::Screenshot(path) => {
                // Refused now, by the line or menu that asked, rather than a frame later.
                check_target(&path, Existing::Keep)?;
                self.screenshot_request = Some(path);
                self.screenshot_line = self.running_line;
            }
            Command::Resize { width, height } => {
                let windowed = self.windowed.as_mut().context("no window to resize")?;
                windowed
                    .gpu
                    .check_size(width, height)
                    .with_context(|| format!("resize {width} {height}"))?;
                let size = PhysicalSize::new(width, height);
                if let Some(size) = windowed.window.request_inner_size(size) {
                    windowed.gpu.resize(size.width, size.height);
                }
            }
            Command::Fullscreen(switch) => {
                let windowed = self.windowed.as_ref().context("no window")?;
                let on = match switch {
                    Switch::On => true,
                    Switch::Off => false,
                    Switch::Toggle => windowed.window.fullscreen().is_none(),
                };
                if on {
                    let monitors: Vec<MonitorHandle> = event_loop.available_monitors().collect();
                    let monitor = choose_monitor(&monitors, self.args.monitor.as_deref())?;
                    go_fullscreen(&windowed.window, monitor);
                } else {
                    windowed.window.set_fullscreen(None);
                }
            }
            Command::Quit => event_loop.exit(),
        }
        Ok(())
    }

    fn set_profile(&mut self, profile: Profile) -> anyhow::Result<()> {
        self.motion.set_profile(profile)?;
        self.pairs_shown = self.pairs_shown.min(1);
        self.count_violations();
        if let Some(trial) = &mut self.trial {
            trial.place_on(&self.motion.body);
        }
        // Both swings go on the new body, aligned again.
        if let Some(ghost) = &self.ghost {
            let reloaded = load_ghost(&self.motion, ghost.file(), &self.ghost_body)?;
            self.ghost = Some(reloaded.shown_as(ghost));
        }
        Ok(())
    }

    fn drop_ghost(&mut self, why: &str) {
        if let Some(ghost) = self.ghost.take() {
            tracing::info!("{why}: the ghost {} is put away", ghost.file().display());
        }
    }

    fn set_limits(&mut self, limits: JointLimits) {
        self.motion.profile.limits = limits;
        self.count_violations();
    }

    /// The menu bar's count: keys of the clip where a joint leaves the person's range.
    fn count_violations(&mut self) {
        self.violations = check_limits(&self.motion.clip, &self.motion.profile.limits).len();
    }

    fn set_clip(&mut self, clip: Clip, path: &Path) -> anyhow::Result<()> {
        self.drop_ghost("a new motion");
        let rate = clip.frame_rate.unwrap_or(self.controls.frames);
        crate::motion::check_length(&clip, &path.display().to_string(), rate)?;
        if let Some(gap) = clip.closure_gap() {
            tracing::warn!("{}: {gap}", path.display());
        }
        self.motion.set_clip(clip);
        self.rewind();
        Ok(())
    }

    fn rewind(&mut self) {
        self.controls.frame = 0;
        self.controls.time_s = 0.0;
        self.count_violations();
    }

    /// The motion's length in frames at the rate it plays (one cycle of a loop).
    fn cycle_frames(&self) -> u64 {
        let rate = self.motion.frames_per_second(self.controls.frames);
        self.motion.clip.frame_count(rate, 1)
    }

    fn key(&mut self, key: &winit::keyboard::Key) {
        match shortcut(key, self.modifiers) {
            Some(Shortcut::Command(command)) => self.pending.push(command),
            Some(Shortcut::SizeDialog) => self.menus.open_size_dialog(&Person {
                profile: &self.motion.profile,
                violations: self.violations,
            }),
            None => {}
        }
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.windowed.is_none() && self.error.is_none() {
            if let Err(error) = self.open_window(event_loop) {
                self.fail(event_loop, error);
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(windowed) = self.windowed.as_mut() else {
            return;
        };
        let response = windowed.egui.on_window_event(&windowed.window, &event);
        let consumed = response.consumed;
        // Our own redraw requests (every frame) are no reason to lay the menus out again.
        self.ui_dirty |= response.repaint && event != WindowEvent::RedrawRequested;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => windowed.gpu.resize(size.width, size.height),
            WindowEvent::ModifiersChanged(modifiers) => self.modifiers = modifiers.state(),
            WindowEvent::KeyboardInput { event, .. }
                if event.state == ElementState::Pressed
                    && !consumed
                    && !windowed.egui.egui_ctx().egui_wants_keyboard_input() =>
            {
                self.key(&event.logical_key);
            }
            WindowEvent::RedrawRequested => {
                if let Err(error) = self.frame(event_loop) {
                    self.fail(event_loop, error);
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        if let Some(windowed) = &self.windowed {
            windowed.window.request_redraw();
        }
    }
}

/// Runs egui for this frame: the menus' commands go to `pending`. Also returns when egui wants
/// to be run again without new input (`None`: not until there is some).
fn draw_menus(
    windowed: &mut Windowed,
    menus: &mut Menus,
    controls: &Controls,
    person: &Person<'_>,
    timeline: Timeline,
    beside: Beside,
    pending: &mut Vec<Command>,
) -> (UiFrame, Option<std::time::Duration>) {
    let input = windowed.egui.take_egui_input(&windowed.window);
    let eye_order = if windowed.gpu.eye_stats().timing_source.is_observed() {
        "observed"
    } else {
        "assumed"
    };
    let context = windowed.egui.egui_ctx().clone();
    let output = context.run_ui(input, |ui| {
        pending.extend(menus.show(ui, controls, person, timeline, beside, eye_order))
    });
    windowed
        .egui
        .handle_platform_output(&windowed.window, output.platform_output);
    // egui says "repaint after" with a huge delay when it needs nothing.
    let repaint_after = output
        .viewport_output
        .get(&egui::ViewportId::ROOT)
        .map(|viewport| viewport.repaint_delay)
        .filter(|delay| *delay < std::time::Duration::from_secs(3600));
    let frame = UiFrame {
        primitives: context.tessellate(output.shapes, output.pixels_per_point),
        textures: output.textures_delta,
        pixels_per_point: output.pixels_per_point,
    };
    (frame, repaint_after)
}

/// Borderless fullscreen on `monitor`. The window is also moved and sized to the monitor, so
/// that it covers it even where no window manager acts on the fullscreen request (plain X).
fn go_fullscreen(window: &Window, monitor: Option<MonitorHandle>) {
    if let Some(monitor) = &monitor {
        window.set_outer_position(monitor.position());
        let _ = window.request_inner_size(monitor.size());
        if let Some(hz) = monitor.refresh_rate_millihertz() {
            tracing::info!(
                monitor = monitor.name().unwrap_or_default(),
                refresh_hz = f64::from(hz) / 1000.0,
                "fullscreen"
            );
        }
    }
    window.set_fullscreen(Some(Fullscreen::Borderless(monitor)));
}

/// The monitor called `wanted` (an index from the start-up log, or part of a name), or the
/// first one.
fn choose_monitor(
    monitors: &[MonitorHandle],
    wanted: Option<&str>,
) -> anyhow::Result<Option<MonitorHandle>> {
    let Some(wanted) = wanted else {
        return Ok(monitors.first().cloned());
    };
    let chosen = monitors.iter().enumerate().find(|(index, monitor)| {
        render::index_or_name_matches(wanted, *index, &monitor.name().unwrap_or_default())
    });
    match chosen.map(|(_, monitor)| monitor) {
        Some(monitor) => Ok(Some(monitor.clone())),
        None => {
            let names: Vec<String> = monitors
                .iter()
                .enumerate()
                .map(|(i, m)| format!("{i}: {}", m.name().unwrap_or_default()))
                .collect();
            anyhow::bail!("--monitor `{wanted}` matches none of: {}", names.join(", "))
        }
    }
}

/// Gathers each refresh report as a JSON line, on a thread of its own, until the viewer
/// closes (the file is written then, with the stats).
fn spawn_refresh_log(
    reports: std::sync::mpsc::Receiver<Refresh>,
) -> JoinHandle<anyhow::Result<Vec<u8>>> {
    std::thread::spawn(move || {
        let origin = Instant::now();
        let mut text = Vec::new();
        for Refresh {
            report,
            frame_sequential,
        } in reports
        {
            let line = serde_json::json!({
                "refresh": report.refresh,
                "eye": letter(report.eye).to_string(),
                "seconds": report.at.saturating_duration_since(origin).as_secs_f64(),
                "repeated": report.repeated,
                "observed": report.observed,
                "frame_sequential": frame_sequential,
            });
            writeln!(text, "{line}")?;
        }
        Ok(text)
    })
}

/// The expert's swing in `expert` as a ghost beside the trainee's swing that `motion` plays.
fn load_ghost(motion: &Motion, expert: &Path, expert_body: &Body) -> anyhow::Result<Ghost> {
    let trainee = motion.file().context(
        "a ghost is compared with the trainee's swing: open it first (--motion, File › Open motion)",
    )?;
    Ghost::load(trainee, expert, &motion.body, expert_body)
        .with_context(|| format!("comparing {} with {}", trainee.display(), expert.display()))
}

fn file_stem(path: &Path) -> String {
    path.file_stem()
        .map_or_else(|| "data".into(), |s| s.to_string_lossy().into_owned())
}
