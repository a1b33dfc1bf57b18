//! What the driver is told: port, protocol, timing parameters and the vsync source.

use std::fmt;
use std::path::PathBuf;
use std::str::FromStr;
use std::time::Duration;

use crate::EmitterError;

/// Everything [`crate::Driver::start`] needs. [`Config::new`] fills in the defaults.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    /// The serial port, ideally a stable `/dev/serial/by-id/…` link: reconnects reopen this path.
    pub port: PathBuf,
    /// Baud rate (matters for `bytes` and `framed`; modem lines ignore it).
    pub baud: u32,
    pub protocol: Protocol,
    pub timing: Timing,
    pub vsync: VsyncSource,
    /// Simulated vsync only: the simulated presenter misses every n-th refresh, so the previous
    /// image (and eye) stays on screen for it. `None`: it never misses.
    pub miss_every: Option<u64>,
    /// The longest one write may take before it is abandoned (counted as a write timeout);
    /// see [`Config::write_budget`].
    pub write_timeout: Duration,
    /// How long before a toggle the timing thread stops sleeping and spins.
    pub spin_margin: Duration,
    /// Try to give the timing thread real-time priority (SCHED_FIFO).
    pub realtime: bool,
}

impl Config {
    pub fn new(port: impl Into<PathBuf>, protocol: Protocol) -> Config {
        Config {
            port: port.into(),
            baud: 115_200,
            protocol,
            timing: Timing::default(),
            vsync: VsyncSource::Presenter,
            miss_every: None,
            write_timeout: Duration::from_millis(4),
            spin_margin: Duration::from_micros(500),
            realtime: true,
        }
    }

    /// The time one write may take: `write_timeout`, but never more than half a refresh of a
    /// known rate, so a stuck port cannot hold the timing thread past the next refresh.
    pub fn write_budget(&self) -> Duration {
        match self.vsync {
            VsyncSource::Simulated { hz } => {
                self.write_timeout.min(Duration::from_secs_f64(0.5 / hz))
            }
            VsyncSource::Presenter => self.write_timeout,
        }
    }

    /// Checks the settings that can be wrong before anything is opened.
    pub fn validate(&self) -> Result<(), EmitterError> {
        let invalid = |message: String| Err(EmitterError::InvalidConfig(message));
        if self.baud == 0 {
            return invalid("baud rate 0: expected a positive rate such as 115200".into());
        }
        if let Protocol::Bytes(bytes) = &self.protocol {
            if bytes.left == bytes.right {
                return invalid(format!(
                    "left and right bytes are both 0x{:02X}: the emitter could not tell the eyes apart",
                    bytes.left
                ));
            }
        }
        if self.timing.open_time == Some(Duration::ZERO) {
            return invalid("open time 0: the shutters would never open".into());
        }
        // A setting the protocol cannot act on is refused, not ignored.
        if matches!(self.protocol, Protocol::Vesa(_) | Protocol::Bytes(_)) {
            let unused = [
                ("open time", self.timing.open_time.is_some()),
                ("dark gap", !self.timing.dark_gap.is_zero()),
            ];
            if let Some((what, _)) = unused.iter().find(|(_, given)| *given) {
                return invalid(format!(
                    "the {} protocol has no {what}: {}",
                    self.protocol.name(),
                    match self.protocol {
                        Protocol::Bytes(_) => "the emitter times its shutters itself",
                        _ => "its one line has no level with both shutters closed",
                    }
                ));
            }
        }
        // The longest refresh there is: the slowest rate accepted.
        let mut period = Duration::from_secs(1);
        if let VsyncSource::Simulated { hz } = self.vsync {
            if !(hz.is_finite() && (1.0..=1000.0).contains(&hz)) {
                return invalid(format!(
                    "simulated refresh rate {hz} Hz: expected 1 to 1000 Hz"
                ));
            }
            period = Duration::from_secs_f64(1.0 / hz);
        }
        for (what, value) in [
            ("phase offset", Some(self.timing.phase_offset)),
            ("open time", self.timing.open_time),
            ("dark gap", Some(self.timing.dark_gap)),
        ] {
            if let Some(value) = value.filter(|v| *v >= period) {
                return invalid(format!(
                    "{what} {} µs is not shorter than the refresh period {} µs",
                    value.as_micros(),
                    period.as_micros()
                ));
            }
        }
        if self.miss_every.is_some_and(|n| n < 2) {
            return invalid("miss-every must be at least 2 (1 would miss every refresh)".into());
        }
        if self.write_timeout.is_zero() {
            return invalid("write timeout 0: every write would time out".into());
        }
        Ok(())
    }
}

/// When, relative to the vertical blank, the shutters open and close.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Timing {
    /// Delay from the vblank to the shutter change (shutter response, serial latency).
    pub phase_offset: Duration,
    /// How long a shutter stays open each refresh; `None`: until the next refresh (less the dark gap).
    pub open_time: Option<Duration>,
    /// Both shutters closed for this long before the next eye opens (cuts crosstalk).
    pub dark_gap: Duration,
    /// Open the other eye's shutter (for glasses or wiring that are the wrong way round).
    pub swap_eyes: bool,
}

/// Where the driver learns when each refresh starts and which eye it shows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum VsyncSource {
    /// The presenter's [`crate::VsyncReport`]s, sent through [`crate::Reporter::report`].
    Presenter,
    /// A clock of the driver's own at `hz`, eyes alternating (the glasses' test; no display).
    Simulated { hz: f64 },
}

impl FromStr for VsyncSource {
    type Err = String;

    /// `presenter` or `simulated:HZ`.
    fn from_str(text: &str) -> Result<Self, String> {
        if text == "presenter" {
            return Ok(VsyncSource::Presenter);
        }
        let hz = text.strip_prefix("simulated:").ok_or_else(|| {
            format!("vsync source `{text}`: expected `simulated:HZ` or `presenter`")
        })?;
        match hz.parse::<f64>() {
            Ok(hz) if hz.is_finite() && (1.0..=1000.0).contains(&hz) => {
                Ok(VsyncSource::Simulated { hz })
            }
            _ => Err(format!(
                "simulated refresh rate `{hz}`: expected a number of Hz from 1 to 1000"
            )),
        }
    }
}

/// How the eye reaches the emitter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Protocol {
    /// Modem-control glasses: the DTR and RTS lines are the shutter signal.
    Lines(LinesProtocol),
    /// One line, one level per eye (VESA 3-pin semantics).
    Vesa(VesaProtocol),
    /// A microcontroller emitter: one byte per refresh naming the eye on screen.
    Bytes(BytesProtocol),
    /// Our framed protocol for emitters that keep their own time (see `docs/emitter.md`).
    Framed,
}

impl Protocol {
    /// The protocol called `name` (`lines`, `vesa`, `bytes`, `framed`) with its default settings.
    pub fn from_name(name: &str) -> Result<Protocol, EmitterError> {
        match name {
            "lines" => Ok(Protocol::Lines(LinesProtocol::default())),
            "vesa" => Ok(Protocol::Vesa(VesaProtocol::default())),
            "bytes" => Ok(Protocol::Bytes(BytesProtocol::default())),
            "framed" => Ok(Protocol::Framed),
            other => Err(EmitterError::InvalidConfig(format!(
                "protocol `{other}`: expected lines, vesa, bytes or framed"
            ))),
        }
    }

    pub fn name(&self) -> &'static str {
        match self {
            Protocol::Lines(_) => "lines",
            Protocol::Vesa(_) => "vesa",
            Protocol::Bytes(_) => "bytes",
            Protocol::Framed => "framed",
        }
    }
}

/// The levels of the two modem-control output lines (`true` = asserted).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ModemLines {
    pub dtr: bool,
    pub rts: bool,
}

impl FromStr for ModemLines {
    type Err = String;

    /// `dtr+rts`, `dtr`, `rts` or `none`: the lines asserted.
    fn from_str(text: &str) -> Result<Self, String> {
        if text == "none" {
            return Ok(ModemLines::default());
        }
        let mut lines = ModemLines::default();
        for name in text.split('+') {
            match name.parse::<Line>()? {
                Line::Dtr => lines.dtr = true,
                Line::Rts => lines.rts = true,
            }
        }
        Ok(lines)
    }
}

impl fmt::Display for ModemLines {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match (self.dtr, self.rts) {
            (true, true) => "dtr+rts",
            (true, false) => "dtr",
            (false, true) => "rts",
            (false, false) => "none",
        })
    }
}

/// One modem-control output line.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Line {
    Dtr,
    Rts,
}

impl FromStr for Line {
    type Err = String;

    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "dtr" => Ok(Line::Dtr),
            "rts" => Ok(Line::Rts),
            other => Err(format!("modem line `{other}`: expected dtr or rts")),
        }
    }
}

/// Line levels for each state. The default is MEKA's convention: left = DTR+RTS,
/// right = DTR only, both off when idle. Inverting the polarity is a matter of listing
/// the complementary lines.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LinesProtocol {
    pub left: ModemLines,
    pub right: ModemLines,
    /// Before the first refresh, during the dark gap / after the open time, and after stopping.
    pub idle: ModemLines,
    /// Both shutters open: held while the screen shows both eyes at once (not frame-sequential).
    pub open: ModemLines,
}

impl Default for LinesProtocol {
    fn default() -> Self {
        LinesProtocol {
            left: ModemLines {
                dtr: true,
                rts: true,
            },
            right: ModemLines {
                dtr: true,
                rts: false,
            },
            idle: ModemLines::default(),
            // DTR powers these emitters; unpowered LCD shutters are clear.
            open: ModemLines::default(),
        }
    }
}

impl LinesProtocol {
    pub fn levels(&self, eye: crate::Eye) -> ModemLines {
        match eye {
            crate::Eye::Left => self.left,
            crate::Eye::Right => self.right,
        }
    }
}

/// One line carries the eye; the other line is held asserted while the driver runs
/// (it powers most adapters) and both drop when it stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VesaProtocol {
    pub line: Line,
    /// `true` (the VESA default): the line is high for the left eye.
    pub left_high: bool,
}

impl Default for VesaProtocol {
    fn default() -> Self {
        VesaProtocol {
            line: Line::Rts,
            left_high: true,
        }
    }
}

impl VesaProtocol {
    pub fn levels(&self, eye: crate::Eye) -> ModemLines {
        let high = (eye == crate::Eye::Left) == self.left_high;
        match self.line {
            Line::Dtr => ModemLines {
                dtr: high,
                rts: true,
            },
            Line::Rts => ModemLines {
                dtr: true,
                rts: high,
            },
        }
    }
}

/// The byte sent for each eye. Default `L` (0x4C) and `R` (0x52).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BytesProtocol {
    pub left: u8,
    pub right: u8,
}

impl Default for BytesProtocol {
    fn default() -> Self {
        BytesProtocol {
            left: b'L',
            right: b'R',
        }
    }
}

impl BytesProtocol {
    pub fn byte(&self, eye: crate::Eye) -> u8 {
        match eye {
            crate::Eye::Left => self.left,
            crate::Eye::Right => self.right,
        }
    }
}

/// A byte value written as `0x4C`, `76`, or a single ASCII character such as `L`.
pub fn parse_byte(text: &str) -> Result<u8, String> {
    let parsed = if let Some(hex) = text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        u8::from_str_radix(hex, 16).ok()
    } else if text.len() == 1 && !text.as_bytes()[0].is_ascii_digit() {
        Some(text.as_bytes()[0])
    } else {
        text.parse::<u8>().ok()
    };
    parsed.ok_or_else(|| {
        format!("byte value `{text}`: expected 0x00 to 0xFF, 0 to 255, or one ASCII character")
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Eye;

    #[test]
    fn parses_line_sets() {
        let both: ModemLines = "dtr+rts".parse().unwrap();
        assert_eq!(
            both,
            ModemLines {
                dtr: true,
                rts: true
            }
        );
        assert_eq!("rts+dtr".parse::<ModemLines>().unwrap(), both);
        assert_eq!("none".parse::<ModemLines>().unwrap(), ModemLines::default());
        assert!("cts".parse::<ModemLines>().unwrap_err().contains("`cts`"));
    }

    #[test]
    fn parses_byte_values() {
        assert_eq!(parse_byte("0x4C"), Ok(0x4C));
        assert_eq!(parse_byte("82"), Ok(82));
        assert_eq!(parse_byte("L"), Ok(b'L'));
        assert!(parse_byte("0x1FF").is_err());
        assert!(parse_byte("256").is_err());
        assert!(parse_byte("LR").is_err());
    }

    #[test]
    fn parses_vsync_sources() {
        assert_eq!(
            "simulated:120".parse::<VsyncSource>(),
            Ok(VsyncSource::Simulated { hz: 120.0 })
        );
        assert_eq!(
            "presenter".parse::<VsyncSource>(),
            Ok(VsyncSource::Presenter)
        );
        assert!("simulated:0".parse::<VsyncSource>().is_err());
        assert!("simulated:fast".parse::<VsyncSource>().is_err());
        assert!("vblank".parse::<VsyncSource>().is_err());
    }

    #[test]
    fn meka_and_vesa_levels() {
        let meka = LinesProtocol::default();
        assert_eq!(
            meka.levels(Eye::Left),
            ModemLines {
                dtr: true,
                rts: true
            }
        );
        assert_eq!(
            meka.levels(Eye::Right),
            ModemLines {
                dtr: true,
                rts: false
            }
        );
        let vesa = VesaProtocol::default();
        assert!(vesa.levels(Eye::Left).rts && !vesa.levels(Eye::Right).rts);
        let inverted = VesaProtocol {
            line: Line::Dtr,
            left_high: false,
        };
        assert!(!inverted.levels(Eye::Left).dtr && inverted.levels(Eye::Right).dtr);
        assert!(
            inverted.levels(Eye::Left).rts,
            "the other line powers the adapter"
        );
    }

    #[test]
    fn rejects_bad_settings() {
        let mut config = Config::new(
            "/dev/null",
            Protocol::Bytes(BytesProtocol { left: 1, right: 1 }),
        );
        assert!(config.validate().unwrap_err().to_string().contains("0x01"));
        config.protocol = Protocol::Framed;
        config.vsync = VsyncSource::Simulated { hz: 120.0 };
        config.timing.dark_gap = Duration::from_millis(9);
        assert!(config
            .validate()
            .unwrap_err()
            .to_string()
            .contains("dark gap"));
        config.timing.dark_gap = Duration::ZERO;
        assert!(config.validate().is_ok());
        config.timing.phase_offset = Duration::from_secs(100);
        let error = config.validate().unwrap_err().to_string();
        assert!(
            error.contains(
                "phase offset 100000000 µs is not shorter than the refresh period 8333 µs"
            ),
            "{error}"
        );
        config.vsync = VsyncSource::Presenter;
        assert!(config.validate().is_err(), "no refresh lasts 100 s");
        config.timing.phase_offset = Duration::ZERO;
        config.timing.open_time = Some(Duration::from_micros(500));
        assert!(config.validate().is_ok());
        config.protocol = Protocol::Bytes(BytesProtocol::default());
        let error = config.validate().unwrap_err().to_string();
        assert!(
            error.contains("the bytes protocol has no open time"),
            "{error}"
        );
        config.protocol = Protocol::Vesa(VesaProtocol::default());
        config.timing.open_time = None;
        config.timing.dark_gap = Duration::from_micros(300);
        let error = config.validate().unwrap_err().to_string();
        assert!(
            error.contains("the vesa protocol has no dark gap"),
            "{error}"
        );
    }
}
