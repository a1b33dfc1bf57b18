//! Presenting to a window in stereo: the eye bookkeeping, the driver's presentation feedback,
//! per-frame synchronisation and screenshots, and the probe of what the driver offers.
//! Knows nothing of bodies or animation.

pub mod eyes;
mod feedback;
mod frame;
pub mod probe;

pub use eyes::{
    letter, other, Eye, EyeBook, EyeStats, RefreshReport, TimingSource, SEQUENCE_LENGTH,
};
pub use feedback::{Feedback, PresentLabel, DISPLAY_TIMING, PRESENT_ID, PRESENT_WAIT};
pub use frame::{transition, FrameSync, Screenshot};
