//! The BVH writer: the standard keywords, tab indentation, one frame per line (as Blender's
//! importer reads it), and every value with the shortest digits that read back to the same
//! `f32`, so read → write → read is exact.

use super::model::{Bvh, Joint};
use glam::Vec3;
use std::io::{self, Write};

impl Bvh {
    /// The file's text.
    pub fn to_bytes(&self) -> Vec<u8> {
        let mut bytes = Vec::new();
        // Writing into a Vec cannot fail.
        let _ = self.write_text(&mut bytes);
        bytes
    }

    /// Writes the file's text to `out` (buffered here; pass the file or socket as it is).
    pub fn write_to(&self, out: impl Write) -> io::Result<()> {
        let mut out = io::BufWriter::with_capacity(1 << 16, out);
        self.write_text(&mut out)?;
        out.flush()
    }

    fn write_text(&self, out: &mut impl Write) -> io::Result<()> {
        out.write_all(b"HIERARCHY\n")?;
        // The joints open on the path from a root to the joint just written.
        let joints = self.joints();
        let mut open: Vec<usize> = Vec::new();
        for (index, joint) in joints.iter().enumerate() {
            // Joints are depth-first, so the parent is on the open path: close what is below it.
            while !open.is_empty() && open.last().copied() != joint.parent() {
                close(out, joints, &mut open)?;
            }
            let keyword = if joint.parent().is_some() {
                "JOINT"
            } else {
                "ROOT"
            };
            let tabs = open.len();
            indent(out, tabs)?;
            writeln!(out, "{keyword} {}", joint.name())?;
            indent(out, tabs)?;
            out.write_all(b"{\n")?;
            indent(out, tabs + 1)?;
            write_offset(out, joint.offset())?;
            indent(out, tabs + 1)?;
            write!(out, "CHANNELS {}", joint.channels().len())?;
            for channel in joint.channels() {
                write!(out, " {channel}")?;
            }
            out.write_all(b"\n")?;
            open.push(index);
        }
        while !open.is_empty() {
            close(out, joints, &mut open)?;
        }
        writeln!(out, "MOTION")?;
        writeln!(out, "Frames: {}", self.frame_count())?;
        // f64's shortest round-trip digits: the frame time comes back exactly.
        writeln!(out, "Frame Time: {}", self.frame_time())?;
        for frame in self.frames() {
            for (i, value) in frame.iter().enumerate() {
                if i > 0 {
                    out.write_all(b" ")?;
                }
                write_value(out, *value)?;
            }
            out.write_all(b"\n")?;
        }
        Ok(())
    }
}

/// Closes the innermost open joint, with its End Site.
fn close(out: &mut impl Write, joints: &[Joint], open: &mut Vec<usize>) -> io::Result<()> {
    let site = open
        .pop()
        .and_then(|j| joints.get(j))
        .and_then(Joint::end_site);
    let tabs = open.len();
    if let Some(site) = site {
        indent(out, tabs + 1)?;
        out.write_all(b"End Site\n")?;
        indent(out, tabs + 1)?;
        out.write_all(b"{\n")?;
        indent(out, tabs + 2)?;
        write_offset(out, site)?;
        indent(out, tabs + 1)?;
        out.write_all(b"}\n")?;
    }
    indent(out, tabs)?;
    out.write_all(b"}\n")
}

fn indent(out: &mut impl Write, tabs: usize) -> io::Result<()> {
    for _ in 0..tabs {
        out.write_all(b"\t")?;
    }
    Ok(())
}

fn write_offset(out: &mut impl Write, offset: Vec3) -> io::Result<()> {
    out.write_all(b"OFFSET")?;
    for value in offset.to_array() {
        out.write_all(b" ")?;
        write_value(out, value)?;
    }
    out.write_all(b"\n")
}

/// Shortest round-trip digits; very small or large magnitudes with an exponent, which every
/// BVH reader we know of (Blender's included) accepts.
fn write_value(out: &mut impl Write, value: f32) -> io::Result<()> {
    let magnitude = value.abs();
    if magnitude != 0.0 && !(1e-5..1e9).contains(&magnitude) {
        write!(out, "{value:e}")
    } else {
        write!(out, "{value}")
    }
}
