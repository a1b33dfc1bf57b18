//! The eye whose image is on screen, and the presenter's report of it.

use std::fmt;
use std::time::Instant;

/// Which eye an image (or an open shutter) belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Eye {
    Left,
    Right,
}

impl Eye {
    /// The other eye.
    pub fn other(self) -> Eye {
        match self {
            Eye::Left => Eye::Right,
            Eye::Right => Eye::Left,
        }
    }

    /// This eye, or the other one when `swap` is set (the user's swap-eyes switch).
    pub fn swapped_if(self, swap: bool) -> Eye {
        if swap {
            self.other()
        } else {
            self
        }
    }
}

impl fmt::Display for Eye {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Eye::Left => "left",
            Eye::Right => "right",
        })
    }
}

/// What the presenter knows about one refresh: the image of `eye` is on screen from `at`
/// (the vertical blank that starts refresh number `refresh`).
///
/// `refresh` is the presenter's own refresh counter. A missed vblank shows up as a gap in the
/// counts (the previous image stayed on screen) or as a report that repeats the eye; the driver
/// never toggles blindly, so a refresh without a report keeps the eye it had.
/// `at` may lie in the future: a presenter that knows when its image will reach the screen
/// should report it early, so the driver can toggle on time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct VsyncReport {
    pub at: Instant,
    pub eye: Eye,
    pub refresh: u64,
}
