//! Turns "show this eye" and "close the shutters" into what each protocol puts on the wire.

use std::io;
use std::time::{Duration, Instant};

use crate::config::{ModemLines, Protocol, Timing};
use crate::frame::{self, FrameConfig, FrameEye};
use crate::serial::SerialLink;
use crate::Eye;

/// One refresh to put on the wire.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Show {
    /// The eye on screen (before swap-eyes).
    pub eye: Eye,
    pub refresh: u64,
    pub vblank: Instant,
    pub period: Option<Duration>,
    pub locked: bool,
}

pub(crate) struct Output {
    protocol: Protocol,
    timing: Timing,
    /// The line levels last set on this link; `None` when unknown (just opened).
    dtr: Option<bool>,
    rts: Option<bool>,
    config_due: bool,
    refreshes_since_config: u64,
}

impl Output {
    pub(crate) fn new(protocol: Protocol, timing: Timing) -> Self {
        Output {
            protocol,
            timing,
            dtr: None,
            rts: None,
            config_due: true,
            refreshes_since_config: 0,
        }
    }

    pub(crate) fn protocol_name(&self) -> &'static str {
        self.protocol.name()
    }

    /// Puts a freshly opened link in its idle state.
    pub(crate) fn setup(&mut self, link: &mut dyn SerialLink) -> io::Result<()> {
        self.dtr = None;
        self.rts = None;
        self.config_due = true;
        self.idle(link)
    }

    /// How long after the vblank the protocol acts: the framed emitter applies the phase itself.
    pub(crate) fn show_delay(&self) -> Duration {
        match self.protocol {
            Protocol::Framed => Duration::ZERO,
            _ => self.timing.phase_offset,
        }
    }

    /// How long the shutter stays open each refresh, when it closes before the next one.
    /// Only the modem lines have a closed state to show.
    pub(crate) fn open_window(&self, period: Option<Duration>) -> Option<Duration> {
        if !matches!(self.protocol, Protocol::Lines(_)) {
            return None;
        }
        let until_next = period.map(|period| period.saturating_sub(self.timing.dark_gap));
        let window = match (self.timing.open_time, until_next) {
            (Some(open), Some(limit)) => open.min(limit),
            (Some(open), None) => open,
            (None, Some(limit)) => limit,
            (None, None) => return None,
        };
        // A window reaching the next refresh is no window: the next eye takes over.
        period
            .is_none_or(|period| window < period)
            .then_some(window)
    }

    /// The framed emitter must hear its timing again (the estimate reset).
    pub(crate) fn timing_changed(&mut self) {
        self.config_due = true;
    }

    pub(crate) fn show(&mut self, link: &mut dyn SerialLink, show: &Show) -> io::Result<()> {
        let shutter = show.eye.swapped_if(self.timing.swap_eyes);
        match self.protocol {
            Protocol::Lines(lines) => self.set_lines(link, lines.levels(shutter)),
            Protocol::Vesa(vesa) => self.set_lines(link, vesa.levels(shutter)),
            Protocol::Bytes(bytes) => link.write(&[bytes.byte(shutter)]),
            Protocol::Framed => self.send_frames(link, show),
        }
    }

    /// Closes both shutters (the end of the open time, the dark gap).
    pub(crate) fn close(&mut self, link: &mut dyn SerialLink) -> io::Result<()> {
        match self.protocol {
            Protocol::Lines(lines) => self.set_lines(link, lines.idle),
            _ => Ok(()),
        }
    }

    /// The screen shows both eyes at once: both shutters open where the protocol can say so
    /// (`lines`: its open levels; `framed`: a hold frame), otherwise quiet so the glasses clear
    /// (`vesa`: both lines drop, unpowering the adapter; `bytes`: no byte). The next refresh
    /// resumes; the framed emitter hears its timing again first.
    pub(crate) fn hold(&mut self, link: &mut dyn SerialLink) -> io::Result<()> {
        self.config_due = true;
        match self.protocol {
            Protocol::Lines(lines) => self.set_lines(link, lines.open),
            Protocol::Vesa(_) => self.set_lines(link, ModemLines::default()),
            Protocol::Bytes(_) => Ok(()),
            Protocol::Framed => link.write(&frame::encode_hold()),
        }
    }

    /// How often a hold is said again while it lasts: only frames can be missed by a receiver.
    pub(crate) fn hold_repeat(&self) -> Option<Duration> {
        matches!(self.protocol, Protocol::Framed).then_some(frame::HOLD_EVERY)
    }

    /// The state to leave the port in: idle lines.
    pub(crate) fn idle(&mut self, link: &mut dyn SerialLink) -> io::Result<()> {
        match self.protocol {
            Protocol::Lines(lines) => self.set_lines(link, lines.idle),
            Protocol::Vesa(_) => self.set_lines(link, ModemLines::default()),
            Protocol::Bytes(_) | Protocol::Framed => Ok(()),
        }
    }

    fn send_frames(&mut self, link: &mut dyn SerialLink, show: &Show) -> io::Result<()> {
        let mut bytes = Vec::with_capacity(32);
        let send_config = self.config_due || self.refreshes_since_config + 1 >= frame::CONFIG_EVERY;
        if send_config {
            bytes.extend(frame::encode_config(&self.frame_config(show.period)));
        }
        let since_vblank = Instant::now().saturating_duration_since(show.vblank);
        bytes.extend(frame::encode_eye(&FrameEye {
            eye: show.eye,
            refresh: show.refresh as u32,
            since_vblank_us: since_vblank.as_micros().min(u16::MAX as u128) as u16,
            locked: show.locked,
        }));
        link.write(&bytes)?;
        if send_config {
            self.config_due = false;
            self.refreshes_since_config = 0;
        } else {
            self.refreshes_since_config += 1;
        }
        Ok(())
    }

    fn frame_config(&self, period: Option<Duration>) -> FrameConfig {
        let micros = |duration: Duration| duration.as_micros().min(u32::MAX as u128) as u32;
        FrameConfig {
            period_ns: period.map_or(0, |p| p.as_nanos().min(u32::MAX as u128) as u32),
            phase_us: micros(self.timing.phase_offset),
            open_us: self.timing.open_time.map_or(0, micros),
            dark_gap_us: micros(self.timing.dark_gap),
            swap_eyes: self.timing.swap_eyes,
        }
    }

    /// Changes only the lines whose level differs, so each recorded change is a real one.
    /// When both change, the order is chosen so the moment between the two ioctls never shows
    /// the other eye (idle to left under MEKA passes through RTS alone, not DTR alone = right).
    fn set_lines(&mut self, link: &mut dyn SerialLink, levels: ModemLines) -> io::Result<()> {
        let dtr_first_passes = ModemLines {
            dtr: levels.dtr,
            rts: self.rts.unwrap_or(!levels.rts),
        };
        if self.shows_an_eye(dtr_first_passes) && dtr_first_passes != levels {
            self.set_rts(link, levels.rts)?;
            self.set_dtr(link, levels.dtr)
        } else {
            self.set_dtr(link, levels.dtr)?;
            self.set_rts(link, levels.rts)
        }
    }

    fn shows_an_eye(&self, levels: ModemLines) -> bool {
        let eyes = [Eye::Left, Eye::Right];
        match self.protocol {
            Protocol::Lines(lines) => eyes.iter().any(|&eye| lines.levels(eye) == levels),
            Protocol::Vesa(vesa) => eyes.iter().any(|&eye| vesa.levels(eye) == levels),
            Protocol::Bytes(_) | Protocol::Framed => false,
        }
    }

    fn set_dtr(&mut self, link: &mut dyn SerialLink, level: bool) -> io::Result<()> {
        if self.dtr != Some(level) {
            link.set_dtr(level)?;
            self.dtr = Some(level);
        }
        Ok(())
    }

    fn set_rts(&mut self, link: &mut dyn SerialLink, level: bool) -> io::Result<()> {
        if self.rts != Some(level) {
            link.set_rts(level)?;
            self.rts = Some(level);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::LinesProtocol;
    use crate::recording::{LinkEvent, Recording};
    use crate::serial::Connect;

    fn show(eye: Eye) -> Show {
        Show {
            eye,
            refresh: 0,
            vblank: Instant::now(),
            period: None,
            locked: false,
        }
    }

    #[test]
    fn meka_changes_never_pass_through_the_other_eye() {
        let recording = Recording::new();
        let mut link = recording.connector("/dev/recorded").connect().unwrap();
        let mut output = Output::new(Protocol::Lines(LinesProtocol::default()), Timing::default());
        output.setup(&mut *link).unwrap();
        output.show(&mut *link, &show(Eye::Left)).unwrap();
        output.show(&mut *link, &show(Eye::Right)).unwrap();
        output.close(&mut *link).unwrap();
        output.show(&mut *link, &show(Eye::Left)).unwrap();
        output.close(&mut *link).unwrap();
        let events: Vec<LinkEvent> = recording.events().into_iter().map(|e| e.event).collect();
        use LinkEvent::{Dtr, Rts};
        assert_eq!(
            events,
            [
                LinkEvent::Opened,
                Dtr(false),
                Rts(false),
                // Idle to left: RTS first (RTS alone is no eye; DTR alone would be right).
                Rts(true),
                Dtr(true),
                // Left to right: one line.
                Rts(false),
                // Right to idle.
                Dtr(false),
                Rts(true),
                Dtr(true),
                // Left to idle: DTR first (RTS alone again, never DTR alone).
                Dtr(false),
                Rts(false),
            ]
        );
    }
}
