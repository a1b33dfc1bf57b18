//! Trainee frame ↔ expert frame from a warping path, for the viewer's ghost and the deviations.
//!
//! A path matches whole frames, a staircase: where one side is slower, several of its frames go to
//! one of the other's, and a frame's match is off by up to half a frame — on a golf downswing
//! (hundreds of degrees per second) that alone is degrees of false deviation. So each frame's
//! mean match is smoothed by a short least-squares line (11 frames) that stays within its segment
//! between anchors, which recovers a steady stretch to a small fraction of a frame; anchors map
//! exactly, the identity path stays the identity, and the map never goes back in time.

use crate::{Anchor, WarpingPath};

/// Frames on each side of the one being fitted.
const HALF_WINDOW: usize = 5;

#[derive(Clone, Debug, PartialEq)]
pub struct FrameMap {
    to_expert: Vec<f64>,
    to_trainee: Vec<f64>,
}

impl FrameMap {
    pub(crate) fn new(path: &WarpingPath, anchors: &[Anchor]) -> FrameMap {
        let (trainee_frames, expert_frames) = (path.trainee_frames(), path.expert_frames());
        let pairs = path.pairs();
        FrameMap {
            to_expert: smooth_map(
                trainee_frames,
                expert_frames,
                pairs.iter().copied(),
                anchors.iter().map(|a| (a.trainee, a.expert)),
            ),
            to_trainee: smooth_map(
                expert_frames,
                trainee_frames,
                pairs.iter().map(|&(i, j)| (j, i)),
                anchors.iter().map(|a| (a.expert, a.trainee)),
            ),
        }
    }

    pub fn trainee_frames(&self) -> usize {
        self.to_expert.len()
    }

    pub fn expert_frames(&self) -> usize {
        self.to_trainee.len()
    }

    /// The (fractional) expert frame that matches a (fractional) trainee frame; clamped to the
    /// series, linear between frames.
    pub fn expert_frame(&self, trainee_frame: f64) -> f64 {
        interpolate(&self.to_expert, trainee_frame)
    }

    /// The (fractional) trainee frame that matches a (fractional) expert frame.
    pub fn trainee_frame(&self, expert_frame: f64) -> f64 {
        interpolate(&self.to_trainee, expert_frame)
    }

    pub(crate) fn expert_frames_of_trainee(&self) -> &[f64] {
        &self.to_expert
    }
}

fn interpolate(table: &[f64], at: f64) -> f64 {
    let last = table.len() - 1;
    let at = at.clamp(0.0, last as f64);
    let below = at.floor() as usize;
    if below >= last {
        return table[last];
    }
    let t = at - below as f64;
    table[below] + t * (table[below + 1] - table[below])
}

/// For each source frame, its matched target frame: fixed at anchors (the mean where several
/// anchors share a source frame), elsewhere the least-squares line through the mean matches
/// within `HALF_WINDOW` frames of the same segment, kept between the segment's anchors and
/// never decreasing.
fn smooth_map(
    sources: usize,
    targets: usize,
    pairs: impl Iterator<Item = (usize, usize)>,
    anchors: impl Iterator<Item = (usize, usize)>,
) -> Vec<f64> {
    let mut low = vec![usize::MAX; sources];
    let mut high = vec![0; sources];
    for (s, t) in pairs {
        low[s] = low[s].min(t);
        high[s] = high[s].max(t);
    }
    let mut value: Vec<f64> = low
        .iter()
        .zip(&high)
        .map(|(&l, &h)| (l + h) as f64 / 2.0)
        .collect();
    let mut anchored = vec![(0.0, 0usize); sources];
    for (s, t) in anchors {
        anchored[s].0 += t as f64;
        anchored[s].1 += 1;
    }
    let fixed: Vec<bool> = anchored.iter().map(|&(_, count)| count > 0).collect();
    for (v, &(sum, count)) in value.iter_mut().zip(&anchored) {
        if count > 0 {
            *v = sum / count as f64;
        }
    }
    // The segment of each frame: the anchored frames (or the ends) before and after it.
    let mut segment_start = vec![0; sources];
    for s in 1..sources {
        segment_start[s] = if fixed[s - 1] {
            s - 1
        } else {
            segment_start[s - 1]
        };
    }
    let mut segment_end = vec![sources - 1; sources];
    for s in (0..sources - 1).rev() {
        segment_end[s] = if fixed[s + 1] {
            s + 1
        } else {
            segment_end[s + 1]
        };
    }
    let mut map = Vec::with_capacity(sources);
    let mut floor = 0.0f64;
    for s in 0..sources {
        let here = if fixed[s] {
            value[s]
        } else {
            let (start, end) = (segment_start[s], segment_end[s]);
            let first = s.saturating_sub(HALF_WINDOW).max(start);
            let last = (s + HALF_WINDOW).min(end);
            let lowest = if fixed[start] { value[start] } else { 0.0 };
            let highest = if fixed[end] {
                value[end]
            } else {
                (targets - 1) as f64
            };
            line_at(&value[first..=last], first, s).clamp(lowest, highest)
        };
        floor = floor.max(here);
        map.push(floor);
    }
    map
}

/// The least-squares line through `(first + k, values[k])`, evaluated at `at`.
fn line_at(values: &[f64], first: usize, at: usize) -> f64 {
    let n = values.len() as f64;
    let mean_x = (values.len() - 1) as f64 / 2.0;
    let mean_y = values.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (k, &y) in values.iter().enumerate() {
        let dx = k as f64 - mean_x;
        sxy += dx * (y - mean_y);
        sxx += dx * dx;
    }
    let slope = if sxx > 0.0 { sxy / sxx } else { 0.0 };
    mean_y + slope * ((at - first) as f64 - mean_x)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(pairs: &[(usize, usize)]) -> WarpingPath {
        WarpingPath::from_pairs(pairs.to_vec())
    }

    #[test]
    fn identity_path_is_the_identity_both_ways() {
        let pairs: Vec<_> = (0..20).map(|i| (i, i)).collect();
        let map = FrameMap::new(&path(&pairs), &[]);
        for i in 0..20 {
            assert!((map.expert_frame(i as f64) - i as f64).abs() < 1e-12);
            assert!((map.trainee_frame(i as f64) - i as f64).abs() < 1e-12);
        }
        assert!((map.expert_frame(4.25) - 4.25).abs() < 1e-12);
        assert_eq!(map.expert_frame(-3.0), 0.0);
        assert_eq!(map.expert_frame(99.0), 19.0);
    }

    #[test]
    fn a_staircase_is_read_as_the_line_it_steps_along() {
        // Trainee twice as slow: frames 2k and 2k + 1 both match expert frame k.
        let pairs: Vec<_> = (0..40).map(|i| (i, i / 2)).collect();
        let map = FrameMap::new(&path(&pairs), &[]);
        // The staircase's own line is j = (i − 0.5) / 2; away from the ends the fit over an odd
        // number of frames is off it by the odd step's share, 0.25 / frames of a frame, where a
        // whole match is off by 0.25.
        let frames = (2 * HALF_WINDOW + 1) as f64;
        for i in HALF_WINDOW + 1..40 - HALF_WINDOW - 1 {
            let expected = (i as f64 - 0.5) / 2.0;
            let error = (map.expert_frame(i as f64) - expected).abs();
            assert!(
                (error - 0.25 / frames).abs() < 1e-9,
                "frame {i}: off by {error}"
            );
        }
        // The other way, each expert frame matches two trainee frames, their mean.
        for j in 2..18 {
            assert!((map.trainee_frame(j as f64) - (2 * j) as f64 - 0.5).abs() < 1e-9);
        }
    }

    #[test]
    fn anchors_hold_and_the_map_never_goes_back() {
        // A path that waits on expert frame 5 for trainee frames 5..=9, then runs on.
        let mut pairs: Vec<_> = (0..5).map(|i| (i, i)).collect();
        pairs.extend((5..10).map(|i| (i, 5)));
        pairs.extend((10..20).map(|i| (i, i - 4)));
        let anchors = [Anchor {
            trainee: 7,
            expert: 5,
        }];
        let map = FrameMap::new(&path(&pairs), &anchors);
        assert_eq!(map.expert_frame(7.0), 5.0);
        assert_eq!(map.trainee_frame(5.0), 7.0);
        let forward = map.expert_frames_of_trainee();
        assert!(forward.windows(2).all(|w| w[0] <= w[1]), "{forward:?}");
        assert!(forward[..7].iter().all(|&j| j <= 5.0) && forward[8..].iter().all(|&j| j >= 5.0));
    }
}
