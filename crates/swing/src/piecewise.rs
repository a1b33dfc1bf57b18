//! Piecewise alignment: matched anchor pairs (swing events: address, top, impact, finish…) cut
//! both series into segments; DTW runs within each, and the paths join through the anchors into
//! one monotone path, so each phase lines up with the same phase.

use crate::band::Band;
use crate::dtw::{check, finite, inputs, path_within, DtwOptions, WarpingPath};
use crate::{deviations, AlignError, Difference, FrameMap, Series};

/// A trainee frame and the expert frame that must match it (the same event on both sides).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Anchor {
    pub trainee: usize,
    pub expert: usize,
}

/// A path through every anchor, and its DTW distance (the square root of the summed costs along
/// it, taken from the slopes for derivative DTW).
#[derive(Clone, Debug, PartialEq)]
pub struct Alignment {
    distance: f64,
    path: WarpingPath,
    anchors: Vec<Anchor>,
}

impl Alignment {
    pub fn distance(&self) -> f64 {
        self.distance
    }

    pub fn path(&self) -> &WarpingPath {
        &self.path
    }

    pub fn anchors(&self) -> &[Anchor] {
        &self.anchors
    }

    /// Trainee frame ↔ expert frame, smooth and monotone, exact at the anchors.
    pub fn frame_map(&self) -> FrameMap {
        FrameMap::new(&self.path, &self.anchors)
    }
}

/// Aligns `trainee` onto `expert` through `anchors` (in time order, none decreasing on either
/// side; none at all is plain DTW). The window applies within each segment.
pub fn align(
    trainee: Series,
    expert: Series,
    anchors: &[Anchor],
    options: DtwOptions,
) -> Result<Alignment, AlignError> {
    check(trainee, expert, options)?;
    check_anchors(trainee.len(), expert.len(), anchors)?;
    let (t, e) = inputs(trainee, expert, options.derivative);
    let dims = trainee.dims();
    let mut corners = vec![Anchor {
        trainee: 0,
        expert: 0,
    }];
    corners.extend_from_slice(anchors);
    corners.push(Anchor {
        trainee: trainee.len() - 1,
        expert: expert.len() - 1,
    });
    corners.dedup();
    let mut pairs = vec![(0, 0)];
    for segment in corners.windows(2) {
        let (from, to) = (segment[0], segment[1]);
        let rows = &t[from.trainee * dims..(to.trainee + 1) * dims];
        let cols = &e[from.expert * dims..(to.expert + 1) * dims];
        let band = Band::new(
            to.trainee - from.trainee + 1,
            to.expert - from.expert + 1,
            options.window,
        );
        let segment_pairs = path_within(rows, cols, dims, band);
        pairs.extend(
            segment_pairs
                .iter()
                .skip(1)
                .map(|&(i, j)| (i + from.trainee, j + from.expert)),
        );
    }
    let total: f64 = pairs
        .iter()
        .map(|&(i, j)| squared_distance(&t[i * dims..][..dims], &e[j * dims..][..dims]))
        .sum();
    Ok(Alignment {
        distance: finite(total.sqrt())?,
        path: WarpingPath::from_pairs(pairs),
        anchors: anchors.to_vec(),
    })
}

/// Rounds of [`align_ignoring_offsets`] at most (each one a whole alignment).
const OFFSET_ROUNDS: usize = 5;

/// Like [`align`], but constant per-dimension offsets between trainee and expert (another posture,
/// a joint held a few degrees off) do not steer the path. DTW of the values would trade part of
/// such an offset for a shift in time wherever that dimension moves faster than the others;
/// derivative DTW ignores offsets but, matching slopes, misreads a change of tempo. So: align,
/// take each dimension's mean difference along the alignment as its offset, remove it from the
/// trainee and align again, until the path stays the same. The alignment's distance is that of
/// the trainee without its offsets.
pub fn align_ignoring_offsets(
    trainee: Series,
    expert: Series,
    anchors: &[Anchor],
    options: DtwOptions,
) -> Result<Alignment, AlignError> {
    let mut alignment = align(trainee, expert, anchors, options)?;
    let mut shifted = trainee.values().to_vec();
    for _ in 1..OFFSET_ROUNDS {
        let offsets = deviations(
            Series::new(&shifted, trainee.dims())?,
            expert,
            &alignment.frame_map(),
            Difference::Plain,
        )?;
        for frame in shifted.chunks_exact_mut(trainee.dims()) {
            for (v, offset) in frame.iter_mut().zip(&offsets) {
                *v -= offset.mean;
            }
        }
        let next = align(
            Series::new(&shifted, trainee.dims())?,
            expert,
            anchors,
            options,
        )?;
        let settled = next.path == alignment.path;
        alignment = next;
        if settled {
            break;
        }
    }
    Ok(alignment)
}

fn check_anchors(
    trainee_frames: usize,
    expert_frames: usize,
    anchors: &[Anchor],
) -> Result<(), AlignError> {
    let mut before = Anchor {
        trainee: 0,
        expert: 0,
    };
    for (index, &anchor) in anchors.iter().enumerate() {
        if anchor.trainee >= trainee_frames || anchor.expert >= expert_frames {
            return Err(AlignError::AnchorOutOfRange {
                index,
                trainee: anchor.trainee,
                expert: anchor.expert,
                trainee_frames,
                expert_frames,
            });
        }
        if anchor.trainee < before.trainee || anchor.expert < before.expert {
            return Err(AlignError::AnchorOrder {
                index,
                trainee: anchor.trainee,
                expert: anchor.expert,
            });
        }
        before = anchor;
    }
    Ok(())
}

fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}
