//! Swing comparison, the alignment core: generic over plain numbers (frames × dimensions, such as
//! joint angles over time), no drawing.
//!
//! - [`distance`]: exact dependent DTW distance, as dtaidistance's `dtw_ndim.distance` (same
//!   cost, result and `window` semantics), optionally derivative DTW; fast, a few rows of memory.
//! - [`align`]: the warping path, piecewise between matched [`Anchor`]s (swing events) so that
//!   phases line up; its [`FrameMap`] maps trainee frames to expert frames and back.
//!   [`align_ignoring_offsets`] keeps constant per-dimension offsets from steering the path.
//! - [`deviations`]: per dimension, mean, RMS and maximum difference after alignment, and where.
//!
//! The trainee is always the first series (rows of the DTW matrix, first of each path pair) and
//! the expert the second.

mod band;
mod deviation;
mod dtw;
mod error;
mod events;
mod features;
mod frame_map;
mod kernel;
mod metrics;
mod piecewise;
mod series;
mod swing_error;

pub use deviation::{deviations, Deviation, Difference};
pub use dtw::{distance, DtwOptions, WarpingPath};
pub use error::{AlignError, Side};
pub use events::{lead_side, Events, Lead, EVENT_NAMES};
pub use features::{ArmPoints, Features, FrameFeatures};
pub use frame_map::FrameMap;
pub use metrics::{
    curves, kinematic_sequence, metrics, segment_speeds, Curve, Metric, SequencePeak, Tempo,
    SEQUENCE,
};
pub use piecewise::{align, align_ignoring_offsets, Alignment, Anchor};
pub use series::Series;
pub use swing_error::SwingError;
