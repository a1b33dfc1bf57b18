//! A multivariate series: frames × dimensions, one contiguous row of `dims` values per frame,
//! checked once (whole frames, finite values) so the alignment never meets a NaN.

use crate::AlignError;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Series<'a> {
    values: &'a [f64],
    dims: usize,
}

impl<'a> Series<'a> {
    /// `values` holds frame 0's `dims` values, then frame 1's, … (time × dims, row-major).
    pub fn new(values: &'a [f64], dims: usize) -> Result<Self, AlignError> {
        if dims == 0 {
            return Err(AlignError::NoDimensions);
        }
        if !values.len().is_multiple_of(dims) {
            return Err(AlignError::Ragged {
                values: values.len(),
                dims,
            });
        }
        if let Some(at) = values.iter().position(|v| !v.is_finite()) {
            return Err(AlignError::NotFinite {
                frame: at / dims,
                dim: at % dims,
                value: values[at],
            });
        }
        Ok(Series { values, dims })
    }

    /// Number of frames.
    pub fn len(&self) -> usize {
        self.values.len() / self.dims
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    pub fn dims(&self) -> usize {
        self.dims
    }

    pub fn values(&self) -> &'a [f64] {
        self.values
    }

    pub fn frame(&self, frame: usize) -> &'a [f64] {
        &self.values[frame * self.dims..(frame + 1) * self.dims]
    }

    /// Keogh & Pazzani's derivative estimate per dimension, `((q[i] − q[i−1]) + (q[i+1] − q[i−1]) / 2) / 2`
    /// at interior frames, the end frames taking their neighbour's estimate; a 2-frame series has
    /// the one difference at both frames, a 1-frame series no slope (0).
    pub(crate) fn derivative(&self) -> Vec<f64> {
        let (n, dims) = (self.len(), self.dims);
        let mut out = vec![0.0; self.values.len()];
        match n {
            0 | 1 => {}
            2 => {
                for d in 0..dims {
                    let slope = self.values[dims + d] - self.values[d];
                    out[d] = slope;
                    out[dims + d] = slope;
                }
            }
            _ => {
                for i in 1..n - 1 {
                    let (before, here, after) =
                        (self.frame(i - 1), self.frame(i), self.frame(i + 1));
                    for d in 0..dims {
                        out[i * dims + d] =
                            ((here[d] - before[d]) + (after[d] - before[d]) / 2.0) / 2.0;
                    }
                }
                out.copy_within(dims..2 * dims, 0);
                out.copy_within((n - 2) * dims..(n - 1) * dims, (n - 1) * dims);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_what_is_not_a_series() {
        assert_eq!(Series::new(&[1.0], 0), Err(AlignError::NoDimensions));
        assert_eq!(
            Series::new(&[1.0, 2.0, 3.0], 2),
            Err(AlignError::Ragged { values: 3, dims: 2 })
        );
        let with_nan = [0.0, 1.0, 2.0, f64::NAN];
        assert!(matches!(
            Series::new(&with_nan, 2),
            Err(AlignError::NotFinite { frame: 1, dim: 1, value }) if value.is_nan()
        ));
        assert!(matches!(
            Series::new(&[f64::INFINITY], 1),
            Err(AlignError::NotFinite {
                frame: 0,
                dim: 0,
                ..
            })
        ));
        let empty = Series::new(&[], 3).expect("an empty series is a series");
        assert_eq!((empty.len(), empty.is_empty()), (0, true));
    }

    #[test]
    fn derivative_is_keogh_and_pazzanis_estimate() {
        // One dimension q = 0, 1, 4, 9, 16 (i²), a second one constant.
        let values = [0.0, 5.0, 1.0, 5.0, 4.0, 5.0, 9.0, 5.0, 16.0, 5.0];
        let series = Series::new(&values, 2).expect("valid");
        let d = series.derivative();
        // Interior: ((q[i]−q[i−1]) + (q[i+1]−q[i−1])/2)/2; i=1: (1 + 2)/2, i=2: (3 + 4)/2, i=3: (5 + 6)/2.
        let first: Vec<f64> = d.iter().step_by(2).copied().collect();
        assert_eq!(first, [1.5, 1.5, 3.5, 5.5, 5.5]);
        assert!(d.iter().skip(1).step_by(2).all(|&v| v == 0.0));
        let two = Series::new(&[1.0, 4.0], 1).expect("valid");
        assert_eq!(two.derivative(), [3.0, 3.0]);
        let one = Series::new(&[7.0, 8.0], 2).expect("valid");
        assert_eq!(one.derivative(), [0.0, 0.0]);
    }
}
