//! The on-screen menus (the seed's File, Stereo and Human menus, Figures 25–27), the size
//! dialog (Figure 34) and the file prompts, drawn with egui. Every item produces a
//! [`Command`]; the keyboard shortcuts shown here are handled in [`shortcut`].

use body::{BodySize, Measure};
use winit::keyboard::{Key, ModifiersState, NamedKey};

use super::command::{Command, Control, Step, StereoMode, Switch};
use super::controls::{Controls, MAX_SPEED, MIN_SPEED};

/// What the menus show about the person.
pub struct Person<'a> {
    pub name: &'a str,
    pub size: &'a BodySize,
}

/// The open dialogs, kept between frames.
#[derive(Default)]
pub struct Menus {
    size_dialog: Option<SizeDialog>,
    prompt: Option<FilePrompt>,
    /// The last error to show (a bad file, a bad size), until dismissed.
    pub message: Option<String>,
}

struct SizeDialog {
    name: String,
    fields: Vec<(Measure, String)>,
    error: Option<String>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum FileAction {
    LoadBody,
    SaveBody,
    LoadData,
    LoadClip,
    OpenMotion,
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
            FileAction::Screenshot => Command::Screenshot(path),
        }
    }
}

struct FilePrompt {
    action: FileAction,
    path: String,
}

impl Menus {
    /// Opens the size dialog filled with the person's current measures.
    pub fn open_size_dialog(&mut self, person: &Person<'_>) {
        self.size_dialog = Some(SizeDialog {
            name: person.name.to_string(),
            fields: Measure::DIALOG
                .iter()
                .map(|&m| (m, format!("{}", person.size.get(m))))
                .collect(),
            error: None,
        });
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
        eye_order: &str,
    ) -> Vec<Command> {
        let mut commands = Vec::new();
        egui::Panel::top("menu bar").show(ui, |ui| {
            egui::MenuBar::new().ui(ui, |ui| {
                self.file_menu(ui, controls, &mut commands);
                stereo_menu(ui, controls, &mut commands);
                play_menu(ui, controls, timeline, &mut commands);
                ui.menu_button("Human", |ui| {
                    if item(ui, "Change Size...", "H") {
                        self.open_size_dialog(person);
                    }
                    if item(ui, "Restore Default Size", "Home") {
                        commands.push(Command::SizeRestore);
                    }
                });
                let mode = controls.effective_mode();
                let eyes = if mode == StereoMode::FrameSequential {
                    format!(" · eye order {eye_order}")
                } else {
                    String::new()
                };
                ui.label(format!(
                    "{} · {mode} · {} frames{eyes}",
                    person.name, controls.frames
                ));
            });
        });
        let ctx = ui.ctx().clone();
        self.size_window(&ctx, &mut commands);
        self.prompt_window(&ctx, &mut commands);
        if let Some(message) = self.message.clone() {
            let mut open = true;
            egui::Window::new("Message")
                .collapsible(false)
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
        let mut close = false;
        egui::Window::new("Size")
            .collapsible(false)
            .resizable(false)
            .show(ctx, |ui| {
                egui::Grid::new("size fields")
                    .num_columns(2)
                    .show(ui, |ui| {
                        ui.label("Name");
                        ui.text_edit_singleline(&mut dialog.name);
                        ui.end_row();
                        for (measure, text) in &mut dialog.fields {
                            ui.label(measure.name());
                            ui.text_edit_singleline(text);
                            ui.end_row();
                        }
                    });
                if let Some(error) = &dialog.error {
                    ui.colored_label(egui::Color32::LIGHT_RED, error);
                }
                ui.horizontal(|ui| {
                    if ui.button("OK").clicked() {
                        match dialog.commands() {
                            Ok(chosen) => {
                                commands.extend(chosen);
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
    /// The dialog's values as commands, or what is wrong with them (nothing is applied then).
    fn commands(&self) -> Result<Vec<Command>, String> {
        let name = self.name.trim();
        if name.is_empty() {
            return Err("the name must not be empty".into());
        }
        let mut commands = vec![Command::BodyName(name.to_string())];
        for (measure, text) in &self.fields {
            let value = text
                .trim()
                .parse::<f32>()
                .ok()
                .filter(|v| v.is_finite() && *v > 0.0)
                .ok_or_else(|| {
                    format!(
                        "{}: expected a positive number, got `{}`",
                        measure.name(),
                        text.trim()
                    )
                })?;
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

/// A menu item with its shortcut; closes the menu when clicked.
/// Where playback stands, for the time slider.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timeline {
    pub position_s: f64,
    pub duration_s: f64,
}

/// Play/pause, stepping frame by frame, the speed and the time slider (the seed's SkillTec:
/// "replay the scene one frame at a time").
fn play_menu(
    ui: &mut egui::Ui,
    controls: &Controls,
    timeline: Timeline,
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
        let size = BodySize::default();
        let mut menus = Menus::default();
        menus.open_size_dialog(&Person {
            name: "Human Model",
            size: &size,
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
        let error = dialog.commands().unwrap_err();
        assert!(
            error.contains("torso_height") && error.contains("tall"),
            "{error}"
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
        assert!(shortcut(&Key::Character("r".into()), ModifiersState::CONTROL).is_none());
        assert!(shortcut(&Key::Character("q".into()), none).is_none());
    }
}
