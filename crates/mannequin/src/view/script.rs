//! `--script FILE`: one command a line, run as frames are presented. A bad line is reported with
//! its line number and skipped; the viewer goes on.

use super::command::{Command, ParseError};

/// A script line: its number (from 1) and what it says.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    pub number: usize,
    pub command: Result<Command, ParseError>,
}

/// A parsed script being run.
#[derive(Debug, Default)]
pub struct Script {
    lines: Vec<Line>,
    next: usize,
    /// Frames still to present before the next line runs.
    waiting: u32,
}

impl Script {
    /// Blank lines and lines starting with `#` are skipped.
    pub fn parse(text: &str) -> Script {
        let lines = text
            .lines()
            .enumerate()
            .filter(|(_, line)| {
                let line = line.trim();
                !line.is_empty() && !line.starts_with('#')
            })
            .map(|(index, line)| Line {
                number: index + 1,
                command: Command::parse(line),
            })
            .collect();
        Script {
            lines,
            next: 0,
            waiting: 0,
        }
    }

    /// Call once per presented frame.
    pub fn frame_presented(&mut self) {
        self.waiting = self.waiting.saturating_sub(1);
    }

    /// The lines to run now: up to and including the next `wait` or `screenshot`, or none
    /// while waiting. A screenshot shows the next frame, before the lines after it run.
    pub fn due(&mut self) -> Vec<Line> {
        let mut due = Vec::new();
        while self.waiting == 0 {
            let Some(line) = self.lines.get(self.next).cloned() else {
                break;
            };
            self.next += 1;
            match line.command {
                Ok(Command::Wait(frames)) => self.waiting = frames,
                Ok(Command::Screenshot(_)) => self.waiting = 1,
                _ => {}
            }
            due.push(line);
        }
        due
    }

    /// Every line has run and the last wait is over.
    pub fn finished(&self) -> bool {
        self.next >= self.lines.len() && self.waiting == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::command::{Control, Step, Switch};

    #[test]
    fn lines_run_in_order_and_wait_counts_frames() {
        let mut script = Script::parse("rotation on\n\n# comment\nwait 2\nzoom in\n");
        let first: Vec<usize> = script.due().iter().map(|l| l.number).collect();
        assert_eq!(first, vec![1, 4]);
        script.frame_presented();
        assert!(script.due().is_empty());
        assert!(!script.finished());
        script.frame_presented();
        let next = script.due();
        assert_eq!(next.len(), 1);
        assert_eq!(next[0].number, 5);
        assert_eq!(
            next[0].command,
            Ok(Command::Control(Control::Zoom(Step::Up)))
        );
        assert!(script.finished());
    }

    #[test]
    fn a_screenshot_is_taken_before_the_next_lines_run() {
        let mut script = Script::parse("screenshot a.png\nsize torso_height 1.2\n");
        assert_eq!(script.due().len(), 1);
        assert!(
            script.due().is_empty(),
            "the next line waits for the screenshot's frame"
        );
        script.frame_presented();
        assert_eq!(script.due()[0].number, 2);
    }

    #[test]
    fn a_bad_line_keeps_its_number_and_the_rest_still_runs() {
        let mut script = Script::parse("rotation on\nfly to the moon\nwait x\nanimation off\n");
        let lines = script.due();
        assert_eq!(lines.len(), 4);
        assert_eq!(
            lines[0].command,
            Ok(Command::Control(Control::Rotation(Switch::On)))
        );
        assert_eq!(lines[1].number, 2);
        assert!(matches!(lines[1].command, Err(ParseError::Unknown(_))));
        assert_eq!(lines[2].number, 3);
        assert!(lines[2].command.is_err());
        assert_eq!(
            lines[3].command,
            Ok(Command::Control(Control::Animation(Switch::Off)))
        );
        assert!(script.finished());
    }
}
