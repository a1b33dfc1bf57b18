//! Exact, dependent, multivariate DTW: one warping path for all dimensions, the squared Euclidean
//! distance between frames as the cost, the square root of the summed costs along the best path as
//! the distance (dtaidistance's `dtw_ndim.distance`), with its Sakoe–Chiba `window`.

use crate::band::Band;
use crate::kernel::accumulate;
use crate::{AlignError, Series, Side};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DtwOptions {
    /// Sakoe–Chiba band as dtaidistance's `window`: trainee frame i and expert frame j may match
    /// when `i − j < window + max(0, n − m)` and `j − i < window + max(0, m − n)` (n, m frames);
    /// 1 is the diagonal alone, `None` no band.
    pub window: Option<usize>,
    /// Derivative DTW (Keogh & Pazzani): align the frames' slopes instead of their values, which
    /// ignores offsets and avoids warping one frame onto a whole stretch of the other.
    pub derivative: bool,
}

/// A monotone, continuous warping path from (0, 0) to (n − 1, m − 1): pairs of
/// (trainee frame, expert frame), each step moving one or both by one frame.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct WarpingPath {
    pairs: Vec<(usize, usize)>,
}

impl WarpingPath {
    pub fn pairs(&self) -> &[(usize, usize)] {
        &self.pairs
    }

    pub fn trainee_frames(&self) -> usize {
        self.pairs.last().map_or(0, |p| p.0 + 1)
    }

    pub fn expert_frames(&self) -> usize {
        self.pairs.last().map_or(0, |p| p.1 + 1)
    }

    pub(crate) fn from_pairs(pairs: Vec<(usize, usize)>) -> WarpingPath {
        debug_assert!(pairs.first() == Some(&(0, 0)));
        debug_assert!(pairs.windows(2).all(|w| {
            let (di, dj) = (w[1].0 - w[0].0, w[1].1 - w[0].1);
            di <= 1 && dj <= 1 && di + dj > 0
        }));
        WarpingPath { pairs }
    }
}

/// The DTW distance alone: memory of a few rows of the band (and a transposed copy of the expert).
pub fn distance(trainee: Series, expert: Series, options: DtwOptions) -> Result<f64, AlignError> {
    let band = check(trainee, expert, options)?;
    let (t, e) = inputs(trainee, expert, options.derivative);
    finite(accumulate(&t, &e, trainee.dims(), band, None).sqrt())
}

/// The best path within `band` of `trainee` (rows × dims) against `expert` (cols × dims). Memory of the whole band, to trace the path back; on ties the path steps
/// diagonally, so identical series give the identity path.
pub(crate) fn path_within(
    trainee: &[f64],
    expert: &[f64],
    dims: usize,
    band: Band,
) -> Vec<(usize, usize)> {
    let mut matrix = BandMatrix::new(band);
    let mut keep = |row: usize, values: &[f64]| matrix.row_mut(row).copy_from_slice(values);
    accumulate(trainee, expert, dims, band, Some(&mut keep));
    matrix.trace_back()
}

pub(crate) fn check(
    trainee: Series,
    expert: Series,
    options: DtwOptions,
) -> Result<Band, AlignError> {
    if trainee.dims() != expert.dims() {
        return Err(AlignError::DimensionMismatch {
            trainee: trainee.dims(),
            expert: expert.dims(),
        });
    }
    if trainee.is_empty() {
        return Err(AlignError::Empty(Side::Trainee));
    }
    if expert.is_empty() {
        return Err(AlignError::Empty(Side::Expert));
    }
    if options.window == Some(0) {
        return Err(AlignError::ZeroWindow);
    }
    Ok(Band::new(trainee.len(), expert.len(), options.window))
}

/// The values the costs are taken from: the frames, or their derivative estimates.
pub(crate) fn inputs<'a>(
    trainee: Series<'a>,
    expert: Series<'a>,
    derivative: bool,
) -> (std::borrow::Cow<'a, [f64]>, std::borrow::Cow<'a, [f64]>) {
    if derivative {
        (trainee.derivative().into(), expert.derivative().into())
    } else {
        (trainee.values().into(), expert.values().into())
    }
}

pub(crate) fn finite(distance: f64) -> Result<f64, AlignError> {
    if distance.is_finite() {
        Ok(distance)
    } else {
        Err(AlignError::Overflow)
    }
}

/// Accumulated costs of every cell of the band, row after row.
struct BandMatrix {
    band: Band,
    /// Where each row starts in `values`.
    starts: Vec<usize>,
    values: Vec<f64>,
}

impl BandMatrix {
    fn new(band: Band) -> BandMatrix {
        let mut starts = Vec::with_capacity(band.rows() + 1);
        let mut total = 0;
        for i in 0..band.rows() {
            starts.push(total);
            total += band.hi(i) - band.lo(i);
        }
        starts.push(total);
        BandMatrix {
            band,
            starts,
            values: vec![f64::INFINITY; total],
        }
    }

    fn row_mut(&mut self, i: usize) -> &mut [f64] {
        &mut self.values[self.starts[i]..self.starts[i + 1]]
    }

    fn get(&self, i: usize, j: usize) -> f64 {
        if self.band.contains(i, j) {
            self.values[self.starts[i] + j - self.band.lo(i)]
        } else {
            f64::INFINITY
        }
    }

    /// From the last cell back to (0, 0), each time to the cheapest of the three cells before,
    /// the diagonal first on ties, then the trainee's frame before, then the expert's.
    fn trace_back(&self) -> Vec<(usize, usize)> {
        let (mut i, mut j) = (self.band.rows() - 1, self.band.cols() - 1);
        let mut pairs = vec![(i, j)];
        while (i, j) != (0, 0) {
            let diagonal = if i > 0 && j > 0 {
                self.get(i - 1, j - 1)
            } else {
                f64::INFINITY
            };
            let up = if i > 0 {
                self.get(i - 1, j)
            } else {
                f64::INFINITY
            };
            let left = if j > 0 {
                self.get(i, j - 1)
            } else {
                f64::INFINITY
            };
            if diagonal <= up && diagonal <= left && i > 0 && j > 0 {
                (i, j) = (i - 1, j - 1);
            } else if (up <= left && i > 0) || j == 0 {
                i -= 1;
            } else {
                j -= 1;
            }
            pairs.push((i, j));
        }
        pairs.reverse();
        pairs
    }
}
