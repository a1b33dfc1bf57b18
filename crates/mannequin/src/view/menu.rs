//! The on-screen menus (the seed's File, Stereo and Human menus, Figures 25–27), the size
//! dialog (Figure 34) and the file prompts, drawn with egui. Every item produces a
//! [`Command`]; the keyboard shortcuts shown here are handled in [`shortcut`].

use body::{Axis, BodySize, Joint, JointLimits, Measure, Profile, Range};
use winit::keyboard::{Key, ModifiersState, NamedKey};

use super::command::{Command, Control, Step, StereoMode, Switch};
use super::controls::{Controls, MAX_SPEED, MIN_SPEED};
use crate::look::Look;
use crate::people::{same_name, Library, Replace};

/// What the menus show about the person.
/// The message box's egui id.
const MESSAGE_WINDOW: &str = "message box";

/// What the menus show about the person.
pub struct Person<'a> {
    pub profile: &'a Profile,
    /// Keys of the current clip at which a joint lies outside this person's limits.
    pub violations: usize,
}

/// The open dialogs, kept between frames.
pub struct Menus {
    library: Library,
    /// The names in the library, read when a dialog opens and after each change to it.
    people: Vec<String>,
    size_dialog: Option<SizeDialog>,
    people_window: Option<PeopleWindow>,
    limits_window: Option<LimitsWindow>,
    /// The joint and axis whose field in the joint limits window has the keyboard (or is being
    /// dragged): the figure shows that range.
    focused: Option<(Joint, Axis)>,
    prompt: Option<FilePrompt>,
    /// The last error to show (a bad file, a bad size), until dismissed.
    pub message: Option<String>,
    /// The body's look, for the Human menu's check mark (the app keeps it current).
    pub look: Look,
}

struct SizeDialog {
    name: String,
    /// The person's name when the dialog opened: OK under it keeps that person's own file.
    original: String,
    /// The size the dialog was opened with: each value is checked on it, in turn.
    size: BodySize,
    fields: Vec<(Measure, String)>,
    /// What is wrong, and the field it is about (the dialog stays open).
    error: Option<(Option<Measure>, String)>,
    /// OK was pressed on the name of another person in the library: replace them?
    confirm_replace: bool,
}

/// Human › Joint limits…: every joint's range per axis and its hard/soft choice, edited live.
struct LimitsWindow {
    /// The values being edited; the person's whenever no field has the keyboard.
    limits: JointLimits,
}

/// Human › People…: the library's people, one chosen to load, rename or delete.
struct PeopleWindow {
    chosen: Option<String>,
    new_name: String,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum FileAction {
    LoadBody,
    SaveBody,
    LoadData,
    LoadClip,
    OpenMotion,
    CompareWith,
    OpenMarkers,
    Screenshot,
}

impl FileAction {
    fn title(self) -> &'static str {
        match self {
            FileAction::LoadBody => "Load body profile",
            FileAction::SaveBody => "Save body profile",
            FileAction::LoadData => "Load data.txt",
            FileAction::LoadClip => "Load clip",
            FileAction::OpenMotion => "Open motion (BVH, clip, data.txt)",
            FileAction::CompareWith => "Compare with (an expert's swing, as a ghost)",
            FileAction::OpenMarkers => "Open markers (TRC, C3D: a trial beside its fit)",
            FileAction::Screenshot => "Screenshot",
        }
    }

    fn command(self, path: &str) -> Command {
        let path = path.trim().into();
        match self {
            FileAction::LoadBody => Command::BodyLoad(path),
            FileAction::SaveBody => Command::BodySave(path),
            FileAction::LoadData => Command::DataLoad(path),
            FileAction::LoadClip => Command::ClipLoad(path),
            FileAction::OpenMotion => Command::MotionLoad(path),
            FileAction::CompareWith => Command::GhostLoad(path),
            FileAction::OpenMarkers => Command::MarkersLoad(path),
            FileAction::Screenshot => Command::Screenshot(path),
        }
    }
}

struct FilePrompt {
    action: FileAction,
    path: String,
}

impl Menus {
    pub fn new(library: Library) -> Menus {
        Menus {
            library,
            look: Look::default(),
            people: Vec::new(),
            size_dialog: None,
            people_window: None,
            limits_window: None,
            focused: None,
            prompt: None,
            message: None,
        }
    }

    /// The range the joint limits window is looking at.
    pub fn focused_range(&self) -> Option<(Joint, Axis)> {
        self.focused
    }

    /// Opens the size dialog filled with the person's current measures.
    pub fn open_size_dialog(&mut self, person: &Person<'_>) {
        self.people = self.library.names();
        let profile = person.profile;
        self.size_dialog = Some(SizeDialog {
            name: profile.name.to_string(),
            original: profile.name.to_string(),
            size: profile.size.clone(),
            fields: Measure::DIALOG
                .iter()
                .map(|&m| (m, format!("{}", profile.size.get(m))))
                .collect(),
            error: None,
            confirm_replace: false,
        });
    }

    /// A person was loaded: an open size dialog shows them.
    pub fn person_changed(&mut self, person: &Person<'_>) {
        if self.size_dialog.is_some() {
            self.open_size_dialog(person);
        }
        self.library_changed();
    }

    /// The library was written to: read its names again.
    pub fn library_changed(&mut self) {
        self.people = self.library.names();
        if let Some(window) = &mut self.people_window {
            if let Some(chosen) = &window.chosen {
                if !self.people.iter().any(|name| name == chosen) {
                    window.chosen = None;
                }
            }
        }
    }

    /// Draws the menu bar and any open dialog; returns the commands chosen this frame.
    /// `eye_order` is how the eye on screen is known (`observed` or `assumed`), shown in
    /// frame-sequential mode.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        controls: &Controls,
        person: &Person<'_>,
        timeline: Timeline,
        beside: Beside,
        eye_order: &str,
    ) -> Vec<Command> {
        let mut commands = Vec::new();
        egui::Panel::top("menu bar").show(ui, |ui| {
            egui::MenuBar::new().ui(ui, |ui| {
                self.file_menu(ui, controls, &mut commands);
                stereo_menu(ui, controls, &mut commands);
                play_menu(ui, controls, timeline, beside.ghost, &mut commands);
                ui.menu_button("Human", |ui| {
                    if item(ui, "Change Size...", "H") {
                        self.open_size_dialog(person);
                    }
                    if item(ui, "Restore Default Size", "Home") {
                        commands.push(Command::SizeRestore);
                    }
                    let skin = self.look == Look::Skin;
                    let other = if skin { Look::Mannequin } else { Look::Skin };
                    toggle(
                        ui,
                        "Smooth skin",
                        "",
                        skin,
                        Command::Look(other),
                        &mut commands,
                    );
                    if item(ui, "Joint limits...", "") {
                        self.limits_window = Some(LimitsWindow {
                            limits: person.profile.limits.clone(),
                        });
                    }
                    if item(ui, "People...", "") {
                        self.people = self.library.names();
                        self.people_window = Some(PeopleWindow {
                            chosen: None,
                            new_name: String::new(),
                        });
                    }
                    if let Some(shown) = beside.markers_shown {
                        ui.separator();
                        toggle(
                            ui,
                            "Markers (measured and model)",
                            "M",
                            shown,
                            Command::Markers(Switch::Toggle),
                            &mut commands,
                        );
                    }
                });
                let mode = controls.effective_mode();
                let eyes = if mode == StereoMode::FrameSequential {
                    format!(" · eye order {eye_order}")
                } else {
                    String::new()
                };
                let violations = match person.violations {
                    1 => "1 limit violation".to_string(),
                    n => format!("{n} limit violations"),
                };
                ui.label(format!(
                    "{} · {mode} · {} frames · {violations}{eyes}",
                    person.profile.name, controls.frames
                ));
            });
        });
        let ctx = ui.ctx().clone();
        self.size_window(&ctx, &mut commands);
        self.people_window(&ctx, &mut commands);
        self.limits_window(&ctx, &person.profile.limits, &mut commands);
        self.prompt_window(&ctx, &mut commands);
        if let Some(message) = self.message.clone() {
            let mut open = true;
            // Its width follows the screen's every frame: a size kept from a moment the window
            // was tiny would keep the message a few letters wide.
            let width = (ctx.content_rect().width() - 40.0).clamp(40.0, 480.0);
            egui::Window::new("Message")
                .id(egui::Id::new(MESSAGE_WINDOW))
                .collapsible(false)
                .resizable(false)
                .min_width(width)
                .max_width(width)
                .open(&mut open)
                .show(&ctx, |ui| ui.label(message));
            if !open {
                self.message = None;
            }
        }
        commands
    }

    fn file_menu(&mut self, ui: &mut egui::Ui, controls: &Controls, commands: &mut Vec<Command>) {
        ui.menu_button("File", |ui| {
            toggle(
                ui,
                "Rotation On",
                "R",
                controls.rotation_on,
                Command::Control(Control::Rotation(Switch::Toggle)),
                commands,
            );
            ui.add_enabled_ui(controls.rotation_on, |ui| {
                push_if(
                    item(ui, "Faster", "]"),
                    Command::Control(Control::RotationSpeed(Step::Up)),
                    commands,
                );
                push_if(
                    item(ui, "Slower", "["),
                    Command::Control(Control::RotationSpeed(Step::Down)),
                    commands,
                );
            });
            ui.separator();
            toggle(
                ui,
                "Animation",
                "A",
                controls.animation_on,
                Command::Control(Control::Animation(Switch::Toggle)),
                commands,
            );
            ui.add_enabled_ui(controls.animation_on, |ui| {
                push_if(
                    item(ui, "More Frames (+2)", "."),
                    Command::Control(Control::Frames(Step::Up)),
                    commands,
                );
                push_if(
                    item(ui, "Fewer Frames (-2)", ","),
                    Command::Control(Control::Frames(Step::Down)),
                    commands,
                );
            });
            ui.separator();
            push_if(
                item(ui, "Zoom In", "Z"),
                Command::Control(Control::Zoom(Step::Up)),
                commands,
            );
            push_if(
                item(ui, "Zoom Out", "X"),
                Command::Control(Control::Zoom(Step::Down)),
                commands,
            );
            ui.separator();
            for action in [
                FileAction::OpenMotion,
                FileAction::CompareWith,
                FileAction::OpenMarkers,
                FileAction::LoadBody,
                FileAction::SaveBody,
                FileAction::LoadData,
                FileAction::LoadClip,
                FileAction::Screenshot,
            ] {
                let shortcut = if action == FileAction::Screenshot {
                    "P"
                } else {
                    ""
                };
                if item(ui, &format!("{}...", action.title()), shortcut) {
                    self.prompt = Some(FilePrompt {
                        action,
                        path: String::new(),
                    });
                }
            }
            ui.separator();
            push_if(item(ui, "Quit", "Esc"), Command::Quit, commands);
        });
    }

    fn size_window(&mut self, ctx: &egui::Context, commands: &mut Vec<Command>) {
        let Some(dialog) = &mut self.size_dialog else {
            return;
        };
        let people = &self.people;
        let mut close = false;
        egui::Window::new("Size")
            .collapsible(false)
            .resizable(false)
            .show(ctx, |ui| {
                egui::Grid::new("size fields")
                    .num_columns(2)
                    .show(ui, |ui| {
                        ui.label("Name");
                        if ui.text_edit_singleline(&mut dialog.name).changed() {
                            dialog.confirm_replace = false;
                        }
                        ui.end_row();
                        if let Some(known) = dialog.other_person(people) {
                            ui.label("");
                            if ui
                                .button(format!("Load \"{known}\" from the library"))
                                .clicked()
                            {
                                commands.push(Command::PersonLoad(known.to_string()));
                            }
                            ui.end_row();
                        }
                        let wrong = dialog.error.as_ref().and_then(|(measure, _)| *measure);
                        for (measure, text) in &mut dialog.fields {
                            if wrong == Some(*measure) {
                                ui.colored_label(egui::Color32::LIGHT_RED, measure.name());
                            } else {
                                ui.label(measure.name());
                            }
                            ui.text_edit_singleline(text);
                            ui.end_row();
                        }
                    });
                if let Some((_, error)) = &dialog.error {
                    ui.colored_label(egui::Color32::LIGHT_RED, error);
                }
                if dialog.confirm_replace {
                    ui.colored_label(
                        egui::Color32::YELLOW,
                        format!(
                            "\"{}\" is another person in the library: replace their file?",
                            dialog.name.trim()
                        ),
                    );
                }
                ui.horizontal(|ui| {
                    let ok = if dialog.confirm_replace {
                        "Replace"
                    } else {
                        "OK"
                    };
                    if ui.button(ok).clicked() {
                        match dialog.commands() {
                            Ok(_)
                                if dialog.other_person(people).is_some()
                                    && !dialog.confirm_replace =>
                            {
                                dialog.confirm_replace = true;
                            }
                            Ok(chosen) => {
                                commands.extend(chosen);
                                // OK keeps the person in the library: under a new name a new
                                // file, under their own or a confirmed name the one they have.
                                commands.push(Command::PersonSave(
                                    if dialog.other_person(people).is_some()
                                        || people.iter().any(|n| same_name(n, &dialog.original))
                                    {
                                        Replace::Confirmed
                                    } else {
                                        Replace::Never
                                    },
                                ));
                                close = true;
                            }
                            Err(error) => dialog.error = Some(error),
                        }
                    }
                    if ui.button("Cancel").clicked() {
                        close = true;
                    }
                });
            });
        if close {
            self.size_dialog = None;
        }
    }

    fn limits_window(
        &mut self,
        ctx: &egui::Context,
        limits: &JointLimits,
        commands: &mut Vec<Command>,
    ) {
        let Some(window) = &mut self.limits_window else {
            self.focused = None;
            return;
        };
        if self.focused.is_none() {
            window.limits = limits.clone();
        }
        let mut focused = None;
        let mut open = true;
        egui::Window::new("Joint limits")
            .collapsible(false)
            .open(&mut open)
            .show(ctx, |ui| {
                ui.label("Degrees. Hard: held inside the range when played; soft: reported.");
                egui::ScrollArea::vertical()
                    .max_height(420.0)
                    .show(ui, |ui| {
                        egui::Grid::new("limit fields")
                            .num_columns(5)
                            .striped(true)
                            .show(ui, |ui| {
                                for heading in ["joint", "axis", "min", "max", "hard"] {
                                    ui.strong(heading);
                                }
                                ui.end_row();
                                for joint in Joint::ALL {
                                    let limit = window.limits.get_mut(joint);
                                    for axis in Axis::ALL {
                                        ui.label(if axis == Axis::X { joint.name() } else { "" });
                                        ui.label(axis.name());
                                        let range = &mut limit.axes[axis.index()];
                                        if range_fields(ui, range) {
                                            focused = Some((joint, axis));
                                        }
                                        if *range != limits.get(joint).range(axis) {
                                            commands.push(Command::Limit {
                                                joint,
                                                axis,
                                                min: range.min,
                                                max: range.max,
                                            });
                                        }
                                        if axis == Axis::X {
                                            if ui.checkbox(&mut limit.clamped, "").changed() {
                                                commands.push(Command::LimitClamped {
                                                    joint,
                                                    clamped: limit.clamped,
                                                });
                                            }
                                        } else {
                                            ui.label("");
                                        }
                                        ui.end_row();
                                    }
                                }
                            });
                    });
                ui.horizontal(|ui| {
                    if ui.button("Restore defaults").clicked() {
                        commands.push(Command::LimitsRestore);
                    }
                    if ui.button("Save with the person").clicked() {
                        commands.push(Command::PersonSave(Replace::Confirmed));
                    }
                });
            });
        self.focused = focused;
        if !open {
            self.limits_window = None;
            self.focused = None;
        }
    }

    fn people_window(&mut self, ctx: &egui::Context, commands: &mut Vec<Command>) {
        let Some(window) = &mut self.people_window else {
            return;
        };
        let mut open = true;
        egui::Window::new("People")
            .collapsible(false)
            .open(&mut open)
            .show(ctx, |ui| {
                ui.label(format!("Library: {}", self.library.dir().display()));
                if self.people.is_empty() {
                    ui.label("Nobody yet: OK in Human › Change Size… keeps a person here.");
                }
                egui::ScrollArea::vertical()
                    .max_height(240.0)
                    .show(ui, |ui| {
                        for name in &self.people {
                            let chosen = window.chosen.as_ref() == Some(name);
                            if ui.selectable_label(chosen, name).clicked() {
                                window.chosen = Some(name.clone());
                                window.new_name = name.clone();
                            }
                        }
                    });
                let Some(chosen) = window.chosen.clone() else {
                    return;
                };
                ui.separator();
                ui.horizontal(|ui| {
                    if ui.button("Load").clicked() {
                        commands.push(Command::PersonLoad(chosen.clone()));
                    }
                    if ui.button("Delete (to the trash)").clicked() {
                        commands.push(Command::PersonDelete(chosen.clone()));
                    }
                });
                ui.horizontal(|ui| {
                    ui.label("New name:");
                    ui.text_edit_singleline(&mut window.new_name);
                    let new = window.new_name.trim();
                    if ui
                        .add_enabled(
                            !new.is_empty() && new != chosen,
                            egui::Button::new("Rename"),
                        )
                        .clicked()
                    {
                        commands.push(Command::PersonRename {
                            old: chosen.clone(),
                            new: new.to_string(),
                        });
                        window.chosen = Some(new.to_string());
                    }
                });
            });
        if !open {
            self.people_window = None;
        }
    }

    fn prompt_window(&mut self, ctx: &egui::Context, commands: &mut Vec<Command>) {
        let Some(prompt) = &mut self.prompt else {
            return;
        };
        let mut close = false;
        egui::Window::new(prompt.action.title())
            .collapsible(false)
            .show(ctx, |ui| {
                ui.label("File:");
                let field = ui.text_edit_singleline(&mut prompt.path);
                let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                ui.horizontal(|ui| {
                    if (ui.button("OK").clicked() || entered) && !prompt.path.trim().is_empty() {
                        commands.push(prompt.action.command(&prompt.path));
                        close = true;
                    }
                    if ui.button("Cancel").clicked() {
                        close = true;
                    }
                });
            });
        if close {
            self.prompt = None;
        }
    }
}

impl SizeDialog {
    /// The library's name for what is typed, when it is someone other than the person
    /// being sized.
    fn other_person<'a>(&self, people: &'a [String]) -> Option<&'a str> {
        if same_name(&self.name, &self.original) {
            return None;
        }
        people
            .iter()
            .find(|known| same_name(known, &self.name))
            .map(String::as_str)
    }

    /// The dialog's values as commands, or what is wrong with them and the field it is about
    /// (nothing is applied then). Each value is checked in turn on the size the dialog opened
    /// with, as the commands will run, so an implausible one is named with its range.
    fn commands(&self) -> Result<Vec<Command>, (Option<Measure>, String)> {
        let name = self.name.trim();
        body::profile::check_name(name).map_err(|message| (None, format!("Name: {message}")))?;
        let mut commands = vec![Command::BodyName(name.to_string())];
        let mut size = self.size.clone();
        for (measure, text) in &self.fields {
            let wrong = |message: String| (Some(*measure), message);
            let value = text
                .trim()
                .parse::<f32>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| {
                    wrong(format!(
                        "{}: expected a positive number, got `{}`",
                        measure.name(),
                        text.trim()
                    ))
                })?;
            size = size.with_value(*measure, value).map_err(wrong)?;
            commands.push(Command::Size {
                measure: measure.name().to_string(),
                value,
            });
        }
        Ok(commands)
    }
}

fn stereo_menu(ui: &mut egui::Ui, controls: &Controls, commands: &mut Vec<Command>) {
    ui.menu_button("Stereo", |ui| {
        toggle(
            ui,
            "Stereo On",
            "S",
            controls.stereo_on,
            Command::Control(Control::Stereo(Switch::Toggle)),
            commands,
        );
        ui.add_enabled_ui(controls.stereo_on, |ui| {
            for (mode, key) in [
                (StereoMode::FrameSequential, "1"),
                (StereoMode::Anaglyph, "2"),
                (StereoMode::SideBySide, "3"),
            ] {
                let chosen = controls.stereo_mode == mode;
                // ☑/☐ as for the switches: egui's built-in fonts have no filled radio glyph.
                let label = format!("{} {}", if chosen { "☑" } else { "☐" }, mode.name());
                push_if(
                    item(ui, &label, key),
                    Command::Control(Control::StereoMode(mode)),
                    commands,
                );
            }
            ui.separator();
            push_if(
                item(ui, "Magnitude +", "Up"),
                Command::Control(Control::Magnitude(Step::Up)),
                commands,
            );
            push_if(
                item(ui, "Magnitude -", "Down"),
                Command::Control(Control::Magnitude(Step::Down)),
                commands,
            );
            push_if(
                item(ui, "Balance +", "Right"),
                Command::Control(Control::Balance(Step::Up)),
                commands,
            );
            push_if(
                item(ui, "Balance -", "Left"),
                Command::Control(Control::Balance(Step::Down)),
                commands,
            );
            toggle(
                ui,
                "Swap Eyes",
                "E",
                controls.swap_eyes,
                Command::Control(Control::SwapEyes),
                commands,
            );
        });
        ui.separator();
        push_if(
            item(ui, "Fullscreen", "F11"),
            Command::Fullscreen(Switch::Toggle),
            commands,
        );
    });
}

/// The min and max of one range, each kept within -360…360 and on its side of the other;
/// true while either has the keyboard or is being dragged.
fn range_fields(ui: &mut egui::Ui, range: &mut Range) -> bool {
    let (min, max) = (range.min, range.max);
    let low = ui.add(
        egui::DragValue::new(&mut range.min)
            .range(-360.0..=max)
            .speed(1.0),
    );
    let high = ui.add(
        egui::DragValue::new(&mut range.max)
            .range(min..=360.0)
            .speed(1.0),
    );
    [low, high]
        .iter()
        .any(|field| field.has_focus() || field.dragged())
}

/// A menu item with its shortcut; closes the menu when clicked.
/// Where playback stands, for the time slider.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timeline {
    pub position_s: f64,
    pub duration_s: f64,
}

/// What is drawn beside the body, when loaded: the menus show its switches.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Beside {
    pub ghost: Option<GhostMenu>,
    /// Whether a marker trial's markers are shown.
    pub markers_shown: Option<bool>,
}

/// The expert's ghost, when one is loaded: what the Play menu shows of it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GhostMenu {
    pub shown: bool,
    pub heat_shown: bool,
    pub beside: bool,
}

/// Play/pause, stepping frame by frame, the speed and the time slider (the seed's SkillTec:
/// "replay the scene one frame at a time"), and with a ghost the swing's events.
fn play_menu(
    ui: &mut egui::Ui,
    controls: &Controls,
    timeline: Timeline,
    ghost: Option<GhostMenu>,
    commands: &mut Vec<Command>,
) {
    ui.menu_button("Play", |ui| {
        toggle(
            ui,
            "Playing",
            "Space",
            controls.animation_on,
            Command::Control(Control::Animation(Switch::Toggle)),
            commands,
        );
        push_if(
            item(ui, "Step Back", "B"),
            Command::StepFrames(-1),
            commands,
        );
        push_if(
            item(ui, "Step Forward", "N"),
            Command::StepFrames(1),
            commands,
        );
        ui.separator();
        let mut speed = controls.speed;
        let slider = egui::Slider::new(&mut speed, MIN_SPEED..=MAX_SPEED)
            .text("speed")
            .suffix("×");
        if ui.add(slider).changed() {
            commands.push(Command::Control(Control::Speed(speed)));
        }
        let mut position = timeline.position_s;
        let slider = egui::Slider::new(&mut position, 0.0..=timeline.duration_s.max(0.0))
            .text("time")
            .suffix(" s");
        if ui.add(slider).changed() {
            commands.push(Command::Seek(position));
        }
        if let Some(ghost) = ghost {
            ui.separator();
            toggle(
                ui,
                "Expert ghost",
                "G",
                ghost.shown,
                Command::Ghost(Switch::Toggle),
                commands,
            );
            toggle(
                ui,
                "Ghost beside",
                "",
                ghost.beside,
                Command::GhostBeside(Switch::Toggle),
                commands,
            );
            toggle(
                ui,
                "Colour by deviation",
                "D",
                ghost.heat_shown,
                Command::DeviationColors(Switch::Toggle),
                commands,
            );
            ui.menu_button("Go to event", |ui| {
                for event in swing::EVENT_NAMES {
                    push_if(
                        item(ui, &event.replace('_', " "), ""),
                        Command::Event(event.to_string()),
                        commands,
                    );
                }
            });
        }
    });
}

fn item(ui: &mut egui::Ui, label: &str, shortcut: &str) -> bool {
    let clicked = ui
        .add(egui::Button::new(label).shortcut_text(shortcut))
        .clicked();
    if clicked {
        ui.close();
    }
    clicked
}

/// A checked menu item (the seed's menus used check marks).
fn toggle(
    ui: &mut egui::Ui,
    label: &str,
    shortcut: &str,
    on: bool,
    command: Command,
    commands: &mut Vec<Command>,
) {
    let label = format!("{} {label}", if on { "☑" } else { "☐" });
    push_if(item(ui, &label, shortcut), command, commands);
}

fn push_if(clicked: bool, command: Command, commands: &mut Vec<Command>) {
    if clicked {
        commands.push(command);
    }
}

/// What a key press means, or `None` (the menus' shortcut column, in one place).
pub enum Shortcut {
    Command(Command),
    SizeDialog,
}

/// The keyboard shortcuts shown in the menus.
pub fn shortcut(key: &Key, modifiers: ModifiersState) -> Option<Shortcut> {
    if modifiers.control_key() || modifiers.alt_key() || modifiers.super_key() {
        return None;
    }
    let command = match key {
        Key::Named(NamedKey::Escape) => Command::Quit,
        Key::Named(NamedKey::F11) => Command::Fullscreen(Switch::Toggle),
        Key::Named(NamedKey::ArrowUp) => Command::Control(Control::Magnitude(Step::Up)),
        Key::Named(NamedKey::ArrowDown) => Command::Control(Control::Magnitude(Step::Down)),
        Key::Named(NamedKey::ArrowRight) => Command::Control(Control::Balance(Step::Up)),
        Key::Named(NamedKey::ArrowLeft) => Command::Control(Control::Balance(Step::Down)),
        Key::Named(NamedKey::Home) => Command::SizeRestore,
        Key::Named(NamedKey::Space) => Command::Control(Control::Animation(Switch::Toggle)),
        Key::Character(text) => match text.to_lowercase().as_str() {
            "r" => Command::Control(Control::Rotation(Switch::Toggle)),
            "]" => Command::Control(Control::RotationSpeed(Step::Up)),
            "[" => Command::Control(Control::RotationSpeed(Step::Down)),
            "a" => Command::Control(Control::Animation(Switch::Toggle)),
            "b" => Command::StepFrames(-1),
            "n" => Command::StepFrames(1),
            "." => Command::Control(Control::Frames(Step::Up)),
            "," => Command::Control(Control::Frames(Step::Down)),
            "z" => Command::Control(Control::Zoom(Step::Up)),
            "x" => Command::Control(Control::Zoom(Step::Down)),
            "s" => Command::Control(Control::Stereo(Switch::Toggle)),
            "1" => Command::Control(Control::StereoMode(StereoMode::FrameSequential)),
            "2" => Command::Control(Control::StereoMode(StereoMode::Anaglyph)),
            "3" => Command::Control(Control::StereoMode(StereoMode::SideBySide)),
            "4" => Command::Control(Control::StereoMode(StereoMode::Mono)),
            "e" => Command::Control(Control::SwapEyes),
            "g" => Command::Ghost(Switch::Toggle),
            "m" => Command::Markers(Switch::Toggle),
            "d" => Command::DeviationColors(Switch::Toggle),
            "p" => Command::Screenshot(next_screenshot_name().into()),
            "h" => return Some(Shortcut::SizeDialog),
            _ => return None,
        },
        _ => return None,
    };
    Some(Shortcut::Command(command))
}

/// `mannequin-1.png`, `mannequin-2.png`, … in the working directory, never overwriting.
fn next_screenshot_name() -> String {
    (1..)
        .map(|n| format!("mannequin-{n}.png"))
        .find(|name| !std::path::Path::new(name).exists())
        .unwrap_or_else(|| "mannequin.png".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_size_dialog_gives_every_measure_and_the_name_or_an_error() {
        let profile = Profile::default();
        let dir = tempfile::tempdir().unwrap();
        let mut menus = Menus::new(Library::at(dir.path()));
        menus.open_size_dialog(&Person {
            profile: &profile,
            violations: 0,
        });
        let dialog = menus.size_dialog.as_mut().unwrap();
        let commands = dialog.commands().unwrap();
        assert_eq!(commands.len(), 1 + Measure::DIALOG.len());
        assert_eq!(commands[0], Command::BodyName("Human Model".into()));
        assert!(commands.contains(&Command::Size {
            measure: "torso_height".into(),
            value: 0.8
        }));
        dialog.fields[0].1 = "tall".into();
        let (field, error) = dialog.commands().unwrap_err();
        assert_eq!(field, Some(Measure::TorsoHeight));
        assert!(
            error.contains("torso_height") && error.contains("tall"),
            "{error}"
        );
    }

    #[test]
    fn an_implausible_size_names_the_measure_changed_and_its_range() {
        let profile = Profile::default();
        let dir = tempfile::tempdir().unwrap();
        let mut menus = Menus::new(Library::at(dir.path()));
        menus.open_size_dialog(&Person {
            profile: &profile,
            violations: 0,
        });
        let dialog = menus.size_dialog.as_mut().unwrap();
        dialog.fields[0].1 = "50".into();
        let (field, error) = dialog.commands().unwrap_err();
        assert_eq!(field, Some(Measure::TorsoHeight), "{error}");
        assert!(
            error.starts_with("torso_height = 50 is out of range") && error.contains("may be from"),
            "{error}"
        );
        dialog.name = " ".into();
        assert_eq!(
            dialog.commands().unwrap_err().0,
            None,
            "the name is wrong first"
        );
    }

    #[test]
    fn a_message_opened_on_a_tiny_window_widens_with_the_window() {
        let dir = tempfile::tempdir().unwrap();
        let ctx = egui::Context::default();
        let mut menus = Menus::new(Library::at(dir.path()));
        menus.message = Some("clip.toml:3:9: expected a number of degrees, found `ten`".into());
        let profile = Profile::default();
        let person = Person {
            profile: &profile,
            violations: 0,
        };
        let controls = Controls::new(StereoMode::Anaglyph);
        for (width, height) in [(1.0, 1.0), (1280.0, 720.0)] {
            for _ in 0..3 {
                let input = egui::RawInput {
                    screen_rect: Some(egui::Rect::from_min_size(
                        egui::Pos2::ZERO,
                        egui::vec2(width, height),
                    )),
                    ..Default::default()
                };
                let mut output = ctx.run_ui(input, |ui| {
                    let timeline = Timeline {
                        position_s: 0.0,
                        duration_s: 8.0,
                    };
                    menus.show(
                        ui,
                        &controls,
                        &person,
                        timeline,
                        Beside::default(),
                        "assumed",
                    );
                });
                // No renderer here to take the font texture.
                output.textures_delta.clear();
            }
        }
        let rect = ctx
            .memory(|m| m.area_rect(egui::Id::new(MESSAGE_WINDOW)))
            .expect("the message window is shown");
        assert!(
            rect.width() > 300.0,
            "the message box is {} wide",
            rect.width()
        );
    }

    #[test]
    fn shortcuts_match_the_menus() {
        let none = ModifiersState::empty();
        assert!(matches!(
            shortcut(&Key::Character("r".into()), none),
            Some(Shortcut::Command(Command::Control(Control::Rotation(
                Switch::Toggle
            ))))
        ));
        assert!(matches!(
            shortcut(&Key::Character("2".into()), none),
            Some(Shortcut::Command(Command::Control(Control::StereoMode(
                StereoMode::Anaglyph
            ))))
        ));
        assert!(matches!(
            shortcut(&Key::Character("h".into()), none),
            Some(Shortcut::SizeDialog)
        ));
        assert!(matches!(
            shortcut(&Key::Character("M".into()), none),
            Some(Shortcut::Command(Command::Markers(Switch::Toggle)))
        ));
        assert!(shortcut(&Key::Character("r".into()), ModifiersState::CONTROL).is_none());
        assert!(shortcut(&Key::Character("q".into()), none).is_none());
    }
}
