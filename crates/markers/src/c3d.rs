//! C3D, the binary format of optical labs (c3d.org): 512-byte blocks; a header block; a
//! parameter section of groups and parameters (POINT:USED, SCALE, RATE, LABELS, UNITS,
//! ANALOG:USED…); then per frame every point as x, y, z and a residual word, as int16 times
//! POINT:SCALE or as float32 (a negative scale), followed by the frame's analog samples. Three
//! processor formats: Intel (little-endian IEEE), DEC (little-endian integers, VAX floats) and
//! SGI/MIPS (big-endian IEEE). A negative residual marks a point not seen. Labs are Z-up, so
//! that is the default.
//!
//! Only what markers need is read (points, not analog channels or force plates). The `c3dio`
//! crate was the first choice; its 0.8 refuses the Vicon sample in our fixtures (a parameter
//! size check), so the few pages of the format needed here are our own.

use crate::data::{checked_point, unit_scale, MarkerError, Markers, UpAxis};
use std::path::Path;

const BLOCK: usize = 512;
/// The key of the parameter section, the file's second byte.
const KEY: u8 = 0x50;

pub fn looks_like_c3d(bytes: &[u8]) -> bool {
    bytes.len() >= BLOCK && bytes[1] == KEY
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Processor {
    Intel,
    Dec,
    Sgi,
}

impl Processor {
    fn i16(self, b: [u8; 2]) -> i16 {
        match self {
            Processor::Sgi => i16::from_be_bytes(b),
            _ => i16::from_le_bytes(b),
        }
    }

    fn f32(self, b: [u8; 4]) -> f32 {
        match self {
            Processor::Intel => f32::from_le_bytes(b),
            Processor::Sgi => f32::from_be_bytes(b),
            // A VAX F-float: 16-bit words swapped against IEEE, exponent bias 128 with the
            // binary point before the hidden bit: the same bits read as IEEE are 4× too large.
            Processor::Dec => {
                if b[1] & 0x7f == 0 && b[0] & 0x80 == 0 {
                    0.0
                } else {
                    f32::from_le_bytes([b[2], b[3], b[0], b[1]]) / 4.0
                }
            }
        }
    }
}

/// One parameter's value as stored: its type, dimensions and raw bytes.
struct Parameter<'a> {
    kind: i8,
    dimensions: Vec<usize>,
    data: &'a [u8],
}

/// The reader's view of a file: its bytes, its name for messages and its processor.
struct File<'a> {
    bytes: &'a [u8],
    path: &'a Path,
    processor: Processor,
}

impl<'a> File<'a> {
    fn error(&self, message: String) -> MarkerError {
        MarkerError::NotMarkers {
            path: self.path.to_path_buf(),
            message,
        }
    }

    fn slice(&self, at: usize, len: usize, what: &str) -> Result<&'a [u8], MarkerError> {
        self.bytes.get(at..at.saturating_add(len)).ok_or_else(|| {
            self.error(format!(
                "the file ends at byte {} inside {what} (bytes {at}..{}), expected it whole",
                self.bytes.len(),
                at.saturating_add(len)
            ))
        })
    }

    fn word(&self, at: usize, what: &str) -> Result<i16, MarkerError> {
        let b = self.slice(at, 2, what)?;
        Ok(self.processor.i16([b[0], b[1]]))
    }

    fn float(&self, at: usize, what: &str) -> Result<f32, MarkerError> {
        let b = self.slice(at, 4, what)?;
        Ok(self.processor.f32([b[0], b[1], b[2], b[3]]))
    }
}

/// The parameters as `(GROUP, NAME)` in upper case, in file order.
fn parameters<'a>(
    file: &File<'a>,
    start: usize,
) -> Result<Vec<(String, String, Parameter<'a>)>, MarkerError> {
    let blocks = usize::from(file.slice(start + 2, 1, "the parameter header")?[0]);
    let end = (start + blocks * BLOCK).min(file.bytes.len());
    // Group ids widened: a group record's id is the negated id, and −(−128) overflows an i8.
    let mut groups: Vec<(i16, String)> = Vec::new();
    let mut found = Vec::new();
    let mut at = start + 4;
    // Every record moves `at` forward by at least its own header, so the walk ends.
    while at + 2 <= end {
        let head = file.slice(at, 2, "a parameter record")?;
        let name_length = usize::from((head[0] as i8).unsigned_abs());
        let id = head[1] as i8;
        if name_length == 0 || id == 0 {
            break;
        }
        let name = String::from_utf8_lossy(file.slice(at + 2, name_length, "a parameter name")?)
            .trim()
            .to_ascii_uppercase();
        let offset_at = at + 2 + name_length;
        let next = file.word(offset_at, "a parameter record's link")? as u16 as usize;
        let body = offset_at + 2;
        if id < 0 {
            groups.push((-i16::from(id), name));
        } else {
            let header = file.slice(body, 2, "a parameter's type")?;
            let kind = header[0] as i8;
            let count = usize::from(header[1]);
            let dimensions: Vec<usize> = file
                .slice(body + 2, count, "a parameter's dimensions")?
                .iter()
                .map(|&d| usize::from(d))
                .collect();
            // Up to 255 dimensions of up to 255 each: the product can overflow; such a size
            // is past the end of any file anyway.
            let size = dimensions
                .iter()
                .try_fold(usize::from(kind.unsigned_abs()), |a, &d| a.checked_mul(d))
                .unwrap_or(usize::MAX);
            let data = file.slice(body + 2 + count, size, &format!("parameter {name}"))?;
            found.push((
                id,
                name,
                Parameter {
                    kind,
                    dimensions,
                    data,
                },
            ));
        }
        if next == 0 {
            break;
        }
        at = offset_at + next;
    }
    Ok(found
        .into_iter()
        .map(|(id, name, p)| {
            let group = groups
                .iter()
                .find(|(g, _)| *g == i16::from(id))
                .map_or_else(String::new, |(_, n)| n.clone());
            (group, name, p)
        })
        .collect())
}

/// Parameter values by group and name.
struct Parameters<'a> {
    list: Vec<(String, String, Parameter<'a>)>,
    processor: Processor,
}

impl<'a> Parameters<'a> {
    fn get(&self, group: &str, name: &str) -> Option<&Parameter<'a>> {
        self.list
            .iter()
            .find(|(g, n, _)| g == group && n == name)
            .map(|(_, _, p)| p)
    }

    fn number(&self, group: &str, name: &str) -> Option<f64> {
        let p = self.get(group, name)?;
        let processor = self.processor;
        match p.kind {
            1 => p.data.first().map(|&b| f64::from(b)),
            2 => p
                .data
                .get(..2)
                .map(|b| f64::from(processor.i16([b[0], b[1]]) as u16)),
            4 => p
                .data
                .get(..4)
                .map(|b| f64::from(processor.f32([b[0], b[1], b[2], b[3]]))),
            _ => None,
        }
    }

    /// A char array's strings: its first dimension is each string's length.
    fn strings(&self, group: &str, name: &str) -> Vec<String> {
        let Some(p) = self.get(group, name).filter(|p| p.kind == -1) else {
            return Vec::new();
        };
        let width = p.dimensions.first().copied().unwrap_or(0).max(1);
        p.data
            .chunks(width)
            .map(|c| {
                String::from_utf8_lossy(c)
                    .trim_matches(|ch: char| ch == '\0' || ch.is_whitespace())
                    .to_string()
            })
            .collect()
    }
}

pub fn parse(bytes: &[u8], path: &Path, up: Option<UpAxis>) -> Result<Markers, MarkerError> {
    let up = up.unwrap_or(UpAxis::Z);
    let mut file = File {
        bytes,
        path,
        processor: Processor::Intel,
    };
    if !looks_like_c3d(bytes) {
        return Err(file.error("expected a C3D file (byte 2 is 0x50) or a TRC file".into()));
    }
    let start = usize::from(bytes[0]).saturating_sub(1) * BLOCK;
    file.processor = match file.slice(start + 3, 1, "the parameter header")?[0] {
        84 => Processor::Intel,
        85 => Processor::Dec,
        86 => Processor::Sgi,
        other => {
            return Err(file.error(format!(
                "processor type {other} in the parameter header, expected 84 (Intel), 85 (DEC) \
                 or 86 (SGI/MIPS)"
            )))
        }
    };
    let parameters = Parameters {
        list: parameters(&file, start)?,
        processor: file.processor,
    };
    let header_points = file.word(2, "the header")? as u16 as usize;
    let analog_per_frame = file.word(4, "the header")? as u16 as usize;
    let first_frame = file.word(6, "the header")? as u16 as usize;
    let last_frame = file.word(8, "the header")? as u16 as usize;
    let header_scale = file.float(12, "the header")?;
    let data_block = file.word(16, "the header")? as u16 as usize;
    let header_rate = file.float(20, "the header")?;
    let points = parameters
        .number("POINT", "USED")
        .map_or(header_points, |n| n as usize);
    let scale = parameters
        .number("POINT", "SCALE")
        .map_or(f64::from(header_scale), |s| s);
    let rate = parameters
        .number("POINT", "RATE")
        .unwrap_or(f64::from(header_rate));
    let data_start = parameters
        .number("POINT", "DATA_START")
        .map_or(data_block, |b| b as usize)
        .saturating_sub(1)
        .saturating_mul(BLOCK);
    if !(rate.is_finite() && rate > 0.0) {
        return Err(file.error(format!(
            "POINT:RATE is {rate}, expected frames per second above 0"
        )));
    }
    if !scale.is_finite() || scale == 0.0 {
        return Err(file.error(format!(
            "POINT:SCALE is {scale}, expected a number other than 0"
        )));
    }
    if points == 0 || points > usize::from(u16::MAX) {
        return Err(file.error(format!(
            "POINT:USED is {points}, expected 1 to {} markers",
            u16::MAX
        )));
    }
    let units = parameters.strings("POINT", "UNITS");
    let units = units.first().map_or("mm", String::as_str);
    let metres = unit_scale(units)
        .ok_or_else(|| file.error(format!("POINT:UNITS is {units:?}, expected mm, cm or m")))?;
    let float = scale < 0.0;
    let value_size = if float { 4 } else { 2 };
    let frame_size = (4 * points + analog_per_frame) * value_size;
    let frames = last_frame.saturating_sub(first_frame) + 1;
    let available = bytes.len().saturating_sub(data_start) / frame_size;
    if available < frames {
        return Err(file.error(format!(
            "the header promises frames {first_frame} to {last_frame} ({frames}) of {frame_size} \
             bytes from byte {data_start}, but the file holds {available}"
        )));
    }
    let mut names: Vec<String> = parameters.strings("POINT", "LABELS");
    for more in 2.. {
        let extra = parameters.strings("POINT", &format!("LABELS{more}"));
        if extra.is_empty() {
            break;
        }
        names.extend(extra);
    }
    names.truncate(points);
    for i in 0..points {
        match names.get_mut(i) {
            Some(name) if !name.is_empty() => {}
            Some(name) => *name = format!("POINT{}", i + 1),
            None => names.push(format!("POINT{}", i + 1)),
        }
    }
    let value = |at: usize| -> Result<f64, MarkerError> {
        Ok(if float {
            f64::from(file.float(at, "the point data")?)
        } else {
            f64::from(file.word(at, "the point data")?) * scale
        })
    };
    let mut positions = Vec::with_capacity(frames * points);
    for frame in 0..frames {
        for (marker, name) in names.iter().enumerate() {
            let at = data_start + frame * frame_size + marker * 4 * value_size;
            // The residual word: negative when the point was not seen (the float form holds
            // the same word's value as a float).
            let residual = if float {
                f64::from(file.float(at + 12, "the point data")?)
            } else {
                f64::from(file.word(at + 6, "the point data")?)
            };
            if residual < 0.0 {
                positions.push(glam::Vec3::NAN);
                continue;
            }
            let p = [
                value(at)?,
                value(at + value_size)?,
                value(at + 2 * value_size)?,
            ];
            let p = up.to_ours(p.map(|v| v * metres));
            positions.push(checked_point(p, path, frame + 1, name)?);
        }
    }
    let times = (0..frames).map(|f| f as f64 / rate).collect();
    Ok(Markers::new(names, rate, times, positions))
}
