//! The reference receiver of the emitter's framed protocol (`docs/emitter.md`), written from
//! the specification: what an emitter that keeps its own time does with the bytes.
//!
//! Frames: `0xA5 | type | length | payload | CRC-8` (polynomial 0x07, initial 0, over type,
//! length and payload; fields little-endian). The decoder resynchronises on the next 0xA5
//! after a bad length or CRC.

const START: u8 = 0xA5;
const CONFIG: u8 = 0x01;
const EYE: u8 = 0x02;
const HOLD: u8 = 0x03;
const CONFIG_LENGTH: usize = 17;
const EYE_LENGTH: usize = 7;
const HOLD_LENGTH: usize = 0;

/// The emitter's timing, as the driver last sent it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Timing {
    /// Nanoseconds; 0 while the driver does not know the period yet.
    pub period_ns: u32,
    pub phase_us: u32,
    /// 0: open until the next refresh, less the dark gap.
    pub open_us: u32,
    pub dark_gap_us: u32,
    pub swap_eyes: bool,
}

/// One refresh: the eye on screen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Refresh {
    /// The eye on screen is the right one (else the left).
    pub right: bool,
    /// The driver's period estimate is settled.
    pub locked: bool,
    pub refresh: u32,
    /// µs from the vblank to the frame's write.
    pub since_vblank_us: u16,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Frame {
    Timing(Timing),
    Refresh(Refresh),
    /// Both shutters open, the own clock stopped, until the next refresh frame.
    Hold,
}

/// Turns a byte stream into frames, byte by byte or in any chunks.
#[derive(Debug, Default)]
pub struct Decoder {
    pending: Vec<u8>,
    /// Frames dropped for a bad checksum.
    pub crc_errors: u64,
    /// Bytes skipped while looking for a frame start.
    pub skipped_bytes: u64,
}

pub fn crc8(bytes: &[u8]) -> u8 {
    let mut crc = 0u8;
    for &byte in bytes {
        crc ^= byte;
        for _ in 0..8 {
            crc = if crc & 0x80 != 0 {
                (crc << 1) ^ 0x07
            } else {
                crc << 1
            };
        }
    }
    crc
}

impl Decoder {
    pub fn new() -> Self {
        Decoder::default()
    }

    /// Feeds bytes in; returns the frames they completed.
    pub fn push(&mut self, bytes: &[u8]) -> Vec<Frame> {
        self.pending.extend_from_slice(bytes);
        let mut frames = Vec::new();
        loop {
            let Some(start) = self.pending.iter().position(|&b| b == START) else {
                self.skipped_bytes += self.pending.len() as u64;
                self.pending.clear();
                return frames;
            };
            self.skipped_bytes += start as u64;
            self.pending.drain(..start);
            if self.pending.len() < 3 {
                return frames;
            }
            let length = match (self.pending[1], self.pending[2] as usize) {
                (CONFIG, CONFIG_LENGTH) => CONFIG_LENGTH,
                (EYE, EYE_LENGTH) => EYE_LENGTH,
                (HOLD, HOLD_LENGTH) => HOLD_LENGTH,
                _ => {
                    self.skip_start();
                    continue;
                }
            };
            if self.pending.len() < length + 4 {
                return frames;
            }
            if crc8(&self.pending[1..length + 3]) != self.pending[length + 3] {
                self.crc_errors += 1;
                self.skip_start();
                continue;
            }
            frames.push(parse(self.pending[1], &self.pending[3..length + 3]));
            self.pending.drain(..length + 4);
        }
    }

    fn skip_start(&mut self) {
        self.pending.remove(0);
        self.skipped_bytes += 1;
    }
}

fn parse(kind: u8, payload: &[u8]) -> Frame {
    let word = |at: usize| {
        u32::from_le_bytes([
            payload[at],
            payload[at + 1],
            payload[at + 2],
            payload[at + 3],
        ])
    };
    if kind == HOLD {
        return Frame::Hold;
    }
    if kind == CONFIG {
        Frame::Timing(Timing {
            period_ns: word(0),
            phase_us: word(4),
            open_us: word(8),
            dark_gap_us: word(12),
            swap_eyes: payload[16] & 1 != 0,
        })
    } else {
        Frame::Refresh(Refresh {
            right: payload[0] & 1 != 0,
            locked: payload[0] & 2 != 0,
            refresh: word(1),
            since_vblank_us: u16::from_le_bytes([payload[5], payload[6]]),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An eye frame written out by hand from the specification.
    const RIGHT_42: [u8; 11] = [0xA5, 0x02, 0x07, 0x03, 42, 0, 0, 0, 0x10, 0x00, 0];

    fn with_crc(mut frame: Vec<u8>) -> Vec<u8> {
        let last = frame.len() - 1;
        frame[last] = crc8(&frame[1..last]);
        frame
    }

    #[test]
    fn decodes_a_hand_written_eye_frame_fed_byte_by_byte() {
        let bytes = with_crc(RIGHT_42.to_vec());
        let mut decoder = Decoder::new();
        let mut frames = Vec::new();
        for byte in &bytes {
            frames.extend(decoder.push(&[*byte]));
        }
        assert_eq!(
            frames,
            [Frame::Refresh(Refresh {
                right: true,
                locked: true,
                refresh: 42,
                since_vblank_us: 16
            })]
        );
    }

    #[test]
    fn decodes_a_timing_frame() {
        let mut bytes = vec![0xA5, 0x01, 17];
        for value in [8_333_333u32, 500, 2080, 300] {
            bytes.extend(value.to_le_bytes());
        }
        bytes.extend([1, 0]);
        let frames = Decoder::new().push(&with_crc(bytes));
        assert_eq!(
            frames,
            [Frame::Timing(Timing {
                period_ns: 8_333_333,
                phase_us: 500,
                open_us: 2080,
                dark_gap_us: 300,
                swap_eyes: true
            })]
        );
    }

    #[test]
    fn decodes_a_hold_frame() {
        let frames = Decoder::new().push(&with_crc(vec![0xA5, 0x03, 0x00, 0]));
        assert_eq!(frames, [Frame::Hold]);
    }

    #[test]
    fn resynchronises_after_garbage_and_a_corrupt_frame() {
        let good = with_crc(RIGHT_42.to_vec());
        let mut corrupt = good.clone();
        corrupt[4] ^= 0xFF;
        let mut stream = vec![0x00, 0xA5, 0x33, 0x12];
        stream.extend(&corrupt);
        stream.extend(&good);
        let mut decoder = Decoder::new();
        let frames = decoder.push(&stream);
        assert_eq!(frames.len(), 1);
        assert_eq!(decoder.crc_errors, 1);
        assert!(decoder.skipped_bytes >= 4);
    }
}
