//! Optical motion capture: marker trajectories from TRC and C3D files (in metres, in our axes:
//! +y up), TRC written back, marker sets (which marker sits where on which part of our body)
//! and the virtual markers a posed body carries, and the zero-phase low-pass labs apply before
//! IK. Nothing of solving; see the `ik` crate.

pub mod c3d;
pub mod data;
pub mod filter;
pub mod set;
pub mod trc;

pub use data::{MarkerError, Markers, UpAxis, MAX_COORDINATE_M};
pub use filter::{low_passed, FilterError};
pub use set::{MarkerSet, PlacedSet, SetError, SetMarker, BUILT_IN};

use std::path::Path;

/// A marker file by its content: C3D (binary, parameter block pointer then the 0x50 key) or
/// TRC (text). `up` overrides the format's default vertical axis.
pub fn read_file(path: &Path, up: Option<UpAxis>) -> Result<Markers, MarkerError> {
    let bytes = body::read_bytes(path)?;
    if c3d::looks_like_c3d(&bytes) {
        c3d::parse(&bytes, path, up)
    } else {
        let text = String::from_utf8(bytes).map_err(|e| MarkerError::NotMarkers {
            path: path.to_path_buf(),
            message: format!(
                "byte {} is not UTF-8 text, and the file is no C3D (its second byte is not 0x50)",
                e.utf8_error().valid_up_to()
            ),
        })?;
        trc::parse(&text, path, up)
    }
}
