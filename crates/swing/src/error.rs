//! The one error type of the alignment: what was wrong with the input, and where.

use std::fmt;

use thiserror::Error;

/// Which of the two series an error is about (the trainee is the first, the expert the second).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    Trainee,
    Expert,
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Side::Trainee => "trainee",
            Side::Expert => "expert",
        })
    }
}

#[derive(Debug, Error, PartialEq)]
pub enum AlignError {
    #[error("a series needs at least one dimension per frame")]
    NoDimensions,
    #[error("{values} values do not make whole frames of {dims} dimensions")]
    Ragged { values: usize, dims: usize },
    #[error("frame {frame}, dimension {dim}: {value} is not a finite number")]
    NotFinite {
        frame: usize,
        dim: usize,
        value: f64,
    },
    #[error("the {0} series has no frames")]
    Empty(Side),
    #[error("the trainee has {trainee} dimensions per frame and the expert {expert}")]
    DimensionMismatch { trainee: usize, expert: usize },
    #[error("a window of 0 allows no cell (1 is the diagonal only; no window means unbounded)")]
    ZeroWindow,
    #[error("the accumulated cost is not finite (values too large to square and sum)")]
    Overflow,
    #[error(
        "anchor {index} (trainee frame {trainee}, expert frame {expert}) is outside the series \
         ({trainee_frames} trainee frames, {expert_frames} expert frames)"
    )]
    AnchorOutOfRange {
        index: usize,
        trainee: usize,
        expert: usize,
        trainee_frames: usize,
        expert_frames: usize,
    },
    #[error(
        "anchor {index} (trainee frame {trainee}, expert frame {expert}) goes back in time from \
         the anchor before it; anchors must not decrease on either side"
    )]
    AnchorOrder {
        index: usize,
        trainee: usize,
        expert: usize,
    },
    #[error("the {side} series has {found} frames but the alignment was made for {expected}")]
    FrameCount {
        side: Side,
        expected: usize,
        found: usize,
    },
}
