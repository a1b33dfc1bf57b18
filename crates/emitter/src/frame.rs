//! The framed protocol, byte by byte (specified in `docs/emitter.md`):
//!
//! ```text
//! 0xA5 | type | length | payload (length bytes, little-endian fields) | CRC-8
//! ```
//! CRC-8: polynomial 0x07, initial value 0, no reflection, over type, length and payload.

use crate::Eye;

pub const START: u8 = 0xA5;
pub const TYPE_CONFIG: u8 = 0x01;
pub const TYPE_EYE: u8 = 0x02;
pub const TYPE_HOLD: u8 = 0x03;
pub const CONFIG_LENGTH: u8 = 17;
pub const EYE_LENGTH: u8 = 7;
pub const HOLD_LENGTH: u8 = 0;

/// How often a hold is repeated while it lasts, so a receiver that started late learns it.
pub const HOLD_EVERY: std::time::Duration = std::time::Duration::from_millis(500);

/// The emitter's own timing: sent on connect, after the vsync estimate resets, and every
/// [`CONFIG_EVERY`] refreshes so a receiver that missed it catches up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameConfig {
    /// Refresh period in nanoseconds; 0 while unknown.
    pub period_ns: u32,
    pub phase_us: u32,
    /// 0: open until the next refresh, less the dark gap.
    pub open_us: u32,
    pub dark_gap_us: u32,
    /// The receiver opens the other eye's shutter.
    pub swap_eyes: bool,
}

pub const CONFIG_EVERY: u64 = 64;

/// One refresh: the eye on screen (before any swap), sent at the vblank.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameEye {
    pub eye: Eye,
    /// Low 32 bits of the refresh counter.
    pub refresh: u32,
    /// Time from the vblank to the write of this frame, µs (saturates at 65535).
    pub since_vblank_us: u16,
    /// The period estimate rests on enough refreshes to be trusted.
    pub locked: bool,
}

pub fn crc8(bytes: &[u8]) -> u8 {
    bytes.iter().fold(0u8, |crc, &byte| {
        (0..8).fold(crc ^ byte, |crc, _| {
            if crc & 0x80 != 0 {
                (crc << 1) ^ 0x07
            } else {
                crc << 1
            }
        })
    })
}

fn frame(kind: u8, payload: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(payload.len() + 4);
    bytes.push(START);
    bytes.push(kind);
    // Payloads are the two fixed sizes above, far below 256.
    bytes.push(payload.len() as u8);
    bytes.extend_from_slice(payload);
    bytes.push(crc8(&bytes[1..]));
    bytes
}

pub fn encode_config(config: &FrameConfig) -> Vec<u8> {
    let mut payload = Vec::with_capacity(CONFIG_LENGTH as usize);
    for field in [
        config.period_ns,
        config.phase_us,
        config.open_us,
        config.dark_gap_us,
    ] {
        payload.extend_from_slice(&field.to_le_bytes());
    }
    payload.push(u8::from(config.swap_eyes));
    frame(TYPE_CONFIG, &payload)
}

pub fn encode_eye(eye: &FrameEye) -> Vec<u8> {
    let mut payload = Vec::with_capacity(EYE_LENGTH as usize);
    payload.push(u8::from(eye.eye == Eye::Right) | (u8::from(eye.locked) << 1));
    payload.extend_from_slice(&eye.refresh.to_le_bytes());
    payload.extend_from_slice(&eye.since_vblank_us.to_le_bytes());
    frame(TYPE_EYE, &payload)
}

/// Both shutters open until the next refresh frame: the screen shows both eyes at once.
pub fn encode_hold() -> Vec<u8> {
    frame(TYPE_HOLD, &[])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc_matches_the_standard_check_value() {
        // CRC-8 (poly 0x07, init 0) of "123456789" is 0xF4.
        assert_eq!(crc8(b"123456789"), 0xF4);
    }

    #[test]
    fn eye_frame_layout() {
        let bytes = encode_eye(&FrameEye {
            eye: Eye::Right,
            refresh: 0x0102_0304,
            since_vblank_us: 0x0506,
            locked: true,
        });
        assert_eq!(bytes.len(), 11);
        assert_eq!(&bytes[..10], &[0xA5, 0x02, 7, 0b11, 4, 3, 2, 1, 6, 5]);
        assert_eq!(bytes[10], crc8(&bytes[1..10]));
    }

    #[test]
    fn hold_frame_layout() {
        assert_eq!(encode_hold(), [0xA5, 0x03, 0, crc8(&[0x03, 0])]);
    }

    #[test]
    fn config_frame_layout() {
        let bytes = encode_config(&FrameConfig {
            period_ns: 8_333_333,
            phase_us: 500,
            open_us: 0,
            dark_gap_us: 300,
            swap_eyes: true,
        });
        assert_eq!(bytes.len(), 21);
        assert_eq!(&bytes[..3], &[0xA5, 0x01, 17]);
        assert_eq!(&bytes[3..7], &8_333_333u32.to_le_bytes());
        assert_eq!(&bytes[7..11], &500u32.to_le_bytes());
        assert_eq!(&bytes[15..19], &300u32.to_le_bytes());
        assert_eq!(bytes[19], 1);
        assert_eq!(bytes[20], crc8(&bytes[1..20]));
    }
}
