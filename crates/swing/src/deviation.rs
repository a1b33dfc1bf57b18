//! How far the trainee is from the expert once aligned, per dimension: each trainee frame against
//! the expert at its matched (fractional) frame, interpolated between the expert's frames.

use crate::{AlignError, FrameMap, Series, Side};

/// How two values are subtracted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Difference {
    Plain,
    /// Angles in degrees: the difference is taken round the circle, so 359° against 0° is 1°
    /// (and the expert is interpolated the short way round).
    Degrees,
}

impl Difference {
    fn between(self, a: f64, b: f64) -> f64 {
        let d = a - b;
        match self {
            Difference::Plain => d,
            Difference::Degrees => d - 360.0 * (d / 360.0).round(),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deviation {
    /// Mean (signed: trainee minus expert) over the trainee's frames: a constant offset.
    pub mean: f64,
    /// Root mean square over the trainee's frames.
    pub rms: f64,
    /// Largest absolute difference.
    pub max: f64,
    /// The first trainee frame where it occurs.
    pub max_at_trainee_frame: usize,
}

/// One deviation per dimension, over every trainee frame, through `map` (from aligning these
/// same series).
pub fn deviations(
    trainee: Series,
    expert: Series,
    map: &FrameMap,
    difference: Difference,
) -> Result<Vec<Deviation>, AlignError> {
    if trainee.dims() != expert.dims() {
        return Err(AlignError::DimensionMismatch {
            trainee: trainee.dims(),
            expert: expert.dims(),
        });
    }
    for (side, series, expected) in [
        (Side::Trainee, trainee, map.trainee_frames()),
        (Side::Expert, expert, map.expert_frames()),
    ] {
        if series.len() != expected {
            return Err(AlignError::FrameCount {
                side,
                expected,
                found: series.len(),
            });
        }
    }
    let dims = trainee.dims();
    let mut sums = vec![0.0; dims];
    let mut squares = vec![0.0; dims];
    let mut worst = vec![(0.0f64, 0usize); dims];
    let last = expert.len() - 1;
    for (i, &at) in map.expert_frames_of_trainee().iter().enumerate() {
        let below = (at.floor() as usize).min(last);
        let above = (below + 1).min(last);
        let t = at - below as f64;
        let (e0, e1) = (expert.frame(below), expert.frame(above));
        for (d, &x) in trainee.frame(i).iter().enumerate() {
            let matched = e0[d] + t * difference.between(e1[d], e0[d]);
            let dev = difference.between(x, matched);
            sums[d] += dev;
            squares[d] += dev * dev;
            if dev.abs() > worst[d].0 {
                worst[d] = (dev.abs(), i);
            }
        }
    }
    let frames = trainee.len() as f64;
    Ok((0..dims)
        .map(|d| Deviation {
            mean: sums[d] / frames,
            rms: (squares[d] / frames).sqrt(),
            max: worst[d].0,
            max_at_trainee_frame: worst[d].1,
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degrees_go_the_short_way_round() {
        let d = Difference::Degrees;
        assert!((d.between(359.0, 0.0) + 1.0).abs() < 1e-12);
        assert!((d.between(0.0, 359.0) - 1.0).abs() < 1e-12);
        assert!((d.between(-179.0, 179.0) - 2.0).abs() < 1e-12);
        assert!((d.between(725.0, 0.0) - 5.0).abs() < 1e-12);
        assert_eq!(Difference::Plain.between(359.0, 0.0), 359.0);
    }
}
