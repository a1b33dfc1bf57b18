//! TRC, the text format of OpenSim and Pose2Sim: `PathFileType 4 (X/Y/Z) name`, a line of
//! header names (DataRate, CameraRate, NumFrames, NumMarkers, Units, …) and one of their values,
//! `Frame# Time` with the marker names (each over its X/Y/Z columns), a line of X1 Y1 Z1 …
//! labels, then one tab-separated line per frame. Gaps are empty fields or NaN. OpenSim's
//! examples are Y-up, so that is the default.

use crate::data::{checked_point, unit_scale, MarkerError, Markers, UpAxis};
use glam::Vec3;
use std::fmt::Write as _;
use std::path::Path;

/// Most markers a file may name: far beyond any lab set, and it bounds what a header can ask for.
const MAX_MARKERS: usize = 10_000;

pub fn parse(text: &str, path: &Path, up: Option<UpAxis>) -> Result<Markers, MarkerError> {
    let up = up.unwrap_or(UpAxis::Y);
    let field_error = |line: usize, field: &str, message: String| MarkerError::Field {
        path: path.to_path_buf(),
        line,
        field: field.to_string(),
        message,
    };
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l));
    let mut next_line = |what: &str| {
        lines
            .next()
            .ok_or_else(|| field_error(0, what, format!("the file ends before its {what} line")))
    };
    let (_, first) = next_line("PathFileType")?;
    if !first.trim_start().starts_with("PathFileType") {
        return Err(MarkerError::NotMarkers {
            path: path.to_path_buf(),
            message: "expected a TRC file (first line `PathFileType 4 (X/Y/Z) …`) or a C3D file"
                .into(),
        });
    }
    let (_, names_line) = next_line("header names")?;
    let (values_at, values_line) = next_line("header values")?;
    let header: Vec<&str> = names_line.split('\t').map(str::trim).collect();
    let values: Vec<&str> = values_line.split('\t').map(str::trim).collect();
    let value = |name: &str| -> Result<&str, MarkerError> {
        let column = header.iter().position(|h| h.eq_ignore_ascii_case(name));
        column
            .and_then(|c| values.get(c).copied())
            .filter(|v| !v.is_empty())
            .ok_or_else(|| field_error(values_at, name, "missing from the header".into()))
    };
    let rate_text = value("DataRate")?;
    let rate = rate_text
        .parse::<f64>()
        .ok()
        .filter(|r| r.is_finite() && *r > 0.0 && *r <= 1e6)
        .ok_or_else(|| {
            field_error(
                values_at,
                "DataRate",
                format!("expected frames per second (a number above 0), got {rate_text:?}"),
            )
        })?;
    let units_text = value("Units")?;
    let scale = unit_scale(units_text).ok_or_else(|| {
        field_error(
            values_at,
            "Units",
            format!("expected mm, cm or m, got {units_text:?}"),
        )
    })?;
    let (names_at, marker_line) = next_line("Frame# Time and marker names")?;
    let mut fields = marker_line.split('\t').map(str::trim);
    if !fields
        .next()
        .is_some_and(|f| f.eq_ignore_ascii_case("Frame#"))
    {
        return Err(field_error(
            names_at,
            "Frame#",
            "expected the marker-name line to start with Frame# and Time".into(),
        ));
    }
    fields.next(); // Time
    let names: Vec<String> = fields
        .filter(|f| !f.is_empty())
        .map(str::to_string)
        .collect();
    if names.is_empty() || names.len() > MAX_MARKERS {
        return Err(field_error(
            names_at,
            "marker names",
            format!(
                "expected 1 to {MAX_MARKERS} marker names, found {}",
                names.len()
            ),
        ));
    }
    if let Ok(count) = value("NumMarkers") {
        if count.parse::<usize>().ok() != Some(names.len()) {
            return Err(field_error(
                values_at,
                "NumMarkers",
                format!(
                    "says {count:?} but line {names_at} names {} markers",
                    names.len()
                ),
            ));
        }
    }
    if let Some((dup, _)) = names
        .iter()
        .enumerate()
        .find(|(i, n)| names[..*i].contains(n))
    {
        return Err(field_error(
            names_at,
            &names[dup],
            "named twice; expected each marker once".into(),
        ));
    }
    next_line("X1 Y1 Z1 labels")?;
    let mut times = Vec::new();
    let mut positions = Vec::new();
    for (line_number, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let frame = times.len() + 1;
        let mut fields = line.split('\t');
        fields.next(); // Frame#: OpenSim renumbers anyway; the order of lines is the order of frames.
        let time_text = fields.next().unwrap_or("").trim();
        let time = time_text
            .parse::<f64>()
            .ok()
            .filter(|t| t.is_finite())
            .ok_or_else(|| {
                field_error(
                    line_number,
                    "Time",
                    format!("frame {frame}: expected a time in seconds, got {time_text:?}"),
                )
            })?;
        let mut coordinates = [[f64::NAN; 3]].repeat(names.len());
        for (column, text) in fields.enumerate() {
            let text = text.trim();
            let Some(slot) = coordinates.get_mut(column / 3) else {
                if text.is_empty() {
                    continue;
                }
                return Err(field_error(
                    line_number,
                    &format!("column {}", column + 3),
                    format!(
                        "frame {frame}: expected {} coordinates (3 per marker), found more",
                        3 * names.len()
                    ),
                ));
            };
            if text.is_empty() {
                continue;
            }
            let value = text.parse::<f64>().map_err(|_| {
                field_error(
                    line_number,
                    &format!("{} {}", names[column / 3], ["X", "Y", "Z"][column % 3]),
                    format!(
                        "frame {frame}: expected a number, an empty field or NaN, got {text:?}"
                    ),
                )
            })?;
            slot[column % 3] = value * scale;
        }
        times.push(time);
        for (name, p) in names.iter().zip(&coordinates) {
            // A partly written point is a gap as a whole.
            let p = if p.iter().any(|v| v.is_nan()) {
                Vec3::NAN
            } else {
                checked_point(up.to_ours(*p), path, frame, name)?
            };
            positions.push(p);
        }
    }
    if times.is_empty() {
        return Err(MarkerError::NotMarkers {
            path: path.to_path_buf(),
            message: "no frames: expected at least one line of marker coordinates".into(),
        });
    }
    Ok(Markers::new(names, rate, times, positions))
}

/// The markers as TRC text in millimetres, in our axes (Y-up, as OpenSim reads it); gaps are
/// empty fields. `name` goes on the first line.
pub fn write(markers: &Markers, name: &str) -> String {
    let (frames, count) = (markers.frame_count(), markers.names.len());
    let mut out = String::new();
    let rate = markers.rate;
    let _ = writeln!(out, "PathFileType\t4\t(X/Y/Z)\t{name}");
    out.push_str(
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n",
    );
    let _ = writeln!(
        out,
        "{rate}\t{rate}\t{frames}\t{count}\tmm\t{rate}\t1\t{frames}"
    );
    out.push_str("Frame#\tTime");
    for marker in &markers.names {
        let _ = write!(out, "\t{marker}\t\t");
    }
    out.push_str("\n\t");
    for i in 1..=count {
        let _ = write!(out, "\tX{i}\tY{i}\tZ{i}");
    }
    out.push_str("\n\n");
    for frame in 0..frames {
        let _ = write!(out, "{}\t{:.6}", frame + 1, markers.times[frame]);
        for p in markers.frame(frame) {
            if p.is_finite() {
                let mm = *p * 1000.0;
                let _ = write!(out, "\t{:.3}\t{:.3}\t{:.3}", mm.x, mm.y, mm.z);
            } else {
                out.push_str("\t\t\t");
            }
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: &str = "PathFileType\t4\t(X/Y/Z)\tsmall.trc\n\
        DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\n\
        100\t100\t3\t2\tmm\n\
        Frame#\tTime\tA\t\t\tB\t\t\n\
        \t\tX1\tY1\tZ1\tX2\tY2\tZ2\n\
        \n\
        1\t0.00\t1000\t2000\t3000\t4\t5\t6\n\
        2\t0.01\t\t\t\t4\t5\t6\n\
        3\t0.02\tNaN\tnan\tNaN\t4\t5\n";

    fn parsed(text: &str) -> Result<Markers, MarkerError> {
        parse(text, Path::new("small.trc"), None)
    }

    #[test]
    fn reads_units_rate_and_gaps() -> Result<(), MarkerError> {
        let m = parsed(SMALL)?;
        assert_eq!(m.names, ["A", "B"]);
        assert_eq!(m.rate, 100.0);
        assert_eq!(m.frame_count(), 3);
        assert_eq!(m.frame(0)[0], Vec3::new(1.0, 2.0, 3.0));
        assert!(!m.frame(1)[0].is_finite(), "empty fields are a gap");
        assert!(!m.frame(2)[0].is_finite(), "NaN is a gap");
        assert!(
            !m.frame(2)[1].is_finite(),
            "a missing Z makes the point a gap"
        );
        assert_eq!(m.gap_count(), 3);
        Ok(())
    }

    #[test]
    fn z_up_is_turned_to_y_up() -> Result<(), MarkerError> {
        let m = parse(SMALL, Path::new("z.trc"), Some(UpAxis::Z))?;
        assert_eq!(m.frame(0)[0], Vec3::new(1.0, 3.0, -2.0));
        Ok(())
    }

    #[test]
    fn writes_what_it_reads() -> Result<(), MarkerError> {
        let m = parsed(SMALL)?;
        let again = parsed(&write(&m, "again.trc"))?;
        assert_eq!(again.names, m.names);
        assert_eq!(again.times, m.times);
        for f in 0..m.frame_count() {
            for (a, b) in m.frame(f).iter().zip(again.frame(f)) {
                assert!(a.is_finite() == b.is_finite());
                if a.is_finite() {
                    assert!(a.distance(*b) < 1e-6, "{a} {b}");
                }
            }
        }
        Ok(())
    }

    #[test]
    fn errors_name_line_field_and_expectation() {
        let cases = [
            (
                SMALL.replace("\tmm\n", "\tinch\n"),
                ":3: Units: expected mm, cm or m",
            ),
            (
                SMALL.replace("100\t100", "x\t100"),
                ":3: DataRate: expected frames per second",
            ),
            (
                SMALL.replace("\t4\t5\t6\n2", "\t4\tfive\t6\n2"),
                ":7: B Y: frame 1: expected a number",
            ),
            (
                SMALL.replace("\t3\t2\t", "\t3\t5\t"),
                ":3: NumMarkers: says \"5\"",
            ),
            (
                SMALL.replace("1000\t2000", "1000\t2000000"),
                "frame 1, marker A: coordinate 2000 m",
            ),
            (
                SMALL.replace("\t4\t5\t6\n2", "\t4\t5\t6\t7\n2"),
                ":7: column 9: frame 1",
            ),
            (SMALL.replace("\tB\t", "\tA\t"), ":4: A: named twice"),
            (SMALL.replace("0.01", "inf"), ":8: Time: frame 2"),
            ("hello".to_string(), "expected a TRC file"),
            (
                SMALL.lines().take(6).collect::<Vec<_>>().join("\n"),
                "no frames",
            ),
        ];
        for (text, expected) in cases {
            let message = parsed(&text).map(|_| ()).unwrap_err().to_string();
            assert!(message.starts_with("small.trc"), "{message}");
            assert!(message.contains(expected), "{message} lacks {expected}");
        }
    }
}
