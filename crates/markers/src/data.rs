//! Marker trajectories as the rest of the program sees them: metres, our axes (+y up), one
//! position per marker per frame, NaN where the marker was not seen.

use glam::Vec3;
use std::path::PathBuf;

/// Coordinates beyond this many metres from the lab's origin are refused: no capture volume is
/// a kilometre wide, so such a value is a broken file or a unit mix-up, not a position.
pub const MAX_COORDINATE_M: f64 = 1000.0;

/// The lab's vertical axis. Our frame is +y up; a Z-up lab's (x, y, z) becomes (x, z, −y), a
/// proper rotation, so a right-handed capture stays right-handed. The heading (which way the
/// subject walks) is left as recorded: the solver finds the body's orientation itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpAxis {
    Y,
    Z,
}

impl UpAxis {
    pub fn to_ours(self, p: [f64; 3]) -> [f64; 3] {
        match self {
            UpAxis::Y => p,
            UpAxis::Z => [p[0], p[2], -p[1]],
        }
    }
}

/// Marker trajectories: `positions[frame * names.len() + marker]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Markers {
    pub names: Vec<String>,
    /// Frames per second.
    pub rate: f64,
    /// Each frame's time, seconds.
    pub times: Vec<f64>,
    positions: Vec<Vec3>,
}

#[derive(Debug, thiserror::Error)]
pub enum MarkerError {
    #[error(transparent)]
    Input(#[from] body::InputError),
    #[error("{}:{line}: {field}: {message}", path.display())]
    Field {
        path: PathBuf,
        line: usize,
        field: String,
        message: String,
    },
    #[error("{}: {message}", path.display())]
    NotMarkers { path: PathBuf, message: String },
    #[error(
        "{}: frame {frame}, marker {marker}: coordinate {value} m is beyond ±{MAX_COORDINATE_M} m \
         (a broken file or wrong units), expected a position in the capture volume",
        path.display()
    )]
    Absurd {
        path: PathBuf,
        frame: usize,
        marker: String,
        value: f64,
    },
}

impl Markers {
    /// Marker names, frame times and frame-major positions (NaN for gaps), all frames whole.
    pub fn new(names: Vec<String>, rate: f64, times: Vec<f64>, positions: Vec<Vec3>) -> Markers {
        debug_assert_eq!(positions.len(), names.len() * times.len());
        Markers {
            names,
            rate,
            times,
            positions,
        }
    }

    pub fn frame_count(&self) -> usize {
        self.times.len()
    }

    /// One frame's positions, in marker order; NaN where the marker is missing.
    pub fn frame(&self, frame: usize) -> &[Vec3] {
        let n = self.names.len();
        &self.positions[frame * n..(frame + 1) * n]
    }

    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The first `frames` frames only (tests, quick looks).
    pub fn truncated(mut self, frames: usize) -> Markers {
        let frames = frames.min(self.frame_count());
        self.times.truncate(frames);
        self.positions.truncate(frames * self.names.len());
        self
    }

    /// How many positions are gaps.
    pub fn gap_count(&self) -> usize {
        self.positions.iter().filter(|p| is_gap(**p)).count()
    }
}

/// A missing marker: any coordinate not a number.
pub fn is_gap(p: Vec3) -> bool {
    !p.is_finite()
}

/// A coordinate in metres, checked: NaN is a gap (tools write both empty fields and NaN);
/// infinite or absurd values are refused by file, frame and marker.
pub(crate) fn checked_point(
    p: [f64; 3],
    path: &std::path::Path,
    frame: usize,
    marker: &str,
) -> Result<Vec3, MarkerError> {
    if p.iter().any(|v| v.is_nan()) {
        return Ok(Vec3::NAN);
    }
    if let Some(&value) = p.iter().find(|v| v.abs() > MAX_COORDINATE_M) {
        return Err(MarkerError::Absurd {
            path: path.to_path_buf(),
            frame,
            marker: marker.to_string(),
            value,
        });
    }
    Ok(Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32))
}

/// Metres per unit for a unit name as capture files write it.
pub(crate) fn unit_scale(units: &str) -> Option<f64> {
    match units.trim().to_ascii_lowercase().as_str() {
        "mm" => Some(0.001),
        "cm" => Some(0.01),
        "m" => Some(1.0),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn z_up_becomes_y_up_as_a_rotation() {
        // The lab's up (0, 0, 1) is our up; its x stays; its y turns to our −z.
        assert_eq!(UpAxis::Z.to_ours([0.0, 0.0, 1.0]), [0.0, 1.0, 0.0]);
        assert_eq!(UpAxis::Z.to_ours([0.0, 1.0, 0.0]), [0.0, 0.0, -1.0]);
        assert_eq!(UpAxis::Y.to_ours([1.0, 2.0, 3.0]), [1.0, 2.0, 3.0]);
    }

    #[test]
    fn nan_is_a_gap_and_a_kilometre_is_refused() {
        let path = std::path::Path::new("x.trc");
        assert!(is_gap(
            checked_point([f64::NAN, 0.0, 0.0], path, 0, "a").unwrap_or(Vec3::ZERO)
        ));
        let far = checked_point([0.0, 1000.5, 0.0], path, 7, "R.Heel");
        let message = far.map(|_| ()).unwrap_err().to_string();
        assert!(message.contains("frame 7, marker R.Heel"), "{message}");
        assert!(checked_point([0.0, f64::INFINITY, 0.0], path, 0, "a").is_err());
    }
}
